"""The one step loop behind every run mode (tethered, prescribed, free flight, attitude).

State and partition
-------------------
The state is ``(t, q, qd)`` of a multibody system (:mod:`papilio.simulate.system`). A
:class:`papilio.dynamics.Partition` says which coordinates are free (accelerations solved from
``M qdd + h = tau``, no control force) and which are prescribed (taken from a
:class:`~papilio.simulate.motion.PrescribedMotion`; the control force ``tau_cont`` that realizes
them is an output). Tethered and prescribed runs prescribe everything; free flight frees the
thorax (Yokoyama et al. 2013 eq. 5, ``tau_cont1 = 0``); Fei & Yang 2016 frees the translation only.
Any other split works the same, e.g. a free feathering angle with a spring-damper passed in
``extra_forces`` (:class:`papilio.dynamics.JointSpringDamper`).

One step ``t_n -> t_{n+1} = t_n + dt`` (explicit, loosely coupled)
------------------------------------------------------------------
1. At ``t_n`` the aerodynamics model has already been advanced to the state ``(q_n, qd_n)``
   (its :meth:`step` runs once per step, at the step's start state); its loads give
   ``tau_air,n``.
2. ``qdd_n`` and ``tau_cont,n`` from the partitioned solve with
   ``tau = tau_air,n + extra_forces(q_n, qd_n)`` and the prescribed accelerations at ``t_n``.
3. The free coordinates advance with the fixed-step second-order Adams-Bashforth method of
   Yokoyama et al. 2013 (:class:`papilio.dynamics.AdamsBashforth2`; its first step, and the first
   step after a release, is a Heun step whose corrector reuses ``tau_air,n``: the aerodynamic
   loads are held over the step). The prescribed coordinates are set to their exact values
   at ``t_{n+1}``.
4. The aerodynamics model steps to ``t_{n+1}`` with the new state.

Holding the loads over the step is the explicit coupling used by Yokoyama et al. 2013 (its flow
solver and the body equations also exchange once per step); it is consistent with AB2, which uses
only derivatives at the step's start: the multibody integration error stays O(dt^2) and the
free-flight refinement test shows second order.

Hooks
-----
``loop.add_hook(fn, every=N)`` calls ``fn(loop)`` after the start and after every N-th step,
once the step's loads and record exist: ``loop.t``, ``loop.q``, ``loop.qd``,
``loop.coupling.aero`` (e.g. a :class:`papilio.aero.vlm.VortexLatticeModel` with its
``placed_panel_nodes()`` and ``wakes``) and ``loop.records[-1]`` are current. VTK frames are
written from such a hook.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from papilio.dynamics import (
    RK4,
    AdamsBashforth2,
    Heun,
    Partition,
    PartitionedSolution,
    solve_partitioned,
)
from papilio.errors import DivergenceError
from papilio.numerics import bdf2_coefficients
from papilio.simulate.added_mass import AddedMass
from papilio.simulate.coupling import AeroCoupling, CoupledLoads
from papilio.simulate.motion import PrescribedMotion
from papilio.simulate.system import MultibodySystem

FloatArray = NDArray[np.float64]
#: ``force(q, qd) -> tau`` (n,): a known generalized force besides the aerodynamic one.
ExtraForce = Callable[[FloatArray, FloatArray], FloatArray]
Hook = Callable[["StepLoop"], None]

INTEGRATORS: tuple[str, ...] = ("ab2", "heun", "rk4")


#: Largest credible aerodynamic force on one lifting surface, in weights of the animal or flyer
#: it belongs to: flapping loads are of the order of the weight (a few times it at the peaks),
#: so a force three orders above it is a blow-up of the aerodynamics model (a free wake or a
#: shed leading-edge sheet rolling into itself), not physics. A run stops there with the
#: results so far instead of finishing with loads of kilonewtons (it did, with exit code 0,
#: for a butterfly whose shed sheets diverged).
FORCE_BOUND_WEIGHTS = 1000.0


def weight_force_bound(weight: float) -> tuple[float, str]:
    """The force bound of :class:`DivergenceLimits` for a body of weight ``weight`` [N].

    Parameters
    ----------
    weight
        Weight [N] (mass times the case's gravity).

    Returns
    -------
    tuple of (float, str)
        :data:`FORCE_BOUND_WEIGHTS` times ``weight`` [N] (no bound, ``inf``, for a weightless
        case), and the note the divergence message names.
    """
    if not weight > 0.0:
        return math.inf, ""
    return FORCE_BOUND_WEIGHTS * weight, f"{FORCE_BOUND_WEIGHTS:g} x the weight"


@dataclass(frozen=True)
class DivergenceLimits:
    """When a run is declared diverged (:class:`papilio.errors.DivergenceError`).

    Attributes
    ----------
    max_displacement
        Largest allowed distance [m] of the thorax COM from where the run started.
    max_attitude
        Largest allowed ``|phi_t|`` component [rad].
    max_surface_force
        Largest credible aerodynamic force [N] on one lifting surface (default: no bound);
        a larger or non-finite force is a blow-up of the aerodynamics model (e.g. a free
        wake), not physics. The butterfly runs and the robotic flyer bound it at
        :data:`FORCE_BOUND_WEIGHTS` times their weight (:func:`weight_force_bound`).
    max_surface_force_note
        What the bound is, named in the message (e.g. ``"1000 x the weight"``).
    """

    max_displacement: float = 1.0
    max_attitude: float = 4.0 * math.pi
    max_surface_force: float = math.inf
    max_surface_force_note: str = ""


@dataclass
class StepRecord:
    """What the loop keeps of one instant (the system's own coordinates).

    Attributes
    ----------
    t
        Time [s].
    q, qd, qdd
        (n,) coordinates, rates, accelerations.
    tau_air
        (n,) aerodynamic generalized force [N, N m].
    tau_extra
        (n,) other known generalized forces (springs, dampers) [N, N m].
    tau_cont
        (n,) control generalized force (zero on the free coordinates) [N, N m].
    force
        (3,) total aerodynamic force [N], lab frame.
    moment
        (3,) aerodynamic moment about the thorax COM [N m], lab frame.
    body_force
        (4, 3) aerodynamic force per body [N], lab frame.
    """

    t: float
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tau_air: FloatArray
    tau_extra: FloatArray
    tau_cont: FloatArray
    force: FloatArray
    moment: FloatArray
    body_force: FloatArray


@dataclass
class LoopState:
    """Everything a :class:`StepLoop` needs to continue a run bit for bit (see
    :meth:`StepLoop.state` / :meth:`StepLoop.restore`; the aerodynamics model's
    memory is saved separately, :mod:`papilio.simulate.checkpoint`).

    Attributes
    ----------
    t
        Time [s] of the current instant.
    n_steps
        Steps taken since the start.
    q, qd
        (n,) coordinates and rates at ``t``.
    free
        Free coordinates of the partition in force (e.g. after a free-flight release).
    origin
        (3,) thorax position [m], lab frame, from which the divergence distance is measured.
    qd_history
        ``(t, qd)`` at the last (up to three) load evaluations (added-mass stabilization).
    qdd_ref
        (n,) the stabilization's ``qdd*`` at ``t`` (None when unused).
    added_mass
        (n, n) the added-mass matrix ``M_a`` at ``t`` (None when unused).
    current
        The record of the current instant (its ``qdd`` is the integrator's ``f_n``).
    loads
        The aerodynamic loads at ``t``, held over the next step.
    integrator
        The integrator's memory, its ``state()`` (:class:`papilio.dynamics.AB2History` for
        AB2; None: Heun/RK4, or the next step is a start-up step).
    records
        The records kept so far (the results up to ``t``).
    stale
        True when ``q``/``qd`` were changed after ``current`` was evaluated (a perturbed
        state): :meth:`StepLoop.restore` re-solves the current accelerations with the
        held loads.
    """

    t: float
    n_steps: int
    q: FloatArray
    qd: FloatArray
    free: tuple[int, ...]
    origin: FloatArray
    qd_history: list[tuple[float, FloatArray]]
    qdd_ref: FloatArray | None
    added_mass: FloatArray | None
    current: StepRecord
    loads: CoupledLoads
    integrator: Any
    records: list[StepRecord] = field(default_factory=list)
    stale: bool = False


class StepLoop:
    """Fixed-step simulation of a multibody butterfly coupled with an aerodynamics model.

    Parameters
    ----------
    system
        The multibody system.
    coupling
        The aerodynamics coupling (its ``aero`` is the aerodynamics model).
    motion
        The prescribed values of all 15 coordinates (used on the prescribed ones).
    partition
        Free / prescribed split of the system's coordinates.
    dt
        Time step [s] (the aerodynamic step too).
    extra_forces
        Known generalized forces ``f(q, qd) -> (n,)`` added to the aerodynamic one.
    integrator
        ``"ab2"`` (Yokoyama et al. 2013, default), ``"heun"`` or ``"rk4"``. The aerodynamic loads
        are held over a step whatever the integrator, so with aerodynamics ``"rk4"`` is a
        reference for the multibody part only (used by the conservation tests, no loads).
    limits
        Divergence limits.
    record_every
        Keep one record every this many steps (1: all).
    added_mass
        Added-mass estimate for the stabilization of the free coordinates
        (:mod:`papilio.simulate.added_mass`); None: plain explicit coupling.
    """

    def __init__(
        self,
        system: MultibodySystem,
        coupling: AeroCoupling,
        motion: PrescribedMotion,
        partition: Partition,
        dt: float,
        extra_forces: Sequence[ExtraForce] = (),
        integrator: str = "ab2",
        limits: DivergenceLimits | None = None,
        record_every: int = 1,
        added_mass: AddedMass | None = None,
    ) -> None:
        if partition.n != system.n:
            raise ValueError(f"partition.n = {partition.n} but the system has {system.n}")
        if not dt > 0:
            raise ValueError(f"dt = {dt}: must be > 0")
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator {integrator!r}: must be one of {INTEGRATORS}")
        self.system = system
        self.coupling = coupling
        self.motion = motion
        self.partition = partition
        self._p = np.asarray(partition.prescribed, dtype=np.intp)
        self.dt = float(dt)
        self.extra_forces = list(extra_forces)
        self.limits = limits or DivergenceLimits()
        self.record_every = int(record_every)
        self.integrator_name = integrator
        self.added_mass = added_mass
        self._ma: FloatArray | None = None  # M_a at the step start
        self._qdd_ref: FloatArray | None = None  # qdd* of the stabilization
        # (t, qd) at the last three load evaluations: qdd* is their backward difference
        self._qd_history: list[tuple[float, FloatArray]] = []
        steppers = {"ab2": AdamsBashforth2, "heun": Heun, "rk4": RK4}
        self._stepper = steppers[integrator](self._acceleration)
        self.records: list[StepRecord] = []
        self._hooks: list[tuple[int, Hook]] = []
        self.t = math.nan
        self.q = np.zeros(system.n)
        self.qd = np.zeros(system.n)
        self.n_steps = 0
        self._loads: CoupledLoads | None = None
        self._current: StepRecord | None = None
        self._origin = np.zeros(3)

    # ------------------------------------------------------------------ public
    @property
    def aero(self):  # noqa: ANN201 - the model's own type
        """The aerodynamics model (e.g. for VTK frames or checkpoints)."""
        return self.coupling.aero

    @property
    def current(self) -> StepRecord:
        """The record of the current instant (kept or not)."""
        if self._current is None:
            raise RuntimeError("StepLoop.start() must be called first")
        return self._current

    @property
    def loads(self) -> CoupledLoads:
        """The aerodynamic loads of the current instant (e.g. for VTK pressure jumps)."""
        if self._loads is None:
            raise RuntimeError("StepLoop.start() must be called first")
        return self._loads

    @property
    def started(self) -> bool:
        """Whether :meth:`start` (or :meth:`restore`) has run."""
        return self._current is not None

    def state(self) -> LoopState:
        """A copy of the loop's state at the current instant (see :class:`LoopState`).

        The arrays are copies; the records are shared (the loop never changes a kept record,
        it only appends or replaces them).

        Returns
        -------
        LoopState
            The state.
        """
        cur = self.current
        assert self._loads is not None
        return LoopState(
            t=float(self.t), n_steps=int(self.n_steps), q=self.q.copy(), qd=self.qd.copy(),
            free=tuple(int(i) for i in self.partition.free), origin=self._origin.copy(),
            qd_history=[(float(t), v.copy()) for t, v in self._qd_history],
            qdd_ref=None if self._qdd_ref is None else self._qdd_ref.copy(),
            added_mass=None if self._ma is None else self._ma.copy(),
            current=cur, loads=self._loads,
            integrator=self._stepper.state(),
            records=list(self.records),
        )

    def restore(self, state: LoopState) -> None:
        """Continue from a :class:`LoopState` (instead of :meth:`start`); no hook is called.

        The next :meth:`run` step is the one an uninterrupted loop would have taken. A
        ``stale`` state (perturbed ``q``/``qd``) gets its current accelerations and control
        forces re-solved at the new state with the held aerodynamic loads.

        Parameters
        ----------
        state : LoopState
            A state from :meth:`save_state`.
        """
        if state.q.shape != (self.system.n,) or state.qd.shape != (self.system.n,):
            raise ValueError(f"state q/qd shapes {state.q.shape}/{state.qd.shape}: the system "
                             f"has {self.system.n} coordinates")
        self.partition = Partition.from_free(self.system.n, state.free)
        self._p = np.asarray(self.partition.prescribed, dtype=np.intp)
        self.t = float(state.t)
        self.n_steps = int(state.n_steps)
        self.q = np.array(state.q, dtype=float)
        self.qd = np.array(state.qd, dtype=float)
        self._origin = np.array(state.origin, dtype=float)
        self._qd_history = [(float(t), np.array(v, dtype=float)) for t, v in state.qd_history]
        self._qdd_ref = None if state.qdd_ref is None else np.array(state.qdd_ref, dtype=float)
        self._ma = None if state.added_mass is None else np.array(state.added_mass, dtype=float)
        self._loads = state.loads
        self._current = state.current
        self.records = list(state.records)
        self._stepper.restore(state.integrator)
        if state.stale:
            if self._ma is not None and self.partition.free:
                self._qdd_ref = self._velocity_rate()
            sol, tau_extra = self._solve(self.t, self.q, self.qd, self._loads.tau)
            self._current = replace(state.current, q=self.q.copy(), qd=self.qd.copy(),
                                    qdd=sol.qdd.copy(), tau_extra=tau_extra,
                                    tau_cont=sol.tau_cont.copy())
            if self.records and self.records[-1].t == self.t:
                self.records[-1] = self._current

    def add_hook(self, hook: Hook, every: int = 1) -> None:
        """Call ``hook(loop)`` after the start and after every ``every``-th step.

        Parameters
        ----------
        hook : callable
            Called with the loop.
        every : int
            Call period in steps (>= 1).
        """
        self._hooks.append((max(1, int(every)), hook))

    def prescribed_state(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The motion's ``(q, qd, qdd)`` at ``t`` [s] in the system's coordinates.

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        tuple of numpy.ndarray
            ``(q, qd, qdd)``, each (n,).
        """
        return self.system.from_full(*self.motion.evaluate(t))

    def start(self, t0: float, q0: FloatArray | None = None, qd0: FloatArray | None = None
              ) -> None:
        """Start at ``t0`` [s] from ``(q0, qd0)`` (default: the prescribed motion at ``t0``).

        Prescribed coordinates always take the motion's values; the aerodynamics model is
        started (impulsively, no wake) in that state.

        Parameters
        ----------
        t0 : float
            Start time [s].
        q0, qd0 : numpy.ndarray, optional
            (n,) initial coordinates [m, rad] and rates [m/s, rad/s].
        """
        qp, qdp, _ = self.prescribed_state(t0)
        self.t = float(t0)
        self.q = qp.copy() if q0 is None else np.asarray(q0, dtype=float).copy()
        self.qd = qdp.copy() if qd0 is None else np.asarray(qd0, dtype=float).copy()
        self._impose_prescribed()
        self._origin = self._thorax_position()
        self._loads = self.coupling.start(self.t, self.q, self.qd)
        self._check_loads(self._loads)
        self._evaluate()
        self._keep(force=True)
        self._call_hooks()

    def release(self, partition: Partition) -> None:
        """Switch to another partition at the current instant (e.g. free the thorax).

        The current record is re-evaluated with the new partition (its ``qdd`` and
        ``tau_cont`` change; the state and the loads do not) and the integrator restarts
        (one Heun step, then AB2). The divergence limits are measured from here on.

        Parameters
        ----------
        partition : papilio.dynamics.Partition
            The new partition of free and prescribed coordinates.
        """
        if partition.n != self.system.n:
            raise ValueError(f"partition.n = {partition.n} but the system has {self.system.n}")
        self.partition = partition
        self._p = np.asarray(partition.prescribed, dtype=np.intp)
        self._stepper.restore(None)  # a multistep method starts afresh
        self._origin = self._thorax_position()
        self._evaluate()
        if self.records and self.records[-1].t == self.t:
            self.records[-1] = self.current

    def run(self, n_steps: int, progress: Callable[[int], None] | None = None) -> None:
        """Take ``n_steps`` steps; ``progress(k)`` after each (k = steps done in this call).

        Parameters
        ----------
        n_steps : int
            Number of steps.
        progress : callable, optional
            See above.

        Raises
        ------
        papilio.errors.DivergenceError
            On NaN or a state beyond :attr:`limits`; the records up to the last good
            instant are kept.
        """
        for k in range(int(n_steps)):
            q, qd = self._stepper.step(self.t, self.q, self.qd, self.dt)
            self.t = self.t + self.dt
            self.n_steps += 1
            self.q, self.qd = np.asarray(q, float), np.asarray(qd, float)
            self._impose_prescribed()
            self._check(self.q, self.qd)
            self._loads = self.coupling.step(self.t, self.q, self.qd)
            self._check_loads(self._loads)
            self._evaluate()
            if not (np.all(np.isfinite(self._current.tau_air))
                    and np.all(np.isfinite(self._current.qdd))):
                raise DivergenceError(
                    f"t = {self.t:.6g} s: aerodynamic loads or accelerations are not finite",
                    time=self.t,
                )
            self._keep()
            self._call_hooks()
            if progress is not None:
                progress(k + 1)

    # ------------------------------------------------------------------ internals
    def _thorax_position(self) -> FloatArray:
        return self.system.body_states(self.q, self.qd)["thorax"].position.copy()

    def _impose_prescribed(self) -> None:
        p = self._p
        if p.size:
            qp, qdp, _ = self.prescribed_state(self.t)
            self.q[p] = qp[p]
            self.qd[p] = qdp[p]

    def _extra(self, t: float, q: FloatArray, qd: FloatArray) -> FloatArray:
        tau = np.zeros(self.system.n)
        for f in self.extra_forces:
            # a force marked ``needs_time`` (a spring towards a moving target) also gets t
            value = f(t, q, qd) if getattr(f, "needs_time", False) else f(q, qd)
            tau += np.asarray(value, dtype=float)
        return tau

    def _solve(self, t: float, q: FloatArray, qd: FloatArray, tau_air: FloatArray):  # noqa: ANN202
        _, _, qdd_p = self.prescribed_state(t)
        tau_extra = self._extra(t, q, qd)
        tau = tau_air + tau_extra
        if self._ma is None or self._qdd_ref is None or not self.partition.free:
            sol = self.system.solve(q, qd, self.partition, qdd_p[self._p], tau)
            return sol, tau_extra
        # added-mass stabilization on the free rows only (module papilio.simulate.added_mass)
        m, h = self.system.mass_matrix_and_bias(q, qd)
        f = np.asarray(self.partition.free, dtype=np.intp)
        ma = np.zeros_like(m)
        ma[np.ix_(f, f)] = self._ma[np.ix_(f, f)]
        shift = np.zeros(self.system.n)
        shift[f] = self._ma[f][:, f] @ self._qdd_ref[f]
        sol = solve_partitioned(m + ma, h - shift, self.partition, qdd_p[self._p], tau)
        if self._p.size:  # control forces with the true mass matrix
            tc = np.zeros(self.system.n)
            tc[self._p] = m[self._p] @ sol.qdd + h[self._p] - tau[self._p]
            sol = PartitionedSolution(qdd=sol.qdd, tau_cont=tc)
        return sol, tau_extra

    def _evaluate(self) -> None:
        loads = self._loads
        assert loads is not None
        if not self._qd_history or self._qd_history[-1][0] < self.t:
            self._qd_history = [*self._qd_history[-2:], (self.t, self.qd.copy())]
        if self.added_mass is not None and self.partition.free:
            self._qdd_ref = self._velocity_rate()
            # M_a only matters with a qdd* (not at the start, where the vortex lattice has
            # no influence matrix yet: free coordinates from the first instant)
            self._ma = None if self._qdd_ref is None else self.added_mass.matrix(self.q)
        sol, tau_extra = self._solve(self.t, self.q, self.qd, loads.tau)
        self._current = StepRecord(
            t=self.t, q=self.q.copy(), qd=self.qd.copy(), qdd=sol.qdd.copy(),
            tau_air=loads.tau.copy(), tau_extra=tau_extra, tau_cont=sol.tau_cont.copy(),
            force=loads.force.copy(), moment=loads.moment.copy(),
            body_force=loads.body_force.copy(),
        )

    def _velocity_rate(self) -> FloatArray | None:
        """qdd* [1/s^2 units of q]: the backward difference of the last velocities.

        It is the same difference (variable-step BDF2, first order with two samples) that the
        vortex-lattice model applies to its circulation, whose acceleration-proportional part
        (the air's added mass) thus sees exactly these accelerations: putting
        ``M_a qdd*`` on the right and ``M_a qdd`` on the left cancels that lagged part and makes
        the added mass implicit (see :mod:`papilio.simulate.added_mass`).
        """
        hist = self._qd_history
        if len(hist) < 2:
            return None
        (t1, v1), (t0, v0) = hist[-2], hist[-1]
        if len(hist) < 3:
            return (v0 - v1) / (t0 - t1)
        t2, v2 = hist[-3]
        a0, a1, a2 = bdf2_coefficients(t0 - t1, t1 - t2)
        return a0 * v0 + a1 * v1 + a2 * v2

    def _acceleration(self, t: float, q: FloatArray, qd: FloatArray) -> FloatArray:
        """``qdd(t, q, qd)`` with the aerodynamic force held at its value of the step start."""
        cur = self._current
        assert cur is not None and self._loads is not None
        if t == cur.t and np.array_equal(q, cur.q) and np.array_equal(qd, cur.qd):
            return cur.qdd
        sol, _ = self._solve(t, q, qd, self._loads.tau)
        return sol.qdd

    def _keep(self, force: bool = False) -> None:
        if force or self.n_steps % self.record_every == 0:
            self.records.append(self.current)

    def _call_hooks(self) -> None:
        for every, hook in self._hooks:
            if self.n_steps % every == 0:
                hook(self)

    def _check_loads(self, loads: CoupledLoads) -> None:
        """Each surface's force finite and within :attr:`DivergenceLimits.max_surface_force`."""
        bound = self.limits.max_surface_force
        for name, ld in zip(self.coupling.surfaces, loads.surfaces, strict=True):
            f = np.asarray(ld.force, dtype=float)
            if not np.all(np.isfinite(f)):
                raise DivergenceError(
                    f"t = {self.t:.6g} s: non-finite aerodynamic force on {name}", time=self.t)
            mag = float(np.linalg.norm(f))
            if mag > bound:
                note = f" = {self.limits.max_surface_force_note}" if \
                    self.limits.max_surface_force_note else ""
                raise DivergenceError(
                    f"t = {self.t:.6g} s: aerodynamic force on {name} |F| = {mag:.4g} N "
                    f"exceeds the bound {bound:.4g} N{note}",
                    time=self.t,
                )

    def _check(self, q: FloatArray, qd: FloatArray) -> None:
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            raise DivergenceError(f"t = {self.t:.6g} s: the state is not finite (NaN/inf)",
                                  time=self.t)
        x = self._thorax_position()
        d = float(np.linalg.norm(x - self._origin))
        if d > self.limits.max_displacement:
            raise DivergenceError(
                f"t = {self.t:.6g} s: the thorax moved {d:.3g} m from where the run started, "
                f"beyond the limit {self.limits.max_displacement:g} m "
                "(free_flight.max_displacement_m)",
                time=self.t,
            )
        att = np.abs(q[list(self.system.attitude)])
        if np.any(att > self.limits.max_attitude):
            raise DivergenceError(
                f"t = {self.t:.6g} s: thorax attitude {np.degrees(att.max()):.4g} deg beyond the "
                f"limit {math.degrees(self.limits.max_attitude):.4g} deg "
                "(free_flight.max_attitude_deg)",
                time=self.t,
            )
