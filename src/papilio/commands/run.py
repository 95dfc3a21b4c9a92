"""``papilio run CASE --out DIR``: run a case file and write ``DIR/results.nc``.

Usage::

    papilio run cases/yokoyama2013_tethered.toml --out out/tethered [--flaps N] [--json]
                                                 [--quiet] [--resume]

The case is validated before anything is computed or created: a bad case prints one line and
exits with code 2, leaving no output folder. The results are written through a temporary file
(``os.replace``), so no half-written ``results.nc`` is left. A diverging run writes its results
up to the divergence, then reports it on one line naming the time (exit code 2). Progress: one
line per flap on stderr (a tqdm bar when stderr is a terminal) unless ``--quiet``.

Other files: ``DIR/checkpoint.npz`` every ``output.checkpoint_every_flaps`` flaps (atomic;
:class:`papilio.simulate.checkpoint.SimulationState`), from which ``--resume`` continues to the
same results as an uninterrupted run (a checkpoint of another case is refused, naming what
differs; ``--flaps`` may be raised); with the vortex lattice, VTK frames of the wings, wake and
body every ``output.vtk_every_steps`` steps in ``DIR/vtk/`` (``wings.pvd``, ``wake.pvd``,
``body.pvd``); the figures of :func:`papilio.viz.figures.plot_all` with a 3D view of the last
instant. The summary lists every file written (``files``).
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import shlex
import signal
import sys
import threading
import time as _time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Protocol

from papilio.commands.options import add_subcommand
from papilio.errors import ConfigError, DivergenceError, Interrupted
from papilio.files import atomic_write_text, output_folder, remove_stale_temporaries


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``run`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The program's subcommand parsers.
    """
    p = add_subcommand(subparsers, "run", "run a case file (TOML) and write DIR/results.nc",
                       __doc__)
    p.add_argument("case", help="case file (TOML), e.g. cases/yokoyama2013_tethered.toml")
    p.add_argument("--out", required=True, help="output folder (created after validation)")
    p.add_argument("--flaps", type=int, default=None, help="number of flaps (overrides the case)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--resume", action="store_true",
                   help="continue from DIR/checkpoint.npz (same case; --flaps may be raised)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace another run's results in DIR (its files are removed first)")
    p.set_defaults(handler=main)


#: The checkpoint's file name in the output folder.
CHECKPOINT = "checkpoint.npz"


def progress_printer(n_flaps: int, lead: int, quiet: bool, done: int = 0
                     ) -> tuple[Callable[..., None] | None, Callable[[], None]]:
    """A per-flap progress callback and its closer.

    A tqdm bar when stderr is a terminal, else one plain line per flap on stderr; nothing when
    ``quiet``. ``done``: flaps already run (a resumed run; lead-in flaps included).

    Parameters
    ----------
    n_flaps : int
        Flaps to run.
    lead : int
        Prescribed lead-in flaps before them (free flight).
    quiet : bool
        Print nothing.
    done : int
        See above.

    Returns
    -------
    callback : callable or None
        Called after each flap (None when quiet).
    close : callable
        Closes the bar.
    """
    if quiet:
        return None, lambda: None
    if sys.stderr.isatty():
        try:
            from tqdm import tqdm

            bar = tqdm(total=n_flaps + lead, initial=done, unit="flap", file=sys.stderr)

            def tick(flap: int, total: int, t: float) -> None:
                bar.update(1)
                bar.set_postfix(t=f"{t:.4f} s")

            return tick, bar.close
        except ImportError:  # pragma: no cover - tqdm is a dependency
            pass

    def line(flap: int, total: int, t: float) -> None:
        if flap > 0:
            label = f"flap {flap}/{total}"
        else:
            label = f"prescribed lead-in flap {flap + lead}/{lead}"
        print(f"papilio run: {label} done, t = {t:.5f} s", file=sys.stderr, flush=True)

    return line, lambda: None


