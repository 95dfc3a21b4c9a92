"""Periodic-orbit search of a free flight (Senda et al. 2012, Sec. 5.1, eq. 2).

Unknowns
--------
Senda et al. 2012 search "Fourier parameters and initial conditions", cut down "based on the
knowledge from the experiments and observation". Here:

* the initial body state except its height: ``theta_t, xdot_t, ydot_t, thetadot_t`` (and the
  feathering angle and rate with passive wings). The height ``y_t`` and ``x_t`` are gauges:
  uniform gravity in unbounded air makes the motion invariant under translations (the saved
  wake breaks that only weakly), so the periodicity error does not depend on them; they keep
  the base state's values.
* a reduced set of joint Fourier parameters, by default :data:`DEFAULT_PARAMETERS`: the mean
  flapping angle ``beta.C0`` (moves the stroke up/down: the mean lift and its moment arm),
  the flapping amplitude ``beta.C1`` (the force magnitude), the mean abdomen angle
  ``theta_a.C0`` (moves the centre of mass under the wings: the pitching balance, which
  Yokoyama et al. 2013 found decisive), the mean lead-lag angle ``eta.C0`` (moves the wings
  fore and aft; Yokoyama et al. 2013 found a smaller mean lead-lag more stable) and the mean
  feathering angle ``theta.C0`` (tilts the force: lift against thrust). The phases and the
  higher harmonics keep the observed kinematics (Senda et al. 2012: the animal keeps
  "similar smooth cosine curves"). With only the three means the quasi-steady search of
  individual B stalled in a local minimum of the residual (max ``|r|`` 22 after 15 iterations);
  with these five it converged.

With four free states and five parameters for five periodicity equations (``y_t``,
``theta_t``, ``xdot_t``, ``ydot_t``, ``thetadot_t`` must return after one period) the
solution set is a family: the least-squares solver returns the member next to the start,
and, with an energy weight ``R > 0``, a second phase moves along the family to minimize
Senda et al. 2012's cost ``J``.

Residual and cost
-----------------
``r_i = (x_i(T) - x_i(0)) / s_i`` with the scales ``s_i`` of
:data:`papilio.analysis.periodic.STATE_SCALES` (the periodicity tolerances: ``|r_i| <= 1`` is
periodic within them). Senda et al. 2012's eq. (2),

    ``J = sum_i Q_i (x_i(T) - x_i(0))^2 + R E_loss``,

with ``Q_i = w_i^2 / s_i^2`` (weights ``w_i``, default 1) and ``E_loss`` the energy given to
the air over the period (:func:`papilio.analysis.periodic.energy_loss`).

Solver
------
Phase 1: :func:`scipy.optimize.least_squares` (trust-region reflective) on the weighted
residual in scaled unknowns (state / ``s_i``, parameters / :data:`PARAMETER_SCALE`), within
bounds of +-0.35 rad on the parameters about the case's values; its Jacobian by forward
differences, one flight per column, flown in parallel by
:class:`papilio.analysis.flights.FlightPool` -- every iteration, or (``jacobian_refresh =
N``) every N-th with Broyden secant updates from the solver's flights in between. It stops
when ``max |r_i| <= tolerance``.
Phase 2 (``energy_weight > 0``): :func:`scipy.optimize.minimize` (SLSQP) of ``J`` subject to
``w r = 0`` (same Jacobians).

Crossing wings
--------------
With a vortex lattice the two wings must not pass through each other or the thorax's sagittal
plane (:mod:`papilio.simulate.intersection`: the loads are meaningless there), and the search
moves the stroke: individual B's lattice search raised the flapping angle until the wings
crossed at the top of the stroke. Two rules, both on the joint kinematics alone (no flight):

* a constraint residual: one more entry ``max(0, -c) / CLEARANCE_SCALE`` with ``c`` the wings'
  clearance from the thorax's sagittal plane over the period
  (:meth:`papilio.analysis.periodic.PeriodMap.sagittal_clearance`, continuous in the
  parameters; for this symmetric flight a wing past the plane is inside the other wing), so
  the solver slides along the boundary instead of stopping at it; convergence needs it
  within the tolerance too (a wing at most ``tolerance * 0.02 mm`` past the plane);
* a barrier: a point whose kinematics the run's own check reports crossing
  (:meth:`papilio.analysis.periodic.PeriodMap.crossings`: wings through each other, past the
  sagittal plane, into a body, beyond the touching tolerance) is not flown: its residual is
  :data:`CROSSING_PENALTY` in every state, which the trust-region solver rejects like any step
  that does not reduce the residual; a forward-difference column that would cross is taken
  backwards; Broyden updates skip such points.

So the orbit found never crosses (the start must not either). Why not parameter bounds: the
crossing depends on a combination (mean plus amplitude of the flapping angle, the lead-lag and
feathering), not on one parameter. With the barrier alone the search stalled on the boundary
(every step of the lumped-vortex search of B crossed, residual 9 for 9 iterations).
``avoid_crossing=False`` turns both off.

Passive wings (``wings.feathering = "passive"``) with a lattice: the feathering angle is flown,
not prescribed, so the kinematics cannot say where the wings go (individual B's lumped-vortex
orbit flown with passive wings: 1.3 mm past the sagittal plane, +0.05 mm with the prescribed
feathering). The constraint residual then takes ``c`` from each flight's own motion
(:attr:`papilio.analysis.periodic.Flight.clearance`; its row from the Jacobian's flights, over
the states too), and the barrier keeps only a wing into a body
(:meth:`~papilio.analysis.periodic.PeriodMap.crossings`): points that pass the plane are
flown, and the orbit found must clear it like any other.

Rough maps
----------
The free wake's once-per-period map of Parantica sita B (4 x 8 panels) is not smooth on the
scale of the forward-difference steps: along a line in the unknowns it wiggles by 0.5-1
periodicity tolerance over 0.3-0.5 scaled units (0.003-0.005 rad of the parameters), from the
free wake's roll-up (the rigid wake's map is linear there to 1e-3; docs/periodic.md, "The
free-wake orbit"). The trust-region solver then ends: its model, built from the
finite-difference slope, predicts a decrease that short steps on the wiggles do not give, the
radius shrinks to ``xtol`` and it stops. ``fd_step`` of 1-2 scaled units averages the slope
over the wiggles, and ``solver = "newton"`` takes damped Gauss-Newton steps (1, 1/2, 1/4 of
the minimum-norm step, the best kept) without shrinking a radius.

The wake
--------
Each flight starts from the map's base state (wake included; see
:mod:`papilio.analysis.periodic`). After phase 1 converges the map is re-based on the
orbit's own state one period later (``wake_updates`` times; default 2 with a vortex-lattice
wake that lives 2 periods, else 0) and phase 1 is repeated from the solution (its body state,
the gauges moved with the new base): the final orbit starts from a wake made by itself. A
stage that ends unconverged (``max_iterations``) is re-based too: a continuation on the wake
for searches whose start wake (the prescribed lead-in's) is far from the orbit's.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import least_squares, minimize

from papilio.analysis.flights import FlightPool
from papilio.analysis.periodic import Flight, PeriodMap, release_state
from papilio.errors import ConfigError

if TYPE_CHECKING:
    from papilio.io.case import Case
    from papilio.simulate.checkpoint import SimulationState

FloatArray = NDArray[np.float64]

#: Default trim parameters (module docstring).
DEFAULT_PARAMETERS: tuple[str, ...] = ("beta.C0", "beta.C1", "theta_a.C0", "eta.C0",
                                       "theta.C0")
#: Scale [rad] of the parameters in the solver's unknowns.
PARAMETER_SCALE = 0.01
#: Bound [rad] of the parameters' change from the case's values.
PARAMETER_BOUND = 0.35
#: Scaled residual of every state at a point whose kinematics make the plates cross (module
#: docstring, "Crossing wings"): far above any flown residual, so the solver rejects the step.
CROSSING_PENALTY = 1e6
#: Scale [m] of the wings' sagittal-plane clearance residual (module docstring): a wing 0.02 mm
#: past the plane weighs as much as a periodicity error at its tolerance.
CLEARANCE_SCALE = 2e-5
#: Longest Gauss-Newton step of ``solver = "newton"`` [scaled units].
NEWTON_MAX_STEP = 10.0
#: ``progress(iteration, residual_norm, cost_J, energy_loss_J, stage)``.
Progress = Callable[[int, float, float, float, str], None]


@dataclass
class TrimResult:
    """What the search found (see :class:`papilio.analysis.orbit.PeriodicOrbit` for files).

    Attributes
    ----------
    pmap
        The period map of the final stage (its base state carries the orbit's wake).
    x0
        Initial body state of the orbit (``pmap.state_names``).
    p0
        Parameter values (``pmap.parameter_names``) [rad].
    residual
        Scaled periodicity error ``(x(T) - x(0)) / s`` at the solution.
    energy_loss
        ``E_loss`` [J] over the period.
    cost_J
        Senda et al. 2012's ``J`` (module docstring).
    iterations
        Jacobian evaluations (solver iterations), all stages together.
    flights
        One-period flights flown.
    wall_s
        Wall time [s].
    history
        One dict per iteration: ``stage``, ``iteration``, ``residual_norm``, ``cost_J``,
        ``energy_loss_J``.
    converged
        Whether ``max |residual| <= tolerance``.
    rejected
        Points not flown because their kinematics make the plates cross (module docstring).
    flights_cpu_s
        CPU time [s] of the search's flights, summed over the processes that flew them.
    """

    pmap: PeriodMap
    x0: FloatArray
    p0: FloatArray
    residual: FloatArray
    energy_loss: float
    cost_J: float
    iterations: int
    flights: int
    wall_s: float
    history: list[dict[str, Any]] = field(default_factory=list)
    converged: bool = False
    rejected: int = 0
    flights_cpu_s: float = 0.0

    @property
    def residual_norm(self) -> float:
        """Euclidean norm of the scaled residual."""
        return float(np.linalg.norm(self.residual))


class _Converged(Exception):
    """Raised inside the solver's callbacks once the residual is within the tolerance."""


class _Problem:
    """The periodicity problem in scaled unknowns ``z`` for one period map."""

    def __init__(self, pmap: PeriodMap, pool: FlightPool, x_ref: FloatArray, p_ref: FloatArray,
                 weights: FloatArray, energy_weight: float, fd_step: float, tolerance: float,
                 progress: Progress | None, stage: str, counter: dict[str, int],
                 history: list[dict[str, Any]], refresh: int = 1,
                 bound: float = PARAMETER_BOUND, avoid_crossing: bool = True,
                 clearance_margin: float = 0.0) -> None:
        self.pmap, self.pool = pmap, pool
        self.x_ref, self.p_ref = x_ref, p_ref
        m = len(pmap.state_names)
        gauges = set(getattr(pmap, "gauge_states", ()))
        self.free = [i for i in range(m) if pmap.state_names[i] not in gauges]
        self.scales = pmap.scales
        self.weights = weights
        self.R = float(energy_weight)
        self.h = float(fd_step)
        self.tol = float(tolerance)
        self.progress, self.stage = progress, stage
        self.counter, self.history = counter, history
        self.n = len(self.free) + len(p_ref)
        self.refresh = max(1, int(refresh))
        self.bound = float(bound)
        self._cache: dict[bytes, Flight] = {}
        self.best: tuple[float, FloatArray] | None = None
        self.avoid_crossing = bool(avoid_crossing) and hasattr(pmap, "crossings")
        self._crossing: dict[bytes, bool] = {}
        # passive wings: the clearance of each flight (the feathering is flown), else of the
        # kinematics
        self.flown = bool(getattr(pmap, "flown_clearance", False))
        self.constrained = bool(avoid_crossing) and (self.flown or (
            hasattr(pmap, "sagittal_clearance")
            and np.isfinite(pmap.sagittal_clearance(self.p_ref))))
        self._clearance: dict[bytes, float] = {}
        self.margin = float(clearance_margin)

    def clearance_residual(self, z: FloatArray) -> FloatArray:
        """The constraint entry ``max(0, margin - c) / CLEARANCE_SCALE`` (empty when
        unconstrained)."""
        if not self.constrained:
            return np.empty(0)
        if self.flown:
            flight = self._flights([z])[0]
            c = flight.clearance if flight is not None else -np.inf
            return np.array([max(0.0, self.margin - c) / CLEARANCE_SCALE])
        _, p = self.point(z)
        key = p.tobytes()
        if key not in self._clearance:
            self._clearance[key] = float(self.pmap.sagittal_clearance(p))
        return np.array([max(0.0, self.margin - self._clearance[key]) / CLEARANCE_SCALE])

    # unknowns <-> (x, p)
    def point(self, z: FloatArray) -> tuple[FloatArray, FloatArray]:
        x = self.x_ref.copy()
        k = len(self.free)
        x[self.free] = self.x_ref[self.free] + z[:k] * self.scales[self.free]
        p = self.p_ref + z[k:] * PARAMETER_SCALE
        return x, p

    def crosses(self, z: FloatArray) -> bool:
        """Whether the kinematics of ``z`` make the plates cross (module docstring)."""
        if not self.avoid_crossing:
            return False
        _, p = self.point(z)
        key = p.tobytes()
        if key not in self._crossing:
            self._crossing[key] = bool(self.pmap.crossings(p))
            if self._crossing[key]:
                self.counter["rejected"] = self.counter.get("rejected", 0) + 1
        return self._crossing[key]

    def _flights(self, zs: Sequence[FloatArray]) -> list[Flight | None]:
        """The flights of ``zs`` (None where the kinematics cross: not flown)."""
        todo = [z for z in zs if z.tobytes() not in self._cache and not self.crosses(z)]
        if todo:
            flown = self.pool.fly_many(self.pmap, [self.point(z) for z in todo])
            self.counter["flights"] += len(todo)
            self.counter["cpu_s"] = self.counter.get("cpu_s", 0.0) + sum(
                getattr(f, "cpu_s", 0.0) for f in flown)
            for z, f in zip(todo, flown, strict=True):
                if f.diverged:
                    raise ConfigError(f"trim: a flight left the case's limits within one period "
                                      f"({f.diverged}); start nearer an orbit or widen "
                                      "free_flight.max_attitude_deg / max_displacement_m")
                self._cache[z.tobytes()] = f
        return [self._cache.get(z.tobytes()) for z in zs]

    def residual_of(self, z: FloatArray, flight: Flight | None) -> FloatArray:
        if flight is None:  # crossing kinematics
            return np.full(len(self.scales), CROSSING_PENALTY)
        x, _ = self.point(z)
        return (flight.state - x) / self.scales

    def cost(self, r: FloatArray, e: float) -> float:
        return float(np.sum((self.weights * r) ** 2) + self.R * e)

    def evaluate(self, z: FloatArray) -> tuple[FloatArray, float]:
        f = self._flights([z])[0]
        r = self.residual_of(z, f)
        if f is None:
            return r, 0.0
        worst = float(max(np.max(np.abs(r)), *self.clearance_residual(z), 0.0))
        if self.best is None or worst < self.best[0]:
            self.best = (worst, z.copy())
        return r, f.energy_loss

    def jacobian(self, z: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, float]:
        """Residual, energy and their forward-difference Jacobians at ``z`` (one batch).

        A column whose step would make the plates cross is taken backwards."""
        if self.crosses(z):
            raise ConfigError("trim: the start kinematics make the wings cross ("
                              + "; ".join(self.pmap.crossings(self.point(z)[1]))
                              + "); start from kinematics that do not")
        steps = []
        for e in np.eye(self.n):
            h = self.h if not self.crosses(z + self.h * e) else -self.h
            steps.append(h)
        cols = [z + h * e for h, e in zip(steps, np.eye(self.n), strict=True)]
        flights = self._flights([z, *cols])
        r0 = self.residual_of(z, flights[0])
        e0 = flights[0].energy_loss
        if any(f is None for f in flights):
            raise ConfigError("trim: the kinematics cross on both sides of a "
                              "finite-difference step; use a smaller step")
        jr = np.column_stack([(self.residual_of(c, f) - r0) / h
                              for c, f, h in zip(cols, flights[1:], steps, strict=True)])
        je = np.array([(f.energy_loss - e0) / h for f, h in zip(flights[1:], steps,
                                                                 strict=True)])
        return r0, jr, je, e0

    def report(self, r: FloatArray, e: float) -> None:
        self.counter["iterations"] += 1
        item = {"stage": self.stage, "iteration": self.counter["iterations"],
                "residual_norm": float(np.linalg.norm(r)),
                "residual_max": float(np.max(np.abs(r))),
                "cost_J": self.cost(r, e), "energy_loss_J": float(e)}
        self.history.append(item)
        if self.progress is not None:
            self.progress(item["iteration"], item["residual_norm"], item["cost_J"], e,
                          self.stage)

    # phase 1
    def solve_periodic(self, max_iterations: int) -> FloatArray:
        z0 = np.zeros(self.n)
        k = len(self.free)
        lb = np.full(self.n, -np.inf)
        ub = np.full(self.n, np.inf)
        lb[k:], ub[k:] = -self.bound / PARAMETER_SCALE, self.bound / PARAMETER_SCALE

        # Broyden's secant updates between full finite-difference Jacobians: every flight
        # the solver asks for updates J with (dz, dr) from the previous one; a full Jacobian
        # (n flights in parallel) is flown at the start and every `refresh` iterations.
        # (a flown clearance's row is flown with the full Jacobian and kept in between)
        memory: dict[str, Any] = {"J": None, "z": None, "r": None, "since": 0, "row": None}

        def fun(z: FloatArray) -> FloatArray:
            r, _ = self.evaluate(z)
            c = self.clearance_residual(z)
            if self.crosses(z):  # rejected by the solver; no secant update from it
                return np.concatenate([self.weights * r, c + CROSSING_PENALTY * (c.size > 0)])
            J = memory["J"]
            if J is not None and memory["z"] is not None:
                dz, dr = z - memory["z"], r - memory["r"]
                nz = float(dz @ dz)
                if nz > 0:
                    memory["J"] = J + np.outer(dr - J @ dz, dz) / nz
            memory["z"], memory["r"] = z.copy(), r.copy()
            return np.concatenate([self.weights * r, c])

        def jac(z: FloatArray) -> FloatArray:
            fresh = memory["J"] is None or memory["since"] + 1 >= self.refresh
            if fresh:
                r, jr, _, e = self.jacobian(z)
                memory["J"], memory["since"] = jr, 0
            else:
                r, e = self.evaluate(z)
                jr = memory["J"]
                memory["since"] += 1
            memory["z"], memory["r"] = z.copy(), r.copy()
            self.report(r, e)
            c = self.clearance_residual(z)
            if np.max(np.abs(r)) <= self.tol and np.all(c <= self.tol):
                raise _Converged
            if self.counter["iterations"] >= self.counter["max_iterations"]:
                raise _Converged
            if fresh or not self.flown:
                memory["row"] = self._clearance_row(z)
            return np.vstack([self.weights[:, None] * jr, memory["row"]])

        self.counter["max_iterations"] = self.counter["iterations"] + max_iterations
        try:
            r0 = fun(z0)[: len(self.weights)]
            if np.max(np.abs(r0 / self.weights)) <= self.tol and np.all(
                    self.clearance_residual(z0) <= self.tol):
                self.report(r0 / self.weights, self.evaluate(z0)[1])
                return z0
            least_squares(fun, z0, jac=jac, bounds=(lb, ub), method="trf", x_scale=1.0,
                          xtol=1e-10, ftol=1e-12, gtol=1e-12, max_nfev=4 * max_iterations)
        except _Converged:
            pass
        assert self.best is not None
        return self.best[1]

    # phase 1, for rough maps
    def solve_newton(self, max_iterations: int, max_step: float = NEWTON_MAX_STEP
                     ) -> FloatArray:
        """Damped Gauss-Newton steps without a trust region (``solver = "newton"``).

        Every iteration: the forward-difference Jacobian (step ``fd_step``), the minimum-norm
        Gauss-Newton step of the residual and the clearance row, shortened to ``max_step``
        (scaled units), tried at 1, 1/2 and 1/4 of its length; the first that lowers the
        residual norm is taken, else the best of the three (a rough map: the trust-region
        solver shrinks its radius to nothing where the local slope differs from the
        finite-difference one; see the module docstring, "Rough maps"). Returns the best
        point flown.
        """
        k = len(self.free)
        lim = self.bound / PARAMETER_SCALE
        z = np.zeros(self.n)
        for _ in range(max_iterations):
            r, jr, _, e = self.jacobian(z)
            self.evaluate(z)  # the point's flight is the Jacobian's (cached): keeps the best
            self.report(r, e)
            c = self.clearance_residual(z)
            if np.max(np.abs(r)) <= self.tol and np.all(c <= self.tol):
                break
            A = np.vstack([self.weights[:, None] * jr, self._clearance_row(z)])
            b = np.concatenate([self.weights * r, c])
            dz = -np.linalg.lstsq(A, b, rcond=1e-8)[0]
            size = float(np.linalg.norm(dz))
            if size > max_step:
                dz *= max_step / size
            norm0 = float(np.linalg.norm(b))
            tried = []
            for a in (1.0, 0.5, 0.25):
                zt = z + a * dz
                zt[k:] = np.clip(zt[k:], -lim, lim)
                if self.crosses(zt):
                    continue
                rt, _ = self.evaluate(zt)
                nt = float(np.linalg.norm(np.concatenate([self.weights * rt,
                                                          self.clearance_residual(zt)])))
                tried.append((nt, zt))
                if nt < norm0:
                    break
            if not tried:
                break
            z = min(tried, key=lambda t: t[0])[1]
        assert self.best is not None
        return self.best[1]

    def _clearance_row(self, z: FloatArray) -> FloatArray:
        """Forward-difference row of the clearance residual: over the parameters (the states
        do not move rigid wings), over every unknown for a flown clearance (the Jacobian's
        own flights)."""
        c0 = self.clearance_residual(z)
        if c0.size == 0:
            return np.empty((0, self.n))
        row = np.zeros((1, self.n))
        for j in range(0 if self.flown else len(self.free), self.n):
            e = np.zeros(self.n)
            e[j] = self.h
            if self.crosses(z + e):
                e = -e
            row[0, j] = (self.clearance_residual(z + e)[0] - c0[0]) / e[j]
        return row

    # phase 2
    def minimize_cost(self, z0: FloatArray, max_iterations: int) -> FloatArray:
        cache: dict[bytes, tuple[FloatArray, FloatArray, FloatArray, float]] = {}

        def at(z: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, float]:
            key = z.tobytes()
            if key not in cache:
                cache[key] = self.jacobian(z)
                r, _, _, e = cache[key]
                self.report(r, e)
            return cache[key]

        def j_fun(z: FloatArray) -> float:
            r, _, _, e = at(z)
            return self.cost(r, e)

        def j_grad(z: FloatArray) -> FloatArray:
            r, jr, je, _ = at(z)
            return 2.0 * (self.weights**2 * r) @ jr + self.R * je

        cons = {"type": "eq", "fun": lambda z: self.weights * at(z)[0],
                "jac": lambda z: self.weights[:, None] * at(z)[1]}
        k = len(self.free)
        bounds = [(None, None)] * k + [(-self.bound / PARAMETER_SCALE,
                                        self.bound / PARAMETER_SCALE)] * (self.n - k)
        res = minimize(j_fun, z0, jac=j_grad, constraints=[cons], bounds=bounds,
                       method="SLSQP", options={"maxiter": max_iterations, "ftol": 1e-10})
        z = np.asarray(res.x, dtype=float)
        r, _ = self.evaluate(z)
        return z if np.max(np.abs(r)) <= max(self.tol, np.max(np.abs(self.evaluate(z0)[0]))) \
            else z0


def resampled(case: Case, steps_per_flap: int) -> tuple[Case, SimulationState | None]:
    """``case`` at another time step, and the start state of its orbit search there.

    A case without a saved start state just gets the new ``time.steps_per_flap`` (the search
    starts from its lead-in, :func:`release_state`). A case that starts from a saved state
    (a trimmed orbit) is re-sampled: the new start is the release state of the case at the
    new step (its own lead-in, without the saved state) with every free coordinate and rate
    replaced by the saved state's, at the same phase of the flap. That keeps all the orbit
    has, the body state, only where the aerodynamics have no memory: the quasi-steady model
    (a lattice's wake cannot be re-sampled; it is refused).

    Why: an orbit trimmed at one time step is re-found at a finer one in a few iterations
    (``papilio trim TRIMMED --steps-per-flap N``) instead of a search from the lead-in.

    Parameters
    ----------
    case : papilio.simulate.config.Case
        A free-flight case.
    steps_per_flap : int
        The new steps per flap.

    Returns
    -------
    (case, base)
        The case at the new step (``free_flight.initial_state`` dropped when re-sampled) and
        the start state (None: the case's own release state).

    Raises
    ------
    ConfigError
        A bad step, or a saved start state with aerodynamics that have memory.
    """
    from dataclasses import replace

    from papilio.simulate.checkpoint import SimulationState

    if isinstance(steps_per_flap, bool) or int(steps_per_flap) < 1:
        raise ConfigError(f"--steps-per-flap {steps_per_flap!r}: must be an integer >= 1")
    new = replace(case, time=replace(case.time, steps_per_flap=int(steps_per_flap)))
    saved = case.free_flight.initial_state
    if saved is None or int(steps_per_flap) == case.time.steps_per_flap:
        return new, None
    if case.aerodynamics.model != "quasi_steady":
        raise ConfigError(f"--steps-per-flap with free_flight.initial_state: only the "
                          f"quasi-steady model's orbits can be re-sampled (aerodynamics.model "
                          f"= {case.aerodynamics.model!r} keeps a wake)")
    old = SimulationState.load(saved)
    old.check_case(case, steps=False)
    new = replace(new, free_flight=replace(new.free_flight, initial_state=None))
    base = release_state(new)
    period = case.period
    phase = (old.loop.t - base.loop.t) / period
    if abs(phase - round(phase)) > 1e-6:
        raise ConfigError(f"free_flight.initial_state: saved at t = {old.loop.t:.6g} s, not at "
                          f"the phase of the release (t = {base.loop.t:.6g} s)")
    free = list(base.loop.free)
    base.loop.q[free] = old.loop.q[free]
    base.loop.qd[free] = old.loop.qd[free]
    base.loop.stale = True  # re-solve the accelerations at the replaced state
    return new, base


def default_wake_updates(case: Case) -> int:
    """2 with a vortex-lattice wake (free or rigid: it remembers), else 0.

    Parameters
    ----------
    case : papilio.simulate.config.Case
        The case.

    Returns
    -------
    int
        Number of wake re-basings.
    """
    a = case.aerodynamics
    return 2 if a.model == "vlm" and a.wake in ("free", "rigid") else 0


def find_periodic_orbit(
    case: Case,
    parameters: Sequence[str] = DEFAULT_PARAMETERS,
    *,
    base: SimulationState | None = None,
    wake_updates: int | None = None,
    warmup: int = 0,
    **options: Any,
) -> TrimResult:
    """Search a periodic orbit of the free flight of ``case`` (module docstring).

    Parameters
    ----------
    case
        A free-flight case (Fourier joint kinematics). Its kinematics and its release state
        (or ``free_flight.initial_state``) are the start.
    parameters
        Joint Fourier parameters to adjust (names of
        :meth:`papilio.kinematics.FourierJointKinematics.parameter_names`).
    base
        Saved state the flights start from (default :func:`release_state` of the case).
    wake_updates
        Re-basings on the orbit's own wake (default :func:`default_wake_updates`).
    warmup
        Warm-up periods of every flight (0: the frozen-wake map; ``n >= 1``: the map measured
        after ``n`` periods of the candidate, body reset each period, wake carried on:
        :class:`papilio.analysis.warmed.WarmedMap`).
    **options
        Those of :func:`solve_orbit` (``weights``, ``energy_weight``, ``tolerance``,
        ``max_iterations``, ``fd_step``, ``pool``, ``progress``).

    Returns
    -------
    TrimResult
        The orbit's state, parameters, residual, energy loss and cost, and the search's counts.
    """
    base = release_state(case) if base is None else base
    pmap: Any = PeriodMap(case, base, parameters)
    if warmup:
        from papilio.analysis.warmed import WarmedMap

        pmap = WarmedMap(pmap, warmup)
    updates = default_wake_updates(case) if wake_updates is None else int(wake_updates)
    return solve_orbit(pmap, wake_updates=updates, **options)


def solve_orbit(
    pmap: Any,
    *,
    x_start: ArrayLike | None = None,
    p_start: ArrayLike | None = None,
    weights: Sequence[float] | None = None,
    energy_weight: float = 0.0,
    tolerance: float = 0.05,
    max_iterations: int = 15,
    fd_step: float = 0.05,
    wake_updates: int = 0,
    jacobian_refresh: int = 1,
    parameter_bound: float = PARAMETER_BOUND,
    avoid_crossing: bool = True,
    clearance_margin: float = 0.0,
    solver: str = "trf",
    pool: FlightPool | None = None,
    progress: Progress | None = None,
) -> TrimResult:
    """Search a periodic orbit of a period map (any object with :class:`PeriodMap`'s interface).

    Parameters
    ----------
    pmap
        The map (its ``gauge_states`` are kept at ``x_start``'s values).
    x_start, p_start
        Start of the search (default ``pmap.x0``, ``pmap.p0``); a NaN entry of ``x_start``
        takes ``pmap.x0``'s value (e.g. the feathering states of a passive wing started from a
        rigid wing's orbit: the base state's, after the passive lead-in).
    weights
        ``w_i`` of the scaled residuals (default 1 each; ``Q_i = w_i^2 / s_i^2``).
    energy_weight
        ``R`` [1/J] of Senda et al. 2012's cost (0: periodicity only, no phase 2).
    tolerance
        Stop when ``max |r_i| <= tolerance`` (scaled units; 1 = the tolerances of
        :data:`papilio.analysis.periodic.STATE_SCALES`).
    max_iterations
        Solver iterations (Jacobians) per stage.
    fd_step
        Forward-difference step in scaled units (``fd_step * s_i`` for a state,
        ``fd_step * PARAMETER_SCALE`` for a parameter).
    wake_updates
        Re-basings of the map on the orbit's own end state (``pmap.rebased``).
    jacobian_refresh
        A full finite-difference Jacobian every this many iterations, Broyden secant updates
        from the solver's own flights in between (1: every iteration, no updates). For
        expensive maps: one flight per iteration instead of ``n + 1``.
    parameter_bound
        Largest change [rad] of each parameter from its start value.
    avoid_crossing
        Reject points whose kinematics make the plates cross (module docstring, "Crossing
        wings"; needs ``pmap.crossings``).
    clearance_margin
        Smallest clearance [m] of the wings from the thorax's sagittal plane that the
        constraint residual accepts (module docstring, "Crossing wings"; default 0). A free
        wake needs a margin: with the wings touching at the top of the stroke the flight is
        rough in the kinematics (docs/periodic.md, "The free-wake orbit").
    solver
        ``"trf"`` (:func:`scipy.optimize.least_squares`, default) or ``"newton"`` (damped
        Gauss-Newton steps without a trust region, for rough maps: module docstring).
    pool
        Flies the Jacobian columns (default: serial).
    progress
        ``progress(iteration, residual_norm, J, E_loss, stage)`` after each iteration.

    Returns
    -------
    TrimResult
        The orbit's state, parameters, residual, energy loss and cost, and the search's counts.
    """
    start = _time.perf_counter()
    m = len(pmap.state_names)
    w = np.ones(m) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != (m,) or np.any(w <= 0):
        raise ConfigError(f"weights = {weights!r}: need {m} positive numbers for "
                          f"{pmap.state_names}")
    if solver not in ("trf", "newton"):
        raise ConfigError(f"solver = {solver!r}: choose 'trf' or 'newton'")
    if not (energy_weight >= 0 and math.isfinite(energy_weight)):
        raise ConfigError(f"energy_weight = {energy_weight!r}: must be a finite number >= 0")
    own_pool = pool is None
    pool = FlightPool(workers=1) if pool is None else pool
    counter = {"iterations": 0, "flights": 0, "rejected": 0}
    history: list[dict[str, Any]] = []
    x = np.array(pmap.x0, dtype=float)
    if x_start is not None:
        given = np.asarray(x_start, dtype=float)
        x = np.where(np.isnan(given), x, given)
    p = np.array(pmap.p0 if p_start is None else p_start, dtype=float)
    try:
        for stage in range(wake_updates + 1):
            name = "periodic" if stage == 0 else f"wake update {stage}"
            prob = _Problem(pmap, pool, x, p, w, energy_weight, fd_step, tolerance, progress,
                            name, counter, history, jacobian_refresh, parameter_bound,
                            avoid_crossing, clearance_margin)
            z = prob.solve_newton(max_iterations) if solver == "newton" \
                else prob.solve_periodic(max_iterations)
            if energy_weight > 0 and stage == wake_updates and prob.n > m:
                prob.stage = "cost J"
                z = prob.minimize_cost(z, max_iterations)
            x, p = prob.point(z)
            if stage < wake_updates:
                pmap = pmap.rebased(x, p)
                # the next stage starts from this stage's solution in the wake it made; only
                # the gauges take the new base's values (the body stays where its wake is).
                # (Starting from the flown end state instead is the same at a converged stage
                # and far off at an unconverged one: the lattice search of B went from 36 to
                # 130 that way.)
                gauges = set(getattr(pmap, "gauge_states", ()))
                x = np.array([pmap.x0[i] if n in gauges else x[i]
                              for i, n in enumerate(pmap.state_names)])
                p = pmap.p0.copy()
                counter["flights"] += 1
        r, e = prob.evaluate(z)
    finally:
        if own_pool:
            pool.close()
    return TrimResult(pmap=pmap, x0=x, p0=p, residual=r, energy_loss=float(e),
                      cost_J=prob.cost(r, e), iterations=counter["iterations"],
                      flights=counter["flights"], wall_s=_time.perf_counter() - start,
                      history=history, converged=bool(np.max(np.abs(r)) <= tolerance),
                      rejected=counter["rejected"],
                      flights_cpu_s=float(counter.get("cpu_s", 0.0)))


__all__ = ["DEFAULT_PARAMETERS", "TrimResult", "default_wake_updates", "find_periodic_orbit",
           "solve_orbit"]
