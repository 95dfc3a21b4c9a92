"""Biot-Savart kernels against closed forms and against each other."""

import numpy as np
from numba import njit

from papilio.aero.vlm.kernels import (
    _seeded_sqrt,
    add_lattice_velocities,
    lattice_velocities,
    lattice_velocities_mixed,
    ring_normal_influence,
    segment_velocities,
)
from papilio.aero.vlm.segments import net_segment_strengths


def _as_segments(nodes: np.ndarray, rings: np.ndarray):
    """Every unique segment of a (R+1, C+1, 3) lattice as start/end/strength arrays."""
    span, chord = net_segment_strengths(rings)
    starts, ends, strengths = [], [], []
    for i in range(nodes.shape[0]):
        for j in range(nodes.shape[1] - 1):
            starts.append(nodes[i, j])
            ends.append(nodes[i, j + 1])
            strengths.append(span[i, j])
    for i in range(nodes.shape[0] - 1):
        for j in range(nodes.shape[1]):
            starts.append(nodes[i, j])
            ends.append(nodes[i + 1, j])
            strengths.append(chord[i, j])
    return np.array(starts).T.copy(), np.array(ends).T.copy(), np.array(strengths)


def test_long_straight_segment_matches_infinite_line() -> None:
    # Gamma / (2 pi h) tangential, for a line 1e4 h long on each side: relative error ~ 1e-8
    h = 0.3
    out = np.zeros((3, 1))
    segment_velocities(np.array([[0.0], [h], [0.0]]), np.array([[-3e3], [0.0], [0.0]]),
                       np.array([[3e3], [0.0], [0.0]]), np.array([2.0]), 0.0, out)
    np.testing.assert_allclose(out[:, 0], [0.0, 0.0, 2.0 / (2 * np.pi * h)], rtol=1e-7)


def test_finite_segment_matches_closed_form_angles() -> None:
    # v = Gamma / (4 pi h) (cos a1 - cos a2) at distance h from the segment's line
    a, b, p = np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.2, 0.5, 0.0])
    h = 0.5
    cos1 = (p - a) @ (b - a) / np.linalg.norm(p - a)
    cos2 = (p - b) @ (b - a) / np.linalg.norm(p - b)
    out = np.zeros((3, 1))
    segment_velocities(p[:, None], a[:, None], b[:, None], np.array([1.0]), 0.0, out)
    np.testing.assert_allclose(out[2, 0], (cos1 - cos2) / (4 * np.pi * h), rtol=1e-13)


def test_core_bounds_velocity_and_vanishes_on_the_line() -> None:
    out = np.zeros((3, 2))
    pts = np.array([[0.5, 0.5], [1e-9, 0.0], [0.0, 0.0]])  # near the line, on the line
    segment_velocities(pts, np.zeros((3, 1)), np.array([[1.0], [0.0], [0.0]]), np.ones(1),
                       0.01**2, out)
    assert np.all(np.isfinite(out))
    assert np.abs(out).max() < 1.0 / (4 * np.pi * 0.01)  # bounded by Gamma / (4 pi rc)
    np.testing.assert_allclose(out[:, 1], 0.0, atol=1e-12)


@njit(fastmath=True, cache=False)  # as the kernel compiles it (FMA contraction)
def _seeded_sqrt_of(x: np.ndarray) -> np.ndarray:
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = _seeded_sqrt(x[i])
    return out


def test_seeded_square_root_is_the_float64_square_root_to_one_ulp() -> None:
    # the lattice kernel's node distances (kernels._seeded_sqrt): float32 seed + two Newton
    # steps; squared distances in m^2 from 1e-36 (1e-18 m) to 1e36
    x = 10.0 ** np.random.default_rng(11).uniform(-36.0, 36.0, 200_000)
    x = np.concatenate([[0.0, 1e-40, 1.0, 2.0, 3.0], x])
    got = _seeded_sqrt_of(x)
    exact = np.sqrt(x)
    assert got[0] == 0.0
    np.testing.assert_array_less(np.abs(got[1:] - exact[1:]), 1.01 * np.spacing(exact[1:]))
    assert np.mean(got == exact) > 0.999  # nearly always the correctly rounded root


