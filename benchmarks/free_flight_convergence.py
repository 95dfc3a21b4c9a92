"""The first free flap of Yokoyama et al. 2013's individual B in the mesh, the step and the
leading-edge model, with the budgets that explain its pitch and height.

Flies ``cases/yokoyama2013_free_flight.toml`` (2 prescribed lead-in flaps, release, one free
flap) with dotted-key overrides of the case file, appends one JSON line to OUT.jsonl and saves
the time series beside it (``OUT_<overrides>.npz``)::

    PYTHONPATH=src python benchmarks/free_flight_convergence.py run OUT.jsonl \
        aerodynamics.leading_edge=shedding aerodynamics.n_chord=9 aerodynamics.n_span=18 \
        time.steps_per_flap=200

Values are parsed as TOML scalars (``free_flight.release_phase=0.25``). A row holds the thorax
pitch theta_t [rad] and the thorax COM's height change dy [m] half a flap and a flap after the
release, the same for the animal's centre of mass, the release state, the mean lift of the
free flap and of the lead-in's last flap, the step-to-step roughness of the free flap's lift,
and the wall and CPU seconds with the load average. ::

    PYTHONPATH=src python benchmarks/free_flight_convergence.py budget OUT_<overrides>.npz

prints, from a saved run, the budgets of docs/aerodynamics.md ("The first free flap:
convergence and causes"):

- height: the animal's COM moves only under the aerodynamic force and gravity, so its height
  change at T after the release is the lead-in's vertical control force removed (its mean and
  its oscillating part, integrated as ``-(1/m) int (T - s) F(s) ds``) plus the change of the
  lift from the lead-in's flap at the same phase; the thorax COM adds its swing about the
  animal's COM;
- pitch: the aerodynamic moment about the animal's COM (the moment about the thorax COM plus
  the levers of the lift and the drag), over the downstroke (0-0.55 T) and the flap;
- release: the deviation from the prescribed orbit that removing the lead-in's control alone
  would cause by T, linear (``-int (T - s) M_ff^-1 tau_cont,f ds`` along the lead-in, f = x_t,
  y_t, theta_t), split into the flap-mean part (a drift) and the oscillating part (which a
  release pitch rate of ``-dtheta_osc / T`` would cancel).

Run with ``nice -n 5`` and ``NUMBA_NUM_THREADS=1`` on a shared machine: 10-150 s per
``normal`` run up to 12 x 24 panels, 30 s to tens of minutes with ``shedding``.
"""

from __future__ import annotations

import json
import os
import resource
import sys
import time
import tomllib
import warnings
from pathlib import Path

import numpy as np

from papilio.dynamics import ButterflyModel
from papilio.io.case import case_from_mapping, load_case
from papilio.outputs import generalized
from papilio.simulate import FullSystem, Simulation
from papilio.studies.spec import set_key

CASE = Path(__file__).resolve().parents[1] / "cases" / "yokoyama2013_free_flight.toml"
#: End of the downstroke of individual B's stroke [fraction of T] (the preset's beta law).
DOWNSTROKE = 0.55
#: Free coordinates of the longitudinal free flight: x_t, y_t, theta_t (phi_t2).
FREE = [0, 1, 4]


def _value(text: str) -> object:
    return text if text.isidentifier() else tomllib.loads(f"v = {text}")["v"]


def _tag(overrides: dict[str, object]) -> str:
    return "_".join(f"{k.split('.')[-1]}-{v}" for k, v in overrides.items()) or "shipped"