def write_figures(dataset: Any, out: Path, snapshot: Any | None = None) -> list[str]:
    """Call ``papilio.viz.figures.plot_all`` if it exists; figure paths (else []).

    ``snapshot``: the wings and wake (:class:`papilio.viz.scene.Snapshot`) for the 3D view.

    Parameters
    ----------
    dataset : xarray.Dataset
        The results.
    out : pathlib.Path
        Output folder.
    snapshot : papilio.viz.scene.Snapshot, optional
        See above.

    Returns
    -------
    list of str
        Paths of the figures.
    """
    try:
        figures = importlib.import_module("papilio.viz.figures")
    except ImportError:
        return []
    plot_all = getattr(figures, "plot_all", None)
    if plot_all is None:
        return []
    if snapshot is None:
        return [str(p) for p in plot_all(dataset, out)]
    return [str(p) for p in plot_all(dataset, out, snapshot=snapshot)]


def is_vortex_lattice(aero: Any) -> bool:
    """Whether ``aero`` is a :class:`papilio.aero.vlm.VortexLatticeModel`.

    Parameters
    ----------
    aero : object
        An aerodynamics model.

    Returns
    -------
    bool
        Whether it is a vortex lattice.
    """
    from papilio.aero.vlm import VortexLatticeModel

    return isinstance(aero, VortexLatticeModel)


def body_poses(sim: Any) -> dict[str, Any]:
    """The bodies' poses (lab frame = the aerodynamics model's frame) at the loop's state.

    Parameters
    ----------
    sim : papilio.simulate.Simulation
        The simulation.

    Returns
    -------
    dict
        Body name to its pose (position [m], rotation), lab frame.
    """
    return sim.system.body_states(sim.loop.q, sim.loop.qd, frame="lab")


def model_snapshot(sim: Any) -> Any | None:
    """The wings, wake and body of ``sim`` now, for 3D views (None without a vortex lattice).

    Parameters
    ----------
    sim : papilio.simulate.Simulation
        The simulation.

    Returns
    -------
    papilio.viz.scene.Snapshot or None
        The snapshot.
    """
    if not is_vortex_lattice(sim.aero):
        return None
    from papilio.io.vtk import butterfly_body_shapes
    from papilio.viz.scene import snapshot_from_model

    return snapshot_from_model(sim.aero, sim.loop.t, body_poses=body_poses(sim),
                               body_shapes=butterfly_body_shapes(sim.case.butterfly))


class RunExtra(Protocol):
    """Something a command adds to a run (e.g. the demo's animation and flow field)."""

    def install(self, sim: Any) -> None:
        """Add hooks to ``sim.loop`` before the run.

        Parameters
        ----------
        sim : papilio.simulate.Simulation
            The simulation about to run.
        """

    def finish(self, sim: Any, out: Path) -> list[str]:
        """Write its files into ``out`` after the run (also after a divergence); paths.

        Parameters
        ----------
        sim : papilio.simulate.Simulation
            The finished (or diverged) simulation.
        out : pathlib.Path
            Output folder.

        Returns
        -------
        list of str
            Paths of the files written.
        """


