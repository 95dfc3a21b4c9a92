"""Mirror symmetry of the vortex lattice (papilio.aero.vlm.mirror) against the full computation.

The mirrored model computes one wing of a symmetric pair and reflects it; the full model
computes both. In exact arithmetic the two are the same flow, so every load, circulation and
wake node must agree to round-off. A free wake amplifies round-off, and the full model's own
left and right halves drift apart by it (its departure from symmetry); the mirrored model is
symmetric exactly, so it must also agree with the *symmetric part* of the full model's
solution (the average of each wing and the reflection of the other) to round-off.
"""

import numpy as np
import pytest

from papilio.aero import SurfaceKinematics
from papilio.aero.vlm import LiftingSurface, VortexLatticeModel, mirror_nodes, rectangular_planform
from papilio.aero.vlm.mirror import MirrorPair, MirrorSymmetry, MirrorSymmetryWarning
from papilio.dynamics.frames import rot_x
from papilio.errors import ConfigError

ROUND_OFF = 1e-12  # relative to each quantity's largest magnitude

AXIS_Y = 1  # the pairs below mirror across the x-z plane


def _pair(reversed_columns: bool, nc: int = 3, ns: int = 5) -> list[LiftingSurface]:
    """Right and left half-wings of a rectangular wing, the left mirrored in y."""
    right = LiftingSurface.from_planform(rectangular_planform(1.0, 2.0), nc, ns, name="right")
    if reversed_columns:  # papilio.geometry.mirror_nodes: spanwise order reversed
        left = mirror_nodes(right.nodes, axis=AXIS_Y)
    else:  # the same surface-frame mesh, placed by a reflected frame (the butterfly's way)
        left = right.nodes
    return [right, LiftingSurface(left, name="left")]


def _pose(reversed_columns: bool, asymmetry: float = 0.0):
    amplitude, omega = np.radians(30.0), 2.0 * np.pi / 4.0
    flip = np.diag([1.0, -1.0, -1.0])  # left-wing frame: node for node, y and normal flipped

    def pose(t: float) -> list[SurfaceKinematics]:
        phi = amplitude * np.sin(omega * t)
        rate = amplitude * omega * np.cos(omega * t)
        phi_left = phi * (1.0 + asymmetry)
        right = SurfaceKinematics(np.zeros(3), rot_x(phi), np.zeros(3), np.array([rate, 0, 0]))
        rot_left = rot_x(-phi_left) if reversed_columns else rot_x(-phi_left) @ flip
        left = SurfaceKinematics(np.zeros(3), rot_left, np.zeros(3),
                                 np.array([-rate * (1.0 + asymmetry), 0, 0]))
        return [right, left]

    return pose


def _model(reversed_columns: bool, mirror: bool, **kwargs) -> VortexLatticeModel:
    alpha = np.radians(5.0)
    return VortexLatticeModel(
        _pair(reversed_columns), density=1.0, freestream=(np.cos(alpha), 0.0, np.sin(alpha)),
        wake="free", mirror=[(1, 0)] if mirror else None, mirror_axis=AXIS_Y, **kwargs,
    )


def _run(model: VortexLatticeModel, pose, steps: int, dt: float = 0.08):
    model.start(0.0, pose(0.0))
    return [model.step(n * dt, pose(n * dt)) for n in range(1, steps + 1)]


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


@pytest.mark.parametrize("reversed_columns", [False, True])
def test_mirror_equals_the_full_computation(reversed_columns: bool) -> None:
    pose = _pose(reversed_columns)
    full, mirrored = _model(reversed_columns, False), _model(reversed_columns, True)
    loads_full, loads_mirror = _run(full, pose, 40), _run(mirrored, pose, 40)
    assert mirrored.mirror is not None
    assert mirrored.mirror.pairs[0].reversed_columns is reversed_columns
    for step_full, step_mirror in zip(loads_full, loads_mirror, strict=True):
        for lf, lm in zip(step_full, step_mirror, strict=True):
            for name in ("force", "moment", "panel_forces", "panel_points", "pressure_jump"):
                assert _rel(getattr(lm, name), getattr(lf, name)) < ROUND_OFF, name
    sf, sm = full.state(), mirrored.state()
    for i in range(2):
        assert _rel(sm.circulation[i], sf.circulation[i]) < ROUND_OFF
        assert _rel(sm.wakes[i].nodes, sf.wakes[i].nodes) < ROUND_OFF
        assert _rel(sm.wakes[i].strengths, sf.wakes[i].strengths) < ROUND_OFF
        assert _rel(sm.wake_velocity[i], sf.wake_velocity[i]) < ROUND_OFF
    points = np.random.default_rng(0).normal(size=(20, 3))
    assert _rel(mirrored.induced_velocity(points), full.induced_velocity(points)) < ROUND_OFF
    op_full, op_mirror = full.added_mass_operator(), mirrored.added_mass_operator()
    assert _rel(op_mirror.influence, op_full.influence) < ROUND_OFF


