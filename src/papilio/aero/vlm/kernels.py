"""Biot-Savart kernels: the hot loops of the vortex-lattice method, compiled with Numba.

All kernels are float64 (but :func:`lattice_velocities_mixed`), parallel over *targets* (each
thread owns its output rows, so there are no write races) and cached on disk after the first
compilation. The two lattice kernels are one source compiled per precision
(:func:`_lattice_kernel`).

Regularization
--------------
A straight segment from ``a`` to ``b`` of circulation ``gamma`` induces at ``p``::

    v = gamma / (4 pi) * (r1 x r2) / (|r1 x r2|^2 + (rc |r0|)^2) * r0 . (r1/|r1| - r2/|r2|)

with ``r0 = b - a``, ``r1 = p - a``, ``r2 = p - b``. Since ``|r1 x r2| = h |r0|`` with ``h``
the distance from the segment's line, the core term turns the classical ``1/h`` singularity
into ``h / (h^2 + rc^2)`` (a Rosenhead-type finite core of radius ``rc`` [m]): the velocity
is bounded everywhere and vanishes on the segment's own line, so a segment induces nothing at
its own midpoint. ``rc = 0`` gives the classical singular law away from the line.
"""

# ruff: noqa: I001 - the .cpu import must precede Numba's
from __future__ import annotations

import numpy as np

# papilio's Numba settings must be in place before Numba is imported (see .cpu)
from papilio.aero.vlm import cpu as _cpu  # noqa: F401

from numba import njit, prange  # noqa: E402
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

_INV_4PI = 1.0 / (4.0 * np.pi)
# Added to the kernel's denominator (m^6): a target on a segment's end node (wake nodes are),
# or a zero-length segment (a planform closed to a point at the tip), then gives 0, not 0/0.
_TINY = 1e-300
# Targets per chunk in lattice_velocities: a chunk's row buffers (2 x 4 x columns x chunk
# doubles) stay in the L1/L2 cache for the lattices papilio meets (tens of columns).
_CHUNK = 32


@njit(parallel=True, fastmath=True, cache=True, nogil=True, error_model="numpy")
def segment_velocities(
    targets: FloatArray,
    starts: FloatArray,
    ends: FloatArray,
    strengths: FloatArray,
    core_radius_sq: float,
    out: FloatArray,
) -> None:
    """Add the velocity induced by straight vortex segments at target points to ``out``.

    Parameters
    ----------
    targets
        (3, M) target coordinates [m] (structure of arrays for vectorization).
    starts, ends
        (3, N) segment start and end coordinates [m].
    strengths
        (N,) segment circulations [m^2/s], positive by the right-hand rule about start->end.
    core_radius_sq
        Squared core radius rc^2 [m^2].
    out
        (3, M) velocities [m/s], incremented in place.
    """
    m_targets = targets.shape[1]
    n_segments = starts.shape[1]
    ax, ay, az = starts[0], starts[1], starts[2]
    bx, by, bz = ends[0], ends[1], ends[2]
    for m in prange(m_targets):
        px = targets[0, m]
        py = targets[1, m]
        pz = targets[2, m]
        u = 0.0
        v = 0.0
        w = 0.0
        for n in range(n_segments):
            du, dv, dw = segment_from_endpoints(
                px, py, pz, ax[n], ay[n], az[n], bx[n], by[n], bz[n], strengths[n],
                core_radius_sq,
            )
            u += du
            v += dv
            w += dw
        out[0, m] += _INV_4PI * u
        out[1, m] += _INV_4PI * v
        out[2, m] += _INV_4PI * w


