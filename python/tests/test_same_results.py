"""The package runs the command line's code: the same case gives the same files, bit for bit."""

import json

import numpy as np
import pytest

import gearsph


def read(path):
    return path.read_bytes()


def test_a_run_is_bit_identical_to_the_command_line_and_to_any_thread_count(tmp_path, cli):
    """The README's example: paper-240rpm over 5 us, as `gearsph run paper-240rpm --set solver.end_time=5e-6`."""
    case = gearsph.Case.embedded("paper-240rpm").set("solver.end_time", 5e-6)
    result = gearsph.run(case, out=tmp_path / "py", threads=1, progress=False, figures=False)
    proc = cli("run", "paper-240rpm", "--set", "solver.end_time=5e-6", "--out", tmp_path / "cli",
               "--threads", "2", "--no-figures")
    assert proc.returncode == 0, proc.stderr
    for name in ("history.csv", "probes.csv", "snapshots/snapshot_0005.vtu"):
        assert read(tmp_path / "py" / name) == read(tmp_path / "cli" / name), name
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for key in ("peak_von_mises_pa", "peak_contact_force_n", "peak_root_stress_pa", "steps", "particles"):
        assert result.summary[key] == cli_summary[key], key
    # The tables hold the file's numbers exactly.
    history = result.history
    column = np.asarray(history["contact_force_n"])
    text = (tmp_path / "cli" / "history.csv").read_text().split("\n")
    k = text[0].split(",").index("contact_force_n")
    assert [float(r.split(",")[k]) for r in text[1:] if r] == list(column)


def test_a_snapshot_gives_the_particle_fields_as_arrays(tmp_path, small_blocks):
    result = gearsph.run(small_blocks, out=tmp_path / "r", progress=False, figures=False)
    times = result.snapshot_times()
    assert len(times) == 5 and times[0] == 0.0
    s = result.snapshot(1.0e-6)
    assert s["time"] == pytest.approx(1.0e-6, abs=0.5e-7)
    n = result.summary["particles"]
    assert s["points"].shape == (n, 3) and s["velocity"].shape == (n, 3) and s["stress"].shape == (n, 9)
    # At rest but for the impact: the blocks approach at +-0.5 m/s; the sigma_xx of the tensor is its entry 0,
    # and von Mises follows from the tensor (plane strain, 2D: sigma_zz written in entry 8).
    sxx, syy, szz, sxy = s["stress"][:, 0], s["stress"][:, 4], s["stress"][:, 8], s["stress"][:, 1]
    vm = np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) + 3 * sxy**2)
    np.testing.assert_allclose(s["von_mises"], vm, rtol=1e-9, atol=1e-6 * vm.max())
    assert set(np.unique(s["body"])) == {0, 1}
    first = result.snapshot(0.0)
    assert np.all(first["velocity"][first["body"] == 0][:, 0] == 0.5)


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(module=4e-3, teeth=21), ["--module", "4e-3", "--teeth", "21"]),
        (dict(module="4mm", teeth=42, profile_shift=0.3, pressure_angle_deg=25, root_radius=0.25),
         ["--module", "4mm", "--teeth", "42", "--profile-shift", "0.3", "--pressure-angle-deg", "25",
          "--root-radius", "0.25"]),
        (dict(module=2e-3, teeth=17, profile_shift=-0.1, addendum=1.0, dedendum=1.4, root_radius=0.3),
         ["--module", "2e-3", "--teeth", "17", "--profile-shift", "-0.1", "--dedendum", "1.4",
          "--root-radius", "0.3"]),
    ],
)
def test_gear_data_equal_the_command_lines_json(cli, kwargs, flags):
    proc = cli("gear", *flags, "--json")
    assert proc.returncode == 0, proc.stderr
    assert gearsph.gear(**kwargs) == json.loads(proc.stdout)


def test_pair_data_with_iso_6336_equal_the_command_lines_json(cli):
    proc = cli("pair", "--module", "4mm", "--teeth", "21", "42", "--profile-shift", "0.2", "-0.1",
               "--line-load", "200N/mm", "--json")
    assert proc.returncode == 0, proc.stderr
    data = gearsph.pair(module=4e-3, teeth=(21, 42), profile_shift=(0.2, -0.1), line_load="200N/mm")
    assert data == json.loads(proc.stdout)
    assert "iso" in data and data["iso"]["sigma_f0_driver_pa"] > 0


def test_the_base_radius_is_r_cos_alpha():
    g = gearsph.gear(module=4e-3, teeth=21)
    assert g["base_radius_m"] == pytest.approx(0.5 * 4e-3 * 21 * np.cos(np.radians(20.0)), rel=1e-14)


