"""The robotic flyer: kinematics consistency and a hand-computed quasi-steady case."""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np
import pytest

from papilio.aero.interface import AerodynamicModel, SurfaceKinematics, SurfaceLoads
from papilio.errors import ConfigError, DivergenceError
from papilio.mechanism.flyer import (
    FlyerConfig,
    config_from_dict,
    flyer_kinematics,
    simulate_flyer,
    wing_surfaces,
)
from papilio.simulate.aero_setup import make_aero_model
from papilio.simulate.loop import FORCE_BOUND_WEIGHTS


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
        # undo the pitch, then the right wing's span direction (+y of its surface frame,
        # -y_b at zero flap) is at elevation phi
        span_b = (np.array([[np.cos(theta), 0, np.sin(theta)], [0, 1, 0],
                            [-np.sin(theta), 0, np.cos(theta)]]) @ kin.surfaces(t)[0].rotation
                  ) @ np.array([0.0, 1.0, 0.0])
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
    model = make_aero_model("quasi_steady", wing_surfaces(cfg.wing), 1.225, np.zeros(3))
    for t in np.linspace(0, kin.period, 9):
        loads = model.step(t, kin.surfaces(t))
        assert abs(loads[0].force[1] + loads[1].force[1]) < 1e-12
        assert loads[0].force[2] == pytest.approx(loads[1].force[2], abs=1e-12)


def test_unknown_aero_model() -> None:
    """An unknown aerodynamics name is refused."""
    cfg = FlyerConfig()
    with pytest.raises(ConfigError, match="aero"):
        make_aero_model("cfd", wing_surfaces(cfg.wing), 1.225, np.zeros(3))


def test_surface_frames_follow_the_lattice_convention() -> None:
    """Each wing's surface x runs from the leading to the trailing edge and z is its normal
    (what the panel method's hover wake assumes); in the inertial frame at t = 0 (level
    body, 5 deg pitch) the chord points backward (-x_I) and the normals up (1e-12)."""
    cfg = FlyerConfig()
    kin = flyer_kinematics(cfg)
    for surf, ks in zip(wing_surfaces(cfg.wing), kin.surfaces(0.0), strict=True):
        chord = surf.nodes[-1, 0] - surf.nodes[0, 0]
        assert chord[0] > 0.0 and abs(chord[1]) < 1e-12 and abs(chord[2]) < 1e-12
        np.testing.assert_allclose(surf.normals[..., 2], 1.0, atol=1e-12)
        assert (ks.rotation @ chord)[0] < 0.0
        assert (ks.rotation @ np.array([0.0, 0.0, 1.0]))[2] > 0.9


def test_wing_area_matches_aspect_ratio() -> None:
    """Each wing's area is R^2 / AR to 1e-3 (tip floor and panel rule)."""
    cfg = FlyerConfig()
    for s in wing_surfaces(replace(cfg.wing, n_span=200)):
        assert s.area == pytest.approx(cfg.wing.semi_span_m**2 / cfg.wing.aspect_ratio, rel=1e-3)