@njit(parallel=True, fastmath=True, cache=True, nogil=True, error_model="numpy")
def ring_normal_influence(
    points: FloatArray,
    normals: FloatArray,
    ring_nodes: FloatArray,
    row_core_radius_sq: FloatArray,
    out: FloatArray,
) -> None:
    """Normal velocity at points induced by unit-strength vortex rings of a lattice.

    Each unique segment is evaluated once per point and shared by the two rings beside it:
    ring (i, j) = spanwise (i, j) + chordwise (i, j + 1) - spanwise (i + 1, j)
    - chordwise (i, j), with segments oriented as in :func:`lattice_velocities`.

    Parameters
    ----------
    points
        (M, 3) collocation points [m].
    normals
        (M, 3) unit normals at the points.
    ring_nodes
        (R + 1, C + 1, 3) ring corner nodes [m]; ring (i, j) runs
        (i, j) -> (i, j+1) -> (i+1, j+1) -> (i+1, j) -> (i, j).
    row_core_radius_sq
        (R + 1,) squared core radius [m^2] of the spanwise segments on each node row; a
        chordwise segment between rows i and i + 1 uses row i + 1's value (the same rule as
        :func:`lattice_velocities`, so that coinciding segments of two lattices cancel).
    out
        (M, R * C) influence coefficients [m^-1] (row-major ring index ``i * C + j``),
        overwritten.
    """
    n_node_rows = ring_nodes.shape[0]
    n_cols = ring_nodes.shape[1] - 1
    for m in prange(points.shape[0]):
        px = points[m, 0]
        py = points[m, 1]
        pz = points[m, 2]
        nx = normals[m, 0]
        ny = normals[m, 1]
        nz = normals[m, 2]
        rows = np.empty((2, 4, n_cols + 1))
        span = np.empty((2, n_cols))
        chord = np.empty(n_cols + 1)
        for i in range(n_node_rows):
            cur = rows[i % 2]
            prev = rows[(i + 1) % 2]
            for j in range(n_cols + 1):
                rx = px - ring_nodes[i, j, 0]
                ry = py - ring_nodes[i, j, 1]
                rz = pz - ring_nodes[i, j, 2]
                cur[0, j] = rx
                cur[1, j] = ry
                cur[2, j] = rz
                cur[3, j] = np.sqrt(rx * rx + ry * ry + rz * rz)
            core_sq = row_core_radius_sq[i]
            span_cur = span[i % 2]
            for j in range(n_cols):
                du, dv, dw = _segment_from_distances(
                    cur[0, j], cur[1, j], cur[2, j], cur[3, j],
                    cur[0, j + 1], cur[1, j + 1], cur[2, j + 1], cur[3, j + 1],
                    1.0, core_sq,
                )
                span_cur[j] = du * nx + dv * ny + dw * nz
            if i > 0:
                span_prev = span[(i + 1) % 2]
                for j in range(n_cols + 1):
                    du, dv, dw = _segment_from_distances(
                        prev[0, j], prev[1, j], prev[2, j], prev[3, j],
                        cur[0, j], cur[1, j], cur[2, j], cur[3, j],
                        1.0, core_sq,
                    )
                    chord[j] = du * nx + dv * ny + dw * nz
                base = (i - 1) * n_cols
                for j in range(n_cols):
                    out[m, base + j] = _INV_4PI * (
                        span_prev[j] - span_cur[j] + chord[j + 1] - chord[j]
                    )


@njit(fastmath=True, cache=True, nogil=True, inline="always", error_model="numpy")
def _segment_from_distances(
    r1x: float, r1y: float, r1z: float, n1: float,
    r2x: float, r2y: float, r2z: float, n2: float,
    strength: float, core_radius_sq: float,
) -> tuple[float, float, float]:
    """4 pi times the velocity of a segment a->b at p, from r1 = p - a, r2 = p - b, norms."""
    return _segment_kernel(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, strength, core_radius_sq,
                           _TINY)


@njit(fastmath=True, cache=True, nogil=True, inline="always", error_model="numpy")
def _segment_kernel(r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, strength, core_radius_sq,  # noqa: ANN001
                    tiny) -> tuple[float, float, float]:  # noqa: ANN001
    """:func:`_segment_from_distances` in the arguments' precision, ``tiny`` the guard."""
    # One division per interaction: r0.(r1/|r1| - r2/|r2|) over the core-regularized
    # |r1 x r2|^2, with both distances brought onto a common denominator.
    r0x = r1x - r2x
    r0y = r1y - r2y
    r0z = r1z - r2z
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    cross_sq = cx * cx + cy * cy + cz * cz
    l0_sq = r0x * r0x + r0y * r0y + r0z * r0z
    dot = (r0x * r1x + r0y * r1y + r0z * r1z) * n2 - (r0x * r2x + r0y * r2y + r0z * r2z) * n1
    k = strength * dot / ((cross_sq + core_radius_sq * l0_sq) * n1 * n2 + tiny)
    return k * cx, k * cy, k * cz


