"""Figures of a flow field on a uniform grid: the Q-criterion's vortical regions, seen from above
and from the side.

Yokoyama et al. 2013 (Figs. 11-13) draw the vortices around the butterfly as isosurfaces of the
Q-criterion (``Q = (|Omega|^2 - |S|^2) / 2 > 0``, rotation over strain; their level 1e5 s^-2).
This figure draws the same regions as projections: for each view the set of grid columns in
which ``Q`` exceeds the level somewhere (the shadow the isosurfaces cast along the view's
axis), shaded by how far along that axis the nearest such point lies, so that what is above
(or in front) reads darker. It needs no 3D surface extraction and shows the whole box at once;
it is a projection, not a rendering, so vortices that overlap in a view merge in it.

The grid is papilio's ``.vti`` flow frame (:meth:`papilio.io.vtk.VtkSeriesWriter.add_flow_field`,
written by the Navier-Stokes model): lab axes, ``x`` downstream, ``y`` up, ``z`` to the
butterfly's right; point data ``q_criterion`` [s^-2].
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from papilio.viz.canvas import agg_figure, save_png

#: Yokoyama et al. 2013's isosurface level (Figs. 11-13) [s^-2].
YOKOYAMA2013_Q_LEVEL = 1e5

#: The two views: (title, axis looked along, viewer at that axis's high end, horizontal
#: axis, vertical axis); lab axes x downstream, y up, z to the right.
VIEWS: tuple[tuple[str, int, bool, int, int], ...] = (
    ("from above (dorsal)", 1, True, 0, 2),
    ("from the left side", 2, False, 0, 1),
)
_AXIS_NAMES = ("x", "y", "z")


def grid_scalar(frame: dict[str, Any], name: str
                ) -> tuple[NDArray[np.float64], list[NDArray[np.float64]]]:
    """A scalar of a ``.vti`` frame as an ``(nx, ny, nz)`` array, with the grid's coordinates.

    Parameters
    ----------
    frame
        :func:`papilio.io.vtk.read_vtk_xml` of an ImageData file.
    name
        The point-data array (e.g. ``"q_criterion"``).

    Returns
    -------
    values : ndarray, shape (nx, ny, nz)
        The scalar at the grid points.
    coordinates : list of ndarray
        The points' x, y and z [m] (``origin + spacing * index``).

    Raises
    ------
    KeyError
        If the frame has no point data ``name``.
    """
    from papilio.io.vtk import image_point_array

    values = np.asarray(image_point_array(frame, name), dtype=float)
    coords = [frame["origin"][i] + frame["spacing"][i] * np.arange(values.shape[i])
              for i in range(3)]
    return values, coords


def q_shadow(q: NDArray[np.float64], level: float, axis: int, from_high: bool = True
             ) -> NDArray[np.float64]:
    """Where, along ``axis``, each grid column first has ``Q > level``.

    Parameters
    ----------
    q
        ``(nx, ny, nz)`` Q-criterion [s^-2].
    level
        The isosurface level [s^-2].
    axis
        The axis looked along (0, 1 or 2).
    from_high
        The viewer is at the axis's high end (``y``: from above), else at its low end.

    Returns
    -------
    ndarray
        For each column (the other two axes, in order), the index distance from the viewer to
        the first point above the level, divided by the axis's length (0: at the near face,
        1: the far face); NaN where the column never exceeds the level.
    """
    inside = q > level
    if from_high:
        inside = np.flip(inside, axis=axis)
    n = q.shape[axis]
    first = np.argmax(inside, axis=axis).astype(float)
    first[~inside.any(axis=axis)] = np.nan
    return first / max(n - 1, 1)


def plot_q_criterion_views(frame_path: str | os.PathLike[str], out: str | os.PathLike[str],
                           level: float = YOKOYAMA2013_Q_LEVEL, title: str = "",
                           centre: tuple[float, float, float] | None = None) -> Path:
    """Draw a ``.vti`` flow frame's ``Q > level`` regions from above and from the side.

    Parameters
    ----------
    frame_path
        A ``.vti`` frame with point data ``q_criterion`` [s^-2] (papilio's Navier-Stokes
        output).
    out
        The PNG to write (atomically).
    level
        The Q level [s^-2] (default Yokoyama et al. 2013's 1e5).
    title
        Figure title (e.g. the time of the frame).
    centre
        A point [m] marked with a cross in both views (e.g. the thorax's centre of mass).

    Returns
    -------
    Path
        The PNG written.

    Raises
    ------
    ValueError
        If ``level`` is not positive, or no point of the frame exceeds it (the message gives
        the frame's largest Q).
    """
    from papilio.io.vtk import read_vtk_xml

    if not level > 0:
        raise ValueError(f"level = {level!r}: must be > 0 s^-2")
    q, coords = grid_scalar(read_vtk_xml(frame_path), "q_criterion")
    if not np.any(q > level):
        raise ValueError(f"{os.fspath(frame_path)}: no point has Q > {level:.3g} s^-2 "
                         f"(largest {np.max(q):.3g})")
    fig = agg_figure((11.0, 4.6))
    axes = fig.subplots(1, len(VIEWS))
    image = None
    for ax, (name, along, from_high, horiz, vert) in zip(axes, VIEWS, strict=True):
        depth = q_shadow(q, level, along, from_high)
        # depth's axes are the two remaining axes in increasing order
        rest = [a for a in range(3) if a != along]
        grid = depth if rest == [horiz, vert] else depth.T
        mm = [1e3 * c for c in coords]
        image = ax.pcolormesh(mm[horiz], mm[vert], grid.T, cmap="viridis_r", vmin=0.0,
                              vmax=1.0, shading="nearest")
        if centre is not None:
            ax.plot(1e3 * centre[horiz], 1e3 * centre[vert], "k+", ms=10)
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel(f"{_AXIS_NAMES[horiz]} [mm]")
        ax.set_ylabel(f"{_AXIS_NAMES[vert]} [mm]")
    assert image is not None
    fig.colorbar(image, ax=list(axes), shrink=0.8,
                 label=f"depth of the first Q > {level:.2g} s$^{{-2}}$ (0 near, 1 far)")
    if title:
        fig.suptitle(title)
    return save_png(fig, out, dpi=120)
