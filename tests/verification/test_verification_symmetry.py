"""A mirror-symmetric pair of wings flapping symmetrically: no side force, no rolling moment."""

from papilio.verification import symmetric_flapping_pair

ROUND_OFF = 1e-12  # relative to the largest force (and force x semispan)


def test_symmetric_pair_has_no_side_force_or_rolling_moment() -> None:
    side, roll = symmetric_flapping_pair(n_chord=4, n_span=6, steps=60, wake="free")
    assert side < ROUND_OFF
    assert roll < ROUND_OFF