@njit(fastmath=True, cache=True, nogil=True, inline="always", error_model="numpy")
def segment_from_endpoints(
    px: float, py: float, pz: float, ax: float, ay: float, az: float,
    bx: float, by: float, bz: float, strength: float, core_radius_sq: float,
) -> tuple[float, float, float]:
    """4 pi times the velocity of a segment a->b at p (the direct sums' one formula).

    Used by :func:`segment_velocities` and the tree's near field
    (:mod:`papilio.aero.vlm.tree`); the distances go to :func:`_segment_from_distances`.
    """
    r1x = px - ax
    r1y = py - ay
    r1z = pz - az
    r2x = px - bx
    r2y = py - by
    r2z = pz - bz
    n1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    return _segment_from_distances(
        r1x, r1y, r1z, n1, r2x, r2y, r2z, n2, strength, core_radius_sq
    )


@njit(fastmath=True, cache=True, nogil=True, inline="always", error_model="numpy")
def _seeded_sqrt(x: float) -> float:
    """sqrt(x) for float64 ``x >= 0``, from a float32 square root refined by two Newton steps.

    Why: the lattice kernel takes one square root per target and node, and float64 square
    roots are slow on the vector units (on the project machine they are a fifth of the
    kernel's time: the node loop took 6.1-7.8 ms with them, 2.9-3.0 ms without, of 17-20 ms).
    A float32 square root and a float32 reciprocal cost about half as much per lane; two
    Newton steps ``n <- n + (x - n^2) * (0.5 / s)`` with that reciprocal bring the 24-bit
    seed to the float64 result: measured over 2e6 values log-uniform in 1e-36 .. 1e36, all
    within 1 ulp of ``np.sqrt`` and 99.99995% equal to it
    (``tests/aero/test_aero_vlm_kernels.py``); 0 gives 0 (the guard 1e-30 keeps the
    reciprocal finite). Below float32's range (x < 1e-45, distances under 3e-23 m) the result
    is not the square root, which no lattice in metres meets.
    """
    s32 = np.sqrt(np.float32(x))
    h = np.float64(np.float32(0.5) / (s32 + np.float32(1e-30)))
    n = np.float64(s32)
    n = n + (x - n * n) * h
    return n + (x - n * n) * h


