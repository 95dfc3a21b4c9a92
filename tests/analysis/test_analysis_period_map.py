"""The once-per-period map of a free flight: the flight of ``papilio run``; parallel = serial."""

from __future__ import annotations

import numpy as np
import pytest

from papilio.analysis.flights import FlightPool
from papilio.analysis.periodic import BODY_STATE_NAMES, PeriodMap, body_state, release_state
from papilio.errors import ConfigError
from papilio.io.case import case_from_mapping
from papilio.outputs import generalized
from papilio.simulate import Simulation

CASE = {
    "mode": "free_flight",
    "animal": {"preset": "parantica_sita_b"},
    "flow": {"speed_m_s": 1.6},
    "thorax": {"trajectory": "yokoyama2013_default", "pitch_deg": 20.0},
    "aerodynamics": {"model": "quasi_steady", "n_span": 4},
    "time": {"flaps": 1, "steps_per_flap": 40},
    "free_flight": {"prescribed_flaps": 1},
}


@pytest.fixture(scope="module")
def case():
    return case_from_mapping(CASE)


@pytest.fixture(scope="module")
def pmap(case):
    return PeriodMap(case, release_state(case), ["beta.C0", "theta_a.C0"])


def test_period_map_is_the_free_flight(case, pmap) -> None:
    """f(x0, p0) is the end of the case's own free flap (same numbers, bit for bit)."""
    assert pmap.state_names == BODY_STATE_NAMES
    ds = Simulation(case).run().dataset
    expected = body_state(generalized(ds, "q").values[-1], generalized(ds, "qd").values[-1])
    np.testing.assert_array_equal(pmap(pmap.x0, pmap.p0), expected)
    i0 = int(np.argmin(np.abs(ds["time"].values)))
    q, qd = generalized(ds, "q").values, generalized(ds, "qd").values
    np.testing.assert_array_equal(pmap.x0, body_state(q[i0], qd[i0]))


def test_period_map_parameters_and_state_enter(case, pmap) -> None:
    """A changed parameter changes the joints' motion; a changed state the start."""
    base = pmap(pmap.x0, pmap.p0)
    moved = pmap(pmap.x0, pmap.p0 + np.array([0.02, 0.0]))
    assert np.max(np.abs(moved - base)) > 1e-4
    x = pmap.x0.copy()
    x[1] += 0.01
    st = pmap.state_at(x, pmap.p0)
    assert st.q[4] == pytest.approx(pmap.x0[1] + 0.01, abs=0)
    kin = pmap.kinematics(pmap.p0 + np.array([0.02, -0.01]))
    assert kin.beta.mean == pytest.approx(case.kinematics.beta.mean + 0.02, abs=1e-15)
    assert kin.theta_a.mean == pytest.approx(case.kinematics.theta_a.mean - 0.01, abs=1e-15)


# CI's slow step: a process pool of workers that import the simulation (the toy system's
# serial-equals-parallel test, tests/analysis/test_analysis_orbit_toys.py, stays in the default run)
@pytest.mark.slow
def test_period_map_serial_and_parallel_identical(pmap) -> None:
    rng = np.random.default_rng(3)
    pts = [(pmap.x0 + 0.1 * pmap.scales * rng.standard_normal(5),
            pmap.p0 + 0.005 * rng.standard_normal(2)) for _ in range(3)]
    serial = FlightPool(workers=1).fly_many(pmap, pts)
    with FlightPool(workers=2) as pool:
        parallel = pool.fly_many(pmap, pts)
    for a, b in zip(serial, parallel, strict=True):
        np.testing.assert_array_equal(a.state, b.state)
        assert a.energy_loss == b.energy_loss


