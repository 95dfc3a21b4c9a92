"""Yokoyama et al. (2013)'s outcomes with the shipped cases, on their own meshes and steps.

Slow (a few prescribed and free flaps of the vortex lattice with its free wake): run with
``-m slow``; CI runs them in its second step. The numbers each assertion was measured at are
in docs/aerodynamics.md ("Evidence for the leading-edge model").
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from simulate_helpers import first_free_flap

from papilio.io.case import load_case
from papilio.simulate import Simulation
from papilio.simulate.runs import last_flap

pytestmark = pytest.mark.slow
CASES = Path(__file__).resolve().parents[2] / "cases"


@pytest.fixture(scope="module")
def prescribed():
    case = load_case(CASES / "yokoyama2013_prescribed.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no crossing wings
        sim = Simulation(case)
    result = sim.run()
    return case, result


def test_prescribed_loads_are_smooth(prescribed) -> None:
    _, result = prescribed
    s = result.summary
    # targets of the flight-worthy-loads work: lift residual RMS <= 0.03 mg, max <= 0.10 mg,
    # pitching-moment residual RMS <= 0.10 of the abdomen's gravity torque
    assert s["lift_roughness"] <= 0.03
    assert s["lift_residual_max"] <= 0.10
    assert s["pitching_moment_roughness"] <= 0.10


def test_prescribed_lift_drag_and_moment_patterns(prescribed) -> None:
    case, result = prescribed
    s = result.summary
    lf = last_flap(result.dataset, case.period)
    phase = np.mod(lf["time"].values / case.period, 1.0)
    down = phase < 0.55  # the preset's downstroke lasts 0.55 T
    lift, drag = lf["lift"].values, lf["drag"].values
    moment = lf["pitching_moment"].values
    # Sec. III B, Fig. 7: mean lift close to the weight; lift in the downstroke, negative
    # lift in the upstroke; drag in the downstroke, thrust in the upstroke, mean drag > 0
    assert 0.85 <= s["lift_to_weight"] <= 1.25
    assert lift[down].mean() > 0 > lift[~down].mean()
    assert drag[down].mean() > 0 > drag[~down].mean()
    assert s["mean_drag_N"] > 0
    # Sec. IV: the mean aerodynamic pitching moment is head-down; the abdomen's gravity torque
    # about 3e-5 N m. (The paper also has the downstroke's mean moment smaller in magnitude
    # than that torque; papilio's is 3.2e-5 against 2.9e-5 N m, slightly larger: not asserted,
    # reported in docs/aerodynamics.md.)
    assert s["mean_pitching_moment_Nm"] < 0
    assert moment[down].mean() < 0
    assert s["abdomen_gravity_torque_Nm"] == pytest.approx(3e-5, rel=0.1)


@pytest.fixture(scope="module")
def free_flights() -> dict[str, dict[str, float]]:
    eta = load_case(CASES / "yokoyama2013_free_flight.toml").kinematics.eta.mean
    m_a = load_case(CASES / "yokoyama2013_free_flight.toml").butterfly.abdomen.mass
    return {
        "shipped": first_free_flap(),
        # Sec. IV's two variations: twice the mean lead-lag angle, 3/4 of the abdominal mass
        # (the abdomen's inertia scales with it: same spheroid)
        "lead_lag_2x": first_free_flap(**{"animal.kinematics.eta.mean_rad": 2 * eta}),
        "abdomen_3_4": first_free_flap(**{"animal.morphology.abdomen.mass_kg": 0.75 * m_a}),
    }


def test_free_flight_turns_nose_up(free_flights) -> None:
    # Sec. IV, Fig. 15: released at the start of a downstroke, the butterfly is "going to be
    # turned upward": theta_t at T well above its value at the release
    f = free_flights["shipped"]
    assert f["theta_end"] > f["theta_0"] + 0.3


def test_panel_method_validity_is_reported(prescribed, free_flights) -> None:
    # the prescribed flight keeps its trailing edges downstream; the free flight's nose passes
    # the vertical after T/2 and the air then reaches the trailing edges first
    # (papilio.simulate.validity): measured from 0.52 T
    assert prescribed[1].summary["trailing_edge_first_from_s"] is None
    assert 0.4 < free_flights["shipped"]["te_first_phase"] < 0.8


def test_free_flight_holds_its_altitude_through_the_downstroke(free_flights) -> None:
    # Sec. IV: the lift is "large enough to sustain the altitude against the gravity". papilio
    # holds it through the downstroke (measured -0.6 mm at T/2); by T it has fallen ~26 mm,
    # because the body has pitched past 110 deg by T/2 (docs/aerodynamics.md, Known limits)
    assert abs(free_flights["shipped"]["dy_half"]) <= 5e-3


def test_free_flight_pitch_follows_the_papers_variations(free_flights) -> None:
    # Sec. IV: with twice the mean lead-lag angle the pitch at T is ~0.1 rad ("falls forward");
    # with 3/4 of the abdominal mass it is smaller than with the full mass. papilio's pitch-up
    # is larger than the paper's in all three (docs/aerodynamics.md) but moves the same way:
    # measured (6 x 12 panels) theta(T/2) 1.83 / 1.36 / 1.61 rad, theta(T) 5.18 / 4.30 / 4.68
    base = free_flights["shipped"]
    for variant in ("lead_lag_2x", "abdomen_3_4"):
        f = free_flights[variant]
        assert f["theta_half"] < base["theta_half"] - 0.1, variant
        assert f["theta_end"] < base["theta_end"] - 0.1, variant