def _chunk_body(work: type, chunk: int, tiny: float, row_sums: bool):  # noqa: ANN202
    """The lattice kernels' work on one chunk of targets, in one working precision.

    Parameters
    ----------
    work
        ``np.float64`` or ``np.float32``: the type of the per-segment arithmetic (the
        target-to-node distances, the strengths, the core radius and the segment sums).
    chunk
        Most targets per chunk (a compile-time constant, so the inner loops vectorize).
    tiny
        Guard added to the kernel's denominator (:data:`_TINY`, :data:`_TINY32`).
    row_sums
        Sum each node row's segments in ``work`` and add the row to a float64 total
        (float32); ``False``: every segment straight into the total (float64).

    Returns
    -------
    numba.core.registry.CPUDispatcher
        ``body(targets, m0, n_here, nodes, span_strengths, chord_strengths,
        row_core_radius_sq, floor_sq, out)``, inlined into its callers: adds the velocity at
        targets ``m0 .. m0 + n_here - 1`` (``n_here <= chunk``) to the same columns of ``out``,
        each segment with the squared core ``max(row_core_radius_sq[row], floor_sq)`` [m^2]
        (``floor_sq = 0`` leaves the rows' own cores). Arrays as in
        :func:`lattice_velocities`.

    Notes
    -----
    Numba caches a closure on disk like a module-level function, its key including the values
    it closes over (here a type, numbers and flags, the same in every process).
    """
    guard = work(tiny)
    # the float64 kernel's node distances by _seeded_sqrt; the mixed kernel's are stored in
    # float32, where the float64 square root it always had is kept
    seeded = work is np.float64

    def body(targets, m0, n_here, nodes, span_strengths, chord_strengths,  # noqa: ANN001
             row_core_radius_sq, floor_sq, out) -> None:  # noqa: ANN001
        n_rows = nodes.shape[1]
        n_cols = nodes.shape[2]
        # the innermost loops run over the chunk's targets (contiguous, SIMD-friendly), and
        # each node's distance to them is computed once and shared by the up to four
        # segments that meet at the node
        p = np.zeros((3, chunk))
        for k in range(n_here):
            p[0, k] = targets[0, m0 + k]
            p[1, k] = targets[1, m0 + k]
            p[2, k] = targets[2, m0 + k]
        total = np.zeros((3, chunk))
        # the segment sums in the working precision: the whole total (row_sums False)
        # or the current node row's (row_sums True, added to the total row by row)
        acc = np.zeros((3, chunk), dtype=work)
        # rows[i % 2, :, j, k]: p_k - node(i, j) and its norm, for the current and last
        # row, differences taken in float64 then stored in the working precision
        rows = np.empty((2, 4, n_cols, chunk), dtype=work)
        for i in range(n_rows):
            cur = rows[i % 2]
            prev = rows[(i + 1) % 2]
            for j in range(n_cols):
                nx = nodes[0, i, j]
                ny = nodes[1, i, j]
                nz = nodes[2, i, j]
                for k in range(chunk):
                    rx = p[0, k] - nx
                    ry = p[1, k] - ny
                    rz = p[2, k] - nz
                    cur[0, j, k] = rx
                    cur[1, j, k] = ry
                    cur[2, j, k] = rz
                    if seeded:  # float64 kernel (see _seeded_sqrt)
                        cur[3, j, k] = _seeded_sqrt(rx * rx + ry * ry + rz * rz)
                    else:
                        cur[3, j, k] = np.sqrt(rx * rx + ry * ry + rz * rz)
            core_sq = work(max(row_core_radius_sq[i], floor_sq))
            # spanwise segments of row i, (i, j) -> (i, j + 1), and the chordwise ones
            # between rows i - 1 and i, (i - 1, j) -> (i, j): both segments that meet at
            # node (i, j) in one pass over the chunk (one read of the node's distances and
            # one update of the sums for two segments; 6% faster than two passes)
            if i == 0:
                for j in range(n_cols - 1):
                    _accumulate_segment(cur[:, j], cur[:, j + 1], work(span_strengths[i, j]),
                                        core_sq, guard, acc)
            else:
                for j in range(n_cols - 1):
                    _accumulate_two_segments(
                        cur[:, j], cur[:, j + 1], work(span_strengths[i, j]), prev[:, j],
                        work(chord_strengths[i - 1, j]), core_sq, guard, acc,
                    )
                _accumulate_segment(prev[:, n_cols - 1], cur[:, n_cols - 1],
                                    work(chord_strengths[i - 1, n_cols - 1]), core_sq, guard,
                                    acc)
            if row_sums:
                for k in range(chunk):
                    total[0, k] += acc[0, k]
                    total[1, k] += acc[1, k]
                    total[2, k] += acc[2, k]
                acc[:] = 0.0
        # one of the two is zero: the total (no row sums) or the last row's sums (added)
        for k in range(n_here):
            out[0, m0 + k] += _INV_4PI * (total[0, k] + acc[0, k])
            out[1, m0 + k] += _INV_4PI * (total[1, k] + acc[1, k])
            out[2, m0 + k] += _INV_4PI * (total[2, k] + acc[2, k])

    body.__name__ = body.__qualname__ = f"lattice_chunk_{work.__name__}"
    return njit(fastmath=True, cache=True, nogil=True, inline="always",
                error_model="numpy")(body)


def _lattice_kernel(work: type, chunk: int, tiny: float, row_sums: bool, doc: str):  # noqa: ANN202
    """Compile the lattice kernel for one working precision (one source, two kernels).

    Parameters
    ----------
    work, chunk, tiny, row_sums
        As in :func:`_chunk_body`: the working precision, targets per chunk, the
        denominator's guard and whether node rows are summed apart.
    doc
        The kernel's docstring.

    Returns
    -------
    numba.core.registry.CPUDispatcher
        The kernel, with the signature and behaviour of :func:`lattice_velocities`.
    """
    body = _chunk_body(work, chunk, tiny, row_sums)

    def kernel(targets, nodes, span_strengths, chord_strengths, row_core_radius_sq,  # noqa: ANN001
               out) -> None:  # noqa: ANN001
        n_targets = targets.shape[1]
        n_chunks = (n_targets + chunk - 1) // chunk
        for c in prange(n_chunks):
            m0 = c * chunk
            body(targets, m0, min(n_targets, m0 + chunk) - m0, nodes, span_strengths,
                 chord_strengths, row_core_radius_sq, 0.0, out)

    kernel.__doc__ = doc
    # its own name: Numba names the cache files after it (one index file per kernel)
    kernel.__name__ = kernel.__qualname__ = f"lattice_velocities_{work.__name__}"
    return njit(parallel=True, fastmath=True, cache=True, nogil=True, error_model="numpy")(kernel)


