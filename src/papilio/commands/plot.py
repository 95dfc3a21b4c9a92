"""``papilio plot DIR``: redraw a run's figures from DIR/results.nc into DIR/figures/.

Usage::

    papilio plot DIR [--out FIGDIR] [--vertical-axis z|y]

Draws every figure the dataset supports (:func:`papilio.viz.figures.plot_all`); when the run
also wrote VTK files (``DIR/vtk/wings.pvd``, ``wake.pvd``, ``body.pvd``), the last saved step
is drawn as a 3D view of wings and wake (``wings_and_wake.png``), and the last tracer set
(``DIR/vtk/tracers.pvd``, from ``VtkSeriesWriter.add_points("tracers", ...)``) as
``tracers.png``. Prints one line per file.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from papilio.errors import ConfigError


def _entries(pvd: Path) -> list[Any]:
    """The entries of a ParaView series file, none when the series was not written."""
    from papilio.io.vtk import read_pvd

    return read_pvd(pvd) if pvd.is_file() else []


def _last_tracers(vtk_dir: Path) -> Any:
    """The last saved tracer set (DIR/vtk/tracers.pvd) with positions, age and time, or None."""
    from types import SimpleNamespace

    import numpy as np

    from papilio.io.vtk import read_vtk_xml

    entries = _entries(vtk_dir / "tracers.pvd")
    if not entries:
        return None
    data = read_vtk_xml(vtk_dir / entries[-1].file)
    age = data["point_data"].get("age", np.zeros(len(data["points"])))
    return SimpleNamespace(positions=data["points"], age=age, time=entries[-1].time)


def _last_snapshot(vtk_dir: Path) -> Any:
    """The last saved step of DIR/vtk as a Snapshot, or None when there is none."""
    from papilio.viz.scene import snapshot_from_vtk

    entries = _entries(vtk_dir / "wings.pvd")
    if not entries:
        return None
    last = entries[-1]

    def matching(series: str) -> Path | None:
        same = [e for e in _entries(vtk_dir / f"{series}.pvd") if e.time == last.time]
        return vtk_dir / same[-1].file if same else None

    return snapshot_from_vtk(vtk_dir / last.file, matching("wake"), matching("body"), last.time)


def load_results(directory: str | Path) -> Any:
    """Open DIR/results.nc as an xarray Dataset (loaded into memory).

    Parameters
    ----------
    directory
        The run folder.

    Returns
    -------
    xarray.Dataset
        The results.

    Raises
    ------
    ConfigError
        If the folder or its results.nc is missing or is not a results dataset.
    """
    from papilio.outputs import open_results

    run_dir = Path(directory)
    if not run_dir.is_dir():
        raise ConfigError(f"DIR = {str(run_dir)!r}: no such folder (give a run folder)")
    results = run_dir / "results.nc"
    if not results.is_file():
        raise ConfigError(f"{results}: missing (run `papilio run` into this folder first)")
    try:
        data = open_results(results)
    except Exception as err:  # noqa: BLE001  (any reader failure is a bad file)
        first = (str(err).splitlines() or [type(err).__name__])[0]
        raise ConfigError(f"{results}: not a readable netCDF results file ({first})") from err
    if "time" not in data.dims:
        raise ConfigError(f"{results}: not a papilio results dataset (no 'time' dimension)")
    return data


def run_plot(args: argparse.Namespace) -> int:
    """Handler of ``papilio plot``: returns 0 after writing the figures.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code (0).
    """
    from papilio.files import output_folder
    from papilio.viz.figures import plot_all

    if not args.dir.strip():
        raise ConfigError(f"DIR = {args.dir!r}: give the run folder (it holds results.nc)")
    data = load_results(args.dir)
    # checked (and created) after the results are read: a bad DIR leaves nothing behind
    out = (output_folder(args.out) if args.out is not None
           else output_folder(str(Path(args.dir) / "figures"), "DIR/figures"))
    vtk_dir = Path(args.dir) / "vtk"
    try:
        snapshot, tracers = _last_snapshot(vtk_dir), _last_tracers(vtk_dir)
    except Exception as err:  # noqa: BLE001  (a damaged VTK folder must not stop the plots)
        first = (str(err).splitlines() or [type(err).__name__])[0]
        print(f"papilio: warning: VTK files not drawn ({first})", file=sys.stderr)
        snapshot, tracers = None, None
    paths = plot_all(data, out, snapshot=snapshot, vertical_axis=args.vertical_axis)
    if tracers is not None and len(tracers.positions):
        from papilio.viz.figures import plot_tracers

        paths.append(plot_tracers(tracers, out / "tracers.png", snapshot=snapshot))
    if not paths:
        raise ConfigError(f"{Path(args.dir) / 'results.nc'}: has none of the plotted variables")
    for p in paths:
        print(p)
    return 0


def register(subparsers: Any) -> None:
    """Add the ``plot`` subcommand.

    Parameters
    ----------
    subparsers
        The ``add_subparsers`` object of the top-level parser.
    """
    parser = subparsers.add_parser(
        "plot",
        help="redraw a run's figures from DIR/results.nc into DIR/figures/",
        description=__doc__.splitlines()[0] if __doc__ else None,
    )
    parser.add_argument("dir", metavar="DIR", help="run folder holding results.nc")
    parser.add_argument("--out", default=None, help="figure folder (default DIR/figures)")
    parser.add_argument(
        "--vertical-axis", choices=("y", "z"), default="y",
        help="axis drawn upward in the 3D wing/wake view (y for laboratory-frame VTK files)",
    )
    parser.set_defaults(handler=run_plot)
