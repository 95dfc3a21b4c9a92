"""Mirror symmetry of a vortex lattice: surfaces and wakes that are images of each other.

A bilaterally symmetric flight (a butterfly flapping both wings alike, its thorax moving in its
sagittal plane) has a flow that is its own mirror image in the sagittal plane. The left wing,
its wake and every velocity on the left are then the reflections of the right's, and the
vortex-lattice model need only compute the right half: each right-half target point sees the
right lattices directly and the left lattices as the right lattices seen from the target's
mirror image, since for the reflection ``M`` in the plane and any lattice ``L``

    ``v_{M L}(p) = M v_L(M p)``

(the velocity of the mirrored lattice carrying the mirror-symmetric circulation, Biot-Savart
being equivariant under reflections: vorticity is a pseudovector). Half the Biot-Savart
interactions, and a flow that is mirror-symmetric by construction, not to round-off.

Conventions
-----------
The mirror plane is the inertial-frame plane ``x[axis] = 0`` (the butterfly's lab frame:
``axis = 2``, z lateral). A :class:`MirrorPair` names an *image* surface and its *source*: the
image's nodes are the source's reflected, node for node (``reversed_columns = False``; the
butterfly's two wings share one surface-frame mesh) or with the spanwise node order reversed
(``True``; :func:`papilio.geometry.mirror_nodes`, the flyer's). The symmetric circulation of
an image ring is then ``-1`` (node for node: the reflected ring runs the other way about its
normal) or ``+1`` (reversed columns) times its source ring's: :attr:`MirrorPair.sign`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from papilio.aero.interface import SurfaceLoads
from papilio.aero.vlm.wake import Wake
from papilio.errors import ConfigError

FloatArray = NDArray[np.float64]

#: ``aerodynamics.symmetry`` values: ``"auto"`` (the mirror where the case's flight is
#: symmetric by construction, :func:`papilio.simulate.runs.mirror_symmetric`), ``"mirror"``
#: (asked for: a step that is not symmetric is an error) or ``"none"``.
SYMMETRY_MODES = ("auto", "mirror", "none")

#: Largest mismatch of an image's geometry (relative to the lattice's size) or point
#: velocities (relative to the largest speed) for which it counts as the mirror of its source:
#: far above the round-off of the kinematics chain (1e-16 relative), far below any physical
#: asymmetry a flight could have.
MIRROR_TOLERANCE = 1e-9


class MirrorSymmetryWarning(UserWarning):
    """A model that used the mirror symmetry computes every surface from now on (its
    kinematics or a restored state were not mirror-symmetric; the results stay right, only
    the saving is lost)."""


@dataclass(frozen=True)
class MirrorPair:
    """Surface ``image`` is the reflection of surface ``source``.

    Attributes
    ----------
    image, source
        Surface indices.
    reversed_columns
        Whether image node (i, j) is the reflection of source node (i, n_span - j) (True) or of
        source node (i, j) (False).
    """

    image: int
    source: int
    reversed_columns: bool = False

    @property
    def sign(self) -> float:
        """Image ring circulation over its source ring's in a symmetric flow (-1 or +1)."""
        return 1.0 if self.reversed_columns else -1.0