#: The lattice kernels' parameters (one signature, two precisions).
_LATTICE_PARAMETERS = """
    Parameters
    ----------
    targets
        (3, M) target points [m].
    nodes
        (3, R + 1, C + 1) lattice nodes [m].
    span_strengths
        (R + 1, C) net circulation [m^2/s] of the spanwise segments.
    chord_strengths
        (R, C + 1) net circulation [m^2/s] of the chordwise segments.
    row_core_radius_sq
        (R + 1,) squared core radius [m^2] of the spanwise segments of each node row; the
        chordwise segments ending on row i use row i's value.
    out
        (3, M) velocities [m/s], incremented in place.
    """

_LATTICE_DOC = """Add the velocity induced by a vortex-ring lattice, evaluated as unique segments.

    The lattice's segments are the ``(R + 1) x C`` spanwise segments (i, j) -> (i, j + 1) and
    the ``R x (C + 1)`` chordwise segments (i, j) -> (i + 1, j), each with the net strength of
    the rings on its two sides. Target-to-node distances are computed once per node and shared
    by the segments that meet there (a quarter of the square roots of a segment-by-segment
    evaluation), each square root by :func:`_seeded_sqrt` (within 1 ulp of the float64 square
    root). All float64 (compiled by :func:`_lattice_kernel`).
    """ + _LATTICE_PARAMETERS

lattice_velocities = _lattice_kernel(np.float64, _CHUNK, _TINY, False, _LATTICE_DOC)


@njit(fastmath=True, cache=True, nogil=True, inline="always", error_model="numpy")
def _accumulate_segment(start, end, strength, core_radius_sq, tiny, acc) -> None:  # noqa: ANN001
    """acc[:, k] += 4 pi * velocity of one segment at the chunk's target k.

    ``start[:3, k] = p_k - a`` and ``start[3, k] = |p_k - a|``; ``end`` likewise for b. All
    in one precision (float64, or float32 for :func:`lattice_velocities_mixed`), ``tiny``
    the denominator's guard in that precision.
    """
    if strength == 0.0:
        return
    for k in range(start.shape[1]):
        du, dv, dw = _segment_kernel(
            start[0, k], start[1, k], start[2, k], start[3, k],
            end[0, k], end[1, k], end[2, k], end[3, k], strength, core_radius_sq, tiny,
        )
        acc[0, k] += du
        acc[1, k] += dv
        acc[2, k] += dw


@njit(fastmath=True, cache=True, nogil=True, inline="always", error_model="numpy")
def _accumulate_two_segments(node, right, span_strength, below, chord_strength,  # noqa: ANN001
                             core_radius_sq, tiny, acc) -> None:  # noqa: ANN001
    """acc[:, k] += 4 pi * the velocity of the segments node -> right and below -> node.

    The spanwise segment from a node to its right neighbour and the chordwise one from the
    node below it, which meet at the node: arrays as in :func:`_accumulate_segment`, the
    strengths may be zero (such a segment adds 0).
    """
    for k in range(node.shape[1]):
        du, dv, dw = _segment_kernel(
            node[0, k], node[1, k], node[2, k], node[3, k],
            right[0, k], right[1, k], right[2, k], right[3, k], span_strength, core_radius_sq,
            tiny,
        )
        eu, ev, ew = _segment_kernel(
            below[0, k], below[1, k], below[2, k], below[3, k],
            node[0, k], node[1, k], node[2, k], node[3, k], chord_strength, core_radius_sq, tiny,
        )
        acc[0, k] += du + eu
        acc[1, k] += dv + ev
        acc[2, k] += dw + ew


# Targets per chunk of lattice_velocities_mixed: 64 float32 lanes are four 512-bit vectors.
_CHUNK32 = 64
# The float32 kernel's guard against 0/0 (targets on end nodes, zero-length segments): above
# float32's smallest normal number, far below any denominator a lattice in metres produces
# (1e-22 m^6 for a 10 um segment 1 mm from its target).
_TINY32 = 1e-37

_MIXED_DOC = """:func:`lattice_velocities` with the per-segment arithmetic in float32.

    Why: the per-segment division is the kernel's bottleneck, and float32 divides twice as
    many lanes per instruction at a fraction of the latency. What stays float64: the target
    and node coordinates, their differences (so no digits are lost to the distance from the
    origin), and the sums over node rows (each row's segments are summed in float32, at most
    a few tens of terms, then added to a float64 total). The result differs from
    :func:`lattice_velocities` by a relative ~1e-6 of the local velocity
    (``tests/aero/test_aero_vlm_kernels.py`` bounds it on a rolled-up butterfly wake);
    the solver can use it for the free wake's own convection velocities
    (``VortexLatticeModel(wake_precision="mixed")``), never for loads or the circulation.
    """ + _LATTICE_PARAMETERS

