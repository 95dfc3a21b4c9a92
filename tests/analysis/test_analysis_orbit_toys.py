"""Orbit search and Floquet tools on periodic ODEs with known answers.

* the shooting converges to the known orbit of a forced Duffing oscillator (trim parameter and
  gauge state, like the butterfly);
* the central-difference monodromy matches the analytic ``expm(C T)`` of a rotating linear
  system and the variational monodromy of a damped Mathieu equation, whose multipliers
  multiply to ``exp(-c T)`` (Liouville);
* serial and parallel Jacobians / monodromies are identical;
* the nonlinear check reproduces ``|lambda|^2`` on a linear system (exact there).
"""

from __future__ import annotations

import numpy as np
import pytest

from papilio.analysis.flights import FlightPool
from papilio.analysis.floquet import floquet_modes, monodromy, nonlinear_check, step_study
from papilio.analysis.trim import solve_orbit
from papilio.errors import ConfigError
from papilio.verification.periodic_systems import (
    DampedMathieu,
    ForcedDuffing,
    RotatingLinearSystem,
)


def test_shooting_finds_the_known_duffing_orbit() -> None:
    sys_ = ForcedDuffing()
    res = solve_orbit(sys_, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    x_ref, p_ref = sys_.orbit()
    assert res.converged
    # the gauge state s keeps its start value; the rest is the orbit (DOP853 rtol 1e-11)
    np.testing.assert_allclose(res.x0[:2], x_ref[:2], atol=1e-7)
    assert res.x0[2] == sys_.x0[2]
    np.testing.assert_allclose(res.p0, p_ref, atol=1e-7)
    assert res.iterations >= 2 and res.history[-1]["residual_max"] <= 1e-9


def test_broyden_updates_find_the_same_orbit_with_fewer_flights() -> None:
    sys_ = ForcedDuffing()
    full = solve_orbit(sys_, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    secant = solve_orbit(sys_, tolerance=1e-9, max_iterations=60, fd_step=1e-6,
                         jacobian_refresh=4)
    assert secant.converged
    np.testing.assert_allclose(secant.x0, full.x0, atol=1e-8)
    np.testing.assert_allclose(secant.p0, full.p0, atol=1e-8)
    assert secant.flights < full.flights


def test_damped_newton_finds_the_known_duffing_orbit() -> None:
    sys_ = ForcedDuffing()
    res = solve_orbit(sys_, tolerance=1e-9, max_iterations=30, fd_step=1e-6, solver="newton")
    x_ref, p_ref = sys_.orbit()
    assert res.converged
    np.testing.assert_allclose(res.x0[:2], x_ref[:2], atol=1e-7)
    np.testing.assert_allclose(res.p0, p_ref, atol=1e-7)
    with pytest.raises(ConfigError, match="solver"):
        solve_orbit(sys_, solver="bfgs")
    # started on the orbit it stops after its first Jacobian, there (a re-trim of a shipped
    # orbit: the free-wake one's command converges at once)
    again = solve_orbit(sys_, x_start=res.x0, p_start=res.p0, tolerance=1e-6,
                        max_iterations=5, fd_step=1e-6, solver="newton")
    assert again.converged and again.iterations == 1
    np.testing.assert_array_equal(again.p0, res.p0)


def test_monodromy_matches_the_analytic_one() -> None:
    sys_ = RotatingLinearSystem()
    A = monodromy(sys_, sys_.x0, step=1e-3)
    exact = sys_.analytic_monodromy()
    # a linear map: central differences are exact up to the integration tolerance
    np.testing.assert_allclose(A, exact, rtol=0, atol=1e-8 * np.abs(exact).max())
    modes = floquet_modes(A, sys_.state_names, sys_.scales)
    np.testing.assert_allclose(np.sort_complex(modes.multipliers),
                               np.sort_complex(np.linalg.eigvals(exact)), atol=1e-8)


def test_damped_mathieu_multipliers_and_liouville() -> None:
    sys_ = DampedMathieu()
    steps, max_abs, mats = step_study(sys_, sys_.x0, steps=(1e-3, 1e-2, 1e-1))
    ref = sys_.reference_monodromy()
    for A in mats:
        np.testing.assert_allclose(A, ref, atol=1e-8)
    modes = floquet_modes(mats[1], sys_.state_names, sys_.scales)
    assert np.prod(modes.multipliers).real == pytest.approx(sys_.liouville_determinant(),
                                                            rel=1e-7)
    # the step study agrees with itself to the integration tolerance (a linear system)
    assert max(max_abs) - min(max_abs) < 1e-7
    # eps = 0.6 at w = 2 sqrt(delta) sits in the first parametric-resonance tongue:
    # one multiplier outside the unit circle despite the damping
    assert modes.max_abs > 1.0


def test_nonlinear_check_on_a_linear_system_is_exact() -> None:
    sys_ = DampedMathieu()
    A = sys_.reference_monodromy()
    modes = floquet_modes(A, sys_.state_names, sys_.scales)
    chk = nonlinear_check(sys_, sys_.x0, modes, amplitude=1e-2, periods=2)
    assert chk.simulated_growth == pytest.approx(chk.predicted_growth, rel=1e-6)


def test_serial_and_parallel_identical() -> None:
    sys_ = ForcedDuffing()
    serial = monodromy(sys_, sys_.orbit()[0], sys_.orbit()[1], step=1e-3)
    with FlightPool(workers=2) as pool:
        parallel = monodromy(sys_, sys_.orbit()[0], sys_.orbit()[1], step=1e-3, pool=pool)
        res_p = solve_orbit(sys_, tolerance=1e-9, max_iterations=30, fd_step=1e-6, pool=pool)
    np.testing.assert_array_equal(serial, parallel)
    res_s = solve_orbit(sys_, tolerance=1e-9, max_iterations=30, fd_step=1e-6)
    np.testing.assert_array_equal(res_s.x0, res_p.x0)
    np.testing.assert_array_equal(res_s.p0, res_p.p0)
    assert res_s.history == res_p.history
