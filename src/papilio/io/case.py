"""Case files: TOML -> typed, validated configuration, before any computation.

Every problem a user can put in a case file raises :class:`papilio.errors.ConfigError` with one
message naming the key path, the value and what is allowed. Every key, with its type, default,
unit and allowed values, is in docs/cases.md (generated from :mod:`papilio.io.case_schema`,
which tests check against this validator). Layout (``cases/*.toml``)::

    name = "yokoyama2013_tethered"          # optional (default: the file's stem)
    description = "..."                     # optional
    mode = "tethered"                       # tethered | prescribed | free_flight |
                                            # attitude_prescribed
    [animal]
    preset = "parantica_sita_a"             # optional if morphology + kinematics are complete
    [animal.morphology]                     # optional: overrides merged into the preset's
    ...                                     #   [morphology] table, or a complete new animal
                                            #   (papilio.morphology.Butterfly.from_mapping)
    [animal.kinematics]                     # optional: same for [kinematics]
    ...                                     #   (papilio.kinematics.kinematics_from_mapping);
                                            #   each angle table may state `order = n`, which
                                            #   must equal its number of harmonics
    [flow]
    speed_m_s = 1.0                         # u0, wind-tunnel speed (air moves along +x lab)
    density_kg_m3 = 1.184                   # default Yokoyama et al. 2013's air at 25 C
    kinematic_viscosity_m2_s = 1.54e-5      # default Yokoyama et al. 2013's air at 25 C
    gravity_m_s2 = 9.80665                  # default standard gravity
    [thorax]
    trajectory = "fixed"                    # fixed | fourier | yokoyama2013_default | body_rotation
    pitch_deg = 20.0                        # fixed: theta_t; yokoyama2013_default: its mean
    velocity_m_s = [0.0, 0.0]               # fourier / fixed: constant drift (lab x, y)
    initial_velocity_m_s = [0.0, 0.0]       # attitude_prescribed: thorax COM velocity at t0
    [thorax.x_t]   mean_m, amplitudes_m, phases_deg|phases_rad, order (fourier; all optional)
    [thorax.y_t]   same
    [thorax.theta_t]  mean_deg|mean_rad, amplitudes_deg|_rad, phases_deg|_rad, order
    [aerodynamics]
    model = "vlm"                           # vlm | quasi_steady | navier_stokes | none
    wake = "rigid"                          # free | rigid | none   (vlm)
    n_chord = 4                             # panels per wing, chordwise (>= 1)
    n_span = 8                              # spanwise (>= 2)
    max_wake_age_periods = 2.0              # optional: wake kept this many flaps
    tip_chord_fraction = 0.02               # see papilio.simulate.aero_setup
    added_mass = false                      # quasi_steady only
    rotational = false                      # quasi_steady only
    added_mass_stabilization = true         # vlm: see papilio.simulate.added_mass
    box_chords = [18.0, 9.0, 9.0]           # navier_stokes: box (see papilio.aero.ibm.config)
    cells_per_chord = 8                     # navier_stokes; also box_upstream_chords, cfl,
                                            # ns_dt_s, mdf_iterations, precision, scheme,
                                            # x_filter
    wake_solver = "auto"                    # auto | direct | tree: older wake rows (vlm)
    wake_tree_tolerance = 1e-4              # tree code's relative accuracy (vlm)
    symmetry = "auto"                       # auto | mirror | none: compute one wing and
                                            #   mirror it (vlm; see papilio.aero.vlm.mirror)
    wake_precision = "double"               # double | mixed: wake convection arithmetic (vlm)
    [time]
    flaps = 3                               # simulated flaps (free flight: after release)
    steps_per_flap = 100                    # or dt_s; dt must be <= T / 10
    integrator = "ab2"                      # ab2 | heun
    [free_flight]                           # free_flight / attitude_prescribed
    prescribed_flaps = 2                    # free_flight: prescribed flaps before release
    release_phase = 0.0                     # free_flight: release at this fraction of a flap
    longitudinal = false                    # free_flight: free x_t, y_t, pitch only
    initial_state = "orbit.npz"             # free_flight: start from a saved state instead
                                            #   (papilio trim's orbit; relative to this file)
    max_displacement_m = 0.5                # divergence limit for the thorax COM
    max_attitude_deg = 360.0                # divergence limit for |phi_t|
    [wings]
    feathering = "prescribed"               # prescribed | passive (Senda et al. 2012 Sec. 5.4:
    torsion_stiffness_Nm_rad = 8.0e-4       #   theta free on a root spring-damper towards the
    torsion_damping_ratio = 0.7             #   kinematics' theta; passive only)
    [perturbation]                          # free_flight / attitude_prescribed: added to the
    y_m = 0.0                               #   initial free state (at the release), lab axes:
    theta_t_rad = 0.0                       #   y up, theta_t nose-up; rates xdot_m_s,
    xdot_m_s = 0.0                          #   ydot_m_s (x downstream), thetadot_t_rad_s
    ydot_m_s = 0.0                          #   (theta keys: free_flight only)
    thetadot_t_rad_s = 0.0
    [control]                               # free_flight: sampled-data feedback (optional)
    law = "lqr"                             # none | lqr (Senda et al. 2012 §6)
    gains = "x_gains.json"                  # lqr: gains file, relative to the case file
    inputs = "all"                          # design (papilio control): all | abdomen | wings
    input_scale_rad = 0.05                  # design: Bryson scale of each input (R)
    max_input_rad = 0.2                     # design: saturation of each |delta u|
    [control.state_scales]                  # design: Bryson scales of the states (Q)
    theta_t = 0.01                          #   (defaults: the orbit tolerances)
    [output]
    record_every = 1                        # keep every n-th step in results.nc
    checkpoint_every_flaps = 1              # DIR/checkpoint.npz every n flaps (0: none)
    vtk_every_steps = 5                     # vlm: VTK frames every n steps (0: none)

Modes (Yokoyama et al. 2013 Table II, Fei & Yang 2016): ``tethered`` needs ``thorax.trajectory =
"fixed"``; ``prescribed`` prescribes the thorax trajectory; ``free_flight`` runs
``prescribed_flaps`` prescribed flaps and then frees the thorax (``tau_cont1 = 0``) at the start of
a downstroke; ``attitude_prescribed`` prescribes the attitude (``theta_t`` from the trajectory, or
from the kinematics' body-rotation law with ``trajectory = "body_rotation"``) and frees the
translation.
"""