def first_free_flap(overrides: dict[str, object], save: Path | None = None) -> dict[str, object]:
    """Fly the case's first free flap with dotted-key overrides; the numbers of one row.

    Parameters
    ----------
    overrides
        Dotted case keys and their values.
    save
        Optional ``.npz`` path for the time series: time [s] (0 at the start of a downstroke),
        q, qd [m, rad], lift, drag [N], pitching moment about the thorax COM [N m], centre of
        mass [m] (lab axes), the generalized control and aerodynamic forces, the release time.

    Returns
    -------
    dict
        theta_t [rad] and dy [m] (thorax COM; ``dy_com`` the animal's COM) at the release, T/2
        and T after it; release state; mean lifts / mg; wall and CPU seconds; load average.
    """
    data = tomllib.loads(CASE.read_text())
    # one free flap, no files, and the attitude limit lifted (normal turns past 360 deg)
    study = {"time.flaps": 1, "output.vtk_every_steps": 0, "output.checkpoint_every_flaps": 0,
             "free_flight.max_attitude_deg": 3600.0}
    for key, value in {**study, **overrides}.items():
        set_key(data, key, value)
    case = case_from_mapping(data)
    row: dict[str, object] = {"overrides": dict(overrides), "load_start": os.getloadavg()[0]}
    cpu0 = resource.getrusage(resource.RUSAGE_SELF)
    w0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the validity report is the case's, not the study's
            result = Simulation(case).run()
    except Exception as exc:  # a diverged run is a row too
        row["error"] = f"{type(exc).__name__}: {exc}"
        result = None
    cpu1 = resource.getrusage(resource.RUSAGE_SELF)
    row["wall_s"] = time.perf_counter() - w0
    row["cpu_s"] = (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime)
    row["load_end"] = os.getloadavg()[0]
    if result is None:
        return row
    ds = result.dataset
    t = ds["time"].values
    q, qd = generalized(ds, "q").values, generalized(ds, "qd").values
    com, lift = ds["center_of_mass"].values, ds["lift"].values
    period, weight = case.period, result.summary["weight_N"]
    # the time axis keeps 0 at the start of a downstroke; the release is at release_phase T
    t_r = case.free_flight.release_phase * period
    i0 = int(np.argmin(np.abs(t - t_r)))
    row.update(period_s=period, release_s=float(t[i0]), t_end_s=float(t[-1]),
               diverged=result.summary.get("diverged"), theta_0=float(q[i0, 4]),
               vx_0=float(qd[i0, 0]), vy_0=float(qd[i0, 1]), pitch_rate_0=float(qd[i0, 4]),
               com_vy_0=float(np.gradient(com[:, 1], t)[i0]))
    for name, frac in (("half", 0.5), ("end", 1.0)):
        i = int(np.argmin(np.abs(t - t_r - frac * period)))
        if abs(t[i] - t_r - frac * period) > 0.5 * (t[1] - t[0]):
            continue
        row[f"theta_{name}"] = float(q[i, 4])
        row[f"dy_{name}"] = float(q[i, 1] - q[i0, 1])
        row[f"dy_com_{name}"] = float(com[i, 1] - com[i0, 1])
    free = (t >= t_r) & (t <= t_r + period + 1e-12)
    pre = (t >= t_r - period) & (t < t_r)
    row["lift_free_mg"] = float(np.trapezoid(lift[free], t[free]) / period / weight)
    row["lift_lead_in_mg"] = float(np.trapezoid(lift[pre], t[pre]) / period / weight)
    zigzag = np.diff(lift[free] / weight, 2) / 4  # a two-step zigzag's amplitude
    row["lift_zigzag_rms_mg"] = float(np.sqrt(np.mean(zigzag**2)))
    row["lift_zigzag_max_mg"] = float(np.abs(zigzag).max())
    if save is not None:
        np.savez(save, time=t, q=q, qd=qd, lift=lift, drag=ds["drag"].values,
                 pitching_moment=ds["pitching_moment"].values, center_of_mass=com,
                 tau_cont=generalized(ds, "tau_cont").values,
                 tau_air=generalized(ds, "tau_air").values,
                 weight=weight, period=period, release=t[i0])
    return row


