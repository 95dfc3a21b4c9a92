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


def test_newborn_vortex_leaves_the_wing_solution_of_the_held_sheets() -> None:
    # The vortex a strip sheds is born on the edge with the attached segment's core
    # (papilio.aero.vlm.leading_edge_shedding, "Where a new vortex is born"): in the step it is
    # shed it and the bound vorticity it leaves coincide, so the wing's circulations are those
    # of the same step with the sheets held (a model that cannot shed: lesp_critical = 50),
    # and the newborn carries exactly the excess of the would-be leading-edge circulation
    # over the limit. Checked on every step of the ramp where a strip sheds.
    dt = CHORD / 4
    shedding_model, held = _model("shedding"), _model("shedding", crit=50.0)
    shedding_model.start(0.0, [_ramp(0)])
    held.start(0.0, [_ramp(0)])
    checked = 0
    for n in range(1, 21):
        held.restore(shedding_model.state())
        before = shedding_model.leading_edge_wakes[0].strengths.copy()
        shedding_model.step(n * dt, [_ramp(n)])
        held.step(n * dt, [_ramp(n)])
        shed = shedding_model.shedding_strips()[0]
        assert not np.any(held.shedding_strips()[0])
        g, g_held = shedding_model.circulation[0], held.circulation[0]
        scale = np.abs(g_held).max()
        np.testing.assert_allclose(g, g_held, rtol=0, atol=1e-12 * scale)
        if np.any(shed):
            checked += 1
            sheet = shedding_model.leading_edge_wakes[0]
            previous = before[0] if before.shape[0] else np.zeros(g.shape[1])
            newborn = sheet.strengths[0] - previous  # attached-segment change = -free newborn
            lesp_held = held.leading_edge_suction_parameters()[0]
            excess = (np.sign(lesp_held) * CRIT - lesp_held) / lesp_held * (
                g_held[0] + held.leading_edge_wakes[0].strengths[0])
            np.testing.assert_allclose(newborn[shed], excess[shed], rtol=1e-9, atol=1e-12)
            np.testing.assert_array_equal(newborn[~shed], 0.0)
    assert checked >= 5


def _impulsive_start(leading_edge: str, alpha_deg: float, steps_per_chord: int = 6
                     ) -> tuple[float, float]:
    """Mean normal-force coefficient and centre of pressure [chords from the leading edge]
    of an AR 4 plate (6 x 12 panels) started impulsively at alpha in a unit stream, over the
    travel from 4 to 6 chords (free wake, U dt = c / steps_per_chord)."""
    wing = LiftingSurface.from_planform(rectangular_planform(chord=CHORD, span=4.0), 6, 12,
                                        "cosine")
    model = _model(leading_edge, wing=wing)
    pose = _pose(alpha_deg)
    normal = pose.rotation[:, 2]
    model.start(0.0, [pose])
    cn, xcp = [], []
    steps = 6 * steps_per_chord
    for n in range(1, steps + 1):
        loads = model.step(n * CHORD / steps_per_chord, [pose])[0]
        force = float(loads.force @ normal)
        if n > 2 * steps // 3:
            cn.append(force / (0.5 * 4.0 * CHORD))
            # moment about the leading edge (the pose's origin): M_y = -x_cp N
            xcp.append(-float(loads.moment[1]) / force)
    return float(np.mean(cn)), float(np.mean(xcp))


@pytest.mark.slow
def test_impulsive_start_at_30_deg_moves_the_centre_of_pressure_aft_converged_in_the_step(
) -> None:
    # A plate at 30 deg sheds a leading-edge vortex that moves the centre of pressure aft of the
    # attached flow's quarter chord, toward the separated flat plate of free-streamline theory
    # (Kirchhoff flow; Rayleigh 1876, Phil. Mag. 2, 430; Lamb, Hydrodynamics, art. 77):
    # normal force C_N = 2 pi sin a / (4 + pi sin a) = 0.564 and centre of pressure
    # 3 c cos a / (4 (4 + pi sin a)) ahead of the mid-chord, 0.383 c from the leading edge.
    # Measured 4-6 chords after the start with the solver's default sheet core (0.6 mean
    # chords): 0.302 c and C_N 1.19 at U dt = c/6, 0.323 c and 1.22 at c/12 (lesp: 0.250 c,
    # 1.73). Asserted: the result converges with the step (C_N within 5%, x_cp within 0.03 c
    # when the step halves; papilio's placement before, a newborn vortex a quarter step off the
    # edge, moved x_cp from 0.42 to 0.59 c and C_N by 37%), the centre of pressure lies at
    # least 0.04 c aft of the quarter chord and not beyond Rayleigh's by more than 0.03 c, and
    # the normal force between the free-streamline value (a lower bound that experiments
    # exceed: its wake is at free-stream pressure) and the attached lattice's.
    a = np.radians(30.0)
    cn_ref = 2 * np.pi * np.sin(a) / (4 + np.pi * np.sin(a))
    xcp_ref = 0.5 - 0.75 * np.cos(a) / (4 + np.pi * np.sin(a))
    cn_shed, xcp_shed = _impulsive_start("shedding", 30.0)
    cn_fine, xcp_fine = _impulsive_start("shedding", 30.0, steps_per_chord=12)
    cn_lesp, xcp_lesp = _impulsive_start("lesp", 30.0)
    assert cn_fine == pytest.approx(cn_shed, rel=0.05)
    assert xcp_fine == pytest.approx(xcp_shed, abs=0.03)
    assert xcp_lesp == pytest.approx(0.25, abs=0.02)  # attached flow: the quarter chord
    for cn, xcp in ((cn_shed, xcp_shed), (cn_fine, xcp_fine)):
        assert 0.25 + 0.04 <= xcp <= xcp_ref + 0.03
        assert cn_ref < cn < cn_lesp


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
