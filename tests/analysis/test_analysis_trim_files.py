"""``papilio trim`` files: the trimmed case flies the orbit from its saved state."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from case_texts import QUASI_STEADY_FREE_FLIGHT
from papilio.analysis.orbit import PeriodicOrbit
from papilio.analysis.periodic import body_state
from papilio.analysis.trim import find_periodic_orbit
from papilio.cli import main
from papilio.errors import ConfigError
from papilio.io.case import load_case
from papilio.outputs import generalized
from papilio.simulate import Simulation

CASES = Path(__file__).resolve().parents[2] / "cases"


@pytest.fixture(scope="module")
def case_file(tmp_path_factory) -> Path:
    p = tmp_path_factory.mktemp("trim") / "qs_free.toml"
    p.write_text(QUASI_STEADY_FREE_FLIGHT)
    return p


@pytest.fixture(scope="module")
def beta_trim(case_file: Path):
    """One iteration of the search over beta.C0 (three tests start from it; computed once)."""
    return find_periodic_orbit(load_case(case_file), ("beta.C0",), max_iterations=1)


def test_trimmed_case_reproduces_the_orbit_period(case_file: Path, tmp_path: Path) -> None:
    case = load_case(case_file)
    res = find_periodic_orbit(case, ("beta.C0", "theta_a.C0"), max_iterations=1)
    orbit = PeriodicOrbit.from_trim(res)
    files = orbit.save(tmp_path / "orbit", source=case_file)
    rec = json.loads(files["record"].read_text())
    for key in ("residual_norm", "iterations", "parameters", "initial_state", "cost_J",
                "energy_loss_J"):
        assert key in rec
    assert set(rec["parameters"]) == {"beta.C0", "theta_a.C0"}
    # papilio run of trimmed.toml: its first period is the map's flight, bit for bit
    trimmed = load_case(files["case"])
    ds = Simulation(trimmed.with_flaps(1)).run().dataset
    end = body_state(generalized(ds, "q").values[-1], generalized(ds, "qd").values[-1])
    expected = res.pmap(res.x0, res.p0)
    np.testing.assert_array_equal(end, expected)
    start = body_state(generalized(ds, "q").values[0], generalized(ds, "qd").values[0])
    np.testing.assert_array_equal(start, res.x0)
    back = PeriodicOrbit.load(tmp_path / "orbit")
    np.testing.assert_array_equal(back.x0, res.x0)
    np.testing.assert_allclose(back.p0, res.p0, rtol=0, atol=0)
    assert back.parameter_names == ("beta.C0", "theta_a.C0")


def test_warmed_trim_saves_the_warmed_state(case_file: Path, tmp_path: Path) -> None:
    """``warmup = 1``: the saved orbit starts after the warm-up, and ``papilio run`` of the
    trimmed case flies the measured period bit for bit (the warm-up's own flight is the
    re-based map's, by hand)."""
    case = load_case(case_file)
    res = find_periodic_orbit(case, ("beta.C0",), max_iterations=1, warmup=1,
                              wake_updates=0)
    by_hand = res.pmap.inner.rebased(res.x0, res.p0)
    np.testing.assert_array_equal(res.pmap(res.x0, res.p0), by_hand(res.x0, res.p0))
    files = PeriodicOrbit.from_trim(res).save(tmp_path / "warm", source=case_file)
    trimmed = load_case(files["case"])
    ds = Simulation(trimmed.with_flaps(1)).run().dataset
    end = body_state(generalized(ds, "q").values[-1], generalized(ds, "qd").values[-1])
    np.testing.assert_array_equal(end, by_hand(res.x0, res.p0))
    # the saved start is one period later than the frozen map's base
    assert ds["time"].values[0] == pytest.approx(res.pmap.inner.base.loop.t + case.period,
                                                 abs=1e-12)
    code = main(["trim", str(case_file), "--out", str(tmp_path / "never"),
                 "--warmup-periods", "-1"])
    assert code == 2 and not (tmp_path / "never").exists()


def test_trim_cli_bad_input_leaves_nothing(case_file: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "never"
    code = main(["trim", str(case_file), "--out", str(out), "--parameters", "beta.C7"])
    assert code == 2 and not out.exists()
    assert "beta.C7" in capsys.readouterr().err
    code = main(["trim", str(case_file), "--out", str(out), "--workers", "0"])
    assert code == 2 and not out.exists()
    bad = tmp_path / "bad.json"
    bad.write_text('{"initial_state": {"theta_t": 0.1}}')
    code = main(["trim", str(case_file), "--out", str(out), "--start-from", str(bad)])
    assert code == 2 and not out.exists()
    assert "--start-from" in capsys.readouterr().err


def test_trim_starts_from_another_orbits_record(case_file: Path, tmp_path: Path,
                                                beta_trim) -> None:
    """``--start-from``: the search's start is the record's body state (y_t a gauge)."""
    case = load_case(case_file)
    res = beta_trim
    start = dict(zip(res.pmap.state_names, map(float, res.x0 + 0.01 * res.pmap.scales),
                     strict=True))
    rec = tmp_path / "start.json"
    rec.write_text(json.dumps({"initial_state": start}))
    out = tmp_path / "from"
    main(["trim", str(case_file), "--out", str(out), "--start-from", str(rec),
          "--parameters", "beta.C0", "--max-iterations", "1", "--workers", "1", "--quiet"])
    hist = json.loads((out / "trim.json").read_text())
    again = find_periodic_orbit(case, ("beta.C0",), x_start=list(start.values()),
                                max_iterations=1)
    assert hist["initial_state"] == dict(zip(res.pmap.state_names, map(float, again.x0),
                                             strict=True))


def test_stability_cli_keys_and_files(case_file: Path, tmp_path: Path, capsys,
                                     beta_trim) -> None:
    """``papilio stability`` prints exactly the issue's keys; the monodromy is consistent."""
    res = beta_trim
    PeriodicOrbit.from_trim(res).save(tmp_path / "orbit", source=case_file)
    out = tmp_path / "stab"
    code = main(["stability", str(tmp_path / "orbit"), "--out", str(out), "--json",
                 "--workers", "1", "--steps", "0.1,0.3", "--periods", "2", "--quiet"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == ["state_names", "monodromy", "multipliers", "max_abs", "step_study",
                          "nonlinear_check"]
    assert list(data["step_study"]) == ["steps", "max_abs"]
    assert list(data["nonlinear_check"]) == ["predicted_growth", "simulated_growth"]
    A = np.array(data["monodromy"])
    lam = np.array(data["multipliers"])
    assert A.shape == (5, 5) and lam.shape == (5, 2)
    assert data["max_abs"] == pytest.approx(np.max(np.abs(np.linalg.eigvals(A))), rel=1e-12)
    # quasi-steady: no memory of the height, so y_t is an exact gauge: multiplier 1
    assert np.min(np.abs(np.hypot(lam[:, 0], lam[:, 1]) - 1.0)) < 1e-6
    np.testing.assert_allclose(A[:, 0], np.eye(5)[:, 0], atol=1e-6)
    for name in ("stability.json", "stability_details.json", "multipliers.png", "flights.png"):
        assert (out / name).is_file()


def test_resampled_orbit_start_keeps_the_body_state(case_file: Path, tmp_path: Path,
                                                     capsys, beta_trim) -> None:
    """``papilio trim --steps-per-flap``: a trimmed quasi-steady case re-sampled at another
    time step starts from the saved body state; the trimmed case written has the new step."""
    from dataclasses import replace

    from papilio.analysis.trim import resampled
    from papilio.simulate.checkpoint import SimulationState

    res = beta_trim
    files = PeriodicOrbit.from_trim(res).save(tmp_path / "orbit", source=case_file)
    trimmed = load_case(files["case"])
    saved = SimulationState.load(trimmed.free_flight.initial_state)
    new, base = resampled(trimmed, 80)
    assert new.time.steps_per_flap == 80 and new.free_flight.initial_state is None
    free = list(base.loop.free)
    np.testing.assert_array_equal(base.loop.q[free], saved.loop.q[free])
    np.testing.assert_array_equal(base.loop.qd[free], saved.loop.qd[free])
    assert base.loop.stale
    same, none = resampled(trimmed, trimmed.time.steps_per_flap)
    assert none is None and same.time == trimmed.time
    out = tmp_path / "r80"
    assert main(["trim", str(files["case"]), "--out", str(out), "--steps-per-flap", "80",
                 "--parameters", "beta.C0", "--max-iterations", "1", "--workers", "1",
                 "--quiet", "--json"]) in (0, 1)
    capsys.readouterr()
    assert load_case(out / "trimmed.toml").time.steps_per_flap == 80
    lattice = replace(trimmed, aerodynamics=replace(trimmed.aerodynamics, model="vlm"))
    with pytest.raises(ConfigError, match="quasi-steady"):
        resampled(lattice, 80)
    assert main(["trim", str(files["case"]), "--out", str(tmp_path / "no"),
                 "--steps-per-flap", "0"]) == 2
    assert "steps-per-flap" in capsys.readouterr().err


def test_rigid_record_starts_a_passive_search(tmp_path: Path) -> None:
    """``--start-from`` a rigid wing's record into a passive case: the feathering states are
    NaN (the base state's); a record lacking a body state is refused."""
    from dataclasses import replace

    from papilio.commands.trim import _start_state, _with_feathering

    case = _with_feathering(load_case(CASES / "yokoyama2013_periodic_no_wake.toml"), "passive")
    assert case.wings.passive and case.free_flight.initial_state is None
    rec = json.loads((CASES / "yokoyama2013_periodic_no_wake.json").read_text())
    path = tmp_path / "rigid.json"
    path.write_text(json.dumps({"initial_state": rec["initial_state"]}))
    x = _start_state(str(path), case)
    assert np.all(np.isnan(x[-2:])) and np.all(np.isfinite(x[:-2]))
    assert x[:5] == [rec["initial_state"][n] for n in ("y_t", "theta_t", "xdot_t", "ydot_t",
                                                       "thetadot_t")]
    del rec["initial_state"]["theta_t"]
    path.write_text(json.dumps({"initial_state": rec["initial_state"]}))
    with pytest.raises(ConfigError, match="theta_t"):
        _start_state(str(path), case)
    rigid = replace(case, wings=replace(case.wings, feathering="prescribed"))
    assert _with_feathering(rigid, "prescribed") is rigid


def test_trimmed_case_keeps_passive_wings(tmp_path: Path) -> None:
    """The trimmed case of a passive search flies passive wings (``--feathering passive`` on
    a rigid source case)."""
    import shutil

    from papilio.analysis.orbit import write_trimmed_case

    orbit = PeriodicOrbit.load(CASES / "yokoyama2013_periodic_passive_no_wake.toml")
    shutil.copyfile(CASES / "yokoyama2013_periodic_passive_no_wake.npz", tmp_path / "s.npz")
    out = write_trimmed_case(orbit.case, tmp_path / "t.toml", "s.npz",
                             CASES / "yokoyama2013_periodic_no_wake.toml")
    written = load_case(out)
    assert written.wings.passive
    assert written.wings.torsion_stiffness == orbit.case.wings.torsion_stiffness == 8.0e-4