class RunOutputs:
    """The files a run writes besides the results file: checkpoints and VTK frames.

    Parameters
    ----------
    sim
        The simulation (fresh or restored from ``resumed``).
    out
        The output folder.
    resumed
        The checkpoint the run continues from (VTK series are continued from its time).
    """

    def __init__(self, sim: Any, out: Path, resumed: Any | None = None) -> None:
        self.sim = sim
        self.out = out
        self.files: list[str] = []
        self.checkpoint_s: list[float] = []
        self.vtk = None
        case = sim.case
        every = case.vtk_every_steps
        if every and is_vortex_lattice(sim.aero):
            from papilio.io.vtk import VtkSeriesWriter, butterfly_body_shapes

            self.vtk = VtkSeriesWriter(out, body_shapes=butterfly_body_shapes(case.butterfly))
            if resumed is not None and "vtk" in resumed.meta:
                self.vtk.restore(resumed.meta["vtk"])
            sim.loop.add_hook(self._frame, every=every)
        elif every and getattr(sim.aero, "checkpoint_kind", None) == "navier_stokes":
            # the Navier-Stokes model's flow on its grid (velocity, vorticity, Q) as .vti
            from papilio.io.vtk import VtkSeriesWriter

            self.vtk = VtkSeriesWriter(out)
            if resumed is not None and "vtk" in resumed.meta:
                self.vtk.restore(resumed.meta["vtk"])
            sim.loop.add_hook(self._flow_frame, every=every)

    def _frame(self, loop: Any) -> None:
        assert self.vtk is not None
        paths = self.vtk.add_step(loop.t, loop.aero, loads=loop.loads.surfaces,
                                  body_poses=body_poses(self.sim))
        self.files.extend(str(p) for p in paths)

    def _flow_frame(self, loop: Any) -> None:
        assert self.vtk is not None
        path = self.vtk.add_flow_field("flow", loop.t, loop.coupling.aero.flow_field())
        self.files.append(str(path))

    def on_flap(self, sim: Any) -> None:
        """Save ``DIR/checkpoint.npz`` when ``output.checkpoint_every_flaps`` flaps are done.

        Parameters
        ----------
        sim : papilio.simulate.Simulation
            The running simulation.
        """
        every = sim.case.checkpoint_every_flaps
        if not every or sim.flaps_done % every:
            return
        self.save_checkpoint(sim)

    def save_checkpoint(self, sim: Any) -> None:
        """Save ``DIR/checkpoint.npz`` now (with the VTK writer's state).

        Parameters
        ----------
        sim : papilio.simulate.Simulation
            The running simulation.
        """
        start = _time.perf_counter()
        meta = {} if self.vtk is None else {"vtk": self.vtk.state()}
        path = str(sim.state(meta).save(self.out / CHECKPOINT))
        self.checkpoint_s.append(_time.perf_counter() - start)
        if path not in self.files:
            self.files.append(path)

    def close(self) -> list[str]:
        """Finish the VTK series; every file written (frames, ``.pvd``, checkpoint).

        Returns
        -------
        list of str
            Paths of the files written.
        """
        if self.vtk is not None:
            for p in self.vtk.close():
                if str(p) not in self.files:
                    self.files.append(str(p))
        return list(self.files)


def format_summary(summary: dict[str, Any]) -> str:
    """Plain-text summary, one ``key: value`` per line.

    Parameters
    ----------
    summary : dict
        The run's summary.

    Returns
    -------
    str
        The text.
    """
    lines = []
    for k, val in summary.items():
        if k == "files" and isinstance(val, list):
            lines.append(f"files: {len(val)}")
            lines.extend(f"  {x}" for x in group_files(val))
            continue
        if isinstance(val, float):
            lines.append(f"{k}: {val:.6g}")
        elif isinstance(val, list):
            items = ", ".join(f"{x:.4g}" if isinstance(x, float) else str(x) for x in val)
            lines.append(f"{k}: [{items}]")
        else:
            lines.append(f"{k}: {val}")
    return "\n".join(lines)


def divergence_line(err: DivergenceError) -> str:
    """One line ``the run diverged at t = T s: why`` for a :class:`DivergenceError`.

    Parameters
    ----------
    err : papilio.errors.DivergenceError
        The error.

    Returns
    -------
    str
        The line.
    """
    import re

    why = re.sub(r"^t = [^:]*s: ", "", " ".join(str(err).split()))
    when = "" if err.time is None else f" at t = {err.time:.6g} s"
    return f"the run diverged{when}: {why}"