from __future__ import annotations

import copy
import hashlib
import math
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from papilio.aero.ibm.config import NS_KEYS, parse_navier_stokes
from papilio.aero.vlm.leading_edge import LEADING_EDGE_MODELS
from papilio.aero.vlm.mirror import SYMMETRY_MODES
from papilio.aero.vlm.wake import WAKE_PRECISIONS, WAKE_SOLVERS
from papilio.errors import ConfigError
from papilio.kinematics import FourierSeries, kinematics_from_mapping
from papilio.morphology import Butterfly, available_presets, preset_data
from papilio.morphology import _validate as v
from papilio.simulate.aero_setup import AERO_MODELS, WAKE_MODELS
from papilio.simulate.config import (  # noqa: F401 - the case types, re-exported
    CONTROL_INPUTS,
    CONTROL_LAWS,
    FEATHERING_MODES,
    AeroConfig,
    Case,
    ControlConfig,
    FlowConfig,
    FreeFlightConfig,
    PerturbationConfig,
    TimeConfig,
    WingsConfig,
)
from papilio.simulate.intersection import INTERSECTION_POLICIES
from papilio.simulate.loop import INTEGRATORS
from papilio.simulate.motion import ThoraxTrajectory, yokoyama2013_default_trajectory

#: ``mode`` values.
MODES: tuple[str, ...] = ("tethered", "prescribed", "free_flight", "attitude_prescribed")
#: ``thorax.trajectory`` values.
TRAJECTORIES: tuple[str, ...] = ("fixed", "fourier", "yokoyama2013_default", "body_rotation")

_TOP_KEYS = ["name", "description", "mode", "animal", "flow", "thorax", "aerodynamics", "time",
             "free_flight", "perturbation", "wings", "control", "output"]


# ---------------------------------------------------------------------------- loading
def load_case(path: str | Path) -> Case:
    """Read and validate a case file.

    Parameters
    ----------
    path
        A TOML file.

    Returns
    -------
    Case
        The validated case.

    Raises
    ------
    papilio.errors.ConfigError
        Unreadable file, bad TOML or any invalid value (the message names the key path).
    """
    p = Path(path)
    data = v.read_toml(p, "case file")
    return case_from_mapping(data, default_name=p.stem, source=str(p))


