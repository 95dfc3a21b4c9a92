"""Added-mass stabilization of the explicit aerodynamic coupling (free coordinates only).

Why
---
The vortex-lattice loads contain the unsteady term ``rho dGamma/dt A n``: for a wing
accelerating normal to itself it is the reaction of the air's added mass, ``-m_a a``. With
the explicit coupling of :mod:`papilio.simulate.loop` the step's loads carry the acceleration
of the previous steps, ``M qdd_n = F - M_a qdd_{n-1} + ...``, which diverges (whatever the
step, faster for smaller steps) as soon as the added inertia exceeds the structural one in some
free direction. It does for the free butterfly: the wings are light (21 mg each), the air they
carry is of the same order (``rho pi c^2 / 4`` per unit span ~ 30 mg per wing), and the thorax
pitch inertia is small. Observed: a VLM free flight of individual B spun to 400 deg within
half a flap, earlier with a smaller step (quasi-steady and vacuum runs are fine).

What
----
The classical remedy of partitioned fluid-structure solvers (an "added-mass" or
"artificial-compliance" preconditioner): an estimate ``M_a(q)`` of the generalized added mass
goes to both sides of the free equations,

    ``(M + M_a) qdd_n + h = tau_air,n + M_a qdd*``,

with ``qdd*`` the previous step's accelerations. When ``M_a`` matches the air's added mass the
lagged term in ``tau_air`` is cancelled by ``M_a qdd*`` and the implicit ``M_a qdd_n`` takes its
place: the scheme is stable for any ratio of added to structural mass (a rough ``M_a`` suffices:
errors up to the size of ``M + M_a`` stay stable). The price is an ``M_a (qdd_n - qdd*)``
perturbation: O(dt) (first order in the step). It is applied only where the aerodynamics model
has added-mass effects (``aerodynamics.added_mass_stabilization``, default on for the vortex
lattice); prescribed coordinates are unaffected (their accelerations are given; their control
forces are computed with the true ``M``).

Estimate: flat-plate strip theory. A strip of chord ``c`` and width ``ds`` carries
``rho pi c^2 / 4 ds`` of air along its normal; spread uniformly over its panels (panel ``p`` of
area ``A_p``: ``m_p = rho pi c A_p / 4``), at the panel centroid ``x_p``, normal ``n_p``:

    ``M_a = sum_p m_p (n_p . J_p)^T (n_p . J_p)``,   ``J_p`` the (3, n) Jacobian of ``x_p``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from papilio.simulate.system import MultibodySystem

FloatArray = NDArray[np.float64]


class AddedMassEstimate:
    """Flat-plate generalized added mass of the wings.

    Parameters
    ----------
    system
        The multibody system.
    wing_nodes
        ``{body: (nc + 1, ns + 1, 3) node grid in the body frame [m]}``.
    density
        Air density [kg/m^3].
    """

    def __init__(self, system: MultibodySystem, wing_nodes: dict[str, FloatArray],
                 density: float) -> None:
        self.system = system
        self.density = float(density)
        self._bodies: list[str] = []
        self._centroids: list[FloatArray] = []
        self._normals: list[FloatArray] = []
        self._masses: list[FloatArray] = []
        for body, nodes in wing_nodes.items():
            n = np.asarray(nodes, dtype=float)
            a, b, c, d = n[:-1, :-1], n[:-1, 1:], n[1:, 1:], n[1:, :-1]
            cross = 0.5 * np.cross(c - a, b - d)
            area = np.linalg.norm(cross, axis=-1)
            normal = cross / np.maximum(area, 1e-300)[..., None]
            chord = np.linalg.norm(0.5 * (n[-1, :-1] + n[-1, 1:]) - 0.5 * (n[0, :-1] + n[0, 1:]),
                                   axis=-1)
            mass = self.density * np.pi / 4.0 * chord[None, :] * area
            self._bodies.append(body)
            self._centroids.append((0.25 * (a + b + c + d)).reshape(-1, 3))
            self._normals.append(normal.reshape(-1, 3))
            self._masses.append(mass.reshape(-1))

    @property
    def total_mass(self) -> float:
        """Sum of the panels' added masses [kg] (all wings)."""
        return float(sum(m.sum() for m in self._masses))

    def matrix(self, q: FloatArray) -> FloatArray:
        """(n, n) generalized added mass at configuration ``q`` [kg, kg m, kg m^2]."""
        n = self.system.n
        out = np.zeros((n, n))
        states = self.system.body_states(q, np.zeros(n), frame="lab")
        for body, cen, nor, mass in zip(self._bodies, self._centroids, self._normals,
                                        self._masses, strict=True):
            st = states[body]
            jac = self.system.point_jacobian(q, body, st.position)  # (6, n) at the origin
            r = cen @ st.rotation.T  # centroid offsets from the origin, lab
            nw = nor @ st.rotation.T  # normals, lab
            # n . (v_o + w x r) = n . v_o + (r x n) . w
            rows = nw @ jac[:3] + np.cross(r, nw) @ jac[3:]
            out += rows.T @ (mass[:, None] * rows)
        return out


class LatticeAddedMass:
    """The vortex lattice's own generalized added mass (exact for the discrete model).

    Built from :meth:`papilio.aero.vlm.VortexLatticeModel.added_mass_operator` at the last
    aerodynamic step: ``M_a = -U_f^T diag(rho A) influence^-1 U_c`` with ``U`` the normal
    projections of the point Jacobians at the collocation and force points. Unlike the
    flat-plate :class:`AddedMassEstimate` it matches the air's acceleration-proportional
    reaction as the lattice computes it, so the stabilized equations treat it implicitly with
    no residual lag (measured: the free flight of individual B converges with the step).

    Parameters
    ----------
    system
        The multibody system (its ``lab`` frame is the aerodynamics model's inertial frame).
    aero
        The vortex-lattice model, surfaces in the order of ``bodies``.
    bodies
        The body carrying each lattice surface.
    """

    def __init__(self, system: MultibodySystem, aero: object,
                 bodies: Sequence[str]) -> None:
        self.system = system
        self.aero = aero
        self.bodies = tuple(bodies)

    def matrix(self, q: FloatArray) -> FloatArray:
        """(n, n) generalized added mass at ``q`` from the last aerodynamic step."""
        op = self.aero.added_mass_operator()  # type: ignore[attr-defined]
        n = self.system.n
        states = self.system.body_states(q, np.zeros(n), frame="lab")
        rows_c = np.empty((op.normals.shape[0], n))
        rows_f = np.empty_like(rows_c)
        for k, body in enumerate(self.bodies):
            sl = slice(op.offsets[k], op.offsets[k + 1])
            origin = states[body].position
            jac = self.system.point_jacobian(q, body, origin)  # (6, n) at the body origin
            nor = op.normals[sl]
            # n . (v_o + w x r) = n . v_o + (r x n) . w
            rows_c[sl] = nor @ jac[:3] + np.cross(op.collocation[sl] - origin, nor) @ jac[3:]
            rows_f[sl] = nor @ jac[:3] + np.cross(op.force_points[sl] - origin, nor) @ jac[3:]
        return op.generalized(rows_c, rows_f)


def stabilized_rhs_shift(added: FloatArray, qdd_ref: FloatArray) -> FloatArray:
    """``M_a qdd*``: the right-hand-side term of the stabilized equations."""
    return added @ qdd_ref


__all__: Sequence[str] = ("AddedMassEstimate", "LatticeAddedMass", "stabilized_rhs_shift")
