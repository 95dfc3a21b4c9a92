"""Leading-edge vortex shedding (``leading_edge = "shedding"``): limits, conservation, state."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from papilio.aero import SurfaceKinematics
from papilio.aero.vlm import LiftingSurface, VortexLatticeModel, rectangular_planform
from papilio.aero.vlm.leading_edge_shedding import first_panel_factor
from papilio.aero.vlm.segments import net_segment_strengths
from papilio.errors import ConfigError
from papilio.io.vtk import VtkSeriesWriter, read_vtk_xml

CHORD = 1.0
CRIT = 0.18


def _pose(alpha_deg: float) -> SurfaceKinematics:
    """The wing (x chordwise, y spanwise) pitched nose-up by alpha about y."""
    a = np.radians(alpha_deg)
    rot = np.array([[np.cos(a), 0.0, np.sin(a)], [0.0, 1.0, 0.0], [-np.sin(a), 0.0, np.cos(a)]])
    return SurfaceKinematics(position=np.zeros(3), rotation=rot)


def _wing(n_chord: int = 4, n_span: int = 8, span: float = 4.0) -> LiftingSurface:
    return LiftingSurface.from_planform(rectangular_planform(chord=CHORD, span=span), n_chord,
                                        n_span, "cosine")


def _model(leading_edge: str, crit: float = CRIT, wing: LiftingSurface | None = None,
           wake: str = "free") -> VortexLatticeModel:
    return VortexLatticeModel([wing or _wing()], density=1.0, freestream=(1.0, 0.0, 0.0),
                              wake=wake, leading_edge=leading_edge, lesp_critical=crit)


def _ramp(step: int) -> SurfaceKinematics:
    """A pitch ramp 0 -> 40 deg over 12 steps, then held (the air sees a growing angle)."""
    return _pose(min(step, 12) * 40.0 / 12.0)


def test_shedding_needs_a_convected_wake() -> None:
    with pytest.raises(ConfigError, match="shedding"):
        _model("shedding", wake="none")


def test_nothing_shed_equals_lesp_exactly() -> None:
    dt = CHORD / 4
    a, b = _model("lesp", crit=50.0), _model("shedding", crit=50.0)
    for m in (a, b):
        m.start(0.0, [_ramp(0)])
    for n in range(1, 21):
        la, lb = a.step(n * dt, [_ramp(n)])[0], b.step(n * dt, [_ramp(n)])[0]
        np.testing.assert_array_equal(la.force, lb.force)
        np.testing.assert_array_equal(la.moment, lb.moment)
        np.testing.assert_array_equal(la.panel_forces, lb.panel_forces)
    assert not any(np.any(s) for s in b.shedding_strips())
    assert all(not np.any(w.strengths) for w in b.leading_edge_wakes)


def _shedding_run(steps: int = 20):
    dt = CHORD / 4
    model = _model("shedding")
    model.start(0.0, [_ramp(0)])
    for n in range(1, steps + 1):
        loads = model.step(n * dt, [_ramp(n)])
        yield n, model, loads[0]


def test_lesp_is_critical_where_strips_shed() -> None:
    shed_steps = 0
    for _, model, _ in _shedding_run():
        lesp = model.leading_edge_suction_parameters()[0]
        shed = model.shedding_strips()[0]
        if np.any(shed):
            shed_steps += 1
            np.testing.assert_allclose(np.abs(lesp[shed]), CRIT, rtol=1e-10)
        # the other strips are within the limit (up to the bounded flag iteration)
        assert np.all(np.abs(lesp[~shed]) <= CRIT * (1 + 1e-9))
    assert shed_steps >= 5  # the ramp to 40 deg sheds


def _spanwise_circulation(strengths: np.ndarray) -> np.ndarray:
    """(C,) sum over rows of the spanwise segments' net circulation, all rows but row 0."""
    span, _ = net_segment_strengths(strengths)
    return span[1:].sum(axis=0)


def test_kelvin_total_circulation_per_strip() -> None:
    # Per chordwise strip: the bound circulation (every bound spanwise segment, the sheet's
    # attached leading-edge segment included, the trailing-edge segment cancelled by the
    # Kutta condition) plus the free spanwise circulation of the trailing-edge wake and of the
    # leading-edge sheet is zero at every step (Kelvin: it was zero at the start).
    # And the rings shed earlier keep their strengths (they are not re-solved).
    previous_sheet = None
    free_le_seen = 0.0
    for _, model, _ in _shedding_run():
        g = model.circulation[0]
        wake, sheet = model.wakes[0], model.leading_edge_wakes[0]
        bound = g[-1] + sheet.strengths[0]  # sum of the bound segments' net strengths
        free_te = _spanwise_circulation(wake.strengths) - (wake.strengths[0] - g[-1])
        free_le = _spanwise_circulation(sheet.strengths)
        total = bound + free_te + free_le
        scale = np.abs(g).max()
        np.testing.assert_allclose(total, 0.0, atol=1e-12 * scale)
        np.testing.assert_allclose(wake.strengths[0], g[-1], rtol=0, atol=1e-14 * scale)
        free_le_seen = max(free_le_seen, float(np.abs(free_le).max()))
        if previous_sheet is not None and sheet.n_rows == previous_sheet.shape[0] + 1:
            np.testing.assert_array_equal(sheet.strengths[1:], previous_sheet)
        previous_sheet = sheet.strengths.copy()
    assert free_le_seen > 0.05 * scale  # a leading-edge vortex was shed


