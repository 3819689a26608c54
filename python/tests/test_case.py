"""Cases from Python: the same cases, overrides, resolved TOML and model description as the command line."""

import json
import tomllib

import pytest

import gearsph


def test_an_embedded_case_resolves_as_the_command_line_writes_it(tmp_path, cli):
    case = gearsph.Case.embedded("paper-240rpm").set("solver.end_time", 5e-6)
    resolved = tomllib.loads(case.to_toml())
    assert resolved["solver"]["end_time"] == 5e-6
    # The command line's check of the same case and override says the same model.
    proc = cli("check", "paper-240rpm", "--set", "solver.end_time=5e-6", "--json")
    assert proc.returncode == 0, proc.stderr
    assert case.check() == json.loads(proc.stdout)


def test_check_gives_particles_per_body_time_step_and_gear_data():
    facts = gearsph.Case.embedded("paper-240rpm").check()
    assert [b["name"] for b in facts["bodies"]] == ["driver", "driven"]
    assert facts["particles"] == sum(b["particles"] for b in facts["bodies"])
    assert facts["steps"] == pytest.approx(20e-6 / facts["dt_s"], abs=1.0)
    # The paper's pair: module 4 mm, 21 and 42 teeth, standard centre distance m (z1 + z2) / 2.
    assert facts["gear_pair"]["centre_distance_m"] == pytest.approx(4e-3 * 63 / 2, rel=1e-12)


def test_a_dictionary_case_is_the_case_of_the_same_toml():
    text = gearsph._native.embedded_source("block-impact")[0]
    from_dict = gearsph.Case.from_dict(tomllib.loads(text))
    assert from_dict.to_toml() == gearsph.Case.embedded("block-impact").to_toml()


def test_set_takes_python_values_and_command_line_texts():
    base = gearsph.Case.embedded("block-impact")
    typed = base.set("solver.end_time", 3e-6).set("solver.scheme", "paper").set("body[0].velocity", [2.0, 0.0])
    texts = base.set("solver.end_time=3e-6").set('solver.scheme="paper"').set("body[0].velocity=[2.0, 0.0]")
    assert typed.to_toml() == texts.to_toml()
    resolved = tomllib.loads(typed.to_toml())
    assert resolved["solver"]["scheme"] == "paper"
    assert resolved["body"][0]["velocity"] == [2.0, 0.0]
    # Cases are values: the base is unchanged.
    assert tomllib.loads(base.to_toml())["solver"]["end_time"] == 12e-6


def test_a_case_file_loads_as_the_command_line_loads_it(tmp_path):
    path = tmp_path / "blocks.toml"
    path.write_text(gearsph._native.embedded_source("block-impact")[0])
    case = gearsph.Case.load(path)
    assert case.name == "blocks" and case.origin == str(path)
    assert case.to_toml() == gearsph.Case.embedded("block-impact").to_toml()
    assert gearsph.Case.load("block-impact").name == "block-impact"


def test_the_embedded_cases_are_listed_with_their_descriptions(cli):
    listed = cli("cases").stdout.split("\n")
    names = {line.split()[0] for line in listed if line.strip()}
    assert set(gearsph.embedded_cases()) == names