def group_files(paths: Sequence[str]) -> list[str]:
    """File paths with numbered series (``wings_000000.vtp`` ...) folded into one line.

    Parameters
    ----------
    paths : sequence of str
        File paths.

    Returns
    -------
    list of str
        One line per file or per numbered series.
    """
    import re

    groups: dict[tuple[str, str], list[str]] = {}
    order: list[tuple[str, str]] = []
    for p in paths:
        m = re.fullmatch(r"(.*_)(\d{6})(\.\w+)", p)
        key = (m.group(1), m.group(3)) if m else (p, "")
        if key not in groups:
            groups[key] = []
            order.append(key)
        groups[key].append(m.group(2) if m else "")
    out = []
    for key in order:
        nums = groups[key]
        if key[1] == "":
            out.append(key[0])
        elif len(nums) == 1:
            out.append(f"{key[0]}{nums[0]}{key[1]}")
        else:
            out.append(f"{key[0]}{{{min(nums)}..{max(nums)}}}{key[1]} ({len(nums)} files)")
    return out


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(x) for k, x in value.items()}
    if isinstance(value, list):
        return [_clean(x) for x in value]
    return value


def _finish(sim: Any, out: Path, ds: Any, extras: Sequence[RunExtra],
            summary_file: str | None, files: list[str], summary: dict[str, Any]
            ) -> dict[str, Any]:
    """Figures (when ``ds`` is given), the extras, the summary file; returns the summary."""
    if ds is not None:
        figures = write_figures(ds, out / "figures", model_snapshot(sim))
        if figures:
            summary["figures"] = figures
            files.extend(figures)
    for extra in extras:
        files.extend(extra.finish(sim, out))
        summary.update(getattr(extra, "summary", {}))
    if summary_file:
        files.append(str(out / summary_file))
    summary["files"] = files
    summary = _clean(summary)
    if summary_file:
        atomic_write_text(out / summary_file, json.dumps(summary, indent=2) + "\n")
    return summary


#: The list of files a run wrote (JSON), so that ``--overwrite`` removes exactly those.
MANIFEST = ".papilio-files.json"
#: Files of a run found by name (besides those the manifest lists): they mark a folder as
#: holding a run's results, and ``--overwrite`` removes them.
RUN_FILES = ("results.nc", CHECKPOINT, "summary.json", MANIFEST)
RUN_PATTERNS = ("vtk/*.pvd", "vtk/*_[0-9][0-9][0-9][0-9][0-9][0-9].vt[pi]", "figures/*.png")


def previous_run_files(out: Path) -> list[Path]:
    """The files of an earlier run in ``out``: its manifest's list and the known names.

    Parameters
    ----------
    out : pathlib.Path
        The output folder.

    Returns
    -------
    list of pathlib.Path
        Files inside ``out`` (never outside it), resolved (the manifest lists them from the
        working folder of that run, ``out`` may be relative), sorted.
    """
    found: set[Path] = set()
    manifest = out / MANIFEST
    if manifest.is_file():
        try:
            listed = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            listed = []
        root = out.resolve()
        for f in listed if isinstance(listed, list) else []:
            p = Path(str(f))
            p = p if p.is_absolute() else Path.cwd() / p
            if p.resolve().is_relative_to(root) and p.is_file():  # never outside the folder
                found.add(p)
    found.update(out / n for n in RUN_FILES if (out / n).is_file())
    for pattern in RUN_PATTERNS:
        found.update(p for p in out.glob(pattern) if p.is_file())
    return sorted({p.resolve() for p in found})


