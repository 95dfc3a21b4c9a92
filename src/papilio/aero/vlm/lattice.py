"""Lifting-surface geometry: planforms, panel grids and the vortex-ring lattice on them.

Conventions
-----------
A surface is a grid of panel corner nodes ``(n_chord + 1, n_span + 1, 3)`` given in the
surface's own frame [m]. Row 0 is the leading edge, row ``n_chord`` the trailing edge; column 0
is one side edge (the root for a wing), column ``n_span`` the other (the tip). The panel normal
is ``(node[i+1, j+1] - node[i, j]) x (node[i, j+1] - node[i+1, j])`` normalized: for a planform
in the x-y plane with x downstream (leading edge to trailing edge) and y along the span, it is
``+z``.

Each panel carries one vortex ring whose leading segment lies on the panel's quarter-chord
line and whose trailing segment lies on the next panel's quarter-chord line; the collocation
point is at the panel's three-quarter chord, mid-span (Katz & Plotkin, ch. 12-13). The last
row's rings close on the geometric trailing edge, where the wake is attached. (Katz & Plotkin
close them a quarter panel chord behind it; in steady flow the two are identical, because the
trailing-edge segment then carries no net circulation, but attaching the wake at the true
trailing edge lets the solver place each newly shed vortex where the discrete Kutta condition
wants it, see :mod:`papilio.aero.vlm.solver`.)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from papilio.errors import ConfigError

FloatArray = NDArray[np.float64]
EdgeCurve = Callable[[FloatArray], FloatArray]


@dataclass(frozen=True)
class Planform:
    """A flat planform in the x-y plane of its surface frame.

    Attributes
    ----------
    span
        Length [m] of the surface along +y, from the root (y = 0) to the tip (y = span).
    leading_edge
        x of the leading edge [m] as a function of y [m] (vectorized).
    trailing_edge
        x of the trailing edge [m] as a function of y [m] (vectorized); must exceed the
        leading edge's x except possibly at the tip.
    """

    span: float
    leading_edge: EdgeCurve
    trailing_edge: EdgeCurve

    def chord(self, y: FloatArray) -> FloatArray:
        """Local chord [m] at spanwise stations y [m]."""
        return self.trailing_edge(y) - self.leading_edge(y)

    def area(self, n: int = 2001) -> float:
        """Planform area [m^2] by the trapezoid rule on ``n`` spanwise stations."""
        y = np.linspace(0.0, self.span, n)
        return float(np.trapezoid(self.chord(y), y))


def rectangular_planform(chord: float, span: float) -> Planform:
    """A rectangle of the given chord and span [m], leading edge on x = 0."""
    if chord <= 0:
        raise ConfigError(f"chord = {chord!r}: must be > 0 m")
    if span <= 0:
        raise ConfigError(f"span = {span!r}: must be > 0 m")
    return Planform(
        span=span,
        leading_edge=lambda y: np.zeros_like(np.asarray(y, dtype=float)),
        trailing_edge=lambda y: np.full_like(np.asarray(y, dtype=float), chord),
    )


def _stations(n: int, spacing: str) -> FloatArray:
    """n + 1 stations on [0, 1]: uniform, cosine (clustered at both ends) or tip-cosine."""
    s = np.linspace(0.0, 1.0, n + 1)
    if spacing == "uniform":
        return s
    if spacing == "cosine":
        return 0.5 * (1.0 - np.cos(np.pi * s))
    if spacing == "tip-cosine":  # clustered at s = 1 only (half-wings meeting at a root)
        return np.sin(0.5 * np.pi * s)
    raise ConfigError(f"spacing = {spacing!r}: must be 'uniform', 'cosine' or 'tip-cosine'")


def mesh_planform(
    planform: Planform, n_chord: int, n_span: int, spacing: str = "uniform",
    chord_spacing: str = "uniform",
) -> FloatArray:
    """Panel corner nodes ``(n_chord + 1, n_span + 1, 3)`` [m] of a flat planform (z = 0).

    Parameters
    ----------
    planform
        The planform.
    n_chord, n_span
        Number of chordwise and spanwise panels (>= 1).
    spacing
        Spanwise spacing: ``"uniform"``, ``"cosine"`` or ``"tip-cosine"``.
    chord_spacing
        Chordwise spacing, same choices.
    """
    if n_chord < 1:
        raise ConfigError(f"n_chord = {n_chord!r}: must be >= 1")
    if n_span < 1:
        raise ConfigError(f"n_span = {n_span!r}: must be >= 1")
    y = planform.span * _stations(n_span, spacing)
    s = _stations(n_chord, chord_spacing)
    x_le = np.asarray(planform.leading_edge(y), dtype=float)
    x_te = np.asarray(planform.trailing_edge(y), dtype=float)
    nodes = np.zeros((n_chord + 1, n_span + 1, 3))
    nodes[:, :, 0] = x_le[None, :] + s[:, None] * (x_te - x_le)[None, :]
    nodes[:, :, 1] = y[None, :]
    return nodes


def mirror_nodes(nodes: FloatArray, axis: int = 1) -> FloatArray:
    """The mirror image of a node grid across the plane ``x[axis] = 0``.

    Columns are reversed so that the mirrored grid keeps a consistent panel orientation
    (the normal of a mirrored flat planform in the x-y plane stays +z).
    """
    mirrored = nodes[:, ::-1, :].copy()
    mirrored[..., axis] *= -1.0
    return mirrored


@dataclass
class LiftingSurface:
    """One rigid lifting surface: panel grid, vortex-ring lattice and collocation points.

    Parameters
    ----------
    nodes
        ``(n_chord + 1, n_span + 1, 3)`` panel corner nodes [m] in the surface frame.
    name
        A label used in outputs.

    Attributes
    ----------
    ring_nodes
        ``(n_chord + 1, n_span + 1, 3)`` vortex-ring corner nodes [m], surface frame.
    collocation
        ``(n_chord, n_span, 3)`` collocation points [m], surface frame.
    normals
        ``(n_chord, n_span, 3)`` unit panel normals, surface frame.
    areas
        ``(n_chord, n_span)`` panel areas [m^2].
    """

    nodes: FloatArray
    name: str = "surface"
    ring_nodes: FloatArray = field(init=False)
    collocation: FloatArray = field(init=False)
    normals: FloatArray = field(init=False)
    areas: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        nodes = np.ascontiguousarray(self.nodes, dtype=float)
        if nodes.ndim != 3 or nodes.shape[2] != 3 or nodes.shape[0] < 2 or nodes.shape[1] < 2:
            raise ConfigError(
                f"{self.name}.nodes has shape {nodes.shape}: must be (n_chord + 1, n_span + 1, 3)"
                " with n_chord, n_span >= 1"
            )
        if not np.all(np.isfinite(nodes)):
            raise ConfigError(f"{self.name}.nodes: must be finite")
        self.nodes = nodes
        # Ring nodes: each chordwise line shifted back by a quarter of the local panel chord,
        # except the trailing edge, where the rings close and the wake starts.
        chord_vec = np.diff(nodes, axis=0)  # (nc, ns+1, 3)
        ring = nodes.copy()
        ring[:-1] += 0.25 * chord_vec
        self.ring_nodes = ring
        a, b = nodes[:-1, :-1], nodes[:-1, 1:]
        c, d = nodes[1:, 1:], nodes[1:, :-1]
        left = a + 0.75 * (d - a)
        right = b + 0.75 * (c - b)
        self.collocation = 0.5 * (left + right)
        cross = np.cross(c - a, b - d)
        norm = np.linalg.norm(cross, axis=-1)
        if np.any(norm <= 0.0):
            raise ConfigError(f"{self.name}.nodes: a panel has zero area (coincident nodes)")
        self.normals = cross / norm[..., None]
        self.areas = 0.5 * norm

    @classmethod
    def from_planform(
        cls,
        planform: Planform,
        n_chord: int,
        n_span: int,
        spacing: str = "uniform",
        name: str = "surface",
        chord_spacing: str = "uniform",
    ) -> LiftingSurface:
        """Mesh a flat planform; see :func:`mesh_planform`."""
        return cls(mesh_planform(planform, n_chord, n_span, spacing, chord_spacing), name=name)

    @property
    def n_chord(self) -> int:
        """Number of chordwise panels."""
        return self.nodes.shape[0] - 1

    @property
    def n_span(self) -> int:
        """Number of spanwise panels."""
        return self.nodes.shape[1] - 1

    @property
    def n_panels(self) -> int:
        """Number of panels (and vortex rings)."""
        return self.n_chord * self.n_span

    @property
    def area(self) -> float:
        """Total panel area [m^2]."""
        return float(self.areas.sum())
