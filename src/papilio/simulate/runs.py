"""Run modes on one step loop: tethered, prescribed, free flight, attitude prescribed.

==================== ============================ =============================================
mode                 free coordinates             paper
==================== ============================ =============================================
tethered             none (thorax fixed)          Yokoyama et al. 2013 Sec. III A;
                                                  Senda et al. 2012 Sec. 4.2
prescribed           none (thorax trajectory)     Yokoyama et al. 2013 Sec. III B
free_flight          thorax (6), after a lead-in  Yokoyama et al. 2013 Sec. IV, eq. (5),
                                                  tau_cont1 = 0
attitude_prescribed  thorax translation (3)       Fei & Yang 2016 eqs. (7)-(10)
==================== ============================ =============================================

Free flight (Yokoyama et al. 2013 Sec. IV) starts "from the steady periodic state of the prescribed
simulation": the run first flaps ``free_flight.prescribed_flaps`` prescribed flaps (thorax on
its trajectory, the wake building up), then at a transition from upstroke to downstroke
(``t = 0``: the lead-in runs over negative times) removes the extra control forces and frees
the thorax; the same aerodynamics model (and wake) carries on.

Attitude prescribed (Fei & Yang 2016): the attitude follows the trajectory's ``theta_t`` (or
Fei & Yang 2016's body-rotation law) and the joints their kinematics; the translation is free.
Fei & Yang 2016's eqs. (7)-(10) move a point mass by ``m a = F_air + m g``; with the multibody model
the free translational equations are exactly that law for the animal's centre of mass (the
thorax moves with it plus the internal motion of the wings and abdomen).

From Python::

    from papilio.io.case import load_case
    from papilio.simulate import Simulation
    sim = Simulation(load_case("cases/yokoyama2013_tethered.toml").with_flaps(2))
    sim.loop.add_hook(lambda loop: print(loop.t), every=10)   # e.g. VTK frames
    result = sim.run()                  # RunResult(dataset, summary)
    sim.aero                            # the aerodynamics model (VortexLatticeModel, ...)
    state = sim.state(); state.save("out/x/checkpoint.npz")     # papilio.simulate.checkpoint
    Simulation.from_state(case, SimulationState.load("out/x/checkpoint.npz")).run()
"""

from __future__ import annotations

import math
import time as _time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from papilio.aero.vlm.leading_edge_shedding import SHEET_CORE_CHORDS
from papilio.air import STANDARD_GRAVITY_M_S2, core_growth_rate
from papilio.dynamics import ButterflyModel, Partition
from papilio.errors import ConfigError, DivergenceError
from papilio.kinematics import nondimensional_numbers
from papilio.kinematics.nondimensional import froude_number, mean_tip_speed, reynolds_number
from papilio.morphology.butterfly import WingTorsion
from papilio.outputs import generalized
from papilio.simulate.added_mass import LatticeAddedMass
from papilio.simulate.aero_setup import boundary_layer_core_radius, build_aerodynamics
from papilio.simulate.checkpoint import SimulationState, case_identity
from papilio.simulate.config import Case, case_json
from papilio.simulate.coupling import WING_BODIES, AeroCoupling
from papilio.simulate.feathering import (
    FEATHERING_COORDINATES,
    TrackingSpringDamper,
    feathering_inertia,
)
from papilio.simulate.intersection import (
    IntersectionReport,
    IntersectionScan,
    IntersectionWarning,
    scan_intersections,
)
from papilio.simulate.limits import check_run
from papilio.simulate.loop import DivergenceLimits, StepLoop, weight_force_bound
from papilio.simulate.motion import PrescribedMotion
from papilio.simulate.results import build_dataset
from papilio.simulate.roughness import roughness_summary
from papilio.simulate.system import FullSystem
from papilio.simulate.validity import (
    REVERSED_NODE_FRACTION,
    TrailingEdgeFirstWarning,
    reversed_trailing_edge,
    trailing_edge_first_onset,
)

if TYPE_CHECKING:  # xarray (with pandas) costs ~0.5 s to import: only when results are built
    import xarray as xr

#: Free coordinates of each mode, Yokoyama et al. 2013 coordinate order.
FREE_COORDINATES: dict[str, tuple[int, ...]] = {
    "tethered": (),
    "prescribed": (),
    "free_flight": (0, 1, 2, 3, 4, 5),
    "attitude_prescribed": (0, 1, 2),
}
#: ``progress(flap, n_flaps, t)`` after each completed flap (lead-in flaps count negative).
Progress = Callable[[int, int, float], None]
#: ``sampler(sim)`` at the sampling instants of the free flight (:meth:`Simulation.add_sampler`).
Sampler = Callable[["Simulation"], None]


@dataclass
class RunResult:
    """What a run returns.

    Attributes
    ----------
    dataset
        The results (``results.nc`` contents).
    summary
        Scalars of the run (see :func:`summarize`).
    """

    dataset: xr.Dataset
    summary: dict[str, Any]


