"""``papilio stability DIR_OR_CASE --out DIR``: Floquet multipliers of a periodic orbit.

Usage::

    papilio stability out/trim_b --out out/stab_b [--json] [--workers N] [--scheduler ADDR]
                      [--step 0.1] [--steps 0.03,0.1,0.3] [--amplitude 0.1]
                      [--periods 12] [--bound-theta 0.35] [--bound-y 0.01]
    papilio stability cases/yokoyama2013_periodic.toml --out out/stab_b

``DIR_OR_CASE`` is a ``papilio trim`` folder or a trimmed case file
(:class:`papilio.analysis.orbit.PeriodicOrbit`). Senda et al. 2012, Sec. 5.2: the monodromy
matrix of the body state by central differences of one-period flights (step ``--step`` in
the state scales; the step study repeats it for ``--steps``), its multipliers and modes, the
nonlinear check (the full model flown two periods from the orbit perturbed along the leading
mode -- the largest multiplier that is not the height gauge's exact 1 of a memoryless model --
``--amplitude`` in state scales, against ``|lambda_1|^2``), and the flights of
Senda et al. 2012 Fig. 11: the orbit and the same perturbation flown up to ``--periods``
periods or until they leave the bounds (``|d theta_t| > --bound-theta`` rad or
``|d y_t| > --bound-y`` m from the orbit's first period repeated).

Writes ``DIR/stability.json`` (exactly: ``state_names``, ``monodromy``, ``multipliers``
[[re, im], ...], ``max_abs``, ``step_study`` {``steps``, ``max_abs``}, ``nonlinear_check``
{``predicted_growth``, ``simulated_growth``}; printed with ``--json``),
``DIR/stability_details.json`` (mode names and vectors, periods to the bounds, wall times),
``DIR/multipliers.png`` and ``DIR/flights.png``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time as _time
from typing import Any

import numpy as np

from papilio.commands.options import add_dask_options, add_subcommand
from papilio.errors import ConfigError
from papilio.files import refuse_file_as_folder


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``stability`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The program's subcommand parsers.
    """
    p = add_subcommand(subparsers, "stability", "Floquet multipliers of a periodic orbit", __doc__)
    p.add_argument("orbit", help="papilio trim folder or trimmed case file")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--json", action="store_true", help="print stability.json's object")
    add_dask_options(p)
    p.add_argument("--step", type=float, default=0.1,
                   help="central-difference step in state scales (default 0.1)")
    p.add_argument("--steps", default="0.03,0.1,0.3", help="steps of the step study")
    p.add_argument("--amplitude", type=float, default=0.1,
                   help="perturbation of the nonlinear check and the flights [state scales]")
    p.add_argument("--periods", type=int, default=12, help="longest perturbed flight [periods]")
    p.add_argument("--bound-theta", type=float, default=0.35, help="pitch bound [rad]")
    p.add_argument("--bound-y", type=float, default=0.01, help="height bound [m]")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(handler=main)


