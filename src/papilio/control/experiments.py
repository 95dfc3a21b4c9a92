"""The closed-loop experiments of a controlled case (issue item 3), one JSON of numbers.

Run::

    python -m papilio.control.experiments cases/yokoyama2013_controlled.toml \\
        --out out/control_experiments [--flaps 20] [--only theta,eigenvector,abdomen,gust,mass]

Each experiment flies the controlled case from its orbit's start (``free_flight.
initial_state``) and the same start without control, and reports ``theta_t`` at the sampling
instants relative to the orbit's (``x_ref``), when and why a flight stopped, and the inputs
used:

``theta``
    ``[perturbation] theta_t_rad = 0.05``, ``flaps`` flaps: back within 0.02 rad after 5 flaps,
    never beyond 0.2 rad; the open loop leaves +-0.5 rad or is stopped within 10 flaps?
``eigenvector``
    The start perturbed along the leading unstable eigenvector of ``A`` (the gains file's
    monodromy; real part of a complex pair, scaled so that its largest component is 5 state
    scales, as the 0.05 rad of ``theta``).
``abdomen``
    ``papilio control``'s abdomen-only design (inputs ``theta_a.C0``, ``theta_a.C1``) of the
    same orbit, sampled as the case's controller, from ``theta_t + 0.05 rad``: closed-loop
    multipliers and the flight.
``gust``
    A vertical gust: the air moves up at 0.3 m/s (lab +y) during the second flap
    ``[T, 2T)`` after the start, from the unperturbed orbit, with and without control.
``mass``
    The abdomen's mass changed by +-20 % (its inertia scaled with it) without redesign, from
    the unperturbed orbit's state: the orbit no longer is one; does the controller hold?

The limits of the flights are widened to 5 m of travel (a 20-flap flight moves about 1 m
downstream with the air) and 360 deg of pitch; flights are stopped by those or by a
non-finite state only.

Each flight also reports the **lateral attitude** at the sampling instants
(``lateral_attitude_rad``: the larger of ``|phi_t1|`` (roll) and ``|phi_t3|`` (yaw)). The
controller is Senda et al. 2012's, designed on the longitudinal map, but the free flight is
the 15-DOF model: a symmetric flight keeps the lateral coordinates at zero only up to
round-off, and a lateral mode that grows from there stops a flight that the longitudinal
loop holds. This number tells the two causes of a stop apart.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from papilio.control.lqr import LqrGains
from papilio.control.sampled import body_state
from papilio.errors import DivergenceError, PapilioError
from papilio.files import atomic_write_text

#: The experiments, in order.
EXPERIMENTS: tuple[str, ...] = ("theta", "eigenvector", "abdomen", "gust", "mass")
#: Issue item 3's thresholds [rad].
BACK_WITHIN, NEVER_BEYOND, OPEN_LEAVES = 0.02, 0.2, 0.5
#: The thorax's lateral Euler angles in ``q``: roll ``phi_t1`` and yaw ``phi_t3`` (Yokoyama et
#: al. 2013's 1-2-3 sequence; ``phi_t2`` is the pitch ``theta_t``).
LATERAL_ANGLES: tuple[int, int] = (3, 5)


def _widened(case: Any) -> Any:
    ff = replace(case.free_flight, max_displacement=5.0, max_attitude=2.0 * math.pi)
    return replace(case, free_flight=ff)


def _fly(case: Any, flaps: int, setup: Any = None) -> dict[str, Any]:
    """Fly ``case`` (its start, perturbation, control); theta_t at every flap start."""
    from papilio.simulate import Simulation

    sim = Simulation(_widened(case).with_flaps(flaps))
    theta: list[float] = []
    lateral: list[float] = []

    def sample(s: Any) -> None:
        theta.append(float(body_state(s.loop.q, s.loop.qd, ("theta_t",))[0]))
        lateral.append(float(np.max(np.abs(np.asarray(s.loop.q)[list(LATERAL_ANGLES)]))))
    sim.add_sampler(sample)
    if setup is not None:
        setup(sim)
    if sim.loop.started:  # restored by the setup: its start is a sampling instant too
        sample(sim)
        if sim.controller is not None:
            sim.controller(sim)
    start = time.perf_counter()
    stop = ""
    try:
        sim.run()
    except DivergenceError as err:
        stop = " ".join(str(err).split())
    out: dict[str, Any] = {"theta_t_rad": theta, "stopped": stop,
                           "flaps_flown": max(0, len(theta) - 1),
                           "lateral_attitude_rad": lateral,
                           "max_lateral_attitude_rad": max(lateral, default=0.0),
                           "wall_s": time.perf_counter() - start}
    if sim.controller is not None:
        s = sim.controller.summary()
        out["max_abs_delta_u_rad"] = s.get("max_abs_delta_u_rad")
        out["saturated_samples"] = s.get("saturated_samples")
    return out


def _judge(run: dict[str, Any], theta_ref: float, closed: bool) -> dict[str, Any]:
    dev = np.asarray(run["theta_t_rad"], dtype=float) - theta_ref
    run["theta_t_deviation_rad"] = dev.tolist()
    run["max_abs_theta_t_deviation_rad"] = float(np.max(np.abs(dev))) if dev.size else None
    if closed:
        run["back_within_0.02_after_5_flaps"] = bool(dev.size > 5 and np.all(
            np.abs(dev[5:]) <= BACK_WITHIN))
        run["never_beyond_0.2"] = bool(np.all(np.abs(dev) <= NEVER_BEYOND))
        run["never_stopped"] = run["stopped"] == ""
    else:
        first = dev[: 11]
        run["leaves_0.5_or_stopped_within_10_flaps"] = bool(
            np.any(np.abs(first) > OPEN_LEAVES) or (run["stopped"] != ""
                                                     and run["flaps_flown"] < 10))
    return run


def _pair(case: Any, flaps: int, theta_ref: float, setup: Any = None) -> dict[str, Any]:
    from papilio.simulate.config import ControlConfig

    return {"closed_loop": _judge(_fly(case, flaps, setup), theta_ref, True),
            "open_loop": _judge(_fly(replace(case, control=ControlConfig()), flaps, setup),
                                theta_ref, False)}


def run_experiments(case_path: str | Path, out: str | Path, flaps: int = 20,
                    only: tuple[str, ...] = EXPERIMENTS, workers: int | None = None
                    ) -> dict[str, Any]:
    """Run the experiments (module docstring); write and return ``out/experiments.json``.

    Parameters
    ----------
    case_path
        The controlled case file.
    out
        Output folder.
    flaps
        Flaps of each flight.
    only
        The experiments to run (names of :data:`EXPERIMENTS`).
    workers
        Parallel flights of the abdomen-only design.

    Returns
    -------
    dict
        The numbers (also in ``out/experiments.json``).
    """
    from papilio.control.design import design_from_orbit, write_controlled
    from papilio.io.case import load_case
    from papilio.simulate.config import PerturbationConfig

    case = load_case(case_path)
    if case.control.law != "lqr":
        raise PapilioError(f"{case_path}: not a controlled case (control.law = 'lqr')")
    gains = LqrGains.load(case.control.gains)
    names = gains.state_names
    theta_ref = float(gains.x_ref[names.index("theta_t")])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    res: dict[str, Any] = {"case": str(case_path), "flaps": flaps,
                           "closed_loop_multipliers_max_abs": float(
                               np.max(np.abs(gains.closed_loop_multipliers))),
                           "open_loop_multipliers_max_abs": float(
                               np.max(np.abs(np.linalg.eigvals(gains.a))))}
    pert = PerturbationConfig(theta_t=0.05)
    if "theta" in only:
        res["theta"] = _pair(replace(case, perturbation=pert), flaps, theta_ref)
    if "eigenvector" in only:
        lam, vec = np.linalg.eig(gains.a)
        k = int(np.argmax(np.abs(lam)))
        scales = 1.0 / np.sqrt(np.diag(gains.q))
        v = np.real(vec[:, k] * np.exp(-1j * np.angle(vec[np.argmax(np.abs(vec[:, k])), k])))
        v = 5.0 * v / np.max(np.abs(v / scales))
        d = dict(zip(names, v, strict=True))
        p = PerturbationConfig(y=d.get("y_t", 0.0), theta_t=d.get("theta_t", 0.0),
                               xdot=d.get("xdot_t", 0.0), ydot=d.get("ydot_t", 0.0),
                               thetadot_t=d.get("thetadot_t", 0.0))
        res["eigenvector"] = {"multiplier": [float(lam[k].real), float(lam[k].imag)],
                              "perturbation": {n: float(x) for n, x in d.items()},
                              **_pair(replace(case, perturbation=p), flaps, theta_ref)}
    if "abdomen" in only:
        orbit = Path(case.free_flight.initial_state or "").parent
        # sampled as the case's own controller (once or twice per period), its Jacobians by
        # the same difference steps
        steps = gains.design_steps
        design = design_from_orbit(case_path, inputs="abdomen", workers=workers,
                                   samples_per_period=gains.samples_per_period,
                                   state_step=steps.get("state_step"),
                                   parameter_step=steps.get("parameter_step_rad"))
        files = write_controlled(design, out / "abdomen", "abdomen")
        ab = load_case(files["case"])
        res["abdomen"] = {"closed_loop_multipliers": design.summary()["closed_loop_multipliers"],
                          "max_abs": design.design.max_abs, "orbit": str(orbit),
                          "closed_loop": _judge(_fly(replace(ab, perturbation=pert), flaps),
                                                theta_ref, True)}
    if "gust" in only:
        period = case.period

        def gust(sim: Any) -> None:
            base = np.array(sim.aero.freestream, dtype=float)
            starts: list[float] = []

            def at_sample(s: Any) -> None:
                starts.append(s.loop.t)  # the first sample is the start of the free flight
                t = s.loop.t - starts[0]
                up = period * (1 - 1e-9) <= t < 2 * period * (1 - 1e-9)
                # the aerodynamics' frame is the lab's (x downstream, y up)
                s.aero.freestream = base + (np.array([0.0, 0.3, 0.0]) if up else 0.0)
            sim.add_sampler(at_sample)

        res["gust"] = {"gust_m_s": 0.3, "from_start_s": period, "to_start_s": 2 * period,
                       **_pair(case, flaps, theta_ref, gust)}
    if "mass" in only:
        res["mass"] = {f"{s:+d}%": _mass_pair(case, 1.0 + s / 100.0, flaps, theta_ref)
                       for s in (-20, 20)}
    path = out / "experiments.json"
    atomic_write_text(path, json.dumps(res, indent=1) + "\n")
    return res


def _mass_pair(case: Any, factor: float, flaps: int, theta_ref: float) -> dict[str, Any]:
    """Both flights with the abdomen's mass and inertia times ``factor`` (no redesign)."""
    from papilio.simulate.checkpoint import SimulationState
    from papilio.simulate.config import ControlConfig

    b = case.butterfly.abdomen
    animal = replace(case.butterfly, abdomen=replace(b, mass=b.mass * factor,
                                                     inertia=np.asarray(b.inertia) * factor))
    state = SimulationState.load(case.free_flight.initial_state)
    state.loop.stale = True  # re-solve the current accelerations with the new abdomen
    # the orbit's saved state belongs to the nominal animal: restored without the identity
    # check (the point is to fly it with another abdomen)
    ff = replace(case.free_flight, initial_state=None, prescribed_flaps=0)
    mod = replace(case, butterfly=animal, free_flight=ff)
    spf = case.time.steps_per_flap

    def restore(sim: Any) -> None:
        sim.restore(state)
        sim.lead_flaps = state.loop.n_steps // spf

    return {"abdomen_mass_kg": b.mass * factor,
            "closed_loop": _judge(_fly(mod, flaps, restore), theta_ref, True),
            "open_loop": _judge(_fly(replace(mod, control=ControlConfig()), flaps, restore),
                                theta_ref, False)}


def main(argv: list[str] | None = None) -> int:
    """Command line (module docstring).

    Parameters
    ----------
    argv
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit code (0, or 2 on bad input).
    """
    p = argparse.ArgumentParser(prog="python -m papilio.control.experiments",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("case", help="controlled case (control.law = 'lqr')")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--flaps", type=int, default=20)
    p.add_argument("--only", default=",".join(EXPERIMENTS))
    p.add_argument("--workers", type=int, default=None)
    args = p.parse_args(argv)
    only = tuple(x.strip() for x in args.only.split(",") if x.strip())
    bad = [x for x in only if x not in EXPERIMENTS]
    if bad:
        print(f"papilio: error: --only {bad}: choose from {', '.join(EXPERIMENTS)}",
              file=sys.stderr)
        return 2
    try:
        res = run_experiments(args.case, args.out, args.flaps, only, args.workers)
    except PapilioError as err:
        print(f"papilio: error: {err}", file=sys.stderr)
        return 2
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
