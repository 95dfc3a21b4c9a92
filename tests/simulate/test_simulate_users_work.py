"""Users' work is safe (issue 8, item 5): summaries from every step whatever ``record_every``,
another run's results refused unless --overwrite / --resume, Ctrl-C stops at a step boundary
with a checkpoint and the results so far, stale temporaries removed, hard limits."""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import numpy as np
import pytest

from papilio.cli import main
from papilio.commands import run as run_cmd
from papilio.files import TEMP_MARKER
from papilio.io.case import case_from_mapping
from papilio.simulate import Simulation, open_results

CASE = """mode = "tethered"
[animal]
preset = "parantica_sita_b"
[flow]
speed_m_s = 1.6
[aerodynamics]
model = "quasi_steady"
[time]
flaps = 2
steps_per_flap = 12
[output]
record_every = {every}
"""


@pytest.fixture
def no_figures(monkeypatch):
    monkeypatch.setattr(run_cmd, "write_figures", lambda *a, **k: [])


def _file(tmp_path: Path, every: int = 1) -> Path:
    p = tmp_path / f"case_{every}.toml"
    p.write_text(CASE.format(every=every))
    return p


def _mapping(every: int) -> dict:
    return {"mode": "tethered", "animal": {"preset": "parantica_sita_b"},
            "flow": {"speed_m_s": 1.6}, "aerodynamics": {"model": "quasi_steady"},
            "time": {"flaps": 2, "steps_per_flap": 12}, "output": {"record_every": every}}


@pytest.mark.parametrize("every", [5, 7, 1000])
def test_summary_is_from_every_step_whatever_record_every(every: int) -> None:
    full = Simulation(case_from_mapping(_mapping(1))).run()
    thin = Simulation(case_from_mapping(_mapping(every))).run()
    for key in ("t_end_s", "mean_lift_N", "mean_drag_N", "mean_pitching_moment_Nm",
                "mean_upward_force_N", "peak_upward_force_phase"):
        assert thin.summary[key] == full.summary[key], key
    assert thin.summary["mean_lift_N"] != 0.0
    t = thin.dataset["time"].values
    n = full.dataset.sizes["time"]
    expected = np.unique(np.append(np.arange(0, n, every), n - 1))
    np.testing.assert_array_equal(t, full.dataset["time"].values[expected])
    assert t[-1] == full.dataset["time"].values[-1]  # the last instant is always kept


