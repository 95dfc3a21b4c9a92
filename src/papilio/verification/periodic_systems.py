"""Periodic ODEs with known orbits and multipliers, as period maps (tests of the orbit tools).

Each class has the interface of :class:`papilio.analysis.periodic.PeriodMap` that the orbit
search (:mod:`papilio.analysis.trim`), the Floquet tools (:mod:`papilio.analysis.floquet`) and
:class:`papilio.analysis.flights.FlightPool` use: ``state_names``, ``parameter_names``,
``scales``, ``x0``, ``p0``, ``period``, ``fly(x, p, periods, trajectory) -> Flight``. They
are integrated by :func:`scipy.integrate.solve_ivp` (DOP853, rtol 1e-11), deterministic, and
picklable (they run in worker processes).

* :class:`RotatingLinearSystem`: ``x' = A(t) x`` with ``A(t) = w J + R(wt) C R(-wt)``
  (``R`` the plane rotation, ``J`` its generator): ``x = R(wt) y`` with ``y' = C y``, so the
  monodromy matrix is exactly ``expm(C T)``, although ``A(t)`` is time-varying and does not
  commute with itself.
* :class:`DampedMathieu`: ``u'' + c u' + (delta + eps cos wt) u = 0``; Liouville's formula
  gives ``lambda_1 lambda_2 = det Phi(T) = exp(-c T)`` exactly; the monodromy is also
  available from a variational integration (:meth:`DampedMathieu.reference_monodromy`).
* :class:`ForcedDuffing`: ``u'' + c u' + k u + mu u^3 = f(t) + b p`` with the forcing built
  so that ``u*(t) = a cos(wt) + m`` is an orbit for ``p = 0``, and a cyclic gauge state like
  the butterfly's height: a nonlinear shooting problem with a trim parameter and a known
  solution.
* :class:`MemoryDuffing`: the forced Duffing oscillator with a hidden memory (a toy wake)
  carried from the map's base state, whose orbit with the memory it makes is known.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from papilio.analysis.periodic import Flight

FloatArray = NDArray[np.float64]


def _flight(sol_t: FloatArray, sol_y: FloatArray, trajectory: bool) -> Flight:
    end = sol_y[:, -1].copy()
    f = Flight(state=end, q=end, qd=np.empty(0), energy_loss=0.0, time=float(sol_t[-1]))
    if trajectory:
        f.times, f.states = sol_t.copy(), sol_y.T.copy()
    return f


class _PeriodicODE:
    """Shared parts: ``T = 2 pi / omega``, unit scales, the orbit ``x = 0``, no parameters;
    subclasses give ``omega``, ``state_names`` and ``_rhs(t, x, p)``."""

    omega: float
    state_names: tuple[str, ...]
    parameter_names: tuple[str, ...] = ()
    gauge_states: tuple[str, ...] = ()

    @property
    def period(self) -> float:
        """``T = 2 pi / omega``."""
        return 2.0 * math.pi / self.omega

    @property
    def scales(self) -> FloatArray:
        """State scales (1)."""
        return np.ones(len(self.state_names))

    @property
    def x0(self) -> FloatArray:
        """The orbit ``x = 0``."""
        return np.zeros(len(self.state_names))

    @property
    def p0(self) -> FloatArray:
        """No parameters."""
        return np.zeros(len(self.parameter_names))

    def _rhs(self, t: float, y: FloatArray, p: FloatArray) -> FloatArray:
        raise NotImplementedError

    def fly(self, x: ArrayLike, p: ArrayLike | None = None, periods: int = 1,
            trajectory: bool = False) -> Flight:
        """Integrate ``periods`` periods from ``x`` with parameters ``p`` (default ``p0``)."""
        pv = np.asarray(self.p0 if p is None else p, dtype=float).reshape(-1)
        sol = solve_ivp(lambda t, y: self._rhs(t, y, pv), (0.0, periods * self.period),
                        np.asarray(x, dtype=float), method="DOP853", rtol=1e-11, atol=1e-13)
        return _flight(sol.t, sol.y, trajectory)


@dataclass
class RotatingLinearSystem(_PeriodicODE):
    """``x' = (w J + R(wt) C R(-wt)) x`` in the plane; monodromy ``expm(C T)``, ``T = 2 pi / w``.

    Attributes
    ----------
    C
        (2, 2) the constant matrix of the co-rotating frame.
    omega
        ``w`` [rad/s].
    state_names, parameter_names, gauge_states
        Names of the states, of the trim parameters and of the states kept at their start
        values (the period-map interface of :class:`papilio.analysis.periodic.PeriodMap`).
    """

    C: tuple[tuple[float, float], tuple[float, float]] = ((0.1, 1.0), (-2.0, -0.3))
    omega: float = 2.0 * math.pi
    state_names: tuple[str, ...] = ("x1", "x2")
    parameter_names: tuple[str, ...] = ()
    gauge_states: tuple[str, ...] = ()

    def matrix(self, t: float) -> FloatArray:
        """``A(t)``.

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        numpy.ndarray
            (2, 2) ``A(t)``.
        """
        c, s = math.cos(self.omega * t), math.sin(self.omega * t)
        r = np.array([[c, -s], [s, c]])
        j = np.array([[0.0, -1.0], [1.0, 0.0]])
        return self.omega * j + r @ np.asarray(self.C) @ r.T

    def analytic_monodromy(self) -> FloatArray:
        """``expm(C T)``.

        Returns
        -------
        numpy.ndarray
            (2, 2) monodromy matrix.
        """
        return expm(np.asarray(self.C) * self.period)

    def _rhs(self, t: float, y: FloatArray, p: FloatArray) -> FloatArray:
        return self.matrix(t) @ y


@dataclass
class DampedMathieu(_PeriodicODE):
    """``u'' + c u' + (delta + eps cos wt) u = 0``, state ``(u, u')``, ``T = 2 pi / w``.

    Attributes
    ----------
    delta, eps, damping, omega
        Coefficients (``c = damping``).
    state_names, parameter_names, gauge_states
        Names of the states, of the trim parameters and of the states kept at their start
        values (the period-map interface of :class:`papilio.analysis.periodic.PeriodMap`).
    """

    delta: float = 1.0
    eps: float = 0.6
    damping: float = 0.1
    omega: float = 2.0
    state_names: tuple[str, ...] = ("u", "udot")
    parameter_names: tuple[str, ...] = ()
    gauge_states: tuple[str, ...] = ()

    def _rhs(self, t: float, y: FloatArray, p: FloatArray) -> FloatArray:
        k = self.delta + self.eps * math.cos(self.omega * t)
        return np.array([y[1], -self.damping * y[1] - k * y[0]])

    def liouville_determinant(self) -> float:
        """``det Phi(T) = exp(-c T)`` (Liouville's formula, exact).

        Returns
        -------
        float
            The determinant.
        """
        return math.exp(-self.damping * self.period)

    def reference_monodromy(self) -> FloatArray:
        """``Phi(T)`` from the two fundamental solutions (independent of finite differences).

        Returns
        -------
        numpy.ndarray
            (2, 2) monodromy matrix.
        """
        cols = [self.fly(e).state for e in np.eye(2)]
        return np.column_stack(cols)



@dataclass
class ForcedDuffing(_PeriodicODE):
    """``u'' + c u' + k u + mu u^3 = f(t) + b p`` with a known periodic orbit.

    ``f(t) = u*'' + c u*' + k u* + mu u*^3`` for ``u*(t) = a cos(wt) + m`` makes ``u*`` an
    orbit of the unforced-by-``p`` system (``p = 0``). With the trim parameter ``p`` (a
    constant force, gain ``b``), the orbits form a family; the extra state ``s`` (the running
    integral of ``u - m``) pins it: ``s`` returns after a period only if the mean of ``u`` is
    ``m``, which holds for ``p = 0`` only. ``s`` itself is cyclic (nothing depends on it), a
    gauge kept at its start value like the butterfly's height. So ``(u0, udot0, p) = (a + m,
    0, 0)`` is the solution near it of the three periodicity equations -- a square nonlinear
    problem with a known answer and a trim parameter, like the butterfly's.

    Attributes
    ----------
    a, m, c, k, mu, b, omega
        Coefficients.
    state_names, parameter_names, gauge_states
        Names of the states, of the trim parameters and of the states kept at their start
        values (the period-map interface of :class:`papilio.analysis.periodic.PeriodMap`).
    """

    a: float = 0.5
    m: float = 0.2
    c: float = 0.3
    k: float = 1.0
    mu: float = 0.8
    b: float = 1.0
    omega: float = 1.7
    state_names: tuple[str, ...] = ("u", "udot", "s")
    parameter_names: tuple[str, ...] = ("p",)
    gauge_states: tuple[str, ...] = ("s",)

    @property
    def x0(self) -> FloatArray:
        """A start away from the orbit (for the search; from much further the least-squares
        search can end in a local minimum of the residual norm that is not an orbit)."""
        return np.array([0.55, 0.1, 0.0])

    @property
    def p0(self) -> FloatArray:
        """A start away from the orbit's ``p = 0``."""
        return np.array([0.15])

    def orbit(self) -> tuple[FloatArray, FloatArray]:
        """The known orbit's start ``(a + m, 0, 0)`` and parameter ``0``.

        Returns
        -------
        x0 : numpy.ndarray
            (3,) start state.
        p0 : numpy.ndarray
            (1,) parameter.
        """
        return np.array([self.a + self.m, 0.0, 0.0]), np.zeros(1)

    def _forcing(self, t: float) -> float:
        w = self.omega
        u = self.a * math.cos(w * t) + self.m
        ud = -self.a * w * math.sin(w * t)
        udd = -self.a * w * w * math.cos(w * t)
        return udd + self.c * ud + self.k * u + self.mu * u**3

    def _rhs(self, t: float, y: FloatArray, p: FloatArray) -> FloatArray:
        u, ud, _ = y
        udd = self._forcing(t) + self.b * p[0] - self.c * ud - self.k * u - self.mu * u**3
        return np.array([ud, udd, u - self.m])