def test_mirror_is_the_symmetric_part_of_a_long_free_wake_run() -> None:
    """After 100 free-wake steps the mirrored model is exactly symmetric and equals the mean
    of the full model's halves (which differ from each other by round-off)."""
    pose = _pose(False)
    full, mirrored = _model(False, False), _model(False, True)
    _run(full, pose, 100)
    _run(mirrored, pose, 100)
    sf, sm = full.state(), mirrored.state()
    sym = MirrorSymmetry([MirrorPair(1, 0)], 2, AXIS_Y)
    pair = sym.pairs[0]
    symmetric_nodes = 0.5 * (sf.wakes[0].nodes + sym.nodes(pair, sf.wakes[1].nodes))
    assert np.array_equal(sm.wakes[1].nodes, sym.nodes(pair, sm.wakes[0].nodes))
    assert _rel(sm.wakes[0].nodes, symmetric_nodes) < ROUND_OFF
    symmetric_circulation = 0.5 * (sf.circulation[0] + sym.circulation(pair, sf.circulation[1]))
    assert _rel(sm.circulation[0], symmetric_circulation) < ROUND_OFF


def test_mixed_precision_wake_keeps_the_mirror_exact() -> None:
    pose = _pose(False)
    model = _model(False, True, wake_precision="mixed")
    loads = _run(model, pose, 30)
    side = max(abs(step[0].force[AXIS_Y] + step[1].force[AXIS_Y]) for step in loads)
    assert side == 0.0


def test_restore_continues_a_mirrored_run_identically() -> None:
    pose = _pose(False)
    a = _model(False, True)
    _run(a, pose, 12)
    saved = a.state()
    tail_a = [a.step(n * 0.08, pose(n * 0.08)) for n in range(13, 19)]
    b = _model(False, True)
    b.restore(saved)
    tail_b = [b.step(n * 0.08, pose(n * 0.08)) for n in range(13, 19)]
    assert b.mirror is not None
    for la, lb in zip(tail_a, tail_b, strict=True):
        assert np.array_equal(la[0].force, lb[0].force)
        assert np.array_equal(la[1].moment, lb[1].moment)


def test_asymmetric_kinematics_are_refused_or_computed_in_full() -> None:
    pose = _pose(False, asymmetry=1e-3)
    with pytest.raises(ConfigError, match="not the reflection"):
        _run(_model(False, True), pose, 3)
    lenient = _model(False, True, mirror_strict=False)
    full = _model(False, False)
    with pytest.warns(MirrorSymmetryWarning, match="dropped"):
        loads_lenient = _run(lenient, pose, 10)
    loads_full = _run(full, pose, 10)
    assert lenient.mirror is None  # dropped at the first (asymmetric) step
    for a, b in zip(loads_lenient, loads_full, strict=True):
        assert np.array_equal(a[1].force, b[1].force)


def test_asymmetric_state_is_not_restored_as_mirrored() -> None:
    pose = _pose(False)
    full = _model(False, False)
    _run(full, pose, 5)
    state = full.state()
    state.wakes[1].nodes[-1] += 1e-3  # a left wake that is not the right's image
    with pytest.raises(ConfigError, match="restored"):
        _model(False, True).restore(state)


def test_free_stream_across_the_plane_is_refused() -> None:
    with pytest.raises(ConfigError, match="free stream"):
        VortexLatticeModel(_pair(False), freestream=(1.0, 0.1, 0.0), mirror=[(1, 0)],
                           mirror_axis=AXIS_Y)
    with pytest.raises(ConfigError, match="exactly once"):
        VortexLatticeModel(_pair(False), mirror=[(1, 1)], mirror_axis=AXIS_Y)


def test_mirror_with_the_tree_code_stays_within_its_accuracy() -> None:
    """wake_solver = "tree": the tree holds the source wake only and is evaluated at the
    source targets and their reflections; the loads stay within the tree's 0.1% of direct
    (issue 14's bound; measured 3.5e-5)."""
    pose = _pose(False)
    direct = _run(_model(False, False, wake_solver="direct"), pose, 40)
    tree_model = _model(False, True, wake_solver="tree")
    tree = _run(tree_model, pose, 40)
    assert tree_model._tree is not None and tree_model.mirror is not None
    f_direct = np.array([[ld.force for ld in step] for step in direct])
    f_tree = np.array([[ld.force for ld in step] for step in tree])
    assert _rel(f_tree, f_direct) < 1e-3
