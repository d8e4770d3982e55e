"""The granlc Python module against the granlc executable (docs/python.md).

Every function is compared with the CLI command of the same name run as a separate
process: the summary scalars, the arrays of the result file, the messages of its errors.
"""
import math
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

import granlc
from conftest import CALIBRATION

TOL = 1e-12


def close(a, b, tol=TOL):
    return abs(a - b) <= tol * max(1.0, abs(b))


def assert_same_config(module, cli):
    """The module's summary "config" (lists as arrays, null as nan) against the CLI's."""
    assert module.keys() == cli.keys()
    for key, value in cli.items():
        if isinstance(value, list) or value is None:
            np.testing.assert_array_equal(module[key], np.array(value, dtype=float), err_msg=key)
        else:
            assert module[key] == value, key


def h5(path, name):
    with h5py.File(path, "r") as f:
        return f[name][()]


# ---- solve -------------------------------------------------------------------------------

def test_solve_equals_the_cli(cli):
    summary, path = cli.ok("solve", "--calibration", CALIBRATION, "--alpha", "3", "--mu", "0.01")
    r = granlc.solve(alpha=3, mu=0.01, calibration=CALIBRATION)
    for key in ("S2", "S4", "eta_deg", "r", "omega_tilde", "dr", "U2", "U4", "S2eq", "tail"):
        assert close(r[key], summary[key]), key
    assert r["L"] == summary["L"] and r["status"] == summary["status"]
    assert r["closures"] == "calibrated" and r["output"] is None
    np.testing.assert_allclose(r["data"]["distribution"]["f_tilde"], h5(path, "/distribution/f_tilde"),
                               rtol=TOL, atol=TOL)
    assert r["data"]["solution"]["attrs"]["L"] == summary["L"]
    # the parameters the module ran with are the CLI's, defaults included
    assert_same_config(r["config"], summary["config"])


def test_the_documented_one_liner_prints_the_clis_s2(cli):
    """docs/python.md's command, in a fresh interpreter, against `granlc solve --json`."""
    summary, _ = cli.ok("solve", "--calibration", CALIBRATION, "--alpha", "3", "--mu", "0.01")
    code = f"import granlc; print(granlc.solve(alpha=3, mu=0.01, calibration={CALIBRATION!r})['S2'])"
    printed = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert close(float(printed), summary["S2"])


def test_solve_bad_value_is_the_cli_message(cli):
    expected = cli.error_message("solve", "--tail-tol", "-1")
    with pytest.raises(ValueError) as e:
        granlc.solve(tail_tol=-1)
    assert str(e.value) == expected
    assert "tail-tol" in str(e.value)
    assert isinstance(e.value, granlc.InputError)


def test_solve_missing_calibration_file(cli):
    missing = os.path.join(cli.directory, "no-such-table.h5")
    expected = cli.error_message("solve", "--calibration", missing)
    with pytest.raises(ValueError) as e:
        granlc.solve(calibration=missing)
    assert str(e.value) == expected and missing in str(e.value)


def test_unknown_keyword_names_it():
    with pytest.raises(TypeError) as e:
        granlc.solve(tail_tl=1e-6)
    assert "'tail_tl'" in str(e.value) and "'tail_tol'" in str(e.value)
    with pytest.raises(TypeError) as e:
        granlc.jeffery(mu=1)
    assert "'mu'" in str(e.value)


def test_exit_statuses_are_exceptions_with_the_clis_message():
    from granlc import _run
    e = _run._error("solve", 3, b"granlc solve: warning: w\ngranlc solve: numerical error: no convergence\n")
    assert isinstance(e, granlc.NumericalError) and isinstance(e, RuntimeError) and str(e) == "no convergence"
    e = _run._error("jsd", 2, b"granlc jsd: error: x.csv: cannot open file\n")
    assert isinstance(e, granlc.InputError) and isinstance(e, ValueError) and str(e) == "x.csv: cannot open file"
    e = _run._error("solve", 4, b"granlc solve: internal error: bug\n")
    assert type(e) is RuntimeError and str(e) == "bug"


