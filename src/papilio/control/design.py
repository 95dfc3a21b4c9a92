"""Design the sampled-data LQR of a periodic orbit (``papilio control DIR --out OUT``).

From an orbit folder of ``papilio trim`` (or a trimmed case file, :class:`papilio.analysis.
orbit.PeriodicOrbit`), with the once-per-period map of :mod:`papilio.analysis.periodic`:

1. ``A = df/dx``: the monodromy matrix of the stability analysis, read from the folder's
   ``stability.json`` (``papilio stability``, key ``"monodromy"``) when it is there and has
   the orbit's states, else by central differences of one-period flights (steps of 0.1
   state scale, as :func:`papilio.analysis.floquet.monodromy`);
2. ``B = df/dp`` for the chosen inputs (:data:`papilio.control.lqr.INPUT_SETS`) by central
   differences of one-period flights, steps of ``DEFAULT_PARAMETER_STEP`` (2e-3 rad); all
   flights of 1 and 2 at once, in parallel like the trim
   (:class:`papilio.analysis.flights.FlightPool`);
3. ``Q``, ``R`` by Bryson's rule from the case's ``[control]`` keys (defaults in
   :mod:`papilio.control.lqr`) and ``K`` by python-control's ``dlqr``.

With ``samples_per_period = 2`` (``--samples-per-period 2``) the flights keep their states at
``T/2`` too (so ``A`` is always computed: ``A0`` needs the same flights), one more flight gives
the orbit's state at ``T/2``, and the gains are the period-2 LQR of
:func:`papilio.control.lqr.design_periodic_lqr` (``A1 = A A0^-1``, ``B1 = B - A1 B0``).

:func:`write_controlled` writes ``OUT/controlled_gains.json`` and ``OUT/controlled.toml``
(``NAME`` instead of ``controlled`` when given): the trimmed case (same start state, copied
beside it) with ``[control] law = "lqr"``.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from papilio.control.lqr import (
    DEFAULT_PARAMETER_STEP,
    INPUT_SETS,
    LqrDesign,
    LqrGains,
    MidPeriodGains,
    PeriodicLqrDesign,
    bryson_weights,
    design_lqr,
    design_periodic_lqr,
    jacobians,
)
from papilio.errors import ConfigError, DivergenceError

FloatArray = NDArray[np.float64]

#: The stability analysis' output read for ``A`` (``papilio stability``).
STABILITY_FILE = "stability.json"
#: Central-difference step of the states, in state scales.
STATE_STEP = 0.1
#: The travel limit [m] of a controlled case at least (``free_flight.max_displacement_m``).
CONTROLLED_MAX_DISPLACEMENT = 5.0


@dataclass
class ControlDesign:
    """A designed controller with what it was designed from.

    Attributes
    ----------
    gains
        The gains (the gains file's contents).
    design
        The LQR solution (Riccati matrix, closed-loop multipliers).
    open_loop_multipliers
        (n,) eigenvalues of ``A``.
    a_source
        ``"stability.json"`` or ``"computed"``.
    flights
        One-period flights flown for the design.
    orbit
        The :class:`papilio.analysis.orbit.PeriodicOrbit`.
    """

    gains: LqrGains
    design: LqrDesign | PeriodicLqrDesign
    open_loop_multipliers: FloatArray
    a_source: str
    flights: int
    orbit: Any

    def summary(self) -> dict[str, Any]:
        """``{"gain", "closed_loop_multipliers", "max_abs", ...}`` (JSON-ready).

        Returns
        -------
        dict
            The design figures (JSON-ready).
        """
        return {
            "gain": self.gains.gain.tolist(),
            "closed_loop_multipliers": [[float(z.real), float(z.imag)]
                                        for z in self.design.multipliers],
            "max_abs": self.design.max_abs,
            "open_loop_multipliers": [[float(z.real), float(z.imag)]
                                      for z in self.open_loop_multipliers],
            "open_loop_max_abs": float(np.max(np.abs(self.open_loop_multipliers))),
            "state_names": list(self.gains.state_names),
            "input_names": list(self.gains.input_names),
            "Q_diag": np.diag(self.gains.q).tolist(),
            "R_diag": np.diag(self.gains.r).tolist(),
            "A_source": self.a_source,
            "flights": self.flights,
            "samples_per_period": self.gains.samples_per_period,
            **self.gains.design_steps,
            **({"mid_period_gain": self.gains.mid_period.gain.tolist()}
               if self.gains.mid_period is not None else {}),
        }


def input_names_for(kinematics: Any, inputs: str) -> tuple[str, ...]:
    """The Fourier parameters of input set ``inputs`` that the kinematics have.

    Parameters
    ----------
    kinematics
        Fourier joint kinematics.
    inputs
        ``"all"``, ``"abdomen"`` or ``"wings"``.

    Returns
    -------
    tuple of str
        The input parameter names.
    """
    if inputs not in INPUT_SETS:
        raise ConfigError(f"--inputs {inputs!r}: must be one of {', '.join(INPUT_SETS)}")
    have = kinematics.parameter_names()
    names = tuple(n for n in INPUT_SETS[inputs] if n in have)
    if not names:
        raise ConfigError(f"--inputs {inputs!r}: the kinematics have none of "
                          f"{', '.join(INPUT_SETS[inputs])}")
    return names


def _stability_a(folder: Path, names: Sequence[str]) -> FloatArray | None:
    path = folder / STABILITY_FILE
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None
    a = data.get("monodromy")
    if a is None or list(data.get("state_names", names)) != list(names):
        return None
    a = np.asarray(a, dtype=float)
    return a if a.shape == (len(names), len(names)) else None


def _mid_state(flight: Any, period: float) -> FloatArray:
    """A trajectory flight's body state at half a period from its start."""
    t = np.asarray(flight.times, dtype=float)
    i = int(np.argmin(np.abs(t - t[0] - 0.5 * period)))
    if abs(t[i] - t[0] - 0.5 * period) > 1e-6 * period:
        raise ConfigError("samples_per_period = 2: no step at half a period (time."
                          "steps_per_flap must be even)")
    return np.asarray(flight.states[i], dtype=float)


def design_from_orbit(where: str | Path, inputs: str = "all", workers: int | None = None,
                      scheduler: str | None = None, stability: str | Path | None = None,
                      samples_per_period: int = 1, state_step: float | None = None,
                      parameter_step: float | None = None) -> ControlDesign:
    """Design the LQR of the orbit in ``where`` (module notes).

    Parameters
    ----------
    where
        An orbit folder (``papilio trim --out``) or a trimmed case file.
    inputs
        ``"all"``, ``"abdomen"`` or ``"wings"``.
    workers, scheduler
        Parallel flights (:class:`papilio.analysis.flights.FlightPool`).
    stability
        Folder (or file) of ``papilio stability`` whose ``monodromy`` is ``A`` (default:
        ``stability.json`` beside the orbit if there, else ``A`` is computed; always
        computed with two samples per period).
    samples_per_period
        1 (at the period starts) or 2 (also at mid-period; module notes).
    state_step
        Central-difference step of the states for ``A``, in state scales (default
        :data:`STATE_STEP`).
    parameter_step
        Central-difference step of the inputs for ``B`` [rad] (default
        :data:`papilio.control.lqr.DEFAULT_PARAMETER_STEP`). The free wake's map is rough at
        the periodicity tolerances' scale (docs/periodic.md): its slopes want steps of about
        the controller's own inputs (0.02 rad) and states (1 scale), not round-off-sized ones.

    Raises
    ------
    ConfigError
        Not an orbit, unknown inputs, or no stabilizing gain.
    DivergenceError
        If a design flight leaves the case's limits.

    Returns
    -------
    ControlDesign
        The gains and what they were designed from.
    """
    from papilio.analysis.flights import FlightPool
    from papilio.analysis.orbit import PeriodicOrbit

    hx_scale = STATE_STEP if state_step is None else float(state_step)
    hp_rad = DEFAULT_PARAMETER_STEP if parameter_step is None else float(parameter_step)
    if not (np.isfinite(hx_scale) and hx_scale > 0):
        raise ConfigError(f"--state-step {state_step!r}: must be a positive number of state "
                          "scales")
    if not (np.isfinite(hp_rad) and hp_rad > 0):
        raise ConfigError(f"--parameter-step {parameter_step!r}: must be a positive angle "
                          "[rad]")
    if samples_per_period not in (1, 2):
        raise ConfigError(f"--samples-per-period {samples_per_period!r}: must be 1 or 2")
    orbit = PeriodicOrbit.load(where)
    c = orbit.case.control
    # the design flights are the open loop's (a controlled case designs anew)
    orbit = replace(orbit, case=replace(orbit.case, control=replace(
        c, law="none", gains="", gains_sha256="")))
    case = orbit.case
    names = input_names_for(case.kinematics, inputs)
    pmap = orbit.period_map(parameters=names)
    x0, p0 = pmap.x0, pmap.p0
    scales = dict(zip(pmap.state_names, map(float, pmap.scales), strict=True))
    for key, val in c.state_scales:
        if key not in scales:
            raise ConfigError(f"control.state_scales.{key}: not a state of the orbit "
                              f"({', '.join(scales)})")
        scales[key] = val
    s = np.array([scales[n] for n in pmap.state_names])
    folder = Path(where) if Path(where).is_dir() else Path(where).parent
    if stability is not None:
        sp = Path(stability)
        folder = sp if sp.is_dir() else sp.parent
        if not (folder / STABILITY_FILE).is_file():
            raise ConfigError(f"--stability {str(sp)!r}: no {STABILITY_FILE} there "
                              "(papilio stability --out)")
    a = _stability_a(folder, pmap.state_names) if samples_per_period == 1 else None
    if stability is not None and a is None and samples_per_period == 1:
        raise ConfigError(f"--stability {str(stability)!r}: its monodromy is not of this "
                          f"orbit's states ({', '.join(pmap.state_names)})")
    a_source = STABILITY_FILE if a is not None else "computed"
    counter = {"flights": 0}
    twice = samples_per_period == 2
    mids: list[FloatArray] = []  # with two samples: each flight's state at T/2, in order

    with FlightPool(workers=workers, scheduler=scheduler) as pool:
        def fly(points: Sequence[tuple[FloatArray, FloatArray]]) -> list[Any]:
            flights = pool.fly_many(pmap, list(points), trajectory=twice)
            counter["flights"] += len(flights)
            for f in flights:
                if f.diverged:
                    raise DivergenceError(f"control design: a one-period flight left the "
                                          f"case's limits ({f.diverged})")
            return flights

        def many(points: Sequence[tuple[FloatArray, FloatArray]]) -> list[FloatArray]:
            flights = fly(points)
            if twice:
                mids.extend(_mid_state(f, case.period) for f in flights)
            return [f.state for f in flights]

        hp = np.full(p0.size, hp_rad)
        hx = hx_scale * s
        a_fd, b = jacobians(many, x0, p0, None if a is not None else hx, hp)
        x_mid = _mid_state(fly([(x0, p0)])[0], case.period) if twice else None
    a = a if a is not None else a_fd
    assert a is not None
    q, r = bryson_weights(s, np.full(p0.size, c.input_scale))
    mid = None
    if twice:
        # the same central differences, at T/2 (jacobians' point order: inputs, then states)
        m_ = p0.size
        b0 = np.column_stack([(mids[2 * j] - mids[2 * j + 1]) / (2 * hp[j])
                              for j in range(m_)])
        a0 = np.column_stack([(mids[2 * m_ + 2 * i] - mids[2 * m_ + 2 * i + 1]) / (2 * hx[i])
                              for i in range(x0.size)])
        a1 = a @ np.linalg.inv(a0)
        b1 = b - a1 @ b0
        d: LqrDesign | PeriodicLqrDesign = design_periodic_lqr(a0, b0, a1, b1, q, r)
        k0, k1 = d.gains
        assert x_mid is not None
        mid = MidPeriodGains(gain=k1, x_ref=x_mid, a0=a0, b0=b0, a1=a1, b1=b1)
    else:
        d = design_lqr(a, b, q, r)
        k0 = d.gain
    gains = LqrGains(pmap.state_names, names, k0, x0, p0, q, r, a, b,
                     max_input=c.max_input, samples_per_period=samples_per_period,
                     mid_period=mid, design_steps={"state_step": hx_scale,
                                                   "parameter_step_rad": hp_rad})
    return ControlDesign(gains=gains, design=d, open_loop_multipliers=np.linalg.eigvals(a),
                         a_source=a_source, flights=counter["flights"], orbit=orbit)


def write_controlled(design: ControlDesign, out: str | Path, inputs: str,
                     name: str = "controlled") -> dict[str, Path]:
    """Write ``OUT/NAME_gains.json`` and ``OUT/NAME.toml`` (module notes).

    The controlled case is the orbit's trimmed case file with ``[control]`` added (law, gains
    file, the design keys used) and its travel limit widened to
    :data:`CONTROLLED_MAX_DISPLACEMENT` at least, named ``NAME`` (default ``controlled``), and
    its start state copied beside it.

    Parameters
    ----------
    design
        The design.
    out
        Output folder (created).
    inputs
        The input set (recorded in ``[control] inputs``).
    name
        File stem of the case and its gains file.

    Returns
    -------
    dict
        ``{"gains": path, "case": path}``.
    """
    import tomli_w

    from papilio.files import atomic_write_bytes, atomic_write_text

    orbit = design.orbit
    src = Path(orbit.case.source)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    data = tomllib.loads(src.read_text(encoding="utf-8"))
    state_rel = data.get("free_flight", {}).get("initial_state")
    if state_rel:
        state_src = (src.parent / state_rel).resolve()
        state_dst = (out / Path(state_rel).name).resolve()
        if state_src != state_dst:
            atomic_write_bytes(state_dst, state_src.read_bytes())
        data["free_flight"]["initial_state"] = Path(state_rel).name
    # a controlled flight is flown for many periods, drifting downstream with the air (about
    # 14 mm a flap on B's free-wake orbit, from a start already past earlier flights): only a
    # tumble should stop it, not the orbit search's travel limit
    ff = data.setdefault("free_flight", {})
    ff["max_displacement_m"] = max(float(ff.get("max_displacement_m", 0.0)),
                                   CONTROLLED_MAX_DISPLACEMENT)
    gains_file = f"{name}_gains.json"
    gains_path = design.gains.save(out / gains_file)
    stem = data.get("name", src.stem)
    data["name"] = name if name != "controlled" else f"{stem}_controlled"
    data["description"] = (f"{stem} under the sampled-data LQR of Senda et al. 2012 §6 "
                           f"(papilio control, inputs {inputs}): same start state")
    g = design.gains
    steps = g.design_steps
    data["control"] = {
        "law": "lqr", "gains": gains_file, "inputs": inputs,
        "input_scale_rad": float(orbit.case.control.input_scale),
        "max_input_rad": float(g.max_input),
        "state_scales": {n: float(1.0 / np.sqrt(g.q[i, i]))
                         for i, n in enumerate(g.state_names)},
    }
    case_path = out / f"{name}.toml"
    header = (f"# Senda et al. 2012 §6: the periodic orbit of {src.name} under the sampled-data "
              f"LQR (inputs {inputs}),\n# max |closed-loop multiplier| "
              f"{design.design.max_abs:.3g} (open loop "
              f"{float(np.max(np.abs(design.open_loop_multipliers))):.3g}).\n"
              f"# Regenerate: papilio control {src} --out {out} --inputs {inputs} "
              f"--name {name}"
              + (f" --samples-per-period {g.samples_per_period}"
                 if g.samples_per_period != 1 else "")
              + (f" --state-step {steps['state_step']:g}"
                 if steps.get("state_step", STATE_STEP) != STATE_STEP else "")
              + (f" --parameter-step {steps['parameter_step_rad']:g}"
                 if steps.get("parameter_step_rad", DEFAULT_PARAMETER_STEP)
                 != DEFAULT_PARAMETER_STEP else "") + "\n")
    atomic_write_text(case_path, header + tomli_w.dumps(data))
    return {"gains": gains_path, "case": case_path}
