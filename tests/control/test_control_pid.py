"""PID tuning and step metrics (papilio.control.pid) against theory and python-control."""

from __future__ import annotations

import math

import numpy as np
import pytest

from papilio.control.pid import (
    AxisModel,
    PidLoop,
    PoleSpec,
    closed_loop,
    place_pid,
    step_metrics,
)
from papilio.errors import ConfigError


@pytest.mark.parametrize("model", [
    AxisModel(b=2.0e4, a_v=-1.1, a_x=20.5),    # flyer-like pitch: statically unstable
    AxisModel(b=1.0e5, a_v=-146.9, a_x=-99.2),  # heavily damped roll: the kd = 0 branch
])
def test_placed_poles_are_the_closed_loop_poles(model: AxisModel) -> None:
    import control  # python-control (and pyplot) only where used: not at collection
    spec = PoleSpec(omega=4.7, zeta=0.8, n=1.0)
    g = place_pid(model, spec)
    assert g.kd >= 0.0
    poles = np.sort_complex(control.poles(closed_loop(model, g)))
    w, z = spec.omega, spec.zeta
    pair = [complex(-z * w, -w * math.sqrt(1 - z * z)), complex(-z * w, w * math.sqrt(1 - z * z))]
    third = -spec.n * w if g.kd > 0 else -(-model.a_v - 2 * z * w)
    expected = np.sort_complex(np.array([*pair, third]))
    np.testing.assert_allclose(poles, expected, rtol=1e-8, atol=1e-8)


def test_step_metrics_agree_with_python_control_step_info() -> None:
    import control  # python-control (and pyplot) only where used: not at collection
    # an independent computation of the same figures on an underdamped closed loop
    model = AxisModel(b=2.0e4, a_v=-1.1, a_x=20.5)
    sys = closed_loop(model, place_pid(model, PoleSpec(omega=5.0, zeta=0.5)))
    t = np.linspace(0.0, 12.0, 24001)
    y = np.asarray(control.step_response(sys, t).outputs).reshape(-1)
    info = control.step_info(sys, T=t, SettlingTimeThreshold=0.02)
    m = step_metrics(t, 0.2 * y, 0.2, final_window=0.05)
    # overshoot in % of the final value (= the step: no steady-state error)
    assert 100.0 * math.radians(m.overshoot_deg) / 0.2 == pytest.approx(info["Overshoot"],
                                                                       abs=0.05)
    assert m.rise_time_s == pytest.approx(info["RiseTime"], abs=2e-3)
    assert m.settling_time_s == pytest.approx(info["SettlingTime"], abs=5e-3)
    assert abs(m.steady_state_error_deg) < 1e-3


def test_pid_loop_state_round_trip_and_bad_input() -> None:
    g = place_pid(AxisModel(b=1.0, a_v=0.0, a_x=0.0), PoleSpec(omega=1.0))
    loop = PidLoop(g)
    loop.advance(1.0, 0.0, 0.5)
    saved = loop.state()
    other = PidLoop(g)
    other.restore(saved)
    assert other.output(1.0, 0.2, 0.1) == loop.output(1.0, 0.2, 0.1)
    with pytest.raises(ConfigError, match="b = 0"):
        place_pid(AxisModel(b=0.0, a_v=0.0, a_x=0.0), PoleSpec(omega=1.0))
    with pytest.raises(ConfigError, match="zeta"):
        place_pid(AxisModel(b=1.0, a_v=0.0, a_x=0.0), PoleSpec(omega=1.0, zeta=-1.0))
    with pytest.raises(ConfigError, match="step = 0"):
        step_metrics([0.0, 1.0], [0.0, 0.0], 0.0)
