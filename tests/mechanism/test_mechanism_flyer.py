"""The robotic flyer: kinematics consistency and a hand-computed quasi-steady case."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from papilio.errors import ConfigError
from papilio.mechanism.flyer import (
    FlyerConfig,
    flyer_kinematics,
    make_aero_model,
    simulate_flyer,
    wing_surfaces,
)


def test_angular_velocity_matches_rotation_history() -> None:
    """omega from the kinematics equals skew^-1(dR/dt R^T) by central differences (1e-5
    relative to the peak rate), and the right wing tip's elevation is the rocker angle.
    Times avoid multiples of T/2, where the pitch law |sin| has a corner."""
    kin = flyer_kinematics(FlyerConfig())
    h = 1e-6
    for t in kin.period * (np.arange(7) + 0.3) / 7.0:
        for side in (0, 1):
            rp, rm = kin.surfaces(t + h)[side].rotation, kin.surfaces(t - h)[side].rotation
            r0 = kin.surfaces(t)[side]
            w = (rp - rm) / (2 * h) @ r0.rotation.T
            omega_fd = np.array([w[2, 1], w[0, 2], w[1, 0]])
            np.testing.assert_allclose(r0.angular_velocity, omega_fd, atol=1e-5 * 60.0)
        phi, _ = kin.flap(t)
        theta, _ = kin.pitch(t)
        # undo the pitch, then the right wing's span direction -y_b is at elevation phi
        span_b = (np.array([[np.cos(theta), 0, np.sin(theta)], [0, 1, 0],
                            [-np.sin(theta), 0, np.cos(theta)]]) @ kin.surfaces(t)[0].rotation
                  ) @ np.array([0.0, -1.0, 0.0])
        assert np.arctan2(span_b[2], -span_b[1]) == pytest.approx(phi, abs=1e-12)


def test_pitch_law() -> None:
    """theta(t) = 5 deg + |45 deg sin(2 pi t / T)|: 5 deg at t = 0, 50 deg at T/4 and 3T/4."""
    kin = flyer_kinematics(FlyerConfig())
    T = kin.period
    assert np.degrees(kin.pitch(0.0)[0]) == pytest.approx(5.0, abs=1e-12)
    assert np.degrees(kin.pitch(T / 4)[0]) == pytest.approx(50.0, abs=1e-12)
    assert np.degrees(kin.pitch(3 * T / 4)[0]) == pytest.approx(50.0, abs=1e-12)


def test_hover_without_pitch_matches_hand_integral() -> None:
    """No forward speed and a level body: every strip meets the flow at 90 deg, so the force
    is CD(90 deg) drag along the normal and the mean lift of both wings is
    -rho CD(90) <phi_dot |phi_dot| cos phi> int r^2 c(r) dr with
    int r^2 c dr = (3/2) c_mean R^3 (1/3 - 1/5), the mean taken over the same 240 instants.
    Tolerance 1e-3 (midpoint strips: 80 strips give ~5e-5; the tip chord floor ~1e-5)."""
    cfg = FlyerConfig()
    cfg = replace(
        cfg,
        flight=replace(cfg.flight, speed_m_s=0.0, pitch_mean_deg=0.0, pitch_amplitude_deg=0.0),
        wing=replace(cfg.wing, n_span=80),
        run=replace(cfg.run, steps_per_cycle=240),
    )
    res = simulate_flyer(cfg)
    kin = flyer_kinematics(cfg)
    flap = np.array([kin.flap(t) for t in res.time])
    mean = np.mean(flap[:, 1] * np.abs(flap[:, 1]) * np.cos(flap[:, 0]))
    r = cfg.wing.semi_span_m
    c_mean = r / cfg.wing.aspect_ratio
    integral = 1.5 * c_mean * r**3 * (1 / 3 - 1 / 5)
    cd90 = 1.92 - 1.55 * np.cos(np.radians(2.04 * 90 - 9.82))
    expected = -2 * cfg.flight.density_kg_m3 * cd90 * mean * integral * 0.5
    assert res.mean_lift == pytest.approx(expected, rel=1e-3)
    assert abs(res.mean_thrust) < 1e-9


def test_wings_are_mirror_images() -> None:
    """Left and right loads mirror: the total side force vanishes (1e-12 N)."""
    cfg = FlyerConfig()
    kin = flyer_kinematics(cfg)
    model = make_aero_model("quasi-steady", wing_surfaces(cfg.wing), 1.225, np.zeros(3))
    for t in np.linspace(0, kin.period, 9):
        loads = model.step(t, kin.surfaces(t))
        assert abs(loads[0].force[1] + loads[1].force[1]) < 1e-12
        assert loads[0].force[2] == pytest.approx(loads[1].force[2], abs=1e-12)


def test_unknown_aero_model() -> None:
    """An unknown aerodynamics name is refused."""
    cfg = FlyerConfig()
    with pytest.raises(ConfigError, match="aero"):
        make_aero_model("cfd", wing_surfaces(cfg.wing), 1.225, np.zeros(3))


def test_wing_area_matches_aspect_ratio() -> None:
    """Each wing's area is R^2 / AR to 1e-3 (tip floor and panel rule)."""
    cfg = FlyerConfig()
    for s in wing_surfaces(replace(cfg.wing, n_span=200)):
        assert s.area == pytest.approx(cfg.wing.semi_span_m**2 / cfg.wing.aspect_ratio, rel=1e-3)


def test_vlm_switch_reports_missing_panel_method(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without papilio.aero.vlm.VortexLatticeModel, aero = 'vlm' is a clear ConfigError."""
    import papilio.aero.vlm as vlm

    monkeypatch.delattr(vlm, "VortexLatticeModel", raising=False)
    cfg = FlyerConfig()
    with pytest.raises(ConfigError, match="VortexLatticeModel is not available"):
        make_aero_model("vlm", wing_surfaces(cfg.wing), 1.225, np.zeros(3))
