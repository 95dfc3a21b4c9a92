"""``papilio flyer``: Li et al. 2025's robotic butterfly in prescribed forward flight.

Usage::

    papilio flyer [CASE.toml] [--aero quasi_steady|vlm] [--wake free|rigid|none]
                  [--leading-edge attached|normal|separated|lesp|shedding]
                  [--force-axes wind|wing] [--elements strips|centroid]
                  [--no-pitch-rate] [--heave M]
                  [--cycles N] [--steps-per-cycle N] [--sensitivity] [--json] [--out DIR]
    papilio flyer SUBCOMMAND [CASE.toml] [options]

Without a case file the embedded Li et al. 2025 defaults are used (see
:mod:`papilio.mechanism.flyer`). Prints the cycle-mean lift and thrust against the prototype's
weight; ``--sensitivity`` adds the lift sensitivity factors of Li et al. 2025 §4.5 (quasi-steady),
run as a study on the sweep engine (:mod:`papilio.studies.flyer_sensitivity`, the same as
``papilio sweep cases/li2025_lift_sensitivity.toml``); with ``--out`` its dataset is
``DIR/flyer_lift_sensitivity.nc``.
``--aero quasi-steady`` is accepted for ``quasi_steady``.
``--force-axes wing`` and ``--elements centroid`` select Li et al. 2025's reading of its
quasi-steady model (Dickinson's CL normal to the wing plane, CD along the chord; one element per
wing at its centroid); ``--no-pitch-rate`` drops the pitch rate from the wing velocity and ``--heave
0.1`` adds Li et al. 2025's vertical displacement ``|0.1 m sin(pi t / T)|``.

Subcommands (:data:`SUBCOMMANDS`) share the case file and the case options above.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from papilio.aero.vlm.leading_edge import LEADING_EDGE_MODELS
from papilio.errors import ConfigError
from papilio.files import output_folder
from papilio.mechanism.flyer import (
    AERO_MODELS,
    ELEMENTS,
    FLYER_LEADING_EDGE,
    FORCE_AXES,
    WAKES,
    FlyerConfig,
    config_to_dict,
    load_config,
    plot_forces,
    plot_lift_sensitivity,
    simulate_flyer,
)

#: ``papilio flyer NAME [CASE] ...`` subcommands: name -> module path. The module defines
#: ``add_arguments(parser)`` (its own options, added to the ``flyer`` parser; give them names
#: that do not clash) and ``handle(args, cfg) -> int`` (``cfg``: the validated
#: :class:`~papilio.mechanism.flyer.FlyerConfig` of the case with the case options applied).
SUBCOMMANDS: dict[str, str] = {"control": "papilio.commands.flyer_control"}


def case_from_args(args: argparse.Namespace, case: str | None) -> FlyerConfig:
    """The case file (or the defaults) with the command line's case options applied.

    Parameters
    ----------
    args
        The parsed ``flyer`` options (``--aero``, ``--wake``, ... ``--steps-per-cycle``).
    case
        The TOML case file, or None for Li et al. 2025's defaults.

    Returns
    -------
    FlyerConfig
        The validated case (a bad value raises :class:`~papilio.errors.ConfigError`
        naming the key).
    """
    cfg = load_config(case)
    overrides = [(attr, section, key, getattr(args, attr)) for attr, section, key in _OVERRIDES]
    if args.no_pitch_rate:
        overrides.append(("no_pitch_rate", "flight", "pitch_rate_in_velocity", False))
    for _, section, key, value in overrides:
        if value is not None:
            cfg = replace(cfg, **{section: replace(getattr(cfg, section), **{key: value})})
    return cfg.validate()


#: (command-line attribute, case section, key) of each option that replaces one case key.
_OVERRIDES: tuple[tuple[str, str, str], ...] = (
    ("aero", "aero", "model"),
    ("wake", "aero", "wake"),
    ("leading_edge", "aero", "leading_edge"),
    ("force_axes", "aero", "force_axes"),
    ("elements", "aero", "elements"),
    ("heave", "flight", "heave_amplitude_m"),
    ("cycles", "run", "cycles"),
    ("averaged_cycles", "run", "averaged_cycles"),
    ("steps_per_cycle", "run", "steps_per_cycle"),
)


#: Largest ``--cycles`` / ``--steps-per-cycle`` / ``--heave`` [m] accepted (a typo must not
#: fill the memory or overflow).
MAX_CYCLES, MAX_STEPS_PER_CYCLE, MAX_HEAVE_M = 10_000, 100_000, 1.0


def _check_options(args: argparse.Namespace) -> None:
    """One-line refusals of absurd command-line values, before anything is computed."""
    for flag, value, high in (("--cycles", args.cycles, MAX_CYCLES),
                              ("--averaged-cycles", args.averaged_cycles, MAX_CYCLES),
                              ("--steps-per-cycle", args.steps_per_cycle, MAX_STEPS_PER_CYCLE)):
        if value is not None and not 1 <= value <= high:
            raise ConfigError(f"{flag} = {value}: must be an integer from 1 to {high}")
    if args.heave is not None and not (math.isfinite(args.heave)
                                       and 0.0 <= args.heave <= MAX_HEAVE_M):
        raise ConfigError(f"--heave = {args.heave!r}: must be in [0, {MAX_HEAVE_M:g}] m")
    if args.out is not None:
        output_folder(args.out)


def _handle(args: argparse.Namespace) -> int:
    _check_options(args)
    if args.case in SUBCOMMANDS:
        module = importlib.import_module(SUBCOMMANDS[args.case])
        return int(module.handle(args, case_from_args(args, args.subcommand_case)) or 0)
    for opt in ("step", "duration", "translation"):  # papilio flyer control's own options
        if getattr(args, opt, None) is not None:
            raise ConfigError(f"--{opt}: only with papilio flyer control")
    if args.subcommand_case is not None:
        raise ConfigError(f"flyer: unexpected argument {args.subcommand_case!r} after the case "
                          f"file; subcommands are {sorted(SUBCOMMANDS) or 'none'}")
    return _simulate(args, case_from_args(args, args.case))


def _simulate(args: argparse.Namespace, cfg: FlyerConfig) -> int:
    result = simulate_flyer(cfg)
    out: dict[str, Any] = {**result.summary(), "case": config_to_dict(cfg)}
    files: list[str] = []
    sens = None
    if args.sensitivity:
        # on the study runner, as every sweep in papilio (papilio.studies)
        from papilio.studies.flyer_sensitivity import lift_sensitivity

        nc = Path(args.out) / "flyer_lift_sensitivity.nc" if args.out else None
        if nc is not None:
            nc.parent.mkdir(parents=True, exist_ok=True)
            files.append(str(nc))
        sens = lift_sensitivity(cfg, dataset=nc)
        out["lift_sensitivity"] = {
            name: {
                "values": sens.parameters[name].tolist(),
                "mean_lift_N": sens.lift[name].tolist(),
                "factor": sens.factor[name].tolist(),
            }
            for name in sens.parameters
        }
    if args.out:
        d = Path(args.out)
        d.mkdir(parents=True, exist_ok=True)
        files.append(str(plot_forces(result, d / f"flyer_forces_{result.aero}.png")))
        if sens is not None:
            files.append(str(plot_lift_sensitivity(sens, d / "flyer_lift_sensitivity.png")))
    out["files"] = files
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"aero model   : {result.aero}")
    if cfg.aero.model == "vlm":
        print(f"leading edge : {cfg.aero.leading_edge}, wake: {cfg.aero.wake}")
    if cfg.aero.model == "quasi_steady":
        print(f"force axes   : {cfg.aero.force_axes}, elements: {cfg.aero.elements}")
    print(f"mean lift    : {result.mean_lift:.4f} N")
    print(f"mean thrust  : {result.mean_thrust:.4f} N")
    print(f"weight       : {result.weight:.4f} N (20.6 g)")
    print(f"lift/weight  : {result.mean_lift / result.weight:.3f}")
    if sens is not None:
        for name in sens.parameters:
            vals = ", ".join(
                f"{x:g}:{s:+.2f}"
                for x, s in zip(sens.parameters[name], sens.factor[name], strict=True)
            )
            print(f"S({name}) {vals}")
    for f in files:
        print(f"wrote {f}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``flyer`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The program's subcommand parsers.
    """
    p = subparsers.add_parser(
        "flyer",
        help="Li et al. 2025's robotic butterfly: mean lift and thrust in forward flight",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("case", nargs="?", default=None,
                   help="TOML case (default: Li et al. 2025), or a subcommand"
                        + (f" ({', '.join(sorted(SUBCOMMANDS))})" if SUBCOMMANDS else ""))
    p.add_argument("subcommand_case", nargs="?", default=None, metavar="CASE",
                   help="a subcommand's TOML case")
    p.add_argument("--aero", choices=AERO_MODELS, default=None,
                   type=lambda s: s.replace("-", "_"),
                   help="aerodynamics model (overrides the case's aero.model;"
                        " 'quasi-steady' is read as 'quasi_steady')")
    p.add_argument("--wake", choices=WAKES, default=None,
                   help="panel-method wake (overrides aero.wake)")
    p.add_argument("--leading-edge", choices=LEADING_EDGE_MODELS, default=None,
                   help="panel-method leading-edge model (overrides aero.leading_edge;"
                        f" default {FLYER_LEADING_EDGE!r}, see docs/aerodynamics.md)")
    p.add_argument("--force-axes", choices=FORCE_AXES, default=None,
                   help="quasi-steady force axes: 'wind' (CL across, CD along the relative"
                        " wind) or Li et al. 2025's 'wing' (CL normal to the wing, CD along the"
                        " chord); overrides aero.force_axes")
    p.add_argument("--elements", choices=ELEMENTS, default=None,
                   help="quasi-steady elements: 'strips' or one 'centroid' element per wing"
                        " (overrides aero.elements)")
    p.add_argument("--no-pitch-rate", action="store_true",
                   help="drop the body pitch rate from the wing velocity"
                        " (flight.pitch_rate_in_velocity = false)")
    p.add_argument("--heave", type=float, default=None, metavar="M",
                   help="vertical displacement amplitude h [m] of |h sin(pi t / T)|"
                        " (Li et al. 2025: 0.1; overrides flight.heave_amplitude_m)")
    p.add_argument("--cycles", type=int, default=None,
                   help="flapping periods simulated (overrides run.cycles; with the vlm use"
                        " 6 or more: the start-up takes about 3 periods)")
    p.add_argument("--averaged-cycles", type=int, default=None,
                   help="the last N periods give the means (overrides run.averaged_cycles;"
                        " with the vlm use 2: its loads alternate between periods)")
    p.add_argument("--steps-per-cycle", type=int, default=None,
                   help="time steps per period (overrides run.steps_per_cycle)")
    p.add_argument("--sensitivity", action="store_true",
                   help="also compute the lift sensitivity factors (quasi-steady)")
    p.add_argument("--out", default=None,
                   help="directory for PNG figures (and, with --sensitivity, the sweep's"
                        " flyer_lift_sensitivity.nc)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    for module in SUBCOMMANDS.values():
        importlib.import_module(module).add_arguments(p)
    p.set_defaults(handler=_handle)
