"""Do the animal's plates pass through each other or through its bodies?

Each wing is a rigid flat plate (a node grid ``(nc + 1, ns + 1, 3)`` in its own frame). Two
thin plates may touch -- Senda et al. (2012) report that the left and right wings "overlap
perfectly" at the top of the stroke -- but they must not *cross*: where they do, the vortex
lattice puts collocation points a fraction of a millimetre from the other wing's segments and
the loads jump from step to step (Yokoyama et al. 2013's individual B with the feathering
turned leading-edge-down in the downstroke: the inner trailing edges crossed the sagittal
plane by 6.7 mm, and the lift residual about its 8-harmonic fit was 0.29 of the weight).

Definitions (all lengths in metres, any one frame for all inputs)
------------------------------------------------------------------
*Crossing depth of two plates* ``A`` and ``B``: zero unless the plates' outlines cut each
other's planes along a common segment of the planes' intersection line (touching, coplanar or
parallel plates give zero). Otherwise, for each plate, the grid nodes whose projection on the
other plate's plane falls inside the other's outline are split by the side of that plane they
lie on; the plate's *protrusion* is the smaller of the largest distances on the two sides (how
far the shallower part has gone through). The depth is the larger of the two protrusions.
*Penetration of a plate into a spheroid*: the largest depth below the spheroid's surface of
any grid node, measured along the spheroid's semi-axes as ``w (1 - sqrt(r))`` with ``r`` the
normalized radius squared ``(x / l)^2 + (rho / w)^2`` (exact on the equator, an
under-estimate elsewhere; zero outside).
*Sagittal crossing of a wing*: how far its nodes pass the thorax's sagittal plane
(``j_t = 0``) from the side of its own joint. The flapping motion is bilaterally symmetric
(Yokoyama et al. 2013 Sec. II B), so a wing past that plane lies where its mirror image, the
other wing, is: the two plates pass through each other there even when they are nearly
coplanar (the wings near the middle of the stroke), which the crossing depth above counts as
touching. Found on Yokoyama et al. 2013's tethered individual A: the lead-lag swung the rigid
15 mm root chords' trailing edges 0.7 mm past the plane in the downstroke, the two wings'
root rings and their shed vortices overlapped, and the lift residual about its 8-harmonic
fit was 0.15 of the weight (0.018 with the root trailing edges kept on their sides).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from papilio.morphology.shapes import Spheroid

FloatArray = NDArray[np.float64]

#: ``aerodynamics.intersections`` values: what a run does when plates cross.
INTERSECTION_POLICIES: tuple[str, ...] = ("warn", "error", "ignore")
#: Plates whose crossing depth is below this fraction of the smaller plate's mean chord are
#: taken as touching (the lattice resolves nothing finer than a few percent of a chord).
TOUCH_TOLERANCE_CHORDS = 0.01
#: The name under which a wing's crossing of the thorax's sagittal plane is reported.
SAGITTAL_PLANE = "sagittal_plane"


def outline(nodes: FloatArray) -> FloatArray:
    """Boundary polygon ``(m, 3)`` of a node grid: leading edge, tip, trailing edge, root.

    Parameters
    ----------
    nodes
        (nc + 1, ns + 1, 3) panel corner nodes [m].

    Returns
    -------
    numpy.ndarray
        The outline's vertices in order, without repeating the first; coincident consecutive
        vertices (a tip closed to a point) are removed.
    """
    ring = np.concatenate([nodes[0, :], nodes[1:, -1], nodes[-1, -2::-1], nodes[-2:0:-1, 0]])
    keep = np.ones(ring.shape[0], dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(ring, axis=0), axis=-1) > 1e-12
    return ring[keep]


def _plane(nodes: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Unit normal and centroid of a (near-)flat node grid."""
    pts = nodes.reshape(-1, 3)
    centre = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centre, full_matrices=False)
    return vt[2], centre


def _basis(normal: FloatArray) -> tuple[FloatArray, FloatArray]:
    a = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(normal, a)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(normal, e1)


