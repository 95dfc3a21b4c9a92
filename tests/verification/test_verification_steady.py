"""Steady rectangular flat wing: lift slope against Tuck's fit of lifting-surface results."""

import pytest

from papilio.verification import steady_lift_slope, tuck_lift_slope

TOLERANCE = 0.03  # relative, on the converged mesh (issue 2)


@pytest.mark.parametrize("aspect_ratio", [4.0, 8.0])
def test_lift_slope_matches_tuck_on_converged_mesh(aspect_ratio: float) -> None:
    coarse = steady_lift_slope(aspect_ratio, n_chord=8, n_span=32)
    medium = steady_lift_slope(aspect_ratio, n_chord=16, n_span=48)
    fine = steady_lift_slope(aspect_ratio, n_chord=24, n_span=64)
    reference = float(tuck_lift_slope(aspect_ratio))
    # converged: successive refinements change the slope less and less, by < 1% at the end
    assert abs(fine - medium) < abs(medium - coarse)
    assert abs(fine - medium) / fine < 0.01
    assert abs(fine - reference) / reference < TOLERANCE


def test_lift_slope_is_below_the_elliptic_lifting_line_bound() -> None:
    # 2 pi AR / (AR + 2) bounds any planform of that aspect ratio from above (REFERENCES §4)
    import math

    for ar in (4.0, 8.0):
        assert steady_lift_slope(ar, n_chord=8, n_span=32) < 2 * math.pi * ar / (ar + 2)
