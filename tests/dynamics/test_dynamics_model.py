"""The 15-DOF Pinocchio model: kinematics, mass matrix, generalized forces, momentum, inputs."""

from __future__ import annotations

import numpy as np
import pytest

from papilio.dynamics import (
    LAB_FROM_INERTIAL,
    ButterflyModel,
    joint_rotation,
    lab_to_inertial,
    thorax_rotation,
)
from papilio.errors import ConfigError
from papilio.morphology.body import Joint, RigidBody

BODIES = ("thorax", "abdomen", "wing_left", "wing_right")


def test_body_poses_follow_the_euler_conventions(make_model, random_state) -> None:
    model = make_model()
    rng = np.random.default_rng(2)
    for _ in range(10):
        q, _ = random_state(rng)
        states = model.body_states(q, frame="inertial")
        r_t = thorax_rotation(q[3:6])
        np.testing.assert_allclose(states["thorax"].rotation, r_t, atol=1e-14)
        np.testing.assert_allclose(states["thorax"].position, lab_to_inertial(q[:3]), atol=1e-15)
        for name, sl in (("abdomen", q[6:9]), ("wing_left", q[9:12]), ("wing_right", q[12:15])):
            np.testing.assert_allclose(states[name].rotation, r_t @ joint_rotation(sl), atol=1e-14)
            expected = lab_to_inertial(q[:3]) + r_t @ model.joints[name].position
            np.testing.assert_allclose(states[name].position, expected, atol=1e-15)
        lab = model.body_states(q, frame="lab")
        np.testing.assert_allclose(
            lab["wing_left"].rotation, LAB_FROM_INERTIAL @ states["wing_left"].rotation, atol=1e-14
        )


def test_mass_matrix_is_symmetric_positive_definite_and_gives_kinetic_energy(
    make_model, random_state
) -> None:
    model = make_model()
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, qd = random_state(rng)
        m = model.mass_matrix(q)
        np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-18)
        assert np.linalg.eigvalsh(m).min() > 0
        # translation block = total mass
        np.testing.assert_allclose(m[:3, :3], model.total_mass * np.eye(3), rtol=1e-14, atol=0)
        ke = 0.5 * qd @ m @ qd
        assert model.kinetic_energy(q, qd) == pytest.approx(ke, rel=1e-12)


def test_kinetic_energy_equals_sum_over_bodies(make_model, random_state) -> None:
    # independent of Pinocchio's energy routine: sum of 1/2 m v_c^2 + 1/2 w.I_c w per body
    model = make_model()
    rng = np.random.default_rng(4)
    q, qd = random_state(rng)
    states = model.body_states(q, qd, frame="lab")
    ke = 0.0
    for name in BODIES:
        body, st = model.bodies[name], states[name]
        r_c = st.rotation @ body.center_of_mass
        v_c = st.velocity + np.cross(st.angular_velocity, r_c)
        i_world = st.rotation @ body.inertia @ st.rotation.T
        ke += (
            0.5 * body.mass * v_c @ v_c + 0.5 * st.angular_velocity @ i_world @ st.angular_velocity
        )
    assert model.kinetic_energy(q, qd) == pytest.approx(ke, rel=1e-12)


def test_gravity_bias_and_potential_energy(make_model, random_state) -> None:
    model = make_model(gravity=9.81)
    rng = np.random.default_rng(5)
    q, _ = random_state(rng)
    h = model.bias(q, np.zeros(15))
    # gravity -g e_y: generalized force on y_t is the weight, none on x_t, z_t
    weight = model.total_mass * 9.81
    np.testing.assert_allclose(h[:3], [0.0, weight, 0.0], rtol=1e-14, atol=1e-14 * weight)
    com = model.center_of_mass(q, frame="lab")
    assert model.potential_energy(q) == pytest.approx(model.total_mass * 9.81 * com[1], rel=1e-13)
    # h(q, 0) is the gradient of V (central differences)
    eps = 1e-6
    grad = np.array(
        [
            (model.potential_energy(q + eps * e) - model.potential_energy(q - eps * e)) / (2 * eps)
            for e in np.eye(15)
        ]
    )
    np.testing.assert_allclose(h, grad, rtol=0, atol=1e-9 * np.abs(h).max())
    model.gravity = 0.0
    np.testing.assert_allclose(model.bias(q, np.zeros(15)), 0.0, atol=0)
    assert model.potential_energy(q) == 0.0


def test_generalized_force_matches_virtual_work(make_model, random_state) -> None:
    """tau . dq = F . dp + M . dtheta for random virtual displacements (central differences)."""
    model = make_model()
    rng = np.random.default_rng(6)
    eps = 1e-6
    worst = 0.0
    for name in BODIES:
        for _ in range(5):
            q, _ = random_state(rng)
            r_body = rng.uniform(-0.02, 0.02, 3)  # a point fixed on the body, body frame
            force = rng.normal(size=3) * 1e-3  # [N], inertial frame
            moment = rng.normal(size=3) * 1e-5  # [N m], inertial frame
            point = model.body_points(q, name, r_body, frame="inertial")
            tau = model.generalized_force(q, name, force, moment, point, frame="inertial")
            dq = rng.normal(size=15)
            dp = (
                model.body_points(q + eps * dq, name, r_body)
                - model.body_points(q - eps * dq, name, r_body)
            ) / (2 * eps)
            r_p = model.body_states(q + eps * dq)[name].rotation
            r_m = model.body_states(q - eps * dq)[name].rotation
            r_0 = model.body_states(q)[name].rotation
            w = (r_p - r_m) / (2 * eps) @ r_0.T  # skew(dtheta), inertial frame
            dtheta = np.array([w[2, 1], w[0, 2], w[1, 0]])
            work = force @ dp + moment @ dtheta
            scale = np.abs(force) @ np.abs(dp) + np.abs(moment) @ np.abs(dtheta)
            worst = max(worst, abs(tau @ dq - work) / scale)
    assert worst < 1e-7, worst


