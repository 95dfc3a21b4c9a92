"""The warmed period map (body and memory solved together) on a toy with a hidden memory.

:class:`papilio.verification.periodic_systems.MemoryDuffing` is a forced Duffing oscillator
whose low-pass memory ``w`` (a toy wake, carried from the map's base) acts back on it; its
orbit with the memory it makes is known analytically (``(a + m, 0, 0)``, ``p = 0``). The
frozen-memory map's fixed point is another point; the warmed map's is the true orbit up to
the memory left from the base, which re-basing removes.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from papilio.analysis.flights import FlightPool
from papilio.analysis.trim import solve_orbit
from papilio.analysis.warmed import WarmedMap
from papilio.errors import ConfigError
from papilio.verification.periodic_systems import ForcedDuffing, MemoryDuffing

#: Fast memory (tau / T = 0.14): the base's memory decays by exp(-T / tau) = 6e-4 per period.
TOY = MemoryDuffing(kappa=1.0, tau=0.5)


def test_the_toy_orbit_is_periodic_with_its_own_memory_only() -> None:
    x, p = TOY.orbit()
    own = replace(TOY, memory=TOY.orbit_memory(0.0))
    np.testing.assert_allclose(own.fly(x, p).state, x, atol=1e-10)  # DOP853 rtol 1e-11
    assert np.max(np.abs(TOY.fly(x, p).state - x)) > 0.1  # another memory: not periodic


def test_warmup_resets_the_body_and_carries_the_memory() -> None:
    """g(x, p) is the flight of x after two periods from x, memory carried (by hand)."""
    x, p = TOY.orbit()
    x = x + np.array([0.01, -0.02, 0.0])
    # the hand-made warm-up: each period from x with the memory of the one before
    w1 = replace(TOY, memory=TOY.fly(x, p).q[3])
    w2 = replace(TOY, memory=w1.fly(x, p).q[3])
    np.testing.assert_array_equal(WarmedMap(TOY, 2).fly(x, p).state, w2.fly(x, p).state)
    # at the orbit the warm-up converges to the orbit's memory (measured: the residual falls
    # by about 0.45 per warm-up period, the memory's decay and its coupling to the body)
    xo, po = TOY.orbit()
    r = [np.max(np.abs(TOY.fly(xo, po).state - xo))] + [
        np.max(np.abs(WarmedMap(TOY, k).fly(xo, po).state - xo)) for k in (1, 2, 3)]
    assert r[0] > r[1] > r[2] > r[3]
    assert r[3] < 0.15 * r[0]


def test_the_warmed_search_finds_the_orbit_with_its_memory() -> None:
    x_ref, p_ref = TOY.orbit()
    frozen = solve_orbit(TOY, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    assert frozen.converged
    # the frozen-memory fixed point is periodic in the base's memory, not an orbit
    assert np.max(np.abs(frozen.x0[:2] - x_ref[:2])) > 1e-2
    errors = []
    for updates in (1, 2, 3):
        warmed = solve_orbit(WarmedMap(TOY, 2), tolerance=1e-9, max_iterations=30,
                             fd_step=1e-6, wake_updates=updates)
        assert warmed.converged
        errors.append(np.max(np.abs(np.r_[warmed.x0[:2] - x_ref[:2], warmed.p0 - p_ref])))
    # each re-basing on the warmed state removes most of what is left of the base's memory
    # (measured: 1.1e-3, 1.3e-4, 1.6e-5; a factor 0.12 per re-basing)
    assert errors[0] > 5 * errors[1] > 25 * errors[2]
    assert errors[2] < 1e-4  # of the orbit's amplitude a = 0.5
    # flown on from its own warmed memory, the orbit stays periodic
    end = warmed.pmap.warmed(warmed.x0, warmed.p0).fly(warmed.x0, warmed.p0, periods=3)
    np.testing.assert_allclose(end.state[:2], warmed.x0[:2], atol=1e-4)


# CI's slow step: a process pool (tests/analysis/test_analysis_orbit_toys.py's serial-equals-
# parallel test stays in the default run)
@pytest.mark.slow
def test_warmed_serial_and_parallel_identical() -> None:
    g = WarmedMap(TOY, 2)
    pts = [(np.array([0.7 + 0.01 * k, 0.0, 0.0]), np.array([0.001 * k])) for k in range(3)]
    serial = FlightPool(workers=1).fly_many(g, pts)
    with FlightPool(workers=2) as pool:
        parallel = pool.fly_many(g, pts)
    for a, b in zip(serial, parallel, strict=True):
        np.testing.assert_array_equal(a.state, b.state)


def test_warmed_map_refuses_bad_input() -> None:
    with pytest.raises(ConfigError, match="warmup"):
        WarmedMap(TOY, 0)
    with pytest.raises(ConfigError, match="rebased"):
        WarmedMap(ForcedDuffing(), 1)
