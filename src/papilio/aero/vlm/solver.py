"""The unsteady vortex-lattice method (UVLM) with a free, rigid or no wake.

Each rigid lifting surface carries a lattice of vortex rings (see :mod:`.lattice`); every
time step a row of wake rings is shed from each trailing edge and the ring circulations are
found from no-penetration at the collocation points. Katz & Plotkin (2001), ch. 13, is the
reference; the choices below are papilio's.

Time step ``t_{n-1} -> t_n``
----------------------------
1. Wake nodes move with the local flow velocity (free stream plus the velocity induced by all
   surfaces and wakes) for ``wake="free"`` (roll-up), with the free stream alone for
   ``wake="rigid"``: second-order Adams-Bashforth on the velocities found at ``t_{n-1}`` and
   ``t_{n-2}`` (variable-step form; forward Euler for the row that has only one). Forward
   Euler alone amplifies every rotating motion by ``1 + (omega dt)^2 / 2`` per step, which
   turned round-off asymmetry of a symmetric flapping butterfly into a side force of 1e-3 of
   the lift within three flaps. Rows older than ``max_wake_age`` are dropped.
2. The surfaces take their poses at ``t_n`` and a new node row is shed on each trailing edge.
   The node row that left the trailing edge at ``t_{n-1}`` is placed a quarter of the way
   from the trailing edge to where the flow carried it (``shed_fraction = 0.25``), and the
   newest wake ring, between the trailing edge and that row, takes the trailing-edge ring's
   circulation *at t_n* (an implicit Kutta condition, solved together with the bound rings).
   The vorticity shed during the step thus sits a quarter step behind the trailing edge: the
   lumped-vortex (1/4 - 3/4) rule applied to the first wake panel, which the bound lattice's
   collocation points are built for. With the row left where the flow carried it (the common
   choice, ``shed_fraction = 1``) the indicial lift of a flat plate is 12% above Wagner's at
   two semichords of travel for 8 chordwise panels; with the quarter-step rule and a wake panel
   as long as the last bound panel (U dt = chord / n_chord) it is within 2.5% and converges to
   the exact Wagner function as the mesh is refined (``tests/verification``). The whole wake
   stays a quarter step "younger" than its material position, an O(dt) phase error that
   vanishes with the step.
3. One dense solve ``A gamma = b``: the self-influence block of every surface is computed once
   in its own frame (rigid surfaces: normal-velocity influence is invariant under rigid motion);
   the blocks between surfaces and the newest wake rings' columns are renewed every step.
4. Loads: Kutta-Joukowski ``rho Gamma (V x l)`` on every bound segment with the local relative
   velocity (free stream + induced - surface motion), plus the unsteady term
   ``rho dGamma/dt A n`` per ring (second-order backward difference on the last three steps,
   first order for the first two steps after the impulsive start). The segment forces keep
   the leading-edge suction that a normal-pressure integration of a flat lattice would miss;
   the ``leading_edge`` option drops it, rotates it into the normal force (Polhamus) or
   limits it (see :mod:`papilio.aero.vlm.leading_edge`).

``wake="none"`` is Senda et al. 2012's lumped-vortex comparison model: no free vortices; behind each
trailing-edge ring a steady semi-infinite trailing pair carrying the trailing-edge circulation
(closed ``far_wake_length`` downstream, where it induces nothing measurable), laid along the
free stream (the surface's chordwise axis in hover) and renewed every step.

Frames: everything the solver stores or returns is in the inertial frame unless a docstring
says otherwise.
"""

from __future__ import annotations

import contextlib
import copy
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import ThreadpoolController

from papilio.aero.interface import AerodynamicModel, SurfaceKinematics, SurfaceLoads
from papilio.aero.vlm import leading_edge
from papilio.aero.vlm import leading_edge_shedding as shedding
from papilio.aero.vlm.kernels import (
    add_lattice_velocities,
    lattice_velocities,
    ring_normal_influence,
)
from papilio.aero.vlm.lattice import LiftingSurface
from papilio.aero.vlm.leading_edge import DEFAULT_LESP_CRITICAL, LeadingEdgeModel
from papilio.aero.vlm.mirror import (
    MIRROR_TOLERANCE,
    MirrorPair,
    MirrorSymmetry,
    MirrorSymmetryWarning,
    detect_pairs,
)
from papilio.aero.vlm.segments import (
    lattice_segments,
    net_segment_strengths,
    segment_midpoints_and_vectors,
)
from papilio.aero.vlm.tree import (
    DEFAULT_TOLERANCE,
    SegmentTree,
    TreeParameters,
    build_tree,
    estimated_speedup,
    parameters_for_tolerance,
    tree_velocities,
)
from papilio.aero.vlm.wake import WAKE_MODELS, WAKE_PRECISIONS, WAKE_SOLVERS, Wake
from papilio.air import KINEMATIC_VISCOSITY_M2_S, core_growth_rate
from papilio.errors import ConfigError
from papilio.geometry import panel_centroids
from papilio.numerics import bdf2_coefficients, cross3

FloatArray = NDArray[np.float64]

# The dense solve is small (hundreds of unknowns): BLAS threads would only spin against the
# Numba kernels' threads (measured 5 ms instead of 0.7 ms per 256-unknown solve), so the
# solve runs on one BLAS thread.
_BLAS = ThreadpoolController()
_BLAS_POOLS = _BLAS.select(user_api="blas").lib_controllers


def _one_blas_thread() -> contextlib.AbstractContextManager[object]:
    """A context with BLAS on one thread; a no-op where it already is (or none is found).

    ``threadpoolctl``'s limit costs 0.4 ms per call, as much as the solve itself.
    """
    if all(pool.num_threads == 1 for pool in _BLAS_POOLS):
        return contextlib.nullcontext()
    return _BLAS.limit(limits=1, user_api="blas")

#: Default growth [m^2/s] of the wake cores' squared radius: ``4 alpha delta nu``
#: (:func:`papilio.air.core_growth_rate`) with the air of :mod:`papilio.air` and Squire's
#: eddy-viscosity factor delta = 10.
DEFAULT_CORE_GROWTH = core_growth_rate(10.0, KINEMATIC_VISCOSITY_M2_S)

# Regularization of the lattice (defaults of VortexLatticeModel; its docstring gives the cases
# that fixed each value). Lengths are fractions of the panel chords so that the model does not
# change with the units or the size of the animal.
#: Core radius of a surface's own bound segments, fraction of its smallest mean panel chord:
#: small against the smallest panels, since a butterfly wing closes to a point at its tip and a
#: larger core there swamps the tip rings' own induction (near-singular rows).
BOUND_CORE_FRACTION = 0.01
#: Core radius with which a surface sees another surface's bound segments (and its newest wake
#: ring), fraction of the smallest mean panel chord: two wings passing a few panel chords
#: apart then give no load spikes (with the bound core the tethered butterfly's lift jumped by
#: 20 times its weight between steps).
INTERACTION_CORE_FRACTION = 0.1
#: Core radius of the wake segments, fraction of the largest mean panel chord: bounded
#: velocities where wake filaments pass near a wing.
WAKE_CORE_FRACTION = 0.1
#: Length of the steady trailing pairs of ``wake="none"``, in largest chords: closed so far
#: downstream that the closing segment induces nothing measurable at the wing.
FAR_WAKE_CHORDS = 100.0
#: Where the newest shed row sits between the trailing edge and where the flow carried the
#: previous trailing-edge nodes: the lumped-vortex quarter-step rule (Wagner's indicial lift to
#: 2.5% with 8 chordwise panels, against 12% for 1).
SHED_FRACTION = 0.25
#: Wake rows younger than this many mean chords of free-stream travel keep the small cores
#: (the start-up and Kutta-region accuracy rests on them); older rows get at least the aged
#: core, so a wing sweeping through its older wake does not see filaments thinner than its
#: panels (the tethered individual A's lift otherwise reached 1e4 N).
SHARP_WAKE_CHORDS = 0.75
#: In hover (no free stream, no convective time scale): the newest rows that keep the small
#: cores.
SHARP_WAKE_ROWS = 6

#: ``wake_solver = "auto"`` considers the tree code from this many older-wake segments on:
#: the break-even measured with ``benchmarks/wake_tree.py`` on the 2-core project machine
#: (speed-up 0.30 at 3e3 segments, 1.03 at 1e4, 3.25 at 3e4).
TREE_MIN_SEGMENTS = 10000
#: ... and uses it only where its predicted cost is below this fraction of direct summation.
TREE_MAX_COST_FRACTION = 0.7


@dataclass
class _Placed:
    """A surface's geometry at the current instant, inertial frame."""

    ring_nodes: FloatArray  # (nc + 1, ns + 1, 3)
    collocation: FloatArray  # (nc * ns, 3)
    normals: FloatArray  # (nc * ns, 3)
    kinematics: SurfaceKinematics


@dataclass
class VortexLatticeState:
    """Everything the solver remembers between steps (for checkpoints and restarts).

    Attributes
    ----------
    time
        Time [s] of the last step.
    circulation
        Ring circulations [m^2/s] of each surface, (nc, ns) each.
    wakes
        Each surface's wake (inertial frame).
    wake_velocity
        Velocity [m/s] of each wake's nodes found at ``time``, used for the next convection.
    kinematics
        The surfaces' kinematics at ``time``.
    history
        Earlier solutions for the circulation's time derivative: up to two pairs
        ``(time, circulation list)``, oldest first, from steps after the start.
    previous_wake_velocity, previous_dt
        The wake velocities of the step before ``time`` and that step's length [s], for the
        second-order convection (None before the second step).
    leading_edge_wakes, leading_edge_wake_velocity, previous_leading_edge_wake_velocity
        ``leading_edge = "shedding"`` only (None otherwise): each surface's leading-edge
        sheet (:mod:`papilio.aero.vlm.leading_edge_shedding`) and its nodes' velocities at
        ``time`` and at the step before.
    """

    time: float
    circulation: list[FloatArray]
    wakes: list[Wake]
    wake_velocity: list[FloatArray]
    kinematics: list[SurfaceKinematics]
    history: list[tuple[float, list[FloatArray]]] = field(default_factory=list)
    previous_wake_velocity: list[FloatArray] | None = None
    previous_dt: float | None = None
    leading_edge_wakes: list[Wake] | None = None
    leading_edge_wake_velocity: list[FloatArray] | None = None
    previous_leading_edge_wake_velocity: list[FloatArray] | None = None