def _inside(points_2d: FloatArray, polygon_2d: FloatArray) -> NDArray[np.bool_]:
    """Even-odd point-in-polygon test, vectorized over points."""
    x, y = points_2d[:, 0:1], points_2d[:, 1:2]
    xa, ya = polygon_2d[:, 0], polygon_2d[:, 1]
    xb, yb = np.roll(xa, -1), np.roll(ya, -1)
    straddles = (ya > y) != (yb > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = xa + (y - ya) * (xb - xa) / (yb - ya)
    return (np.count_nonzero(straddles & (x < x_cross), axis=1) % 2) == 1


def _line_intervals(poly: FloatArray, normal: FloatArray, point: FloatArray,
                    direction: FloatArray) -> list[tuple[float, float]]:
    """Where a polygon's interior meets a plane, as intervals along ``direction``."""
    d = (poly - point) @ normal
    d_next = np.roll(d, -1)
    crossings = []
    for i in np.nonzero((d > 0) != (d_next > 0))[0]:
        j = (i + 1) % poly.shape[0]
        s = d[i] / (d[i] - d[j])
        crossings.append(float((poly[i] + s * (poly[j] - poly[i])) @ direction))
    crossings.sort()
    return list(zip(crossings[0::2], crossings[1::2], strict=False))


def _overlap(a: list[tuple[float, float]], b: list[tuple[float, float]]) -> float:
    return sum(max(0.0, min(a1, b1) - max(a0, b0)) for a0, a1 in a for b0, b1 in b)


def _protrusion(nodes: FloatArray, other: FloatArray, normal: FloatArray,
                centre: FloatArray) -> float:
    pts = nodes.reshape(-1, 3)
    e1, e2 = _basis(normal)
    poly = outline(other)
    to_2d = np.stack([e1, e2], axis=1)
    inside = _inside((pts - centre) @ to_2d, (poly - centre) @ to_2d)
    if not inside.any():
        return 0.0
    dist = (pts[inside] - centre) @ normal
    return float(min(max(dist.max(), 0.0), max(-dist.min(), 0.0)))


def plate_crossing_depth(nodes_a: FloatArray, nodes_b: FloatArray) -> float:
    """How far two flat plates have passed through each other [m] (0: apart or touching).

    Parameters
    ----------
    nodes_a, nodes_b
        (nc + 1, ns + 1, 3) node grids [m] of the two plates, in one frame.

    Returns
    -------
    float
        The crossing depth defined in the module docstring.
    """
    na, ca = _plane(nodes_a)
    nb, cb = _plane(nodes_b)
    poly_a, poly_b = outline(nodes_a), outline(nodes_b)
    da, db = (poly_b - ca) @ na, (poly_a - cb) @ nb
    if da.min() >= 0 or da.max() <= 0 or db.min() >= 0 or db.max() <= 0:
        return 0.0
    direction = np.cross(na, nb)
    norm = float(np.linalg.norm(direction))
    if norm < 1e-9:  # parallel planes that straddle: coplanar within round-off, touching
        return 0.0
    direction /= norm
    if _overlap(_line_intervals(poly_a, nb, cb, direction),
                _line_intervals(poly_b, na, ca, direction)) <= 0.0:
        return 0.0
    return max(_protrusion(nodes_a, nodes_b, nb, cb), _protrusion(nodes_b, nodes_a, na, ca))


def spheroid_penetration(nodes: FloatArray, centre: FloatArray, axis: FloatArray,
                         semi_length: float, semi_width: float) -> float:
    """Largest depth [m] of a plate's nodes below a prolate spheroid's surface (0: outside).

    Parameters
    ----------
    nodes
        (..., 3) node positions [m].
    centre
        (3,) the spheroid's centre [m], same frame.
    axis
        (3,) unit vector along its long axis.
    semi_length, semi_width
        Semi-axes ``l`` and ``w`` [m].

    Returns
    -------
    float
        ``max(w (1 - sqrt(r)))`` over the nodes inside, see the module docstring.
    """
    rel = nodes.reshape(-1, 3) - centre
    along = rel @ axis
    radial = np.linalg.norm(rel - along[:, None] * axis, axis=1)
    r = (along / semi_length) ** 2 + (radial / semi_width) ** 2
    inside = r < 1.0
    if not inside.any():
        return 0.0
    return float(np.max(semi_width * (1.0 - np.sqrt(r[inside]))))


def sagittal_crossing(nodes: FloatArray, joint: FloatArray, origin: FloatArray,
                      lateral: FloatArray) -> float:
    """How far [m] a plate's nodes pass the sagittal plane from its joint's side (0: not).

    Parameters
    ----------
    nodes
        (..., 3) node positions [m].
    joint
        (3,) the plate's joint [m], same frame: it fixes the plate's own side.
    origin
        (3,) a point of the sagittal plane [m] (the thorax's centre).
    lateral
        (3,) unit normal of the plane (the thorax's ``j_t``).

    Returns
    -------
    float
        ``max(0, max(-s (x - origin) . lateral))`` over the nodes, ``s`` the sign of the
        joint's side; 0 for a joint on the plane.
    """
    side = float(np.sign((np.asarray(joint, dtype=float) - origin) @ lateral))
    if side == 0.0:
        return 0.0
    beyond = -side * ((nodes.reshape(-1, 3) - origin) @ lateral)
    return float(max(0.0, beyond.max()))


@dataclass
class IntersectionReport:
    """The deepest crossing seen for one pair during a run.

    Attributes
    ----------
    pair
        The two names, e.g. ``("wing_left", "wing_right")`` or ``("wing_right", "abdomen")``.
    time
        Time [s] of the deepest crossing.
    depth
        Its depth [m].
    first_time
        Time [s] the pair was first seen crossing.
    """

    pair: tuple[str, str]
    time: float
    depth: float
    first_time: float

    def message(self) -> str:
        """One line for the user.

        Returns
        -------
        str
            The pair, the first time, the deepest crossing [mm] and its time [s].
        """
        what = (f"{self.pair[0]} crosses the thorax's sagittal plane (into its mirror image, "
                "the other wing)" if self.pair[1] == SAGITTAL_PLANE
                else f"{self.pair[0]} and {self.pair[1]} pass through each other")
        return (f"{what}: first at t = {self.first_time:.4g} s, deepest "
                f"{self.depth * 1e3:.3g} mm at t = {self.time:.4g} s")


class IntersectionWarning(UserWarning):
    """Two of the animal's plates, or a plate and a body, pass through each other."""


class IntersectionScan:
    """Crossing plates and bodies, accumulated instant by instant: the deepest per pair.

    The check of :func:`scan_intersections` for one instant at a time, so that a run whose
    wings move under their own dynamics (passive feathering: the flown angle is not the
    kinematics') can check the coordinates it flew, record by record.

    Parameters
    ----------
    surfaces
        ``(body name, node grid in the body frame [m])`` of each plate.
    spheroids
        ``(body name, shape, centre in the body frame [m])`` of each spheroid body.
    pairs
        Check the plates against each other (False: only against the spheroids).
    midplane
        With ``pairs``: the body whose sagittal plane no plate may pass from its joint's side
        (see :func:`scan_intersections`).
    """

    def __init__(self, surfaces: Sequence[tuple[str, FloatArray]],
                 spheroids: Sequence[tuple[str, Spheroid, FloatArray]], pairs: bool = True,
                 midplane: str | None = "thorax") -> None:
        self.surfaces = [(name, np.asarray(nodes, dtype=float)) for name, nodes in surfaces]
        self.spheroids = list(spheroids)
        self.pairs = pairs
        self.midplane = midplane
        chords = [float(np.mean(np.linalg.norm(nodes[-1] - nodes[0], axis=-1)))
                  for _, nodes in self.surfaces]
        #: Crossings up to this depth [m] count as touching (a hundredth of the smaller
        #: plate's mean chord).
        self.tolerance = TOUCH_TOLERANCE_CHORDS * min(chords)
        self._found: dict[tuple[str, str], IntersectionReport] = {}

    def _note(self, pair: tuple[str, str], t: float, depth: float) -> None:
        if depth <= self.tolerance:
            return
        rep = self._found.get(pair)
        if rep is None:
            self._found[pair] = IntersectionReport(pair, t, depth, t)
        elif depth > rep.depth:
            rep.time, rep.depth = t, depth

    def add(self, system: Any, t: float, q: FloatArray, qd: FloatArray) -> None:
        """Check one instant.

        Parameters
        ----------
        system
            The multibody system (``body_states(q, qd, frame)``).
        t
            Time [s].
        q, qd
            (15,) generalized coordinates and rates (Yokoyama et al. 2013 order).
        """
        states = system.body_states(q, qd, frame="lab")
        placed = [(name, states[name].position + nodes @ states[name].rotation.T)
                  for name, nodes in self.surfaces]
        for i in range(len(placed) if self.pairs else 0):
            for j in range(i + 1, len(placed)):
                self._note((placed[i][0], placed[j][0]), t,
                           plate_crossing_depth(placed[i][1], placed[j][1]))
        if self.pairs and self.midplane is not None and self.midplane in states:
            mid = states[self.midplane]
            for name, nodes in placed:
                self._note((name, SAGITTAL_PLANE), t, sagittal_crossing(
                    nodes, states[name].position, mid.position, mid.rotation[:, 1]))
        for body, shape, centre in self.spheroids:
            st = states[body]
            for name, nodes in placed:
                self._note((name, body), t, spheroid_penetration(
                    nodes, st.position + st.rotation @ centre, st.rotation[:, 0],
                    shape.semi_length, shape.semi_width))

    def reports(self) -> list[IntersectionReport]:
        """The pairs found crossing so far.

        Returns
        -------
        list of IntersectionReport
            One per pair found crossing deeper than :attr:`tolerance`, deepest first (the
            objects are updated by later :meth:`add` calls).
        """
        return sorted(self._found.values(), key=lambda r: -r.depth)


def scan_intersections(system: Any, motion: Any, surfaces: Sequence[tuple[str, FloatArray]],
                       spheroids: Sequence[tuple[str, Spheroid, FloatArray]],
                       t0: float, period: float, steps: int, pairs: bool = True,
                       midplane: str | None = "thorax") -> list[IntersectionReport]:
    """Check one period of a prescribed joint motion for crossing plates and bodies.

    The joints' motion is what moves the wings relative to each other and to the bodies, and
    it is prescribed and periodic in every run mode with rigid feathering, so one period
    sampled at the run's step decides it for the whole run (passive feathering: the flown
    coordinates decide, :class:`IntersectionScan` record by record).

    Parameters
    ----------
    system
        The multibody system (``body_states(q, qd, frame)``).
    motion
        The prescribed motion (``evaluate(t) -> (q, qd, qdd)``).
    surfaces
        ``(body name, node grid in the body frame [m])`` of each plate.
    spheroids
        ``(body name, shape, centre in the body frame [m])`` of each spheroid body.
    t0, period
        Start [s] and length [s] of the period scanned.
    steps
        Samples in the period.
    pairs
        Check the plates against each other (False: only against the spheroids).
    midplane
        With ``pairs``: the body whose sagittal plane (its frame's ``j`` axis, the thorax's
        ``j_t`` to the right wing) no plate may pass from its joint's side
        (:func:`sagittal_crossing`, reported as the pair ``(plate, SAGITTAL_PLANE)``); None, or
        a body the system lacks: not checked.

    Returns
    -------
    list of IntersectionReport
        One per pair that crosses deeper than the touching tolerance (plates: a hundredth
        of the smaller mean chord; bodies: the same length), deepest first.
    """
    scan = IntersectionScan(surfaces, spheroids, pairs=pairs, midplane=midplane)
    for t in t0 + period * np.arange(steps) / steps:
        q, qd, _ = motion.evaluate(float(t))
        scan.add(system, float(t), q, qd)
    return scan.reports()
