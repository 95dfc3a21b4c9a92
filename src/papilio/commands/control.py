"""``papilio control DIR --out OUT``: the sampled-data LQR of a periodic orbit.

Usage::

    papilio control DIR --out OUT [--inputs all|abdomen|wings] [--stability SDIR]
                    [--samples-per-period 1|2]
                    [--name NAME] [--workers N] [--scheduler ADDR] [--json]

``DIR`` is an orbit folder of ``papilio trim`` (or a trimmed case file). Designs the regulator
of Senda et al. 2012 §6 (:mod:`papilio.control.design`) and writes ``OUT/controlled_gains.json``
(gain, state and input names, Q, R, A, B) and ``OUT/controlled.toml`` (the trimmed case with
``[control] law = "lqr"``; ``papilio run OUT/controlled.toml`` flies it). ``--json`` prints
``{"gain": [[...]], "closed_loop_multipliers": [[re, im], ...], "max_abs": ...}`` and the
design's other figures.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from papilio.commands.options import add_dask_options


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``control`` subcommand.

    Parameters
    ----------
    subparsers
        The program's subcommand parsers.
    """
    p = subparsers.add_parser(
        "control", help="sampled-data LQR of a periodic orbit (Senda et al. 2012 §6)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("orbit", metavar="DIR", help="orbit folder of papilio trim (or trimmed case)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--name", default="controlled",
                   help="file stem of the controlled case and its gains (default controlled:"
                        " OUT/controlled.toml, OUT/controlled_gains.json)")
    p.add_argument("--inputs", choices=("all", "abdomen", "wings"), default=None,
                   help="Fourier parameters the controller changes (default: the case's"
                        " control.inputs, else all)")
    p.add_argument("--stability", default=None, metavar="DIR",
                   help="papilio stability folder whose monodromy is A (default: stability.json"
                        " beside the orbit, else A is computed)")
    p.add_argument("--samples-per-period", type=int, choices=(1, 2), default=1,
                   help="sampling instants per flapping period: 1 (t_k = kT, default) or 2"
                        " (also at mid-period)")
    add_dask_options(p, "parallel flights")
    p.add_argument("--state-step", type=float, default=None, metavar="H",
                   help="central-difference step of the states for A, in state scales "
                        "(default 0.1; a free wake's rough map wants about 1)")
    p.add_argument("--parameter-step", type=float, default=None, metavar="RAD",
                   help="central-difference step of the inputs for B [rad] (default 2e-3; "
                        "a free wake's rough map wants about 0.02)")
    p.add_argument("--json", action="store_true", help="print the design as one JSON object")
    p.set_defaults(handler=main)


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio control``.

    Parameters
    ----------
    args
        Parsed command line (``orbit``, ``out``, ``inputs``, ``stability``, ``name``,
        ``samples_per_period``, ``state_step``, ``parameter_step``, ``workers``,
        ``scheduler``, ``json``).

    Returns
    -------
    int
        Exit code (0; errors raise and give 2 through the CLI).
    """
    from papilio.analysis.orbit import PeriodicOrbit
    from papilio.control.design import design_from_orbit, write_controlled

    inputs = args.inputs or PeriodicOrbit.load(args.orbit).case.control.inputs
    design = design_from_orbit(args.orbit, inputs=inputs, workers=args.workers,
                               scheduler=args.scheduler, stability=args.stability,
                               samples_per_period=args.samples_per_period,
                               state_step=args.state_step,
                               parameter_step=args.parameter_step)
    files = write_controlled(design, Path(args.out), inputs, args.name)
    out = {**design.summary(), "inputs": inputs,
           "files": {k: str(v) for k, v in files.items()}}
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"inputs       : {', '.join(out['input_names'])}")
    print(f"open loop    : max |lambda| = {out['open_loop_max_abs']:.4g}")
    print(f"closed loop  : max |lambda| = {out['max_abs']:.4g}")
    for k, v in out["files"].items():
        print(f"wrote {k:6s}: {v}")
    return 0