def budget(path: Path, gravity: float = 9.80665) -> dict[str, float]:
    """Height, pitch and release budgets of a saved first free flap (see the module doc).

    Parameters
    ----------
    path
        A ``.npz`` written by :func:`first_free_flap`.
    gravity
        g [m/s^2].

    Returns
    -------
    dict
        Heights [m], moments [N m] (nose-up positive), angles [rad], rates [rad/s].
    """
    d = np.load(path)
    t, q, qd, T = d["time"], d["q"], d["qd"], float(d["period"])
    lift, drag, moment, com = d["lift"], d["drag"], d["pitching_moment"], d["center_of_mass"]
    weight = float(d["weight"])
    mass = weight / gravity
    t_r = float(d["release"]) if "release" in d else 0.0  # files from before the key: phase 0
    i0, i_t = int(np.argmin(np.abs(t - t_r))), int(np.argmin(np.abs(t - t_r - T)))
    pre = (t >= t_r - T - 1e-12) & (t <= t_r + 1e-12)
    free = (t >= t_r - 1e-12) & (t <= t_r + T + 1e-12)
    s_pre, s_free = t[pre] - (t_r - T), t[free] - t_r  # time since the release (lead-in: a flap on)
    out: dict[str, float] = {}
    # height: the animal's COM under the aerodynamic force and gravity only
    vy = np.gradient(com[:, 1], t)
    control_y = mass * np.gradient(vy, t)[pre] - lift[pre] + weight
    mean_control = np.trapezoid(control_y, s_pre) / T
    out["control_y_mean_N"] = float(mean_control)
    out["dy_com_control_mean_m"] = float(-mean_control * T**2 / (2 * mass))
    out["dy_com_control_oscillating_m"] = float(
        -np.trapezoid((T - s_pre) * (control_y - mean_control), s_pre) / mass)
    lead_in_lift = np.interp(s_free, s_pre, lift[pre])
    out["dy_com_lift_change_m"] = float(
        np.trapezoid((T - s_free) * (lift[free] - lead_in_lift), s_free) / mass)
    out["dy_com_m"] = float(com[i_t, 1] - com[i0, 1])
    out["dy_thorax_m"] = float(q[i_t, 1] - q[i0, 1])
    out["dy_thorax_about_com_m"] = out["dy_thorax_m"] - out["dy_com_m"]
    # pitch: the aerodynamic moment about the animal's COM
    ahead, above = -(q[:, 0] - com[:, 0]), q[:, 1] - com[:, 1]  # thorax COM from the animal's
    parts = {"thorax": moment, "lift_lever": ahead * lift, "drag_lever": above * drag}
    for name, lo in (("lead_in", t_r - T), ("free", t_r)):
        for span, hi in (("down", DOWNSTROKE), ("flap", 1.0)):
            m = (t >= lo - 1e-12) & (t <= lo + hi * T + 1e-12)
            dur = t[m][-1] - t[m][0]
            total = 0.0
            for part, series in parts.items():
                value = float(np.trapezoid(series[m], t[m]) / dur)
                out[f"moment_com_{name}_{span}_{part}_Nm"] = value
                total += value
            out[f"moment_com_{name}_{span}_Nm"] = total
    # release: what removing the lead-in's control alone would do by T (linear)
    case = load_case(CASE)
    system = FullSystem(ButterflyModel(case.butterfly.bodies, case.butterfly.joints,
                                       gravity=gravity))
    idx = np.flatnonzero(pre)
    accel = np.array([-np.linalg.solve(system.mass_matrix_and_bias(q[i], qd[i])[0][
        np.ix_(FREE, FREE)], d["tau_cont"][i, FREE]) for i in idx])
    mean_accel = np.trapezoid(accel, s_pre, axis=0) / T
    drift = mean_accel * T**2 / 2
    oscillating = np.trapezoid((T - s_pre)[:, None] * (accel - mean_accel), s_pre, axis=0)
    tau = d["tau_cont"][idx, 4]
    out["control_theta_mean_Nm"] = float(np.trapezoid(tau, s_pre) / T)
    out["control_theta_down_mean_Nm"] = float(tau[s_pre <= DOWNSTROKE * T].mean())
    out["dtheta_release_drift_rad"] = float(drift[2])
    out["dtheta_release_oscillating_rad"] = float(oscillating[2])
    out["cancelling_pitch_rate_rad_s"] = float(-oscillating[2] / T)
    out["dtheta_free_rad"] = float(q[i_t, 4] - q[i0, 4])
    return out


def main(argv: list[str]) -> None:
    if argv[:1] == ["budget"]:
        for path in argv[1:]:
            print(json.dumps({"file": path, **budget(Path(path))}))
        return
    if argv[:1] and argv[0].endswith(".jsonl"):  # ``run`` may be left out
        argv = ["run", *argv]
    if argv[:1] != ["run"] or len(argv) < 2:
        raise SystemExit(__doc__)
    out = Path(argv[1])
    overrides = {}
    for arg in argv[2:]:
        key, _, text = arg.partition("=")
        overrides[key] = _value(text)
    row = first_free_flap(overrides, save=out.with_name(f"{out.stem}_{_tag(overrides)}.npz"))
    with out.open("a") as f:
        f.write(json.dumps(row) + "\n")
    print(json.dumps(row))


if __name__ == "__main__":
    main(sys.argv[1:])
