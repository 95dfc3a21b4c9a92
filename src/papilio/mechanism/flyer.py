"""Li et al. 2025's robotic butterfly flyer: crank-rocker-flapped wings, prescribed body pitch.

Decisions (Li et al. 2025 §2.3 and §4.1; stated once here)
----------------------------------------------------------
Frames
    Inertial ``I``: x in the flight direction, z up, y to the left. Body ``b``: origin at the
    centre of mass, x forward along the fuselage, z up in the symmetry plane, y left (Li et al. 2025
    points its body x backward; forward is used here so that thrust is +x). The body pitch
    ``theta`` rotates b from I about -y (nose up positive): ``R_Ib = R_y(-theta)``.
Wing planform
    Semi-span ``R = 0.1475`` m and aspect ratio ``AR = R^2 / S = 1.11`` (one wing), so
    ``S = R^2 / AR = 0.0196 m^2`` and mean chord ``S / R = 0.133`` m. (The paper also quotes
    mean chords of 0.0845 m and 0.115 m, which do not agree with R and AR by any common
    definition; R and AR are kept.) Chord ``c(r) = (3/2) c_mean (1 - (r/R)^2)``: a broad root
    tapering to a rounded tip, a butterfly-like single plate whose area centroid lies at
    ``3R/8 = 0.055`` m, close to the 0.057 m wing centroid in Li et al. 2025 eq. (19). The leading
    edge is straight and perpendicular to the fuselage; the wings are flat and rigid.
Hinge and pitch axis
    Both wings hinge on the body x axis through the centre of mass (Li et al. 2025 eq. (19) puts the
    wing centroid on a circle about the body origin). The centre of mass, hence the pitch
    axis, sits at ``pivot_chord_fraction`` (default 1/4) of the root chord behind the leading
    edge.
Flapping
    The right wing's flapping angle is the chosen mechanism's rocker angle ``phi`` (positive
    wing up, see :mod:`papilio.mechanism.linkage`), the crank turning at ``crank_hz`` [rev/s];
    the left wing mirrors it (symmetric flapping). Time origin: the rocker passes its
    mid-stroke angle ``(phi_min + phi_max) / 2`` moving up, the phase of Li et al. 2025's
    ``xi = 42.5 deg sin(2 pi t / T)``.
Body pitch
    ``theta(t) = theta_0 + |theta_a sin(2 pi t / T)|`` with ``theta_0 = 5 deg``,
    ``theta_a = 45 deg`` and ``T`` the flapping period (Li et al. 2025 §4.1). It is the attitude of
    the whole body (fuselage and stroke plane) from the horizontal: it tilts the stroke plane
    and sets the wing's geometric incidence, and its rate ``theta'`` adds a rotation about the
    pitch axis to the wing motion (entering the relative velocity; ``flight.
    pitch_rate_in_velocity = false`` keeps the attitude and drops the rate, a quasi-static
    pitch). Pitch is largest at the stroke ends and smallest at mid-stroke; its rate jumps
    from ``-theta_a 2 pi / T`` to ``+theta_a 2 pi / T`` at every mid-stroke (the corner of
    ``|sin|``), which shows as a step in the force history.
Flight
    Steady level flight at ``speed`` [m/s] along +x in still air (the centre of mass moves,
    the air does not). Li et al. 2025's vertical displacement ``c = |h sin(pi t / T)|`` with
    ``h = 0.1`` m is optional (``flight.heave_amplitude_m``, default 0: off): it moves the
    centre of mass up by ``c`` with vertical speed ``h pi / T cos(pi t / T) sign(sin(pi t /
    T))``, 1.9 m/s peak at 6 Hz (larger than the flight speed), jumping from ``-h pi / T`` to
    ``+h pi / T`` at every ``t = k T``; its period is ``T`` and its mean speed zero.
Aerodynamics
    ``aero.force_axes`` and ``aero.elements`` select the quasi-steady variants of
    :class:`papilio.aero.quasi_steady.QuasiSteadyModel`: ``"wind"``/``"strips"`` (default)
    or Li et al. 2025's reading ``"wing"`` (CL normal to the wing plane, CD along the chord) and
    ``"centroid"`` (one element per wing at its area centroid). They are refused with the
    panel method. The panel method's ``aero.leading_edge`` (and ``aero.lesp_critical``) pick
    its leading-edge force model (:mod:`papilio.aero.vlm.leading_edge`); the default,
    :data:`FLYER_LEADING_EDGE`, is chosen from the mean lift and thrust of each model against
    Li et al. 2025's (docs/aerodynamics.md). A changed one is refused with the quasi-steady
    model, which has no such option.
Outputs
    Lift = total aerodynamic force along +z_I, thrust = along +x_I, both wings, averaged over
    one flapping period.
Divergence bound
    A run stops with :class:`~papilio.errors.DivergenceError` naming the time and the cycle as
    soon as the aerodynamic force on either wing is non-finite or larger in magnitude than
    :data:`papilio.simulate.loop.FORCE_BOUND_WEIGHTS` (1000) times the prototype's weight
    (about 202 N, four orders of magnitude above the expected ~0.1-1 N): a panel-method wake
    blow-up, not physics. It is the step loop's check, as for the butterflies
    (:attr:`papilio.simulate.loop.DivergenceLimits.max_surface_force`).
Simulation
    The flyer runs on the butterfly's machinery: :class:`papilio.simulate.flyer_system.
    FlyerSystem` (the body's six coordinates and the flap angle) on
    :class:`papilio.simulate.loop.StepLoop` with :class:`papilio.simulate.coupling.AeroCoupling`,
    the aerodynamics from :func:`papilio.simulate.aero_setup.make_aero_model`.
    :func:`flyer_loop` builds that loop (every coordinate prescribed by
    :class:`FlyerKinematics`, or some of the body's freed); :func:`simulate_flyer` runs it.
    The case is read with the same checks (:mod:`papilio.morphology._validate`) and messages
    as the butterfly's case files.
Mass and inertia (only for freed body coordinates)
    The body carries the prototype's 20.6 g; the wings are massless
    (:mod:`papilio.simulate.flyer_system`). The inertia is not published:
    :data:`FLYER_INERTIA_KG_M2` assumes a uniform rod 0.12 m long and 1 cm in radius
    (``I_yy = I_zz = m L^2 / 12``, ``I_xx = m r^2 / 2``). The prescribed runs' loads do not
    depend on either.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from papilio.aero.interface import SurfaceKinematics
from papilio.aero.vlm.lattice import LiftingSurface, Planform, mesh_planform, mirror_nodes
from papilio.aero.vlm.leading_edge import DEFAULT_LESP_CRITICAL, LEADING_EDGE_MODELS
from papilio.errors import ConfigError, DivergenceError
from papilio.mechanism.linkage import OPTIMIZED_LENGTHS_M, CrankRocker
from papilio.morphology import _validate as v

if TYPE_CHECKING:
    from papilio.simulate.flyer_system import FlyerSystem
    from papilio.simulate.loop import DivergenceLimits, StepLoop

FloatArray = NDArray[np.float64]

#: Gravitational acceleration [m/s^2].
GRAVITY = 9.81
#: Li et al. 2025's prototype mass [kg].
FLYER_MASS_KG = 20.6e-3
#: Body inertia [kg m^2] about the centre of mass, body axes (assumed; see the module notes).
FLYER_INERTIA_KG_M2: tuple[float, float, float] = (
    0.5 * FLYER_MASS_KG * 0.01**2, FLYER_MASS_KG * 0.12**2 / 12.0, FLYER_MASS_KG * 0.12**2 / 12.0)
#: ``aero.model`` values (the names of :func:`papilio.simulate.aero_setup.make_aero_model`).
AERO_MODELS: tuple[str, ...] = ("quasi_steady", "vlm")
#: ``aero.wake`` values (vortex lattice).
WAKES: tuple[str, ...] = ("free", "rigid", "none")
#: Quasi-steady force axes (``aero.force_axes``), see :mod:`papilio.aero.quasi_steady`.
FORCE_AXES: tuple[str, ...] = ("wind", "wing")
#: Quasi-steady element layouts (``aero.elements``), see :mod:`papilio.aero.quasi_steady`.
ELEMENTS: tuple[str, ...] = ("strips", "centroid")
#: The flyer's default leading-edge model of the panel method (``aero.leading_edge``), chosen
#: from the mean lift and thrust of each model against Li et al. 2025's quasi-steady and CFD
#: numbers (docs/aerodynamics.md, "Li et al. 2025's robotic flyer"; test
#: tests/mechanism/test_flyer_leading_edge.py).
FLYER_LEADING_EDGE = "attached"
#: The model's surfaces as bodies of :class:`~papilio.simulate.flyer_system.FlyerSystem`.
WING_BODIES: tuple[str, str] = ("wing_right", "wing_left")


@dataclass(frozen=True)
class WingConfig:
    """Wing geometry. Lengths [m].

    Attributes
    ----------
    semi_span_m
        Root-to-tip length [m].
    aspect_ratio
        ``R^2 / S`` of one wing.
    pivot_chord_fraction
        Position of the flapping axis behind the root leading edge, as a fraction of the root
        chord.
    root_offset_m
        Distance of the wing roots from the hinge axis [m].
    n_span, n_chord
        Panels (or strips) per wing.
    """

    semi_span_m: float = 0.1475
    aspect_ratio: float = 1.11
    pivot_chord_fraction: float = 0.25
    root_offset_m: float = 0.0
    n_span: int = 20
    n_chord: int = 4


@dataclass(frozen=True)
class MechanismConfig:
    """Drive: rod lengths [mm] (CLI/case edge) and crank rate [rev/s].

    Attributes
    ----------
    lengths_mm
        Rod lengths l1..l5 [mm].
    crank_hz
        Crank rate [rev/s] (the flapping frequency).
    """

    lengths_mm: tuple[float, ...] = tuple(1e3 * x for x in OPTIMIZED_LENGTHS_M)
    crank_hz: float = 6.0


@dataclass(frozen=True)
class FlightConfig:
    """Flight condition; angles in degrees at this edge.

    Attributes
    ----------
    speed_m_s
        Flight speed [m/s].
    pitch_mean_deg, pitch_amplitude_deg
        Mean and amplitude of the body pitch law [deg].
    density_kg_m3
        Air density [kg/m^3].
    flap_scale
        Factor on the drive's rocker motion about its mid-stroke angle (1: the drive's).
    pitch_rate_in_velocity
        Whether the body's pitch rate enters the wings' velocity.
    heave_amplitude_m
        Amplitude of the vertical oscillation of the centre of mass [m].
    """

    speed_m_s: float = 0.5
    pitch_mean_deg: float = 5.0
    pitch_amplitude_deg: float = 45.0
    density_kg_m3: float = 1.225
    flap_scale: float = 1.0
    pitch_rate_in_velocity: bool = True
    heave_amplitude_m: float = 0.0


@dataclass(frozen=True)
class AeroConfig:
    """Aerodynamics model choice and options (``force_axes``, ``elements``: quasi-steady).

    Attributes
    ----------
    model
        ``"quasi_steady"`` or ``"vlm"`` (the command line also takes ``quasi-steady``).
    added_mass, rotational
        Quasi-steady added-mass and rotational-circulation terms.
    wake
        Panel-method wake: ``"free"``, ``"rigid"`` or ``"none"``.
    force_axes
        Quasi-steady force axes: ``"wind"`` (lift normal to the local relative velocity) or
        ``"wing"`` (Li et al. 2025's reading: CL normal to the wing plane, CD along the chord;
        see :class:`papilio.aero.quasi_steady.QuasiSteadyModel`).
    elements
        Quasi-steady blade elements: ``"strips"`` (spanwise strips) or ``"centroid"`` (one
        element per wing at its area centroid, Li et al. 2025 eq. (19)).
    leading_edge
        Panel method only: what the lattice does with its leading-edge suction
        (:mod:`papilio.aero.vlm.leading_edge`: ``"attached"``, ``"normal"``, ``"separated"``,
        ``"lesp"``); default :data:`FLYER_LEADING_EDGE`.
    lesp_critical
        Panel method with ``leading_edge = "lesp"``: the critical leading-edge suction
        parameter.
    max_wake_age_periods
        Panel method: wake rows older than this many flapping periods are dropped (``None``,
        the default: the whole wake is kept, as the butterfly's ``[aerodynamics]`` does).
        At 0.5 m/s and 6 Hz the flyer's wake moves only 0.56 semi-spans per period, so it
        stays near the wings and its cost per step grows with every period kept; a limit of
        a few periods makes long runs (enough periods for the loads to become periodic)
        affordable, with the effect measured in docs/aerodynamics.md.
    """

    model: str = "quasi_steady"
    added_mass: bool = False
    rotational: bool = False
    wake: str = "free"
    force_axes: str = "wind"
    elements: str = "strips"
    leading_edge: str = FLYER_LEADING_EDGE
    lesp_critical: float = DEFAULT_LESP_CRITICAL
    max_wake_age_periods: float | None = None


@dataclass(frozen=True)
class RunConfig:
    """Time stepping: steps per flapping period, periods simulated, and periods averaged.

    Attributes
    ----------
    steps_per_cycle
        Time steps per flapping period.
    cycles
        Periods simulated.
    averaged_cycles
        The last this many periods give the means (at most ``cycles``). With the panel method
        the flyer's loads settle into a two-period pattern after the start-up: at 0.5 m/s and
        6 Hz the wake moves 0.56 semi-spans per period and the wings meet it again every other
        period (Li et al. 2025's case, 20 x 4 panels, 120 steps: mean lift 0.081 / 0.100 /
        0.081 / 0.099 N in periods 4-7), so an even number (2) gives a mean that does not
        depend on where the run stops.
    """

    steps_per_cycle: int = 120
    cycles: int = 1
    averaged_cycles: int = 1


@dataclass(frozen=True)
class FlyerConfig:
    """A whole flyer case (TOML sections ``wing``, ``mechanism``, ``flight``, ``aero``, ``run``).

    Attributes
    ----------
    wing, mechanism, flight, aero, run
        The sections.
    """

    wing: WingConfig = field(default_factory=WingConfig)
    mechanism: MechanismConfig = field(default_factory=MechanismConfig)
    flight: FlightConfig = field(default_factory=FlightConfig)
    aero: AeroConfig = field(default_factory=AeroConfig)
    run: RunConfig = field(default_factory=RunConfig)

    def validate(self) -> FlyerConfig:
        """The case checked by :func:`config_from_dict` (one set of checks for case files and
        for cases edited in Python or by the CLI).

        Returns
        -------
        FlyerConfig
            The validated case (equal to ``self``).

        Raises
        ------
        ConfigError
            Naming the key path of the first bad value.
        """
        return config_from_dict(config_to_dict(self))


_SECTIONS: dict[str, type] = {
    "wing": WingConfig,
    "mechanism": MechanismConfig,
    "flight": FlightConfig,
    "aero": AeroConfig,
    "run": RunConfig,
}
#: Informative top-level keys of a flyer case (strings; not used by the run).
INFO_KEYS: tuple[str, ...] = ("name", "description")

#: Checks of each key: ``(getter, keyword arguments)`` of :mod:`papilio.morphology._validate`
#: (also the flyer part of docs/cases.md: :func:`papilio.io.case_schema.flyer_sections`).
_CHECKS: dict[str, dict[str, tuple[Callable[..., Any], dict[str, Any]]]] = {
    "wing": {
        "semi_span_m": (v.get_float, {"positive": True, "unit": "m"}),
        "aspect_ratio": (v.get_float, {"positive": True}),
        "pivot_chord_fraction": (v.get_float, {"lower": 0.0, "upper": 1.0}),
        "root_offset_m": (v.get_float, {"nonnegative": True, "unit": "m"}),
        "n_span": (v.get_int, {"lower": 2}),
        "n_chord": (v.get_int, {"lower": 1}),
    },
    "mechanism": {
        "lengths_mm": (v.get_float_list, {"length": 5, "unit": "mm"}),
        "crank_hz": (v.get_float, {"positive": True, "unit": "Hz"}),
    },
    "flight": {
        "speed_m_s": (v.get_float, {"nonnegative": True, "unit": "m/s"}),
        "pitch_mean_deg": (v.get_float, {"lower": -180.0, "upper": 180.0, "unit": "deg"}),
        "pitch_amplitude_deg": (v.get_float, {"lower": -180.0, "upper": 180.0, "unit": "deg"}),
        "density_kg_m3": (v.get_float, {"positive": True, "unit": "kg/m^3"}),
        "flap_scale": (v.get_float, {"positive": True}),
        "pitch_rate_in_velocity": (v.get_bool, {}),
        "heave_amplitude_m": (v.get_float, {"nonnegative": True, "unit": "m"}),
    },
    "aero": {
        "model": (v.get_choice, {"allowed": AERO_MODELS}),
        "added_mass": (v.get_bool, {}),
        "rotational": (v.get_bool, {}),
        "wake": (v.get_choice, {"allowed": WAKES}),
        "force_axes": (v.get_choice, {"allowed": FORCE_AXES}),
        "elements": (v.get_choice, {"allowed": ELEMENTS}),
        "leading_edge": (v.get_choice, {"allowed": LEADING_EDGE_MODELS}),
        "lesp_critical": (v.get_float, {"positive": True}),
        "max_wake_age_periods": (v.get_float, {"positive": True, "unit": "periods"}),
    },
    "run": {
        "steps_per_cycle": (v.get_int, {"lower": 8}),
        "cycles": (v.get_int, {"lower": 1}),
        "averaged_cycles": (v.get_int, {"lower": 1}),
    },
}


#: The flyer case file's sections (their dataclasses) and each section's key checks.
CASE_SECTIONS: dict[str, type] = _SECTIONS
CASE_CHECKS = _CHECKS


def config_from_dict(data: Mapping[str, Any]) -> FlyerConfig:
    """Build and validate a :class:`FlyerConfig` from nested dictionaries (TOML layout).

    Parameters
    ----------
    data
        ``{section: {key: value}}`` with sections ``wing``, ``mechanism``, ``flight``,
        ``aero`` and ``run`` (and the informative strings ``name`` and ``description``);
        missing keys keep their defaults.

    Returns
    -------
    FlyerConfig
        The validated case.

    Raises
    ------
    ConfigError
        On an unknown section or key, a value of the wrong type or out of range; the
        message names the key path (``"wing.n_span"``).
    """
    v.check_keys(data, "", [], [*INFO_KEYS, *_SECTIONS])
    for key in INFO_KEYS:
        if key in data:
            v.get_str(data, "", key)
    parts: dict[str, Any] = {}
    for section, cls in _SECTIONS.items():
        if section not in data:
            continue
        table = v.get_table(data, "", section)
        checks = _CHECKS[section]
        v.check_keys(table, section, [], list(checks))
        kwargs = {}
        for key, (getter, kw) in checks.items():
            if key in table:
                kwargs[key] = getter(table, section, key, **kw)
        if section == "mechanism" and "lengths_mm" in kwargs:
            kwargs["lengths_mm"] = tuple(kwargs["lengths_mm"])
        parts[section] = cls(**kwargs)
    cfg = FlyerConfig(**parts)
    if cfg.run.averaged_cycles > cfg.run.cycles:
        raise ConfigError(f"run.averaged_cycles = {cfg.run.averaged_cycles}: at most run.cycles "
                          f"({cfg.run.cycles})")
    try:
        CrankRocker.from_mm(cfg.mechanism.lengths_mm)
    except ConfigError as err:
        raise ConfigError(f"mechanism.lengths_mm: {err}") from err
    a = cfg.aero
    if a.model != "quasi_steady":
        if (a.force_axes, a.elements) != ("wind", "strips"):
            raise ConfigError(
                f"aero.force_axes = {a.force_axes!r}, aero.elements = {a.elements!r}: "
                f"quasi-steady options; aero.model = {a.model!r} needs 'wind' and 'strips'"
            )
        for key in ("added_mass", "rotational"):
            if getattr(a, key):
                raise ConfigError(f"aero.{key} = true: only for aero.model = 'quasi_steady' "
                                  f"(model is {a.model!r})")
    else:
        # the quasi-steady model has no leading-edge option: a changed one would be ignored
        d = AeroConfig()
        for key in ("leading_edge", "lesp_critical", "max_wake_age_periods"):
            if getattr(a, key) != getattr(d, key):
                raise ConfigError(f"aero.{key} = {getattr(a, key)!r}: a panel-method option; "
                                  f"aero.model = 'quasi_steady' needs the default "
                                  f"{getattr(d, key)!r}")
    return cfg


def load_config(path: str | Path | None) -> FlyerConfig:
    """Read a flyer case from TOML (``None``: the embedded Li et al. 2025 defaults).

    Parameters
    ----------
    path : str or pathlib.Path or None
        The TOML file.

    Returns
    -------
    FlyerConfig
        The validated case.
    """
    if path is None:
        return FlyerConfig().validate()
    return config_from_dict(v.read_toml(path, "case file"))


# --- geometry and kinematics ------------------------------------------------------------------
def wing_planform(semi_span: float, aspect_ratio: float) -> tuple[Planform, float]:
    """The wing planform (surface frame, x chordwise back, y span) and its root chord [m].

    Parameters
    ----------
    semi_span
        Root-to-tip length R [m].
    aspect_ratio
        ``R^2 / S`` of one wing.

    Returns
    -------
    planform : papilio.aero.vlm.Planform
        The outline [m].
    root_chord : float
        Root chord [m].
    """
    mean_chord = semi_span / aspect_ratio
    c_root = 1.5 * mean_chord

    def te(y: FloatArray) -> FloatArray:
        eta = np.asarray(y, dtype=float) / semi_span
        # small floor keeps the tip panels non-degenerate; area change < 1e-4 relative
        return c_root * np.maximum(1.0 - eta**2, 1e-3)

    return Planform(semi_span, lambda y: np.zeros_like(np.asarray(y, dtype=float)), te), c_root


def wing_surfaces(cfg: WingConfig) -> list[LiftingSurface]:
    """Right and left wing surfaces, nodes in each wing's own surface frame [m].

    The surface frame follows the lattice convention (x from the leading to the trailing
    edge, z the normal; the panel method lays its hover lumped-vortex wake along +x): it is
    the body frame turned by pi about z_b (``R_bs = diag(-1, -1, 1)``, applied by
    :meth:`FlyerKinematics.surfaces`). In body axes at zero flap the right wing lies along
    -y_b and the left along +y_b, roots ``root_offset_m`` from the hinge axis, chord from the
    leading edge at ``x_b = pivot_chord_fraction * c_root`` backwards, normals +z_b.

    Parameters
    ----------
    cfg : WingConfig
        The wing geometry.

    Returns
    -------
    list of papilio.aero.vlm.LiftingSurface
        Right wing, then left wing.
    """
    planform, c_root = wing_planform(cfg.semi_span_m, cfg.aspect_ratio)
    nodes = mesh_planform(planform, cfg.n_chord, cfg.n_span, spacing="uniform")
    x_le = cfg.pivot_chord_fraction * c_root
    right = nodes.copy()
    right[..., 0] = x_le - nodes[..., 0]  # rotation by pi about z_b: x -> -x, y -> -y
    right[..., 1] = -nodes[..., 1] - cfg.root_offset_m
    left = mirror_nodes(right, axis=1)
    # body-frame nodes -> surface frame (R_bs is its own inverse and transpose)
    return [
        LiftingSurface(right @ _R_BS, name="wing_right"),
        LiftingSurface(left @ _R_BS, name="wing_left"),
    ]


#: Surface frame -> body frame at zero flap: a half turn about z_b (see :func:`wing_surfaces`).
_R_BS = np.diag([-1.0, -1.0, 1.0])


@dataclass(frozen=True)
class FlyerKinematics:
    """Prescribed motion of the flyer: flapping from the drive, pitch law, constant speed.

    Attributes
    ----------
    mechanism
        The drive whose rocker angle is the right wing's flapping angle.
    crank_hz
        Crank (= flapping) rate [rev/s].
    speed
        Flight speed [m/s] along +x of the inertial frame.
    pitch_mean, pitch_amplitude
        ``theta_0`` and ``theta_a`` of the pitch law [rad].
    flap_scale
        Factor on the rocker motion about its mid-stroke angle (1: the drive as built).
    pitch_rate_in_velocity
        Whether the pitch rate enters the wings' angular velocity.
    heave_amplitude
        ``h`` of the vertical displacement ``|h sin(pi t / T)|`` of the centre of mass [m].
    time_step
        The run's step [s] (None: none). :meth:`evaluate` takes a time within 1e-9 steps of
        a multiple ``k dt`` as exactly ``k dt``, so that the step loop's summed time gives the
        samples of ``t_k = k dt``. It matters at the corners of the ``|sin|`` laws (every
        ``T/2`` for the pitch, ``T`` for the heave), where the rate jumps: the side a sample
        takes there follows the rounding of ``sin(w k dt)``, and a different rounding moves
        the period mean by up to 2% (seen on the lift at 4-10 Hz with 120 steps per cycle).
    """

    mechanism: CrankRocker
    crank_hz: float
    speed: float
    pitch_mean: float
    pitch_amplitude: float
    flap_scale: float = 1.0
    pitch_rate_in_velocity: bool = True
    heave_amplitude: float = 0.0
    time_step: float | None = None
    _crank_phase: float = field(init=False, repr=False, default=0.0)

    @property
    def period(self) -> float:
        """Flapping period [s]."""
        return 1.0 / self.crank_hz

    def _theta0(self) -> float:
        lo, hi = self.mechanism.limit_angles()
        mid = 0.5 * (lo + hi)
        th = np.linspace(0.0, 2.0 * np.pi, 4097)
        phi = self.mechanism.rocker_angle(th) - mid
        k = np.flatnonzero((phi[:-1] < 0.0) & (phi[1:] >= 0.0))[0]
        return float(th[k] - phi[k] * (th[k + 1] - th[k]) / (phi[k + 1] - phi[k]))

    def __post_init__(self) -> None:
        object.__setattr__(self, "_crank_phase", self._theta0())

    def _on_grid(self, t: float) -> float:
        """``t``, or the multiple ``k dt`` of :attr:`time_step` within 1e-9 steps of it."""
        if self.time_step:
            k = round(t / self.time_step)
            if abs(t - k * self.time_step) <= 1e-9 * self.time_step:
                return k * self.time_step
        return t

    def flap_state(self, t: float) -> tuple[float, float, float]:
        """The right wing's flapping angle, rate and acceleration.

        Parameters
        ----------
        t
            Time [s].

        Returns
        -------
        tuple of float
            Angle [rad], rate [rad/s], acceleration [rad/s^2].
        """
        t = self._on_grid(t)
        omega = 2.0 * np.pi * self.crank_hz
        theta = self._crank_phase + omega * t
        m = self.mechanism.motion(np.array([theta]), omega)
        lo, hi = self.mechanism.limit_angles()
        mid = 0.5 * (lo + hi)
        phi = mid + self.flap_scale * (float(m.phi[0]) - mid)
        return phi, self.flap_scale * float(m.phi_dot[0]), self.flap_scale * float(m.phi_ddot[0])

    def flap(self, t: float) -> tuple[float, float]:
        """The right wing's flapping angle and rate.

        Parameters
        ----------
        t
            Time [s].

        Returns
        -------
        tuple of float
            Angle [rad], rate [rad/s].
        """
        phi, phi_dot, _ = self.flap_state(t)
        return phi, phi_dot

    def pitch(self, t: float) -> tuple[float, float]:
        """The body pitch (nose up) and its rate.

        Parameters
        ----------
        t
            Time [s].

        Returns
        -------
        tuple of float
            Pitch [rad], rate [rad/s].
        """
        return _abs_sine(self.pitch_amplitude, 2.0 * np.pi / self.period, self._on_grid(t),
                         self.pitch_mean)[:2]

    def heave(self, t: float) -> tuple[float, float]:
        """The height of the centre of mass and its vertical speed.

        Parameters
        ----------
        t
            Time [s].

        Returns
        -------
        tuple of float
            Height [m], speed [m/s].
        """
        return _abs_sine(self.heave_amplitude, np.pi / self.period, self._on_grid(t))[:2]

    def evaluate(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(q, qd, qdd)`` (7,) of :class:`~papilio.simulate.flyer_system.FlyerSystem` at ``t``.

        The body pitch ``theta`` is ``phi_2 = -theta`` (y to the left). Without
        ``pitch_rate_in_velocity`` the pitch rate and acceleration are reported as zero (the
        attitude follows the law, the wings do not see its rate). The accelerations of the
        ``|sin|`` laws are those between their corners.

        Parameters
        ----------
        t
            Time [s].

        Returns
        -------
        tuple of numpy.ndarray
            ``(q, qd, qdd)``, each (7,) [m, rad and their rates].
        """
        t = self._on_grid(t)
        phi, phi_dot, phi_ddot = self.flap_state(t)
        th, th_dot, th_ddot = _abs_sine(self.pitch_amplitude, 2.0 * np.pi / self.period, t,
                                        self.pitch_mean)
        if not self.pitch_rate_in_velocity:
            th_dot = th_ddot = 0.0
        z, z_dot, z_ddot = _abs_sine(self.heave_amplitude, np.pi / self.period, t)
        q = np.array([self.speed * t, 0.0, z, 0.0, -th, 0.0, phi])
        qd = np.array([self.speed, 0.0, z_dot, 0.0, -th_dot, 0.0, phi_dot])
        qdd = np.array([0.0, 0.0, z_ddot, 0.0, -th_ddot, 0.0, phi_ddot])
        return q, qd, qdd

    def surfaces(self, t: float) -> list[SurfaceKinematics]:
        """Kinematics of the right and left wings (inertial frame).

        Parameters
        ----------
        t
            Time [s].

        Returns
        -------
        list of SurfaceKinematics
            Right wing, left wing (the order of :func:`wing_surfaces`).
        """
        q, qd, _ = self.evaluate(t)
        states = flyer_system().body_states(q, qd)
        return [SurfaceKinematics(states[b].position, states[b].rotation, states[b].velocity,
                                  states[b].angular_velocity) for b in WING_BODIES]


def _abs_sine(amplitude: float, w: float, t: float, mean: float = 0.0
              ) -> tuple[float, float, float]:
    """``mean + |a sin(w t)|``, its rate and its acceleration (between the corners)."""
    s = np.sin(w * t)
    sign = np.sign(amplitude * s)
    return (mean + abs(amplitude * s), amplitude * w * np.cos(w * t) * sign,
            -amplitude * w * w * s * sign)


def flyer_system() -> FlyerSystem:
    """The flyer's multibody system.

    Returns
    -------
    FlyerSystem
        The prototype's mass, the assumed inertia :data:`FLYER_INERTIA_KG_M2`, massless
        wings whose surface frame is the lattice's (:func:`wing_surfaces`).
    """
    from papilio.simulate.flyer_system import FlyerSystem

    return FlyerSystem(FLYER_MASS_KG, np.diag(FLYER_INERTIA_KG_M2), GRAVITY, _R_BS)


def flyer_kinematics(cfg: FlyerConfig) -> FlyerKinematics:
    """The prescribed motion of a validated case.

    Parameters
    ----------
    cfg : FlyerConfig
        The case.

    Returns
    -------
    FlyerKinematics
        The motion.
    """
    return FlyerKinematics(
        mechanism=CrankRocker.from_mm(cfg.mechanism.lengths_mm),
        crank_hz=cfg.mechanism.crank_hz,
        speed=cfg.flight.speed_m_s,
        pitch_mean=np.radians(cfg.flight.pitch_mean_deg),
        pitch_amplitude=np.radians(cfg.flight.pitch_amplitude_deg),
        flap_scale=cfg.flight.flap_scale,
        pitch_rate_in_velocity=cfg.flight.pitch_rate_in_velocity,
        heave_amplitude=cfg.flight.heave_amplitude_m,
        time_step=(1.0 / cfg.mechanism.crank_hz) / cfg.run.steps_per_cycle,
    )


def make_aero_model(*args: Any, **kwargs: Any):  # noqa: ANN201 - an AerodynamicModel
    """:func:`papilio.simulate.aero_setup.make_aero_model` (imported when first used).

    Returns
    -------
    AerodynamicModel
        What that factory returns for the same arguments.
    """
    from papilio.simulate.aero_setup import make_aero_model as factory

    return factory(*args, **kwargs)


def flyer_aero_model(cfg: FlyerConfig, mirror: bool = False):  # noqa: ANN201 - an AerodynamicModel
    """The case's aerodynamics model on the two wings, in still air.

    Parameters
    ----------
    cfg
        A validated case.
    mirror
        The panel method computes the right wing and reflects it in the symmetry plane
        (world y = 0) for the left (:mod:`papilio.aero.vlm.mirror`): for a flyer whose body
        stays in that plane (prescribed motion; symmetric flapping is the only kind). Should
        the wings stop being mirror images, the model computes both from then on.

    Returns
    -------
    AerodynamicModel
        Surfaces right wing, left wing; not started.
    """
    opts: dict[str, Any] = {}
    if cfg.aero.model == "quasi_steady":
        opts = {"added_mass": cfg.aero.added_mass, "rotational": cfg.aero.rotational,
                "pivot_chord_fraction": cfg.wing.pivot_chord_fraction,
                "force_axes": cfg.aero.force_axes, "elements": cfg.aero.elements}
    elif cfg.aero.model == "vlm":
        opts = {"leading_edge": cfg.aero.leading_edge, "lesp_critical": cfg.aero.lesp_critical}
        if mirror:  # surfaces (right, left): the left the image of the right across y = 0
            opts.update(mirror=[(1, 0)], mirror_axis=1, mirror_strict=False)
    age = cfg.aero.max_wake_age_periods
    return make_aero_model(cfg.aero.model, wing_surfaces(cfg.wing), cfg.flight.density_kg_m3,
                           np.zeros(3), wake=cfg.aero.wake, options=opts, key="aero.model",
                           max_wake_age=None if age is None else age / cfg.mechanism.crank_hz)


def flyer_limits() -> DivergenceLimits:
    """The flyer's divergence limits.

    Returns
    -------
    DivergenceLimits
        The force bound per wing (:data:`~papilio.simulate.loop.FORCE_BOUND_WEIGHTS`
        weights), no bound on the path.
    """
    from papilio.simulate.loop import DivergenceLimits, weight_force_bound

    bound, note = weight_force_bound(FLYER_MASS_KG * GRAVITY)
    return DivergenceLimits(max_displacement=math.inf, max_attitude=math.inf,
                            max_surface_force=bound, max_surface_force_note=note)


def flyer_loop(
    cfg: FlyerConfig | None = None,
    *,
    free: Sequence[int] = (),
    extra_forces: Sequence[Callable[[FloatArray, FloatArray], FloatArray]] = (),
    limits: DivergenceLimits | None = None,
    integrator: str = "ab2",
) -> StepLoop:
    """The step loop of a flyer case, not started (call ``start(0.0)`` then ``run(n)``).

    Parameters
    ----------
    cfg
        The case (default: Li et al. 2025's).
    free
        Coordinates of :class:`~papilio.simulate.flyer_system.FlyerSystem` left free (e.g.
        ``range(6)``: the whole body, for attitude control); the others follow
        :class:`FlyerKinematics`. The flap (6) must stay prescribed.
    extra_forces
        Generalized forces ``f(q, qd) -> (7,)`` besides the aerodynamic one (e.g. a
        controller's torques, :meth:`FlyerSystem.generalized_force` of a wrench on
        ``"thorax"``).
    limits
        Divergence limits (default :func:`flyer_limits`).
    integrator
        ``"ab2"``, ``"heun"`` or ``"rk4"`` (free coordinates only).

    Returns
    -------
    StepLoop
        The loop on :func:`flyer_system`, its step ``T / run.steps_per_cycle``.
    """
    from papilio.dynamics import Partition
    from papilio.simulate.coupling import AeroCoupling
    from papilio.simulate.loop import StepLoop

    cfg = (cfg or FlyerConfig()).validate()
    kin = flyer_kinematics(cfg)
    system = flyer_system()
    # a body that is not free stays in the symmetry plane: the panel method mirrors one wing
    aero = flyer_aero_model(cfg, mirror=not tuple(free))
    coupling = AeroCoupling(system, aero, surfaces=WING_BODIES)
    return StepLoop(system, coupling, kin, Partition.from_free(system.n, tuple(free)),
                    kin.period / cfg.run.steps_per_cycle, extra_forces=extra_forces,
                    integrator=integrator, limits=limits or flyer_limits())


@dataclass(frozen=True)
class FlyerResult:
    """Force history and cycle means.

    Attributes
    ----------
    time
        ``(n,)`` times [s] of the averaged period.
    lift, thrust
        ``(n,)`` total vertical (+z_I) and forward (+x_I) aerodynamic force [N], both wings.
    mean_lift, mean_thrust
        Their means over the period [N].
    weight
        Li et al. 2025's prototype weight 20.6 g * g [N].
    aero
        Name of the model used.
    leading_edge
        The panel method's leading-edge model (None for the quasi-steady model).
    """

    time: FloatArray
    lift: FloatArray
    thrust: FloatArray
    mean_lift: float
    mean_thrust: float
    weight: float
    aero: str
    leading_edge: str | None = None

    def summary(self) -> dict[str, float | str]:
        """JSON-friendly summary.

        Returns
        -------
        dict
            Mean lift and thrust [N], lift over weight, model and settings (the
            ``leading_edge`` model with the panel method).
        """
        out: dict[str, float | str] = {"aero": self.aero}
        if self.leading_edge is not None:
            out["leading_edge"] = self.leading_edge
        out.update({
            "mean_lift_N": self.mean_lift,
            "mean_thrust_N": self.mean_thrust,
            "weight_N": self.weight,
            "lift_to_weight": self.mean_lift / self.weight,
        })
        return out


def simulate_flyer(cfg: FlyerConfig | None = None) -> FlyerResult:
    """Run the prescribed flyer motion through the chosen aerodynamics model.

    The first ``cycles - averaged_cycles`` periods are a run-in (for the panel method's wake);
    the last ``averaged_cycles`` periods' samples (``steps_per_cycle`` each, endpoint excluded)
    give the means.

    Parameters
    ----------
    cfg : FlyerConfig, optional
        The case (default: Li et al. 2025's).

    Returns
    -------
    FlyerResult
        Time histories and means.

    Raises
    ------
    ConfigError
        For an invalid case.
    DivergenceError
        If the model returns, for either wing, a non-finite force or one larger in magnitude
        than :data:`~papilio.simulate.loop.FORCE_BOUND_WEIGHTS` (1000) prototype weights
        (about 202 N); the message names the time [s], the wing and the force.
    """
    cfg = (cfg or FlyerConfig()).validate()
    n = cfg.run.steps_per_cycle
    n_total = n * cfg.run.cycles
    loop = flyer_loop(cfg)
    try:
        loop.start(0.0)
        loop.run(n_total)
    except DivergenceError as err:
        cycle = min(loop.n_steps // n, cfg.run.cycles - 1) + 1
        raise DivergenceError(f"flyer ({cfg.aero.model}), cycle {cycle}: {err}",
                              time=err.time) from err
    kept = slice(n_total - n * cfg.run.averaged_cycles, n_total)
    force = np.array([r.force for r in loop.records[kept]])
    time = np.array([r.t for r in loop.records[kept]])
    lift, thrust = force[:, 2], force[:, 0]
    return FlyerResult(
        time=time,
        lift=lift,
        thrust=thrust,
        mean_lift=float(np.mean(lift)),
        mean_thrust=float(np.mean(thrust)),
        weight=FLYER_MASS_KG * GRAVITY,
        aero=cfg.aero.model,
        leading_edge=cfg.aero.leading_edge if cfg.aero.model == "vlm" else None,
    )


# --- lift sensitivity (Li et al. 2025 §4.5) ------------------------------------------------------
@dataclass(frozen=True)
class LiftSensitivity:
    """Mean lift and sensitivity factor ``S = (dy/y)/(dx/x)`` along three parameters.

    Attributes
    ----------
    parameters
        Name -> ``(n,)`` parameter values (frequency [Hz], flapping amplitude [deg], pitch
        amplitude [deg]).
    lift
        Name -> ``(n,)`` mean lift [N].
    factor
        Name -> ``(n,)`` sensitivity factor (central differences on the grid).
    """

    parameters: dict[str, FloatArray]
    lift: dict[str, FloatArray]
    factor: dict[str, FloatArray]


#: The three parameters of Li et al. 2025 §4.5 and their ranges.
SENSITIVITY_RANGES: dict[str, tuple[float, float]] = {
    "frequency_hz": (2.0, 10.0),
    "flapping_amplitude_deg": (75.0, 130.0),
    "pitch_amplitude_deg": (30.0, 90.0),
}


def sensitivity_base(cfg: FlyerConfig | None = None) -> FlyerConfig:
    """The base case of the lift sensitivity.

    Parameters
    ----------
    cfg
        The case (default Li et al. 2025's).

    Returns
    -------
    FlyerConfig
        ``cfg`` with the quasi-steady model (the panel method's leading-edge options at their
        defaults) and one cycle, validated.
    """
    given = cfg or FlyerConfig()
    d = AeroConfig()
    aero = replace(given.aero, model="quasi_steady", leading_edge=d.leading_edge,
                   lesp_critical=d.lesp_critical)
    return replace(given, aero=aero, run=replace(given.run, cycles=1, averaged_cycles=1)).validate()


def sensitivity_grid(n_points: int = 9) -> dict[str, FloatArray]:
    """The parameter values of the study.

    Parameters
    ----------
    n_points
        Points per parameter (>= 3), evenly spaced over :data:`SENSITIVITY_RANGES`.

    Returns
    -------
    dict of str to numpy.ndarray
        Parameter name -> ``(n_points,)`` values.
    """
    if isinstance(n_points, bool) or not isinstance(n_points, int) or n_points < 3:
        raise ConfigError(f"n_points = {n_points!r}: must be an integer >= 3")
    return {name: np.linspace(lo, hi, n_points) for name, (lo, hi) in SENSITIVITY_RANGES.items()}


def sensitivity_point(base: FlyerConfig, name: str, value: float) -> FlyerConfig:
    """The case of one point: ``base`` with parameter ``name`` set to ``value``.

    The frequency is the crank rate [Hz]; the flapping amplitude [deg] scales the drive's
    rocker motion about its mid-stroke angle (stroke shape and mean kept); the pitch
    amplitude [deg] is ``theta_a``. The point's result is ``simulate_flyer(case).mean_lift``.

    Parameters
    ----------
    base
        The base case (:func:`sensitivity_base`).
    name
        A key of :data:`SENSITIVITY_RANGES`.
    value
        The parameter's value [Hz or deg].

    Returns
    -------
    FlyerConfig
        The point's case.
    """
    if name == "frequency_hz":
        return replace(base, mechanism=replace(base.mechanism, crank_hz=float(value)))
    if name == "flapping_amplitude_deg":
        swing0 = np.degrees(CrankRocker.from_mm(base.mechanism.lengths_mm).swing())
        return replace(base, flight=replace(base.flight, flap_scale=float(value / swing0)))
    if name == "pitch_amplitude_deg":
        return replace(base, flight=replace(base.flight, pitch_amplitude_deg=float(value)))
    raise ConfigError(f"parameter {name!r}: must be one of {sorted(SENSITIVITY_RANGES)}")


def sensitivity_factors(parameters: Mapping[str, FloatArray],
                        lift: Mapping[str, FloatArray]) -> LiftSensitivity:
    """The sensitivity factors ``S = (dy/y)/(dx/x)`` from the points' mean lifts.

    Central differences of the mean lift on each grid (one-sided at the ends). The study
    itself (one :func:`simulate_flyer` per :func:`sensitivity_point`) runs on the study
    runner: :func:`papilio.studies.flyer_sensitivity.lift_sensitivity`.

    Parameters
    ----------
    parameters
        Name -> ``(n,)`` parameter values.
    lift
        Name -> ``(n,)`` mean lift [N] at those values.

    Returns
    -------
    LiftSensitivity
        The values, lifts and factors.
    """
    xs = {k: np.asarray(x, dtype=float) for k, x in parameters.items()}
    ys = {k: np.asarray(lift[k], dtype=float) for k in xs}
    return LiftSensitivity(xs, ys, {k: np.gradient(ys[k], xs[k]) * xs[k] / ys[k] for k in xs})


def plot_lift_sensitivity(sens: LiftSensitivity, path: str | Path) -> Path:
    """Figure: sensitivity factor and mean lift vs normalized parameter (PNG).

    Parameters
    ----------
    sens
        The study.
    path
        Output file [PNG].

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from papilio.viz.canvas import agg_figure, save_png

    fig = agg_figure((11, 4.5))
    ax1, ax2 = fig.subplots(1, 2)
    for name, xs in sens.parameters.items():
        xn = (xs - xs[0]) / (xs[-1] - xs[0])
        label = f"{name} [{xs[0]:g}, {xs[-1]:g}]"
        ax1.plot(xn, sens.factor[name], "o-", label=label)
        ax2.plot(xn, sens.lift[name], "o-", label=label)
    ax1.set_xlabel("normalized parameter")
    ax1.set_ylabel("sensitivity factor S = (dy/y)/(dx/x)")
    ax2.set_xlabel("normalized parameter")
    ax2.set_ylabel("mean lift [N] (quasi-steady)")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return save_png(fig, path, dpi=120)


def plot_forces(result: FlyerResult, path: str | Path) -> Path:
    """Figure: lift and thrust over the averaged period (PNG).

    Parameters
    ----------
    result
        The run.
    path
        Output file [PNG].

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from papilio.viz.canvas import agg_figure, save_png

    fig = agg_figure((7, 4))
    ax = fig.subplots()
    tn = (result.time - result.time[0]) / (result.time[-1] - result.time[0] + (
        result.time[1] - result.time[0]))
    ax.plot(tn, result.lift, label=f"lift (mean {result.mean_lift:.3f} N)")
    ax.plot(tn, result.thrust, label=f"thrust (mean {result.mean_thrust:.3f} N)")
    ax.axhline(result.weight, color="k", ls="--", lw=0.8, label=f"weight {result.weight:.3f} N")
    ax.set_xlabel("t / T")
    ax.set_ylabel("force [N]")
    ax.set_title(f"flyer, {result.aero}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return save_png(fig, path, dpi=120)


def config_to_dict(cfg: FlyerConfig) -> dict[str, Any]:
    """The case as nested dictionaries (TOML layout).

    Parameters
    ----------
    cfg : FlyerConfig
        The case.

    Returns
    -------
    dict
        ``{section: {key: value}}``; keys whose value is ``None`` (TOML has no null: the key
        left out means the default) are omitted.
    """
    d = asdict(cfg)
    d["mechanism"]["lengths_mm"] = list(d["mechanism"]["lengths_mm"])
    return {s: ({k: v for k, v in t.items() if v is not None} if isinstance(t, dict) else t)
            for s, t in d.items()}
