"""The sweep runner: serial = distributed, resume after a kill, failing points, validation."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from papilio.cli import main as cli
from papilio.errors import ConfigError
from papilio.studies import load_study, run_study

ROOT = Path(__file__).resolve().parents[2]

BASE = """
mode = "attitude_prescribed"
[animal]
preset = "kallima_inachus"
[flow]
density_kg_m3 = 1.225
[thorax]
trajectory = "body_rotation"
initial_velocity_m_s = [0.0, 0.0]
[aerodynamics]
model = "quasi_steady"
n_span = 4
[time]
flaps = {flaps}
steps_per_flap = 20
[free_flight]
max_displacement_m = 50.0
[output]
checkpoint_every_flaps = 0
vtk_every_steps = 0
"""

STUDY = """
[study]
name = "tiny"
base = "base.toml"
metrics = ["fei2016_flight_mode"]
[[study.axes]]
key = "animal.kinematics.initial_body_angle_deg"
name = "beta_0_deg"
values = [70.0, 90.0]
[[study.axes]]
key = "{second}"
name = "second"
values = {values}
"""


def _study(tmp: Path, flaps: int = 2, second: str = "animal.kinematics.rotational_amplitude_deg",
           values: str = "[25.0, 40.0]") -> Path:
    tmp.mkdir(parents=True, exist_ok=True)
    (tmp / "base.toml").write_text(BASE.format(flaps=flaps))
    (tmp / "study.toml").write_text(STUDY.format(second=second, values=values))
    return tmp / "study.toml"


def _numbers(ds: xr.Dataset) -> dict[str, np.ndarray]:
    return {k: ds[k].values for k in ds.data_vars
            if ds[k].dtype.kind == "f" and k != "point_wall_s"}


# CI's slow step: starting a LocalCluster and its two worker processes (each importing the
# simulation) is most of this test and a third of this file's time
@pytest.mark.slow
def test_two_worker_cluster_equals_serial(tmp_path: Path) -> None:
    """Same points on a 2-process LocalCluster and in this process: bit-identical numbers."""
    study = load_study(_study(tmp_path / "s", values="[25.0]"))
    serial = run_study(study, tmp_path / "serial", workers=0)
    dist = run_study(study, tmp_path / "dist", workers=2)
    a, b = _numbers(serial.dataset), _numbers(dist.dataset)
    assert set(a) == set(b) and "cycle_dx_m" in a and "mean_lift_N" in a
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    assert (serial.dataset["flight_mode"].values == dist.dataset["flight_mode"].values).all()
    assert sorted(dist.computed) == [0, 1]
    # one dimension per axis, units from the keys
    assert serial.dataset["cycle_dx_m"].dims == ("beta_0_deg", "second")
    assert serial.dataset["cycle_dx_m"].attrs["units"] == "m"
    assert serial.dataset["beta_0_deg"].attrs["units"] == "deg"
    on_disk = xr.open_dataset(tmp_path / "dist" / "study.nc")
    np.testing.assert_array_equal(on_disk["cycle_dz_up_m"].values, b["cycle_dz_up_m"])


# CI's slow step: a CLI sweep in a subprocess (the whole import) killed and resumed; the
# Ctrl-C resume below stays in the default run
@pytest.mark.slow
def test_killed_sweep_resumes_without_recomputing(tmp_path: Path) -> None:
    """SIGKILL a serial CLI sweep after its first point; --resume keeps that point's files and
    computes only the others, giving the numbers of an uninterrupted sweep."""
    path = _study(tmp_path / "s", flaps=4)  # a point takes ~0.3 s: the kill lands in time
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen([sys.executable, "-m", "papilio.cli", "sweep", str(path), "--out",
                             str(out), "--workers", "0", "--quiet"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = out / "points" / "p0000" / "result.json"
    try:
        while not first.exists() and proc.poll() is None:
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    assert first.exists()
    stat = first.stat()
    study = load_study(path)
    with pytest.raises(ConfigError, match="--resume"):
        run_study(study, out, workers=0)  # a used folder is not overwritten without --resume
    resumed = run_study(study, out, workers=0, resume=True)
    assert 0 not in resumed.computed and len(resumed.computed) >= 1
    assert first.stat().st_mtime_ns == stat.st_mtime_ns  # not rewritten
    fresh = run_study(study, tmp_path / "fresh", workers=0)
    for k, val in _numbers(fresh.dataset).items():
        np.testing.assert_array_equal(val, resumed.dataset[k].values, err_msg=k)


def test_interrupted_sweep_saves_finished_points(tmp_path: Path) -> None:
    """Ctrl-C (KeyboardInterrupt) after two points: both are saved, study.nc lists them."""
    study = load_study(_study(tmp_path / "s"))

    def stop(done: int, total: int, outcome: object) -> None:
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(study, tmp_path / "out", workers=0, progress=stop)
    ds = xr.open_dataset(tmp_path / "out" / "study.nc")
    assert sorted(ds["status"].values.ravel().tolist()) == ["not_run", "not_run", "ok", "ok"]
    resumed = run_study(study, tmp_path / "out", workers=0, resume=True)
    assert sorted(resumed.computed) == [2, 3]


def test_failing_point_is_recorded_and_the_rest_finish(tmp_path: Path, capsys) -> None:
    """A point whose run diverges (displacement limit 1e-5 m) is recorded with its error; the
    other points finish; the CLI exits with 2 and --json lists the error."""
    path = _study(tmp_path / "s", second="free_flight.max_displacement_m",
                  values="[1e-5, 50.0]")
    out = tmp_path / "out"
    code = cli(["sweep", str(path), "--out", str(out), "--workers", "0", "--json", "--quiet"])
    assert code == 2
    pts = json.loads(capsys.readouterr().out)["points"]
    assert len(pts) == 4
    bad = [p for p in pts if p["parameters"]["second"] == 1e-5]
    good = [p for p in pts if p["parameters"]["second"] == 50.0]
    assert all(p["results"]["status"] == "error" for p in bad)
    assert all("DivergenceError" in p["results"]["error"] for p in bad)
    assert all("flight_mode" in p["results"] for p in good)
    ds = xr.open_dataset(out / "study.nc")
    assert (ds["status"].sel(second=1e-5).values == "error").all()
    assert np.isnan(ds["cycle_dx_m"].sel(second=1e-5).values).all()
    assert np.isfinite(ds["cycle_dx_m"].sel(second=50.0).values).all()
    rec = json.loads((out / "points" / "p0000" / "result.json").read_text())
    assert "Traceback" in rec["traceback"]
    # the run's results up to the divergence come back with the error
    assert rec["results"]["mode"] == "attitude_prescribed" and "diverged_at_s" in rec["results"]
    assert (out / "points" / "p0000" / "results.nc").exists()


def test_bad_study_is_refused_before_anything_runs(tmp_path: Path, capsys) -> None:
    """A key the case does not know fails at load with one line naming it; no folder."""
    path = _study(tmp_path / "s", second="animal.kinematics.rotation_amplitude_deg")
    out = tmp_path / "out"
    code = cli(["sweep", str(path), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err
    assert "rotation_amplitude_deg" in err and "study point 0" in err
    assert not out.exists()
    bad = "[study]\nbase = 'base.toml'\ngrid = 'diagonal'\n"
    (tmp_path / "s" / "study.toml").write_text(bad)
    with pytest.raises(ConfigError, match="study.grid = 'diagonal'"):
        load_study(tmp_path / "s" / "study.toml")


def test_resume_refuses_another_study(tmp_path: Path) -> None:
    study = load_study(_study(tmp_path / "a"))
    run_study(study, tmp_path / "out", workers=0)
    other = load_study(_study(tmp_path / "b", values="[25.0, 30.0]"))
    with pytest.raises(ConfigError, match="another study"):
        run_study(other, tmp_path / "out", workers=0, resume=True)


def test_listed_points(tmp_path: Path) -> None:
    """grid = 'points': one 'point' dimension, a key a point leaves alone is NaN (the base)."""
    _study(tmp_path)
    (tmp_path / "pts.toml").write_text("""
