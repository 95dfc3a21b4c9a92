"""Crossing plates and bodies: geometry against hand-made configurations, and the presets."""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

from papilio.errors import ConfigError
from papilio.io.case import case_from_mapping
from papilio.simulate import Simulation
from papilio.simulate.intersection import (
    SAGITTAL_PLANE,
    IntersectionWarning,
    outline,
    plate_crossing_depth,
    sagittal_crossing,
    spheroid_penetration,
)

CASES = Path(__file__).resolve().parents[2] / "cases"


def square(centre, e1, e2, half=1.0, n=4):
    """A flat square node grid (n+1, n+1, 3) spanned by unit vectors e1, e2."""
    s = np.linspace(-half, half, n + 1)
    return (np.asarray(centre, float) + s[:, None, None] * np.asarray(e1, float)
            + s[None, :, None] * np.asarray(e2, float))


X, Y, Z = np.eye(3)


def test_outline_of_a_grid_is_its_boundary() -> None:
    grid = square((0, 0, 0), X, Y, n=3)
    ring = outline(grid)
    assert ring.shape == (12, 3)  # 4 sides x 3 segments
    assert np.allclose(np.abs(ring[:, :2]).max(axis=1), 1.0)


def test_perpendicular_plates_crossing_by_a_known_depth() -> None:
    # plate B (in the x-z plane) reaches 0.3 below plate A (the x-y plane, |x|,|y| <= 1):
    # its protrusion through A is 0.3; A cuts B's plane across its full width, A's
    # protrusion through B is 1 (half of A on each side): the depth is the larger, 1
    a = square((0, 0, 0), X, Y)
    b = square((0, 0, 0.7), X, Z)
    assert plate_crossing_depth(a, b) == pytest.approx(1.0, abs=1e-12)
    # B offset to the side so that only its lower edge passes through A's corner region
    b2 = square((0, 0.5, 0.7), X, Z)
    assert plate_crossing_depth(a, b2) == pytest.approx(max(0.3, 0.5), abs=1e-12)


def test_plates_that_do_not_touch_or_only_touch() -> None:
    a = square((0, 0, 0), X, Y)
    assert plate_crossing_depth(a, square((0, 0, 1.5), X, Z)) == 0.0  # above A
    assert plate_crossing_depth(a, square((3.0, 0, 0.5), X, Z)) == 0.0  # beside A
    assert plate_crossing_depth(a, square((0.5, 0.5, 0), X, Y)) == 0.0  # coplanar overlap
    assert plate_crossing_depth(a, square((0, 0, 1e-3), X, Y)) == 0.0  # parallel


def test_spheroid_penetration_on_the_equator_is_exact() -> None:
    nodes = np.array([[0.0, 0.7, 0.0], [0.0, 2.0, 0.0], [3.0, 0.0, 0.0]])
    depth = spheroid_penetration(nodes, np.zeros(3), X, semi_length=2.0, semi_width=1.0)
    assert depth == pytest.approx(0.3, abs=1e-12)
    assert spheroid_penetration(nodes[1:], np.zeros(3), X, 2.0, 1.0) == 0.0


def test_sagittal_crossing_of_a_hand_made_plate() -> None:
    # a plate in z = 0, 0 <= y <= 2, its joint at y = 2, one corner pulled to y = -0.4: 0.4
    # past the plane y = 0 from the joint's side; the mirror plate gives the same; a plate at
    # y >= 0.5 gives 0
    plate = square((0, 1.0, 0), X, Y, half=1.0)
    plate[-1, 0, 1] = -0.4
    joint = np.array([0.0, 2.0, 0.0])
    assert sagittal_crossing(plate, joint, np.zeros(3), Y) == pytest.approx(0.4, abs=1e-12)
    mirror = plate * np.array([1.0, -1.0, 1.0])
    assert sagittal_crossing(mirror, -joint, np.zeros(3), Y) == pytest.approx(0.4, abs=1e-12)
    clear = square((0, 1.5, 0), X, Y, half=1.0)
    assert sagittal_crossing(clear, joint, np.zeros(3), Y) == 0.0
    # coplanar mirror plates overlapping at the corner: the crossing depth counts them as
    # touching (the wings may overlap at the top of the stroke), the sagittal test does not
    assert plate_crossing_depth(plate, mirror) == 0.0


#: Individual B's observed mean lead-lag (Yokoyama et al. 2013 Sec. III C), which the tethered
#: presets had before: the root trailing edges passed the sagittal plane.
OLD_ETA = {"mean_rad": -0.091}