def test_parameters_are_the_commands():
    p = granlc.parameters("solve")
    assert p["tail_tol"]["key"] == "tail-tol" and p["tail_tol"]["type"] == "float"
    assert granlc.parameters("dem")["inertial_number"]["key"] == "inertial-number"
    assert p["shape"]["choices"] and "spheroid" in p["shape"]["choices"]


# ---- equilibrium (direct path) -------------------------------------------------------------

def without_config(data):
    return {k: v for k, v in data.items() if k != "config"}


def assert_same_tree(a, b, path=""):
    assert a.keys() == b.keys(), path
    for k in a:
        if isinstance(a[k], dict):
            assert_same_tree(a[k], b[k], path + "/" + k)
        elif isinstance(a[k], np.ndarray):
            np.testing.assert_allclose(a[k], b[k], rtol=TOL, atol=TOL, err_msg=path + "/" + k)
        elif isinstance(a[k], float) and math.isnan(a[k]):
            assert math.isnan(b[k]), path + "/" + k
        else:
            assert a[k] == b[k], path + "/" + k


def test_equilibrium_equals_the_cli(cli):
    summary, path = cli.ok("equilibrium", "--alpha", "3", "--phi", "0.65")
    r = granlc.equilibrium(alpha=3, phi=0.65)
    for key in ("S2", "S4", "U2", "U4", "F"):
        assert close(r[key], summary[key]), key
    assert r["global"] == summary["global"] and r["kernel"] == summary["kernel"]
    assert [b["kind"] for b in r["branches"]] == [b["kind"] for b in summary["branches"]]
    assert_same_config(r["config"], summary["config"])
    # the direct path's data is the file's, /config aside
    assert_same_tree(r["data"], without_config(granlc.load(path)))


def test_equilibrium_direct_and_file_paths_agree(tmp_path):
    direct = granlc.equilibrium(alpha=2.5)
    kept = granlc.equilibrium(alpha=2.5, out=str(tmp_path / "eq.h5"))
    assert kept["output"] == str(tmp_path / "eq.h5") and os.path.exists(kept["output"])
    assert_same_tree(direct["data"], without_config(kept["data"]))
    assert direct["S2"] == kept["S2"] and direct["config"]["alpha"] == 2.5


def test_equilibrium_direct_parameters_are_the_commands():
    assert granlc._granlc.direct_equilibrium_keys() == [p["key"] for p in granlc._granlc.parameters("equilibrium")]


def test_equilibrium_direct_strengths():
    r = granlc.equilibrium(u=[5.0])  # pure P2 above the transition U = 4.54 (docs/model.md §4.2)
    assert r["kernel"] == "direct" and math.isnan(r["F"]) and r["S2"] > 0.4


@pytest.mark.parametrize("args, kw", [
    (["--phi", "1.5"], {"phi": 1.5}),
    (["--alpha", "abc"], {"alpha": "abc"}),
    (["--lmax", "7"], {"lmax": 7}),
    (["--shape", "rod", "--kernel", "spheroid-bp"], {"shape": "rod", "kernel": "spheroid-bp"}),
])
def test_equilibrium_errors_are_the_cli_messages(cli, args, kw):
    expected = cli.error_message("equilibrium", *args)
    with pytest.raises(ValueError) as e:
        granlc.equilibrium(**kw)
    assert str(e.value) == expected


def test_equilibrium_config_file(tmp_path):
    toml = tmp_path / "eq.toml"
    toml.write_text("alpha = 4.0\nphi = 0.62\n")
    r = granlc.equilibrium(config=str(toml), phi=0.6)  # keywords override the file, as flags do
    assert r["config"]["alpha"] == 4.0 and r["config"]["phi"] == 0.6
    assert close(r["S2"], granlc.equilibrium(alpha=4, phi=0.6)["S2"])