[study]
base = "base.toml"
grid = "points"
[[study.points]]
label = "base"
[[study.points]]
label = "heavy"
set = { "animal.morphology.abdomen.mass_kg" = 3.0e-4 }
""")
    sweep = run_study(load_study(tmp_path / "pts.toml"), tmp_path / "out", workers=0)
    ds = sweep.dataset
    assert ds["label"].values.tolist() == ["base", "heavy"]
    assert np.isnan(ds["abdomen_mass_kg"].values[0]) and ds["abdomen_mass_kg"].values[1] == 3.0e-4
    assert ds["abdomen_mass_kg"].attrs["units"] == "kg"
    w = ds["weight_N"].values
    assert w[1] - w[0] == pytest.approx((3.0e-4 - 1.8286e-4) * 9.80665, rel=1e-9)


def test_ofat_grid_and_list_values(tmp_path: Path) -> None:
    """grid = 'ofat': each axis alone, the others at the base; list values (Fourier
    amplitudes) reach the case as lists."""
    _study(tmp_path)
    (tmp_path / "ofat.toml").write_text("""
[study]
base = "base.toml"
grid = "ofat"
[[study.axes]]
key = "animal.kinematics.initial_body_angle_deg"
values = [70.0, 80.0, 90.0]
[[study.axes]]
key = "animal.kinematics.rotational_amplitude_deg"
values = [25.0, 30.0]
""")
    study = load_study(tmp_path / "ofat.toml")
    assert [p.parameters for p in study.points] == [
        {"initial_body_angle_deg": 70.0}, {"initial_body_angle_deg": 80.0},
        {"initial_body_angle_deg": 90.0}, {"rotational_amplitude_deg": 25.0},
        {"rotational_amplitude_deg": 30.0}]
    moth = load_study(ROOT / "cases" / "smith1996_wake_models.toml")
    m = moth.point_mapping(moth.points[2])
    assert m["animal"]["kinematics"]["theta"]["amplitudes_deg"] == [35.0, 0.0]


def test_smith1996_correlations_of_known_histories() -> None:
    """Pearson coefficients against the first point: itself 1, its negative -1, a quarter
    period shift of a sine over the full stroke 0."""
    from papilio.studies.metrics import smith1996_correlations

    t = np.arange(40) / 40
    s = np.sin(2 * np.pi * t)

    def rec(v: np.ndarray) -> dict:
        return {"status": "ok", "results": {"vertical_force_history_N": v.tolist(),
                                            "horizontal_force_history_N": v.tolist()}}

    c = smith1996_correlations(None, [rec(s), rec(-2 * s), rec(np.cos(2 * np.pi * t)), None])
    assert c["corr_vertical_full_stroke"][0] == pytest.approx(1.0)
    assert c["corr_vertical_downstroke"][1] == pytest.approx(-1.0)
    assert c["corr_horizontal_full_stroke"][2] == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(c["corr_vertical_upstroke"][3])


# a study run (the shipped 27-point study and the function's own 27 flights, the suite's
# heaviest studies test): CI's second step; the default suite keeps the same runner path on
# a small case in test_flyer_sensitivity_runs_on_the_study_runner
@pytest.mark.slow
def test_li2025_sensitivity_study_matches_the_flyer_function(tmp_path: Path) -> None:
    """The shipped one-factor-at-a-time study through the runner gives the factors of
    papilio.studies.flyer_sensitivity.lift_sensitivity, what papilio flyer --sensitivity
    runs (same grids: 9 values each), to rounding."""
    from papilio.studies.flyer_sensitivity import lift_sensitivity

    sweep = run_study(load_study(ROOT / "cases" / "li2025_lift_sensitivity.toml"),
                      tmp_path / "out", workers=0)
    got = sweep.dataset["lift_sensitivity_factor"].values
    ref = lift_sensitivity(n_points=9)
    expect = np.concatenate([ref.factor[k] for k in ("frequency_hz", "flapping_amplitude_deg",
                                                     "pitch_amplitude_deg")])
    # the amplitude axis is given as rocker scales rounded to 5 digits
    np.testing.assert_allclose(got, expect, rtol=1e-4, atol=1e-4)


# CI's slow step: 36 flyer runs (the in-memory study, the reference runs and the CLI twice)
@pytest.mark.slow
def test_flyer_sensitivity_runs_on_the_study_runner(tmp_path: Path, capsys) -> None:
    """papilio flyer --sensitivity is an in-memory ofat study (runner flyer) on the command
    line's case: its mean lifts equal one simulate_flyer per sensitivity_point exactly (the same
    runs), its factors are sensitivity_factors of those lifts, and --out keeps the sweep's
    dataset (one point per value, the factors as study.nc variables)."""
    from papilio.mechanism.flyer import (
        config_from_dict,
        sensitivity_base,
        sensitivity_factors,
        sensitivity_grid,
        sensitivity_point,
        simulate_flyer,
    )
    from papilio.studies.flyer_sensitivity import lift_sensitivity, lift_sensitivity_study

    small = config_from_dict({"run": {"steps_per_cycle": 16}, "wing": {"n_span": 4}})
    study = lift_sensitivity_study(small, n_points=3)
    assert (study.runner, study.grid, len(study.points)) == ("flyer", "ofat", 9)
    sens = lift_sensitivity(small, n_points=3, dataset=tmp_path / "s.nc")
    grids = sensitivity_grid(3)
    lifts = {name: [simulate_flyer(sensitivity_point(sensitivity_base(small), name, float(x))
                                   ).mean_lift for x in xs] for name, xs in grids.items()}
    ref = sensitivity_factors(grids, lifts)
    for name in grids:
        np.testing.assert_array_equal(sens.lift[name], lifts[name])
        np.testing.assert_array_equal(sens.factor[name], ref.factor[name])
        np.testing.assert_array_equal(sens.parameters[name], grids[name])
    ds = xr.open_dataset(tmp_path / "s.nc")
    np.testing.assert_allclose(ds["lift_sensitivity_factor"].values,
                               np.concatenate([ref.factor[k] for k in grids]), rtol=1e-12)
    ds.close()
    case = tmp_path / "small.toml"
    case.write_text('[run]\nsteps_per_cycle = 16\n[wing]\nn_span = 4\n')
    # twice into the same folder: a repeated command replaces its files
    for _ in range(2):
        assert cli(["flyer", str(case), "--sensitivity", "--json", "--out",
                    str(tmp_path / "o")]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    # the CLI's grid is 9 values per parameter; its first frequency point is the base at 2 Hz
    f = out["lift_sensitivity"]["frequency_hz"]
    assert f["values"][0] == 2.0
    assert f["mean_lift_N"][0] == simulate_flyer(sensitivity_point(
        sensitivity_base(small), "frequency_hz", 2.0)).mean_lift
    assert (tmp_path / "o" / "flyer_lift_sensitivity.nc").exists()


def test_text_lists_and_empty_lists_in_the_study_dataset(tmp_path: Path) -> None:
    """A result that is a list of texts (a run's intersection warnings) on one point and an
    empty list on another (the quasi-steady model checks none) becomes one text per point, not
    a number (the Smith et al. 1996 sweep failed writing study.nc on that mix); numeric lists
    keep their own dimension."""
    from papilio.studies.store import build_study_dataset

    _study(tmp_path)
    (tmp_path / "pts.toml").write_text("""
[study]
base = "base.toml"
grid = "points"
[[study.points]]
label = "a"
[[study.points]]
label = "b"
""")
    study = load_study(tmp_path / "pts.toml")
    recs = [{"status": "ok", "results": {"intersections": ["x crosses y", "y crosses z"],
                                         "history_N": [1.0, 2.0]}},
            {"status": "ok", "results": {"intersections": [], "history_N": [3.0]}}]
    ds = build_study_dataset(study, recs)
    assert ds["intersections"].values.tolist() == ["x crosses y; y crosses z", ""]
    np.testing.assert_array_equal(ds["history_N"].values, [[1.0, 2.0], [3.0, np.nan]])
    recs.reverse()  # the empty list first: the kind is still found from the other point
    ds = build_study_dataset(study, recs)
    assert ds["intersections"].values.tolist() == ["", "x crosses y; y crosses z"]
