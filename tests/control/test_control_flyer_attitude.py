"""Li et al. 2025's PID attitude control (papilio.control.flyer_attitude)."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from papilio.cli import main
from papilio.control.flyer_attitude import (
    AXES,
    FlyerState,
    FreeFlyer,
    body_rates,
    body_rotation,
    closed_loop_averaged,
    cycle_mean,
    design_attitude_pid,
    euler_rates,
    simulate_step,
)
from papilio.control.pid import step_metrics
from papilio.errors import ConfigError
from papilio.mechanism.flyer import FlyerConfig, flyer_kinematics

#: The attitude loop's requirement on a 10 deg step (the module's design target, stated
#: against Li et al. 2025 Fig. 27: overshoots 2.0-3.1 deg, no divergence): overshoot at most
#: 6 deg, 2% settling within 2 s (12 flaps at 6 Hz), no steady-state error.
SPEC = {"overshoot_deg": 6.0, "settling_time_s": 2.0, "steady_state_error_deg": 0.05}


@pytest.fixture(scope="module")
def flyer() -> FreeFlyer:
    return FreeFlyer(FlyerConfig(run=replace(FlyerConfig().run, steps_per_cycle=40)))


@pytest.fixture(scope="module")
def design(flyer: FreeFlyer):
    return design_attitude_pid(flyer)


def test_wing_kinematics_match_the_prescribed_flyer_in_pure_pitch(flyer: FreeFlyer) -> None:
    # the free body in the prescribed pitch of papilio.mechanism.flyer must move the wings
    # exactly as FlyerKinematics.surfaces does
    kin = flyer_kinematics(flyer.cfg)
    for t in (0.013, 0.05, 0.11):
        th, th_dot = kin.pitch(t)
        state = FlyerState(np.array([kin.speed * t, 0.0, 0.0]), np.array([kin.speed, 0, 0.0]),
                           np.array([0.0, th, 0.0]), np.array([0.0, th_dot, 0.0]))
        for mine, ref in zip(flyer.wing_kinematics(t, state), kin.surfaces(t), strict=True):
            np.testing.assert_allclose(mine.rotation, ref.rotation, atol=1e-12)
            np.testing.assert_allclose(mine.angular_velocity, ref.angular_velocity, atol=1e-12)
            np.testing.assert_allclose(mine.position, ref.position, atol=1e-12)


def test_euler_kinematics_round_trip_and_rotation_signs() -> None:
    ang = np.array([0.2, 0.5, -0.3])
    rates = np.array([0.7, -0.4, 1.1])
    np.testing.assert_allclose(euler_rates(ang, body_rates(ang, rates)), rates, atol=1e-12)
    # Li et al. 2025's signs: roll right wing down (body y is left), pitch nose up, yaw right
    r = body_rotation(0.1, 0.0, 0.0)
    assert r[2, 1] > 0  # the left wing (+y_b) goes up
    r = body_rotation(0.0, 0.1, 0.0)
    assert r[2, 0] > 0  # the nose (+x_b) goes up
    r = body_rotation(0.0, 0.0, 0.1)
    assert r[1, 0] < 0  # the nose turns to the right (-y)


def test_averaged_pid_step_meets_the_spec_on_the_coupled_model(design) -> None:
    import control  # python-control (and pyplot) only where used: not at collection
    # tuned per axis; checked on the coupled averaged model (all three loops closed)
    sys = closed_loop_averaged(design)
    assert np.all(np.real(control.poles(sys)) < 0.0)
    t = np.linspace(0.0, 4.0, 4001)
    step = math.radians(10.0)
    for i, axis in enumerate(AXES):
        y = step * np.asarray(control.step_response(sys, t, input=i).outputs)[i].reshape(-1)
        m = step_metrics(t, y, step)
        assert m.overshoot_deg <= SPEC["overshoot_deg"], axis
        assert m.settling_time_s <= SPEC["settling_time_s"], axis
        assert abs(m.steady_state_error_deg) <= SPEC["steady_state_error_deg"], axis


def test_flapping_pitch_step_follows_the_averaged_design(flyer: FreeFlyer, design) -> None:
    run = simulate_step(flyer, design, {"pitch": math.radians(10.0)}, duration=2.5)
    mean = cycle_mean(run.angles[:, 1], flyer.cfg.run.steps_per_cycle)
    m = step_metrics(run.time, mean, math.radians(10.0), initial=run.angles[0, 1])
    assert m.overshoot_deg <= SPEC["overshoot_deg"]
    assert abs(m.steady_state_error_deg) <= 0.2
    # the uncontrolled axes stay put (symmetric flapping, no roll or yaw input)
    assert np.max(np.abs(run.angles[:, [0, 2]])) < 1e-6


def test_flyer_control_cli_json_and_bad_axis(tmp_path, capsys: pytest.CaptureFixture[str]
                                             ) -> None:
    case = tmp_path / "flyer.toml"
    case.write_text("[run]\nsteps_per_cycle = 24\n")
    assert main(["flyer", "control", str(case), "--step", "yaw=10", "--duration", "0.5",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"yaw"}
    assert set(out["yaw"]) >= {"overshoot_deg", "rise_time_s", "settling_time_s",
                               "steady_state_error_deg"}
    assert main(["flyer", "control", "--step", "spin=10"]) == 2
    assert "axis must be one of" in capsys.readouterr().err
    with pytest.raises(ConfigError, match="translation"):
        FreeFlyer(FlyerConfig(), translation="fly")
