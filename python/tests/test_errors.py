"""Bad input raises CaseError with the command line's message and key; failed runs raise SimulationError."""

import pytest

import gearsph

# (text of the block-impact case replaced, by what, the key or word the message names)
BAD_CASE_FILES = [
    ("end_time = 12e-6", "end_time = -1e-6", "solver.end_time"),
    ("end_time = 12e-6", "end_tiem = 12e-6", "solver.end_tiem"),
    ("[solver]", "[solver", "line"),
    ("[solver]", "[discretization]\nspacing = \"fine\"\n[solver]", "discretization.spacing"),
]

BAD_SETS = [
    ("solver.end_time=-5e-6", "solver.end_time"),
    ("solver.scheme=\"fast\"", "solver.scheme"),
    ("discretization.spacing=0", "discretization.spacing"),
    ("gear_pair.driver.teeth=3", "gear_pair.driver.teeth"),
    ("no_such_table.key=1", "no_such_table"),
]


def cli_error(proc):
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert proc.stderr.startswith("error: ")
    return proc.stderr[len("error: "):].rstrip("\n")


@pytest.mark.parametrize("old, new, key", BAD_CASE_FILES)
def test_a_bad_case_file_raises_the_command_lines_error(tmp_path, cli, old, new, key):
    path = tmp_path / "bad.toml"
    text = gearsph._native.embedded_source("block-impact")[0]
    assert old in text
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(gearsph.CaseError) as raised:
        gearsph.Case.load(path)
    message = cli_error(cli("check", path))
    assert str(raised.value) == message
    assert key in message


@pytest.mark.parametrize("override, key", BAD_SETS)
def test_a_bad_set_raises_the_command_lines_error_naming_the_key(cli, override, key):
    with pytest.raises(gearsph.CaseError) as raised:
        gearsph.Case.embedded("paper-240rpm").set(override)
    message = cli_error(cli("check", "paper-240rpm", "--set", override))
    assert str(raised.value) == message
    assert key in str(raised.value)
    assert isinstance(raised.value, ValueError)


def test_case_errors_list_their_keys():
    with pytest.raises(gearsph.CaseError) as raised:
        gearsph.Case.embedded("paper-240rpm").set("solver.end_time", -1.0)
    assert raised.value.keys == ["solver.end_time"]


@pytest.mark.parametrize(
    "call, flags, key",
    [
        (lambda: gearsph.gear(module=-4e-3, teeth=21), ["gear", "--module", "-4e-3", "--teeth", "21"], "module"),
        (lambda: gearsph.gear(module=4e-3, teeth=0), ["gear", "--module", "4e-3", "--teeth", "0"], "teeth"),
        (lambda: gearsph.gear(module="4cm", teeth=21), ["gear", "--module", "4cm", "--teeth", "21"], "4cm"),
        (lambda: gearsph.pair(module=4e-3, teeth=(21, 42), line_load="-200N/mm"),
         ["pair", "--module", "4e-3", "--teeth", "21", "42", "--line-load", "-200N/mm"], "line-load"),
        (lambda: gearsph.mesh("paper-240rpm", line_load="200N/mm", positions=0),
         ["mesh", "paper-240rpm", "--line-load", "200N/mm", "--positions", "0"], "positions"),
    ],
)
def test_bad_flags_raise_case_error_naming_the_flag(cli, call, flags, key):
    with pytest.raises(gearsph.CaseError) as raised:
        call()
    proc = cli(*flags)
    assert proc.returncode == 2, proc.stderr
    assert key in str(raised.value) and key in proc.stderr


def test_unknown_embedded_case_and_missing_file_raise_case_error(tmp_path):
    with pytest.raises(gearsph.CaseError, match="no embedded case `nope`; allowed: paper-60rpm"):
        gearsph.Case.embedded("nope")
    with pytest.raises(gearsph.CaseError, match="not found, and it is not the name of an embedded case"):
        gearsph.Case.load(tmp_path / "missing.toml")


def test_zero_threads_is_refused(tmp_path, small_blocks):
    with pytest.raises(gearsph.CaseError, match="threads = 0"):
        gearsph.run(small_blocks, out=tmp_path / "r", threads=0, progress=False)


def test_an_existing_output_directory_is_refused_without_force(tmp_path, small_blocks):
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "history.csv").write_text("x\n")
    with pytest.raises(gearsph.CaseError, match="--force"):
        gearsph.run(small_blocks, out=tmp_path / "r", progress=False, figures=False)


def test_a_failed_run_raises_simulation_error_with_the_command_lines_message(tmp_path, cli, small_blocks):
    """Blocks closing at 6 km/s: the surfaces pass through each other within a few steps (exit code 3)."""
    sets = ["body[0].velocity=[3000.0, 0.0]", "body[1].velocity=[-3000.0, 0.0]"]
    case = small_blocks
    for s in sets:
        case = case.set(s)
    with pytest.raises(gearsph.SimulationError) as raised:
        gearsph.run(case, out=tmp_path / "py", progress=False, figures=False)
    args = ["run", "block-impact", "--out", tmp_path / "cli", "--no-figures"]
    for s in [*small_blocks.overrides, *sets]:
        args += ["--set", s]
    proc = cli(*args)
    assert proc.returncode == 3, proc.stderr
    assert isinstance(raised.value, RuntimeError)
    py_message = str(raised.value).replace(str(tmp_path / "py"), "OUT")
    assert proc.stderr.replace(str(tmp_path / "cli"), "OUT").startswith("error: " + py_message.split(";")[0])
    assert (tmp_path / "py" / "summary.json").is_file()