lattice_velocities_mixed = _lattice_kernel(np.float32, _CHUNK32, _TINY32, True, _MIXED_DOC)

# the two precisions' chunk bodies of the block kernel (each chunk as in its own kernel)
_BODY64 = _chunk_body(np.float64, _CHUNK, _TINY, False)
_BODY32 = _chunk_body(np.float32, _CHUNK32, _TINY32, True)


@njit(parallel=True, fastmath=True, cache=True, nogil=True, error_model="numpy")
def _lattice_velocities_blocks(
    targets: FloatArray,
    nodes: FloatArray,
    span_strengths: FloatArray,
    chord_strengths: FloatArray,
    row_core_radius_sq: FloatArray,
    chunk_starts: NDArray[np.int64],
    chunk_floor_sq: FloatArray,
    chunk_mixed: NDArray[np.bool_],
    out: FloatArray,
) -> None:
    """The lattice kernels over chunks of targets, each with its core floor and precision.

    Chunk ``c`` is targets ``chunk_starts[c] .. chunk_starts[c + 1] - 1`` (at most
    :data:`_CHUNK` of them for float64, :data:`_CHUNK32` for mixed), computed exactly as
    :func:`lattice_velocities` (``chunk_mixed[c]`` False) or :func:`lattice_velocities_mixed`
    (True) compute them, with the rows' squared cores raised to ``chunk_floor_sq[c]`` [m^2].
    Other arrays as in :func:`lattice_velocities`. Called through
    :func:`add_lattice_velocities`.
    """
    for c in prange(chunk_starts.shape[0] - 1):
        m0 = chunk_starts[c]
        n_here = chunk_starts[c + 1] - m0
        if chunk_mixed[c]:
            _BODY32(targets, m0, n_here, nodes, span_strengths, chord_strengths,
                    row_core_radius_sq, chunk_floor_sq[c], out)
        else:
            _BODY64(targets, m0, n_here, nodes, span_strengths, chord_strengths,
                    row_core_radius_sq, chunk_floor_sq[c], out)


def add_lattice_velocities(
    blocks: list[tuple[FloatArray, FloatArray, float, bool]],
    nodes: FloatArray,
    span_strengths: FloatArray,
    chord_strengths: FloatArray,
    row_core_radius_sq: FloatArray,
) -> None:
    """Add one lattice's velocity at several blocks of targets, in one parallel pass.

    Each block is what one call of :func:`lattice_velocities` (or, mixed, of
    :func:`lattice_velocities_mixed`) with the row cores ``np.maximum(row_core_radius_sq,
    floor_sq)`` would compute, to the last bit; one pass over all of them costs one parallel
    region instead of one per block (a step's bound-segment midpoints, their reflections and
    its wake nodes: the small blocks no longer wait on their own for the threads to wake).

    Parameters
    ----------
    blocks
        ``(targets, out, floor_sq, mixed)`` per block: (3, M) target points [m], the (3, M)
        velocities [m/s] to increment in place, the squared core floor [m^2] (0: the rows'
        own cores) and whether the block takes the float32 per-segment arithmetic.
    nodes, span_strengths, chord_strengths, row_core_radius_sq
        The lattice, as in :func:`lattice_velocities`.
    """
    starts: list[NDArray[np.int64]] = []
    floors: list[float] = []
    mixed: list[bool] = []
    offset = 0
    for targets, _, floor_sq, is_mixed in blocks:
        m = targets.shape[1]
        if m == 0:
            continue
        chunk = _CHUNK32 if is_mixed else _CHUNK
        first = np.arange(offset, offset + m, chunk, dtype=np.int64)
        starts.append(first)
        floors.extend([float(floor_sq)] * first.shape[0])
        mixed.extend([bool(is_mixed)] * first.shape[0])
        offset += m
    if offset == 0:
        return
    chunk_starts = np.concatenate([*starts, np.array([offset], dtype=np.int64)])
    all_targets = np.ascontiguousarray(np.concatenate([b[0] for b in blocks], axis=1))
    out = np.concatenate([b[1] for b in blocks], axis=1)
    _lattice_velocities_blocks(all_targets, nodes, span_strengths, chord_strengths,
                               row_core_radius_sq, chunk_starts, np.array(floors),
                               np.array(mixed, dtype=np.bool_), out)
    offset = 0
    for _, block_out, _, _ in blocks:
        m = block_out.shape[1]
        block_out[...] = out[:, offset : offset + m]
        offset += m
