"""Conservation laws through the simulate step loop, aerodynamics off (NullAerodynamics).

Same checks as tests/dynamics/test_dynamics_conservation.py, but every step goes through
papilio.simulate.StepLoop (partition, prescribed coordinates overwritten after each step,
coupling with a zero-load aerodynamics model).
"""

from __future__ import annotations

import numpy as np
from simulate_helpers import make_loop


def _momentum_drift(loop, q0, qd0, steps):
    model = loop.system.full_model
    loop.start(0.0, q0, qd0)
    loop.run(steps)
    p0, l0 = model.momentum(q0, qd0)
    dp = max(np.linalg.norm(model.momentum(r.q, r.qd)[0] - p0) for r in loop.records)
    dl = max(np.linalg.norm(model.momentum(r.q, r.qd)[1] - l0) for r in loop.records)
    return dp / np.linalg.norm(p0), dl / np.linalg.norm(l0), loop


def _free_start(kinematics):
    ja = kinematics.joint_angles(np.asarray(0.0))
    q0 = np.concatenate([[0.0, 0.0, 0.0, 0.05, 0.35, -0.02], ja.angles])
    qd0 = np.concatenate([[-1.6, 0.2, 0.1, 1.0, -2.0, 0.5], ja.rates])
    return q0, qd0


def test_simulate_free_floating_keeps_momentum(butterfly_b, kinematics_b) -> None:
    """Gravity off, joints prescribed, thorax free: P and L about the COM constant (RK4)."""
    loop = make_loop(butterfly_b, kinematics_b, free=range(6), gravity=0.0, steps=1000,
                     integrator="rk4")
    q0, qd0 = _free_start(kinematics_b)
    dp, dl, loop = _momentum_drift(loop, q0, qd0, 1000)
    q = np.array([r.q for r in loop.records])
    assert np.abs(q[:, 4] - q[0, 4]).max() > 0.05  # the flapping really turned the thorax
    # joints exactly on their prescribed trajectory at every step
    ja = kinematics_b.joint_angles(np.array([r.t for r in loop.records]))
    np.testing.assert_allclose(q[:, 6:], ja.angles, rtol=0, atol=1e-12)
    assert dp < 1e-8, dp
    assert dl < 1e-8, dl


def test_simulate_ab2_momentum_drift_is_second_order(butterfly_b, kinematics_b) -> None:
    """Yokoyama et al. 2013's integrator (AB2) conserves momentum to O(dt^2): half dt, a quarter."""
    drifts = []
    for steps in (400, 800):
        loop = make_loop(butterfly_b, kinematics_b, free=range(6), gravity=0.0, steps=steps)
        q0, qd0 = _free_start(kinematics_b)
        drifts.append(_momentum_drift(loop, q0, qd0, steps)[1])
    ratio = drifts[0] / drifts[1]
    assert 3.0 < ratio < 5.5, (drifts, ratio)


def test_simulate_free_joints_keep_mechanical_energy(butterfly_b, kinematics_b) -> None:
    """All 15 coordinates free, gravity on, no loads: mechanical energy constant (RK4)."""
    loop = make_loop(butterfly_b, kinematics_b, free=range(15), steps=2000, integrator="rk4")
    rng = np.random.default_rng(5)
    q0, _ = _free_start(kinematics_b)
    q0[6:] += rng.uniform(-0.2, 0.2, 9)
    qd0 = np.concatenate([[0.8, 0.3, -0.1, 1.0, -2.0, 0.5], rng.uniform(-8.0, 8.0, 9)])
    model = loop.system.full_model
    loop.start(0.0, q0, qd0)
    loop.run(1000)  # 0.056 s, half a flap period of B
    e = np.array([model.mechanical_energy(r.q, r.qd) for r in loop.records])
    ke = np.array([model.kinetic_energy(r.q, r.qd) for r in loop.records])
    rel = np.abs(e - e[0]).max() / ke.max()
    assert np.abs(np.array([r.q[1] for r in loop.records])).max() > 1e-3  # it fell
    assert rel < 1e-6, rel