def test_period_map_energy_loss_is_the_air_work(pmap) -> None:
    """E_loss = W_joints - dE equals the work the aerodynamic forces take from the body.

    Energy balance of M qdd + h = tau_air + tau_cont: dE/dt = (tau_air + tau_cont) . qd, so
    W_joints - dE = -int tau_air . qd dt, up to the time discretization (trapezoidal rule on
    40 steps per flap: a few per cent).
    """
    sim = pmap.simulation(pmap.x0, pmap.p0)
    sim.run()
    recs = sim.loop.records
    from papilio.analysis.periodic import energy_loss

    t = np.array([r.t for r in recs])
    pa = np.array([np.dot(r.tau_air, r.qd) for r in recs])
    air = -float(np.sum(0.5 * (pa[1:] + pa[:-1]) * np.diff(t)))
    assert energy_loss(sim, recs) == pytest.approx(air, rel=0.05)
    assert air > 0


def test_period_map_refuses_bad_input(case) -> None:
    base = release_state(case)
    with pytest.raises(ConfigError, match="beta.C9"):
        PeriodMap(case, base, ["beta.C9"])
    pm = PeriodMap(case, base)
    with pytest.raises(ValueError, match="shape"):
        pm.state_at(np.zeros(3), pm.p0)


def test_period_map_with_passive_feathering() -> None:
    """Passive wings add the feathering angle and rate to the body state."""
    # the explicit AB2 step must resolve the torsion spring (68 Hz in vacuum): 200 steps
    data = {**CASE, "wings": {"feathering": "passive"},
            "time": {"flaps": 1, "steps_per_flap": 200}}
    case = case_from_mapping(data)
    pm = PeriodMap(case, release_state(case))
    assert pm.state_names[-2:] == ("theta_w", "thetadot_w")
    fl = pm.fly(pm.x0, trajectory=True)
    assert fl.diverged is None
    x = pm.x0.copy()
    x[5] += 0.01
    st = pm.state_at(x, pm.p0)
    assert st.q[14] == pytest.approx(pm.x0[5] + 0.01) and st.q[11] == -st.q[14]
    # the feathering moved off the prescribed angle (it is free)
    ds = Simulation(case.with_flaps(1)).run().dataset
    from papilio.simulate.motion import PrescribedMotion

    motion = PrescribedMotion(case.kinematics, case.thorax)
    t_end = float(ds["time"].values[-1])
    assert abs(generalized(ds, "q").values[-1, 14] - motion.evaluate(t_end)[0][14]) > 1e-4


LATTICE = {**CASE, "aerodynamics": {"model": "vlm", "wake": "none", "n_chord": 2, "n_span": 4},
           "time": {"flaps": 1, "steps_per_flap": 100}}


def test_flown_clearance_of_passive_wings_on_a_lattice() -> None:
    """Rigid wings: the clearance over a flight's own records equals the kinematics' (the
    joints are prescribed; an independent path through the flown states). Passive wings:
    each flight records its clearance, which the kinematics' target feathering does not
    give."""
    from papilio.analysis.periodic import _wing_grids, sagittal_clearance_at

    rigid = case_from_mapping(LATTICE)
    pm = PeriodMap(rigid, release_state(rigid))
    assert not pm.flown_clearance
    assert pm.fly(pm.x0).clearance == float("inf")
    sim = pm.simulation(pm.x0, pm.p0)
    sim.run()
    recs = sim.loop.records[:-1]  # one period of instants, as the kinematic scan samples it
    flown = min(sagittal_clearance_at(sim.system, _wing_grids(sim), r.q, r.qd) for r in recs)
    assert flown == pytest.approx(pm.sagittal_clearance(pm.p0), rel=1e-9, abs=1e-12)

    passive = case_from_mapping({**LATTICE, "wings": {"feathering": "passive"}})
    pp = PeriodMap(passive, release_state(passive))
    assert pp.flown_clearance
    fl = pp.fly(pp.x0)
    assert fl.diverged is None and np.isfinite(fl.clearance)
    assert abs(fl.clearance - pp.sagittal_clearance(pp.p0)) > 1e-6  # the wing twists