def test_lattice_kernel_equals_segment_by_segment_sum() -> None:
    rng = np.random.default_rng(3)
    nodes = rng.random((7, 5, 3))
    rings = rng.standard_normal((6, 4))
    targets = rng.random((3, 70))  # not a multiple of the kernel's chunk
    starts, ends, strengths = _as_segments(nodes, rings)
    reference = np.zeros_like(targets)
    segment_velocities(targets, starts, ends, strengths, 1e-4, reference)
    span, chord = net_segment_strengths(rings)
    out = np.zeros_like(targets)
    lattice_velocities(targets, np.ascontiguousarray(np.moveaxis(nodes, -1, 0)), span, chord,
                       np.full(7, 1e-4), out)
    np.testing.assert_allclose(out, reference, rtol=1e-11, atol=1e-12 * np.abs(reference).max())


def test_ring_influence_equals_sum_of_its_four_segments() -> None:
    rng = np.random.default_rng(4)
    nodes = rng.random((3, 4, 3))
    points = rng.random((20, 3))
    normals = rng.standard_normal((20, 3))
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    out = np.empty((20, 6))
    ring_normal_influence(points, normals, nodes, np.full(3, 1e-6), out)
    for i in range(2):
        for j in range(3):
            rings = np.zeros((2, 3))
            rings[i, j] = 1.0
            starts, ends, strengths = _as_segments(nodes, rings)
            v = np.zeros((3, 20))
            segment_velocities(points.T.copy(), starts, ends, strengths, 1e-6, v)
            np.testing.assert_allclose(out[:, i * 3 + j], np.einsum("ij,ji->i", normals, v),
                                       rtol=1e-11, atol=1e-13)


def test_zero_length_segments_and_targets_on_nodes_give_zero_not_nan() -> None:
    # a lattice whose last column collapses to one node (a wing closed to a point at its tip)
    nodes = np.zeros((3, 3, 3))
    nodes[..., 0] = np.array([0.0, 0.5, 1.0])[:, None]
    nodes[..., 1] = np.array([0.0, 1.0, 1.0])[None, :]
    nodes[:, 2, 0] = 0.5  # tip column: one point
    rings = np.ones((2, 2))
    span, chord = net_segment_strengths(rings)
    targets = np.ascontiguousarray(nodes.reshape(-1, 3).T)  # every node, tip point included
    out = np.zeros_like(targets)
    lattice_velocities(targets, np.ascontiguousarray(np.moveaxis(nodes, -1, 0)), span, chord,
                       np.zeros(3), out)
    assert np.all(np.isfinite(out))
    starts, ends, strengths = _as_segments(nodes, rings)
    direct = np.zeros_like(targets)
    segment_velocities(targets, starts, ends, strengths, 0.0, direct)
    assert np.all(np.isfinite(direct))
    np.testing.assert_allclose(out, direct, rtol=1e-12, atol=1e-12)


def test_mixed_kernel_matches_double_on_a_rolled_up_wake() -> None:
    """lattice_velocities_mixed (float32 per-segment arithmetic) against the float64 kernel:
    the velocity two flapping wings' free wakes (the flapping-wing benchmark, 4 x 16 panels,
    80 steps, the solver's growing cores) induce on every wake node, RMS error <= 1e-5 and
    largest <= 1e-4 of the RMS velocity (float32 resolves 6e-8; the sums over a few hundred
    rows cost a factor ~100 at most).
    """
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
    import flapping_wing as fw

    model = fw.build_model(4, 16, "free")
    model.start(0.0, fw.kinematics(0.0))
    for n in range(1, 81):
        model.step(n * fw.DT_S, fw.kinematics(n * fw.DT_S))
    targets = np.ascontiguousarray(np.concatenate([w.nodes.reshape(-1, 3) for w in model.wakes]).T)
    ref = np.zeros_like(targets)
    out = np.zeros_like(targets)
    for wake in model.wakes:
        span, chord = net_segment_strengths(wake.strengths)
        nodes = np.ascontiguousarray(wake.nodes.transpose(2, 0, 1))
        cores = model._wake_row_cores(wake)
        lattice_velocities(targets, nodes, span, chord, cores, ref)
        lattice_velocities_mixed(targets, nodes, span, chord, cores, out)
    scale = np.sqrt(np.mean(np.sum(ref**2, axis=0)))
    err = np.linalg.norm(out - ref, axis=0)
    assert 0.0 < np.sqrt(np.mean(err**2)) / scale <= 1e-5
    assert err.max() / scale <= 1e-4


