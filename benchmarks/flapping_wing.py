"""Benchmark: a flapping rectangular wing with a free (or rigid) wake.

The case (shared with ``pterasoftware_flapping_wing.py``, the peer's version of it): a flat
rectangular wing of chord 1 m and span 4 m made of two 2 m halves that meet at the symmetry
plane; NS spanwise panels over the whole span (NS/2 per half), NC chordwise, uniform spacing;
free stream 1 m/s at 5 deg angle of attack, air density 1.225 kg/m^3; both halves flap about
the body x axis at the root with phi(t) = 30 deg sin(2 pi t / 4 s); dt = 0.08 s (50 steps per
flap). Coefficients are on q S with S = 4 m^2; lift is normal to the free stream in the x-z
plane, drag along it; means are over the last flap (last 50 steps).

Usage::

    python benchmarks/flapping_wing.py NC NS STEPS [--wake free|rigid] [--precision double|mixed]
                                       [--symmetry none|mirror]

prints one line::

    papilio panels=<NC*NS> steps=<STEPS> wall_s=<s> CL_mean=<...> CDi_mean=<...> cpu_s=<s>
        load1_start=<...> load1_end=<...>

``wall_s`` is the solver's wall time with the JIT already compiled (a short warm-up run
precedes the timed one); ``cpu_s`` its CPU time, all threads; ``load1_start`` / ``load1_end``
the machine's one-minute load average before and after it. ``--precision mixed`` convects
the free wake with the float32 kernel
(``VortexLatticeModel(wake_precision="mixed")``; default ``double``). ``--symmetry mirror``
computes the right half and reflects it for the left (``VortexLatticeModel(mirror=...)``,
:mod:`papilio.aero.vlm.mirror`; the case is mirror-symmetric); the default ``none`` computes
both halves, as PteraSoftware does.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from papilio.aero import SurfaceKinematics
from papilio.aero.vlm import LiftingSurface, VortexLatticeModel, mirror_nodes, rectangular_planform
from papilio.dynamics.frames import rot_x

CHORD_M = 1.0
HALF_SPAN_M = 2.0
SPEED_M_S = 1.0
ALPHA_RAD = np.radians(5.0)
DENSITY = 1.225
AMPLITUDE_RAD = np.radians(30.0)
PERIOD_S = 4.0
DT_S = 0.08
STEPS_PER_FLAP = 50


def build_model(n_chord: int, n_span: int, wake: str, symmetry: str = "none"
                ) -> VortexLatticeModel:
    """The two half-wings (right: y from 0 to 2 m; left: its mirror) and the solver."""
    if n_span % 2:
        raise SystemExit(f"NS = {n_span}: must be even (two halves)")
    right = LiftingSurface.from_planform(
        rectangular_planform(CHORD_M, HALF_SPAN_M), n_chord, n_span // 2, name="right"
    )
    left = LiftingSurface(mirror_nodes(right.nodes), name="left")
    freestream = SPEED_M_S * np.array([np.cos(ALPHA_RAD), 0.0, np.sin(ALPHA_RAD)])
    # the left half (surface 1) is the right's reflection across y = 0
    options = {"mirror": [(1, 0)], "mirror_axis": 1} if symmetry == "mirror" else {}
    return VortexLatticeModel([right, left], density=DENSITY, freestream=freestream, wake=wake,
                              **options)


def kinematics(t: float) -> list[SurfaceKinematics]:
    """Right half rolls by +phi about x (tip up for phi > 0), the left half by -phi."""
    omega = 2.0 * np.pi / PERIOD_S
    phi = AMPLITUDE_RAD * np.sin(omega * t)
    phi_dot = AMPLITUDE_RAD * omega * np.cos(omega * t)
    origin = np.zeros(3)
    return [
        SurfaceKinematics(origin, rot_x(phi), np.zeros(3), np.array([phi_dot, 0.0, 0.0])),
        SurfaceKinematics(origin, rot_x(-phi), np.zeros(3), np.array([-phi_dot, 0.0, 0.0])),
    ]


def run(n_chord: int, n_span: int, steps: int, wake: str, precision: str = "double",
        symmetry: str = "none") -> tuple[float, float, float, float]:
    """Run the case; returns (wall seconds, CPU seconds, CL mean, CDi mean over the last
    flap)."""
    model = build_model(n_chord, n_span, wake, symmetry)
    model.wake_precision = precision  # read every step
    q_s = 0.5 * DENSITY * SPEED_M_S**2 * (2.0 * HALF_SPAN_M * CHORD_M)
    lift_dir = np.array([-np.sin(ALPHA_RAD), 0.0, np.cos(ALPHA_RAD)])
    drag_dir = np.array([np.cos(ALPHA_RAD), 0.0, np.sin(ALPHA_RAD)])
    cl = np.empty(steps)
    cd = np.empty(steps)
    start = time.perf_counter()
    start_cpu = time.process_time()
    model.start(0.0, kinematics(0.0))
    for n in range(1, steps + 1):
        loads = model.step(n * DT_S, kinematics(n * DT_S))
        force = loads[0].force + loads[1].force
        cl[n - 1] = force @ lift_dir / q_s
        cd[n - 1] = force @ drag_dir / q_s
    wall = time.perf_counter() - start
    cpu = time.process_time() - start_cpu
    last = slice(max(0, steps - STEPS_PER_FLAP), steps)
    return wall, cpu, float(cl[last].mean()), float(cd[last].mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("nc", type=int, help="chordwise panels")
    parser.add_argument("ns", type=int, help="spanwise panels over the whole span (even)")
    parser.add_argument("steps", type=int, help="time steps (50 per flap)")
    parser.add_argument("--wake", choices=("free", "rigid"), default="free")
    parser.add_argument("--precision", choices=("double", "mixed"), default="double",
                        help="arithmetic of the wake-convection kernel (default double)")
    parser.add_argument("--symmetry", choices=("none", "mirror"), default="none",
                        help="mirror: compute the right half only (default none: both)")
    args = parser.parse_args()
    # compile (or load) the kernels before timing
    run(2, 4, 3, args.wake, args.precision, args.symmetry)
    load_start = os.getloadavg()[0]
    wall, cpu, cl, cd = run(args.nc, args.ns, args.steps, args.wake, args.precision,
                            args.symmetry)
    print(
        f"papilio panels={args.nc * args.ns} steps={args.steps} wall_s={wall:.3f} "
        f"CL_mean={cl:.5f} CDi_mean={cd:.5f} cpu_s={cpu:.3f} "
        f"load1_start={load_start:.2f} load1_end={os.getloadavg()[0]:.2f}"
    )


if __name__ == "__main__":
    main()