@dataclass(frozen=True)
class AddedMassOperator:
    """How the unsteady lattice loads answer surface accelerations (inertial frame).

    With ``a_i`` the acceleration of collocation point i, the part of the unsteady panel force
    that is proportional to the accelerations is

        ``f_p = weights_p n_p [influence^-1 (n . a)]_p``, applied at ``force_points_p``.

    For generalized coordinates with point Jacobians ``J``, rows ``U_c[i] = n_i . J(x_i)`` and
    ``U_f[p] = n_p . J(x_p)`` give the generalized added mass
    ``M_a = -U_f^T diag(weights) influence^-1 U_c`` (see :meth:`generalized`).

    Attributes
    ----------
    influence
        (P, P) influence matrix of the last solve [1/m] (all surfaces, wake columns included).
    collocation, normals
        (P, 3) collocation points [m] and unit normals.
    force_points
        (P, 3) panel centroids [m], where the unsteady force acts.
    weights
        (P,) density times panel area [kg/m].
    offsets
        (n_surfaces + 1,) panel index ranges of the surfaces.
    """

    influence: FloatArray
    collocation: FloatArray
    normals: FloatArray
    force_points: FloatArray
    weights: FloatArray
    offsets: NDArray[np.int64]

    def generalized(self, normal_jacobian_c: FloatArray, normal_jacobian_f: FloatArray
                    ) -> FloatArray:
        """``M_a = -U_f^T diag(weights) influence^-1 U_c`` [generalized mass units].

        Parameters
        ----------
        normal_jacobian_c, normal_jacobian_f
            (P, n) rows ``n . J`` at the collocation points and at the force points.

        Returns
        -------
        numpy.ndarray
            (n, n) added-mass matrix ``M_a`` in the generalized coordinates.
        """
        with _one_blas_thread():
            response = np.linalg.solve(self.influence, normal_jacobian_c)
        return -normal_jacobian_f.T @ (self.weights[:, None] * response)



def _add_tree_velocities(tree: SegmentTree, targets: Sequence[FloatArray],
                         blocks: Sequence[FloatArray], parameters: TreeParameters) -> None:
    """Add the tree's velocities at every target block to the matching output block.

    One tree evaluation over all targets at once (its traversal is shared).

    Parameters
    ----------
    tree
        The older wake rows' segments.
    targets
        (3, n_k) target coordinates [m], inertial frame.
    blocks
        (3, n_k) velocities [m/s] to add to, in the order of ``targets``.
    parameters
        The tree's accuracy parameters.
    """
    all_targets = np.concatenate(targets, axis=1)
    from_tree = np.zeros_like(all_targets)
    tree_velocities(tree, all_targets, from_tree, parameters)
    start = 0
    for block in blocks:
        block += from_tree[:, start : start + block.shape[1]]
        start += block.shape[1]

