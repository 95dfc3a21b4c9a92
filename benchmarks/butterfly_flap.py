"""Benchmark: seconds per flap of the prescribed butterfly (Yokoyama et al. 2013, individual B).

The case is ``cases/yokoyama2013_prescribed.toml`` (free wake, 100 steps per flap, wake rows
older than two periods dropped), run for three flaps on its own mesh (4 x 8 panels per wing)
and on a finer one (8 x 16). The wake is full from the third flap on, so the time of the third
flap is the cost of a flap in a long flight. The JIT is warmed (a one-flap run on a 2 x 2
mesh) before anything is timed; no output files are written.

Usage::

    python benchmarks/butterfly_flap.py [--mesh 4x8 --mesh 8x16] [--flaps 3]
                                        [--profile FILE] [--tree auto|direct|tree]
                                        [--precision double|mixed]
                                        [--symmetry auto|mirror|none]

prints one line per mesh::

    papilio panels=<bound panels, both wings> s_per_flap=<seconds of the last flap>
        cpu_s_per_flap=<CPU seconds of the last flap, all threads>
        load1_start=<one-minute load average before the run> load1_end=<after it>

``--profile FILE`` writes a cProfile of the timed runs (read it with ``python -m pstats``);
``--tree`` overrides the case's ``aerodynamics.wake_solver`` (default ``auto``);
``--precision`` overrides the case's ``aerodynamics.wake_precision`` (the case's own is
``mixed``: the wake convected with the float32 kernel, ``VortexLatticeModel(wake_precision=
"mixed")``; ``double`` is the all-float64 computation);
``--symmetry`` overrides the case's ``aerodynamics.symmetry`` (default ``auto``: this
symmetric flight computes the right wing and mirrors it; ``none`` computes both).
"""

from __future__ import annotations

import argparse
import cProfile
import os
import time
from dataclasses import replace
from pathlib import Path

from papilio.io.case import load_case
from papilio.simulate import Simulation

CASE = Path(__file__).resolve().parent.parent / "cases" / "yokoyama2013_prescribed.toml"


def flap_times(n_chord: int, n_span: int, flaps: int, wake_solver: str | None = None,
               precision: str | None = None, symmetry: str | None = None
               ) -> tuple[int, list[float], list[float]]:
    """Run the case on an n_chord x n_span mesh per wing; (bound panels, wall seconds per
    flap, CPU seconds per flap)."""
    case = load_case(CASE).with_flaps(flaps)
    aero = replace(case.aerodynamics, n_chord=n_chord, n_span=n_span)
    if wake_solver is not None:
        aero = replace(aero, wake_solver=wake_solver)
    if symmetry is not None:
        aero = replace(aero, symmetry=symmetry)
    if precision is not None:
        aero = replace(aero, wake_precision=precision)
    case = replace(case, aerodynamics=aero)
    sim = Simulation(case)
    marks = [time.perf_counter()]
    cpu = [time.process_time()]

    def tick(flap: int, total: int, t: float) -> None:
        marks.append(time.perf_counter())
        cpu.append(time.process_time())

    sim.run(progress=tick)
    return (2 * n_chord * n_span,
            [b - a for a, b in zip(marks[:-1], marks[1:], strict=True)],
            [b - a for a, b in zip(cpu[:-1], cpu[1:], strict=True)])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", action="append", default=None,
                        help="NCxNS panels per wing (repeatable; default 4x8 and 8x16)")
    parser.add_argument("--flaps", type=int, default=3, help="flaps per run (default 3)")
    parser.add_argument("--profile", default=None, help="write a cProfile of the timed runs")
    parser.add_argument("--tree", default=None, choices=("auto", "direct", "tree"),
                        help="wake velocity solver (default: the case's)")
    parser.add_argument("--precision", default=None, choices=("double", "mixed"),
                        help="arithmetic of the wake-convection kernel (default: the case's)")
    parser.add_argument("--symmetry", default=None, choices=("auto", "mirror", "none"),
                        help="mirror symmetry of the lattice (default: the case's, auto)")
    args = parser.parse_args()
    meshes = args.mesh or ["4x8", "8x16"]
    # compile (or load) the kernels before timing
    flap_times(2, 2, 1, args.tree, args.precision, args.symmetry)
    profiler = cProfile.Profile() if args.profile else None
    for mesh in meshes:
        nc, ns = (int(x) for x in mesh.lower().split("x"))
        if profiler is not None:
            profiler.enable()
        load_start = os.getloadavg()[0]
        panels, times, cpu = flap_times(nc, ns, args.flaps, args.tree, args.precision,
                                        args.symmetry)
        if profiler is not None:
            profiler.disable()
        print(f"papilio panels={panels} s_per_flap={times[-1]:.3f} cpu_s_per_flap={cpu[-1]:.3f} "
              f"load1_start={load_start:.2f} load1_end={os.getloadavg()[0]:.2f}", flush=True)
    if profiler is not None:
        profiler.dump_stats(args.profile)


if __name__ == "__main__":
    main()