def test_lab_and_inertial_force_inputs_agree(make_model, random_state) -> None:
    model = make_model()
    rng = np.random.default_rng(7)
    q, _ = random_state(rng)
    f, m, p = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3) * 0.01
    tau_i = model.generalized_force(q, "wing_left", f, m, p, frame="inertial")
    lab = LAB_FROM_INERTIAL
    tau_l = model.generalized_force(q, "wing_left", lab @ f, lab @ m, lab @ p, frame="lab")
    np.testing.assert_allclose(tau_l, tau_i, rtol=1e-13, atol=1e-16)


def test_point_forces_sum_to_the_individual_generalized_forces(make_model, random_state) -> None:
    model = make_model()
    rng = np.random.default_rng(8)
    q, _ = random_state(rng)
    pts = model.body_points(q, "wing_right", rng.uniform(-0.03, 0.05, (20, 3)))
    fs = rng.normal(size=(20, 3)) * 1e-4
    total = model.generalized_force_from_point_forces(q, "wing_right", fs, pts)
    each = sum(
        model.generalized_force(q, "wing_right", f, None, p) for f, p in zip(fs, pts, strict=True)
    )
    np.testing.assert_allclose(total, each, rtol=1e-12, atol=1e-12 * np.abs(each).max())


def test_point_jacobian_gives_point_velocity(make_model, random_state) -> None:
    model = make_model()
    rng = np.random.default_rng(9)
    q, qd = random_state(rng)
    r_body = np.array([-0.01, 0.03, 0.001])
    p = model.body_points(q, "wing_left", r_body)
    jac = model.point_jacobian(q, "wing_left", p)
    eps = 1e-6
    v_fd = (
        model.body_points(q + eps * qd, "wing_left", r_body)
        - model.body_points(q - eps * qd, "wing_left", r_body)
    ) / (2 * eps)
    np.testing.assert_allclose(jac[:3] @ qd, v_fd, rtol=1e-7, atol=1e-9 * np.abs(v_fd).max())
    w = model.body_states(q, qd)["wing_left"].angular_velocity
    np.testing.assert_allclose(jac[3:] @ qd, w, rtol=1e-12, atol=1e-14)


def test_momentum_equals_sum_over_bodies(make_model, random_state) -> None:
    model = make_model()
    rng = np.random.default_rng(10)
    q, qd = random_state(rng)
    point = np.array([0.01, -0.02, 0.03])
    lin, ang = model.momentum(q, qd, point=point, frame="lab")
    states = model.body_states(q, qd, frame="lab")
    lin_ref, ang_ref = np.zeros(3), np.zeros(3)
    for name in BODIES:
        body, st = model.bodies[name], states[name]
        c = st.position + st.rotation @ body.center_of_mass
        v_c = st.velocity + np.cross(st.angular_velocity, c - st.position)
        i_world = st.rotation @ body.inertia @ st.rotation.T
        lin_ref += body.mass * v_c
        ang_ref += np.cross(c - point, body.mass * v_c) + i_world @ st.angular_velocity
    np.testing.assert_allclose(lin, lin_ref, rtol=1e-12)
    np.testing.assert_allclose(ang, ang_ref, rtol=1e-12)


def test_invalid_morphology_is_refused(generic_parts) -> None:
    bodies, joints = generic_parts
    with pytest.raises(ConfigError, match="missing"):
        ButterflyModel(bodies[:3], joints)
    with pytest.raises(ConfigError, match="mass"):
        bad = RigidBody("thorax", -1.0, np.zeros(3), np.eye(3) * 1e-9)
        ButterflyModel([bad, *bodies[1:]], joints)
    with pytest.raises(ConfigError, match="triangle"):
        bad = RigidBody("thorax", 1e-4, np.zeros(3), np.diag([1e-9, 1e-9, 3e-9]))
        ButterflyModel([bad, *bodies[1:]], joints)
    with pytest.raises(ConfigError, match="parent"):
        ButterflyModel(bodies, [Joint("abdomen", "wing_left", np.zeros(3)), *joints[1:]])
    with pytest.raises(ConfigError, match="gravity"):
        ButterflyModel(bodies, joints, gravity=-1.0)


def test_builds_from_the_morphology_presets() -> None:
    """Integration with papilio.morphology (skipped while its presets are not there)."""
    morphology = pytest.importorskip("papilio.morphology")
    if not hasattr(morphology, "load_preset"):
        pytest.skip("papilio.morphology.load_preset not available yet")
    for name in morphology.available_presets():
        b = morphology.load_preset(name)
        model = ButterflyModel(b.bodies, b.joints)
        assert model.total_mass == pytest.approx(b.total_mass, rel=1e-14)
        q = np.zeros(15)
        q[9] = np.pi  # spread wings: phi_wl1 = beta + pi with beta = 0
        m = model.mass_matrix(q)
        np.testing.assert_allclose(m[:3, :3], b.total_mass * np.eye(3), rtol=1e-14)
        assert np.linalg.eigvalsh(m).min() > 0
