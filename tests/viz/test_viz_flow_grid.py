"""The Q-criterion views of a grid flow frame (papilio.viz.flow_grid) on a frame whose vortical
region is known: a ball of Q above the level at a chosen place in an uneven grid."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from papilio.io.vtk import read_vtk_xml, write_image_data
from papilio.viz.flow_grid import grid_scalar, plot_q_criterion_views, q_shadow

SHAPE = (9, 7, 5)  # nx, ny, nz: unequal, so any transposition shows
ORIGIN = np.array([-0.04, -0.03, -0.02])
SPACING = np.array([0.01, 0.01, 0.01])
BALL = (6, 4, 1)  # grid index of the ball's centre


def _frame(tmp_path: Path) -> tuple[Path, np.ndarray]:
    idx = np.stack(np.meshgrid(*[np.arange(n) for n in SHAPE], indexing="ij"), axis=-1)
    r2 = np.sum((idx - np.array(BALL)) ** 2, axis=-1)
    q = 2e5 * np.exp(-r2 / 2.0) - 1e3  # above 1e5 only at the centre and its 6 neighbours
    path = write_image_data(tmp_path / "flow_000000.vti", ORIGIN, SPACING, SHAPE,
                            {"q_criterion": q}, encoding="binary")
    return path, q


def test_grid_scalar_reads_back_the_array_in_lab_axes(tmp_path: Path) -> None:
    path, q = _frame(tmp_path)
    values, coords = grid_scalar(read_vtk_xml(path), "q_criterion")
    np.testing.assert_array_equal(values, q)
    for i in range(3):
        np.testing.assert_allclose(coords[i], ORIGIN[i] + SPACING[i] * np.arange(SHAPE[i]))


def test_q_shadow_is_the_distance_to_the_nearest_point_above_the_level(tmp_path: Path) -> None:
    _, q = _frame(tmp_path)
    above = q_shadow(q, 1e5, axis=1, from_high=True)  # looking down y: columns over (x, z)
    assert above.shape == (SHAPE[0], SHAPE[2])
    # the ball's column: the first point above the level is one cell above the centre,
    # ny - 1 - (4 + 1) = 1 cells below the top face, of ny - 1 = 6
    assert above[BALL[0], BALL[2]] == pytest.approx(1 / 6)
    assert above[BALL[0] + 1, BALL[2]] == pytest.approx(2 / 6)  # a side neighbour: the centre row
    assert np.isnan(above[0, 0]) and np.sum(np.isfinite(above)) == 5
    below = q_shadow(q, 1e5, axis=1, from_high=False)
    assert below[BALL[0], BALL[2]] == pytest.approx(3 / 6)  # index 3 from the bottom
    side = q_shadow(q, 1e5, axis=2, from_high=False)
    assert side.shape == (SHAPE[0], SHAPE[1]) and side[BALL[0], BALL[1]] == pytest.approx(0.0)


def test_plot_writes_both_views_and_refuses_an_empty_level(tmp_path: Path) -> None:
    path, _ = _frame(tmp_path)
    png = plot_q_criterion_views(path, tmp_path / "q.png", level=1e5, title="t = 0",
                                 centre=(0.0, 0.0, 0.0))
    img = mpimg.imread(png)
    assert img.shape[:2] == (552, 1320) and img[..., :3].std() > 0.01
    with pytest.raises(ValueError, match=r"largest 1.99e\+05"):
        plot_q_criterion_views(path, tmp_path / "none.png", level=1e6)
    assert not (tmp_path / "none.png").exists()
    with pytest.raises(ValueError, match="level"):
        plot_q_criterion_views(path, tmp_path / "none.png", level=0.0)
