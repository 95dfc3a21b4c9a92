"""Impulsively started wing of large aspect ratio against Wagner's function (Jones)."""

import numpy as np
import pytest

from papilio.verification import impulsive_start, wagner_jones
from papilio.verification.cases import QUASI_2D_ASPECT_RATIO

TOLERANCE = 0.03  # relative, for s >= 2 semichords (issue 2)


@pytest.fixture(scope="module")
def indicial() -> tuple[np.ndarray, np.ndarray]:
    # 8 chordwise panels, U dt = c / 8 (a wake panel as long as the last bound panel)
    t, cl, cl_ss = impulsive_start(
        QUASI_2D_ASPECT_RATIO, n_chord=8, n_span=4, dt=1.0 / 8.0, until=6.0, wake="rigid"
    )
    return 2.0 * t, cl / cl_ss


def test_indicial_lift_follows_wagner_from_two_semichords(indicial) -> None:
    s, ratio = indicial
    later = s >= 2.0 - 1e-9
    error = np.abs(ratio[later] / wagner_jones(s[later]) - 1.0)
    assert error.max() < TOLERANCE


def test_indicial_lift_rises_monotonically_towards_steady(indicial) -> None:
    s, ratio = indicial
    after_impulse = ratio[2:]  # the first steps carry the added-mass impulse of the start
    assert np.all(np.diff(after_impulse) > 0)
    assert after_impulse[-1] < 1.0


def test_free_and_rigid_wakes_agree_for_a_small_angle() -> None:
    _, rigid, ss = impulsive_start(200.0, alpha_deg=2.0, n_chord=4, n_span=8, dt=0.25,
                                   until=4.0, wake="rigid")
    _, free, _ = impulsive_start(200.0, alpha_deg=2.0, n_chord=4, n_span=8, dt=0.25,
                                 until=4.0, wake="free")
    # roll-up is a second-order effect at 2 deg: within 1% of the steady lift
    assert np.abs(free - rigid).max() / ss < 0.01
