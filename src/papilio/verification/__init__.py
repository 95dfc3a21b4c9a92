"""Verification of the aerodynamics against classical theory (``papilio verify``)."""

from papilio.verification.cases import (
    VerificationResult,
    harmonic_plunge,
    impulsive_start,
    run_all,
    steady_lift_slope,
    symmetric_flapping_pair,
)
from papilio.verification.theory import (
    garrick_mean_thrust,
    theodorsen_function,
    theodorsen_plunge_lift,
    tuck_lift_slope,
    wagner_jones,
)

__all__ = [
    "VerificationResult",
    "garrick_mean_thrust",
    "harmonic_plunge",
    "impulsive_start",
    "run_all",
    "steady_lift_slope",
    "symmetric_flapping_pair",
    "theodorsen_function",
    "theodorsen_plunge_lift",
    "tuck_lift_slope",
    "wagner_jones",
]