# ---- jeffery, jsd --------------------------------------------------------------------------

def test_jeffery_equals_the_cli(cli):
    summary, path = cli.ok("jeffery", "--alpha", "5")
    r = granlc.jeffery(alpha=5)
    for key in ("S2", "S4", "period", "beta", "omega_tilde"):
        assert close(r[key], summary[key]), key
    assert r["Q"].shape == (3, 3) and close(r["Q"][0, 1], summary["Q"][0][1])
    assert r["data"]["jeffery"]["Q"].shape == (3, 3)
    assert close(r["data"]["jeffery"]["S2"], h5(path, "/jeffery/S2"))


def test_jsd_equals_the_cli(cli, tmp_path):
    a = granlc.jeffery(alpha=5, out=str(tmp_path / "j.h5"))["output"]
    b = granlc.equilibrium(alpha=3, out=str(tmp_path / "e.h5"))["output"]
    summary, path = cli.ok("jsd", a, b)
    r = granlc.jsd(a, b)
    assert close(r["sqrt_jsd"], summary["sqrt_jsd"]) and 0 < r["sqrt_jsd"] < 1
    assert r["bins"] == summary["bins"] and r["inputs"] == [a, b]
    assert granlc.jsd(a, a)["sqrt_jsd"] == 0.0
    np.testing.assert_allclose(r["data"]["jsd"]["f_tilde_b"], h5(path, "/jsd/f_tilde_b"), rtol=TOL, atol=TOL)


def test_jsd_missing_input(cli, tmp_path):
    a = granlc.jeffery(alpha=2, out=str(tmp_path / "j.h5"))["output"]
    missing = str(tmp_path / "missing.csv")
    expected = cli.error_message("jsd", a, missing)
    with pytest.raises(ValueError) as e:
        granlc.jsd(a, missing)
    assert str(e.value) == expected and missing in str(e.value)


# ---- analyze -------------------------------------------------------------------------------

def test_analyze_equals_the_cli(cli, dem_run):
    summary, path = cli.ok("analyze", dem_run, "--theta-bins", "30")
    r = granlc.analyze(dem_run, theta_bins=30)
    assert close(r["S2"], summary["S2"]) and 0 <= r["S2"] < 1
    np.testing.assert_allclose(r["data"]["distribution"]["f_tilde"], h5(path, "/distribution/f_tilde"),
                               rtol=TOL, atol=TOL)
    assert len(r["data"]["distribution"]["f_tilde"]) == 30
    assert r["data"]["source"]["attrs"]["path"] == dem_run


def test_analyze_bad_window(cli, dem_run):
    expected = cli.error_message("analyze", dem_run, "--window", "sometimes")
    with pytest.raises(ValueError) as e:
        granlc.analyze(dem_run, window="sometimes")
    assert str(e.value) == expected and "window" in str(e.value)


# ---- import ------------------------------------------------------------------------------

def _dump(path, steps=(0, 10, 20)):
    """Two spheroids (diameters 1, 1, 3) in a sheared LAMMPS box: strain 0.05 per frame."""
    text = ""
    for k, step in enumerate(steps):
        xy = 0.5 * k
        text += (f"ITEM: TIME\n{0.1 * k}\nITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n2\n"
                 f"ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 {5 + xy} {xy}\n0 10 0\n0 4 0\n"
                 "ITEM: ATOMS id quatw quati quatj quatk shapex shapey shapez omegax omegay omegaz\n"
                 "1 1 0 0 0 1 1 3 0 0 -0.2\n2 0.6 0.8 0 0 1 1 3 0 0 0.4\n")
    path.write_text(text)
    return str(path)