def test_the_old_tethered_lead_lag_is_reported() -> None:
    data = tomllib.loads((CASES / "yokoyama2013_tethered.toml").read_text())
    data["animal"]["kinematics"] = {"eta": OLD_ETA}
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        sim = Simulation(case_from_mapping(data))
    sag = {r.pair[0]: r for r in sim.intersections if r.pair[1] == SAGITTAL_PLANE}
    assert set(sag) == {"wing_left", "wing_right"}
    # measured with an independent lab-frame scan (lateral coordinate of the root trailing
    # edge): 0.73 mm at 0.30 T in the downstroke, 1.02 mm at 0.70 T in the upstroke
    for rep in sag.values():
        assert rep.depth == pytest.approx(1.02e-3, abs=0.05e-3)
        assert 0.65 < rep.time / sim.case.period < 0.75
        assert "sagittal plane" in rep.message()


def _case(path: str, theta: dict | None = None, joints: dict | None = None,
          policy: str | None = None):
    data = tomllib.loads((CASES / path).read_text())
    if theta is not None:
        data["animal"]["kinematics"] = {"theta": theta}
    if joints is not None:
        data["animal"]["morphology"] = {"joints": joints}
    if policy is not None:
        data["aerodynamics"]["intersections"] = policy
    return case_from_mapping(data)


#: The feathering law and wing joints before the intersection check (leading edge down in the
#: downstroke, dorsolateral roots): the wings crossed by 6.7 mm of the sagittal plane.
OLD_THETA = {"mean_deg": 0.0, "amplitudes_deg": [30.0, 0.0], "phases_deg": [90.0, 0.0]}
OLD_JOINTS = {"wing_root_x_frac": 0.5, "wing_root_z_frac": -0.5}


def test_the_old_butterfly_kinematics_are_reported() -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sim = Simulation(_case("yokoyama2013_prescribed.toml", OLD_THETA, OLD_JOINTS))
    wing_pairs = [r for r in sim.intersections if r.pair == ("wing_left", "wing_right")]
    assert len(wing_pairs) == 1
    rep = wing_pairs[0]
    # the root trailing edges cross the sagittal plane by 6.7 mm early in the downstroke;
    # measured normal to the other (inclined) wing the depth is of that order
    assert 4e-3 < rep.depth < 12e-3
    assert 0.0 < rep.time / sim.case.period < 0.4
    assert any(issubclass(w.category, IntersectionWarning) for w in caught)
    with pytest.raises(ConfigError, match="aerodynamics.intersections"):
        Simulation(_case("yokoyama2013_prescribed.toml", OLD_THETA, OLD_JOINTS, "error"))


@pytest.mark.parametrize("path", ["yokoyama2013_prescribed.toml",
                                  "yokoyama2013_free_flight.toml"])
def test_the_free_flight_individual_never_crosses(path: str) -> None:
    sim = Simulation(_case(path, policy="error"))
    assert sim.intersections == []