@pytest.mark.parametrize("relative", [False, True])
def test_a_folder_with_another_runs_results_is_refused(tmp_path: Path, capsys, no_figures,
                                                       monkeypatch, relative: bool) -> None:
    # relative: --out given from the working folder (the manifest lists absolute paths)
    monkeypatch.chdir(tmp_path)
    out = Path("out") if relative else tmp_path / "out"
    case = _file(tmp_path)
    assert main(["run", str(case), "--out", str(out), "--quiet"]) == 0
    before = (out / "results.nc").read_bytes()
    capsys.readouterr()
    assert main(["run", str(case), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--overwrite" in err and "--resume" in err and len(err.strip().splitlines()) == 1
    assert "checkpoint.npz" in err and "results.nc" in err and "internal" not in err
    assert (out / "results.nc").read_bytes() == before  # untouched
    assert main(["run", str(case), "--out", str(out), "--overwrite", "--resume"]) == 2


def test_overwrite_clears_the_old_runs_files_and_keeps_the_users(tmp_path: Path, capsys,
                                                                 no_figures) -> None:
    out = tmp_path / "out"
    case = _file(tmp_path)
    assert main(["run", str(case), "--out", str(out), "--quiet"]) == 0
    # files an older run left that this one does not write, and a file of the user's
    (out / "figures").mkdir()
    (out / "figures" / "old_view.png").write_bytes(b"png")
    (out / "vtk").mkdir()
    (out / "vtk" / "wings_000099.vtp").write_text("old frame")
    (out / "notes.txt").write_text("mine")
    listed = json.loads((out / run_cmd.MANIFEST).read_text())
    assert str(out / "results.nc") in listed
    capsys.readouterr()
    assert main(["run", str(case), "--out", str(out), "--overwrite", "--quiet", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert not (out / "figures" / "old_view.png").exists()
    assert not (out / "vtk" / "wings_000099.vtp").exists()
    assert (out / "notes.txt").read_text() == "mine"
    assert all(Path(f).exists() for f in summary["files"])


def test_stale_temporaries_of_a_killed_run_are_removed(tmp_path: Path, no_figures) -> None:
    out = tmp_path / "out"
    out.mkdir()
    stale = out / f".results.k1ll3d{TEMP_MARKER}.nc"
    stale.write_bytes(b"half a file")
    assert main(["run", str(_file(tmp_path)), "--out", str(out), "--quiet"]) == 0
    assert not stale.exists()
    assert not list(out.rglob(f"*{TEMP_MARKER}*"))


def test_ctrl_c_stops_at_a_step_with_checkpoint_and_results(tmp_path: Path, capsys,
                                                            monkeypatch, no_figures) -> None:
    case = _file(tmp_path)
    full, part = tmp_path / "full", tmp_path / "part"
    assert main(["run", str(case), "--out", str(full), "--quiet"]) == 0
    original = run_cmd.RunOutputs.__init__

    def install(self, sim, out, resumed=None) -> None:
        original(self, sim, out, resumed)

        def press_ctrl_c(loop) -> None:
            if loop.n_steps == 17:  # mid-flap, after the first checkpoint
                os.kill(os.getpid(), signal.SIGINT)

        sim.loop.add_hook(press_ctrl_c, every=1)

    monkeypatch.setattr(run_cmd.RunOutputs, "__init__", install)
    capsys.readouterr()
    assert main(["run", str(case), "--out", str(part), "--quiet"]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert "--resume" in err[-1] and "t = " in err[-1]
    kept = open_results(str(part / "results.nc"))
    assert kept.sizes["time"] == 18  # steps 0..17: stopped at the step boundary
    monkeypatch.setattr(run_cmd.RunOutputs, "__init__", original)
    assert main(["run", str(case), "--out", str(part), "--quiet", "--resume"]) == 0
    a, b = open_results(str(full / "results.nc")), open_results(str(part / "results.nc"))
    assert a.sizes == b.sizes
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


def test_ctrl_c_before_the_run_is_one_line(tmp_path: Path, capsys, monkeypatch) -> None:
    import papilio.io.case as case_module

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(case_module, "load_case", interrupted)
    assert main(["run", str(_file(tmp_path)), "--out", str(tmp_path / "o")]) == 130
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err


@pytest.mark.parametrize(("extra", "key"), [
    ("[time]\nsteps_per_flap = 1000000\n", "time.steps_per_flap"),
    ("[time]\nflaps = 9000\nsteps_per_flap = 1000\n", "time.flaps"),
    ("[aerodynamics]\nmodel = 'vlm'\n[time]\nflaps = 1000\n[output]\nvtk_every_steps = 1\n",
     "output.vtk_every_steps"),
])
def test_hard_limits_one_line(tmp_path: Path, capsys, extra: str, key: str) -> None:
    p = tmp_path / "big.toml"
    p.write_text('mode = "tethered"\n[animal]\npreset = "parantica_sita_b"\n' + extra)
    out = tmp_path / "o"
    assert main(["run", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err and len(err.strip().splitlines()) == 1
    assert not (out / "results.nc").exists()


def test_results_nc_cf_global_attributes_and_the_case(tmp_path: Path, no_figures) -> None:
    out = tmp_path / "out"
    assert main(["run", str(_file(tmp_path)), "--out", str(out), "--quiet"]) == 0
    ds = open_results(str(out / "results.nc"))
    assert ds.attrs["Conventions"] == "CF-1.10"
    assert ds.attrs["title"].startswith("papilio simulation") and ds.attrs["history"]
    from papilio.io.case import load_case
    from papilio.simulate.config import case_json

    assert json.loads(ds.attrs["case_json"]) == json.loads(case_json(load_case(_file(tmp_path))))
    for label in ("translation", "rotation", "angle", "axis", "body"):
        assert ds[label].attrs["long_name"], label


def test_results_nc_one_parseable_unit_per_variable(tmp_path: Path, no_figures) -> None:
    """CF-1.10 sec. 3.1: each variable has one unit, which pint parses (and UDUNITS' syntax);
    the file holds exactly the variables of papilio.outputs.VARIABLES (docs/outputs.md)."""
    pint = pytest.importorskip("pint")
    from papilio.outputs import GENERALIZED_COORDINATES, VARIABLES, generalized

    out = tmp_path / "out"
    assert main(["run", str(_file(tmp_path)), "--out", str(out), "--quiet"]) == 0
    ds = open_results(str(out / "results.nc"))
    registry = pint.UnitRegistry()
    expected = {v.name: v for v in VARIABLES if v.when in ("", ds.attrs["mode"])}
    assert set(ds.data_vars) == set(expected)
    for name, da in ds.data_vars.items():
        units = da.attrs["units"]
        assert units == expected[name].units and " or " not in units, (name, units)
        registry.parse_units(units)  # raises on an unparseable unit
        assert tuple(da.dims) == expected[name].dims, name
    q = generalized(ds, "q")
    assert list(q["coordinate"].values) == list(GENERALIZED_COORDINATES)
    np.testing.assert_array_equal(q.values[:, :3], ds["q_translation"].values)
    np.testing.assert_array_equal(q.values[:, 3:], ds["q_rotation"].values)


def test_generalized_coordinate_names_are_the_dynamics() -> None:
    from papilio.dynamics import COORDINATE_NAMES
    from papilio.outputs import GENERALIZED_COORDINATES, N_TRANSLATIONS

    assert GENERALIZED_COORDINATES == tuple(COORDINATE_NAMES)
    assert all(n.startswith(("x_", "y_", "z_")) for n in COORDINATE_NAMES[:N_TRANSLATIONS])
    assert all(n.startswith("phi_") for n in COORDINATE_NAMES[N_TRANSLATIONS:])


def test_aerodynamic_blow_up_stops_the_run_and_keeps_its_results(tmp_path: Path, capsys,
                                                                 monkeypatch, no_figures) -> None:
    """A model whose loads blow up (here the quasi-steady loads scaled by 1e6 from the second
    flap: a force of ~1e3 N on a 3e-3 N butterfly) stops at the first such step, one line
    naming the bound (1000 weights), exit 2, results up to there on disk."""
    from dataclasses import replace as dc_replace

    from papilio.aero.quasi_steady import QuasiSteadyModel
    from papilio.simulate.loop import FORCE_BOUND_WEIGHTS

    original = QuasiSteadyModel._loads
    period = case_from_mapping(_mapping(1)).period

    def blowing_up(self, time, kinematics):
        loads = original(self, time, kinematics)
        if time < period:
            return loads
        return [dc_replace(ld, force=1e6 * ld.force) for ld in loads]

    monkeypatch.setattr(QuasiSteadyModel, "_loads", blowing_up)
    out = tmp_path / "out"
    assert main(["run", str(_file(tmp_path)), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{FORCE_BOUND_WEIGHTS:g} x the weight" in err[0], err
    ds = open_results(str(out / "results.nc"))
    assert ds.attrs["diverged_at_s"] >= period
    assert 12 <= ds.sizes["time"] < 25  # the first flap kept, the second not finished