def test_import_equals_the_cli(cli, tmp_path):
    dump = _dump(tmp_path / "d.dump")
    summary, path = cli.ok("import", dump, "--mu", "0.3")
    r = granlc.import_trajectory(dump, mu=0.3)
    for key in ("S2", "eta_deg", "omega_tilde", "alpha", "snapshots"):
        assert close(r[key], summary[key]), key
    # ω̃ = −2⟨ω_z⟩/γ̇ with γ̇ = 0.05/0.1; ω/γ̇ is stored as float32 (docs/dem.md)
    assert close(r["omega_tilde"], -2 * (-0.2 + 0.4) / 2 / 0.5, tol=1e-7)
    np.testing.assert_allclose(r["data"]["snapshots"]["strain"], [0, 0.05, 0.1], rtol=0, atol=1e-12)
    assert r["data"]["source"]["attrs"]["shape"] == "spheroid"


def test_import_refusal_is_the_clis_message(cli, tmp_path):
    dump = _dump(tmp_path / "back.dump", steps=(0, 10, 5))
    expected = cli.error_message("import", dump)
    with pytest.raises(ValueError) as e:
        granlc.import_trajectory(dump)
    assert str(e.value) == expected and "out of time order" in str(e.value)


# ---- load ----------------------------------------------------------------------------------

def test_load_reads_config_attributes_and_datasets(cli, dem_run):
    _, path = cli.ok("jeffery", "--alpha", "4", "--strains", "0,1,2")
    d = granlc.load(path)
    assert d["config"]["attrs"]["alpha"] == 4.0 and d["config"]["attrs"]["command"] == "jeffery"
    assert isinstance(d["jeffery"]["S2"], float)
    assert d["jeffery"]["transient"]["Q"].shape == (3, 3, 3)
    np.testing.assert_array_equal(d["jeffery"]["transient"]["strain"], [0.0, 1.0, 2.0])
    run = granlc.load(dem_run)  # a dem run file, with its own layout
    assert run["config"]["attrs"]["command"] == "dem" and run["config"]["attrs"]["grains"] == 400


def test_load_missing_and_foreign_files(tmp_path):
    with pytest.raises(FileNotFoundError):
        granlc.load(str(tmp_path / "missing.h5"))
    text = tmp_path / "text.h5"
    text.write_text("not hdf5")
    with pytest.raises(ValueError):
        granlc.load(str(text))


# ---- values --------------------------------------------------------------------------------

def test_values_reach_the_command_exactly(cli):
    """Every digit of a float, numpy scalars and arrays, booleans (`u` takes a list)."""
    alpha = math.pi
    summary, _ = cli.ok("jeffery", "--alpha", repr(alpha), "--strains", "0.1,0.7")
    r = granlc.jeffery(alpha=np.float64(alpha), strains=np.array([0.1, 0.7]))
    assert r["config"]["alpha"] == alpha and r["S2"] == summary["S2"]
    np.testing.assert_array_equal(r["config"]["strains"], [0.1, 0.7])
    u = [4.0 + 1 / 3, -0.1]
    summary, _ = cli.ok("equilibrium", "--u", ",".join(map(repr, u)))
    r = granlc.equilibrium(u=u)
    np.testing.assert_array_equal(r["config"]["u"], u)
    assert r["S2"] == summary["S2"]


def test_booleans_reach_the_command(cli):
    summary, _ = cli.ok("solve", "--calibration", CALIBRATION, "--alpha", "2", "--mu", "0.1",
                        "--friction-switch", "false")
    r = granlc.solve(calibration=CALIBRATION, alpha=2, mu=0.1, friction_switch=False)
    assert_same_config(r["config"], summary["config"]) and close(r["S2"], summary["S2"])
    from granlc._parameters import value_text
    assert [value_text(v) for v in (True, False, np.bool_(True))] == ["true", "false", "true"]
    expected = cli.error_message("solve", "--friction-switch", "maybe")
    with pytest.raises(ValueError) as e:
        granlc.solve(friction_switch="maybe")
    assert str(e.value) == expected