@pytest.mark.parametrize("path", ["yokoyama2013_tethered.toml", "senda2012_tethered.toml"])
def test_tethered_wings_never_cross_each_other(path: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sim = Simulation(_case(path))
    assert not [r for r in sim.intersections if r.pair == ("wing_left", "wing_right")
                or r.pair[1] == SAGITTAL_PLANE]
    # the tethered abdomen (wide swing) may graze a root trailing edge: under a millimetre
    assert all(r.depth < 1e-3 for r in sim.intersections)


def _stroke_raised_in_flight(policy: str, raise_by: float):
    """The lumped-vortex orbit of B (its wings pass 0.05 mm from the mid-plane at the top of
    the stroke) flown 2 periods; at the start of the second the mean flapping angle beta.C0 is
    raised by ``raise_by`` rad, as a controller's input would."""
    from dataclasses import replace

    from papilio.io.case import load_case

    case = load_case(CASES / "yokoyama2013_periodic_no_wake.toml")
    sim = Simulation(case.with_flaps(2))
    # the policy after the start: the orbit's saved state belongs to the case as shipped
    sim.case = replace(sim.case, aerodynamics=replace(sim.case.aerodynamics,
                                                      intersections=policy))
    changed: list[float] = []
    calls: list[float] = []

    def raise_stroke(s: Simulation) -> None:
        calls.append(s.loop.t)
        if len(calls) == 2:  # the second sampling instant: one period after the start
            kin = s.case.kinematics
            vec = kin.pack().copy()
            vec[kin.parameter_names().index("beta.C0")] += raise_by
            changed.append(s.loop.t)
            s.set_joint_kinematics(kin.unpack(vec))

    sim.add_sampler(raise_stroke)
    return sim, changed


def test_a_joint_motion_changed_in_flight_is_checked_for_crossings() -> None:
    # a controller's input is flown without the start's check: the new motion's period is
    # scanned when it is set; +0.05 rad of stroke takes the wings past the mid-plane at the
    # top of the stroke, reported once with the time (after the change) and the depth
    sim, changed = _stroke_raised_in_flight("warn", 0.05)
    assert sim.intersections == []  # the orbit itself: clean
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = sim.run()
    assert len(changed) == 1
    new = [r for r in sim.intersections if r.pair[1] == SAGITTAL_PLANE]
    assert new and all(changed[0] <= r.first_time <= changed[0] + sim.case.period for r in new)
    assert all(r.depth > 0.0 for r in new)
    assert sum(issubclass(w.category, IntersectionWarning) for w in caught) == len(
        sim.intersections)
    assert result.summary["intersections"] == [r.message() for r in sim.intersections]


def test_a_crossing_motion_set_in_flight_stops_the_run_with_policy_error() -> None:
    from papilio.errors import DivergenceError

    sim, changed = _stroke_raised_in_flight("error", 0.05)
    with pytest.raises(DivergenceError, match="new motion makes plates cross"):
        sim.run()
    assert len(changed) == 1


#: Individual B with passive wing torsion (Senda et al. 2012's spring), 4 x 8 panels, no wake:
#: the kinematics' feathering is only the spring's target, the flown angle differs.
PASSIVE = {"mode": "free_flight", "animal": {"preset": "parantica_sita_b"},
           "flow": {"speed_m_s": 1.6},
           "thorax": {"trajectory": "yokoyama2013_default", "pitch_deg": 20.0},
           "aerodynamics": {"model": "vlm", "wake": "none", "n_chord": 4, "n_span": 8},
           "time": {"flaps": 1, "steps_per_flap": 100}, "free_flight": {"prescribed_flaps": 1},
           "wings": {"feathering": "passive"}}


def _passive(**aero: object) -> Simulation:
    data = {**PASSIVE, "aerodynamics": {**PASSIVE["aerodynamics"], **aero}}
    return Simulation(case_from_mapping(data))


def test_passive_wings_are_checked_where_they_fly() -> None:
    """The flown coordinates decide: B's kinematics are clear of the abdomen (the pre-run scan
    is silent), but the passive wings twist their trailing edges 1.3 mm into it in the
    lead-in; the run warns once per pair with the time and depth."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sim = _passive()
        assert sim.kinematic_intersections() == [] and sim.intersections == []
        summary = sim.run().summary
    found = {tuple(r.pair): r for r in sim.intersections}
    assert set(found) == {("wing_left", "abdomen"), ("wing_right", "abdomen")}
    messages = [str(w.message) for w in caught if issubclass(w.category, IntersectionWarning)]
    assert len(messages) == 2 and all("abdomen" in m for m in messages)
    assert summary["intersections"] == [r.message() for r in sim.intersections]
    for r in found.values():
        assert -sim.case.period <= r.first_time <= r.time < 0.0  # in the lead-in
        assert 0.5e-3 < r.depth < 3e-3


def test_flown_sagittal_crossing_of_passive_wings_against_the_flown_clearance() -> None:
    """Tips swept back (mean lead-lag 3 x -0.091 rad): the kinematics cross the sagittal plane
    by 1.08 mm, the flown wings by more; the report's depth is the deepest node past the plane
    over the records, as papilio.analysis.periodic.sagittal_clearance_at (its own code)
    measures it from the same flown states."""
    from papilio.analysis.periodic import _wing_grids, sagittal_clearance_at

    data = {**PASSIVE, "animal": {"preset": "parantica_sita_b",
                                  "kinematics": {"eta": {"mean_rad": -0.273}}}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntersectionWarning)
        sim = Simulation(case_from_mapping(data))
        kinematic = {r.pair: r.depth for r in sim.kinematic_intersections()}
        sim.run()
    flown = {r.pair: r.depth for r in sim.intersections}
    clearance = min(sagittal_clearance_at(sim.system, _wing_grids(sim), r.q, r.qd)
                    for r in sim.loop.records)
    for wing in ("wing_left", "wing_right"):
        assert flown[(wing, SAGITTAL_PLANE)] == pytest.approx(-clearance, rel=1e-9)
        assert flown[(wing, SAGITTAL_PLANE)] > kinematic[(wing, SAGITTAL_PLANE)] + 1e-4


def test_flown_crossing_of_passive_wings_stops_the_run_with_policy_error() -> None:
    from papilio.errors import DivergenceError

    sim = _passive(intersections="error")
    with pytest.raises(DivergenceError, match="abdomen") as err:
        sim.run()
    # stopped at the end of the first flap run (the records are checked flap by flap), the
    # results up to there kept
    assert err.value.time == pytest.approx(0.0, abs=1e-9)
    assert err.value.dataset["time"].values[-1] == pytest.approx(0.0, abs=1e-9)