def test_mixed_kernel_on_degenerate_segments_and_a_random_lattice() -> None:
    """Zero-length segments and targets on nodes give 0, not NaN, in float32 too; a random
    lattice (70 targets: not a multiple of the chunk) agrees with the float64 kernel to 1e-5.
    """
    nodes = np.zeros((3, 3, 3))
    nodes[..., 0] = np.array([0.0, 0.5, 1.0])[:, None]
    nodes[..., 1] = np.array([0.0, 1.0, 1.0])[None, :]
    nodes[:, 2, 0] = 0.5
    span, chord = net_segment_strengths(np.ones((2, 2)))
    targets = np.ascontiguousarray(nodes.reshape(-1, 3).T)
    soa = np.ascontiguousarray(np.moveaxis(nodes, -1, 0))
    ref = np.zeros_like(targets)
    out = np.zeros_like(targets)
    lattice_velocities(targets, soa, span, chord, np.zeros(3), ref)
    lattice_velocities_mixed(targets, soa, span, chord, np.zeros(3), out)
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(out, ref, rtol=1e-5, atol=1e-5 * np.abs(ref).max())
    rng = np.random.default_rng(3)
    nodes = rng.random((7, 5, 3))
    span, chord = net_segment_strengths(rng.standard_normal((6, 4)))
    targets = rng.random((3, 70))
    soa = np.ascontiguousarray(np.moveaxis(nodes, -1, 0))
    ref = np.zeros_like(targets)
    out = np.zeros_like(targets)
    lattice_velocities(targets, soa, span, chord, np.full(7, 1e-4), ref)
    lattice_velocities_mixed(targets, soa, span, chord, np.full(7, 1e-4), out)
    scale = np.sqrt(np.mean(np.sum(ref**2, axis=0)))
    assert np.linalg.norm(out - ref, axis=0).max() / scale <= 1e-5


def test_one_pass_over_blocks_equals_one_call_per_block_to_the_bit() -> None:
    """add_lattice_velocities: blocks of 70, 0, 33 and 130 targets (not multiples of either
    chunk), each with its core floor (0: the rows' own cores) and precision, added to nonzero
    outputs, give exactly the bits of one lattice_velocities / lattice_velocities_mixed call
    per block with the rows' cores raised to the floor."""
    rng = np.random.default_rng(5)
    nodes = np.ascontiguousarray(rng.random((3, 9, 6)))
    span, chord = net_segment_strengths(rng.standard_normal((8, 5)))
    cores = rng.uniform(1e-5, 4e-4, 9)
    sizes, floors, mixed = (70, 0, 33, 130), (0.0, 1e-4, 2e-4, 3e-4), (False, False, True, False)
    targets = [rng.random((3, m)) for m in sizes]
    start = [rng.standard_normal((3, m)) for m in sizes]
    expected = [s.copy() for s in start]
    for x, out, floor, is_mixed in zip(targets, expected, floors, mixed, strict=True):
        kernel = lattice_velocities_mixed if is_mixed else lattice_velocities
        kernel(x, nodes, span, chord, np.maximum(cores, floor), out)
    got = [s.copy() for s in start]
    add_lattice_velocities(list(zip(targets, got, floors, mixed, strict=True)), nodes, span,
                           chord, cores)
    for g, e, s in zip(got, expected, start, strict=True):
        assert np.array_equal(g, e)
        assert g.size == 0 or not np.array_equal(g, s)  # something was added
