"""The peer's side of the flapping-wing benchmark: the same case in PteraSoftware 5.1.

Runs with a Python that has ``pterasoftware==5.1.0`` installed (its own virtual environment,
outside this repository; see ``compare_pterasoftware.sh``). It does not import papilio and
uses only PteraSoftware's public API.

The case is the one of ``flapping_wing.py``: a flat rectangular wing of chord 1 m and span
4 m made of two 2 m halves meeting at the symmetry plane; NS spanwise panels over the whole
span (NS/2 per half), NC chordwise, uniform spacing; free stream 1 m/s at 5 deg angle of
attack, density 1.225 kg/m^3; both halves flap about the body x axis at the root with
phi(t) = 30 deg sin(2 pi t / 4 s), right tip up for phi > 0 and the left half mirrored;
dt = 0.08 s; coefficients on q S with S = 4 m^2, lift normal to the free stream in the x-z
plane, drag along it; means over the last flap (last 50 steps).

How it is set up in PteraSoftware
---------------------------------
* Geometry: one ``Wing`` (root and tip ``WingCrossSection``, chord 1 m, tip 2 m out, NS/2
  uniform spanwise panels, NC uniform chordwise panels) with ``symmetric=True`` about the
  plane y = 0. Flapping the wing axes about x would turn a "type 4" wing (symmetry plane
  coincident with the wing's own xz plane, meshed as one lattice) into a "type 5" one at the
  first step, which PteraSoftware refuses, so the root leading edge sits ``ROOT_OFFSET_M``
  (1 um) off the plane: the wing is type 5 from the start and PteraSoftware splits it into
  two ``Wing`` objects, the half and its reflection. That is papilio's layout too (two
  surfaces meeting at the symmetry plane); the two roots are 2 um apart instead of touching.
* Airfoil: a symmetric NACA 4-digit section. A vortex lattice only meshes the mean camber
  line, which is flat for any symmetric section ("naca0000" is rejected by PteraSoftware),
  so the lattice is a flat plate; ``naca0012`` is used (the checked panel z coordinates are
  zero at phi = 0).
* Motion: a ``WingMovement`` per half with ``ampAngles_Gs_to_Wn_ixyz=(30, 0, 0)``,
  ``periodAngles_Gs_to_Wn_ixyz=(4, 0, 0)``, sine spacing, zero phase, rotating about the
  root leading edge (``rotationPointOffset_Gs_Ler`` = 0), i.e. about the body x axis. The
  reflected half's angles are in reflected axes, so the same amplitude gives the mirrored
  motion (checked: at t = 0.4 s both tips are 17.6 deg up).
* Time: ``delta_time=0.08`` and ``num_steps = STEPS + 1``. PteraSoftware's step 0 is the
  wing at t = 0 solved without a wake (its impulsive start); papilio places the wing at t = 0
  and solves first at t = dt. With one extra step the loads of PteraSoftware's steps
  1..STEPS are at the same instants n dt as papilio's, and the means are over the same
  times.
* Solver: ``UnsteadyRingVortexLatticeMethodSolver.run(prescribed_wake=False)`` (free wake;
  ``--wake prescribed`` for its prescribed wake, the counterpart of papilio's ``--wake
  rigid``), ``calculate_streamlines=False`` (post-processing only), no progress bar.
* Coefficients: PteraSoftware's own coefficients use the airplane's ``s_ref`` and wind axes,
  and the airplanes its movement generates for each step carry ``s_ref = 2 m^2`` (the first
  Wing's area, the half after the split) although the base airplane is given 4 m^2, so they
  would come out twice ours. This script therefore sums the panel forces in the first
  airplane's geometry axes (x aft, y right, z up, the same axes as papilio's case) and
  projects them on the free stream direction ``vInf_GP1__E`` (drag) and on the normal to it
  in the x-z plane pointing up (lift), divided by q S with S = 4 m^2. Means are plain
  arithmetic means of steps STEPS-49..STEPS, as papilio's (PteraSoftware's own
  ``finalMeanForceCoefficients_W`` is a trapezoidal average over its last cycle).

Differences that remain (PteraSoftware's own modelling, not settable through its API): its
vortex cores start at 3% of the wing's mean chord for bound and wake segments alike and grow
with age (Lamb-Oseen with Squire's parameter 1e-4, nu = 15.06e-6 m^2/s), which is not
papilio's core model; it takes the surface motion velocity and dGamma/dt as first-order
backward differences (papilio: analytic rates and BDF2), which shows as a one-step phase lag
of its CL history but does not move the means over a whole flap.

``wall_s`` is the wall time of ``solver.run()`` only (building the problem, which meshes
every step's geometry up front, is not timed), after a short warm-up run that compiles the
Numba kernels.

Usage::

    python benchmarks/pterasoftware_flapping_wing.py NC NS STEPS [--wake free|prescribed]
        [--history FILE]

prints one line::

    pterasoftware panels=<NC*NS> steps=<STEPS> wall_s=<s> CL_mean=<...> CDi_mean=<...>
        cpu_s=<s> load1_start=<...> load1_end=<...>

``cpu_s`` is the CPU time of ``solver.run()`` summed over the process's threads (spinning
OpenMP workers included: export ``OMP_WAIT_POLICY=PASSIVE`` to leave them out);
``load1_start`` / ``load1_end`` are the machine's one-minute load average before and after
the timed run (the run's wall time is only comparable with another's at similar loads).
"""