def case_from_mapping(
    data: Mapping[str, Any], default_name: str = "case", source: str = ""
) -> Case:
    """Validate a case given as a mapping (the parsed TOML).

    Parameters
    ----------
    data
        The case.
    default_name
        Name used when the case has none.
    source
        Where it came from (for the results' attributes).

    Returns
    -------
    Case
        The validated case.
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"case = {data!r}: must be a table (mapping)")
    _check_key_names(data, "")
    v.check_keys(data, "", ["mode"], [k for k in _TOP_KEYS if k != "mode"])
    name = v.get_str(data, "", "name") if "name" in data else default_name
    description = v.get_str(data, "", "description") if "description" in data else ""
    mode = v.get_str(data, "", "mode")
    if mode not in MODES:
        raise ConfigError(f"mode = {mode!r}: must be one of {', '.join(MODES)}")
    preset, butterfly, kinematics = _animal(_table(data, "", "animal", required=True))
    flow = _flow(_table(data, "", "flow"))
    aero = _aero(_table(data, "", "aerodynamics"))
    time = _time(_table(data, "", "time"), kinematics.period)
    free = _free_flight(_table(data, "", "free_flight"), mode)
    if free.initial_state is not None:
        path = Path(free.initial_state)
        if not path.is_absolute():
            path = (Path(source).parent if source else Path.cwd()) / path
        if not path.is_file():
            raise ConfigError(f"free_flight.initial_state = {free.initial_state!r}: no such "
                              f"file ({str(path)!r}; paths are relative to the case file)")
        free = replace(free, initial_state=str(path.resolve()))
    thorax, law, v0 = _thorax(_table(data, "", "thorax"), mode, kinematics)
    perturbation = _perturbation(_table(data, "", "perturbation"), mode)
    wings = _wings(_table(data, "", "wings"))
    control = _control(_table(data, "", "control"), mode, source)
    out_t = _table(data, "", "output")
    v.check_keys(out_t, "output", [], ["record_every", "checkpoint_every_flaps",
                                       "vtk_every_steps"])
    record_every = _int(out_t, "output", "record_every", 1, lower=1)
    checkpoint_every = _int(out_t, "output", "checkpoint_every_flaps", 1, lower=0,
                            upper=100000)
    vtk_every = _int(out_t, "output", "vtk_every_steps", 5, lower=0, upper=10**9)
    return Case(name=name, description=description, mode=mode, preset=preset,
                butterfly=butterfly, kinematics=kinematics, flow=flow, thorax=thorax,
                thorax_law=law, initial_velocity=v0, aerodynamics=aero, time=time,
                free_flight=free, perturbation=perturbation, wings=wings, control=control,
                record_every=record_every,
                source=source,
                checkpoint_every_flaps=checkpoint_every, vtk_every_steps=vtk_every)


# ---------------------------------------------------------------------------- helpers
def _check_key_names(data: Any, path: str) -> None:
    """Refuse keys that are not printable strings anywhere in the case (one-line messages)."""
    if isinstance(data, Mapping):
        for key, value in data.items():
            if not isinstance(key, str) or not key.isprintable():
                raise ConfigError(f"{v.join(path, repr(key))}: not a "
                                  "valid key (keys are printable strings)")
            _check_key_names(value, v.join(path, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            _check_key_names(value, f"{path}[{i}]")


def _table(data: Mapping[str, Any], path: str, key: str, required: bool = False
           ) -> Mapping[str, Any]:
    if key not in data:
        if required:
            raise ConfigError(f"{v.join(path, key)}: missing; this table is required")
        return {}
    return v.get_table(data, path, key)


def _int(table: Mapping[str, Any], path: str, key: str, default: int, lower: int | None = None,
         upper: int | None = None) -> int:
    return v.get_int(table, path, key, lower=lower, upper=upper) if key in table else default


def _float(table: Mapping[str, Any], path: str, key: str, default: float, **kw: Any) -> float:
    return v.get_float(table, path, key, **kw) if key in table else default


def _choice(table: Mapping[str, Any], path: str, key: str, default: str,
            allowed: tuple[str, ...]) -> str:
    return v.get_choice(table, path, key, allowed=allowed) if key in table else default


def _unit_variants(key: str) -> list[str]:
    for suffix in ("_rad", "_deg"):
        if key.endswith(suffix):
            stem = key[: -len(suffix)]
            return [stem + "_rad", stem + "_deg"]
    return [key]


def merge_tables(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """Deep merge of ``override`` into a copy of ``base`` (preset + case overrides).

    A key given in degrees replaces the same quantity given in radians and vice versa
    (``mean_deg`` replaces ``mean_rad``).

    Parameters
    ----------
    base : mapping
        The preset's tables.
    override : mapping
        The case's tables.

    Returns
    -------
    dict
        The merged tables.
    """
    out = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge_tables(out[key], value)
            continue
        for variant in _unit_variants(key):
            out.pop(variant, None)
        out[key] = copy.deepcopy(value)
    return out


def _strip_orders(kin: Mapping[str, Any], path: str) -> dict[str, Any]:
    """Check and remove the optional ``order`` keys of the angle tables."""
    out = dict(kin)
    for name, table in kin.items():
        if isinstance(table, Mapping) and "order" in table:
            p = v.join(path, name)
            order = _int(table, p, "order", 0, lower=0)
            t = dict(table)
            del t["order"]
            for key in ("amplitudes_rad", "amplitudes_deg"):
                if key in t and isinstance(t[key], list) and len(t[key]) != order:
                    raise ConfigError(
                        f"{p}.order = {order}: does not match {p}.{key} = {t[key]!r} "
                        f"({len(t[key])} harmonics); give {order} amplitudes and phases"
                    )
            out[name] = t
    return out


def _animal(table: Mapping[str, Any]) -> tuple[str, Butterfly, Any]:
    path = "animal"
    v.check_keys(table, path, [], ["preset", "morphology", "kinematics"])
    preset = ""
    morph: Mapping[str, Any] = {}
    kin: Mapping[str, Any] = {}
    if "preset" in table:
        preset = v.get_str(table, path, "preset")
        names = available_presets()
        if preset not in names:
            raise ConfigError(f"animal.preset = {preset!r}: unknown preset; available: "
                              f"{', '.join(names)}")
        raw = preset_data(preset)
        morph, kin = raw.get("morphology", {}), raw.get("kinematics", {})
    if "morphology" in table:
        morph = merge_tables(morph, v.get_table(table, path, "morphology"))
    if "kinematics" in table:
        override = v.get_table(table, path, "kinematics")
        if "law" in override and override.get("law") != kin.get("law", "fourier"):
            kin = {}  # another law: the preset's table does not apply
        kin = merge_tables(kin, override)
    if not morph:
        raise ConfigError("animal: give animal.preset or a complete [animal.morphology] table")
    if not kin:
        raise ConfigError("animal: give animal.preset or a complete [animal.kinematics] table")
    butterfly = Butterfly.from_mapping(morph, name=preset or "custom", path="animal.morphology")
    kin = _strip_orders(kin, "animal.kinematics")
    kinematics = kinematics_from_mapping(kin, path="animal.kinematics")
    if butterfly.fused_abdomen:
        ta = kinematics.joint_kinematics().theta_a
        if ta.mean != 0.0 or any(a != 0.0 for a in ta.amplitudes):
            raise ConfigError("animal.kinematics.theta_a: must be 0 for an animal with "
                              "animal.morphology.fused_abdomen = true")
    return preset, butterfly, kinematics


def _flow(table: Mapping[str, Any]) -> FlowConfig:
    p = "flow"
    v.check_keys(table, p, [], ["speed_m_s", "density_kg_m3", "kinematic_viscosity_m2_s",
                                "gravity_m_s2"])
    d = FlowConfig()
    return FlowConfig(
        speed=_float(table, p, "speed_m_s", d.speed, nonnegative=True, upper=100.0, unit="m/s"),
        density=_float(table, p, "density_kg_m3", d.density, positive=True, unit="kg/m^3"),
        kinematic_viscosity=_float(table, p, "kinematic_viscosity_m2_s", d.kinematic_viscosity,
                                   positive=True, unit="m^2/s"),
        gravity=_float(table, p, "gravity_m_s2", d.gravity, nonnegative=True, unit="m/s^2"),
    )


def _aero(table: Mapping[str, Any]) -> AeroConfig:
    p = "aerodynamics"
    v.check_keys(table, p, [], ["model", "wake", "n_chord", "n_span", "max_wake_age_periods",
                                "tip_chord_fraction", "added_mass", "rotational",
                                "added_mass_stabilization", "wake_eddy_viscosity_factor",
                                "wake_solver", "wake_tree_tolerance", *NS_KEYS,
                                "leading_edge", "lesp_critical", "intersections",
                                "wake_core_radius_m", "symmetry", "wake_precision"])
    d = AeroConfig()
    model = _choice(table, p, "model", d.model, AERO_MODELS)
    wake = _choice(table, p, "wake", d.wake, WAKE_MODELS)
    age = (v.get_float(table, p, "max_wake_age_periods", positive=True, unit="periods")
           if "max_wake_age_periods" in table else None)
    flags = {}
    for k in ("added_mass", "rotational"):
        flags[k] = v.get_bool(table, p, k) if k in table else False
        if flags[k] and model != "quasi_steady":
            raise ConfigError(f"{p}.{k} = true: only for aerodynamics.model = 'quasi_steady' "
                              f"(model is {model!r})")
    ns = None
    if model == "navier_stokes":
        ns = parse_navier_stokes(table, p)
    else:
        for k in NS_KEYS:
            if k in table:
                raise ConfigError(f"{p}.{k}: only for aerodynamics.model = 'navier_stokes' "
                                  f"(model is {model!r})")
    return AeroConfig(
        model=model, wake=wake,
        n_chord=_int(table, p, "n_chord", d.n_chord, lower=1, upper=64),
        n_span=_int(table, p, "n_span", d.n_span, lower=2, upper=128),
        max_wake_age_periods=age,
        tip_chord_fraction=_float(table, p, "tip_chord_fraction", d.tip_chord_fraction,
                                  nonnegative=True, upper=0.2),
        added_mass_stabilization=(v.get_bool(table, p, "added_mass_stabilization")
                                  if "added_mass_stabilization" in table else True),
        wake_eddy_viscosity_factor=_float(table, p, "wake_eddy_viscosity_factor",
                                          d.wake_eddy_viscosity_factor, nonnegative=True,
                                          upper=1e4),
        navier_stokes=ns,
        wake_solver=_choice(table, p, "wake_solver", d.wake_solver, WAKE_SOLVERS),
        wake_tree_tolerance=_float(table, p, "wake_tree_tolerance", d.wake_tree_tolerance,
                                   positive=True, upper=0.1),
        leading_edge=_choice(table, p, "leading_edge", d.leading_edge, LEADING_EDGE_MODELS),
        lesp_critical=_float(table, p, "lesp_critical", d.lesp_critical, positive=True,
                             upper=10.0),
        intersections=_choice(table, p, "intersections", d.intersections,
                              INTERSECTION_POLICIES),
        wake_core_radius=(v.get_float(table, p, "wake_core_radius_m", positive=True, unit="m")
                          if "wake_core_radius_m" in table else None),
        symmetry=_choice(table, p, "symmetry", d.symmetry, SYMMETRY_MODES),
        wake_precision=_choice(table, p, "wake_precision", d.wake_precision, WAKE_PRECISIONS),
        **flags,
    )


def _time(table: Mapping[str, Any], period: float) -> TimeConfig:
    p = "time"
    v.check_keys(table, p, [], ["flaps", "steps_per_flap", "dt_s", "integrator"])
    d = TimeConfig()
    flaps = _int(table, p, "flaps", d.flaps, lower=1, upper=10000)
    if "steps_per_flap" in table and "dt_s" in table:
        raise ConfigError(f"{p}.dt_s = {table['dt_s']!r}: give either time.dt_s or "
                          "time.steps_per_flap, not both")
    if "dt_s" in table:
        dt = v.get_float(table, p, "dt_s", positive=True, unit="s")
        if dt > period / 10.0 * (1 + 1e-12):
            raise ConfigError(f"{p}.dt_s = {dt!r}: must be <= a tenth of the flapping period "
                              f"T / 10 = {period / 10.0:.6g} s")
        n = period / dt
        steps = round(n)
        if abs(n - steps) > 1e-6 * n:
            raise ConfigError(f"{p}.dt_s = {dt!r}: must divide the period T = {period:.6g} s "
                              f"into whole steps (T / dt = {n:.6g}); or use time.steps_per_flap")
    else:
        steps = _int(table, p, "steps_per_flap", d.steps_per_flap, lower=1)
        if steps < 10:
            raise ConfigError(f"{p}.steps_per_flap = {steps!r}: the time step T / {steps} is "
                              "above a tenth of the flapping period; must be >= 10")
    integrator = _choice(table, p, "integrator", d.integrator, INTEGRATORS)
    return TimeConfig(flaps=flaps, steps_per_flap=int(steps), integrator=integrator)


def _free_flight(table: Mapping[str, Any], mode: str) -> FreeFlightConfig:
    p = "free_flight"
    v.check_keys(table, p, [], ["prescribed_flaps", "max_displacement_m", "max_attitude_deg",
                                "initial_state", "release_phase", "longitudinal"])
    if table and mode not in ("free_flight", "attitude_prescribed"):
        raise ConfigError(f"{p}: only for mode = 'free_flight' or 'attitude_prescribed' "
                          f"(mode is {mode!r})")
    if "initial_state" in table and mode != "free_flight":
        raise ConfigError(f"{p}.initial_state: only for mode = 'free_flight' (mode is {mode!r})")
    d = FreeFlightConfig()
    return FreeFlightConfig(
        prescribed_flaps=_int(table, p, "prescribed_flaps", d.prescribed_flaps, lower=0,
                              upper=1000),
        max_displacement=_float(table, p, "max_displacement_m", d.max_displacement,
                                positive=True, unit="m"),
        max_attitude=math.radians(_float(table, p, "max_attitude_deg",
                                         math.degrees(d.max_attitude), positive=True,
                                         upper=3600.0, unit="deg")),
        initial_state=v.get_str(table, p, "initial_state") if "initial_state" in table else None,
        release_phase=_release_phase(table, p, d.release_phase),
        longitudinal=_longitudinal(table, p, mode, d.longitudinal),
    )


def _longitudinal(table: Mapping[str, Any], p: str, mode: str, default: bool) -> bool:
    if "longitudinal" not in table:
        return default
    if mode != "free_flight":
        raise ConfigError(f"{p}.longitudinal: only for mode = 'free_flight' (mode is {mode!r})")
    return v.get_bool(table, p, "longitudinal")


def _release_phase(table: Mapping[str, Any], p: str, default: float) -> float:
    phase = _float(table, p, "release_phase", default, unit="periods")
    if not 0.0 <= phase < 1.0:
        raise ConfigError(f"{p}.release_phase = {phase!r}: must be in [0, 1) (a fraction of "
                          "the flapping period)")
    if phase and "initial_state" in table:
        raise ConfigError(f"{p}.release_phase: not with {p}.initial_state (the saved state "
                          "fixes the release instant)")
    return phase


def _wings(table: Mapping[str, Any]) -> WingsConfig:
    p = "wings"
    v.check_keys(table, p, [], ["feathering", "torsion_stiffness_Nm_rad",
                                "torsion_damping_ratio"])
    d = WingsConfig()
    feathering = _choice(table, p, "feathering", d.feathering, FEATHERING_MODES)
    if feathering != "passive" and len(table) > ("feathering" in table):
        extra = sorted(k for k in table if k != "feathering")
        raise ConfigError(f"{p}.{extra[0]}: only with wings.feathering = 'passive' "
                          f"(feathering is {feathering!r})")
    return WingsConfig(
        feathering=feathering,
        torsion_stiffness=_float(table, p, "torsion_stiffness_Nm_rad", d.torsion_stiffness,
                                 positive=True, upper=1.0, unit="N m/rad"),
        torsion_damping_ratio=_float(table, p, "torsion_damping_ratio",
                                     d.torsion_damping_ratio, nonnegative=True, upper=10.0),
    )


#: ``[perturbation]`` keys and the :class:`PerturbationConfig` field each sets.
PERTURBATION_KEYS: dict[str, str] = {
    "y_m": "y", "theta_t_rad": "theta_t", "xdot_m_s": "xdot", "ydot_m_s": "ydot",
    "thetadot_t_rad_s": "thetadot_t",
}


def _perturbation(table: Mapping[str, Any], mode: str) -> PerturbationConfig:
    p = "perturbation"
    v.check_keys(table, p, [], list(PERTURBATION_KEYS))
    if table and mode not in ("free_flight", "attitude_prescribed"):
        raise ConfigError(f"{p}: only for mode = 'free_flight' or 'attitude_prescribed' "
                          f"(mode is {mode!r}; nothing else has a free initial state)")
    units = {"y_m": "m", "theta_t_rad": "rad", "xdot_m_s": "m/s", "ydot_m_s": "m/s",
             "thetadot_t_rad_s": "rad/s"}
    values = {f: _float(table, p, k, 0.0, lower=-100.0, upper=100.0, unit=units[k])
              for k, f in PERTURBATION_KEYS.items()}
    for key in ("theta_t_rad", "thetadot_t_rad_s"):
        if mode == "attitude_prescribed" and values[PERTURBATION_KEYS[key]] != 0.0:
            raise ConfigError(f"{p}.{key} = {table[key]!r}: the attitude is prescribed in mode "
                              "'attitude_prescribed'; only y_m, xdot_m_s, ydot_m_s apply")
    return PerturbationConfig(**values)


def _control(table: Mapping[str, Any], mode: str, source: str) -> ControlConfig:
    p = "control"
    v.check_keys(table, p, [], ["law", "gains", "inputs", "state_scales", "input_scale_rad",
                                "max_input_rad"])
    d = ControlConfig()
    law = _choice(table, p, "law", d.law, CONTROL_LAWS)
    if table and mode != "free_flight":
        raise ConfigError(f"{p}: only for mode = 'free_flight' (mode is {mode!r})")
    gains, digest = "", ""
    if law == "lqr":
        if "gains" not in table:
            raise ConfigError(f"{p}.gains: missing; law = 'lqr' needs its gains file "
                              "(written by papilio control)")
        raw = Path(v.get_str(table, p, "gains"))
        path = raw if raw.is_absolute() or not source else Path(source).parent / raw
        if not path.is_file():
            raise ConfigError(f"{p}.gains = {str(raw)!r}: no such file ({str(path)!r})")
        gains = str(path)
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
    elif "gains" in table:
        raise ConfigError(f"{p}.gains: only with law = 'lqr' (law is {law!r})")
    scales: list[tuple[str, float]] = []
    if "state_scales" in table:
        sub = v.get_table(table, p, "state_scales")
        for key in sub:
            scales.append((key, v.get_float(sub, f"{p}.state_scales", key, positive=True)))
    return ControlConfig(
        law=law, gains=gains, gains_sha256=digest,
        inputs=_choice(table, p, "inputs", d.inputs, CONTROL_INPUTS),
        state_scales=tuple(scales),
        input_scale=_float(table, p, "input_scale_rad", d.input_scale, positive=True,
                           upper=1.0, unit="rad"),
        max_input=_float(table, p, "max_input_rad", d.max_input, positive=True, upper=1.0,
                         unit="rad"),
    )


def _series(table: Mapping[str, Any], path: str, unit: str) -> FourierSeries:
    """A Fourier series of the thorax: ``mean_*``, ``amplitudes_*``, ``phases_*``, ``order``."""
    if unit == "m":
        value_keys = {"mean": ["mean_m"], "amplitudes": ["amplitudes_m"]}
    else:
        value_keys = {"mean": ["mean_rad", "mean_deg"],
                      "amplitudes": ["amplitudes_rad", "amplitudes_deg"]}
    phase_keys = ["phases_rad", "phases_deg"]
    allowed = [k for ks in value_keys.values() for k in ks] + phase_keys + ["order"]
    v.check_keys(table, path, [], allowed)

    def one(keys: list[str]) -> str | None:
        given = [k for k in keys if k in table]
        if len(given) > 1:
            raise ConfigError(f"{v.join(path, given[1])} = {table[given[1]]!r}: give only one "
                              f"of {', '.join(keys)}")
        return given[0] if given else None

    def scale(key: str) -> float:
        return math.pi / 180.0 if key.endswith("_deg") else 1.0

    k = one(value_keys["mean"])
    mean = scale(k) * v.get_float(table, path, k) if k else 0.0
    k = one(value_keys["amplitudes"])
    amps = [scale(k) * x for x in v.get_float_list(table, path, k)] if k else []
    kp = one(phase_keys)
    phases = [scale(kp) * x for x in v.get_float_list(table, path, kp)] if kp else []
    if kp is None:
        phases = [0.0] * len(amps)
    if len(phases) != len(amps):
        raise ConfigError(f"{v.join(path, kp or 'phases_deg')} = {table.get(kp)!r}: "
                          f"{len(phases)} phases for {len(amps)} amplitudes; need one per "
                          "harmonic")
    if "order" in table:
        order = _int(table, path, "order", 0, lower=0)
        if order != len(amps):
            raise ConfigError(f"{path}.order = {order}: does not match the {len(amps)} "
                              f"harmonics given in {path}.{k or 'amplitudes'}")
    return FourierSeries(mean, tuple(amps), tuple(phases))


def _pair(table: Mapping[str, Any], path: str, key: str, unit: str) -> tuple[float, float]:
    x = v.get_float_list(table, path, key, length=2, unit=unit)
    return (x[0], x[1])


def _thorax(table: Mapping[str, Any], mode: str, kinematics: Any
            ) -> tuple[ThoraxTrajectory, str, tuple[float, float] | None]:
    p = "thorax"
    v.check_keys(table, p, [], ["trajectory", "pitch_deg", "velocity_m_s",
                                "initial_velocity_m_s", "x_t", "y_t", "theta_t"])
    default_law = "fixed" if mode == "tethered" else "yokoyama2013_default"
    law = _choice(table, p, "trajectory", default_law, TRAJECTORIES)
    f = 1.0 / kinematics.period
    if mode == "tethered" and law != "fixed":
        raise ConfigError(f"thorax.trajectory = {law!r}: a tethered run needs 'fixed' "
                          "(the thorax is held still)")
    for key in ("x_t", "y_t", "theta_t"):
        if key in table and law != "fourier":
            raise ConfigError(f"thorax.{key}: only with thorax.trajectory = 'fourier' "
                              f"(trajectory is {law!r})")
    if "initial_velocity_m_s" in table and mode != "attitude_prescribed":
        raise ConfigError("thorax.initial_velocity_m_s: only for mode = 'attitude_prescribed' "
                          f"(mode is {mode!r}; free flight starts from the prescribed state)")
    pitch = math.radians(_float(table, p, "pitch_deg", 20.0, lower=-180.0, upper=180.0,
                                unit="deg"))
    velocity = _pair(table, p, "velocity_m_s", "m/s") if "velocity_m_s" in table else (0.0, 0.0)
    if law in ("yokoyama2013_default", "body_rotation") and "velocity_m_s" in table:
        raise ConfigError(f"thorax.velocity_m_s: only with thorax.trajectory = 'fixed' or "
                          f"'fourier' (trajectory is {law!r})")
    if law == "fixed":
        traj = ThoraxTrajectory(frequency=f, pitch=FourierSeries(pitch), velocity=velocity)
        if mode == "tethered" and velocity != (0.0, 0.0):
            raise ConfigError(f"thorax.velocity_m_s = {list(velocity)!r}: must be [0, 0] for "
                              "a tethered run")
    elif law == "yokoyama2013_default":
        traj = yokoyama2013_default_trajectory(f, mean_pitch=pitch)
    elif law == "fourier":
        series = {}
        for key, unit in (("x_t", "m"), ("y_t", "m"), ("theta_t", "rad")):
            sub = v.get_table(table, p, key) if key in table else {}
            series[key] = _series(sub, v.join(p, key), unit)
        if "theta_t" not in table and "pitch_deg" in table:
            series["theta_t"] = FourierSeries(pitch)
        traj = ThoraxTrajectory(frequency=f, x=series["x_t"], y=series["y_t"],
                                pitch=series["theta_t"], velocity=velocity)
    else:  # body_rotation
        if not hasattr(kinematics, "body_pitch"):
            raise ConfigError("thorax.trajectory = 'body_rotation': needs a kinematics law with "
                              "a body rotation (animal.kinematics.law = 'fei_yang')")
        law_fn = kinematics.body_pitch

        def pitch_law(t: float) -> tuple[float, float, float]:
            a, b, c = law_fn(t)
            return float(a), float(b), float(c)

        traj = ThoraxTrajectory(frequency=f, pitch=pitch_law)
    v0 = (_pair(table, p, "initial_velocity_m_s", "m/s")
          if "initial_velocity_m_s" in table else None)
    return traj, law, v0