def claim_output_folder(out: Path, overwrite: bool, resume: bool) -> list[Path]:
    """Make ``out`` ready for a run.

    A folder holding another run's results (:func:`previous_run_files`) is refused unless
    ``overwrite`` (its files are removed first, the user's other files are kept) or ``resume``
    (the run continues it). Temporary files of a killed run are removed in any case.

    Parameters
    ----------
    out : pathlib.Path
        The output folder (exists).
    overwrite, resume : bool
        The command-line options.

    Returns
    -------
    list of pathlib.Path
        The files removed.

    Raises
    ------
    papilio.errors.ConfigError
        A folder with results and neither option, or both options.
    """
    if overwrite and resume:
        raise ConfigError("--overwrite and --resume: give one of them (--resume continues the "
                          "run in the folder, --overwrite replaces it)")
    removed = remove_stale_temporaries(out)
    old = previous_run_files(out)
    if old and not (overwrite or resume):
        root = out.resolve()
        names = ", ".join(sorted({p.relative_to(root).parts[0] for p in old})[:4])
        raise ConfigError(f"--out = {str(out)!r}: holds the results of another run ({names}); "
                          "give --overwrite to replace them or --resume to continue that run")
    if overwrite:
        for p in old:
            p.unlink(missing_ok=True)
            removed.append(p)
        for sub in ("vtk", "figures"):
            if (out / sub).is_dir() and not any((out / sub).iterdir()):
                (out / sub).rmdir()
    return removed


class StopRequest:
    """Ctrl-C during a run: stop at the next step boundary instead of anywhere.

    The first SIGINT sets :attr:`requested` (and says so on stderr); the step loop's hook
    :meth:`check` then raises :class:`papilio.errors.Interrupted` after the step, where the
    state is complete (a checkpoint of it resumes exactly). A second Ctrl-C stops at once.
    Only in the main thread (elsewhere signals cannot be caught and nothing changes).
    """

    def __init__(self) -> None:
        self.requested = False
        self._previous: Any = None

    def __enter__(self) -> StopRequest:
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)

    def _handle(self, signum: int, frame: Any) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print("papilio: stopping after this step (Ctrl-C again to stop at once)",
              file=sys.stderr, flush=True)

    def check(self, loop: Any) -> None:
        """Step-loop hook: raise :class:`papilio.errors.Interrupted` if a stop was asked.

        Parameters
        ----------
        loop : papilio.simulate.StepLoop
            The loop, after a complete step.
        """
        if self.requested:
            raise Interrupted(f"interrupted at t = {loop.t:.6g} s (step {loop.n_steps})",
                              time=loop.t)


def _write_manifest(out: Path, files: list[str]) -> None:
    atomic_write_text(out / MANIFEST, json.dumps(sorted(set(files)), indent=1) + "\n")