from __future__ import annotations

import argparse
import logging
import os
import time

import numpy as np
import pterasoftware as ps

CHORD_M = 1.0
HALF_SPAN_M = 2.0
SPEED_M_S = 1.0
ALPHA_DEG = 5.0
DENSITY = 1.225
AMPLITUDE_DEG = 30.0
PERIOD_S = 4.0
DT_S = 0.08
STEPS_PER_FLAP = 50
REFERENCE_AREA_M2 = 2.0 * HALF_SPAN_M * CHORD_M
ROOT_OFFSET_M = 1e-6  # keeps the wing "type 5" (see the module docstring)
AIRFOIL = "naca0012"


def _section(n_span: int | None, y: float) -> ps.geometry.wing_cross_section.WingCrossSection:
    return ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=ps.geometry.airfoil.Airfoil(name=AIRFOIL),
        num_spanwise_panels=n_span,
        chord=CHORD_M,
        Lp_Wcsp_Lpp=(0.0, y, 0.0),
        control_surface_symmetry_type="symmetric",
        spanwise_spacing="uniform" if n_span is not None else None,
    )


def build_problem(n_chord: int, n_span: int, steps: int) -> ps.problems.UnsteadyProblem:
    """The two flapping halves, the operating point and the time stepping."""
    if n_span % 2:
        raise SystemExit(f"NS = {n_span}: must be even (two halves)")
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[_section(n_span // 2, 0.0), _section(None, HALF_SPAN_M)],
        name="right",
        Ler_Gs_Cgs=(0.0, ROOT_OFFSET_M, 0.0),
        symmetric=True,
        symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0),
        num_chordwise_panels=n_chord,
        chordwise_spacing="uniform",
    )
    airplane = ps.geometry.airplane.Airplane(
        wings=[wing],
        name="flapping wing",
        s_ref=REFERENCE_AREA_M2,
        c_ref=CHORD_M,
        b_ref=2.0 * HALF_SPAN_M,
    )
    # the Airplane split the symmetric wing into the half and its reflection
    wing_movements = [
        ps.movements.wing_movement.WingMovement(
            base_wing=half,
            wing_cross_section_movements=[
                ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                    base_wing_cross_section=section
                )
                for section in half.wing_cross_sections
            ],
            ampAngles_Gs_to_Wn_ixyz=(AMPLITUDE_DEG, 0.0, 0.0),
            periodAngles_Gs_to_Wn_ixyz=(PERIOD_S, 0.0, 0.0),
            spacingAngles_Gs_to_Wn_ixyz=("sine", "sine", "sine"),
            phaseAngles_Gs_to_Wn_ixyz=(0.0, 0.0, 0.0),
        )
        for half in airplane.wings
    ]
    airplane_movement = ps.movements.airplane_movement.AirplaneMovement(
        base_airplane=airplane, wing_movements=wing_movements
    )
    operating_point = ps.operating_point.OperatingPoint(
        rho=DENSITY, vCg__E=SPEED_M_S, alpha=ALPHA_DEG, beta=0.0
    )
    movement = ps.movements.movement.Movement(
        airplane_movements=[airplane_movement],
        operating_point_movement=ps.movements.operating_point_movement.OperatingPointMovement(
            base_operating_point=operating_point
        ),
        delta_time=DT_S,
        num_steps=steps + 1,  # step 0 is t = 0 (see the module docstring)
    )
    return ps.problems.UnsteadyProblem(movement=movement)


