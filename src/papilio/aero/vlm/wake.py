"""The wake of one lifting surface: rows of vortex rings shed from its trailing edge.

The wake is a ring lattice whose node row 0 lies on the surface's trailing-edge ring nodes
and whose rows run downstream, newest first: ring row 0 is the panel shed in the current step,
the last row the oldest. Storing it newest-first makes the surface lattice and its wake one
continuous lattice (the bound trailing-edge segment and the wake's first segment coincide).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

WAKE_MODELS = ("free", "rigid", "none")
#: How the older wake rows' velocities are summed (``VortexLatticeModel(wake_solver=...)``).
WAKE_SOLVERS = ("auto", "direct", "tree")
#: Arithmetic of the free wake's convection velocities
#: (``VortexLatticeModel(wake_precision=...)``).
WAKE_PRECISIONS = ("double", "mixed")


@dataclass
class Wake:
    """Wake rings of one surface, inertial frame.

    Attributes
    ----------
    nodes
        (n_rows + 1, n_span + 1, 3) wake nodes [m]; row 0 on the trailing edge.
    strengths
        (n_rows, n_span) ring circulations [m^2/s]; row 0 the newest.
    ages
        (n_rows + 1,) age [s] of each node row (time since it left the trailing edge).
    """

    nodes: FloatArray
    strengths: FloatArray
    ages: FloatArray = field(default_factory=lambda: np.zeros(1))

    @classmethod
    def empty(cls, trailing_edge: FloatArray) -> Wake:
        """A wake with no rings, its single node row on the trailing edge (n_span + 1, 3).

        Parameters
        ----------
        trailing_edge : numpy.ndarray
            (n_span + 1, 3) trailing-edge nodes [m], inertial frame.

        Returns
        -------
        Wake
            The empty wake.
        """
        return cls(
            nodes=np.array(trailing_edge, dtype=float)[None].copy(),
            strengths=np.zeros((0, trailing_edge.shape[0] - 1)),
            ages=np.zeros(1),
        )

    @property
    def n_rows(self) -> int:
        """Number of wake ring rows."""
        return self.strengths.shape[0]

    def shed_row(self, trailing_edge: FloatArray) -> None:
        """Prepend a node row on the trailing edge: the rows behind it become ring row 0's end.

        The new ring row 0 spans from the current trailing edge to where the previous
        trailing-edge nodes have been convected; its strength is set by the Kutta condition
        (:meth:`set_newest_strength`).

        Parameters
        ----------
        trailing_edge : numpy.ndarray
            (n_span + 1, 3) the trailing-edge nodes [m] now, inertial frame.
        """
        self.nodes = np.concatenate([trailing_edge[None], self.nodes], axis=0)
        self.strengths = np.concatenate(
            [np.zeros((1, self.strengths.shape[1])), self.strengths], axis=0
        )
        self.ages = np.concatenate([[0.0], self.ages])

    def set_newest_strength(self, trailing_edge_strengths: FloatArray) -> None:
        """Kutta condition: the newest wake ring carries the trailing-edge ring's circulation.

        Parameters
        ----------
        trailing_edge_strengths : numpy.ndarray
            (n_span,) circulations [m^2/s] of the trailing-edge bound rings.
        """
        if self.n_rows:
            self.strengths[0] = trailing_edge_strengths

    def truncate(self, max_age: float | None) -> None:
        """Drop ring rows whose far node row is older than ``max_age`` [s] (None: keep all).

        Parameters
        ----------
        max_age : float or None
            Largest kept age [s]; None keeps every row.
        """
        if max_age is None or self.n_rows == 0:
            return
        keep_rows = int(np.searchsorted(self.ages, max_age + 1e-12 * max(max_age, 1.0),
                                        side="right"))  # node rows no older than max_age
        keep_rings = max(keep_rows - 1, 1)
        if keep_rings < self.n_rows:
            self.nodes = self.nodes[: keep_rings + 1]
            self.strengths = self.strengths[:keep_rings]
            self.ages = self.ages[: keep_rings + 1]

    def advance(self, displacement: FloatArray, dt: float) -> None:
        """Move every node by ``displacement`` (n_rows + 1, n_span + 1, 3) [m]; age by dt [s].

        Parameters
        ----------
        displacement : numpy.ndarray
            (n_rows + 1, n_span + 1, 3) displacement [m] of every node.
        dt : float
            Time step [s] by which the rows age.
        """
        self.nodes = self.nodes + displacement
        self.ages = self.ages + dt
