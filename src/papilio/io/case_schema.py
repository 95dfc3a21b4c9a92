"""The case-file schema: every section and key of a case file, as data.

:func:`papilio.io.case.case_from_mapping` validates; this module describes what it accepts
(type, default, unit, allowed values, bounds, when a key applies), for the reference page
``docs/cases.md`` (generated from it by :mod:`papilio.docs_gen`). It cannot drift from the
validator unnoticed: ``tests/io/test_io_case_schema.py`` asks the validator for each
section's keys (the unknown-key message lists them), builds a minimal case to compare each
default, and checks each bound and each list of allowed values against the validator.

Single sources: the allowed values are the validator's own tuples (``MODES``,
``AERO_MODELS``, ...), the defaults are read from the case types' dataclass defaults
(:mod:`papilio.simulate.config`), and a key's description, when the schema gives none, is
the ``Attributes`` entry of the field it sets in those types' docstrings.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import re
from dataclasses import dataclass, field
from typing import Any

from papilio.aero.ibm.config import NavierStokesConfig
from papilio.aero.vlm.leading_edge import LEADING_EDGE_MODELS
from papilio.aero.vlm.mirror import SYMMETRY_MODES
from papilio.aero.vlm.wake import WAKE_PRECISIONS, WAKE_SOLVERS
from papilio.kinematics.catalog import LAWS
from papilio.simulate import config as cfg
from papilio.simulate.aero_setup import AERO_MODELS, WAKE_MODELS
from papilio.simulate.intersection import INTERSECTION_POLICIES
from papilio.simulate.loop import INTEGRATORS

#: ``mode`` values (the validator's tuple is :data:`papilio.io.case.MODES`, the same).
MODES: tuple[str, ...] = ("tethered", "prescribed", "free_flight", "attitude_prescribed")
#: ``thorax.trajectory`` values (:data:`papilio.io.case.TRAJECTORIES`).
TRAJECTORIES: tuple[str, ...] = ("fixed", "fourier", "yokoyama2013_default", "body_rotation")


@dataclass(frozen=True)
class Key:
    """One case-file key.

    Attributes
    ----------
    name
        The key as written in the file.
    type
        ``"float"``, ``"int"``, ``"bool"``, ``"string"``, ``"table"`` or a list form
        (``"[float, float]"``, ``"list of float"``).
    field
        ``"Class.attribute"`` of :mod:`papilio.simulate.config` (or
        :class:`~papilio.aero.ibm.config.NavierStokesConfig`) that the key sets: its
        dataclass default is the key's default and its docstring entry the description
        (``""``: none).
    unit
        Unit of the value in the file (``""``: none or dimensionless).
    scale
        File value per field value (``180 / pi`` for a key in degrees of a field in radians).
    allowed
        The allowed strings (empty: any value of the type).
    lower, upper
        Inclusive bounds of a number (None: none).
    positive
        The number must be > 0.
    required
        The key must be given.
    default
        The default as text, where it is not a field's dataclass default (None: the
        field's; ``""``: no default).
    doc
        Description (``""``: the field's docstring entry).
    """

    name: str
    type: str
    field: str = ""
    unit: str = ""
    scale: float = 1.0
    allowed: tuple[str, ...] = ()
    lower: float | None = None
    upper: float | None = None
    positive: bool = False
    required: bool = False
    default: str | None = None
    doc: str = ""


@dataclass(frozen=True)
class Section:
    """One table of a case file.

    Attributes
    ----------
    path
        Its key path (``""``: the top level, ``"thorax.x_t"``: a sub-table).
    doc
        What it is for and when it applies.
    keys
        Its keys.
    context
        Tables merged into a minimal case so that the section's keys apply (e.g.
        ``{"mode": "free_flight"}``); the schema test validates under it.
    """

    path: str
    doc: str
    keys: tuple[Key, ...]
    context: dict[str, Any] = field(default_factory=dict)


def _fourier_keys(unit: str) -> tuple[Key, ...]:
    if unit == "m":
        values = (Key("mean_m", "float", unit="m", default="0", doc="mean"),
                  Key("amplitudes_m", "list of float", unit="m", default="[]",
                      doc="amplitude of each harmonic"))
    else:
        values = tuple(
            Key(f"{k}_{u}", t, unit=u, default=d, doc=f"{what} (give {k}_rad or {k}_deg)")
            for k, t, d, what in (("mean", "float", "0", "mean"),
                                  ("amplitudes", "list of float", "[]",
                                   "amplitude of each harmonic"))
            for u in ("rad", "deg"))
    return (*values,
            Key("phases_rad", "list of float", unit="rad", default="zeros",
                doc="phase of each harmonic (or phases_deg)"),
            Key("phases_deg", "list of float", unit="deg", default="zeros",
                doc="phase of each harmonic (or phases_rad)"),
            Key("order", "int", lower=0, default="the number of amplitudes",
                doc="number of harmonics; when given it must equal the amplitudes' count"))


def _angle_keys() -> tuple[Key, ...]:
    out = []
    for k, t, what in (("mean", "float", "mean"), ("amplitudes", "list of float",
                                                    "amplitude of each harmonic"),
                       ("phases", "list of float", "phase of each harmonic (the first of "
                                                   "beta must be 0: the time origin)")):
        for u in ("rad", "deg"):
            out.append(Key(f"{k}_{u}", t, unit=u, default="",
                           doc=f"{what}; exactly one of {k}_rad, {k}_deg"))
    return tuple(out)


_FREE = {"mode": "free_flight"}
_D = 180.0 / math.pi

#: Every section of a case file, in the order of the reference page.
SECTIONS: tuple[Section, ...] = (
    Section("", "The top level: what the run is.", (
        Key("name", "string", default="the file's stem", doc="the case's name (labels, "
                                                              "results.nc title)"),
        Key("description", "string", default='""', doc="free text"),
        Key("mode", "string", allowed=MODES, required=True, default="",
            doc="tethered: the thorax held still (force sensor); prescribed: the thorax "
                "moves on a given trajectory; free_flight: prescribed_flaps prescribed flaps, "
                "then the thorax is freed at the start of a downstroke (Yokoyama et al. 2013 "
                "Table II); attitude_prescribed: the pitch prescribed, the translation free "
                "(Fei & Yang 2016)"),
        Key("animal", "table", required=True, default="", doc="see [animal]"),
        *(Key(t, "table", default="{}", doc=f"see [{t}]")
          for t in ("flow", "thorax", "aerodynamics", "time", "free_flight", "perturbation",
                    "wings", "control", "output")),
    )),
    Section("animal", "The animal: a preset (``papilio list presets``) and overrides merged into "
                      "its tables, or a complete animal.", (
        Key("preset", "string", default='""', doc="preset name (src/papilio/morphology/"
                                                  "presets/*.toml)"),
        Key("morphology", "table", default="the preset's",
            doc="overrides of the preset's [morphology] (or a complete one); see "
                "[animal.morphology]"),
        Key("kinematics", "table", default="the preset's",
            doc="overrides of the preset's [kinematics] (another law replaces it); see "
                "[animal.kinematics]"),
    )),
    Section("animal.morphology", "Bodies of the animal (Yokoyama et al. 2013 Table I); "
                                 "spheroid thorax and abdomen, one flat plate per wing.", (
        Key("description", "string", default='""', doc="free text"),
        Key("fused_abdomen", "bool", default="false",
            doc="the abdomen rigidly fixed to the thorax (then kinematics.theta_a must be 0)"),
        Key("thorax", "table", required=True, default="", doc="see [animal.morphology.thorax]"),
        Key("abdomen", "table", required=True, default="",
            doc="see [animal.morphology.abdomen]"),
        Key("wing", "table", required=True, default="", doc="see [animal.morphology.wing]"),
        Key("joints", "table", default="{}", doc="see [animal.morphology.joints]"),
    ), {"animal": {"preset": "parantica_sita_b"}}),
    *(Section(f"animal.morphology.{part}", f"The {part} spheroid.", (
        Key("mass_kg", "float", unit="kg", positive=True, required=True, default="",
            doc="mass"),
        Key("length_m", "float", unit="m", positive=True, required=True, default="",
            doc="length (2 l)"),
        Key("width_m", "float", unit="m", positive=True, required=True, default="",
            doc="width (2 w)"),
    ), {"animal": {"preset": "parantica_sita_b"}}) for part in ("thorax", "abdomen")),
    Section("animal.morphology.wing", "One wing (fore and hind wing as one plate); the left "
                                      "wing is its mirror image.", (
        Key("mass_kg", "float", unit="kg", positive=True, required=True, default="",
            doc="mass of one wing"),
        Key("tip_length_m", "float", unit="m", positive=True, required=True, default="",
            doc="root-to-tip length y_tip"),
        Key("area_m2", "float", unit="m^2", positive=True, required=True, default="",
            doc="area S_w of one wing"),
        Key("torsion", "table", default="none",
            doc="stiffness_n_m_per_rad [N m/rad] and damping_ratio of a torsion spring "
                "(both required when given)"),
    ), {"animal": {"preset": "parantica_sita_b"}}),
    Section("animal.morphology.joints", "Where the wings and the abdomen are jointed to the "
                                        "thorax (thorax frame).", (
        Key("wing_root_x_frac", "float", lower=-1.0, upper=1.0, default="0.5",
            doc="right wing root at x = x_frac l_t on the thorax surface"),
        Key("wing_root_z_frac", "float", lower=-1.0, upper=1.0, default="0",
            doc="and z = z_frac w_t (x_frac^2 + z_frac^2 < 1)"),
        Key("wing_root_m", "[float, float, float]", unit="m", default="",
            doc="or the right wing joint directly (y > 0)"),
        Key("abdomen_x_frac", "float", default="-1 (the thorax's rear end)",
            doc="abdomen joint at x = x_frac l_t"),
        Key("abdomen_m", "[float, float, float]", unit="m", default="",
            doc="or the abdomen joint directly"),
    ), {"animal": {"preset": "parantica_sita_b"}}),
    Section("animal.kinematics", "Joint kinematics. ``law = \"fourier\"`` (default): the four "
                                 "symmetric angles as Fourier series of the flapping frequency "
                                 "(Yokoyama et al. 2013 eq. 1), each a sub-table "
                                 "[animal.kinematics.beta] etc.", (
        Key("law", "string", allowed=LAWS, default="fourier",
            doc="fourier, or fei_yang (keys below)"),
        Key("period_s", "float", unit="s", positive=True, default="",
            doc="flapping period T (or frequency_hz)"),
        Key("frequency_hz", "float", unit="Hz", positive=True, default="",
            doc="flapping frequency 1/T (or period_s)"),
        *(Key(a, "table", required=True, default="", doc=f"see [animal.kinematics.{a}]")
          for a in ("beta", "theta_a", "eta", "theta")),
    ), {"animal": {"preset": "parantica_sita_b"}}),
    *(Section(f"animal.kinematics.{a}", f"{what} (Yokoyama et al. 2013 Fig. 2).",
              _angle_keys(), {"animal": {"preset": "parantica_sita_b"}})
      for a, what in (("beta", "Flapping angle beta, positive wings up"),
                      ("theta_a", "Abdominal pitch theta_a, positive posterior end up"),
                      ("eta", "Lead-lag angle eta"),
                      ("theta", "Feathering angle theta"))),
    Section("animal.kinematics (law = \"fei_yang\")", "Fei & Yang 2016 kinematics (sec. 2.2): "
                                                     "sinusoidal stroke and body rotation; "
                                                     "all keys required.", (
        Key("law", "string", allowed=("fei_yang",), required=True, default="",
            doc="fei_yang"),
        Key("frequency_hz", "float", unit="Hz", positive=True, required=True, default="",
            doc="flapping frequency"),
        Key("stroke_amplitude_deg", "float", unit="deg", lower=0.0, upper=180.0,
            required=True, default="", doc="stroke amplitude"),
        Key("initial_body_angle_deg", "float", unit="deg", lower=-180.0, upper=180.0,
            required=True, default="", doc="initial body angle"),
        Key("rotational_amplitude_deg", "float", unit="deg", required=True, default="",
            doc="amplitude of the body rotation"),
    ), {"animal": {"preset": "parantica_sita_b"}}),
    Section("flow", "Air and gravity.", (
        Key("speed_m_s", "float", "FlowConfig.speed", "m/s", lower=0.0, upper=100.0),
        Key("density_kg_m3", "float", "FlowConfig.density", "kg/m^3", positive=True),
        Key("kinematic_viscosity_m2_s", "float", "FlowConfig.kinematic_viscosity", "m^2/s",
            positive=True),
        Key("gravity_m_s2", "float", "FlowConfig.gravity", "m/s^2", lower=0.0),
    )),
    Section("thorax", "The thorax trajectory of prescribed runs (lab frame: x downstream, y up), "
                      "the attitude of attitude_prescribed runs.", (
        Key("trajectory", "string", allowed=TRAJECTORIES,
            default='"fixed" (tethered), else "yokoyama2013_default"',
            doc="fixed: held at pitch_deg (plus a constant drift velocity_m_s); fourier: "
                "x_t, y_t, theta_t sub-tables; yokoyama2013_default: Yokoyama et al. 2013's "
                "prescribed trajectory about pitch_deg; body_rotation: the pitch of the "
                "kinematics' body-rotation law (Fei & Yang 2016)"),
        Key("pitch_deg", "float", unit="deg", lower=-180.0, upper=180.0, default="20",
            doc="fixed: theta_t; yokoyama2013_default: its mean; fourier: theta_t when no "
                "[thorax.theta_t]"),
        Key("velocity_m_s", "[float, float]", unit="m/s", default="[0, 0]",
            doc="fixed / fourier: constant drift (lab x, y); [0, 0] for tethered"),
        Key("initial_velocity_m_s", "[float, float]", unit="m/s",
            default="the trajectory's velocity",
            doc="attitude_prescribed only: thorax COM velocity at the start"),
        Key("x_t", "table", default="zero", doc="fourier only: see [thorax.x_t]"),
        Key("y_t", "table", default="zero", doc="fourier only: see [thorax.y_t]"),
        Key("theta_t", "table", default="pitch_deg", doc="fourier only: see [thorax.theta_t]"),
    ), {"mode": "prescribed"}),
    *(Section(f"thorax.{name}", f"Fourier series of {name} [{unit}] at the flapping frequency "
                                "(``thorax.trajectory = \"fourier\"``).",
              _fourier_keys(unit), {"mode": "prescribed", "thorax": {"trajectory": "fourier"}})
      for name, unit in (("x_t", "m"), ("y_t", "m"), ("theta_t", "rad"))),
    Section("aerodynamics", "The aerodynamics model and its mesh.", (
        Key("model", "string", "AeroConfig.model", allowed=AERO_MODELS,
            doc="vlm: unsteady vortex-lattice panel method; quasi_steady: blade-element "
                "model; navier_stokes: immersed-boundary flow solver (needs JAX); none"),
        Key("wake", "string", "AeroConfig.wake", allowed=WAKE_MODELS),
        Key("n_chord", "int", "AeroConfig.n_chord", lower=1, upper=64,
            doc="panels per wing, chordwise"),
        Key("n_span", "int", "AeroConfig.n_span", lower=2, upper=128,
            doc="panels per wing, spanwise"),
        Key("max_wake_age_periods", "float", "AeroConfig.max_wake_age_periods", "periods",
            positive=True, default="all"),
        Key("tip_chord_fraction", "float", "AeroConfig.tip_chord_fraction", lower=0.0,
            upper=0.2),
        Key("added_mass", "bool", "AeroConfig.added_mass",
            doc="quasi_steady only: the added-mass force"),
        Key("rotational", "bool", "AeroConfig.rotational",
            doc="quasi_steady only: the rotational-circulation force"),
        Key("added_mass_stabilization", "bool", "AeroConfig.added_mass_stabilization"),
        Key("wake_eddy_viscosity_factor", "float", "AeroConfig.wake_eddy_viscosity_factor",
            lower=0.0, upper=1e4),
        Key("wake_solver", "string", "AeroConfig.wake_solver", allowed=WAKE_SOLVERS),
        Key("wake_tree_tolerance", "float", "AeroConfig.wake_tree_tolerance", positive=True,
            upper=0.1),
        Key("symmetry", "string", "AeroConfig.symmetry", allowed=SYMMETRY_MODES,
            doc="vlm only: auto computes one wing and mirrors it where the flight is "
                "symmetric by construction (tethered, prescribed, longitudinal free flight, "
                "prescribed feathering); mirror: always (an asymmetric step stops the run); "
                "none: both wings computed"),
        Key("wake_precision", "string", "AeroConfig.wake_precision", allowed=WAKE_PRECISIONS,
            doc="vlm only: double, or mixed (float32 per-segment arithmetic of the free wake's "
                "convection, 1.25-1.5x less CPU per flap; docs/performance.md)"),
        Key("leading_edge", "string", "AeroConfig.leading_edge", allowed=LEADING_EDGE_MODELS),
        Key("lesp_critical", "float", "AeroConfig.lesp_critical", positive=True, upper=10.0),
        Key("intersections", "string", "AeroConfig.intersections",
            allowed=INTERSECTION_POLICIES),
        Key("wake_core_radius_m", "float", "AeroConfig.wake_core_radius", "m", positive=True,
            default="the trailing-edge boundary-layer thickness"),
        Key("box_chords", "[float, float, float]", "NavierStokesConfig.box_chords",
            "mean chords", doc="navier_stokes only: box (Lx, Ly, Lz), each > 0"),
        Key("box_upstream_chords", "float", "NavierStokesConfig.box_upstream_chords",
            "mean chords", positive=True,
            doc="navier_stokes only: inflow plane to the thorax COM (< box_chords[0])"),
        Key("cells_per_chord", "float", "NavierStokesConfig.cells_per_chord", lower=2.0,
            upper=512.0, doc="navier_stokes only: mean chord over the grid spacing"),
        Key("cfl", "float", "NavierStokesConfig.cfl", positive=True, upper=1.0,
            doc="navier_stokes only: sub-step Courant number"),
        Key("ns_dt_s", "float", "NavierStokesConfig.dt", "s", positive=True,
            default="from cfl", doc="navier_stokes only: fixed flow time step"),
        Key("mdf_iterations", "int", "NavierStokesConfig.mdf_iterations", lower=1, upper=50,
            doc="navier_stokes only: direct-forcing iterations per stage"),
        Key("precision", "string", "NavierStokesConfig.precision",
            allowed=("float64", "float32"), doc="navier_stokes only: floating-point precision"),
        Key("scheme", "string", "NavierStokesConfig.scheme", allowed=("rk3", "rk2"),
            doc="navier_stokes only: time scheme (rk2: Heun, Yokoyama et al. 2013's)"),
        Key("x_filter", "float", "NavierStokesConfig.x_filter", lower=0.0, upper=0.99,
            doc="navier_stokes only: x fourth-difference filter strength"),
    )),
    Section("time", "Time stepping.", (
        Key("flaps", "int", "TimeConfig.flaps", lower=1, upper=cfg.MAX_FLAPS),
        Key("steps_per_flap", "int", "TimeConfig.steps_per_flap", lower=10,
            doc="steps per flapping period, dt = T / steps_per_flap (or dt_s)"),
        Key("dt_s", "float", unit="s", positive=True, default="T / steps_per_flap",
            doc="time step instead of steps_per_flap: must divide T into whole steps and be "
                "<= T / 10"),
        Key("integrator", "string", "TimeConfig.integrator", allowed=INTEGRATORS),
    )),
    Section("free_flight", "Free-flight options (mode = free_flight or attitude_prescribed).", (
        Key("prescribed_flaps", "int", "FreeFlightConfig.prescribed_flaps", lower=0,
            upper=1000),
        Key("max_displacement_m", "float", "FreeFlightConfig.max_displacement", "m",
            positive=True, doc="divergence limit of the thorax COM's distance from its "
                               "position at the release (the run stops beyond it)"),
        Key("max_attitude_deg", "float", "FreeFlightConfig.max_attitude", "deg", scale=_D,
            positive=True, upper=3600.0,
            doc="divergence limit of the thorax attitude |phi_t| (the run stops beyond it)"),
        Key("initial_state", "string", "FreeFlightConfig.initial_state", default="none",
            doc="free_flight only: a saved state (.npz, e.g. papilio trim's orbit) to start "
                "from instead of the prescribed lead-in; relative to the case file"),
        Key("release_phase", "float", "FreeFlightConfig.release_phase", "periods", lower=0.0,
            doc="free_flight only: phase of the flap at the release, in [0, 1) (0: the start "
                "of a downstroke); the lead-in starts whole flaps before it; not with "
                "initial_state"),
        Key("longitudinal", "bool", "FreeFlightConfig.longitudinal",
            doc="free_flight only: free the thorax's x_t, y_t and pitch only (z_t, roll, yaw "
                "stay prescribed); avoids the Euler angles' singularity at a pitch of +-90 deg"),
    ), _FREE),
    Section("wings", "Feathering: prescribed or passive (Senda et al. 2012 Sec. 5.4).", (
        Key("feathering", "string", "WingsConfig.feathering", allowed=cfg.FEATHERING_MODES),
        Key("torsion_stiffness_Nm_rad", "float", "WingsConfig.torsion_stiffness", "N m/rad",
            positive=True, upper=1.0, doc="passive only: torsion spring k (Senda et al. 2012 "
                                          "measured 8.0e-4)"),
        Key("torsion_damping_ratio", "float", "WingsConfig.torsion_damping_ratio", lower=0.0,
            upper=10.0, doc="passive only: damping ratio zeta"),
    ), {"wings": {"feathering": "passive"}}),
    Section("perturbation", "Added to the initial free state at the release (free_flight, "
                            "attitude_prescribed; lab axes: y up, x downstream, theta_t "
                            "nose-up).", (
        Key("y_m", "float", "PerturbationConfig.y", "m", lower=-100.0, upper=100.0),
        Key("theta_t_rad", "float", "PerturbationConfig.theta_t", "rad", lower=-100.0,
            upper=100.0, doc="thorax pitch, nose-up positive (free_flight only)"),
        Key("xdot_m_s", "float", "PerturbationConfig.xdot", "m/s", lower=-100.0, upper=100.0,
            doc="thorax COM velocity, lab x (downstream)"),
        Key("ydot_m_s", "float", "PerturbationConfig.ydot", "m/s", lower=-100.0, upper=100.0,
            doc="thorax COM velocity, lab y (up)"),
        Key("thetadot_t_rad_s", "float", "PerturbationConfig.thetadot_t", "rad/s",
            lower=-100.0, upper=100.0, doc="pitch rate (free_flight only)"),
    ), _FREE),
    Section("control", "Sampled-data feedback of a free flight (Senda et al. 2012 Sec. 6; "
                       "``papilio control`` designs the gains).", (
        Key("law", "string", "ControlConfig.law", allowed=cfg.CONTROL_LAWS),
        Key("gains", "string", "ControlConfig.gains", default="none",
            doc="lqr only (required): the gains file written by papilio control, relative "
                "to the case file"),
        Key("inputs", "string", "ControlConfig.inputs", allowed=cfg.CONTROL_INPUTS),
        Key("state_scales", "table", "ControlConfig.state_scales",
            default="the orbit tolerances",
            doc="design: Bryson scale (> 0) per state name, e.g. theta_t = 0.01 (Q)"),
        Key("input_scale_rad", "float", "ControlConfig.input_scale", "rad", positive=True,
            upper=1.0),
        Key("max_input_rad", "float", "ControlConfig.max_input", "rad", positive=True,
            upper=1.0),
    ), _FREE),
    Section("output", "What ``papilio run`` writes besides results.nc.", (
        Key("record_every", "int", "Case.record_every", lower=1),
        Key("checkpoint_every_flaps", "int", "Case.checkpoint_every_flaps", lower=0,
            upper=100000),
        Key("vtk_every_steps", "int", "Case.vtk_every_steps", lower=0, upper=10**9),
    )),
)

def flyer_sections() -> tuple[Section, ...]:
    """The robotic flyer's case file (``papilio flyer CASE``, ``cases/flyer_li2025.toml``).

    Generated from the flyer validator's own table
    (:data:`papilio.mechanism.flyer.CASE_CHECKS`: each key's getter and bounds), the sections'
    dataclass defaults and their ``Attributes`` docstrings, so nothing here can drift from
    :func:`papilio.mechanism.flyer.config_from_dict`.

    Returns
    -------
    tuple of Section
        The top level and the sections ``wing``, ``mechanism``, ``flight``, ``aero``, ``run``.
    """
    from papilio.mechanism import flyer
    from papilio.morphology import _validate as v

    types = {v.get_float: "float", v.get_int: "int", v.get_bool: "bool",
             v.get_choice: "string", v.get_str: "string"}
    top = Section("flyer", "The top level of a flyer case: labels and the sections below "
                           "(every key optional; missing keys keep their defaults).", (
        *(Key(k, "string", default='""', doc="free text") for k in flyer.INFO_KEYS),
        *(Key(s, "table", default="{}", doc=f"see [flyer: {s}]")
          for s in flyer.CASE_SECTIONS)))
    out = [top]
    for section, cls in flyer.CASE_SECTIONS.items():
        docs = attribute_docs(cls)
        defaults = cls()
        keys = []
        for name, (getter, kw) in flyer.CASE_CHECKS[section].items():
            kind = types.get(getter)
            if kind is None:  # a list of numbers
                n = kw.get("length")
                kind = f"[{', '.join(['float'] * n)}]" if n else "list of float"
            value = getattr(defaults, name)
            if isinstance(value, tuple):
                default = "[" + ", ".join(f"{x:.6g}" for x in value) + "]"
            elif isinstance(value, bool):
                default = "true" if value else "false"
            elif isinstance(value, str):
                default = f'"{value}"'
            else:
                default = f"{value:.10g}" if isinstance(value, float) else str(value)
            keys.append(Key(name, kind, unit=kw.get("unit", ""),
                            allowed=tuple(kw.get("allowed", ())),
                            lower=0.0 if kw.get("nonnegative") else kw.get("lower"),
                            upper=kw.get("upper"), positive=bool(kw.get("positive")),
                            default=default, doc=docs.get(name, "")))
        out.append(Section(f"flyer: {section}", (inspect.getdoc(cls) or "").split("\n")[0],
                           tuple(keys)))
    return tuple(out)


#: The case types whose fields the keys set, by class name.
TYPES: dict[str, type] = {t.__name__: t for t in (
    cfg.Case, cfg.FlowConfig, cfg.AeroConfig, cfg.TimeConfig, cfg.FreeFlightConfig,
    cfg.WingsConfig, cfg.PerturbationConfig, cfg.ControlConfig, NavierStokesConfig)}


def field_default(key: Key) -> Any:
    """The dataclass default of the field a key sets, in the file's unit (``scale`` applied).

    Parameters
    ----------
    key : Key
        A key with a ``field``.

    Returns
    -------
    object
        The default (None where the field's default is None).
    """
    cls_name, attr = key.field.split(".")
    f = {x.name: x for x in dataclasses.fields(TYPES[cls_name])}[attr]
    value = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
    if isinstance(value, float) and key.scale != 1.0:
        return value * key.scale
    return value


def attribute_docs(cls: type) -> dict[str, str]:
    """The ``Attributes`` entries of a numpydoc class docstring: name -> one-line text.

    An entry naming several attributes (``n_chord, n_span``) gives each the same text.

    Parameters
    ----------
    cls : type
        A documented class.

    Returns
    -------
    dict
        Attribute name to its description (lines joined by spaces).
    """
    doc = inspect.getdoc(cls) or ""
    m = re.search(r"^Attributes\n-+\n(.*?)(?:\n\S[^\n]*\n-+\n|\Z)", doc, re.S | re.M)
    out: dict[str, str] = {}
    if not m:
        return out
    names: list[str] = []
    text: list[str] = []
    for line in m.group(1).splitlines() + [""]:
        if line and not line.startswith(" "):
            for n in names:
                out[n] = " ".join(text).strip()
            names = [x.strip().split(" :")[0] for x in line.split(",")]
            text = []
        elif line.strip():
            text.append(line.strip())
    for n in names:
        out[n] = " ".join(text).strip()
    return out


def description(key: Key) -> str:
    """The key's description: its own, else its field's docstring entry.

    Parameters
    ----------
    key : Key
        The key.

    Returns
    -------
    str
        One line of text.
    """
    if key.doc or not key.field:
        return key.doc
    cls_name, attr = key.field.split(".")
    return attribute_docs(TYPES[cls_name]).get(attr, "")


def default_text(key: Key) -> str:
    """The key's default as written in the reference (``""``: none, the key is required).

    Parameters
    ----------
    key : Key
        The key.

    Returns
    -------
    str
        TOML-like text.
    """
    if key.default is not None:
        return key.default
    if not key.field:
        return ""
    value = field_default(key)
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float):
        return f"{value:.10g}"
    if isinstance(value, tuple | list):
        return "[" + ", ".join(f"{x:g}" if isinstance(x, float) else str(x)
                               for x in value) + "]"
    return str(value)


def bounds_text(key: Key) -> str:
    """Allowed values or range of a key, as text (``""``: any value of its type).

    Parameters
    ----------
    key : Key
        The key.

    Returns
    -------
    str
        E.g. ``"> 0, <= 1"`` or ``"ab2, heun, rk4"``.
    """
    if key.allowed:
        return ", ".join(f"`{a}`" for a in key.allowed)
    parts = []
    if key.positive:
        parts.append("> 0")
    if key.lower is not None:
        parts.append(f">= {key.lower:g}")
    if key.upper is not None:
        parts.append(f"<= {key.upper:g}")
    return ", ".join(parts)
