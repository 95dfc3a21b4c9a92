"""The ``[perturbation]`` case section: validation and its effect on the free state."""

from __future__ import annotations

import numpy as np
import pytest

from papilio.errors import ConfigError
from papilio.io.case import case_from_mapping
from papilio.outputs import generalized
from papilio.simulate import Simulation

BASE = {
    "mode": "free_flight",
    "animal": {"preset": "parantica_sita_b"},
    "flow": {"speed_m_s": 1.6},
    "aerodynamics": {"model": "quasi_steady", "n_span": 4},
    "time": {"flaps": 1, "steps_per_flap": 40},
    "free_flight": {"prescribed_flaps": 1},
}
DELTA = {"y_m": 1e-3, "theta_t_rad": 0.02, "xdot_m_s": -0.01, "ydot_m_s": 0.02,
         "thetadot_t_rad_s": 0.5}


def _case(pert=None, **top):
    data = {**BASE, **top}
    if pert is not None:
        data["perturbation"] = pert
    return case_from_mapping(data)


def test_perturbation_is_added_at_the_release() -> None:
    base = Simulation(_case()).run().dataset
    pert = Simulation(_case(DELTA)).run().dataset
    t = base["time"].values
    i0 = int(np.argmin(np.abs(t)))  # the release, t = 0
    assert abs(t[i0]) < 1e-12
    qp, qb = generalized(pert, "q").values, generalized(base, "q").values
    dq = qp[i0] - qb[i0]
    dqd = generalized(pert, "qd").values[i0] - generalized(base, "qd").values[i0]
    expected_q = np.zeros(15)
    expected_qd = np.zeros(15)
    expected_q[[1, 4]] = DELTA["y_m"], DELTA["theta_t_rad"]
    expected_qd[[0, 1, 4]] = DELTA["xdot_m_s"], DELTA["ydot_m_s"], DELTA["thetadot_t_rad_s"]
    np.testing.assert_allclose(dq, expected_q, rtol=0, atol=1e-15)
    np.testing.assert_allclose(dqd, expected_qd, rtol=0, atol=1e-15)
    # the lead-in is untouched; the free flight afterwards differs
    np.testing.assert_array_equal(qp[:i0], qb[:i0])
    assert abs(qp[-1, 4] - qb[-1, 4]) > 1e-3


def test_perturbation_without_lead_in_applies_at_the_start() -> None:
    c0 = _case(free_flight={"prescribed_flaps": 0})
    c1 = _case(DELTA, free_flight={"prescribed_flaps": 0})
    a = Simulation(c0).run().dataset
    b = Simulation(c1).run().dataset
    qa, qb = generalized(a, "q").values, generalized(b, "q").values
    assert qb[0, 4] - qa[0, 4] == pytest.approx(0.02, abs=1e-15)
    qda, qdb = generalized(a, "qd").values, generalized(b, "qd").values
    assert qdb[0, 0] - qda[0, 0] == pytest.approx(-0.01, abs=1e-15)


@pytest.mark.parametrize(
    ("pert", "top", "expected"),
    [
        ({"z_m": 1e-3}, {}, "perturbation.z_m"),
        ({"y_m": "up"}, {}, "perturbation.y_m"),
        ({"y_m": 1e-3}, {"mode": "prescribed", "free_flight": {}}, "perturbation"),
        ({"theta_t_rad": 0.1}, {"mode": "attitude_prescribed", "free_flight": {}},
         "perturbation.theta_t_rad"),
    ],
)
def test_perturbation_errors_name_the_key(pert, top, expected) -> None:
    data = {**BASE, **top, "perturbation": pert}
    data = {k: v for k, v in data.items() if v != {}}
    with pytest.raises(ConfigError) as err:
        case_from_mapping(data)
    assert expected in str(err.value) and "\n" not in str(err.value)


def test_perturbation_enters_the_checkpoint_identity() -> None:
    sim = Simulation(_case(DELTA))
    sim.run()
    st = sim.state()
    with pytest.raises(ConfigError, match="perturbation"):
        Simulation.from_state(_case(), st)


@pytest.mark.parametrize("key", ["z_m", "zdot_m_s", "phi_t1_rad", "phi_t3_rad", "roll_rad",
                                 "yaw_rad", "yawdot_rad_s"])
def test_lateral_perturbation_of_a_longitudinal_flight_is_refused(tmp_path, capsys,
                                                                  key) -> None:
    """A longitudinal flight holds z_t, roll and yaw on their prescribed values, so nothing
    lateral can be perturbed: ``[perturbation]`` has only longitudinal keys (y_m, theta_t_rad,
    xdot_m_s, ydot_m_s, thetadot_t_rad_s), a lateral one is refused naming it (one line, exit
    2, no output folder), never dropped silently."""
    import tomli_w

    from papilio.cli import main

    data = {**BASE, "free_flight": {"prescribed_flaps": 1, "longitudinal": True},
            "perturbation": {"y_m": 1e-3, key: 0.01}}
    with pytest.raises(ConfigError, match=rf"^perturbation\.{key} = 0\.01: unknown key"):
        case_from_mapping(data)
    path = tmp_path / "case.toml"
    path.write_bytes(tomli_w.dumps(data).encode())
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"perturbation.{key}" in err[0], err
    assert not (tmp_path / "out").exists()


def test_a_state_perturbed_off_the_longitudinal_coordinates_is_refused() -> None:
    """The Python route (SimulationState.perturbed) refuses a change of z_t, roll or yaw in a
    longitudinal flight instead of letting the next step reset it."""
    case = _case(free_flight={"prescribed_flaps": 0, "longitudinal": True})
    sim = Simulation(case)
    sim.run()
    state = sim.state()
    for i in (2, 3, 5):  # z_t, phi_t1 (roll), phi_t3 (yaw)
        dq = np.zeros(15)
        dq[i] = 1e-3
        with pytest.raises(ValueError, match="prescribed"):
            state.perturbed(dq)
        with pytest.raises(ValueError, match="prescribed"):
            state.perturbed(None, dq)
