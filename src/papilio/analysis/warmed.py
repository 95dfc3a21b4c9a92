"""The period map measured after warm-up periods: body and wake solved together.

Why
---
:class:`papilio.analysis.periodic.PeriodMap` flies every period from one saved base state,
wake included: ``f(x, p; W)`` with the wake ``W`` frozen at the base's. Its orbit is periodic
in the wake of the base, not in the wake it makes itself, and the orbit search re-bases it on
its own end state (``wake_updates``). For the free wake of Parantica sita B that fixed-point
iteration did not converge: each re-basing raised the scaled periodicity residual by 3-10,
because the free wake changes the pitching balance strongly (0.53 rad of nose-up pitch per
period between the lumped-vortex and the free-wake flight of the same kinematics) and the
frozen-wake Jacobian does not see how the wake follows the kinematics (docs/periodic.md).

What
----
:class:`WarmedMap` ``g(x, p)`` flies ``warmup`` periods first, each from the body state ``x``
with the parameters ``p`` and the wake that the previous one left (the body state is *reset*
to ``x`` at every period start, the wake and the lattice's memory carry on), then the measured
period(s) from ``x`` in the wake so made. With a wake that lives ``warmup`` periods (the
shipped lattice cases: ``aerodynamics.max_wake_age_periods = 2``) none of the base's wake is
left when the measured period starts: the wake there is the one the candidate ``(x, p)`` makes.
The orbit search's finite-difference Jacobian then contains the wake's response to the
kinematics and the start state (its columns are the derivatives of ``g``), which the frozen map
lacks. At a periodic orbit of the full model (body and wake) the resets are of zero size and
``g(x, p) = x``: the orbit is a fixed point of ``g``, and the remaining dependence on the base
state (through the wake's self-induction during the first warm-up period) is removed by
re-basing ``g`` on its own warmed state (:meth:`WarmedMap.rebased`).

Why resets rather than ``warmup`` periods flown on: the orbit is unstable (lumped-vortex
multiplier 4.6), so a free flight of ``warmup + 1`` periods from ``x`` amplifies every error
of the start by ``|lambda|^warmup`` and the map becomes ill-conditioned; the reset keeps each
period one period long (as Senda et al. 2012's single shooting) while the wake sees every
period of the candidate.

Cost: ``warmup + 1`` periods per flight (a free-wake period of B at 4 x 8 panels: 3 s of CPU).

Any map with :class:`PeriodMap`'s interface and a ``rebased(x, p)`` can be wrapped (the tests
use a toy ODE with a hidden memory, :class:`papilio.verification.periodic_systems.MemoryDuffing`).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from papilio.analysis.periodic import Flight
from papilio.errors import ConfigError, DivergenceError


class WarmedMap:
    """``g(x, p)``: one period from ``x`` after ``warmup`` reset periods (module docstring).

    Parameters
    ----------
    inner
        The frozen-wake map (a :class:`papilio.analysis.periodic.PeriodMap`, or any object with
        its interface and ``rebased(x, p)``); its base state is where the warm-up starts.
    warmup
        Warm-up periods (>= 1).

    Attributes
    ----------
    inner
        The frozen-wake map about the base state.
    warmup
        Warm-up periods.

    Every other attribute (``state_names``, ``parameter_names``, ``scales``, ``x0``, ``p0``,
    ``period``, ``gauge_states``, ``case_for``, ``crossings``, ``sagittal_clearance``...) is
    the inner map's: the warm-up changes the wake, not the state, the parameters or the
    kinematics.
    """

    def __init__(self, inner: Any, warmup: int = 2) -> None:
        if isinstance(warmup, bool) or int(warmup) < 1:
            raise ConfigError(f"warmup = {warmup!r}: must be an integer >= 1 (0: use the "
                              "frozen-wake map itself)")
        if not hasattr(inner, "rebased"):
            raise ConfigError("warmup: the map has no rebased(x, p); it keeps no memory to "
                              "warm up")
        self.inner = inner
        self.warmup = int(warmup)

    def __getattr__(self, name: str) -> Any:
        # delegate the map interface to the inner map (not the private pickling lookups)
        if name in ("inner", "warmup") or name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.inner, name)

    def warmed(self, x: ArrayLike, p: ArrayLike | None = None) -> Any:
        """The inner map re-based after the warm-up periods of ``(x, p)``.

        Parameters
        ----------
        x : array_like
            Body state at the start of every warm-up period.
        p : array_like, optional
            Parameters (default ``p0``).

        Returns
        -------
        PeriodMap
            The frozen-wake map about the warmed state (wake made by the warm-up).

        Raises
        ------
        papilio.errors.DivergenceError
            A warm-up period left the case's limits.
        """
        x = np.asarray(x, dtype=float)
        p = np.asarray(self.inner.p0 if p is None else p, dtype=float)
        m = self.inner
        for _ in range(self.warmup):
            m = m.rebased(x, p)
        return m

    def fly(self, x: ArrayLike, p: ArrayLike | None = None, periods: int = 1,
            trajectory: bool = False) -> Flight:
        """Warm up, then fly ``periods`` periods from ``x`` (``PeriodMap.fly``'s flight).

        Parameters
        ----------
        x
            Body state (start of every warm-up period and of the measured flight).
        p
            Parameters (default ``p0``).
        periods
            Measured periods (flown on without resets).
        trajectory
            Keep the measured flight's samples.

        Returns
        -------
        Flight
            The measured flight (``cpu_s`` includes the warm-up); ``diverged`` set if a
            warm-up or the measured flight left the case's limits.
        """
        cpu = time.process_time()
        x = np.asarray(x, dtype=float)
        p = np.asarray(self.inner.p0 if p is None else p, dtype=float)
        try:
            m = self.warmed(x, p)
        except DivergenceError as err:
            nan = np.full(len(self.inner.state_names), np.nan)
            return Flight(state=nan, q=np.empty(0), qd=np.empty(0), energy_loss=float("nan"),
                          time=float("nan"), diverged=f"in the warm-up: {err}",
                          cpu_s=time.process_time() - cpu)
        flight = m.fly(x, p, periods=periods, trajectory=trajectory)
        flight.cpu_s = time.process_time() - cpu
        return flight

    def __call__(self, x: ArrayLike, p: ArrayLike | None = None) -> Any:
        """``g(x, p)``: the body state one measured period after ``x`` (divergence raises)."""
        flight = self.fly(x, p)
        if flight.diverged:
            raise DivergenceError(flight.diverged)
        return flight.state

    def state_at(self, x: ArrayLike, p: ArrayLike) -> Any:
        """The warmed state with body state ``x``: where the measured period starts.

        Parameters
        ----------
        x : array_like
            Body state.
        p : array_like
            Parameters.

        Returns
        -------
        papilio.simulate.SimulationState
            The state (what ``papilio trim`` saves as the orbit's start).
        """
        return self.warmed(x, p).state_at(x, p)

    def rebased(self, x: ArrayLike, p: ArrayLike, periods: int = 1) -> WarmedMap:
        """The warmed map whose base is the warmed state of ``(x, p)``.

        Parameters
        ----------
        x : array_like
            Body state.
        p : array_like
            Parameters.
        periods : int
            Must be 1 (one re-basing: the warm-up of ``(x, p)``).

        Returns
        -------
        WarmedMap
            The re-based map (same warm-up).
        """
        if periods != 1:
            raise ValueError("WarmedMap.rebased: periods must be 1")
        return WarmedMap(self.warmed(x, p), self.warmup)


def own_wake_periodicity_error(pmap: Any, x: ArrayLike, p: ArrayLike | None = None,
                               periods: int = 3) -> np.ndarray:
    """``(x_k(T) - x) / scales`` of ``periods`` periods, each from ``x``, in the wake they make.

    "Periodic with the wake it makes": period ``k`` starts from the body state ``x`` (reset)
    in the wake, lattice memory and histories that period ``k - 1`` left (carried on), the
    warm-up of :class:`WarmedMap`; period 1 starts from the map's base state. At an orbit of
    the full model (body and wake) every row is small, whatever the orbit's stability: the
    resets stop an unstable orbit from amplifying the residual of the period before
    (:func:`papilio.analysis.periodic.periodicity_error` flies on without resets and measures
    that growth too; docs/periodic.md, "Periodic in the wake it makes").

    Parameters
    ----------
    pmap
        The period map (a :class:`papilio.analysis.periodic.PeriodMap` or any map with its
        interface and ``rebased(x, p)``).
    x
        Body state at every period start (``pmap.state_names``).
    p
        Parameters (default ``pmap.p0``).
    periods
        Periods flown (>= 1).

    Returns
    -------
    numpy.ndarray
        (periods, m) scaled residuals (below 1 in magnitude: within the periodicity
        tolerances of :data:`papilio.analysis.periodic.STATE_SCALES`).

    Raises
    ------
    papilio.errors.DivergenceError
        A period left the case's limits.
    """
    if isinstance(periods, bool) or int(periods) < 1:
        raise ConfigError(f"periods = {periods!r}: must be an integer >= 1")
    x = np.asarray(x, dtype=float)
    p = np.asarray(pmap.p0 if p is None else p, dtype=float)
    rows = []
    m = pmap
    for _ in range(int(periods)):
        m = m.rebased(x, p)  # one period from x in the wake the last one left
        rows.append((np.asarray(m.x0, dtype=float) - x) / np.asarray(pmap.scales))
    return np.array(rows)


__all__ = ["WarmedMap", "own_wake_periodicity_error"]