def coefficients(problem: ps.problems.UnsteadyProblem) -> tuple[np.ndarray, np.ndarray]:
    """CL and CDi at steps 1..STEPS (t = n dt) from the panel forces in geometry axes."""
    cl, cd = [], []
    for steady in problem.steady_problems[1:]:
        v_inf = np.asarray(steady.operating_point.vInf_GP1__E, dtype=float)
        drag_dir = v_inf / np.linalg.norm(v_inf)
        lift_dir = np.array([-drag_dir[2], 0.0, drag_dir[0]])
        q_s = 0.5 * steady.operating_point.rho * float(v_inf @ v_inf) * REFERENCE_AREA_M2
        force = np.zeros(3)
        for airplane in steady.airplanes:
            for wing in airplane.wings:
                for panel in np.ravel(wing.panels):
                    force += panel.forces_GP1
        cl.append(force @ lift_dir / q_s)
        cd.append(force @ drag_dir / q_s)
    return np.array(cl), np.array(cd)


def run(
    n_chord: int, n_span: int, steps: int, wake: str, history: str | None = None
) -> tuple[float, float, float, float]:
    """Run the case; returns (solver wall seconds, solver CPU seconds of all threads, CL mean,
    CDi mean over the last flap)."""
    problem = build_problem(n_chord, n_span, steps)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
        unsteady_problem=problem
    )
    start = time.perf_counter()
    start_cpu = time.process_time()
    solver.run(
        prescribed_wake=(wake == "prescribed"), calculate_streamlines=False, show_progress=False
    )
    wall = time.perf_counter() - start
    cpu = time.process_time() - start_cpu
    cl, cd = coefficients(problem)
    if history is not None:
        t = DT_S * np.arange(1, steps + 1)
        np.savetxt(history, np.column_stack([t, cl, cd]), header="t_s CL CDi", fmt="%.8g")
    last = slice(max(0, steps - STEPS_PER_FLAP), steps)
    return wall, cpu, float(cl[last].mean()), float(cd[last].mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("nc", type=int, help="chordwise panels")
    parser.add_argument("ns", type=int, help="spanwise panels over the whole span (even)")
    parser.add_argument("steps", type=int, help="time steps (50 per flap)")
    parser.add_argument("--wake", choices=("free", "prescribed"), default="free")
    parser.add_argument("--history", help="also write t, CL, CDi of every step to this file")
    args = parser.parse_args()
    logging.getLogger("pterasoftware").setLevel(logging.ERROR)
    run(2, 4, 3, args.wake)  # compile the Numba kernels before timing
    load_start = os.getloadavg()[0]
    wall, cpu, cl, cd = run(args.nc, args.ns, args.steps, args.wake, args.history)
    print(
        f"pterasoftware panels={args.nc * args.ns} steps={args.steps} wall_s={wall:.3f} "
        f"CL_mean={cl:.5f} CDi_mean={cd:.5f} cpu_s={cpu:.3f} "
        f"load1_start={load_start:.2f} load1_end={os.getloadavg()[0]:.2f}"
    )


if __name__ == "__main__":
    main()