def test_flat_plate_lesp_is_bound_circulation_over_pi_u_c() -> None:
    # Thin-airfoil theory, flat plate: A0 = Gamma / (pi U c) (gamma is the A0 term alone);
    # the first lumped vortex's share f is that of the 2D lumped-vortex plate. Mid-span of
    # an AR 8 lattice at 3 deg, steady, nothing shed.
    model = _model("shedding", crit=50.0, wing=_wing(6, 12, span=8.0), wake="rigid")
    pose = _pose(3.0)
    model.start(0.0, [pose])
    for n in range(1, 49):
        model.step(n * CHORD / 6, [pose])
    lesp = model.leading_edge_suction_parameters()[0]
    strip = model.circulation[0][-1] / (np.pi * CHORD)
    np.testing.assert_allclose(lesp[3:9], strip[3:9], rtol=0.03)
    # one panel: the whole circulation is the first vortex's (f = 1)
    assert first_panel_factor(np.array([0.0, 1.0])) == pytest.approx(np.pi)
    # continuum limit from above: 6 equal panels hold 0.893 of the thin-airfoil integral
    theta = np.arccos(1 - 2 / 6)
    assert first_panel_factor(np.linspace(0, 1, 7)) / (theta + np.sin(theta)) == (
        pytest.approx(0.8935, abs=5e-4))


def test_state_restore_round_trip_with_shed_rings() -> None:
    dt = CHORD / 4
    ref = _model("shedding")
    ref.start(0.0, [_ramp(0)])
    for n in range(1, 15):
        ref.step(n * dt, [_ramp(n)])
    saved = ref.state()
    assert saved.leading_edge_wakes is not None and np.any(saved.leading_edge_wakes[0].strengths)
    expected = [ref.step(n * dt, [_ramp(n)])[0].force for n in range(15, 19)]
    other = _model("shedding")
    other.start(0.0, [_ramp(0)])
    other.restore(saved)
    got = [other.step(n * dt, [_ramp(n)])[0].force for n in range(15, 19)]
    np.testing.assert_array_equal(np.array(got), np.array(expected))


def _impulsive_start(leading_edge: str, alpha_deg: float, steps: int) -> tuple[float, float]:
    """Mean normal-force coefficient and centre of pressure [chords from the leading edge]
    of an AR 4 plate (6 x 12 panels) started impulsively at alpha in a unit stream, over the
    travel from 2/3 of the steps to the end (free wake, U dt = c / 6)."""
    wing = LiftingSurface.from_planform(rectangular_planform(chord=CHORD, span=4.0), 6, 12,
                                        "cosine")
    model = _model(leading_edge, wing=wing)
    pose = _pose(alpha_deg)
    normal = pose.rotation[:, 2]
    model.start(0.0, [pose])
    cn, xcp = [], []
    for n in range(1, steps + 1):
        loads = model.step(n * CHORD / 6, [pose])[0]
        force = float(loads.force @ normal)
        if n > 2 * steps // 3:
            cn.append(force / (0.5 * 4.0 * CHORD))
            # moment about the leading edge (the pose's origin): M_y = -x_cp N
            xcp.append(-float(loads.moment[1]) / force)
    return float(np.mean(cn)), float(np.mean(xcp))


@pytest.mark.slow
def test_impulsive_start_at_30_deg_moves_the_centre_of_pressure_to_the_separated_plate() -> None:
    # A plate at 30 deg sheds a leading-edge vortex that moves the centre of pressure aft of the
    # attached flow's quarter chord. Reference: the separated flat plate of free-streamline
    # theory (Kirchhoff flow; Rayleigh 1876, Phil. Mag. 2, 430; Lamb, Hydrodynamics, art. 77):
    # normal force C_N = 2 pi sin a / (4 + pi sin a) = 0.564 and centre of pressure
    # 3 c cos a / (4 (4 + pi sin a)) ahead of the mid-chord, 0.383 c from the leading edge.
    # Measured 4-6 chords after the start: shedding 0.415 c (lesp 0.250 c), C_N 0.87 (lesp
    # 1.73). Tolerance 0.05 c on the centre of pressure (the lattice is 3D, AR 4, and the flow
    # still unsteady); the normal force must fall between the free-streamline value (a lower
    # bound that experiments exceed: its wake is at free-stream pressure) and the attached
    # lattice's (the lesp model, no vortex).
    a = np.radians(30.0)
    cn_ref = 2 * np.pi * np.sin(a) / (4 + np.pi * np.sin(a))
    xcp_ref = 0.5 - 0.75 * np.cos(a) / (4 + np.pi * np.sin(a))
    cn_shed, xcp_shed = _impulsive_start("shedding", 30.0, 36)
    cn_lesp, xcp_lesp = _impulsive_start("lesp", 30.0, 36)
    assert xcp_shed == pytest.approx(xcp_ref, abs=0.05)
    assert xcp_lesp == pytest.approx(0.25, abs=0.02)  # attached flow: the quarter chord
    assert cn_ref < cn_shed < cn_lesp


def test_vtk_wake_series_holds_the_leading_edge_sheets(tmp_path: Path) -> None:
    writer = VtkSeriesWriter(tmp_path)
    for n, model, loads in _shedding_run(steps=14):
        writer.add_step(n * CHORD / 4, model, [loads])
    writer.close()
    wake = read_vtk_xml(tmp_path / "vtk" / "wake_000013.vtp")
    grids = [*model.wakes, *model.leading_edge_wakes]
    assert np.any(model.leading_edge_wakes[0].strengths)
    np.testing.assert_array_equal(
        wake["points"], np.concatenate([w.nodes.reshape(-1, 3) for w in grids]))
    np.testing.assert_array_equal(
        wake["cell_data"]["circulation"], np.concatenate([w.strengths.ravel() for w in grids]))