class MirrorSymmetry:
    """The reflection of a symmetric set of surfaces and what it maps.

    Parameters
    ----------
    pairs
        One :class:`MirrorPair` per image surface; every surface of the model is either an
        image or a source, exactly once.
    n_surfaces
        Number of surfaces of the model.
    axis
        Inertial axis normal to the mirror plane ``x[axis] = 0`` (0, 1 or 2).
    """

    def __init__(self, pairs: Sequence[MirrorPair], n_surfaces: int, axis: int = 2) -> None:
        if axis not in (0, 1, 2):
            raise ConfigError(f"mirror axis = {axis!r}: must be 0, 1 or 2")
        seen = [p.image for p in pairs] + [p.source for p in pairs]
        if sorted(seen) != list(range(n_surfaces)):
            raise ConfigError(
                f"mirror pairs {[(p.image, p.source) for p in pairs]}: every one of the "
                f"{n_surfaces} surfaces must be an image or a source exactly once"
            )
        self.pairs = tuple(pairs)
        self.axis = int(axis)
        #: Source surface indices, in pair order.
        self.sources = tuple(p.source for p in self.pairs)

    # ------------------------------------------------------------------ points and vectors
    def reflect(self, x: FloatArray) -> FloatArray:
        """The reflection of points or (polar) vectors.

        Parameters
        ----------
        x : numpy.ndarray
            ``(..., 3)`` points [m] or vectors.

        Returns
        -------
        numpy.ndarray
            Their reflections (a new array).
        """
        out = np.array(x, dtype=float, copy=True)
        out[..., self.axis] *= -1.0
        return out

    def reflect_soa(self, x: FloatArray) -> FloatArray:
        """The reflection of points or vectors stored as a structure of arrays.

        Parameters
        ----------
        x : numpy.ndarray
            ``(3, M)`` points [m] or vectors.

        Returns
        -------
        numpy.ndarray
            Their reflections (a new array).
        """
        out = np.array(x, dtype=float, copy=True)
        out[self.axis] *= -1.0
        return out

    def reflect_soa_inplace(self, x: FloatArray) -> FloatArray:
        """Reflect points or vectors stored as a structure of arrays, in place.

        Parameters
        ----------
        x : numpy.ndarray
            ``(3, M)`` points [m] or vectors, overwritten.

        Returns
        -------
        numpy.ndarray
            ``x``.
        """
        x[self.axis] *= -1.0
        return x

    # ------------------------------------------------------------------ grids and fields
    @staticmethod
    def columns(pair: MirrorPair, values: FloatArray) -> FloatArray:
        """Values on a source grid in the image's column order.

        Parameters
        ----------
        pair : MirrorPair
            The pair.
        values : numpy.ndarray
            ``(rows, columns, ...)`` values on the source's nodes or rings.

        Returns
        -------
        numpy.ndarray
            The values in the image's order (a view).
        """
        return values[:, ::-1] if pair.reversed_columns else values

    def nodes(self, pair: MirrorPair, nodes: FloatArray) -> FloatArray:
        """The image of a source node grid (wing or wake), or of vectors on its nodes.

        Parameters
        ----------
        pair : MirrorPair
            The pair.
        nodes : numpy.ndarray
            ``(rows, columns, 3)`` source nodes [m] (or node velocities [m/s]).

        Returns
        -------
        numpy.ndarray
            The image's nodes (a new array).
        """
        return self.reflect(self.columns(pair, nodes))

    def circulation(self, pair: MirrorPair, circulation: FloatArray) -> FloatArray:
        """The image of a source ring circulation grid.

        Parameters
        ----------
        pair : MirrorPair
            The pair.
        circulation : numpy.ndarray
            ``(rows, columns)`` source ring circulations [m^2/s].

        Returns
        -------
        numpy.ndarray
            The image's ring circulations [m^2/s].
        """
        return pair.sign * self.columns(pair, circulation)

    def wake(self, pair: MirrorPair, wake: Wake) -> Wake:
        """The image of a source wake.

        Parameters
        ----------
        pair : MirrorPair
            The pair.
        wake : Wake
            The source's wake.

        Returns
        -------
        Wake
            The image's wake (new arrays).
        """
        return Wake(nodes=self.nodes(pair, wake.nodes),
                    strengths=self.circulation(pair, wake.strengths),
                    ages=wake.ages.copy())

    def loads(self, pair: MirrorPair, loads: SurfaceLoads) -> SurfaceLoads:
        """The image surface's loads from its source's (moment about the image's origin,
        which is the reflection of the source's).

        Forces and points reflect as polar vectors; the moment, a pseudovector, as ``-M m``;
        the pressure jump along the image's normal takes the circulation's sign (the image's
        normal is ``-M n`` node for node, ``M n`` with reversed columns).

        Parameters
        ----------
        pair : MirrorPair
            The pair.
        loads : SurfaceLoads
            The source's loads (inertial frame).

        Returns
        -------
        SurfaceLoads
            The image's loads.
        """
        return SurfaceLoads(
            force=self.reflect(loads.force),
            moment=-self.reflect(loads.moment),
            panel_forces=self.reflect(self.columns(pair, loads.panel_forces)),
            panel_points=self.reflect(self.columns(pair, loads.panel_points)),
            pressure_jump=pair.sign * np.array(self.columns(pair, loads.pressure_jump)),
        )

    # ------------------------------------------------------------------ checks
    def node_mismatch(self, pair: MirrorPair, image_nodes: FloatArray,
                      source_nodes: FloatArray) -> float:
        """How far image nodes are from the reflected source nodes.

        Parameters
        ----------
        pair : MirrorPair
            The pair.
        image_nodes, source_nodes : numpy.ndarray
            ``(rows, columns, 3)`` nodes [m].

        Returns
        -------
        float
            The largest distance, relative to the source grid's size (its largest coordinate
            or extent); infinite for grids of different shapes.
        """
        if image_nodes.shape != source_nodes.shape:
            return np.inf
        scale = max(float(np.max(np.abs(source_nodes))),
                    float(np.ptp(source_nodes.reshape(-1, 3), axis=0).max()), 1e-300)
        return float(np.max(np.abs(image_nodes - self.nodes(pair, source_nodes)))) / scale


def detect_pairs(image_source: Sequence[tuple[int, int]], ring_nodes: Sequence[FloatArray],
                 axis: int) -> list[MirrorPair]:
    """The :class:`MirrorPair` of each ``(image, source)``, its column order found from the
    surfaces' placed ring nodes.

    Parameters
    ----------
    image_source
        ``(image, source)`` surface indices.
    ring_nodes
        Each surface's ring nodes ``(nc + 1, ns + 1, 3)`` [m], inertial frame.
    axis
        The mirror plane's normal axis.

    Returns
    -------
    list of MirrorPair

    Raises
    ------
    ConfigError
        Where an image is the reflection of its source in neither node order.
    """
    pairs = []
    probe = MirrorSymmetry([], 0, axis)
    for image, source in image_source:
        best = None
        for rev in (False, True):
            pair = MirrorPair(int(image), int(source), rev)
            mismatch = probe.node_mismatch(pair, ring_nodes[image], ring_nodes[source])
            if mismatch <= MIRROR_TOLERANCE:
                best = pair
                break
        if best is None:
            raise ConfigError(
                f"mirror symmetry: surface {image} is not the mirror image of surface {source} "
                f"in the plane x[{axis}] = 0 (neither node for node nor with reversed columns)"
            )
        pairs.append(best)
    return pairs