@dataclass
class MemoryDuffing(ForcedDuffing):
    """:class:`ForcedDuffing` with a hidden memory ``w`` (a toy "wake") that acts back on it.

    ``u'' + c u' + k u + mu u^3 = f(t) + b p + kappa w`` and ``w' = (u - w) / tau``: ``w`` is a
    low-pass of the motion (the wake a flight leaves), not part of the body state
    ``(u, udot, s)``. It is carried from the map's base, like the vortex lattice's wake in
    :class:`papilio.analysis.periodic.PeriodMap`: every flight starts with ``w = memory``.
    ``f(t)`` is :class:`ForcedDuffing`'s minus ``kappa w*(t)``, with ``w*(t) = m + a Re(
    e^(i omega t) / (1 + i omega tau))`` the periodic response of the memory to the orbit
    ``u*(t) = a cos(omega t) + m``: so ``u*`` with ``w*`` is an orbit of the full system, and
    ``(a + m, 0, 0)``, ``p = 0`` the known solution of the periodicity equations *with the
    memory it makes*. With another memory at the start (``memory != w*(0)``) the frozen map's
    fixed point is another point (the frozen-wake orbit of the butterfly); the tests check that
    :class:`papilio.analysis.warmed.WarmedMap` finds the true one.

    Attributes
    ----------
    a, m, c, k, mu, b, omega
        :class:`ForcedDuffing`'s coefficients.
    state_names, parameter_names, gauge_states
        Names of the states, of the trim parameters and of the states kept at their start
        values (the period-map interface of :class:`papilio.analysis.periodic.PeriodMap`).
    kappa, tau
        Feedback gain of the memory and its time constant [s].
    memory
        ``w`` at the start of every flight (the base state's memory).
    """

    kappa: float = 1.5
    tau: float = 2.0
    memory: float = 0.0

    def orbit_memory(self, t: float = 0.0) -> float:
        """``w*(t)``, the memory of the orbit.

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        float
            ``w*(t)``.
        """
        z = np.exp(1j * self.omega * t) / (1.0 + 1j * self.omega * self.tau)
        return float(self.m + self.a * z.real)

    def _forcing(self, t: float) -> float:
        return super()._forcing(t) - self.kappa * self.orbit_memory(t)

    def fly(self, x: ArrayLike, p: ArrayLike | None = None, periods: int = 1,
            trajectory: bool = False) -> Flight:
        """Integrate from the body state ``x`` and the base's memory; the body state back.

        Parameters
        ----------
        x : array_like
            Body state ``(u, udot, s)``.
        p : array_like, optional
            Parameter (default ``p0``).
        periods : int
            Periods flown.
        trajectory : bool
            Keep the body states of the integrator's steps.

        Returns
        -------
        Flight
            ``state`` the body state at the end, ``q`` the full end state (memory last).
        """
        pv = np.asarray(self.p0 if p is None else p, dtype=float).reshape(-1)

        def rhs(t: float, y: FloatArray) -> FloatArray:
            u, ud, _, w = y
            udd = (self._forcing(t) + self.b * pv[0] + self.kappa * w - self.c * ud
                   - self.k * u - self.mu * u**3)
            return np.array([ud, udd, u - self.m, (u - w) / self.tau])

        y0 = np.append(np.asarray(x, dtype=float), self.memory)
        sol = solve_ivp(rhs, (0.0, periods * self.period), y0, method="DOP853", rtol=1e-11,
                        atol=1e-13)
        f = _flight(sol.t, sol.y[:3], trajectory)
        f.q = sol.y[:, -1].copy()  # the full end state, memory included
        return f

    def rebased(self, x: ArrayLike, p: ArrayLike, periods: int = 1) -> MemoryDuffing:
        """The map whose base memory is the one a flight of ``periods`` from ``(x, p)`` leaves.

        Parameters
        ----------
        x : array_like
            Body state.
        p : array_like
            Parameters.
        periods : int
            Periods flown.

        Returns
        -------
        MemoryDuffing
            The re-based map.
        """
        end = self.fly(x, p, periods).q
        return replace(self, memory=float(end[3]))


__all__ = ["DampedMathieu", "ForcedDuffing", "MemoryDuffing", "RotatingLinearSystem"]