def execute(case: Any, out: Path, as_json: bool, quiet: bool,
            summary_file: str | None = None, divergence_ok: bool = False,
            resume: bool = False, extras: Sequence[RunExtra] = (), overwrite: bool = False,
            resume_command: str | None = None) -> int:
    """Run a validated case into ``out`` and print its summary (shared with ``demo``).

    ``divergence_ok``: a diverging run (e.g. the demo's free flight tumbling, Yokoyama et al.
    2013's finding) still writes its results and summary (with ``diverged_at_s``) and returns
    0; otherwise the results up to the divergence are written and a one-line
    :class:`~papilio.errors.DivergenceError` (naming the time) is raised (exit code 2).
    ``resume``: continue from ``out/checkpoint.npz``; ``overwrite``: replace another run's
    results in ``out`` (:func:`claim_output_folder`). ``extras``: see :class:`RunExtra`.

    Ctrl-C stops the run at the next step boundary (:class:`StopRequest`): the checkpoint and
    the results up to then are written and :class:`~papilio.errors.Interrupted` is raised
    (exit code 130), saying how to continue (``resume_command``, when given).

    Parameters
    ----------
    case : papilio.io.case.Case
        The validated case.
    out : pathlib.Path
        Output folder (created).
    as_json : bool
        Print the summary as one JSON object.
    quiet : bool
        No progress lines.
    summary_file : str, optional
        Also write the summary as JSON to this file name in ``out``.
    divergence_ok : bool
        See above.
    resume : bool
        See above.
    extras : sequence of RunExtra
        See above.
    overwrite : bool
        See above.
    resume_command : str, optional
        The command that continues the run, for the message of a Ctrl-C.

    Returns
    -------
    int
        Exit code (0; errors are raised, Ctrl-C as :class:`~papilio.errors.Interrupted`).
    """
    from papilio.simulate import Simulation, write_dataset
    from papilio.simulate.checkpoint import SimulationState
    from papilio.simulate.limits import check_disk, check_run

    check_run(case)  # the hard limits before the folder is created
    check_disk(case, out)
    out = output_folder(str(out))
    removed = claim_output_folder(out, overwrite, resume)
    state = None
    if resume:
        ck = out / CHECKPOINT
        if not ck.exists():
            raise ConfigError(f"--resume: no checkpoint {str(ck)!r} to continue from")
        state = SimulationState.load(ck)
        sim = Simulation.from_state(case, state)  # ConfigError if the case differs
    else:
        sim = Simulation(case)
    if removed and not quiet:
        print(f"papilio: removed {len(removed)} files of an earlier run in {out}",
              file=sys.stderr)
    tick, close = progress_printer(case.time.flaps, sim.lead_flaps, quiet, sim.flaps_done)
    outputs = RunOutputs(sim, out, state)
    for extra in extras:
        extra.install(sim)
    stop = StopRequest()
    sim.loop.add_hook(stop.check, every=1)  # last: the step's frames are written first
    results = str(out / "results.nc")
    try:
        with stop:
            result = sim.run(progress=tick, on_flap=outputs.on_flap)
    except Interrupted as err:
        close()
        outputs.save_checkpoint(sim)
        files = outputs.close()
        write_dataset(sim.result().dataset, results)
        files.append(results)
        _write_manifest(out, files)
        how = (f"; continue with: {resume_command} --resume" if resume_command else "")
        raise Interrupted(f"{err}: the checkpoint and the results up to then are in "
                          f"{out}{how}", time=err.time) from None
    except DivergenceError as err:
        close()
        files = outputs.close()
        ds = getattr(err, "dataset", None)
        if ds is not None:
            write_dataset(ds, results)
            files.append(results)
        summary = _finish(sim, out, ds if divergence_ok else None, extras, summary_file,
                          files, dict(getattr(err, "summary", {}), diverged=str(err)))
        _write_manifest(out, summary["files"])
        if not divergence_ok:
            raise DivergenceError(f"{divergence_line(err)} (results up to then in {results})",
                                  time=err.time) from None
        print(f"papilio: the free flight stopped at the run's limits, {err}; the results up "
              f"to then are kept in {out} (a free butterfly is unstable: Yokoyama et al. 2013 "
              "Sec. IV)", file=sys.stderr)
        print(json.dumps(summary) if as_json else format_summary(summary))
        return 0
    close()
    files = outputs.close()
    engine = write_dataset(result.dataset, results)
    files.append(results)
    summary = dict(result.summary)
    summary["results"] = results
    summary["results_engine"] = engine
    if outputs.checkpoint_s:
        summary["checkpoints"] = len(outputs.checkpoint_s)
        summary["checkpoint_mean_s"] = sum(outputs.checkpoint_s) / len(outputs.checkpoint_s)
    if outputs.vtk is not None:
        summary["vtk_frames"] = outputs.vtk.n_steps
    summary = _finish(sim, out, result.dataset, extras, summary_file, files, summary)
    _write_manifest(out, summary["files"])
    if as_json:
        print(json.dumps(summary))
    else:
        print(format_summary(summary))
    return 0


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio run``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code.
    """
    from papilio.io.case import load_case

    if not args.out or not args.out.strip():
        output_folder(args.out)  # the one-line refusal of an empty name
    case = load_case(args.case)
    if args.flaps is not None:
        case = case.with_flaps(args.flaps)
    command = f"papilio run {shlex.quote(args.case)} --out {shlex.quote(args.out)}"
    if args.flaps is not None:
        command += f" --flaps {args.flaps}"
    return execute(case, Path(args.out), args.json, args.quiet, resume=args.resume,
                   overwrite=args.overwrite, resume_command=command)
