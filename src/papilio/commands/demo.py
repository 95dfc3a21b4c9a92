"""``papilio demo --out DIR``: free flight of Parantica sita individual B for 5 flaps.

Seed 001 Sec. IV: two prescribed flaps (thorax on the documented default trajectory, the wake
building up), release at the start of a downstroke (``tau_cont1 = 0``), five free flaps, AB2
at the aerodynamic step. Vortex lattice with the **rigid** wake (the free wake is being
hardened by the lead: it blew up in our runs), 4 x 8 panels per wing, 80 steps per flap, wake
kept 2 flaps. The free butterfly is longitudinally unstable (seed 001); if it tumbles beyond
the divergence limits the demo keeps the results up to then and says so (exit code 0).
Writes ``DIR/results.nc`` and ``DIR/summary.json`` (and figures when
``papilio.viz.figures`` exists) and prints the summary.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

#: The demo's settings (see the module docstring).
DEMO_CASE = "yokoyama2013_free_flight"
DEMO_FLAPS = 5
DEMO_STEPS_PER_FLAP = 80
DEMO_PANELS = (4, 8)


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``demo`` subcommand."""
    p = subparsers.add_parser("demo", help="free flight of Parantica sita B (5 flaps)")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--flaps", type=int, default=DEMO_FLAPS, help="free flaps (default 5)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(handler=main)


def demo_case(flaps: int = DEMO_FLAPS):  # noqa: ANN201 - papilio.io.case.Case
    """The demo's case: the seed 001 free-flight case file with the demo's settings."""
    from papilio.io.case import load_case

    path = Path(__file__).resolve().parents[3] / "cases" / f"{DEMO_CASE}.toml"
    if path.exists():
        case = load_case(path)
    else:  # installed without the cases folder: the same case in memory
        from papilio.io.case import case_from_mapping

        case = case_from_mapping({
            "name": DEMO_CASE, "mode": "free_flight",
            "animal": {"preset": "parantica_sita_b"},
            "flow": {"speed_m_s": 1.6, "density_kg_m3": 1.184},
            "thorax": {"trajectory": "seed001_default", "pitch_deg": 20.0},
            "free_flight": {"prescribed_flaps": 2},
        })
    nc, ns = DEMO_PANELS
    case = replace(case, name="demo_" + case.name,
                   aerodynamics=replace(case.aerodynamics, model="vlm", wake="rigid",
                                        n_chord=nc, n_span=ns, max_wake_age_periods=2.0))
    return case.with_time(steps_per_flap=DEMO_STEPS_PER_FLAP).with_flaps(flaps)


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio demo``."""
    from papilio.commands.run import execute

    case = demo_case(args.flaps)
    return execute(case, Path(args.out), args.json, args.quiet, summary_file="summary.json",
                   divergence_ok=True)