class Simulation:
    """A case made ready to run: model, aerodynamics, coupling and step loop.

    Parameters
    ----------
    case
        A validated case (:func:`papilio.io.case.load_case`).
    aero
        An aerodynamics model to use instead of the case's (surfaces: left, right wing).
    """

    def __init__(self, case: Case, aero: Any | None = None) -> None:
        check_run(case)  # hard limits (steps, memory) before anything is allocated
        self.case = case
        b = case.butterfly
        self.model = ButterflyModel(b.bodies, b.joints, gravity=case.flow.gravity)
        self.system = FullSystem(self.model)
        freestream = np.array([case.flow.speed, 0.0, 0.0])
        a = case.aerodynamics
        if aero is None:
            age = None if a.max_wake_age_periods is None else a.max_wake_age_periods * case.period
            options: dict[str, Any] = {}
            if a.model == "quasi_steady":
                options = {"added_mass": a.added_mass, "rotational": a.rotational}
            elif a.model == "navier_stokes":
                options = {"config": a.navier_stokes,
                           "viscosity": case.flow.kinematic_viscosity}
            elif a.model == "vlm":
                core = self._wake_core_radius()
                # Lamb-Oseen core growth 4 alpha delta nu with the case's air
                options = {"core_growth": core_growth_rate(a.wake_eddy_viscosity_factor,
                                                           case.flow.kinematic_viscosity),
                           "wake_solver": a.wake_solver,
                           "wake_precision": a.wake_precision,
                           "wake_tree_tolerance": a.wake_tree_tolerance,
                           "leading_edge": a.leading_edge, "lesp_critical": a.lesp_critical,
                           "wake_core_radius": core,
                           # a wing sees the other wing's bound vorticity spread over the
                           # same boundary-layer thickness (the roots are a thorax apart)
                           "interaction_core_radius": core}
                if a.leading_edge == "shedding":
                    # the leading-edge sheets' cores: a fraction of the mean chord (why:
                    # papilio.aero.vlm.leading_edge_shedding.SHEET_CORE_CHORDS)
                    options["leading_edge_core_radius"] = SHEET_CORE_CHORDS * (
                        b.wing_area / b.wing_tip_length)
                symmetric = mirror_symmetric(case)
                if symmetric:
                    # surfaces (wing_left, wing_right): the left the image of the right
                    # in the lab's x-y plane (z lateral)
                    options.update(mirror=[(0, 1)], mirror_axis=2,
                                   mirror_strict=a.symmetry == "mirror")
            aero = build_aerodynamics(b, a.model, case.flow.density, freestream,
                                      n_chord=a.n_chord, n_span=a.n_span, wake=a.wake,
                                      max_wake_age=age, tip_chord_fraction=a.tip_chord_fraction,
                                      options=options)
        self.aero = aero
        self.coupling = AeroCoupling(self.system, aero)
        self.motion = PrescribedMotion(case.kinematics, case.thorax)
        lead = case.free_flight.prescribed_flaps if case.mode == "free_flight" else 0
        self._initial: SimulationState | None = None
        if case.mode == "free_flight" and case.free_flight.initial_state is not None:
            lead = self._load_initial_state(case.free_flight.initial_state)
        self.lead_flaps = lead
        self.free = free_coordinates(case)
        first = self.free[len(mode_coordinates(case)):] if lead else self.free
        extra = []
        if case.wings.passive:  # Senda et al. 2012 Sec. 5.4 (papilio.simulate.feathering)
            wing = next(body for body in b.bodies if body.name == "wing_right")
            k = case.wings.torsion_stiffness
            torsion = WingTorsion(k, case.wings.torsion_damping_ratio)
            c = torsion.damping_coefficient(feathering_inertia(wing))
            motion = self.motion
            extra.append(TrackingSpringDamper(FEATHERING_COORDINATES, k, c,
                                              lambda t: motion.evaluate(t)[:2]))
        bound, note = weight_force_bound(case.butterfly.total_mass * case.flow.gravity)
        limits = DivergenceLimits(case.free_flight.max_displacement,
                                  case.free_flight.max_attitude, bound, note)
        added = None
        if (a.model == "vlm" and a.added_mass_stabilization
                and self.free):
            added = LatticeAddedMass(self.system, aero, WING_BODIES)
        self.loop = StepLoop(self.system, self.coupling, self.motion,
                             Partition.from_free(15, first), case.dt,
                             integrator=case.time.integrator, limits=limits,
                             record_every=1, added_mass=added,
                             extra_forces=extra)
        self.wall_s = 0.0
        self._samplers: list[tuple[int, Sampler]] = []
        #: The feedback law of ``case.control`` (None without one), e.g. a
        #: :class:`papilio.control.sampled.SampledLqr`.
        self.controller: Any = None
        if case.control.law != "none":
            from papilio.control.sampled import attach_controller

            self.controller = attach_controller(self)
        #: Passive wings with the lattice: the flown coordinates are checked record by record
        #: (the kinematics' feathering is only the spring's target); None otherwise.
        self._flown_scans = self._flown_intersection_scans()
        self._flown_scanned = 0
        self.intersections = self._check_intersections()
        #: Per kept record: the fraction of each wing's trailing edge the air reaches first
        #: (:mod:`papilio.simulate.validity`; vortex-lattice runs only), filled as records come.
        self._reversed_te: list[np.ndarray] = []
        self._warned_te_first = False

    def add_sampler(self, sampler: Sampler, per_flap: int = 1) -> None:
        """Call ``sampler(sim)`` at ``t_k = k T / per_flap`` of the free flight.

        The instants start where the thorax is free (the release after a prescribed lead-in,
        or the start), after the release and the case's ``[perturbation]``; the state and
        the loads of the instant are current. A sampler may change the joint motion from
        that instant on (:meth:`set_joint_kinematics`): the sampled-data controllers of
        :mod:`papilio.control` do.

        Raises
        ------
        ConfigError
            If ``per_flap`` does not divide the steps per flap.

        Parameters
        ----------
        sampler
            Called with the simulation at each instant.
        per_flap
            Instants per flap (a divisor of the steps per flap).
        """
        spf = self.case.time.steps_per_flap
        if isinstance(per_flap, bool) or not isinstance(per_flap, int) or per_flap < 1 \
                or spf % per_flap:
            raise ConfigError(f"sampling {per_flap!r} times per flap: must be a whole divisor "
                              f"of time.steps_per_flap = {spf}")
        self._samplers.append((spf // per_flap, sampler))

    def set_joint_kinematics(self, kinematics: Any, at_current_instant: bool = True) -> None:
        """The joints follow ``kinematics`` from the current instant on.

        The prescribed coordinates (the joints in free flight) take the new motion's values
        and rates at once and the current accelerations are re-solved with the held
        aerodynamic loads: the same replacement as
        :meth:`papilio.analysis.periodic.PeriodMap.state_at`, so a flight whose Fourier
        parameters change at ``t_k`` is the once-per-period map's flight with those
        parameters.

        Parameters
        ----------
        kinematics
            Joint kinematics (anything with ``joint_angles(t)`` and ``period``).
        at_current_instant
            False: only replace the motion (the state already follows it, e.g. restored
            from a checkpoint).
        """
        self.motion = PrescribedMotion(kinematics, self.case.thorax)
        self.loop.motion = self.motion
        if not (at_current_instant and self.loop.started):
            return
        # a controller's new joint motion was never checked: scan its coming period, and
        # report each crossing pair once (the start's reports included)
        known = frozenset(r.pair for r in self.intersections)
        self.intersections += self._check_intersections(self.loop.t, known, in_flight=True)
        state = self.loop.state()
        q, qd, _ = self.loop.prescribed_state(state.t)
        p = np.asarray(self.loop.partition.prescribed, dtype=np.intp)
        state.q[p], state.qd[p] = q[p], qd[p]
        state.stale = True
        self.loop.restore(state)

    def _sample(self) -> None:
        """Run the samplers due at the current instant (free flight only)."""
        n = self.loop.n_steps - self.lead_flaps * self.case.time.steps_per_flap
        if n < 0 or not self.loop.partition.free:
            return
        for every, sampler in self._samplers:
            if n % every == 0:
                sampler(self)

    def _wake_core_radius(self) -> float:
        """The case's wake core radius [m]: its key, or the boundary-layer thickness with the
        flight speed and the mean wing-tip speed combined as the relative speed."""
        c = self.case
        if c.aerodynamics.wake_core_radius is not None:
            return c.aerodynamics.wake_core_radius
        b = c.butterfly
        fk = c.kinematics.joint_kinematics()
        tip = mean_tip_speed(fk.beta.amplitudes[0], fk.frequency, b.wing_tip_length)
        speed = math.hypot(c.flow.speed, tip)
        return boundary_layer_core_radius(b.wing_area / b.wing_tip_length, speed,
                                          c.flow.kinematic_viscosity)

    def _intersection_geometry(self) -> list[tuple[list[Any], list[Any], bool]] | None:
        """``(surfaces, spheroids, pairs)`` of the two scans every lattice run makes, or None
        when nothing is checked (policy ``"ignore"``, a model other than the lattice, fewer
        than two wings).

        The wings against each other, the thorax's sagittal plane and the abdomen; and,
        without their root columns, against the thorax (the wing joints sit on the thorax:
        its root chords start on the thorax surface).
        """
        # crossing plates spoil the panel method's loads (collocation points next to the other
        # wing's vortices); the quasi-steady strips and the other models do not see each other
        if self.case.aerodynamics.intersections == "ignore" \
                or self.case.aerodynamics.model != "vlm":
            return None
        b = self.case.butterfly
        surfaces = [(name, np.asarray(sf.nodes)) for name, sf in
                    zip(WING_BODIES, getattr(self.aero, "surfaces", []), strict=False)]
        if len(surfaces) < 2:
            return None
        abdomen = [("abdomen", b.abdomen_shape,
                    np.array([-b.abdomen_shape.semi_length, 0.0, 0.0]))]
        thorax = [("thorax", b.thorax_shape, np.zeros(3))]
        return [(surfaces, abdomen, True),
                ([(n, nodes[:, 1:]) for n, nodes in surfaces], thorax, False)]

    def _flown_intersection_scans(self) -> list[IntersectionScan] | None:
        """The record-by-record scans of a passive-wing lattice run (None for the others)."""
        geometry = self._intersection_geometry()
        if geometry is None or not self.case.wings.passive:
            return None
        return [IntersectionScan(surfaces, spheroids, pairs=pairs)
                for surfaces, spheroids, pairs in geometry]

    def _report_intersections(self, reports: list[IntersectionReport], t0: float,
                              in_flight: str | None = None) -> None:
        """Warn of new crossings, or raise under policy ``"error"``: before the run a
        :class:`~papilio.errors.ConfigError`, ``in_flight`` (what crossed, for the message) a
        :class:`~papilio.errors.DivergenceError` at ``t0`` [s]."""
        if reports and self.case.aerodynamics.intersections == "error":
            line = f"aerodynamics.intersections = 'error': {reports[0].message()}"
            if in_flight is not None:
                raise DivergenceError(f"t = {t0:.6g} s: {in_flight} ({line})", time=t0)
            raise ConfigError(line)
        for r in reports:
            warnings.warn(r.message(), IntersectionWarning, stacklevel=3)

    def _check_intersections(self, t0: float = 0.0,
                             known: frozenset[tuple[str, str]] = frozenset(),
                             in_flight: bool = False) -> list[IntersectionReport]:
        """Scan one period of the joint motion from ``t0`` [s] for crossing plates (see
        :mod:`papilio.simulate.intersection`); warn or raise as the case says, for pairs not
        in ``known`` (already reported).

        Before the run a crossing with policy ``"error"`` refuses the case
        (:class:`~papilio.errors.ConfigError`); ``in_flight`` (a controller changed the joints'
        motion during the run) it stops the run (:class:`~papilio.errors.DivergenceError`,
        the results so far kept). Passive wings are not scanned here: their feathering is
        flown, and :meth:`_check_flown_intersections` checks each record instead.
        """
        if self._flown_scans is not None:
            return []
        reports = [r for r in self.kinematic_intersections(t0) if r.pair not in known]
        self._report_intersections(reports, t0, "the joints' new motion makes plates cross"
                                   if in_flight else None)
        return reports

    def kinematic_intersections(self, t0: float = 0.0) -> list[IntersectionReport]:
        """Crossings of the prescribed joint motion over one period from ``t0`` [s].

        What every rigid-wing lattice run checks before it starts
        (:func:`papilio.simulate.intersection.scan_intersections`), without warning; for
        passive wings the kinematics' feathering is only the spring's target (the run
        checks its flown records instead). Empty when nothing is checked (policy
        ``"ignore"``, a model other than the vortex lattice).

        Parameters
        ----------
        t0
            Start of the period [s].

        Returns
        -------
        list of IntersectionReport
            One per crossing pair.
        """
        geometry = self._intersection_geometry()
        reports: list[IntersectionReport] = []
        for surfaces, spheroids, pairs in geometry or []:
            reports += scan_intersections(self.system, self.motion, surfaces, spheroids, t0,
                                          self.case.period, self.case.time.steps_per_flap,
                                          pairs=pairs)
        return reports

    def _check_flown_intersections(self, stop: bool = True) -> None:
        """Passive wings: check the records flown since the last call (each pair reported
        once, when first found; the summary gives its deepest crossing); policy ``"error"``
        stops the run there (:class:`~papilio.errors.DivergenceError`, results kept) unless
        ``stop`` is False (the run is already stopping: only recorded and warned)."""
        if self._flown_scans is None:
            return
        records = self.loop.records
        if self._flown_scanned > len(records):  # restored to an earlier instant: scan again
            self._flown_scanned = 0
        known = {r.pair for r in self.intersections}
        for rec in records[self._flown_scanned:]:
            for scan in self._flown_scans:
                scan.add(self.system, float(rec.t), rec.q, rec.qd)
        self._flown_scanned = len(records)
        reports = [r for scan in self._flown_scans for r in scan.reports()]
        new = [r for r in reports if r.pair not in known]
        self.intersections += new
        if stop:
            self._report_intersections(new, float(self.loop.t),
                                       "the flown passive wings make plates cross")
        else:
            for r in new:
                warnings.warn(r.message(), IntersectionWarning, stacklevel=2)

    def initial_state(self) -> tuple[float, np.ndarray, np.ndarray]:
        """``(t0, q0, qd0)``: the prescribed motion at ``t0`` (the lead-in flaps before the
        release at ``t = release_phase T``; see :class:`~papilio.simulate.config.FreeFlightConfig`).

        Returns
        -------
        tuple
            ``t0`` [s], ``q0`` (n,) [m, rad], ``qd0`` (n,) [m/s, rad/s].
        """
        t0 = self.release_time - self.lead_flaps * self.case.period
        q0, qd0, _ = self.motion.evaluate(t0)
        if self.case.mode == "attitude_prescribed" and self.case.initial_velocity is not None:
            # the thorax COM velocity is given; the thorax translation rates follow
            qd0[0], qd0[1], qd0[2] = (*self.case.initial_velocity, 0.0)
        return t0, q0, qd0

    def run(self, progress: Progress | None = None,
            on_flap: Callable[[Simulation], None] | None = None) -> RunResult:
        """Run the case (or continue a restored one); returns the dataset and the summary.

        Parameters
        ----------
        progress
            ``progress(flap, n_flaps, t)`` after each completed flap.
        on_flap
            ``on_flap(sim)`` after each completed flap, after ``progress`` (e.g. to save a
            checkpoint with :meth:`state`; ``sim.flaps_done`` counts the lead-in flaps).

        Returns
        -------
        RunResult
            The dataset and summary.

        Raises
        ------
        papilio.errors.DivergenceError
            With ``.dataset`` and ``.summary`` holding the results up to the divergence.
        """
        case = self.case
        spf = case.time.steps_per_flap
        total = (self.lead_flaps + case.time.flaps) * spf
        start = _time.perf_counter() - self.wall_s
        try:
            if not self.loop.started and self._initial is not None:
                self.restore(self._initial)  # free_flight.initial_state
                self._initial = None
                self._apply_perturbation()
                self._sample()
            elif not self.loop.started:
                self.loop.start(*self.initial_state())
                if not self.lead_flaps:
                    self._apply_perturbation()
                    self._sample()
            while self.loop.n_steps < total:
                k = self.loop.n_steps // spf  # flaps done, lead-in included
                stop = (k + 1) * spf
                for every, _ in self._samplers:  # stop at sampling instants too
                    stop = min(stop, (self.loop.n_steps // every + 1) * every)
                self.loop.run(stop - self.loop.n_steps)
                self._check_flown_intersections()
                if self.lead_flaps and self.loop.n_steps == self.lead_flaps * spf:
                    # release at the end of the lead-in (the start of flap 0), before any
                    # checkpoint of this instant
                    self.loop.release(Partition.from_free(15, self.free))
                    self._apply_perturbation()
                self._sample()
                if self.loop.n_steps % spf:
                    continue  # a sampling instant within a flap
                self.wall_s = _time.perf_counter() - start
                if progress is not None:
                    progress(k + 1 - self.lead_flaps, case.time.flaps, self.loop.t)
                if on_flap is not None:
                    on_flap(self)
        except DivergenceError as err:
            self.wall_s = _time.perf_counter() - start
            self._check_flown_intersections(stop=False)
            result = self.result(diverged=err.time)
            err.dataset = result.dataset  # type: ignore[attr-defined]
            err.summary = result.summary  # type: ignore[attr-defined]
            raise
        self.wall_s = _time.perf_counter() - start
        return self.result()

    def _load_initial_state(self, path: str) -> int:
        """Read ``free_flight.initial_state``; returns the flaps it has run (the lead-in)."""
        from papilio.simulate.checkpoint import SimulationState

        state = SimulationState.load(path)
        try:
            state.check_case(self.case, steps=False)
        except ConfigError as err:
            raise ConfigError(f"free_flight.initial_state = {path!r}: {err}") from None
        spf = self.case.time.steps_per_flap
        if state.n_steps % spf or tuple(state.loop.free) != free_coordinates(self.case):
            raise ConfigError(f"free_flight.initial_state = {path!r}: not a free-flight state at "
                              f"the end of a whole flap (step {state.n_steps}, {spf} per flap)")
        self._initial = state
        return state.n_steps // spf

    def _apply_perturbation(self) -> None:
        """Add the case's ``[perturbation]`` to the free state of the current instant.

        Called once, where the free flight starts (the release, or the start without a
        lead-in). The loads of this instant are held (as in
        :meth:`papilio.simulate.SimulationState.perturbed`): the perturbation acts on the
        aerodynamics from the next step on.
        """
        pert = self.case.perturbation
        if pert.is_zero or not FREE_COORDINATES[self.case.mode]:
            return
        dq, dqd = pert.deltas(15)
        self.restore(self.state().perturbed(dq, dqd))

    @property
    def release_time(self) -> float:
        """Time [s] of the free-flight release, ``free_flight.release_phase`` times the
        period (0 for the other modes)."""
        if self.case.mode != "free_flight":
            return 0.0
        return self.case.free_flight.release_phase * self.case.period

    @property
    def flaps_done(self) -> int:
        """Complete flaps run so far, the free-flight lead-in included."""
        return self.loop.n_steps // self.case.time.steps_per_flap

    def state(self, meta: dict[str, Any] | None = None) -> SimulationState:
        """The saved state of the run at the current instant (a copy; see
        :class:`papilio.simulate.checkpoint.SimulationState`).

        Built from the public ``state()`` of the step loop and of the aerodynamics model.

        Parameters
        ----------
        meta
            Extra JSON-able values to keep with it (e.g. the VTK writer's state).

        Returns
        -------
        papilio.simulate.checkpoint.SimulationState
            The state.
        """
        out_meta: dict[str, Any] = {"wall_s": float(self.wall_s), "case_name": self.case.name}
        out_meta.update(meta or {})
        if self.controller is not None:  # the input held over the current sample interval
            out_meta["control"] = self.controller.state()
        return SimulationState(loop=self.loop.state(), aero=self.aero.state(),
                               aero_model=type(self.aero).__name__,
                               case=case_identity(self.case), meta=out_meta)

    @classmethod
    def from_state(cls, case: Case, state: SimulationState, aero: Any | None = None
                   ) -> Simulation:
        """A simulation of ``case`` that continues from ``state`` (:meth:`run` goes on).

        Parameters
        ----------
        case
            The case the state was saved from (``time.flaps`` may be larger).
        state
            A saved state (:meth:`state`, ``SimulationState.load``, or ``.perturbed(...)``);
            it is not changed (the simulation works on copies).
        aero
            An aerodynamics model to use instead of the case's (same kind and mesh).

        Returns
        -------
        Simulation
            Ready to :meth:`run` to the end of the case.

        Raises
        ------
        papilio.errors.ConfigError
            If ``state`` was saved for a case that differs in anything but the number of
            flaps and the labels, or by another papilio version (the message names the
            differing keys).
        """
        sim = cls(case, aero=aero)
        state.check_case(case, sim.aero)
        sim.restore(state)
        return sim

    def restore(self, state: SimulationState) -> None:
        """Continue from ``state`` (saved from this case: see :meth:`from_state`, which
        checks that), through the public ``restore()`` of the step loop and of the
        aerodynamics model.

        Parameters
        ----------
        state : papilio.simulate.checkpoint.SimulationState
            The saved state.
        """
        self.aero.restore(state.aero)
        self.loop.restore(state.loop)
        self.wall_s = float(state.meta.get("wall_s", 0.0))
        if self.controller is not None and "control" in state.meta:
            self.controller.restore(state.meta["control"], self)

    def attributes(self) -> dict[str, Any]:
        """Global attributes of the results dataset.

        Returns
        -------
        dict
            Attribute name to value.
        """
        c = self.case
        nd = dimensionless(c)
        return {
            "case": c.name, "mode": c.mode, "preset": c.preset, "source": c.source,
            "aerodynamics": c.aerodynamics.model.replace("_", "-"),
            "wake": c.aerodynamics.wake if c.aerodynamics.model == "vlm" else "none",
            "leading_edge": c.aerodynamics.leading_edge if c.aerodynamics.model == "vlm"
            else "none",
            "n_chord": c.aerodynamics.n_chord, "n_span": c.aerodynamics.n_span,
            "period_s": c.period, "flaps": c.time.flaps, "dt_s": c.dt,
            "steps_per_flap": c.time.steps_per_flap, "integrator": c.time.integrator,
            "prescribed_flaps_before_release": self.lead_flaps,
            "release_time_s": self.release_time if c.mode == "free_flight" else math.nan,
            "flight_speed_m_s": c.flow.speed, "density_kg_m3": c.flow.density,
            "gravity_m_s2": c.flow.gravity,
            "weight_N": c.butterfly.total_mass * c.flow.gravity,
            "St": nd["St"], "Re": nd["Re"], "k": nd["k"], "Fr": nd["Fr"],
            "thorax_trajectory": c.thorax_law,
            "coupling": "explicit: aerodynamic loads once per step at the step's start state",
            "added_mass_stabilization": int(self.loop.added_mass is not None),
            # the whole validated case (canonical JSON, floats exact; see case_tree)
            "case_json": case_json(c),
        }

    def _trailing_edge_first(self) -> dict[str, Any]:
        """Summary keys of :mod:`papilio.simulate.validity` (vortex-lattice runs), and a
        :class:`~papilio.simulate.validity.TrailingEdgeFirstWarning` the first time a
        sustained stretch is found."""
        if self.case.aerodynamics.model != "vlm" or not hasattr(self.aero, "surfaces"):
            return {}
        records = self.loop.records
        new = records[len(self._reversed_te):]
        if new:
            grids = [np.asarray(sf.nodes) for sf in self.aero.surfaces]
            frac = reversed_trailing_edge(self.system, [(r.q, r.qd) for r in new], grids,
                                          WING_BODIES[:len(grids)],
                                          np.array([self.case.flow.speed, 0.0, 0.0]))
            self._reversed_te.extend(frac)
        if not records:
            return {}
        t = np.array([r.t for r in records])
        frac = np.array(self._reversed_te)
        T = self.case.period
        onset = trailing_edge_first_onset(t, frac, T)
        last = t >= t[-1] - T * (1 - 1e-9)
        reversed_last = np.any(frac[last] > REVERSED_NODE_FRACTION, axis=1)
        if onset is not None and not self._warned_te_first:
            self._warned_te_first = True
            warnings.warn(f"from t = {onset:.4g} s a wing moves trailing edge first (the air "
                          "reaches more than half its trailing edge from behind): the panel "
                          "method's Kutta condition does not hold there and the loads are "
                          "outside its validity (papilio.simulate.validity)",
                          TrailingEdgeFirstWarning, stacklevel=3)
        return {"trailing_edge_first_from_s": onset,
                "trailing_edge_first_fraction": float(np.mean(reversed_last))}

    def abdomen_gravity_torque(self) -> float | None:
        """Mean nose-up torque of the abdomen's weight about the thorax COM.

        Returns
        -------
        float or None
            [N m], over the last complete flap of the kept samples (None before a flap has
            run).
        """
        records = self.loop.records
        T = self.case.period
        if not records or records[-1].t - records[0].t < T * (1 - 1e-9):
            return None
        b = self.case.butterfly
        offset = np.array([-b.abdomen_shape.semi_length, 0.0, 0.0])
        torques = []
        for r in records:
            if r.t < records[-1].t - T * (1 - 1e-9):
                continue
            st = self.system.body_states(r.q, r.qd, frame="lab")
            com = st["abdomen"].position + st["abdomen"].rotation @ offset
            # weight -m g y_lab at the abdomen's COM; nose-up is -M_z (lab)
            torques.append(b.body("abdomen").mass * self.case.flow.gravity
                           * (com[0] - st["thorax"].position[0]))
        return float(np.mean(torques))

    def result(self, diverged: float | None = None) -> RunResult:
        """Dataset and summary of what has run so far.

        Parameters
        ----------
        diverged : float, optional
            Time [s] of a divergence, recorded in the attributes.

        Returns
        -------
        RunResult
            The dataset and summary.
        """
        attrs = self.attributes()
        if diverged is not None:
            attrs["diverged_at_s"] = float(diverged)
        ds = build_dataset(self.loop.records, self.system, attrs,
                           tethered=self.case.mode == "tethered")
        # the summary from every step; results.nc keeps every record_every-th (and the last)
        summary = summarize(ds, self.case, wall_s=self.wall_s,
                            abdomen_gravity_torque=self.abdomen_gravity_torque())
        summary["intersections"] = [r.message() for r in self.intersections]
        summary.update(self._trailing_edge_first())
        if self.controller is not None:
            summary.update({f"control_{k}": v for k, v in self.controller.summary().items()})
        if diverged is not None:
            summary["diverged_at_s"] = float(diverged)
        return RunResult(thin(ds, self.case.record_every), summary)


def thin(ds: xr.Dataset, every: int) -> xr.Dataset:
    """Every ``every``-th sample of ``ds`` from the first, and always the last one.

    Parameters
    ----------
    ds : xarray.Dataset
        Results with a ``time`` dimension.
    every : int
        Keep one sample in this many (1: all).

    Returns
    -------
    xarray.Dataset
        The thinned results.
    """
    n = ds.sizes["time"]
    if every <= 1 or n == 0:
        return ds
    keep = np.unique(np.append(np.arange(0, n, every), n - 1))
    return ds.isel(time=keep)


#: The thorax coordinates a longitudinal free flight frees (``free_flight.longitudinal``):
#: x_t, y_t and the pitch phi_t2.
LONGITUDINAL_FREE_COORDINATES: tuple[int, ...] = (0, 1, 4)


def mode_coordinates(case: Case) -> tuple[int, ...]:
    """The coordinates the case's mode frees: :data:`FREE_COORDINATES`, or for a free flight
    with ``free_flight.longitudinal`` only :data:`LONGITUDINAL_FREE_COORDINATES` (the lateral
    ones, z_t, roll and yaw, then stay on their prescribed values: zero for a symmetric
    stroke).

    Parameters
    ----------
    case
        The case.

    Returns
    -------
    tuple of int
        Coordinate indices (Yokoyama et al. 2013 order).
    """
    if case.mode == "free_flight" and case.free_flight.longitudinal:
        return LONGITUDINAL_FREE_COORDINATES
    return tuple(FREE_COORDINATES[case.mode])


def mirror_symmetric(case: Case) -> bool:
    """Whether a case's vortex lattice computes the right wing only and mirrors it.

    ``aerodynamics.symmetry = "auto"`` (default) uses the mirror where the flight is
    mirror-symmetric *by construction*: the wings' joint angles are symmetric (every
    kinematics law of papilio is), the thorax moves in the sagittal plane and no free
    coordinate can leave it: tethered and prescribed flights, and free flights with
    ``free_flight.longitudinal = true``, all with prescribed feathering (passive feathering
    frees each wing's own torsion, whose antisymmetric motion the mirror would hide). A free
    flight with all six thorax coordinates free is never mirrored automatically, even where
    it starts symmetric: its lateral motion grows from asymmetries that the mirror would
    remove. Should a mirrored run's wings nevertheless stop being mirror images (a
    controller, a restored state), the model computes both wings from then on. ``"mirror"``
    asks for the mirror in any tethered, prescribed or longitudinal free flight (passive
    feathering included) and stops the run with a ConfigError at a step whose wings are not
    mirror images; ``"none"`` never mirrors.

    Parameters
    ----------
    case
        The case.

    Returns
    -------
    bool
        True where the vortex lattice is to use the mirror symmetry.

    Raises
    ------
    ConfigError
        ``symmetry = "mirror"`` for a flight whose lateral coordinates are free.
    """
    a = case.aerodynamics
    if a.model != "vlm" or a.symmetry == "none":
        return False
    sagittal = case.mode in ("tethered", "prescribed") or (
        case.mode == "free_flight" and case.free_flight.longitudinal)
    if a.symmetry == "mirror":
        if not sagittal:
            raise ConfigError(
                f"aerodynamics.symmetry = 'mirror': mode = {case.mode!r} frees the lateral "
                "motion (only tethered, prescribed and free_flight.longitudinal = true flights "
                "are mirror-symmetric)"
            )
        return True
    return sagittal and not case.wings.passive


def free_coordinates(case: Case) -> tuple[int, ...]:
    """The free coordinates of a case's run (after a lead-in): the mode's
    (:func:`mode_coordinates`), then the feathering angles when
    ``wings.feathering = "passive"`` (also during a lead-in).

    Parameters
    ----------
    case
        The case.

    Returns
    -------
    tuple of int
        Coordinate indices (Yokoyama et al. 2013 order).
    """
    extra = FEATHERING_COORDINATES if case.wings.passive else ()
    return mode_coordinates(case) + tuple(extra)


def run_case(case: Case, progress: Progress | None = None) -> RunResult:
    """Build and run a case (see :class:`Simulation` for hooks and the aerodynamics model).

    Parameters
    ----------
    case : papilio.io.case.Case
        The validated case.
    progress : callable, optional
        ``progress(flap, n_flaps, t)`` after each completed flap.

    Returns
    -------
    RunResult
        The dataset and summary.
    """
    return Simulation(case).run(progress)


def dimensionless(case: Case) -> dict[str, float]:
    """Yokoyama et al. 2013's St, Re, k, Fr of the case (St, k NaN without a flight speed).

    Parameters
    ----------
    case : papilio.io.case.Case
        The case.

    Returns
    -------
    dict
        ``{"St", "Re", "k", "Fr"}``.
    """
    kin, b = case.kinematics, case.butterfly
    u0 = case.flow.speed
    if u0 > 0:
        nd = nondimensional_numbers(kin, b, u0, case.flow.kinematic_viscosity,
                                    case.flow.gravity or STANDARD_GRAVITY_M_S2)
        return {"St": nd.strouhal, "Re": nd.reynolds, "k": nd.reduced_frequency,
                "Fr": nd.froude}
    fk = kin.joint_kinematics()
    c1, f, y = fk.beta.amplitudes[0], fk.frequency, b.wing_tip_length
    g = case.flow.gravity or STANDARD_GRAVITY_M_S2
    return {"St": math.nan, "Re": reynolds_number(c1, f, y, case.flow.kinematic_viscosity),
            "k": math.nan, "Fr": froude_number(c1, f, y, g)}


def last_flap(ds: xr.Dataset, period: float) -> xr.Dataset:
    """The samples of the last complete flap ``[t_end - T, t_end)`` (uniform samples).

    Parameters
    ----------
    ds : xarray.Dataset
        Results.
    period : float
        Flapping period ``T`` [s].

    Returns
    -------
    xarray.Dataset
        The selected samples (all of them if the run is shorter than a flap).
    """
    t = ds["time"].values
    if t.size == 0:
        return ds
    eps = 1e-9 * period
    t_end = t[-1]
    if t_end - t[0] < period - eps:
        return ds.isel(time=slice(0, max(1, t.size - 1)))
    mask = (t >= t_end - period - eps) & (t < t_end - eps)
    return ds.isel(time=np.nonzero(mask)[0])


def _json_float(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def summarize(ds: xr.Dataset, case: Case, wall_s: float = 0.0,
              abdomen_gravity_torque: float | None = None) -> dict[str, Any]:
    """Scalars of a run.

    Always: ``mean_lift_N``, ``mean_drag_N``, ``mean_pitching_moment_Nm`` (aerodynamic, about
    the thorax COM, nose-up positive, over the last complete flap), ``weight_N``, ``St``,
    ``Re``, ``k``, ``Fr``, mean powers, ``wall_s``. Tethered: the sensor's mean upward and
    streamwise force, torque, and the phase ``t/T`` of the peak upward force. Free flight:
    ``thorax_pitch_start_rad`` (at the release), ``thorax_pitch_end_rad``, the pitch at the end
    of each free flap, ``thorax_dx_m`` (streamwise, lab x) and ``thorax_dy_m`` (vertical, lab
    y: Senda et al. 2012's z) from the release to the end. Load roughness
    (:mod:`papilio.simulate.roughness`): ``lift_roughness``, ``lift_residual_max``,
    ``pitching_moment_roughness`` and ``abdomen_gravity_torque_Nm`` (given by the caller).

    Parameters
    ----------
    ds : xarray.Dataset
        The results.
    case : papilio.io.case.Case
        The case that produced them.
    wall_s : float
        Wall-clock time of the run [s].
    abdomen_gravity_torque : float or None
        The abdomen's mean gravity torque about the thorax COM [N m], for the roughness of
        the pitching moment (None: not known).

    Returns
    -------
    dict
        Name to value (JSON-friendly; NaN where undefined).
    """
    T = case.period
    lf = last_flap(ds, T)
    nd = dimensionless(case)
    out: dict[str, Any] = {
        "case": case.name, "mode": case.mode,
        "aerodynamics": ds.attrs.get("aerodynamics"), "wake": ds.attrs.get("wake"),
        "leading_edge": ds.attrs.get("leading_edge"),
        "period_s": T, "dt_s": case.dt, "flaps": case.time.flaps,
        "t_end_s": float(ds["time"].values[-1]) if ds.sizes["time"] else 0.0,
        "mean_lift_N": float(lf["lift"].mean()) if lf.sizes["time"] else math.nan,
        "mean_drag_N": float(lf["drag"].mean()) if lf.sizes["time"] else math.nan,
        "mean_pitching_moment_Nm": float(lf["pitching_moment"].mean())
        if lf.sizes["time"] else math.nan,
        "weight_N": case.butterfly.total_mass * case.flow.gravity,
        "St": nd["St"], "Re": nd["Re"], "k": nd["k"], "Fr": nd["Fr"],
        "mean_power_air_W": float(lf["power_air"].mean()) if lf.sizes["time"] else math.nan,
        "mean_power_1_W": float(lf["power_1"].mean()) if lf.sizes["time"] else math.nan,
        "mean_power_2_W": float(lf["power_2"].mean()) if lf.sizes["time"] else math.nan,
    }
    out["lift_to_weight"] = out["mean_lift_N"] / out["weight_N"] if out["weight_N"] else math.nan
    out.update(roughness_summary(lf, T, out["weight_N"], abdomen_gravity_torque))
    if case.mode == "tethered" and lf.sizes["time"]:
        up = lf["sensor_force"].sel(axis="y").values
        t = lf["time"].values
        out["mean_upward_force_N"] = float(up.mean())
        out["mean_streamwise_force_N"] = float(lf["sensor_force"].sel(axis="x").mean())
        out["mean_sensor_torque_Nm"] = float(lf["sensor_torque"].mean())
        out["peak_upward_force_N"] = float(up.max())
        out["peak_upward_force_phase"] = float(np.mod(t[int(np.argmax(up))] / T, 1.0))
        lift = lf["lift"].values
        out["peak_lift_phase"] = float(np.mod(t[int(np.argmax(lift))] / T, 1.0))
    if case.mode in ("free_flight", "attitude_prescribed") and ds.sizes["time"]:
        t = ds["time"].values
        release = case.free_flight.release_phase * T
        i0 = int(np.argmin(np.abs(t - release))) if case.mode == "free_flight" else 0
        q = generalized(ds, "q").values
        out["thorax_pitch_start_rad"] = float(q[i0, 4])
        out["thorax_pitch_end_rad"] = float(q[-1, 4])
        out["thorax_dx_m"] = float(q[-1, 0] - q[i0, 0])
        out["thorax_dy_m"] = float(q[-1, 1] - q[i0, 1])
        ends = []
        for k in range(1, case.time.flaps + 1):
            j = np.nonzero(np.abs(t - (t[i0] + k * T)) < 1e-6 * T)[0]
            if j.size:
                ends.append(float(q[j[0], 4]))
        out["thorax_pitch_flap_ends_rad"] = ends
        qd_end = ds["qd_translation"].values[-1]
        out["thorax_vx_end_m_s"] = float(qd_end[0])
        out["thorax_vy_end_m_s"] = float(qd_end[1])
    out["wall_s"] = float(wall_s)
    return {k: (_json_float(x) if isinstance(x, float) else x) for k, x in out.items()}
