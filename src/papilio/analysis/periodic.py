"""The once-per-period map of a free flight and its periodic orbits (Senda et al. 2012, Sec. 5).

Senda et al. 2012 (Sec. 5.1) call a flight periodic when "all other than x in the state vector
after a flapping period T agree with the initial value". Here the state of that definition is
the longitudinal **body state** of the thorax in the lab axes (x downstream, y up):

============  ==========  =====================================================
name          unit        Yokoyama et al. 2013 coordinate
============  ==========  =====================================================
y_t           m           ``q[1]``: height of the thorax COM (Senda's z)
theta_t       rad         ``q[4]``: thorax pitch, nose-up positive
xdot_t        m/s         ``qd[0]``
ydot_t        m/s         ``qd[1]``
thetadot_t    rad/s       ``qd[4]``
============  ==========  =====================================================

``x_t`` is cyclic (nothing depends on it; it is left out). A symmetric flight keeps the lateral
coordinates at zero, so they are not part of the state. With ``[wings] feathering =
"passive"`` the feathering angle of the right wing and its rate (``theta_w``, ``thetadot_w``;
the left wing mirrors it) are two more states.

The map and the wake
--------------------
:class:`PeriodMap` flies one period of the full model -- multibody dynamics with the case's
aerodynamics, the vortex lattice's wake included -- from a **base state**, a saved
:class:`papilio.simulate.SimulationState` at the start of a flap (after the prescribed lead-in,
or after periods of the orbit itself), in which only the body state ``x`` and the joint
parameters ``p`` are replaced: the wake, the lattice's memory, the integrator's and the
added-mass stabilization's histories are those of the base state. So ``f(x, p)`` is the
body-state part of the true once-per-period map (whose state also holds the wake); the wake's
own response to a perturbation within the period is included, a perturbation of the wake at
the period's start is not. :func:`papilio.analysis.trim.find_periodic_orbit` therefore
re-bases the map on the orbit's own end state a few times (``wake_updates``) so that the wake
it starts from is the wake the orbit makes, and the orbit is checked over several periods.

Details of the replacement (``PeriodMap.state_at``): the joint angles and rates take the
values of the new kinematics at the base time (they are prescribed); the aerodynamic loads of
that instant are held, as in :meth:`papilio.simulate.SimulationState.perturbed`; the velocity
history of the added-mass stabilization is kept as it was, so that its ``qdd*`` and the
lattice's circulation rate see the same velocity jump on the next step and cancel (no
spurious impulse of the air's added mass).

Parameters
----------
``p`` is any subset of :meth:`papilio.kinematics.FourierJointKinematics.parameter_names`
(``"beta.C0"``, ``"theta_a.C1"``, ``"eta.phi2"``, ... [rad]); the others keep the case's
values.

Python API (also what the sampled-data controller uses)::

    from papilio.analysis.periodic import PeriodMap, PeriodicOrbit
    orbit = PeriodicOrbit.load("cases/yokoyama2013_periodic")      # or trim(...)
    pmap = orbit.period_map(parameters=["beta.C0", "theta_a.C0"])
    x1 = pmap(orbit.x0 + dx, pmap.p0 + dp)                         # once-per-period map
    flight = pmap.fly(x, p, periods=3, trajectory=True)            # end state, energy, samples
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from papilio.errors import ConfigError, DivergenceError
from papilio.simulate.checkpoint import SimulationState, case_identity
from papilio.simulate.intersection import SAGITTAL_PLANE
from papilio.simulate.motion import PrescribedMotion

if TYPE_CHECKING:
    from papilio.io.case import Case
    from papilio.simulate import Simulation

FloatArray = NDArray[np.float64]

#: The longitudinal body state of the periodicity definition (module docstring).
BODY_STATE_NAMES: tuple[str, ...] = ("y_t", "theta_t", "xdot_t", "ydot_t", "thetadot_t")
#: Units of :data:`BODY_STATE_NAMES`.
BODY_STATE_UNITS: tuple[str, ...] = ("m", "rad", "m/s", "m/s", "rad/s")
#: Where each body state lives: (``"q"`` or ``"qd"``, Yokoyama et al. 2013 coordinate index).
_BODY_SLOTS: tuple[tuple[str, int], ...] = (("q", 1), ("q", 4), ("qd", 0), ("qd", 1),
                                            ("qd", 4))
#: Passive feathering: the right wing's feathering angle ``theta = q[14]`` and its rate.
FEATHERING_STATE_NAMES: tuple[str, ...] = ("theta_w", "thetadot_w")
_FEATHERING_SLOTS: tuple[tuple[str, int], ...] = (("q", 14), ("qd", 14))
#: Left-wing feathering coordinate, ``q[11] = -theta`` (Yokoyama et al. 2013: phi_wl3 = -theta).
_LEFT_FEATHERING = 11
#: Scales of the states [same units]: the periodicity tolerances of the shipped orbits
#: (|d y| <= 0.5 mm, |d theta_t| <= 0.01 rad, |d xdot|, |d ydot| <= 0.016 m/s,
#: |d thetadot_t| <= 0.5 rad/s); feathering 0.01 rad, 0.5 rad/s. Residuals and steps are
#: measured in these units.
STATE_SCALES: dict[str, float] = {"y_t": 5e-4, "theta_t": 0.01, "xdot_t": 0.016,
                                  "ydot_t": 0.016, "thetadot_t": 0.5, "theta_w": 0.01,
                                  "thetadot_w": 0.5}


def state_names_for(case: Case) -> tuple[str, ...]:
    """The body-state names of a case's free flight (feathering states when passive).

    Parameters
    ----------
    case : papilio.simulate.config.Case
        A free-flight case.

    Returns
    -------
    tuple of str
        The state names.
    """
    return BODY_STATE_NAMES + (FEATHERING_STATE_NAMES if _passive(case) else ())


def _passive(case: Case) -> bool:
    return case.wings.passive


def _slots(names: Sequence[str]) -> list[tuple[str, int]]:
    table = dict(zip(BODY_STATE_NAMES + FEATHERING_STATE_NAMES,
                     _BODY_SLOTS + _FEATHERING_SLOTS, strict=True))
    return [table[n] for n in names]


def body_state(q: ArrayLike, qd: ArrayLike, names: Sequence[str] = BODY_STATE_NAMES
               ) -> FloatArray:
    """The body state ``names`` (module docstring) of Yokoyama et al. 2013's ``q``, ``qd`` (15,).

    Parameters
    ----------
    q, qd : array_like
        (15,) coordinates [m, rad] and rates [m/s, rad/s].
    names : sequence of str
        The body states wanted.

    Returns
    -------
    numpy.ndarray
        One value per name [m, rad, m/s, rad/s].
    """
    src = {"q": np.asarray(q, dtype=float), "qd": np.asarray(qd, dtype=float)}
    return np.array([src[k][i] for k, i in _slots(names)])


@dataclass
class Flight:
    """One flight of :meth:`PeriodMap.fly`.

    Attributes
    ----------
    state
        Body state at the end (``PeriodMap.state_names``).
    q, qd
        (15,) coordinates and rates at the end (lab frame, Yokoyama et al. 2013 order).
    energy_loss
        ``W_joints - (E_end - E_start)`` [J]: the work of the joint actuators minus the gain
        of mechanical energy (kinetic + gravity + springs) over the flight: the energy given
        to the air (and to the feathering dampers). See :func:`energy_loss`.
    time
        Time [s] at the end.
    times, states
        With ``trajectory=True``: (n,) times [s] and (n, m) body states of every step from
        the start (else empty).
    x_t
        (n,) streamwise thorax positions [m] with ``trajectory`` (else empty).
    diverged
        None, or the message of the divergence (the run left the case's limits; ``state`` is
        then the last good instant).
    cpu_s
        CPU time [s] of the process that flew it (the trim's CPU-time account).
    clearance
        With passive wings and a vortex lattice (:attr:`PeriodMap.flown_clearance`): the
        smallest signed distance [m] of the wings' nodes from the thorax's sagittal plane
        over the flight, from the flown coordinates (:func:`sagittal_clearance_at`); ``inf``
        otherwise.
    """

    state: FloatArray
    q: FloatArray
    qd: FloatArray
    energy_loss: float
    time: float
    times: FloatArray = field(default_factory=lambda: np.empty(0))
    states: FloatArray = field(default_factory=lambda: np.empty((0, 0)))
    x_t: FloatArray = field(default_factory=lambda: np.empty(0))
    diverged: str | None = None
    cpu_s: float = 0.0
    clearance: float = float("inf")


def energy_loss(sim: Simulation, samples: Sequence[Any]) -> float:
    """Energy given away over a flight: ``sum_j int tau_j dtheta_j - (E_f - E_s)`` [J].

    Senda et al. 2012's eq. (2) second term, with the sign that makes it a loss: ``tau_j`` the
    torque of joint ``j`` (the actuators' ``tau_cont``, plus the feathering spring-damper's
    ``tau_extra`` with passive wings, Senda et al.'s PD-controlled torsion; the thorax has
    none in free flight), ``E = T + V`` the kinetic and gravitational energy. The joint work
    is integrated with the trapezoidal rule over the step records ``samples``.

    Parameters
    ----------
    sim
        The simulation (its system gives the energies; its loop's extra forces the springs).
    samples
        The step records of the flight, first and last instant included.

    Returns
    -------
    float
        The loss [J].
    """
    if len(samples) < 2:
        return 0.0
    t = np.array([r.t for r in samples])
    power = np.array([float(np.dot(r.tau_cont + r.tau_extra, r.qd)) for r in samples])
    work = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))

    def energy(r: Any) -> float:
        return float(sim.system.kinetic_energy(r.q, r.qd) + sim.system.potential_energy(r.q))

    return work - (energy(samples[-1]) - energy(samples[0]))


def sagittal_clearance_at(system: Any, grids: Sequence[tuple[str, FloatArray]],
                          q: FloatArray, qd: FloatArray) -> float:
    """Signed distance [m] of the wings' nodes from the thorax's sagittal plane at one instant.

    Positive while every node of each wing stays on its own joint's side, negative by how far
    the deepest node passes the plane (:func:`papilio.simulate.intersection.sagittal_crossing`
    without its touching tolerance).

    Parameters
    ----------
    system
        The multibody system (``body_states(q, qd, frame)``).
    grids
        ``(wing body name, (N, 3) nodes in the wing frame [m])`` of each wing.
    q, qd
        (15,) coordinates and rates (Yokoyama et al. 2013 order).

    Returns
    -------
    float
        The clearance [m].
    """
    states = system.body_states(q, qd, frame="lab")
    mid = states["thorax"]
    lateral = mid.rotation[:, 1]
    worst = float("inf")
    for name, nodes in grids:
        st = states[name]
        placed = st.position + nodes @ st.rotation.T
        side = float(np.sign((st.position - mid.position) @ lateral))
        worst = min(worst, float((side * ((placed - mid.position) @ lateral)).min()))
    return worst


def _wing_grids(sim: Simulation) -> list[tuple[str, FloatArray]]:
    """``(wing body, (N, 3) nodes in the wing frame [m])`` of a lattice simulation's wings."""
    from papilio.simulate.runs import WING_BODIES

    return [(n, np.asarray(sf.nodes).reshape(-1, 3))
            for n, sf in zip(WING_BODIES, sim.aero.surfaces, strict=False)]


class PeriodMap:
    """The once-per-period map ``x_{k+1} = f(x_k, p)`` of a free flight about a base state.

    Parameters
    ----------
    case
        The free-flight case (its kinematics give the nominal parameters).
    base
        The saved state every flight starts from (module docstring: what is kept and what
        is replaced); at the end of a whole flap of the free flight.
    parameters
        Names of the joint Fourier parameters in ``p`` (subset of
        ``case.kinematics.parameter_names()``; may be empty).

    Attributes
    ----------
    state_names
        Names of the body state ``x``.
    parameter_names
        Names of ``p``.
    x0
        The base state's body state.
    p0
        The case's values of the parameters [rad].
    period
        ``T`` [s].
    gauge_states
        States the orbit search keeps at the base values (``y_t``: translation invariance,
        see :mod:`papilio.analysis.trim`).
    """

    gauge_states: tuple[str, ...] = ("y_t",)

    def __init__(self, case: Case, base: SimulationState, parameters: Sequence[str] = ()
                 ) -> None:
        if case.mode != "free_flight":
            raise ConfigError(f"mode = {case.mode!r}: the periodic-orbit tools need a "
                              "'free_flight' case")
        kin = case.kinematics
        if not hasattr(kin, "pack"):
            raise ConfigError("animal.kinematics: the periodic-orbit tools need Fourier joint "
                              "kinematics (law = 'fourier')")
        names = kin.parameter_names()
        bad = [p for p in parameters if p not in names]
        if bad:
            raise ConfigError(f"parameters {bad}: not Fourier parameters of the joints; "
                              f"choose from {names}")
        if tuple(base.loop.free) == ():
            raise ConfigError("base state: the thorax is not free (save it after the release)")
        self.case = replace(case, record_every=1)  # every step: the energy integral
        self._record_every = case.record_every  # of the case the states are saved for
        self.base = base
        self.parameter_names: tuple[str, ...] = tuple(parameters)
        self.state_names: tuple[str, ...] = state_names_for(case)
        self._all_names = names
        self._nominal = kin.pack()
        self._index = [names.index(p) for p in self.parameter_names]
        self.p0 = self._nominal[self._index].copy()
        self.x0 = body_state(base.q, base.qd, self.state_names)
        self.period = case.period
        self.scales = np.array([STATE_SCALES[n] for n in self.state_names])

    # ------------------------------------------------------------------ construction
    def kinematics(self, p: ArrayLike) -> Any:
        """The joint kinematics with the parameters ``p`` [rad].

        Parameters
        ----------
        p : array_like
            Parameters [rad].

        Returns
        -------
        papilio.kinematics.FourierJointKinematics
            The kinematics.
        """
        vec = self._nominal.copy()
        vec[self._index] = np.asarray(p, dtype=float)
        return self.case.kinematics.unpack(vec)

    def case_for(self, p: ArrayLike) -> Case:
        """The case flown with the parameters ``p`` (its kinematics replaced).

        Parameters
        ----------
        p : array_like
            Parameters [rad].

        Returns
        -------
        papilio.simulate.config.Case
            The case.
        """
        return replace(self.case, kinematics=self.kinematics(p))

    def state_at(self, x: ArrayLike, p: ArrayLike) -> SimulationState:
        """The base state with body state ``x`` and parameters ``p`` (module docstring).

        Its ``case`` identity is that of :meth:`case_for` ``(p)``, so that
        ``Simulation.from_state(pmap.case_for(p), pmap.state_at(x, p))`` continues it.

        Parameters
        ----------
        x : array_like
            Body state (state units).
        p : array_like
            Parameters [rad].

        Returns
        -------
        papilio.simulate.SimulationState
            The state.
        """
        x = np.asarray(x, dtype=float)
        if x.shape != (len(self.state_names),):
            raise ValueError(f"x: shape {x.shape}, expected ({len(self.state_names)},) for "
                             f"{self.state_names}")
        case = self.case_for(p)
        identity = case_identity(replace(case, record_every=self._record_every))
        lp = self.base.loop
        q, qd = lp.q.copy(), lp.qd.copy()
        qm, qdm, _ = PrescribedMotion(case.kinematics, case.thorax).evaluate(lp.t)
        q[6:], qd[6:] = qm[6:], qdm[6:]  # the joints follow the new kinematics
        src = {"q": q, "qd": qd}
        for (k, i), value in zip(_slots(self.state_names), x, strict=True):
            src[k][i] = value
        if "theta_w" in self.state_names:  # the left wing mirrors the right (symmetric)
            q[_LEFT_FEATHERING], qd[_LEFT_FEATHERING] = -q[14], -qd[14]
        loop = replace(lp, q=q, qd=qd, stale=True, records=[lp.current],
                       qd_history=[(t, v.copy()) for t, v in lp.qd_history])
        meta = {k: v for k, v in self.base.meta.items() if k != "perturbed"}
        return SimulationState(loop=loop, aero=self.base.aero, aero_model=self.base.aero_model,
                               case=identity, meta=meta)

    def crossings(self, p: ArrayLike) -> list[str]:
        """Where the joint kinematics ``p`` make the plates cross (empty: they do not).

        The check of every vortex-lattice run (:mod:`papilio.simulate.intersection`: the two
        wings through each other or past the thorax's sagittal plane, a wing into the
        abdomen or the thorax), over one period of the joint motion; it depends on ``p``
        only. Empty for the aerodynamics models whose wings do not see each other
        (quasi-steady). With passive wings (:attr:`flown_clearance`) only a wing into a body
        counts (the kinematics' feathering is the spring's target, not the flown angle): the
        wings' clearance from each other is the flight's (:attr:`Flight.clearance`).

        Parameters
        ----------
        p : array_like
            Parameters [rad].

        Returns
        -------
        list of str
            One message per crossing pair.
        """
        import warnings

        from papilio.simulate import Simulation
        from papilio.simulate.runs import WING_BODIES

        case = self.case_for(p)
        case = replace(case, free_flight=replace(case.free_flight, initial_state=None),
                       aerodynamics=replace(case.aerodynamics, intersections="warn"))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            found = Simulation(case).kinematic_intersections()
        if self.flown_clearance:
            found = [r for r in found if r.pair[1] not in WING_BODIES + (SAGITTAL_PLANE,)]
        return [r.message() for r in found]

    def sagittal_clearance(self, p: ArrayLike, samples: int | None = None) -> float:
        """Smallest distance [m] of the wings' nodes from the thorax's sagittal plane.

        Over one period of the joint motion ``p`` (sampled at the case's step), signed:
        positive while every node of each wing stays on its own joint's side, negative by how
        far the deepest node passes it (:func:`papilio.simulate.intersection.sagittal_crossing`
        without its touching tolerance). For this bilaterally symmetric flight a wing past the
        plane is inside its mirror image, the other wing, so this one continuous number
        measures how near the wings are to crossing; the orbit search keeps it above a margin
        (:mod:`papilio.analysis.trim`, "Crossing wings"). ``+inf`` without a lattice (the
        quasi-steady strips do not see each other).

        Parameters
        ----------
        p : array_like
            Parameters [rad].
        samples : int, optional
            Instants per period (default the case's steps per flap).

        Returns
        -------
        float
            The clearance [m].
        """
        import warnings

        from papilio.simulate import Simulation

        if self.case.aerodynamics.model != "vlm":
            return float("inf")
        case = self.case_for(p)
        case = replace(case, free_flight=replace(case.free_flight, initial_state=None),
                       aerodynamics=replace(case.aerodynamics, intersections="ignore"))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sim = Simulation(case)
        grids = _wing_grids(sim)
        n = int(samples or case.time.steps_per_flap)
        worst = float("inf")
        for t in self.period * np.arange(n) / n:
            q, qd, _ = sim.motion.evaluate(float(t))
            worst = min(worst, sagittal_clearance_at(sim.system, grids, q, qd))
        return worst

    @property
    def flown_clearance(self) -> bool:
        """Whether the wings' clearance must come from the flight, not the kinematics.

        True with passive wings (``wings.feathering = "passive"``) and a vortex lattice: the
        feathering angle is then a free coordinate, the kinematics give only its spring's
        target, and a passive wing flown on a rigid orbit's kinematics twists through the
        other (individual B's lumped-vortex orbit: 1.3 mm past the sagittal plane, against
        +0.05 mm prescribed). Each flight then records its own clearance
        (:attr:`Flight.clearance`), which the orbit search constrains
        (:mod:`papilio.analysis.trim`, "Crossing wings").
        """
        return self.case.aerodynamics.model == "vlm" and self.case.wings.passive

    def simulation(self, x: ArrayLike, p: ArrayLike, periods: int = 1) -> Simulation:
        """A simulation restored at ``state_at(x, p)``, ready to fly ``periods`` periods.

        Parameters
        ----------
        x : array_like
            Body state (state units).
        p : array_like
            Parameters [rad].
        periods : int
            Periods it will fly.

        Returns
        -------
        papilio.simulate.Simulation
            The restored simulation.
        """
        from papilio.simulate import Simulation

        spf = self.case.time.steps_per_flap
        done = self.base.n_steps // spf
        case = self.case_for(p)
        case = replace(case, free_flight=replace(case.free_flight, initial_state=None),
                       time=replace(case.time, flaps=int(periods)))
        sim = Simulation(case)
        sim.lead_flaps = done  # what the base state has run counts as lead-in
        sim.restore(self.state_at(x, p))
        return sim

    # ------------------------------------------------------------------ flights
    def fly(self, x: ArrayLike, p: ArrayLike | None = None, periods: int = 1,
            trajectory: bool = False) -> Flight:
        """Fly ``periods`` periods from body state ``x`` with parameters ``p``.

        Parameters
        ----------
        x
            Body state at the start (``state_names``).
        p
            Parameter values (default :attr:`p0`).
        periods
            Number of periods.
        trajectory
            Keep the body state of every step (``Flight.times``, ``.states``, ``.x_t``).

        Returns
        -------
        Flight
            ``diverged`` set (and the state the last good one) when the flight left the
            case's limits (``free_flight.max_displacement_m``, ``max_attitude_deg``).
        """
        import time

        cpu = time.process_time()
        p = self.p0 if p is None else np.asarray(p, dtype=float)
        sim = self.simulation(x, p, periods)
        diverged = None
        try:
            sim.run()
        except DivergenceError as err:
            diverged = str(err)
        recs = sim.loop.records
        loss = energy_loss(sim, recs)
        clearance = float("inf")
        if self.flown_clearance:
            grids = _wing_grids(sim)
            clearance = min((sagittal_clearance_at(sim.system, grids, r.q, r.qd)
                             for r in recs), default=clearance)
        out = Flight(state=body_state(sim.loop.q, sim.loop.qd, self.state_names),
                     q=sim.loop.q.copy(), qd=sim.loop.qd.copy(), energy_loss=loss,
                     time=float(sim.loop.t), diverged=diverged,
                     cpu_s=time.process_time() - cpu, clearance=clearance)
        if trajectory:
            out.times = np.array([r.t for r in recs])
            out.states = np.array([body_state(r.q, r.qd, self.state_names) for r in recs])
            out.x_t = np.array([r.q[0] for r in recs])
        return out

    def __call__(self, x: ArrayLike, p: ArrayLike | None = None) -> FloatArray:
        """``f(x, p)``: the body state one period after ``x`` (divergence raises).

        Raises
        ------
        papilio.errors.DivergenceError
            If the flight leaves the case's limits within the period.
        """
        flight = self.fly(x, p)
        if flight.diverged:
            raise DivergenceError(flight.diverged)
        return flight.state

    def rebased(self, x: ArrayLike, p: ArrayLike, periods: int = 1) -> PeriodMap:
        """The map about the state reached after ``periods`` periods from ``(x, p)``.

        Its base is that end state (wake, memories and body state of the flight itself) and
        its case has the parameters ``p`` as the nominal values: the wake update of the
        orbit search (module docstring).

        Parameters
        ----------
        x : array_like
            Body state (state units).
        p : array_like
            Parameters [rad].
        periods : int
            Periods flown to the new base.

        Returns
        -------
        PeriodMap
            The re-based map.
        """
        sim = self.simulation(x, p, periods)
        sim.run()
        end = sim.state()
        end.loop.records = []
        return PeriodMap(replace(self.case_for(p), record_every=self._record_every), end,
                         self.parameter_names)


def periodicity_error(pmap: PeriodMap, x: ArrayLike, p: ArrayLike | None = None,
                      periods: int = 1) -> FloatArray:
    """``(x(kT) - x(0)) / scales`` for ``k = 1..periods`` flown on: (periods, m).

    The orbit check: a periodic orbit keeps every entry small (below 1 means within the
    tolerances of :data:`STATE_SCALES`) period after period, with the wake it makes.

    Parameters
    ----------
    pmap : PeriodMap
        The period map.
    x : array_like
        Start body state.
    p : array_like, optional
        Parameters (default ``pmap.p0``).
    periods : int
        Periods flown.

    Returns
    -------
    numpy.ndarray
        (periods, m) scaled errors.
    """
    p = pmap.p0 if p is None else np.asarray(p, dtype=float)
    fl = pmap.fly(x, p, periods=periods, trajectory=True)
    if fl.diverged:
        raise DivergenceError(fl.diverged)
    T, t0 = pmap.period, fl.times[0]
    out = []
    for k in range(1, periods + 1):
        j = int(np.argmin(np.abs(fl.times - (t0 + k * T))))
        out.append((fl.states[j] - np.asarray(x, dtype=float)) / pmap.scales)
    return np.array(out)


class _Stop(Exception):
    """Ends a run early from its ``on_flap`` hook."""


def release_state(case: Case) -> SimulationState:
    """The saved state where the free flight of ``case`` starts (its records dropped).

    The case's ``free_flight.initial_state`` when it has one, else the state at the release
    after the prescribed lead-in (``free_flight.prescribed_flaps``, wake included); the case's
    ``[perturbation]`` is not applied.

    Parameters
    ----------
    case : papilio.simulate.config.Case
        A free-flight case.

    Returns
    -------
    papilio.simulate.SimulationState
        The state at the release.
    """
    from papilio.simulate import Simulation

    if case.mode != "free_flight":
        raise ConfigError(f"mode = {case.mode!r}: the periodic-orbit tools need a "
                          "'free_flight' case")
    if case.free_flight.initial_state is not None:
        state = SimulationState.load(case.free_flight.initial_state)
        state.check_case(case, steps=False)
    else:
        lead = case.free_flight.prescribed_flaps
        if lead < 1:
            raise ConfigError("free_flight.prescribed_flaps = 0: the orbit search starts from the "
                              "state after a prescribed lead-in (>= 1 flap, the wake built up)")
        sim = Simulation(replace(case.with_flaps(1), perturbation=type(case.perturbation)()))
        captured: list[SimulationState] = []

        def grab(s: Simulation) -> None:
            if s.flaps_done == lead:
                captured.append(s.state())
                raise _Stop

        try:
            sim.run(on_flap=grab)
        except _Stop:
            pass
        state = captured[0]
    state = copy.deepcopy(state)
    state.loop.records = []
    return state


__all__ = [
    "BODY_STATE_NAMES",
    "BODY_STATE_UNITS",
    "FEATHERING_STATE_NAMES",
    "STATE_SCALES",
    "Flight",
    "PeriodMap",
    "body_state",
    "energy_loss",
    "periodicity_error",
    "release_state",
    "state_names_for",
]