class VortexLatticeModel(AerodynamicModel):
    """Unsteady vortex-ring panel method for any number of rigid lifting surfaces.

    Parameters
    ----------
    surfaces
        The lifting surfaces, each meshed in its own frame.
    density
        Air density [kg/m^3].
    freestream
        (3,) velocity of the undisturbed air [m/s], inertial frame.
    wake
        ``"free"`` (roll-up), ``"rigid"`` (wake carried by the free stream only) or ``"none"``
        (steady trailing wake renewed every step: the lumped-vortex model).
    max_wake_age
        Wake rows older than this [s] are dropped (None keeps the whole wake). Smith et al. 1996
        compares half-period and one-period wakes.
    bound_core_radius
        Core radius [m] of the bound segments as a surface sees its own lattice; default 1% of
        the smallest mean panel chord. It must stay small against the smallest panels: a
        butterfly wing closes to a point at its tip, and a core of 10% of the *mean* panel
        chord there swamps the tip rings' own induction (near-singular rows, a free wake that
        blew up within a tenth of a flap).
    interaction_core_radius
        Core radius [m] with which a surface sees *another* surface's bound segments (and the
        other's newest wake ring); default 10% of the smallest mean panel chord. Two wings that
        pass a few panel chords apart (a butterfly's at the top of its stroke) then give no
        load spikes: with the bound core there, the tethered butterfly's lift jumped by 20
        times its weight from one step to the next and its free flight did not converge with
        the step. Surfaces that share an edge (two half-wings meeting at a root) see each
        other's coinciding root segments with this core and their own with the bound core;
        the classical cases stay well within tolerance (the mirror pair stays symmetric to
        round-off).
    wake_core_radius
        Core radius [m] of the wake segments; default 10% of the largest mean panel chord, so
        that wake filaments passing near a wing, or two wings that touch, give bounded
        velocities.
    far_wake_length
        Length [m] of the trailing pairs of ``wake="none"``; default 100 times the largest
        chord.
    shed_fraction
        Where the newest shed row is placed, as a fraction of the way from the trailing edge to
        where the flow carried the previous trailing-edge nodes (0 < f <= 1); default 0.25.
    sharp_wake_chords, sharp_wake_rows, aged_wake_core_radius
        Wake rows younger than the time the free stream needs to travel ``sharp_wake_chords``
        mean chords (default 0.75; in hover, without a free stream: the newest
        ``sharp_wake_rows`` rows, default 6) keep the cores above; older rows have a core of at
        least ``aged_wake_core_radius`` [m] (default: the smallest mean panel chord). The
        window is a physical age, so refining the step does not change the model. The
        start-up and Kutta-region accuracy rests on the newest rows; a wing that
        sweeps through older wake (a butterfly's upstroke through its downstroke wake at
        St ~ 2, Yokoyama et al. 2013's tethered individual A) must not see filaments thinner than
        its panels: there the lift jumped between steps until it reached 1e4 N. With the floor the
        classical cases stay within tolerance (Wagner at s = 2: 2.7%).
    wake_solver
        How the velocity that the wake rings older than the newest row induce (on collocation
        points, bound segments and wake nodes) is summed: ``"direct"`` (every segment), ``"tree"``
        (Barnes-Hut, :mod:`.tree`, to ``wake_tree_tolerance``) or ``"auto"`` (default: the tree
        where it is predicted to be cheaper: at least :data:`TREE_MIN_SEGMENTS` older-wake
        segments and a predicted cost below :data:`TREE_MAX_COST_FRACTION` of direct summation,
        decided every step from the wake's geometry alone, so a resumed run makes the same
        choices). The bound lattices and the newest wake row are always summed directly.
        Large wake cores (old, diffused wake) force the tree to sum most pairs directly (its
        far field is the singular law, valid only many core radii away), so ``"auto"``
        stays direct there.
    wake_tree_tolerance
        Target relative accuracy (RMS over the targets) of the tree code's velocities; default
        1e-4 (see :func:`.tree.parameters_for_tolerance`).
    leading_edge
        What the lattice does with its leading-edge suction: ``"attached"`` (kept: the
        classical thin-wing loads, default), ``"normal"`` (dropped: pressure integration),
        ``"separated"`` (Polhamus' suction analogy), ``"lesp"`` (kept up to a critical
        leading-edge suction parameter); see :mod:`papilio.aero.vlm.leading_edge`; or
        ``"shedding"``: vortex sheets shed from the leading edges where the leading-edge suction
        parameter would exceed its critical value, with the ``"lesp"`` loads
        (:mod:`papilio.aero.vlm.leading_edge_shedding`; needs a free or rigid wake).
    lesp_critical
        Critical leading-edge suction parameter of ``leading_edge = "lesp"`` and
        ``"shedding"`` (``"shedding"`` computes every surface: a non-strict ``mirror`` is
        dropped, a strict one refused).
    leading_edge_core_radius
        ``"shedding"``: smallest core radius [m] of the leading-edge sheets' free segments;
        default :data:`~papilio.aero.vlm.leading_edge_shedding.SHEET_CORE_CHORDS` times the
        surfaces' mean chord (see there for why so thick).
    wake_precision
        Arithmetic of the velocities that convect a free wake's nodes (nine tenths of a
        flapping run's Biot-Savart work): ``"double"`` (default, float64) or ``"mixed"``
        (float32 per-segment arithmetic on float64 coordinates and row sums,
        :func:`~papilio.aero.vlm.kernels.lattice_velocities_mixed`: a relative ~1e-6 of the
        local velocity, the prescribed butterfly's flap 1.3x cheaper, its loads within 5e-5
        of their amplitude; docs/performance.md). The loads, the circulation and
        :meth:`induced_velocity` are float64 either way. Why not the default: computing
        both wings, float32 rounding breaks a mirror-symmetric pair's symmetry at ~1e-6 of
        the lift instead of round-off (``tests/verification/test_verification_symmetry.py``
        asks for 1e-12), and the symmetric 15-DOF flight then leaves its symmetric subspace
        sooner. With ``mirror`` the symmetry stays exact, and the prescribed butterfly's
        loads move by 9e-8 of their amplitude in three flaps, but the tethered individual
        A's wake (its wings sweep through it) amplifies the float32 differences to 7e-4 of
        the amplitude (docs/performance.md): an opt-in for flights known to tolerate it
        (``cases/yokoyama2013_prescribed.toml`` sets it: loads within 3.2e-7 of the double
        run's amplitude over its three flaps, 1.5x less CPU per flap on Zen 5).
    core_growth
        Growth rate [m^2/s] of the wake cores' squared radius with age:
        ``rc(age)^2 = wake_core_radius^2 + core_growth * age`` (Lamb-Oseen diffusion,
        ``4 alpha delta nu`` with alpha = 1.25643). Default: :data:`DEFAULT_CORE_GROWTH`, air
        (:mod:`papilio.air`, nu = 1.54e-5 m^2/s) with a Squire eddy-viscosity factor
        delta = 10, i.e. 7.7e-4 m^2/s. Without it a flapping wing
        in near-hover that cuts through its own wake piles shed vorticity into ever tighter
        vortices until the free wake diverges (seen on Li et al. 2025's flyer after three strokes);
        new wake rows keep the small core, so the Kutta-region accuracy is unchanged.
    mirror
        ``(image, source)`` surface pairs of a mirror-symmetric flight (None: no symmetry
        used, the default). Surface ``image`` and its wake are then taken to be the
        reflections of surface ``source`` and its wake in the inertial plane
        ``x[mirror_axis] = 0`` (:mod:`papilio.aero.vlm.mirror`): only the sources' targets
        (collocation points, bound-segment midpoints, wake nodes) are computed, each against
        the sources' lattices and, through the target's reflection, their images; the
        circulation comes from the reduced (sources only) system; the images' circulation,
        wake, wake velocities and loads are the reflections of their sources'. Half the
        Biot-Savart work and exact mirror symmetry; the results equal the full computation's
        to round-off (``tests/aero/test_aero_vlm_mirror.py``). Every step checks that the
        kinematics given for each image are the reflection of its source's (nodes to
        :data:`~papilio.aero.vlm.mirror.MIRROR_TOLERANCE` of the lattice's size, point
        velocities to that fraction of the largest speed); the free stream must lie in the
        plane.
    mirror_axis
        Inertial axis normal to the mirror plane (default 2: the butterfly's lab z, lateral).
    mirror_strict
        What a step whose kinematics (or a restored state) are not mirror-symmetric does:
        True (default) raises :class:`~papilio.errors.ConfigError`; False drops the symmetry
        for the rest of the run, computes every surface and says so once
        (:class:`~papilio.aero.vlm.mirror.MirrorSymmetryWarning`; ``aerodynamics.symmetry =
        "auto"``, where the symmetry was inferred from the case).
    """

    def __init__(
        self,
        surfaces: Sequence[LiftingSurface],
        density: float = 1.225,
        freestream: Sequence[float] | FloatArray = (0.0, 0.0, 0.0),
        wake: str = "free",
        max_wake_age: float | None = None,
        bound_core_radius: float | None = None,
        wake_core_radius: float | None = None,
        interaction_core_radius: float | None = None,
        far_wake_length: float | None = None,
        shed_fraction: float = SHED_FRACTION,
        core_growth: float | None = None,
        sharp_wake_chords: float = SHARP_WAKE_CHORDS,
        sharp_wake_rows: int = SHARP_WAKE_ROWS,
        aged_wake_core_radius: float | None = None,
        wake_solver: str = "auto",
        wake_tree_tolerance: float = DEFAULT_TOLERANCE,
        leading_edge: str = "attached",
        lesp_critical: float = DEFAULT_LESP_CRITICAL,
        leading_edge_core_radius: float | None = None,
        wake_precision: str = "double",
        mirror: Sequence[tuple[int, int]] | None = None,
        mirror_axis: int = 2,
        mirror_strict: bool = True,
    ) -> None:
        if not surfaces:
            raise ConfigError("surfaces: at least one lifting surface is needed")
        if wake not in WAKE_MODELS:
            raise ConfigError(f"wake = {wake!r}: must be one of {', '.join(WAKE_MODELS)}")
        if not density > 0:
            raise ConfigError(f"density = {density!r}: must be > 0 kg/m^3")
        if max_wake_age is not None and not max_wake_age > 0:
            raise ConfigError(f"max_wake_age = {max_wake_age!r}: must be > 0 s or None")
        if not 0.0 < shed_fraction <= 1.0:
            raise ConfigError(f"shed_fraction = {shed_fraction!r}: must be in (0, 1]")
        self.shed_fraction = float(shed_fraction)
        self.leading_edge = LeadingEdgeModel(leading_edge, float(lesp_critical))
        self._shedding = self.leading_edge.name == "shedding"
        if self._shedding and wake == "none":
            raise ConfigError("leading_edge = 'shedding' needs wake = 'free' or 'rigid' (the shed "
                              "leading-edge vortices move with the flow)")
        self.core_growth = (
            DEFAULT_CORE_GROWTH if core_growth is None else float(core_growth)
        )
        if not self.core_growth >= 0:
            raise ConfigError(f"core_growth = {core_growth!r}: must be >= 0 m^2/s")
        self.surfaces = list(surfaces)
        self.density = float(density)
        self.freestream = np.asarray(freestream, dtype=float).reshape(3)
        self.wake_model = wake
        self.max_wake_age = max_wake_age
        panel_chords = [
            float(np.mean(np.linalg.norm(np.diff(s.nodes, axis=0), axis=-1)))
            for s in self.surfaces
        ]
        chords = [
            float(np.max(np.linalg.norm(s.nodes[-1] - s.nodes[0], axis=-1))) for s in self.surfaces
        ]
        self.bound_core_radius = (
            BOUND_CORE_FRACTION * min(panel_chords) if bound_core_radius is None
            else float(bound_core_radius)
        )
        self.interaction_core_radius = max(
            self.bound_core_radius,
            INTERACTION_CORE_FRACTION * min(panel_chords)
            if interaction_core_radius is None else float(interaction_core_radius),
        )
        self.wake_core_radius = (
            WAKE_CORE_FRACTION * max(panel_chords) if wake_core_radius is None
            else float(wake_core_radius)
        )
        if self.bound_core_radius < 0 or self.wake_core_radius < 0:
            raise ConfigError("core radii: must be >= 0 m")
        self.far_wake_length = (FAR_WAKE_CHORDS * max(chords) if far_wake_length is None
                                else far_wake_length)
        if isinstance(sharp_wake_rows, bool) or int(sharp_wake_rows) != sharp_wake_rows or (
            sharp_wake_rows < 1
        ):
            raise ConfigError(f"sharp_wake_rows = {sharp_wake_rows!r}: must be an integer >= 1")
        self.sharp_wake_rows = int(sharp_wake_rows)
        if wake_solver not in WAKE_SOLVERS:
            raise ConfigError(
                f"wake_solver = {wake_solver!r}: must be one of {', '.join(WAKE_SOLVERS)}"
            )
        if not 0.0 < wake_tree_tolerance < 1.0:
            raise ConfigError(
                f"wake_tree_tolerance = {wake_tree_tolerance!r}: must be in (0, 1)"
            )
        self.wake_solver = wake_solver
        if wake_precision not in WAKE_PRECISIONS:
            raise ConfigError(f"wake_precision = {wake_precision!r}: must be one of "
                              f"{', '.join(WAKE_PRECISIONS)}")
        self.wake_precision = wake_precision  # read every step, like wake_solver
        self.wake_tree_tolerance = float(wake_tree_tolerance)
        self._tree_parameters = parameters_for_tolerance(self.wake_tree_tolerance)
        if not sharp_wake_chords > 0:
            raise ConfigError(f"sharp_wake_chords = {sharp_wake_chords!r}: must be > 0")
        self.sharp_wake_chords = float(sharp_wake_chords)
        speed = float(np.linalg.norm(self.freestream))
        spans = [float(np.linalg.norm(sf.nodes[0, -1] - sf.nodes[0, 0])) for sf in self.surfaces]
        mean_chord = float(np.mean([
            sf.area / max(span, 1e-300) for sf, span in zip(self.surfaces, spans, strict=True)
        ]))
        self._sharp_wake_age = (
            self.sharp_wake_chords * mean_chord / speed if speed > 1e-12 else None
        )
        self.aged_wake_core_radius = (
            min(panel_chords) if aged_wake_core_radius is None else float(aged_wake_core_radius)
        )
        self.leading_edge_core_radius = (
            shedding.SHEET_CORE_CHORDS * mean_chord if leading_edge_core_radius is None
            else float(leading_edge_core_radius)
        )
        if not self.leading_edge_core_radius >= 0:
            raise ConfigError(
                f"leading_edge_core_radius = {leading_edge_core_radius!r}: must be >= 0 m")
        if not self.aged_wake_core_radius >= 0:
            raise ConfigError(
                f"aged_wake_core_radius = {aged_wake_core_radius!r}: must be >= 0 m"
            )
        # Panel offsets of each surface in the global unknown vector.
        sizes = [s.n_panels for s in self.surfaces]
        self._offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        self._self_influence = [self._surface_self_influence(s) for s in self.surfaces]
        # chord of each chordwise strip (leading- to trailing-edge midpoints), for "lesp"
        self._strip_chords = [
            np.linalg.norm(0.5 * (s.nodes[-1, 1:] + s.nodes[-1, :-1])
                           - 0.5 * (s.nodes[0, 1:] + s.nodes[0, :-1]), axis=-1)
            for s in self.surfaces
        ]
        # "shedding": per strip pi c_j f_j [m], the LESP's length scale (f_j from the strip's
        # chordwise division: distances of its mid-strip nodes from the leading edge)
        self._lesp_scales = []
        for surface, chord in zip(self.surfaces, self._strip_chords, strict=True):
            mid = 0.5 * (surface.nodes[:, 1:] + surface.nodes[:, :-1])  # (nc + 1, ns, 3)
            along = np.linalg.norm(mid - mid[:1], axis=-1).T / chord[:, None]
            self._lesp_scales.append(chord * shedding.first_panel_factor(along))
        self._state: VortexLatticeState | None = None
        self._placed: list[_Placed] = []
        self._matrix: FloatArray | None = None
        # the full influence matrix of the last step is assembled only when asked for
        # (added_mass_operator) where the mirror solve skipped it
        self._full_matrix_pending = False
        if mirror is not None:
            pairs = [(int(i), int(j)) for i, j in mirror]
            MirrorSymmetry([MirrorPair(i, j) for i, j in pairs], self.n_surfaces, mirror_axis)
            if abs(float(self.freestream[int(mirror_axis)])) > 0.0:
                raise ConfigError(
                    f"mirror: the free stream {self.freestream.tolist()} has a component "
                    f"normal to the mirror plane x[{mirror_axis}] = 0"
                )
            self._mirror_request: list[tuple[int, int]] | None = pairs
        else:
            self._mirror_request = None
        self.mirror_axis = int(mirror_axis)
        self.mirror_strict = bool(mirror_strict)
        if self._shedding and self._mirror_request is not None:
            # the leading-edge sheets are computed for every surface: no mirror solve
            if self.mirror_strict:
                raise ConfigError("mirror symmetry: not available with leading_edge = "
                                  "'shedding' (use aerodynamics.symmetry = 'auto' or 'none')")
            self._mirror_request = None
        #: The mirror symmetry in use (None: every surface computed), set by :meth:`start`
        #: and :meth:`restore` from the surfaces' placement; dropped by a non-strict model
        #: at the first step that is not symmetric.
        self.mirror: MirrorSymmetry | None = None
        # "shedding": each strip's leading-edge speed [m/s] (all surfaces) and which strips
        # shed, in the last step
        self._sheet_speeds: list[FloatArray] = []
        self._sheet_shedding: NDArray[np.bool_] = np.zeros(0, dtype=bool)
        # Tree of the older wake rows for the current step (None: direct sums), built in
        # _solve_circulation and reused by _flow_velocities (those rows do not change between).
        self._tree: SegmentTree | None = None

    # ------------------------------------------------------------------ interface
    @property
    def n_surfaces(self) -> int:
        """Number of lifting surfaces."""
        return len(self.surfaces)

    def start(self, time: float, kinematics: list[SurfaceKinematics]) -> list[SurfaceLoads]:
        """Place the surfaces at ``time`` [s] with no circulation and no wake.

        The surfaces start impulsively: the returned loads are zero, the first :meth:`step`
        creates the circulation (and the added-mass impulse that goes with it).

        Parameters
        ----------
        time : float
            Start time [s].
        kinematics : list of SurfaceKinematics
            Pose and velocity of each surface at ``time`` (inertial frame).

        Returns
        -------
        list of SurfaceLoads
            Zero loads, one per surface.
        """
        self._check_kinematics(kinematics)
        self._placed = [self._place(s, k) for s, k in zip(self.surfaces, kinematics, strict=True)]
        self._setup_mirror(float(time))
        wakes = [Wake.empty(p.ring_nodes[-1]) for p in self._placed]
        self._state = VortexLatticeState(
            time=float(time),
            circulation=[np.zeros((s.n_chord, s.n_span)) for s in self.surfaces],
            wakes=wakes,
            wake_velocity=[
                np.broadcast_to(self.freestream, w.nodes.shape).copy() for w in wakes
            ],
            kinematics=list(kinematics),
        )
        if self._shedding:
            self._start_sheets(self._state)
        return [self._zero_loads(s, p) for s, p in zip(self.surfaces, self._placed, strict=True)]

    def step(self, time: float, kinematics: list[SurfaceKinematics]) -> list[SurfaceLoads]:
        """Advance to ``time`` [s]; returns each surface's loads there (inertial frame).

        Parameters
        ----------
        time : float
            The new time [s], later than the last one.
        kinematics : list of SurfaceKinematics
            Pose and velocity of each surface at ``time`` (inertial frame).

        Returns
        -------
        list of SurfaceLoads
            The loads on each surface at ``time`` (inertial frame).
        """
        state = self._require_state()
        self._check_kinematics(kinematics)
        dt = float(time) - state.time
        if not dt > 0:
            raise ConfigError(f"time = {time!r}: must be later than the last step {state.time!r}")
        self._placed = [self._place(s, k) for s, k in zip(self.surfaces, kinematics, strict=True)]
        if self.mirror is not None:
            self._mirror_placement(float(time))
        self._advance_wakes(state, dt)
        if self._shedding:
            self._advance_sheets(state, dt)
        circulation = self._solve_circulation(state)
        rates = self._circulation_rates(state, float(time), circulation)
        state.history = [*state.history[-1:], (float(time), circulation)]
        state.circulation = circulation
        state.time = float(time)
        state.kinematics = list(kinematics)
        segment_velocity, wake_velocity = self._flow_velocities(state)
        if self._shedding:
            self._add_sheet_flow(state, segment_velocity, wake_velocity)
        state.previous_wake_velocity = state.wake_velocity
        state.previous_dt = dt
        state.wake_velocity = wake_velocity
        mirror = self.mirror
        if mirror is None:
            return [
                self._loads(i, circulation[i], rates[i], segment_velocity[i])
                for i in range(self.n_surfaces)
            ]
        loads: list[SurfaceLoads] = [None] * self.n_surfaces  # type: ignore[list-item]
        for pair in mirror.pairs:
            s = pair.source
            loads[s] = self._loads(s, circulation[s], rates[s], segment_velocity[s])
            loads[pair.image] = mirror.loads(pair, loads[s])
        return loads

    @staticmethod
    def _circulation_rates(
        state: VortexLatticeState, time: float, circulation: list[FloatArray]
    ) -> list[FloatArray]:
        """dGamma/dt [m^2/s^2] at ``time``: BDF2 on variable steps once two solutions exist."""
        if len(state.history) < 2:
            h = time - state.time
            return [(g - g0) / h for g, g0 in zip(circulation, state.circulation, strict=True)]
        (t2, g2), (t1, g1) = state.history
        a0, a1, a2 = bdf2_coefficients(time - t1, t1 - t2)
        return [
            a0 * g + a1 * b + a2 * c for g, b, c in zip(circulation, g1, g2, strict=True)
        ]

    # ------------------------------------------------------------------ public helpers
    def state(self) -> VortexLatticeState:
        """A copy of the solver's memory (circulation, wakes, their velocities, the
        circulation history) after the last step: later steps do not change it.

        Returns
        -------
        VortexLatticeState
            The copy.
        """
        return copy.deepcopy(self._require_state())

    def restore(self, state: VortexLatticeState) -> None:
        """Continue from a saved :class:`VortexLatticeState` (e.g. a checkpoint; a copy of it
        is kept, so ``state`` itself is not changed by later steps).

        Parameters
        ----------
        state : VortexLatticeState
            A state from :meth:`state` of a model with the same surfaces.
        """
        for s, c in zip(self.surfaces, state.circulation, strict=True):
            if np.shape(c) != (s.n_chord, s.n_span):
                raise ValueError(f"restore: the saved circulation has {np.shape(c)} panels, "
                                 f"the surface {(s.n_chord, s.n_span)}")
        self._check_kinematics(state.kinematics)
        state = copy.deepcopy(state)
        self._state = state
        self._tree = None
        self._matrix = None
        self._full_matrix_pending = False
        self._placed = [
            self._place(s, k) for s, k in zip(self.surfaces, state.kinematics, strict=True)
        ]
        self._setup_mirror(state.time)
        if self.mirror is not None:
            self._check_mirror_state(state)
        if self._shedding and state.leading_edge_wakes is None:
            self._start_sheets(state)  # a state saved without shedding: no sheets yet

    @property
    def time(self) -> float:
        """Time [s] of the last step."""
        return self._require_state().time

    @property
    def circulation(self) -> list[FloatArray]:
        """Ring circulations [m^2/s] of each surface, (nc, ns) each, at the last step."""
        return self._require_state().circulation

    @property
    def wakes(self) -> list[Wake]:
        """Each surface's wake (inertial frame) at the last step."""
        return self._require_state().wakes

    @property
    def leading_edge_wakes(self) -> list[Wake]:
        """Each surface's leading-edge sheet at the last step (``leading_edge = "shedding"``;
        empty list otherwise), inertial frame: node row 0 on the first ring row's leading
        segment, rows newest first (:mod:`papilio.aero.vlm.leading_edge_shedding`)."""
        sheets = self._require_state().leading_edge_wakes
        return [] if sheets is None else sheets

    def leading_edge_suction_parameters(self) -> list[FloatArray]:
        """Each strip's LESP at the last step (``leading_edge = "shedding"``).

        ``Gamma_le / (U pi c f)`` with the leading-edge segment's net
        circulation (first ring plus the sheet's attached segment) and the relative speed of
        the solve (:mod:`papilio.aero.vlm.leading_edge_shedding`).

        Returns
        -------
        list of numpy.ndarray
            One (n_span,) array per surface; empty list for the other models or before a step.
        """
        state = self._require_state()
        if not self._shedding or not self._sheet_speeds:
            return []
        assert state.leading_edge_wakes is not None
        return [
            shedding.strip_lesp(g[0] + w.strengths[0], u, scale)
            for g, w, u, scale in zip(state.circulation, state.leading_edge_wakes,
                                      self._sheet_speeds, self._lesp_scales, strict=True)
        ]

    def shedding_strips(self) -> list[NDArray[np.bool_]]:
        """Which strips of each surface shed a leading-edge vortex in the last step.

        Returns
        -------
        list of numpy.ndarray
            One (n_span,) bool array per surface; empty list for the other models.
        """
        if not self._shedding or self._sheet_shedding.size == 0:
            return []
        return list(np.split(self._sheet_shedding, np.cumsum(
            [s.n_span for s in self.surfaces])[:-1]))

    def placed_ring_nodes(self) -> list[FloatArray]:
        """Each surface's ring nodes [m] at the last step, inertial frame.

        Returns
        -------
        list of numpy.ndarray
            One ``(n_chord + 1, n_span + 1, 3)`` array [m] per surface.
        """
        return [p.ring_nodes for p in self._placed]

    def placed_panel_nodes(self) -> list[FloatArray]:
        """Each surface's panel corner nodes [m] at the last step, inertial frame.

        Returns
        -------
        list of numpy.ndarray
            One ``(n_chord + 1, n_span + 1, 3)`` array [m] per surface.
        """
        return [
            p.kinematics.to_inertial(s.nodes)
            for s, p in zip(self.surfaces, self._placed, strict=True)
        ]

    def added_mass_operator(self) -> AddedMassOperator:
        """The discrete model's response to surface accelerations at the last step.

        The circulation follows the collocation points' normal velocity through the influence
        matrix, so the unsteady term ``rho dGamma/dt A n`` holds a part proportional to their
        normal acceleration: the air's added mass as this lattice sees it. A caller coupling
        the model to free bodies (explicitly, loads before accelerations) needs it to treat
        that part implicitly; see :class:`AddedMassOperator`.

        Returns
        -------
        AddedMassOperator
            The operator of the last step.
        """
        state = self._require_state()
        if self._matrix is None and self._full_matrix_pending:
            # the mirror solve used the reduced system: the full matrix of the same step
            matrix = self._surface_matrix()
            self._add_newest_wake_columns(state, matrix)
            self._matrix = matrix
        if self._matrix is None:
            raise RuntimeError("added_mass_operator() needs one step() first")
        collocation = np.concatenate([p.collocation for p in self._placed])
        normals = np.concatenate([p.normals for p in self._placed])
        centroids = []
        weights = []
        for surface, placed in zip(self.surfaces, self._placed, strict=True):
            corners = placed.kinematics.to_inertial(surface.nodes)
            centroids.append(panel_centroids(corners).reshape(-1, 3))
            weights.append(self.density * surface.areas.reshape(-1))
        return AddedMassOperator(
            influence=self._matrix,
            collocation=collocation,
            normals=normals,
            force_points=np.concatenate(centroids),
            weights=np.concatenate(weights),
            offsets=self._offsets.copy(),
        )

    def induced_velocity(self, points: FloatArray, include_freestream: bool = True) -> FloatArray:
        """Air velocity [m/s] at arbitrary points (..., 3) [m], inertial frame.

        The velocity induced by every surface and wake (regularized kernel), plus the free
        stream unless ``include_freestream`` is False.

        Parameters
        ----------
        points : numpy.ndarray
            (..., 3) positions [m], inertial frame.
        include_freestream : bool
            Whether to add the free stream.

        Returns
        -------
        numpy.ndarray
            (..., 3) velocities [m/s], inertial frame.
        """
        state = self._require_state()
        pts = np.asarray(points, dtype=float)
        flat = np.ascontiguousarray(pts.reshape(-1, 3).T)
        out = np.zeros_like(flat)
        for i in range(self.n_surfaces):
            self._add_lattice_velocity(flat, i, state.circulation[i], out)
        for i in range(len(self.leading_edge_wakes)):
            self._add_sheet_velocity(flat, i, self.bound_core_radius**2, 0.0, out)
        vel = out.T.reshape(pts.shape)
        return vel + self.freestream if include_freestream else vel

    # ------------------------------------------------------------------ mirror symmetry
    def _setup_mirror(self, time: float) -> None:
        """Find the mirror pairs' node order from the current placement (start, restore)."""
        self.mirror = None
        if self._mirror_request is None:
            return
        try:
            pairs = detect_pairs(self._mirror_request, [p.ring_nodes for p in self._placed],
                                 self.mirror_axis)
        except ConfigError as err:
            self._mirror_failed(time, str(err))
            return
        self.mirror = MirrorSymmetry(pairs, self.n_surfaces, self.mirror_axis)
        self._mirror_placement(time)

    def _mirror_failed(self, time: float, why: str) -> None:
        """A step or state that is not mirror-symmetric: raise (strict) or drop the mirror."""
        if self.mirror_strict:
            raise ConfigError(f"mirror symmetry at t = {time:.6g} s: {why}")
        warnings.warn(f"mirror symmetry dropped at t = {time:.6g} s, every surface computed "
                      f"from now on: {why}", MirrorSymmetryWarning, stacklevel=3)
        self.mirror = None
        self._mirror_request = None

    def _mirror_placement(self, time: float) -> None:
        """Check that each image is placed and moving as its source's reflection, then place
        it exactly so (its geometry then mirrors the source's to the last bit)."""
        mirror = self.mirror
        assert mirror is not None
        for pair in mirror.pairs:
            src, img = self._placed[pair.source], self._placed[pair.image]
            mismatch = mirror.node_mismatch(pair, img.ring_nodes, src.ring_nodes)
            v_src = src.kinematics.point_velocity(src.ring_nodes)
            v_img = img.kinematics.point_velocity(img.ring_nodes)
            speed = max(float(np.max(np.abs(v_src))), float(np.max(np.abs(self.freestream))),
                        1e-300)
            v_mismatch = float(np.max(np.abs(v_img - mirror.nodes(pair, v_src)))) / speed
            if mismatch > MIRROR_TOLERANCE or v_mismatch > MIRROR_TOLERANCE:
                self._mirror_failed(time, (
                    f"surface {pair.image} is not the reflection of surface {pair.source} "
                    f"(nodes off by {mismatch:.2e}, point velocities by {v_mismatch:.2e} "
                    f"relative; tolerance {MIRROR_TOLERANCE:g})"
                ))
                return
            surface = self.surfaces[pair.source]
            grid = (surface.n_chord, surface.n_span, 3)
            self._placed[pair.image] = _Placed(
                ring_nodes=np.ascontiguousarray(mirror.nodes(pair, src.ring_nodes)),
                collocation=np.ascontiguousarray(
                    mirror.nodes(pair, src.collocation.reshape(grid)).reshape(-1, 3)),
                # node for node the reflected ring turns the other way: normal -M n
                normals=np.ascontiguousarray(
                    pair.sign * mirror.nodes(pair, src.normals.reshape(grid)).reshape(-1, 3)),
                kinematics=img.kinematics,
            )

    def _check_mirror_state(self, state: VortexLatticeState) -> None:
        """A restored state must be mirror-symmetric (to the tolerance) to be continued so."""
        mirror = self.mirror
        assert mirror is not None
        for pair in mirror.pairs:
            w_src, w_img = state.wakes[pair.source], state.wakes[pair.image]
            scale = max(float(np.max(np.abs(state.circulation[pair.source]))), 1e-300)
            bad = (
                w_src.nodes.shape != w_img.nodes.shape
                or mirror.node_mismatch(pair, w_img.nodes, w_src.nodes) > MIRROR_TOLERANCE
                or float(np.max(np.abs(
                    w_img.strengths - mirror.circulation(pair, w_src.strengths)), initial=0.0)
                ) > MIRROR_TOLERANCE * scale
                or float(np.max(np.abs(
                    state.circulation[pair.image]
                    - mirror.circulation(pair, state.circulation[pair.source])))
                ) > MIRROR_TOLERANCE * scale
            )
            if bad:
                self._mirror_failed(state.time, (
                    f"the restored wake or circulation of surface {pair.image} is not the "
                    f"reflection of surface {pair.source}'s"
                ))
                return

    # ------------------------------------------------------------------ internals
    def _require_state(self) -> VortexLatticeState:
        if self._state is None:
            raise RuntimeError("VortexLatticeModel.start() must be called before step()")
        return self._state

    def _check_kinematics(self, kinematics: Sequence[SurfaceKinematics]) -> None:
        if len(kinematics) != self.n_surfaces:
            raise ConfigError(
                f"kinematics: {len(kinematics)} given for {self.n_surfaces} surfaces"
            )

    def _surface_self_influence(self, surface: LiftingSurface) -> FloatArray:
        n = surface.n_panels
        out = np.empty((n, n))
        ring_normal_influence(
            surface.collocation.reshape(-1, 3),
            surface.normals.reshape(-1, 3),
            surface.ring_nodes,
            np.full(surface.n_chord + 1, self.bound_core_radius**2),
            out,
        )
        return out

    @staticmethod
    def _place(surface: LiftingSurface, kin: SurfaceKinematics) -> _Placed:
        rot = np.asarray(kin.rotation, dtype=float)
        return _Placed(
            ring_nodes=np.ascontiguousarray(kin.to_inertial(surface.ring_nodes)),
            collocation=np.ascontiguousarray(kin.to_inertial(surface.collocation).reshape(-1, 3)),
            normals=np.ascontiguousarray((surface.normals @ rot.T).reshape(-1, 3)),
            kinematics=kin,
        )

    def _advance_wakes(self, state: VortexLatticeState, dt: float) -> None:
        """Convect (free / rigid) or renew (none) each wake, then shed a new row.

        With mirror symmetry only the sources' wakes; each image's is their reflection.
        """
        mirror = self.mirror
        images = () if mirror is None else tuple(p.image for p in mirror.pairs)
        for i, placed in enumerate(self._placed):
            if i in images:
                continue
            te = placed.ring_nodes[-1]
            if self.wake_model == "none":
                state.wakes[i] = self._steady_trailing_wake(te, placed.kinematics)
                continue
            wake = state.wakes[i]
            wake.advance(self._wake_displacement(state, i, dt), dt)
            # the row that left the trailing edge last step: a quarter step behind it
            wake.nodes[0] = te + self.shed_fraction * (wake.nodes[0] - te)
            wake.shed_row(te)
            wake.truncate(self.max_wake_age)
        if mirror is not None:
            for pair in mirror.pairs:
                state.wakes[pair.image] = mirror.wake(pair, state.wakes[pair.source])

    @staticmethod
    def _wake_displacement(state: VortexLatticeState, i: int, dt: float) -> FloatArray:
        """Displacement [m] of wake i's nodes over dt: variable-step AB2, Euler where new.

        Row r of the current velocities is row r - 1 of the previous ones (one row was shed in
        between; rows dropped by the age limit are the far ones).
        """
        previous = None if state.previous_wake_velocity is None else state.previous_wake_velocity[i]
        return _ab2_displacement(state.wake_velocity[i], previous, dt, state.previous_dt)

    def _steady_trailing_wake(self, te: FloatArray, kin: SurfaceKinematics) -> Wake:
        """One ring row from the trailing edge far downstream (lumped vortex).

        The trailing pairs follow the free stream, or the surface's chordwise axis when there
        is none (hover). Laying them along each trailing-edge node's relative wind instead
        swings them, 100 chords long, through the other wing of a flapping pair every stroke.
        """
        speed = float(np.linalg.norm(self.freestream))
        if speed > 1e-12:
            direction = self.freestream / speed
        else:
            direction = kin.rotation[:, 0]  # surface x axis: leading to trailing edge
        far = te + self.far_wake_length * direction[None, :]
        return Wake(
            nodes=np.stack([te, far]),
            strengths=np.zeros((1, te.shape[0] - 1)),
            ages=np.zeros(2),
        )

    def _solve_circulation(self, state: VortexLatticeState) -> list[FloatArray]:
        if self.mirror is not None:
            return self._solve_circulation_mirror(state)
        self._full_matrix_pending = False
        n_total = int(self._offsets[-1])
        matrix = self._surface_matrix()
        rhs = np.empty(n_total)
        for r, placed_r in enumerate(self._placed):
            rows = slice(self._offsets[r], self._offsets[r + 1])
            kin = placed_r.kinematics
            onset = self.freestream - kin.point_velocity(placed_r.collocation)
            rhs[rows] = -np.einsum("ij,ij->i", onset, placed_r.normals)
        # Newest wake rings (strength = trailing-edge ring's, unknown): add to the TE columns.
        # Older wake rings: known, to the right-hand side.
        all_colloc = np.concatenate([p.collocation for p in self._placed])
        all_normals = np.concatenate([p.normals for p in self._placed])
        old_wake_velocity = np.zeros((3, n_total))
        colloc_soa = np.ascontiguousarray(all_colloc.T)
        self._tree = self._older_wake_tree(state, colloc_soa)
        if self._tree is not None:
            tree_velocities(self._tree, colloc_soa, old_wake_velocity, self._tree_parameters)
        self._add_newest_wake_columns(state, matrix)
        for wake in state.wakes:
            if wake.n_rows > 1 and self._tree is None:
                older = wake.strengths[1:]
                span, chord = net_segment_strengths(older)
                lattice_velocities(
                    colloc_soa,
                    np.ascontiguousarray(wake.nodes[1:].transpose(2, 0, 1)),
                    span, chord, self._wake_row_cores(wake)[1:], old_wake_velocity,
                )
        rhs -= np.einsum("ji,ij->i", old_wake_velocity, all_normals)
        if self._shedding:
            # the added-mass operator keeps the attached lattice's influence: the LESP rows'
            # reduced matrix made the free flight's added mass indefinite (the thorax ran off
            # 0.78 m within two steps of the release)
            gamma, _ = self._solve_with_sheets(state, matrix, rhs, colloc_soa, all_normals)
        else:
            with _one_blas_thread():
                gamma = np.linalg.solve(matrix, rhs)
        self._matrix = matrix
        circulation = []
        for s, surface in enumerate(self.surfaces):
            g = gamma[self._offsets[s] : self._offsets[s + 1]].reshape(
                surface.n_chord, surface.n_span
            )
            circulation.append(g)
            state.wakes[s].set_newest_strength(g[-1])
        return circulation

    def _surface_matrix(self) -> FloatArray:
        """The surfaces' ring-ring block of the influence matrix (P, P) [1/m]."""
        n_total = int(self._offsets[-1])
        matrix = np.empty((n_total, n_total))
        cross_sq = self.interaction_core_radius**2
        for r, placed_r in enumerate(self._placed):
            rows = slice(self._offsets[r], self._offsets[r + 1])
            for s, placed_s in enumerate(self._placed):
                cols = slice(self._offsets[s], self._offsets[s + 1])
                if r == s:
                    matrix[rows, cols] = self._self_influence[r]
                else:
                    ring_normal_influence(
                        placed_r.collocation, placed_r.normals, placed_s.ring_nodes,
                        np.full(placed_s.ring_nodes.shape[0], cross_sq), matrix[rows, cols],
                    )
        return matrix

    def _add_newest_wake_columns(self, state: VortexLatticeState, matrix: FloatArray) -> None:
        """Add every surface's newest wake rings to its trailing-edge columns of ``matrix``."""
        n_total = int(self._offsets[-1])
        core_sq = self.bound_core_radius**2
        cross_sq = self.interaction_core_radius**2
        all_colloc = np.concatenate([p.collocation for p in self._placed])
        all_normals = np.concatenate([p.normals for p in self._placed])
        for s, surface in enumerate(self.surfaces):
            wake = state.wakes[s]
            if wake.n_rows == 0:
                continue
            newest = np.empty((n_total, surface.n_span))
            wake_cores = self._wake_row_cores(wake)
            # the newest wake ring's leading segment lies on the bound trailing-edge segment:
            # it takes the bound core so that the two cancel exactly (equal strengths)
            # (its own surface sees it with the bound core; others with the interaction core)
            newest_nodes = np.ascontiguousarray(wake.nodes[:2])
            ring_normal_influence(
                all_colloc, all_normals, newest_nodes,
                np.array([cross_sq, max(cross_sq, wake_cores[1])]), newest,
            )
            own = slice(self._offsets[s], self._offsets[s + 1])
            ring_normal_influence(
                self._placed[s].collocation, self._placed[s].normals, newest_nodes,
                np.array([core_sq, wake_cores[1]]), newest[own],
            )
            te_cols = self._offsets[s] + (surface.n_chord - 1) * surface.n_span + np.arange(
                surface.n_span
            )
            matrix[:, te_cols] += newest

    def _solve_circulation_mirror(self, state: VortexLatticeState) -> list[FloatArray]:
        """The circulation of a mirror-symmetric step from the sources' rows alone.

        With every image ring carrying its source ring's symmetric circulation, the normal
        velocity that an image lattice induces at a source collocation point ``p`` (normal
        ``n``) is ``(M n) . v_source(M p)``: the reduced system is the sources' own block
        plus the sources' influence at the reflected collocation points (interaction core,
        as a surface sees another's), and likewise for the newest wake rows and the older
        wake's known velocities.
        """
        mirror = self.mirror
        assert mirror is not None
        self._matrix = None
        self._full_matrix_pending = True
        sources = mirror.sources
        sizes = [self.surfaces[s].n_panels for s in sources]
        offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        n_half = int(offsets[-1])
        core_sq = self.bound_core_radius**2
        cross_sq = self.interaction_core_radius**2
        colloc = np.concatenate([self._placed[s].collocation for s in sources])
        normals = np.concatenate([self._placed[s].normals for s in sources])
        # the sources' collocation points, then their reflections
        both_colloc = np.concatenate([colloc, mirror.reflect(colloc)])
        both_normals = np.concatenate([normals, mirror.reflect(normals)])
        matrix = np.empty((n_half, n_half))
        rhs = np.empty(n_half)
        image_block = np.empty((n_half, n_half))
        for b, s in enumerate(sources):
            placed_s = self._placed[s]
            cols = slice(offsets[b], offsets[b + 1])
            for a, r in enumerate(sources):
                rows = slice(offsets[a], offsets[a + 1])
                if r == s:
                    matrix[rows, cols] = self._self_influence[r]
                else:
                    placed_r = self._placed[r]
                    ring_normal_influence(
                        placed_r.collocation, placed_r.normals, placed_s.ring_nodes,
                        np.full(placed_s.ring_nodes.shape[0], cross_sq), matrix[rows, cols],
                    )
            ring_normal_influence(
                both_colloc[n_half:], both_normals[n_half:], placed_s.ring_nodes,
                np.full(placed_s.ring_nodes.shape[0], cross_sq), image_block[:, cols],
            )
        matrix += image_block
        for a, r in enumerate(sources):
            placed_r = self._placed[r]
            onset = self.freestream - placed_r.kinematics.point_velocity(placed_r.collocation)
            rhs[offsets[a] : offsets[a + 1]] = -np.einsum("ij,ij->i", onset, placed_r.normals)
        targets = np.ascontiguousarray(both_colloc.T)
        old_wake_velocity = np.zeros((3, 2 * n_half))
        self._tree = self._older_wake_tree(state, targets, sources)
        if self._tree is not None:
            tree_velocities(self._tree, targets, old_wake_velocity, self._tree_parameters)
        for b, s in enumerate(sources):
            surface = self.surfaces[s]
            wake = state.wakes[s]
            if wake.n_rows == 0:
                continue
            wake_cores = self._wake_row_cores(wake)
            newest = np.empty((2 * n_half, surface.n_span))
            newest_nodes = np.ascontiguousarray(wake.nodes[:2])
            ring_normal_influence(
                both_colloc, both_normals, newest_nodes,
                np.array([cross_sq, max(cross_sq, wake_cores[1])]), newest,
            )
            own = slice(offsets[b], offsets[b + 1])
            ring_normal_influence(
                self._placed[s].collocation, self._placed[s].normals, newest_nodes,
                np.array([core_sq, wake_cores[1]]), newest[own],
            )
            te_cols = offsets[b] + (surface.n_chord - 1) * surface.n_span + np.arange(
                surface.n_span
            )
            matrix[:, te_cols] += newest[:n_half] + newest[n_half:]
            if wake.n_rows > 1 and self._tree is None:
                span, chord = net_segment_strengths(wake.strengths[1:])
                lattice_velocities(
                    targets, np.ascontiguousarray(wake.nodes[1:].transpose(2, 0, 1)),
                    span, chord, wake_cores[1:], old_wake_velocity,
                )
        induced = old_wake_velocity[:, :n_half] + mirror.reflect_soa(
            old_wake_velocity[:, n_half:])
        rhs -= np.einsum("ji,ij->i", induced, normals)
        with _one_blas_thread():
            gamma = np.linalg.solve(matrix, rhs)
        circulation: list[FloatArray] = [None] * self.n_surfaces  # type: ignore[list-item]
        for b, pair in enumerate(mirror.pairs):
            surface = self.surfaces[pair.source]
            g = gamma[offsets[b] : offsets[b + 1]].reshape(surface.n_chord, surface.n_span)
            circulation[pair.source] = g
            circulation[pair.image] = np.ascontiguousarray(mirror.circulation(pair, g))
        for s, g in enumerate(circulation):
            state.wakes[s].set_newest_strength(g[-1])
        return circulation

    def _combined_lattice(
        self, s: int, circulation: FloatArray, wake_rings: int | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Surface s and its wake as one lattice: nodes (3, R+1, C+1), net strengths, cores.

        ``wake_rings``: keep only the newest that many wake ring rows (the others are summed
        by the tree; the net strengths of the two parts add up to the whole lattice's).
        """
        wake = self._require_state().wakes[s]
        n_rings = wake.n_rows if wake_rings is None else min(wake_rings, wake.n_rows)
        nodes = np.concatenate([self._placed[s].ring_nodes, wake.nodes[1 : n_rings + 1]], axis=0)
        strengths = np.concatenate([circulation, wake.strengths[:n_rings]], axis=0)
        span, chord = net_segment_strengths(strengths)
        n_bound_rows = circulation.shape[0] + 1
        cores = np.empty(nodes.shape[0])
        cores[:n_bound_rows] = self.bound_core_radius**2
        cores[n_bound_rows:] = self._wake_row_cores(wake)[1 : n_rings + 1]
        return np.ascontiguousarray(nodes.transpose(2, 0, 1)), span, chord, cores

    def _older_wake_tree(self, state: VortexLatticeState, probe: FloatArray,
                         which: Sequence[int] | None = None) -> SegmentTree | None:
        """The tree of the wakes' ring rows but the newest, or None for direct sums.

        ``probe`` (3, M): targets on which ``wake_solver = "auto"`` predicts the tree's cost
        (the collocation points, plus the wake nodes for a free wake); ``which``: the wakes
        (default all; with mirror symmetry the sources', ``probe`` then holds the reflected
        targets as well).
        """
        wakes = state.wakes if which is None else [state.wakes[i] for i in which]
        if self.wake_solver == "direct" or self.wake_model == "none":
            return None
        if self.wake_solver == "auto" and sum(
            w.nodes.shape[0] * w.nodes.shape[1] * 2 for w in wakes
        ) < TREE_MIN_SEGMENTS:
            # an upper bound on the older rows' segments (2 per node) is below the break-even:
            # the same decision as below, without assembling the segments every step
            return None
        parts = []
        for wake in wakes:
            if wake.n_rows > 1:
                span, chord = net_segment_strengths(wake.strengths[1:])
                parts.append(lattice_segments(
                    wake.nodes[1:], span, chord, self._wake_row_cores(wake)[1:]
                ))
        if not parts:
            return None
        starts, ends, strengths, core_sq = (
            np.concatenate(arrays, axis=-1) for arrays in zip(*parts, strict=True)
        )
        keep = strengths != 0.0
        n = int(np.count_nonzero(keep))
        # every target class sees these rows through its own floor (interaction core, wake
        # core); the tree holds one core per segment, so it is used only where no floor bites
        floor = max(self.interaction_core_radius**2, self.wake_core_radius**2)
        if n == 0 or float(core_sq.min()) < floor * (1.0 - 1e-12):
            return None
        if self.wake_solver == "auto" and n < TREE_MIN_SEGMENTS:
            return None
        tree = build_tree(starts[:, keep], ends[:, keep], strengths[keep], core_sq[keep],
                          self._tree_parameters.leaf_size)
        if self.wake_solver == "auto":
            targets = probe
            if self.wake_model == "free":
                nodes = [np.ascontiguousarray(w.nodes.reshape(-1, 3).T) for w in wakes]
                if which is not None and self.mirror is not None:
                    nodes += [self.mirror.reflect_soa(n) for n in nodes]
                targets = np.concatenate([probe, *nodes], axis=1)
            if estimated_speedup(tree, targets, self._tree_parameters) < (
                1.0 / TREE_MAX_COST_FRACTION
            ):
                return None
        return tree

    def _wake_row_cores(self, wake: Wake) -> FloatArray:
        """Squared core radius [m^2] of each wake node row.

        It grows with the row's age; beyond the newest :attr:`sharp_wake_rows` rows it is at
        least :attr:`aged_wake_core_radius`.
        """
        cores = self.wake_core_radius**2 + self.core_growth * wake.ages
        if self._sharp_wake_age is not None:
            aged = wake.ages > self._sharp_wake_age
        else:  # hover: no convective time scale, count shed rows
            aged = np.arange(cores.shape[0]) > self.sharp_wake_rows
        cores[aged] = np.maximum(cores[aged], self.aged_wake_core_radius**2)
        return cores

    def _add_lattice_velocity(
        self, targets: FloatArray, s: int, circulation: FloatArray, out: FloatArray
    ) -> None:
        """Add the velocity induced by surface s and its wake at ``targets`` (3, M) to out."""
        nodes, span, chord, cores = self._combined_lattice(s, circulation)
        lattice_velocities(targets, nodes, span, chord, cores, out)

    def _flow_velocities(
        self, state: VortexLatticeState
    ) -> tuple[list[tuple[FloatArray, FloatArray]], list[FloatArray]]:
        """Induced velocity at every bound segment midpoint and, for a free wake, wake node."""
        if self.mirror is not None:
            return self._flow_velocities_mirror(state)
        surface_targets: list[FloatArray] = []
        for placed in self._placed:
            span_mid, _, chord_mid, _ = segment_midpoints_and_vectors(placed.ring_nodes)
            surface_targets.append(np.ascontiguousarray(
                np.concatenate([span_mid.reshape(-1, 3), chord_mid.reshape(-1, 3)]).T
            ))
        surface_induced = [np.zeros_like(t) for t in surface_targets]
        wake_targets = wake_induced = None
        if self.wake_model == "free":
            wake_targets = np.ascontiguousarray(
                np.concatenate([w.nodes.reshape(-1, 3) for w in state.wakes]).T
            )
            wake_induced = np.zeros_like(wake_targets)
        cross_sq = self.interaction_core_radius**2
        tree = self._tree
        mixed = self.wake_precision == "mixed"
        for s in range(self.n_surfaces):
            nodes, span, chord, cores = self._combined_lattice(
                s, state.circulation[s], None if tree is None else 1
            )
            # one pass over every target block (kernels.add_lattice_velocities): a surface
            # sees another's lattice through the interaction core, wake nodes see every
            # segment, bound ones included, through the wake core
            blocks = [(targets, surface_induced[r], 0.0 if r == s else cross_sq, False)
                      for r, targets in enumerate(surface_targets)]
            if wake_targets is not None and wake_induced is not None:
                blocks.append((wake_targets, wake_induced,
                               max(self.wake_core_radius**2, cross_sq), mixed))
            add_lattice_velocities(blocks, nodes, span, chord, cores)
        if tree is not None:
            # the older wake rows, once for every target (their cores exceed every floor)
            _add_tree_velocities(
                tree, surface_targets + ([] if wake_targets is None else [wake_targets]),
                [*surface_induced, *([] if wake_induced is None else [wake_induced])],
                self._tree_parameters,
            )
        induced = np.concatenate(surface_induced, axis=1)
        if wake_induced is not None:
            induced = np.concatenate([induced, wake_induced], axis=1)
        induced = induced.T
        segment_velocity = []
        start = 0
        for placed in self._placed:
            nc1, ns1 = placed.ring_nodes.shape[:2]
            n_span_seg, n_chord_seg = nc1 * (ns1 - 1), (nc1 - 1) * ns1
            v_span = induced[start : start + n_span_seg].reshape(nc1, ns1 - 1, 3)
            start += n_span_seg
            v_chord = induced[start : start + n_chord_seg].reshape(nc1 - 1, ns1, 3)
            start += n_chord_seg
            segment_velocity.append((v_span, v_chord))
        wake_velocity = []
        for wake in state.wakes:
            if self.wake_model == "free":
                n = wake.nodes.shape[0] * wake.nodes.shape[1]
                v = induced[start : start + n].reshape(wake.nodes.shape) + self.freestream
                start += n
            else:
                v = np.broadcast_to(self.freestream, wake.nodes.shape).copy()
            wake_velocity.append(v)
        return segment_velocity, wake_velocity

    def _flow_velocities_mirror(
        self, state: VortexLatticeState
    ) -> tuple[list[tuple[FloatArray, FloatArray]], list[FloatArray]]:
        """:meth:`_flow_velocities` of a mirror-symmetric step: the sources' targets only.

        A source target ``p`` sees each source lattice directly and that lattice's image as
        ``M v_source(M p)``; the image seen from ``p`` is another surface's lattice (the
        interaction core for bound targets, the wake core for wake nodes). The images'
        segment velocities are not computed (their loads are reflected, see :meth:`step`);
        their wake velocities are the reflections of their sources'.
        """
        mirror = self.mirror
        assert mirror is not None
        sources = mirror.sources
        surface_targets: list[FloatArray] = []
        for s in sources:
            span_mid, _, chord_mid, _ = segment_midpoints_and_vectors(self._placed[s].ring_nodes)
            surface_targets.append(np.ascontiguousarray(
                np.concatenate([span_mid.reshape(-1, 3), chord_mid.reshape(-1, 3)]).T
            ))
        surface_induced = [np.zeros_like(t) for t in surface_targets]
        mirrored_targets = mirror.reflect_soa(np.concatenate(surface_targets, axis=1))
        mirrored_induced = np.zeros_like(mirrored_targets)
        free = self.wake_model == "free"
        n_wake = 0
        if free:
            wake_targets = np.concatenate(
                [state.wakes[s].nodes.reshape(-1, 3) for s in sources]).T
            n_wake = wake_targets.shape[1]
            # the sources' wake nodes, then their reflections
            wake_targets = np.ascontiguousarray(
                np.concatenate([wake_targets, mirror.reflect_soa(wake_targets)], axis=1))
            wake_induced = np.zeros_like(wake_targets)
        cross_sq = self.interaction_core_radius**2
        tree = self._tree
        mixed = self.wake_precision == "mixed"
        for s in sources:
            nodes, span, chord, cores = self._combined_lattice(
                s, state.circulation[s], None if tree is None else 1
            )
            # every target block in one pass (kernels.add_lattice_velocities)
            blocks = [(surface_targets[k], surface_induced[k], 0.0 if r == s else cross_sq,
                       False) for k, r in enumerate(sources)]
            blocks.append((mirrored_targets, mirrored_induced, cross_sq, False))
            if free:
                blocks.append((wake_targets, wake_induced,
                               max(self.wake_core_radius**2, cross_sq), mixed))
            add_lattice_velocities(blocks, nodes, span, chord, cores)
        if tree is not None:
            _add_tree_velocities(
                tree, [*surface_targets, mirrored_targets, *([wake_targets] if free else [])],
                [*surface_induced, mirrored_induced, *([wake_induced] if free else [])],
                self._tree_parameters,
            )
        mirror.reflect_soa_inplace(mirrored_induced)
        segment_velocity: list[tuple[FloatArray, FloatArray]] = [None] * self.n_surfaces  # type: ignore[list-item]
        start = 0
        for k, s in enumerate(sources):
            n = surface_induced[k].shape[1]
            induced = (surface_induced[k] + mirrored_induced[:, start : start + n]).T
            start += n
            nc1, ns1 = self._placed[s].ring_nodes.shape[:2]
            n_span_seg = nc1 * (ns1 - 1)
            segment_velocity[s] = (induced[:n_span_seg].reshape(nc1, ns1 - 1, 3),
                                   induced[n_span_seg:].reshape(nc1 - 1, ns1, 3))
        wake_velocity: list[FloatArray] = [None] * self.n_surfaces  # type: ignore[list-item]
        if free:
            total = (wake_induced[:, :n_wake]
                     + mirror.reflect_soa_inplace(wake_induced[:, n_wake:])).T
        start = 0
        for pair in mirror.pairs:
            wake = state.wakes[pair.source]
            if free:
                n = wake.nodes.shape[0] * wake.nodes.shape[1]
                v = total[start : start + n].reshape(wake.nodes.shape) + self.freestream
                start += n
            else:
                v = np.broadcast_to(self.freestream, wake.nodes.shape).copy()
            wake_velocity[pair.source] = v
            wake_velocity[pair.image] = mirror.nodes(pair, v)
        return segment_velocity, wake_velocity

    def _loads(
        self,
        s: int,
        circulation: FloatArray,
        rate: FloatArray,
        induced: tuple[FloatArray, FloatArray],
    ) -> SurfaceLoads:
        surface = self.surfaces[s]
        placed = self._placed[s]
        kin = placed.kinematics
        nc, ns = surface.n_chord, surface.n_span
        wake = self._require_state().wakes[s]
        # Net strengths of the bound segments, the trailing-edge row including the wake's
        # first ring (zero under the implicit Kutta condition).
        strengths = np.concatenate([circulation, wake.strengths[:1]], axis=0)
        span_net, chord_net = net_segment_strengths(strengths)
        span_net, chord_net = span_net[: nc + 1], chord_net[:nc]
        if self._shedding:
            # the leading-edge sheet's attached segment lies on the leading-edge segment
            sheet = self._require_state().leading_edge_wakes[s]  # type: ignore[index]
            if sheet.n_rows:
                span_net[0] = span_net[0] + sheet.strengths[0]
        span_mid, span_vec, chord_mid, chord_vec = segment_midpoints_and_vectors(placed.ring_nodes)
        v_span = self.freestream + induced[0] - kin.point_velocity(span_mid)
        v_chord = self.freestream + induced[1] - kin.point_velocity(chord_mid)
        f_span = self.density * span_net[..., None] * cross3(v_span, span_vec)
        f_chord = self.density * chord_net[..., None] * cross3(v_chord, chord_vec)
        normals = placed.normals.reshape(nc, ns, 3)
        if self.leading_edge.name != "attached":
            seg = leading_edge.apply(
                self.leading_edge,
                leading_edge.SegmentForces(f_span, f_chord, span_mid, chord_mid),
                normals, self.density, self._strip_chords[s],
                np.linalg.norm(span_vec[0], axis=-1), np.linalg.norm(v_span[0], axis=-1),
            )
            f_span, f_chord = seg.span, seg.chord
        areas = surface.areas
        f_unsteady = self.density * (rate * areas)[..., None] * normals
        # Per-panel forces: a panel owns its leading (quarter-chord) bound segment, half of
        # each chordwise segment beside it, and its unsteady term; the last panel row also
        # owns the trailing-edge segment.
        panel = f_unsteady + f_span[:nc]
        panel[-1] += f_span[nc]
        panel += 0.5 * (f_chord[:, :-1] + f_chord[:, 1:])
        panel[:, 0] += 0.5 * f_chord[:, 0]
        panel[:, -1] += 0.5 * f_chord[:, -1]
        origin = np.asarray(kin.position, dtype=float)
        corners = kin.to_inertial(surface.nodes)
        centroids = panel_centroids(corners)
        # Exact total moment: each segment force at its midpoint, the unsteady term at the
        # panel centroid.
        moment = (
            cross3(span_mid - origin, f_span).sum(axis=(0, 1))
            + cross3(chord_mid - origin, f_chord).sum(axis=(0, 1))
            + cross3(centroids - origin, f_unsteady).sum(axis=(0, 1))
        )
        pressure_jump = np.einsum("ijk,ijk->ij", panel, normals) / areas
        return SurfaceLoads(
            force=panel.sum(axis=(0, 1)),
            moment=moment,
            panel_forces=panel,
            panel_points=span_mid[:nc],
            pressure_jump=pressure_jump,
        )

    def _zero_loads(self, surface: LiftingSurface, placed: _Placed) -> SurfaceLoads:
        shape = (surface.n_chord, surface.n_span)
        return SurfaceLoads(
            force=np.zeros(3),
            moment=np.zeros(3),
            panel_forces=np.zeros((*shape, 3)),
            panel_points=placed.kinematics.to_inertial(surface.collocation),
            pressure_jump=np.zeros(shape),
        )

    # ------------------------------------------------------------------ leading-edge sheets
    def _start_sheets(self, state: VortexLatticeState) -> None:
        """``"shedding"``: an empty leading-edge sheet on every surface."""
        state.leading_edge_wakes = [Wake.empty(p.ring_nodes[0]) for p in self._placed]
        state.leading_edge_wake_velocity = [
            np.broadcast_to(self.freestream, w.nodes.shape).copy()
            for w in state.leading_edge_wakes
        ]
        state.previous_leading_edge_wake_velocity = None

    def _advance_sheets(self, state: VortexLatticeState, dt: float) -> None:
        """Convect each leading-edge sheet (same integrator as the wakes) and shed a row."""
        sheets = state.leading_edge_wakes
        current = state.leading_edge_wake_velocity
        assert sheets is not None and current is not None
        previous = state.previous_leading_edge_wake_velocity
        for i, placed in enumerate(self._placed):
            displacement = _ab2_displacement(
                current[i], None if previous is None else previous[i], dt, state.previous_dt)
            shedding.shed_sheet_row(sheets[i], placed.ring_nodes[0], displacement, dt,
                                    self.max_wake_age)

    def _sheet_lattice(self, s: int, row0_core_sq: float, floor_sq: float, first_row: int = 0,
                       birth_core_sq: float | None = None
                       ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Sheet s (its ring rows from ``first_row``) as a lattice: nodes (3, R+1, C+1), net
        strengths, squared cores (the attached row 0 with ``row0_core_sq``, the newborn row 1
        with ``birth_core_sq`` where given, all >= floor)."""
        sheet = self.leading_edge_wakes[s]
        span, chord = net_segment_strengths(sheet.strengths[first_row:])
        cores = self._sheet_row_cores(sheet)
        if birth_core_sq is not None and cores.shape[0] > 1:
            # the newborn vortex on the edge, seen by a wing as its bound counterpart is
            # (papilio.aero.vlm.leading_edge_shedding, "Where a new vortex is born")
            cores[1] = birth_core_sq
        cores = cores[first_row:]
        if first_row == 0:
            cores[0] = row0_core_sq
        cores = np.maximum(cores, floor_sq)
        nodes = np.ascontiguousarray(sheet.nodes[first_row:].transpose(2, 0, 1))
        return nodes, span, chord, cores

    def _sheet_row_cores(self, sheet: Wake) -> FloatArray:
        """Squared core radius [m^2] of a leading-edge sheet's node rows: the wake's, and at
        least :attr:`leading_edge_core_radius` on every free row."""
        cores = self._wake_row_cores(sheet)
        cores[1:] = np.maximum(cores[1:], self.leading_edge_core_radius**2)
        return cores

    def _add_sheet_velocity(self, targets: FloatArray, s: int, row0_core_sq: float,
                            floor_sq: float, out: FloatArray, on_wing: bool = False) -> None:
        """Add the velocity that sheet s induces at ``targets`` (3, M) to ``out``
        (``on_wing``: targets on a wing, which see the newborn row with the row-0 core)."""
        sheet = self.leading_edge_wakes[s]
        if sheet.n_rows == 0 or not np.any(sheet.strengths):
            return
        nodes, span, chord, cores = self._sheet_lattice(
            s, row0_core_sq, floor_sq, birth_core_sq=row0_core_sq if on_wing else None)
        lattice_velocities(targets, nodes, span, chord, cores, out)

    def _solve_with_sheets(self, state: VortexLatticeState, matrix: FloatArray, rhs: FloatArray,
                           colloc_soa: FloatArray, all_normals: FloatArray
                           ) -> tuple[FloatArray, FloatArray]:
        """The circulations under the LESP limit; returns them and the effective matrix.

        ``rhs`` holds every known strength but the sheets'; the sheets' older rows are added
        here, their newest rows are held or constrained
        (:func:`papilio.aero.vlm.leading_edge_shedding.constrained_solve`).
        """
        sheets = state.leading_edge_wakes
        assert sheets is not None
        n_total = int(self._offsets[-1])
        all_colloc = np.ascontiguousarray(colloc_soa.T)
        core_sq = self.bound_core_radius**2
        cross_sq = self.interaction_core_radius**2
        older = np.zeros((3, n_total))
        for s, sheet in enumerate(sheets):
            if sheet.n_rows > 1 and np.any(sheet.strengths[1:]):
                for r in range(self.n_surfaces):
                    # wing r sees the newborn row as it sees the attached row 0
                    nodes, span, chord, cores = self._sheet_lattice(
                        s, 0.0, 0.0, first_row=1, birth_core_sq=core_sq if r == s else cross_sq)
                    own = slice(self._offsets[r], self._offsets[r + 1])
                    part = np.zeros((3, own.stop - own.start))
                    lattice_velocities(np.ascontiguousarray(colloc_soa[:, own]), nodes, span,
                                       chord, cores, part)
                    older[:, own] += part
        rhs = rhs - np.einsum("ji,ij->i", older, all_normals)

        def newest_influence() -> FloatArray:
            blocks = []
            for s, sheet in enumerate(sheets):
                # the newest ring: rows 0 and 1 on the edge, both with the attached row's core
                # (it adds nothing to the normal velocities: the newborn and its bound
                # counterpart coincide; kept general for a sheet whose rows differ)
                nodes = np.ascontiguousarray(sheet.nodes[:2])
                block = np.empty((n_total, sheet.strengths.shape[1]))
                ring_normal_influence(all_colloc, all_normals, nodes,
                                      np.array([cross_sq, cross_sq]), block)
                own = slice(self._offsets[s], self._offsets[s + 1])
                ring_normal_influence(self._placed[s].collocation, self._placed[s].normals,
                                      nodes, np.array([core_sq, core_sq]), block[own])
                blocks.append(block)
            return np.concatenate(blocks, axis=1)

        le_columns = np.concatenate([
            self._offsets[s] + np.arange(surface.n_span)
            for s, surface in enumerate(self.surfaces)
        ]).astype(np.int64)
        speeds = []
        for placed in self._placed:
            nodes = placed.ring_nodes[0]
            mid = 0.5 * (nodes[1:] + nodes[:-1])
            relative = self.freestream - placed.kinematics.point_velocity(mid)
            speeds.append(np.linalg.norm(relative, axis=-1))

        def solve(a: FloatArray, b: FloatArray) -> FloatArray:
            with _one_blas_thread():
                return np.linalg.solve(a, b)

        gamma, newest, shed, effective = shedding.constrained_solve(
            solve, matrix, rhs, le_columns, np.concatenate([w.strengths[0] for w in sheets]),
            newest_influence, np.concatenate(speeds), np.concatenate(self._lesp_scales),
            self.leading_edge.lesp_critical,
        )
        start = 0
        for sheet in sheets:
            n = sheet.strengths.shape[1]
            sheet.strengths[0] = newest[start : start + n]
            start += n
        self._sheet_speeds = speeds
        self._sheet_shedding = shed
        return gamma, effective

    def _add_sheet_flow(self, state: VortexLatticeState,
                        segment_velocity: list[tuple[FloatArray, FloatArray]],
                        wake_velocity: list[FloatArray]) -> None:
        """Add the sheets' induction to the bound segments' and wake nodes' velocities (in
        place) and store the sheet nodes' velocities (free: every lattice's induction plus the
        free stream; rigid: the free stream)."""
        sheets = state.leading_edge_wakes
        assert sheets is not None
        core_sq = self.bound_core_radius**2
        cross_sq = self.interaction_core_radius**2
        node_floor = max(self.wake_core_radius**2, cross_sq)
        active = [s for s, w in enumerate(sheets) if w.n_rows and np.any(w.strengths)]
        for r, placed in enumerate(self._placed):
            if not active:
                break
            span_mid, _, chord_mid, _ = segment_midpoints_and_vectors(placed.ring_nodes)
            targets = np.ascontiguousarray(
                np.concatenate([span_mid.reshape(-1, 3), chord_mid.reshape(-1, 3)]).T)
            induced = np.zeros_like(targets)
            for s in active:
                self._add_sheet_velocity(targets, s, core_sq if r == s else cross_sq,
                                         0.0 if r == s else cross_sq, induced, on_wing=True)
            v_span, v_chord = segment_velocity[r]
            n_span = v_span.shape[0] * v_span.shape[1]
            v_span += induced[:, :n_span].T.reshape(v_span.shape)
            v_chord += induced[:, n_span:].T.reshape(v_chord.shape)
        state.previous_leading_edge_wake_velocity = state.leading_edge_wake_velocity
        if self.wake_model != "free":
            state.leading_edge_wake_velocity = [
                np.broadcast_to(self.freestream, w.nodes.shape).copy() for w in sheets]
            return
        if active:
            te_targets = np.ascontiguousarray(
                np.concatenate([w.nodes.reshape(-1, 3) for w in state.wakes]).T)
            te_induced = np.zeros_like(te_targets)
            for s in active:
                self._add_sheet_velocity(te_targets, s, node_floor, node_floor, te_induced)
            start = 0
            for i, wake in enumerate(state.wakes):
                n = wake.nodes.shape[0] * wake.nodes.shape[1]
                wake_velocity[i] = wake_velocity[i] + te_induced[:, start : start + n].T.reshape(
                    wake.nodes.shape)
                start += n
        targets = np.ascontiguousarray(np.concatenate([w.nodes.reshape(-1, 3) for w in sheets]).T)
        induced = np.zeros_like(targets)
        tree = self._tree
        for s in range(self.n_surfaces):
            nodes, span, chord, cores = self._combined_lattice(
                s, state.circulation[s], None if tree is None else 1)
            lattice_velocities(targets, nodes, span, chord, np.maximum(cores, node_floor),
                               induced)
        if tree is not None:
            tree_velocities(tree, targets, induced, self._tree_parameters)
        for s in active:
            self._add_sheet_velocity(targets, s, node_floor, node_floor, induced)
        velocities = []
        start = 0
        for sheet in sheets:
            n = sheet.nodes.shape[0] * sheet.nodes.shape[1]
            v = induced[:, start : start + n].T.reshape(sheet.nodes.shape) + self.freestream
            # the edge row and the newborn row on it leave with the free stream alone (the
            # edge's relative wind): the attached flow's velocity at a sharp edge runs along
            # the plate, and a sheet shed along it lies on the panels and rolls up through them
            v[:2] = self.freestream
            velocities.append(v)
            start += n
        state.leading_edge_wake_velocity = velocities


def _ab2_displacement(current: FloatArray, previous: FloatArray | None, dt: float,
                      previous_dt: float | None) -> FloatArray:
    """Displacement [m] of a wake's or sheet's nodes over dt: variable-step AB2, Euler where new.

    Row r of ``current`` is row r - 1 of ``previous`` (one row was shed in between; rows
    dropped since are the far ones).
    """
    displacement = current * dt
    if previous is None or previous_dt is None:
        return displacement
    m = min(current.shape[0] - 1, previous.shape[0])
    ratio = dt / (2.0 * previous_dt)
    displacement[1 : 1 + m] += dt * ratio * (current[1 : 1 + m] - previous[:m])
    return displacement