def test_vlm_switch_reports_missing_panel_method(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without papilio.aero.vlm.VortexLatticeModel, aero = 'vlm' is a clear ConfigError."""
    import papilio.aero.vlm as vlm

    monkeypatch.delattr(vlm, "VortexLatticeModel", raising=False)
    # the package imports its solver on first use of the name: hide the module too
    monkeypatch.setitem(sys.modules, "papilio.aero.vlm.solver", None)
    cfg = FlyerConfig()
    with pytest.raises(ConfigError, match="VortexLatticeModel is not available"):
        make_aero_model("vlm", wing_surfaces(cfg.wing), 1.225, np.zeros(3))


def test_hover_without_pitch_wing_axes_matches_hand_integral() -> None:
    """Li et al. 2025's wing axes in the hover case above: at alpha = 90 deg the normal
    coefficient is CL(90 deg) = 0.1010 (not CD(90 deg) = 3.4609), so the mean lift is the
    integral above with CL(90); the chordwise CD(90) force points to the leading edge
    (+x_I for a level body), giving a mean 'thrust'
    rho CD(90) <phi_dot^2> int r^2 c dr with no flow along the chord at all. Tolerance 1e-3
    (as above)."""
    cfg = FlyerConfig()
    cfg = replace(
        cfg,
        flight=replace(cfg.flight, speed_m_s=0.0, pitch_mean_deg=0.0, pitch_amplitude_deg=0.0),
        wing=replace(cfg.wing, n_span=80),
        aero=replace(cfg.aero, force_axes="wing"),
        run=replace(cfg.run, steps_per_cycle=240),
    )
    res = simulate_flyer(cfg)
    kin = flyer_kinematics(cfg)
    flap = np.array([kin.flap(t) for t in res.time])
    r = cfg.wing.semi_span_m
    integral = 1.5 * (r / cfg.wing.aspect_ratio) * r**3 * (1 / 3 - 1 / 5)
    rho = cfg.flight.density_kg_m3
    cl90 = 0.225 + 1.58 * np.sin(np.radians(2.13 * 90 - 7.20))
    cd90 = 1.92 - 1.55 * np.cos(np.radians(2.04 * 90 - 9.82))
    lift = -rho * cl90 * np.mean(flap[:, 1] * np.abs(flap[:, 1]) * np.cos(flap[:, 0])) * integral
    thrust = rho * cd90 * np.mean(flap[:, 1] ** 2) * integral
    assert res.mean_lift == pytest.approx(lift, rel=1e-3)
    assert res.mean_thrust == pytest.approx(thrust, rel=1e-3)


def test_quasi_steady_options_validated() -> None:
    """aero.force_axes / aero.elements / flight.heave_amplitude_m are checked by name; the
    quasi-steady options are refused with the panel method."""
    for data, key in (
        ({"aero": {"force_axes": "body"}}, "aero.force_axes"),
        ({"aero": {"force_axes": 1}}, "aero.force_axes"),
        ({"aero": {"elements": "panels"}}, "aero.elements"),
        ({"aero": {"model": "vlm", "force_axes": "wing"}}, "aero.force_axes"),
        ({"flight": {"heave_amplitude_m": -0.1}}, "flight.heave_amplitude_m"),
    ):
        with pytest.raises(ConfigError, match=key):
            config_from_dict(data)
    cfg = config_from_dict({"aero": {"force_axes": "wing", "elements": "centroid"}})
    assert (cfg.aero.force_axes, cfg.aero.elements) == ("wing", "centroid")


def test_heave_law() -> None:
    """Li et al. 2025's vertical displacement |h sin(pi t / T)|, h = 0.1 m: 0 at t = 0 and T,
    h at T/2; its speed is the derivative (central differences, 1e-6 relative to the peak
    h pi / T) away from t = k T, and it moves the wings' origin and velocity."""
    cfg = config_from_dict({"flight": {"heave_amplitude_m": 0.1}})
    kin = flyer_kinematics(cfg)
    T = kin.period
    assert kin.heave(0.0)[0] == 0.0
    assert kin.heave(T / 2)[0] == pytest.approx(0.1, abs=1e-15)
    assert kin.heave(T)[0] == pytest.approx(0.0, abs=1e-15)
    h = 1e-7
    for t in T * np.array([0.1, 0.4, 0.6, 0.9]):
        fd = (kin.heave(t + h)[0] - kin.heave(t - h)[0]) / (2 * h)
        assert kin.heave(t)[1] == pytest.approx(fd, abs=1e-6 * 0.1 * np.pi / T)
        ks = kin.surfaces(t)[0]
        assert ks.position[2] == kin.heave(t)[0]
        assert ks.velocity[2] == kin.heave(t)[1]
    assert flyer_kinematics(FlyerConfig()).heave(0.3 * T) == (0.0, 0.0)


class _FakeAero(AerodynamicModel):
    """Returns a force of ``big`` N along +z on the right wing from ``t_blow`` [s] on."""

    density = 1.225
    freestream = np.zeros(3)

    def __init__(self, t_blow: float, big: float) -> None:
        self.t_blow, self.big = t_blow, big

    @property
    def n_surfaces(self) -> int:
        return 2

    def start(self, time: float, kinematics: list[SurfaceKinematics]) -> list[SurfaceLoads]:
        return self.step(time, kinematics)

    def step(self, time: float, kinematics: list[SurfaceKinematics]) -> list[SurfaceLoads]:
        fz = self.big if time >= self.t_blow else 0.01
        return [
            SurfaceLoads(np.array([0.0, 0.0, fz if k == 0 else 0.01]), np.zeros(3),
                         np.zeros((0, 0, 3)), np.zeros((0, 0, 3)), np.zeros((0, 0)))
            for k in range(2)
        ]


def test_divergence_bound_names_the_time(monkeypatch: pytest.MonkeyPatch) -> None:
    """A fake model whose right-wing force jumps to 1.01 x (1000 weights) at step 150 of
    120/cycle (t = 1.25 T) raises DivergenceError with that time and cycle 2; a force of
    0.99 x the bound passes (and enters the mean)."""
    import papilio.mechanism.flyer as flyer

    cfg = config_from_dict({"run": {"cycles": 2}})
    period = 1.0 / cfg.mechanism.crank_hz
    t_blow = 149.5 * period / 120  # first sample at or after: k = 150
    bound = FORCE_BOUND_WEIGHTS * 20.6e-3 * 9.81
    monkeypatch.setattr(flyer, "make_aero_model", lambda *a, **k: _FakeAero(t_blow, 1.01 * bound))
    with pytest.raises(DivergenceError,
                       match=r"cycle 2: t = 0\.208333 s: aerodynamic force on wing_right") as e:
        simulate_flyer(cfg)
    assert e.value.time == pytest.approx(150 * period / 120, rel=1e-12)
    assert "1000 x the weight" in str(e.value)
    monkeypatch.setattr(flyer, "make_aero_model", lambda *a, **k: _FakeAero(t_blow, 0.99 * bound))
    res = simulate_flyer(cfg)
    assert res.mean_lift == pytest.approx((90 * (0.99 * bound + 0.01) + 30 * 0.02) / 120)


def test_sensitivity_points_for_a_study_runner(tmp_path) -> None:  # noqa: ANN001
    """The study in pieces: sensitivity_point changes the one parameter (frequency = crank
    rate, flapping amplitude = scaled rocker swing, pitch amplitude), each point is one
    simulate_flyer run, and sensitivity_factors gives S = (dy/y)/(dx/x): 2 at the inner
    points of y = x^2 (central differences are exact there, 1e-12); the figures of the
    factors and of the forces are PNG files. (The composition on the study runner,
    papilio.studies.flyer_sensitivity, is tested in tests/studies.)"""
    from papilio.mechanism.flyer import (
        plot_forces,
        plot_lift_sensitivity,
        sensitivity_base,
        sensitivity_factors,
        sensitivity_grid,
        sensitivity_point,
    )
    from papilio.mechanism.linkage import CrankRocker

    base = sensitivity_base(config_from_dict({"aero": {"model": "vlm"}, "run": {"cycles": 3}}))
    assert (base.aero.model, base.run.cycles) == ("quasi_steady", 1)
    assert sensitivity_point(base, "frequency_hz", 4.0).mechanism.crank_hz == 4.0
    swing = np.degrees(CrankRocker.from_mm(base.mechanism.lengths_mm).swing())
    c = sensitivity_point(base, "flapping_amplitude_deg", 100.0)
    assert c.flight.flap_scale * swing == pytest.approx(100.0, rel=1e-12)
    assert sensitivity_point(base, "pitch_amplitude_deg", 60.0).flight.pitch_amplitude_deg == 60.0
    with pytest.raises(ConfigError, match="parameter"):
        sensitivity_point(base, "span", 1.0)
    with pytest.raises(ConfigError, match="n_points"):
        sensitivity_grid(2)
    xs = np.linspace(2.0, 10.0, 5)
    s = sensitivity_factors({"x": xs}, {"x": xs**2})
    np.testing.assert_allclose(s.factor["x"][1:-1], 2.0, rtol=1e-12)
    small = config_from_dict({"run": {"steps_per_cycle": 16}, "wing": {"n_span": 4}})
    grids = sensitivity_grid(3)
    sens = sensitivity_factors(grids, {
        name: [simulate_flyer(sensitivity_point(sensitivity_base(small), name, float(x))
                              ).mean_lift for x in values] for name, values in grids.items()})
    for path in (plot_lift_sensitivity(sens, tmp_path / "s.png"),
                 plot_forces(simulate_flyer(small), tmp_path / "f.png")):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_no_module_selects_a_global_matplotlib_backend() -> None:
    """Figures are drawn on their own Agg canvas (papilio.viz.canvas): no module of the
    package calls matplotlib.use or imports pyplot (whose state is global)."""
    import re
    from pathlib import Path

    import papilio

    pattern = re.compile(r"matplotlib\.use\(|import matplotlib\.pyplot|from matplotlib import "
                         r"pyplot|\bplt\.")
    hits = [str(p) for p in Path(papilio.__file__).parent.rglob("*.py")
            if pattern.search(p.read_text(encoding="utf-8"))]
    assert not hits
