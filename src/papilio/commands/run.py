"""``papilio run CASE --out DIR``: run a case file and write ``DIR/results.nc``.

Usage::

    papilio run cases/yokoyama2013_tethered.toml --out out/tethered [--flaps N] [--json]
                                                 [--quiet]

The case is validated before anything is computed or created: a bad case prints one line and
exits with code 2, leaving no output folder. The results are written through a temporary file
(``os.replace``), so no half-written ``results.nc`` is left. A diverging run writes its results
up to the divergence, then reports it (exit code 2). Progress: one line per flap on stderr (a
tqdm bar when stderr is a terminal) unless ``--quiet``.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from papilio.errors import ConfigError, DivergenceError


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``run`` subcommand."""
    p = subparsers.add_parser("run", help="run a case file (TOML) and write DIR/results.nc",
                              description=__doc__.split("\n\n")[0] if __doc__ else None)
    p.add_argument("case", help="case file (TOML), e.g. cases/yokoyama2013_tethered.toml")
    p.add_argument("--out", required=True, help="output folder (created after validation)")
    p.add_argument("--flaps", type=int, default=None, help="number of flaps (overrides the case)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(handler=main)


def progress_printer(n_flaps: int, lead: int, quiet: bool) -> tuple[Callable[..., None] | None,
                                                                    Callable[[], None]]:
    """A per-flap progress callback (tqdm on a terminal) and its closer."""
    if quiet:
        return None, lambda: None
    if sys.stderr.isatty():
        try:
            from tqdm import tqdm

            bar = tqdm(total=n_flaps + lead, unit="flap", file=sys.stderr)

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


def write_figures(dataset: Any, out: Path) -> list[str]:
    """Call ``papilio.viz.figures.plot_all`` if it exists; figure paths (else [])."""
    try:
        figures = importlib.import_module("papilio.viz.figures")
    except ImportError:
        return []
    plot_all = getattr(figures, "plot_all", None)
    if plot_all is None:
        return []
    return [str(p) for p in plot_all(dataset, out)]


def format_summary(summary: dict[str, Any]) -> str:
    """Plain-text summary, one ``key: value`` per line."""
    lines = []
    for k, val in summary.items():
        if isinstance(val, float):
            lines.append(f"{k}: {val:.6g}")
        elif isinstance(val, list):
            items = ", ".join(f"{x:.4g}" if isinstance(x, float) else str(x) for x in val)
            lines.append(f"{k}: [{items}]")
        else:
            lines.append(f"{k}: {val}")
    return "\n".join(lines)


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(x) for k, x in value.items()}
    if isinstance(value, list):
        return [_clean(x) for x in value]
    return value


def execute(case: Any, out: Path, as_json: bool, quiet: bool,
            summary_file: str | None = None, divergence_ok: bool = False) -> int:
    """Run a validated case into ``out`` and print its summary (shared with ``demo``).

    ``divergence_ok``: a diverging run (e.g. the demo's free flight tumbling, seed 001's
    finding) still writes its results and summary (with ``diverged_at_s``) and returns 0.
    """
    from papilio.simulate import Simulation, write_dataset

    sim = Simulation(case)
    tick, close = progress_printer(case.time.flaps, sim.lead_flaps, quiet)
    out.mkdir(parents=True, exist_ok=True)
    try:
        result = sim.run(progress=tick)
    except DivergenceError as err:
        close()
        ds = getattr(err, "dataset", None)
        if ds is not None:
            write_dataset(ds, str(out / "results.nc"))
            if summary_file:
                (out / summary_file).write_text(json.dumps(_clean(err.summary), indent=2) + "\n")
        if not divergence_ok:
            raise DivergenceError(f"{err} (results up to then in {out / 'results.nc'})",
                                  time=err.time) from None
        print(f"papilio: the run diverged: {err}", file=sys.stderr)
        summary = _clean(dict(err.summary, diverged=str(err)))
        print(json.dumps(summary) if as_json else format_summary(summary))
        return 0
    close()
    engine = write_dataset(result.dataset, str(out / "results.nc"))
    summary = dict(result.summary)
    summary["results"] = str(out / "results.nc")
    summary["results_engine"] = engine
    figures = write_figures(result.dataset, out)
    if figures:
        summary["figures"] = figures
    summary = _clean(summary)
    if summary_file:
        (out / summary_file).write_text(json.dumps(summary, indent=2) + "\n")
    if as_json:
        print(json.dumps(summary))
    else:
        print(format_summary(summary))
    return 0


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio run``."""
    from papilio.io.case import load_case

    case = load_case(args.case)
    if args.flaps is not None:
        case = case.with_flaps(args.flaps)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out = {str(out)!r}: exists and is not a folder")
    return execute(case, out, args.json, args.quiet)
