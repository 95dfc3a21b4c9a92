"""What a flat vortex lattice does with its leading-edge suction.

A thin flat plate in attached potential flow carries a *leading-edge suction*: an in-plane
force pulling the plate forward, the limit of the low pressure in the flow turning round a
sharp edge. Kutta-Joukowski on every bound segment (``rho Gamma V x l``) keeps it: the normal
velocity at a segment's midpoint crossed with the segment gives an in-plane force, largest on
the leading-edge row. On a flat lattice the whole in-plane part of the panel forces *is* that
suction (plus its side-edge counterpart at the tips). Whether a real wing gets it depends on
whether the flow stays attached round the edge:

``"attached"``
    Keep it: the classical thin-wing result (Garrick's thrust of a plunging plate needs it;
    the verification cases use this model).
``"normal"``
    Drop it: every segment force is replaced by its component along its panel's normal, the
    force that the pressure jump across the panel gives (Katz & Plotkin 2001, sec. 13.8, the
    "pressure integration" of the unsteady vortex-lattice method). This is what the panel
    methods of Senda et al. (2012) and Smith, Wilkin & Williams (1996) compute: the flow
    leaves the edge smoothly, as a plate with a separated edge does, but the separated
    vortex adds no force.
``"separated"``
    Polhamus' leading-edge suction analogy (Polhamus 1966, NASA TN D-3767; 1971, J. Aircraft
    8(4)): the flow separates at the edge and rolls up into a vortex sitting on the plate;
    the force that the attached flow would have put into the suction acts along the normal
    instead (the vortex's extra suction on the leeward face). Per chordwise strip, the strip's
    in-plane force is removed and its magnitude added along the normal, on the side of the
    strip's normal force, at the leading-edge segment. For a flat wing in steady flow this
    gives ``C_N = K_p sin a cos^2 a + K_v sin^2 a cos a`` with the lattice's own potential
    (``K_p``) and suction (``K_v``) constants. Yokoyama et al. (2013) find leading-edge
    vortices on the butterfly's wings through the downstroke.
``"lesp"``
    The leading-edge suction parameter criterion (Ramesh, Gopalarathnam, Granlund, Ol &
    Edwards 2014, J. Fluid Mech. 751): a rounded or sharp edge supports suction up to a
    critical strength. Per strip, the suction corresponds to a leading-edge singularity
    ``A_0`` through the thin-airfoil relation ``S = pi rho c U^2 A_0^2`` per unit span
    (``c`` the strip's chord, ``U`` the relative air speed at its leading edge); while
    ``|A_0| <= LESP_crit`` the suction is kept, above it the suction is limited to the
    critical value and the rest is lost (papilio sheds no leading-edge vortex, so the lost
    part goes nowhere: the model sits between ``"attached"`` and ``"normal"``).
``"shedding"``
    The ``"lesp"`` loads on a lattice that also sheds a vortex sheet from the leading edge of
    every strip whose LESP would exceed the critical value
    (:mod:`papilio.aero.vlm.leading_edge_shedding`): the suction above the limit goes into a
    leading-edge vortex whose induction reaches the loads through the local velocities and
    the circulation's rate.

All models leave the normal part of every panel force unchanged, and so agree with each other
to first order in the angle of attack (the suction is second order).

Frames: everything is in the inertial frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from papilio.errors import ConfigError

FloatArray = NDArray[np.float64]

#: ``leading_edge`` values.
LEADING_EDGE_MODELS: tuple[str, ...] = ("attached", "normal", "separated", "lesp", "shedding")
#: The models that only change the loads (``"shedding"`` also sheds vortices).
FORCE_MODELS: tuple[str, ...] = ("attached", "normal", "separated", "lesp")
#: Default critical leading-edge suction parameter of the ``"lesp"`` model. Ramesh et al.
#: (2014) find values of order 0.1-0.3 for thin airfoils at Reynolds numbers 1e4-1e5; a case
#: can set its own.
DEFAULT_LESP_CRITICAL = 0.18


@dataclass(frozen=True)
class LeadingEdgeModel:
    """A leading-edge force model by name, with its parameter.

    Parameters
    ----------
    name
        One of :data:`LEADING_EDGE_MODELS`.
    lesp_critical
        Critical leading-edge suction parameter (``"lesp"`` and ``"shedding"``), > 0.
    """

    name: str = "attached"
    lesp_critical: float = DEFAULT_LESP_CRITICAL

    def __post_init__(self) -> None:
        if self.name not in LEADING_EDGE_MODELS:
            raise ConfigError(f"leading_edge = {self.name!r}: must be one of "
                              f"{', '.join(LEADING_EDGE_MODELS)}")
        if not self.lesp_critical > 0:
            raise ConfigError(f"lesp_critical = {self.lesp_critical!r}: must be > 0")


@dataclass
class SegmentForces:
    """The bound segment forces of one surface, as Kutta-Joukowski gives them [N].

    Attributes
    ----------
    span
        (nc + 1, ns, 3) forces on the spanwise segments (row 0 on the leading edge's
        quarter-panel line, row ``nc`` on the trailing edge), at ``span_points``.
    chord
        (nc, ns + 1, 3) forces on the chordwise segments, at ``chord_points``.
    span_points, chord_points
        The segments' midpoints [m].
    """

    span: FloatArray
    chord: FloatArray
    span_points: FloatArray
    chord_points: FloatArray


def _project(forces: FloatArray, normals: FloatArray) -> FloatArray:
    return np.einsum("...k,...k->...", forces, normals)[..., None] * normals


def _chord_segment_normals(normals: FloatArray) -> FloatArray:
    """(nc, ns + 1, 3) normals at the chordwise segments: mean of the panels beside each."""
    nc, ns, _ = normals.shape
    out = np.empty((nc, ns + 1, 3))
    out[:, 0], out[:, -1] = normals[:, 0], normals[:, -1]
    mean = normals[:, :-1] + normals[:, 1:]
    out[:, 1:-1] = mean / np.linalg.norm(mean, axis=-1, keepdims=True)
    return out


def normal_parts(seg: SegmentForces, normals: FloatArray) -> SegmentForces:
    """Each segment force's component along its panel's normal (no suction).

    Parameters
    ----------
    seg
        The Kutta-Joukowski segment forces.
    normals
        (nc, ns, 3) unit panel normals.

    Returns
    -------
    SegmentForces
        Same points; the trailing-edge row takes the last panel row's normals, a chordwise
        segment the normalized mean of the two panels beside it.
    """
    span_normals = np.concatenate([normals, normals[-1:]], axis=0)
    return SegmentForces(
        span=_project(seg.span, span_normals),
        chord=_project(seg.chord, _chord_segment_normals(normals)),
        span_points=seg.span_points, chord_points=seg.chord_points,
    )


def strip_suction(seg: SegmentForces, normal: SegmentForces) -> FloatArray:
    """(ns, 3) in-plane (suction) force of each chordwise strip [N].

    A chordwise segment is shared half and half by the strips beside it (the edge ones
    wholly by their strip).

    Parameters
    ----------
    seg, normal
        The segment forces and their normal parts (:func:`normal_parts`).

    Returns
    -------
    numpy.ndarray
        (ns, 3) [N], inertial frame.
    """
    span_in_plane = (seg.span - normal.span).sum(axis=0)
    chord_in_plane = (seg.chord - normal.chord).sum(axis=0)
    out = span_in_plane.copy()
    out += 0.5 * (chord_in_plane[:-1] + chord_in_plane[1:])
    out[0] += 0.5 * chord_in_plane[0]
    out[-1] += 0.5 * chord_in_plane[-1]
    return out


def strip_normal_sign(normal: SegmentForces, normals: FloatArray) -> FloatArray:
    """Sign of each strip's normal force along the panel normal.

    Parameters
    ----------
    normal
        The normal parts of the segment forces (:func:`normal_parts`).
    normals
        (nc, ns, 3) unit panel normals.

    Returns
    -------
    numpy.ndarray
        (ns,) +1 or -1.
    """
    span_n = np.einsum("ijk,ijk->j", normal.span[:-1], normals) + np.einsum(
        "jk,jk->j", normal.span[-1], normals[-1])
    chord = np.einsum("ijk,ijk->ij", normal.chord, _chord_segment_normals(normals)).sum(axis=0)
    n = span_n + 0.5 * (chord[:-1] + chord[1:])
    return np.where(n >= 0.0, 1.0, -1.0)


def leading_edge_singularity(suction: FloatArray, density: float, strip_chord: FloatArray,
                             strip_width: FloatArray, speed: FloatArray) -> FloatArray:
    """(ns,) ``|A_0|`` of each strip from its suction force (thin-airfoil relation).

    Parameters
    ----------
    suction
        (ns, 3) in-plane force of each strip [N].
    density
        Air density [kg/m^3].
    strip_chord, strip_width
        (ns,) chord and width [m] of each strip.
    speed
        (ns,) relative air speed at each strip's leading edge [m/s].

    Returns
    -------
    numpy.ndarray
        ``sqrt(|S| / (pi rho c b U^2))``, 0 where the speed or the chord is 0.
    """
    denominator = np.pi * density * strip_chord * strip_width * speed**2
    magnitude = np.linalg.norm(suction, axis=-1)
    out = np.zeros_like(magnitude)
    ok = denominator > 0
    out[ok] = np.sqrt(magnitude[ok] / denominator[ok])
    return out


def apply(model: LeadingEdgeModel, seg: SegmentForces, normals: FloatArray, density: float,
          strip_chord: FloatArray, strip_width: FloatArray, leading_edge_speed: FloatArray
          ) -> SegmentForces:
    """The segment forces under a leading-edge model.

    Parameters
    ----------
    model
        The model.
    seg
        Kutta-Joukowski segment forces (the ``"attached"`` loads).
    normals
        (nc, ns, 3) unit panel normals.
    density
        Air density [kg/m^3] (``"lesp"``).
    strip_chord, strip_width
        (ns,) chord and leading-edge segment length of each strip [m] (``"lesp"``).
    leading_edge_speed
        (ns,) relative air speed at each leading-edge segment [m/s] (``"lesp"``).

    Returns
    -------
    SegmentForces
        For ``"separated"`` and ``"lesp"`` the change is put on the leading-edge row
        (``span[0]``), where the suction acts.
    """
    if model.name == "attached":
        return seg
    normal = normal_parts(seg, normals)
    if model.name == "normal":
        return normal
    suction = strip_suction(seg, normal)
    if model.name == "separated":
        magnitude = np.linalg.norm(suction, axis=-1)
        sign = strip_normal_sign(normal, normals)
        normal.span[0] += (sign * magnitude)[:, None] * normals[0]
        return normal
    a0 = leading_edge_singularity(suction, density, strip_chord, strip_width,
                                  leading_edge_speed)
    # "lesp" and "shedding": kept fraction of the suction: 1 below the critical value,
    # (crit / A0)^2 above it
    kept = np.ones_like(a0)
    over = a0 > model.lesp_critical
    kept[over] = (model.lesp_critical / a0[over]) ** 2
    normal.span[0] += kept[:, None] * suction
    return normal
