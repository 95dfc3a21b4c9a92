"""The orbit search never flies kinematics whose plates cross (papilio.analysis.trim,
"Crossing wings"), on the forced Duffing toy whose orbit is known (p = 0 from p = 0.15).

The toy gets a ``crossings(p)`` like :meth:`papilio.analysis.periodic.PeriodMap.crossings`:
a forbidden region of its trim parameter stands in for kinematics that make the wings cross.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest

from papilio.analysis.trim import solve_orbit
from papilio.errors import ConfigError
from papilio.verification.periodic_systems import ForcedDuffing


@dataclass
class _Fenced(ForcedDuffing):
    """Forced Duffing whose parameter values ``p < below`` or ``p > above`` "cross"."""

    below: float = -np.inf
    above: float = np.inf
    flown: list[float] = field(default_factory=list)

    def crossings(self, p: np.ndarray) -> list[str]:
        v = float(np.asarray(p)[0])
        return ["p out of the fence"] if (v < self.below or v > self.above) else []

    def fly(self, x, p=None, periods=1, trajectory=False):  # type: ignore[no-untyped-def]
        self.flown.append(float(np.asarray(self.p0 if p is None else p)[0]))
        return super().fly(x, p, periods, trajectory)


def test_a_fence_away_from_the_path_changes_nothing() -> None:
    free = solve_orbit(ForcedDuffing(), tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    fenced = _Fenced(above=0.3)
    res = solve_orbit(fenced, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    assert res.converged and res.rejected == 0
    np.testing.assert_array_equal(res.p0, free.p0)
    np.testing.assert_array_equal(res.x0, free.x0)


def test_the_search_stops_at_the_fence_without_flying_past_it() -> None:
    # the orbit (p = 0) lies beyond the fence at 0.05: the search must end on the allowed
    # side, never having flown a crossing point, with the rejections counted
    fenced = _Fenced(below=0.05)
    res = solve_orbit(fenced, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    assert not res.converged
    assert res.rejected >= 1
    assert min(fenced.flown) >= 0.05
    assert 0.05 <= res.p0[0] < 0.15  # moved towards the orbit, stopped at the fence
    # a forward-difference column at the fence is taken backwards: the fence is reachable
    assert res.p0[0] == pytest.approx(0.05, abs=0.02)


@dataclass
class _Cleared(_Fenced):
    """Also a clearance like ``PeriodMap.sagittal_clearance``: ``(p - edge)`` metres."""

    edge: float = 0.05

    def sagittal_clearance(self, p: np.ndarray) -> float:
        return float(np.asarray(p)[0]) - self.edge


def test_the_clearance_residual_slides_the_search_along_the_boundary() -> None:
    # clearance negative below p = 0.05, the barrier (reported crossing) below 0.045: the
    # search slides to the edge (the barrier alone stops wherever its steps first cross)
    toy = _Cleared(below=0.045)
    res = solve_orbit(toy, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    assert min(toy.flown) >= 0.045
    assert res.p0[0] == pytest.approx(0.05, abs=1e-4)
    assert not res.converged  # the orbit (p = 0) is on the forbidden side


def test_a_start_that_crosses_is_refused() -> None:
    with pytest.raises(ConfigError, match="start kinematics make the wings cross"):
        solve_orbit(_Fenced(above=0.1), tolerance=1e-9, max_iterations=5, fd_step=1e-6)


def test_the_check_can_be_turned_off() -> None:
    fenced = _Fenced(below=0.05)
    res = solve_orbit(fenced, tolerance=1e-9, max_iterations=30, fd_step=1e-6,
                      avoid_crossing=False)
    assert res.converged and res.rejected == 0 and min(fenced.flown) < 0.05


@dataclass
class _Rebasing(ForcedDuffing):
    """A toy whose ``rebased`` map starts from the flown end state (as PeriodMap's does)."""

    start: np.ndarray | None = None
    first_flights: list[np.ndarray] = field(default_factory=list)
    rebases: int = 0

    @property
    def x0(self) -> np.ndarray:  # type: ignore[override]
        return ForcedDuffing().x0 if self.start is None else self.start

    def fly(self, x, p=None, periods=1, trajectory=False):  # type: ignore[no-untyped-def]
        if not self.first_flights or len(self.first_flights) <= self.rebases:
            self.first_flights.append(np.array(x, dtype=float))
        return super().fly(x, p, periods, trajectory)

    def rebased(self, x, p, periods=1):  # type: ignore[no-untyped-def]
        end = self.fly(x, p, periods).state
        return _Rebasing(start=end, first_flights=self.first_flights,
                         rebases=self.rebases + 1)


def test_a_wake_update_after_an_unconverged_stage_keeps_the_stage_solution() -> None:
    # one iteration per stage cannot converge from this start: the next stage must start
    # from the stage's solution (its non-gauge states), not from the flown end state, with
    # the gauge s taken from the new base
    toy = _Rebasing()
    res = solve_orbit(toy, tolerance=1e-12, max_iterations=1, fd_step=1e-6, wake_updates=2)
    assert len(toy.first_flights) == 3
    stage0, stage1 = toy.first_flights[0], toy.first_flights[1]
    end0 = ForcedDuffing().fly(*_solution_of_one_iteration()).state
    np.testing.assert_allclose(stage1[:2], _solution_of_one_iteration()[0][:2], rtol=1e-12)
    assert stage1[2] == end0[2]  # the gauge moved with the base
    assert not np.allclose(stage1[:2], end0[:2])  # not the flown end state
    assert stage0[2] == ForcedDuffing().x0[2]
    assert res.iterations >= 3


def _solution_of_one_iteration() -> tuple[np.ndarray, np.ndarray]:
    one = solve_orbit(ForcedDuffing(), tolerance=1e-12, max_iterations=1, fd_step=1e-6)
    return one.x0, one.p0