def test_mesh_equals_the_command_lines_mesh_csv(tmp_path, cli):
    sets = ["discretization.spacing=0.5e-3"]
    case = gearsph.Case.embedded("paper-60rpm").set(sets[0])
    table, summary = gearsph.mesh(case, line_load="200N/mm", positions=2, out=tmp_path / "py")
    proc = cli("mesh", "paper-60rpm", "--line-load", "200N/mm", "--positions", "2", "--set", sets[0],
               "--out", tmp_path / "cli")
    assert proc.returncode == 0, proc.stderr
    assert read(tmp_path / "py" / "mesh.csv") == read(tmp_path / "cli" / "mesh.csv")
    assert len(table["roll_angle_deg"]) == 2
    assert list(table["mesh_stiffness_n_per_m2"]) == [float(r.split(",")[2]) for r in
                                                      read(tmp_path / "cli" / "mesh.csv").decode().split("\n")[1:] if r]
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert summary["mean_mesh_stiffness_n_per_m2"] == cli_summary["mean_mesh_stiffness_n_per_m2"]


def test_without_pandas_tables_are_dictionaries_of_the_same_numpy_arrays(tmp_path, small_blocks, monkeypatch):
    from gearsph import _results

    result = gearsph.run(small_blocks, out=tmp_path / "r", progress=False, figures=False)
    frame, probe_frame = result.history, result.probes
    monkeypatch.setattr(_results, "_pd", None)
    plain, probes = result.history, result.probes
    assert isinstance(plain, dict) and list(plain) == list(frame.columns)
    for name in frame.columns:
        np.testing.assert_array_equal(plain[name], frame[name].to_numpy())
    assert list(probes["probe"]) == list(probe_frame["probe"])


def test_profiles_are_the_profile_files_with_their_times(tmp_path):
    case = (gearsph.Case.embedded("paper-240rpm").set("discretization.spacing", 0.5e-3)
            .set("solver.end_time", 10.5e-6).set("output.profile_times", [5e-6, 10e-6]))
    r = gearsph.run(case, out=tmp_path / "r", progress=False, figures=False)
    profiles = r.profiles
    assert sorted(set(profiles["time_s"])) == [5e-6, 10e-6]
    for entry in r.summary["profiles"]:
        rows = profiles[profiles["time_s"] == entry["time_s"]].drop(columns="time_s").reset_index(drop=True)
        assert rows.equals(gearsph._results.read_table(tmp_path / "r" / entry["file"]))
        assert rows["von_mises_pa"].max() == entry["max_von_mises_pa"]


def test_face_loads_are_the_face_load_files_with_their_times(tmp_path):
    """A 3D gear run (1.6 mm face, 0-0.6 us): the face loads are its face_load files, and their load-weighted
    axial position is the summary's contact centroid; a 2D run has none."""
    case = (gearsph.Case.embedded("paper-60rpm-3d").set("gear_pair.face_width", 1.6e-3)
            .set("gear_pair.driver.speed_rpm", 240).set("solver.end_time", 0.6e-6)
            .set("output.profile_times", [0.3e-6, 0.6e-6]).set("output.snapshot_interval", 1.0))
    r = gearsph.run(case, out=tmp_path / "r", progress=False, figures=False)
    loads = r.face_loads
    assert sorted(set(loads["time_s"])) == [0.3e-6, 0.6e-6]
    for entry in r.summary["profiles"]:
        rows = loads[loads["time_s"] == entry["time_s"]].drop(columns="time_s").reset_index(drop=True)
        assert rows.equals(gearsph._results.read_table(tmp_path / "r" / entry["face_load_file"]))
        # Each slice reaches half-way to the next rows: its width from the rows' z.
        z = rows["z_m"].to_numpy()
        width = 0.5 * (np.append(z[1:], z[-1]) - np.insert(z[:-1], 0, z[0]))
        load = rows["line_load_n_per_m"].to_numpy() * width
        assert load.sum() > 0
        centroid = (z * load).sum() / load.sum()
        assert centroid == pytest.approx(entry["face_load_centroid_z_m"], abs=1e-9)
        assert rows["line_load_n_per_m"].max() / (load.sum() / width.sum()) == pytest.approx(
            entry["face_load_factor"], rel=1e-9)
    plane = gearsph.run(gearsph.Case.embedded("block-impact").set("solver.end_time", 0.2e-6),
                        out=tmp_path / "p", progress=False, figures=False)
    assert len(plane.face_loads) == 0
