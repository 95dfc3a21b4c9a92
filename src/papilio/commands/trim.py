"""``papilio trim CASE --out DIR``: search a periodic orbit of a free flight (Senda et al. 2012).

Usage::

    papilio trim cases/yokoyama2013_free_flight.toml --out out/trim_b [--json]
                 [--workers N] [--scheduler tcp://host:8786] [--parameters beta.C0,theta_a.C0]
                 [--tolerance 0.05] [--max-iterations 15] [--wake-updates N]
                 [--jacobian-refresh 3] [--steps-per-flap N]
                 [--energy-weight R] [--case-out cases/yokoyama2013_periodic.toml]

Writes ``DIR/trim.json``, ``DIR/trimmed.toml`` and ``DIR/orbit.npz``
(:mod:`papilio.analysis.orbit`; ``papilio run DIR/trimmed.toml --out RUN`` flies the orbit);
``--case-out PATH`` also writes the trimmed case at ``PATH`` with its state and trim record
beside it (``PATH`` with ``.npz``, ``.json``): how the shipped ``cases/*_periodic.toml`` are
regenerated. One progress line per solver iteration on stderr (residual norm in the
periodicity tolerances, cost J, energy loss). The Jacobian's flights run in ``--workers``
local processes (default: the machine's cores) or on the Dask scheduler ``--scheduler``.
``--wake MODEL`` flies the case with another lattice wake model (its saved start state, made
with the old wake, is dropped: the search starts after the case's prescribed lead-in);
``--feathering passive`` flies it with passive wing torsion instead (the same way: the
lead-in flown again); ``--start-from TRIM.json`` starts the search from the initial body
state of another orbit's trim record (a rigid wing's record into a passive search: the
feathering states are the lead-in's). Together: the free-wake orbit searched from the
lumped-vortex one,
``papilio trim cases/yokoyama2013_periodic_no_wake.toml --wake free --start-from
cases/yokoyama2013_periodic_no_wake.json ...``.
For a free wake (a rough map, docs/periodic.md, "The free-wake orbit"): ``--fd-step`` (the
forward-difference step, scaled units; 1-6), ``--solver newton`` (damped Gauss-Newton steps),
``--clearance-margin-mm`` and ``--warmup-periods N`` (every flight measured after ``N``
periods of the candidate's own wake, :mod:`papilio.analysis.warmed`).
``--steps-per-flap N`` trims at another time step; a trimmed quasi-steady case is re-sampled
there (its saved body state is the start: :func:`papilio.analysis.trim.resampled`). Exit code 0
when the orbit is periodic within ``--tolerance``, 1 when the search ended
without (the best point found is written), 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import time as _time
from pathlib import Path
from typing import Any

from papilio.commands.options import add_dask_options, add_subcommand
from papilio.errors import ConfigError
from papilio.files import refuse_file_as_folder


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``trim`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The program's subcommand parsers.
    """
    p = add_subcommand(subparsers, "trim", "search a periodic orbit of a free flight", __doc__)
    p.add_argument("case", help="free-flight case file (TOML)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--json", action="store_true", help="print the trim record as JSON")
    add_dask_options(p, "local processes for the Jacobian's flights (default: CPU cores)")
    p.add_argument("--parameters", default=None,
                   help="comma-separated joint Fourier parameters (default beta.C0,beta.C1,"
                        "theta_a.C0,eta.C0,theta.C0)")
    p.add_argument("--tolerance", type=float, default=0.05,
                   help="max |scaled periodicity error| to stop at (1 = the tolerances)")
    p.add_argument("--max-iterations", type=int, default=15, help="solver iterations per stage")
    p.add_argument("--wake-updates", type=int, default=None,
                   help="re-basings on the orbit's own wake (default 2 with a lattice wake)")
    p.add_argument("--jacobian-refresh", type=int, default=3,
                   help="full finite-difference Jacobian every N iterations, Broyden updates "
                        "in between (1: every iteration; default 3)")
    p.add_argument("--parameter-bound", type=float, default=0.35,
                   help="largest change of each parameter [rad] (default 0.35)")
    p.add_argument("--fd-step", type=float, default=0.05,
                   help="forward-difference step in state scales / 0.01 rad (default 0.05; "
                        "a free wake needs ~1: its flights are noisy at 1e-4 rad)")
    p.add_argument("--clearance-margin-mm", type=float, default=0.0,
                   help="keep the wings this far from the thorax's sagittal plane [mm] "
                        "(default 0)")
    p.add_argument("--solver", default="trf", choices=("trf", "newton"),
                   help="trf: scipy least_squares (default); newton: damped Gauss-Newton "
                        "steps, for rough maps (a free wake)")
    p.add_argument("--warmup-periods", type=int, default=0,
                   help="fly this many periods of each candidate first (body reset each "
                        "period, wake carried on) and measure the next: the wake made by the "
                        "candidate (default 0: the base state's wake)")
    p.add_argument("--energy-weight", type=float, default=0.0,
                   help="R of Senda et al. 2012's cost J [1/J] (0: periodicity only)")
    p.add_argument("--steps-per-flap", type=int, default=None,
                   help="trim at this time step (a trimmed quasi-steady case is re-sampled: "
                        "its saved body state is the start)")
    p.add_argument("--wake", default=None,
                   help="fly the case with this vortex-lattice wake model instead (none, rigid, "
                        "free); a saved start state is dropped: the lead-in is flown again")
    p.add_argument("--feathering", default=None, choices=("prescribed", "passive"),
                   help="fly the case with this feathering (passive: the torsion spring of "
                        "Senda et al. 2012, the case's wings.torsion_* keys, default k = "
                        "8.0e-4 N m/rad, zeta = 0.7); a saved start state is dropped: the "
                        "lead-in is flown again")
    p.add_argument("--start-from", default=None,
                   help="trim record (trim.json) whose initial body state starts the search "
                        "(e.g. another wake model's orbit); the case gives the kinematics")
    p.add_argument("--case-out", default=None,
                   help="also write the trimmed case here (its state beside it, .npz)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(handler=main)


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio trim``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit code.
    """
    from papilio.analysis.flights import FlightPool
    from papilio.analysis.orbit import PeriodicOrbit
    from papilio.analysis.trim import DEFAULT_PARAMETERS, find_periodic_orbit
    from papilio.io.case import load_case

    case = load_case(args.case)
    if case.mode != "free_flight":
        raise ConfigError(f"mode = {case.mode!r}: papilio trim needs a 'free_flight' case")
    names = tuple(DEFAULT_PARAMETERS if args.parameters is None
                  else [s.strip() for s in args.parameters.split(",") if s.strip()])
    known = case.kinematics.parameter_names() if hasattr(case.kinematics, "parameter_names") \
        else []
    bad = [n for n in names if n not in known]
    if bad:
        raise ConfigError(f"--parameters: {bad} are not joint Fourier parameters of the case; "
                          f"choose from {known}")
    for flag, value, ok in (("--tolerance", args.tolerance, args.tolerance > 0),
                            ("--max-iterations", args.max_iterations, args.max_iterations >= 1),
                            ("--parameter-bound", args.parameter_bound,
                             args.parameter_bound > 0),
                            ("--jacobian-refresh", args.jacobian_refresh,
                             args.jacobian_refresh >= 1),
                            ("--energy-weight", args.energy_weight, args.energy_weight >= 0),
                            ("--fd-step", args.fd_step, args.fd_step > 0),
                            ("--clearance-margin-mm", args.clearance_margin_mm,
                             args.clearance_margin_mm >= 0),
                            ("--warmup-periods", args.warmup_periods, args.warmup_periods >= 0),
                            ("--wake-updates", args.wake_updates,
                             args.wake_updates is None or args.wake_updates >= 0)):
        if not ok:
            raise ConfigError(f"{flag} = {value!r}: out of range")
    out = refuse_file_as_folder(args.out)
    start = _time.perf_counter()

    def line(it: int, rn: float, J: float, e: float, stage: str) -> None:
        if not args.quiet:
            print(f"papilio trim: {stage} iteration {it}: |r| = {rn:.4g}, J = {J:.4g}, "
                  f"E_loss = {e:.4g} J, {_time.perf_counter() - start:.1f} s",
                  file=sys.stderr, flush=True)

    base = None
    if args.wake is not None:
        case = _with_wake(case, args.wake)
    if args.feathering is not None:
        case = _with_feathering(case, args.feathering)
    if args.steps_per_flap is not None:
        from papilio.analysis.trim import resampled

        case, base = resampled(case, args.steps_per_flap)
    x_start = None
    if args.start_from is not None:
        x_start = _start_state(args.start_from, case)
    with FlightPool(workers=args.workers, scheduler=args.scheduler) as pool:
        result = find_periodic_orbit(case, names, base=base, x_start=x_start,
                                     tolerance=args.tolerance,
                                     max_iterations=args.max_iterations,
                                     wake_updates=args.wake_updates,
                                     jacobian_refresh=args.jacobian_refresh,
                                     parameter_bound=args.parameter_bound,
                                     fd_step=args.fd_step, warmup=args.warmup_periods,
                                     solver=args.solver,
                                     clearance_margin=1e-3 * args.clearance_margin_mm,
                                     energy_weight=args.energy_weight, pool=pool, progress=line)
        how = pool.description
    orbit = PeriodicOrbit.from_trim(result, record={
        "case": str(args.case), "workers": how, "tolerance": args.tolerance,
        "jacobian_refresh": args.jacobian_refresh, "parameter_bound": args.parameter_bound,
        "max_iterations": args.max_iterations, "fd_step": args.fd_step,
        "clearance_margin_mm": args.clearance_margin_mm, "warmup_periods": args.warmup_periods,
        "solver": args.solver,
        "command": "papilio trim " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["trim"]
        else "papilio trim"})
    files = orbit.save(out, source=args.case)
    rec = orbit.record
    if args.case_out:
        target = Path(args.case_out)
        target.parent.mkdir(parents=True, exist_ok=True)
        npz = target.with_suffix(".npz")
        from papilio.analysis.orbit import write_trimmed_case

        shutil.copyfile(files["state"], npz)
        rec_copy = target.with_suffix(".json")
        shutil.copyfile(files["record"], rec_copy)
        header = (f"Periodic orbit found by papilio trim (Senda et al. 2012 Sec. 5.1) from "
                  f"{args.case}; residual {rec['residual_norm']:.3g} in the periodicity "
                  f"tolerances, {rec['iterations']} iterations, {rec['wall_s']:.0f} s "
                  f"({how}). Starts from {npz.name} (the aerodynamics model's memory, a lattice "
                  f"wake, included); trim record "
                  f"{rec_copy.name}.\nRegenerate: {rec['command']}")
        write_trimmed_case(orbit.case, target, npz.name, args.case, target.stem, header)
    summary = {k: rec[k] for k in ("residual_norm", "iterations", "parameters", "initial_state",
                                   "cost_J", "energy_loss_J")}
    summary.update(converged=rec["converged"], wall_s=rec["wall_s"],
                   files=[str(p) for p in files.values()])
    if args.json:
        print(json.dumps(summary))
    else:
        for k, v in summary.items():
            print(f"{k}: {v}")
    if not rec["converged"]:
        print(f"papilio trim: not periodic within --tolerance {args.tolerance:g} after "
              f"{rec['iterations']} iterations (best point written to {out})", file=sys.stderr)
        return 1
    return 0


def _start_state(path: str, case: Any) -> list[float]:
    """The initial body state of the trim record ``path``, in the case's state order.

    A rigid wing's record starts a passive wing's search: its missing feathering states are
    NaN, i.e. the base state's (the passive wing's after the lead-in, :func:`solve_orbit`).
    """
    from papilio.analysis.periodic import FEATHERING_STATE_NAMES, state_names_for

    try:
        initial = json.loads(Path(path).read_text())["initial_state"]
        names = state_names_for(case)
        missing = [n for n in names if n not in initial]
        values = [float(initial[n]) if n in initial else math.nan for n in names]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ConfigError(f"--start-from = {path!r}: not a trim record with an "
                          f"'initial_state' ({err})") from None
    if any(n not in FEATHERING_STATE_NAMES for n in missing):
        raise ConfigError(f"--start-from = {path!r}: initial_state lacks {missing}")
    return values


def _with_feathering(case: Any, feathering: str) -> Any:
    """``case`` with ``wings.feathering = feathering`` and without a saved start state (a
    rigid wing's saved state has no free feathering coordinate)."""
    from dataclasses import replace

    if case.wings.feathering == feathering:
        return case
    if case.free_flight.prescribed_flaps < 1:
        raise ConfigError("--feathering: free_flight.prescribed_flaps = 0; the new wings need "
                          "a prescribed lead-in (>= 1 flap)")
    return replace(case, wings=replace(case.wings, feathering=feathering),
                   free_flight=replace(case.free_flight, initial_state=None))


def _with_wake(case: Any, wake: str) -> Any:
    """``case`` with ``aerodynamics.wake = wake`` and without a saved start state."""
    from dataclasses import replace

    from papilio.simulate.aero_setup import WAKE_MODELS

    if wake not in WAKE_MODELS:
        raise ConfigError(f"--wake = {wake!r}: choose from {list(WAKE_MODELS)}")
    if case.aerodynamics.model != "vlm":
        raise ConfigError(f"--wake: aerodynamics.model = {case.aerodynamics.model!r} has no "
                          "lattice wake")
    if case.free_flight.prescribed_flaps < 1:
        raise ConfigError("--wake: free_flight.prescribed_flaps = 0; the new wake needs a "
                          "prescribed lead-in (>= 1 flap)")
    return replace(case, aerodynamics=replace(case.aerodynamics, wake=wake),
                   free_flight=replace(case.free_flight, initial_state=None))