def _floats(text: str, flag: str) -> list[float]:
    try:
        vals = [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise ConfigError(f"{flag} = {text!r}: must be comma-separated numbers") from None
    if not vals or any(not (v > 0) for v in vals):
        raise ConfigError(f"{flag} = {text!r}: must be positive numbers")
    return vals


def periods_within(times: np.ndarray, states: np.ndarray, ref_times: np.ndarray,
                   ref_states: np.ndarray, period: float, bounds: dict[int, float]) -> float:
    """Periods flown before the deviation from the orbit's first period repeated leaves bounds.

    ``bounds`` maps a state index to its largest allowed ``|deviation|``; the deviation at
    ``t`` compares with the orbit at the same phase ``t mod T`` (linear interpolation of the
    reference period). Returns the time of the first violation in periods (the flight's
    length if none).

    Parameters
    ----------
    times, states : numpy.ndarray
        The flight's times [s] and body states.
    ref_times, ref_states : numpy.ndarray
        The orbit's first period.
    period : float
        ``T`` [s].
    bounds : dict
        State index to the largest allowed deviation.

    Returns
    -------
    float
        Periods flown within the bounds.
    """
    t0 = times[0]
    phase = np.mod(times - t0, period)
    ref = np.column_stack([np.interp(phase, ref_times - ref_times[0], ref_states[:, j])
                           for j in range(ref_states.shape[1])])
    dev = states - ref
    bad = np.zeros(times.size, dtype=bool)
    for j, b in bounds.items():
        bad |= np.abs(dev[:, j]) > b
    k = np.nonzero(bad)[0]
    end = times[k[0]] if k.size else times[-1]
    return float((end - t0) / period)


def main(args: argparse.Namespace) -> int:
    """Handler of ``papilio stability``.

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
    from papilio.analysis.floquet import floquet_modes, leading_mode, monodromy, nonlinear_check
    from papilio.analysis.orbit import PeriodicOrbit

    steps = _floats(args.steps, "--steps")
    for flag, value in (("--step", args.step), ("--amplitude", args.amplitude),
                        ("--bound-theta", args.bound_theta), ("--bound-y", args.bound_y)):
        if not value > 0:
            raise ConfigError(f"{flag} = {value!r}: must be > 0")
    if args.periods < 2:
        raise ConfigError(f"--periods = {args.periods!r}: must be >= 2")
    out = refuse_file_as_folder(args.out)
    orbit = PeriodicOrbit.load(args.orbit)
    pmap = orbit.period_map()
    x0, p0 = orbit.x0, pmap.p0
    names = list(pmap.state_names)
    start = _time.perf_counter()
    wall: dict[str, float] = {}

    def say(text: str) -> None:
        if not args.quiet:
            print(f"papilio stability: {text} ({_time.perf_counter() - start:.1f} s)",
                  file=sys.stderr, flush=True)

    with FlightPool(workers=args.workers, scheduler=args.scheduler) as pool:
        mats = {}
        for h in sorted(set(steps) | {args.step}):
            t = _time.perf_counter()
            mats[h] = monodromy(pmap, x0, p0, h, pool)
            wall[f"monodromy_step_{h:g}_s"] = _time.perf_counter() - t
            say(f"monodromy with step {h:g}: max |lambda| = "
                f"{np.max(np.abs(np.linalg.eigvals(mats[h]))):.4g}")
        A = mats[args.step]
        modes = floquet_modes(A, names, pmap.scales)
        t = _time.perf_counter()
        lead = leading_mode(modes, names, pmap.gauge_states)
        chk = nonlinear_check(pmap, x0, modes, p0, amplitude=args.amplitude, periods=2,
                              pool=pool, mode=lead)
        wall["nonlinear_check_s"] = _time.perf_counter() - t
        say(f"nonlinear check: |lambda_1|^2 = {chk.predicted_growth:.4g}, flown "
            f"{chk.simulated_growth:.4g}")
        xi = np.real(modes.vectors[:, lead])
        dx = args.amplitude * xi / np.linalg.norm(xi / pmap.scales)
        t = _time.perf_counter()
        ref, unpert, pert = pool.fly_many(pmap, [(x0, p0), (x0, p0), (x0 + dx, p0)],
                                          periods=args.periods, trajectory=True)
        wall["flights_s"] = _time.perf_counter() - t
    T = pmap.period
    one = ref.times <= ref.times[0] + T * (1 + 1e-9)
    bounds = {names.index("theta_t"): args.bound_theta, names.index("y_t"): args.bound_y}
    within = {
        "orbit": periods_within(unpert.times, unpert.states, ref.times[one], ref.states[one],
                                T, bounds),
        "perturbed": periods_within(pert.times, pert.states, ref.times[one], ref.states[one],
                                    T, bounds),
    }
    say(f"periods within the bounds: orbit {within['orbit']:.2f}, perturbed "
        f"{within['perturbed']:.2f}")
    result = {
        "state_names": names,
        "monodromy": A.tolist(),
        "multipliers": [[float(z.real), float(z.imag)] for z in modes.multipliers],
        "max_abs": modes.max_abs,
        "step_study": {"steps": [float(h) for h in steps],
                       "max_abs": [float(np.max(np.abs(np.linalg.eigvals(mats[h]))))
                                   for h in steps]},
        "nonlinear_check": {"predicted_growth": chk.predicted_growth,
                            "simulated_growth": chk.simulated_growth},
    }
    details: dict[str, Any] = {
        "orbit": str(args.orbit),
        "case": orbit.case.name,
        "aerodynamics": orbit.case.aerodynamics.model,
        "wake": orbit.case.aerodynamics.wake,
        "modes": [{"multiplier": [float(z.real), float(z.imag)], "abs": float(abs(z)),
                   "name": n, "vector_real": np.real(modes.vectors[:, k]).tolist(),
                   "vector_imag": np.imag(modes.vectors[:, k]).tolist()}
                  for k, (z, n) in enumerate(zip(modes.multipliers, modes.names, strict=True))],
        "state_scales": pmap.scales.tolist(),
        "step": args.step,
        "amplitude": args.amplitude,
        "perturbation": dict(zip(names, dx.tolist(), strict=True)),
        "nonlinear_relative_error": chk.relative_error,
        "nonlinear_check_mode": lead,
        "periods_within_bounds": within,
        "bounds": {"theta_t_rad": args.bound_theta, "y_t_m": args.bound_y},
        "diverged": {"orbit": unpert.diverged, "perturbed": pert.diverged},
        "wall_s": dict(wall, total_s=_time.perf_counter() - start),
        "workers": args.workers,
    }
    from papilio.files import atomic_write_text

    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "stability.json", json.dumps(result, indent=2) + "\n")
    atomic_write_text(out / "stability_details.json", json.dumps(details, indent=2) + "\n")
    from papilio.viz.stability import plot_multipliers, plot_perturbed_flights

    plot_multipliers(modes.multipliers, modes.names, out / "multipliers.png",
                     title=f"{orbit.case.name}: Floquet multipliers")
    plot_perturbed_flights({"orbit": unpert, "perturbed": pert}, T, out / "flights.png",
                           title=f"{orbit.case.name}: from the orbit and a perturbation")
    if args.json:
        print(json.dumps(result))
    else:
        for k, (z, n) in enumerate(zip(modes.multipliers, modes.names, strict=True)):
            print(f"mode {k + 1}: lambda = {z.real:+.4g}{z.imag:+.4g}j, |lambda| = {abs(z):.4g}"
                  f"  ({n})")
        print(f"max |lambda| = {modes.max_abs:.4g}; step study {result['step_study']}")
        print(f"nonlinear check: predicted {chk.predicted_growth:.4g}, simulated "
              f"{chk.simulated_growth:.4g}")
        print(f"periods within bounds: {within}")
    return 0
