"""Benchmark and check: mirror symmetry of the vortex lattice against the full computation.

Runs each case twice in one process, ``aerodynamics.symmetry = "none"`` (both wings
computed) and ``"auto"`` (the right wing computed, the left reflected; these cases are
symmetric), after a warm-up, and prints one line per case::

    papilio case=<name> flaps=<n> cpu_full_s=<CPU s> cpu_mirror_s=<CPU s> speedup=<ratio>
        max_rel_diff=<largest |mirror - full| / amplitude over every recorded series>
        full_asymmetry=<the full run's own departure from symmetry, wake nodes>
        mirror_vs_symmetric_part=<mirror wake nodes against the mean of the full run's halves>

A free wake amplifies round-off, so the full run's two halves drift apart (full_asymmetry);
the mirrored run is symmetric exactly and should equal the symmetric part of the full run to
round-off, and the full run to about half its asymmetry.

Usage::

    python benchmarks/mirror_symmetry.py [--case NAME ...] [--flaps N] [--precision mixed]

``--precision mixed`` runs the mirrored side with the float32 wake-convection kernel (the
line then measures mixed + mirror against the double-precision full computation).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from papilio.io.case import load_case
from papilio.simulate import Simulation

CASES = Path(__file__).resolve().parent.parent / "cases"
DEFAULT = ("yokoyama2013_prescribed", "yokoyama2013_tethered", "yokoyama2013_free_flight")


def run(name: str, symmetry: str, flaps: int | None, precision: str = "double",
        mesh: tuple[int, int] | None = None, steps: int | None = None):
    """One run of a case; (simulation, dataset, CPU seconds)."""
    case = load_case(CASES / f"{name}.toml")
    if flaps is not None:
        case = case.with_flaps(flaps)
    aero = replace(case.aerodynamics, symmetry=symmetry)
    if mesh is not None:
        aero = replace(aero, n_chord=mesh[0], n_span=mesh[1])
    case = replace(case, aerodynamics=aero)
    if steps is not None:
        case = replace(case, time=replace(case.time, steps_per_flap=steps))
    sim = Simulation(case)
    sim.aero.wake_precision = precision
    t0 = time.process_time()
    dataset = sim.run().dataset
    return sim, dataset, time.process_time() - t0


def compare(name: str, flaps: int | None, precision: str) -> str:
    """The line of one case."""
    full, d_full, cpu_full = run(name, "none", flaps)
    mirrored, d_mirror, cpu_mirror = run(name, "auto", flaps, precision)
    assert mirrored.aero.mirror is not None, f"{name}: not mirrored"
    worst = 0.0
    for var in d_full.data_vars:
        a = np.asarray(d_full[var].values, dtype=float)
        b = np.asarray(d_mirror[var].values, dtype=float)
        if a.shape != b.shape or a.size == 0 or not np.all(np.isfinite(a)):
            continue
        worst = max(worst, float(np.max(np.abs(b - a)) / max(np.max(np.abs(a)), 1e-300)))
    s_full, s_mirror = full.aero.state(), mirrored.aero.state()
    mirror = mirrored.aero.mirror
    pair = mirror.pairs[0]
    right_full, left_full = s_full.wakes[pair.source].nodes, s_full.wakes[pair.image].nodes
    scale = float(np.max(np.abs(right_full)))
    asymmetry = float(np.max(np.abs(left_full - mirror.nodes(pair, right_full)))) / scale
    symmetric = 0.5 * (right_full + mirror.nodes(pair, left_full))
    to_symmetric = float(np.max(np.abs(s_mirror.wakes[pair.source].nodes - symmetric))) / scale
    n_flaps = full.case.time.flaps + full.lead_flaps  # a free flight's lead-in included
    return (f"papilio case={name} flaps={n_flaps} precision={precision} "
            f"cpu_full_s={cpu_full:.3f} cpu_mirror_s={cpu_mirror:.3f} "
            f"speedup={cpu_full / cpu_mirror:.2f} max_rel_diff={worst:.2e} "
            f"full_asymmetry={asymmetry:.2e} mirror_vs_symmetric_part={to_symmetric:.2e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", action="append", default=None,
                        help=f"case name under cases/ (repeatable; default {', '.join(DEFAULT)})")
    parser.add_argument("--flaps", type=int, default=None,
                        help="flaps per run (default: the case's)")
    parser.add_argument("--precision", default="double", choices=("double", "mixed"),
                        help="wake-convection kernel of the mirrored run (default double)")
    args = parser.parse_args()
    run(DEFAULT[0], "auto", 1, args.precision, mesh=(2, 2), steps=20)  # compile / load kernels
    run(DEFAULT[0], "none", 1, mesh=(2, 2), steps=20)
    for name in args.case or DEFAULT:
        print(compare(name, args.flaps, args.precision), flush=True)


if __name__ == "__main__":
    main()
