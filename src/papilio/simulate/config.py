"""The validated case: typed configuration of one run (what :mod:`papilio.io.case` parses).

The simulation (:mod:`papilio.simulate`) takes a :class:`Case`; the case-file parser
(:func:`papilio.io.case.load_case`) builds one from TOML. The types live here, beside their
consumer, so that the imports run one way: ``papilio.io.case`` imports ``papilio.simulate``,
never the reverse.

:func:`case_tree` gives the whole validated case as plain data (every field, floats exact);
checkpoints (:mod:`papilio.simulate.checkpoint`) and ``results.nc`` (its ``case`` attribute)
keep it, so a resume with another case can be refused naming the key that differs.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from papilio import air
from papilio.aero.ibm.config import NavierStokesConfig
from papilio.aero.vlm.leading_edge import DEFAULT_LESP_CRITICAL
from papilio.errors import ConfigError
from papilio.kinematics import FeiYangKinematics, FourierJointKinematics
from papilio.morphology import Butterfly
from papilio.simulate.motion import ThoraxTrajectory

#: Most flaps of one run (``time.flaps``, ``--flaps``; see :mod:`papilio.simulate.limits`).
MAX_FLAPS = 10_000


@dataclass(frozen=True)
class FlowConfig:
    """Air and gravity.

    Attributes
    ----------
    speed
        Wind-tunnel speed ``u0`` [m/s]; the air moves along ``+x`` (lab).
    density
        [kg/m^3].
    kinematic_viscosity
        [m^2/s] (for Re only).
    gravity
        [m/s^2], along ``-y`` (lab).
    """

    speed: float = 0.0
    density: float = air.DENSITY_KG_M3
    kinematic_viscosity: float = air.KINEMATIC_VISCOSITY_M2_S
    gravity: float = air.STANDARD_GRAVITY_M_S2


#: Leading-edge model of the vortex lattice when a case names none: the pressure integration
#: of Senda et al. (2012) and Smith et al. (1996), whose smoke-wire pictures and force
#: measurements show attached flow without a suction peak. The table in docs/aerodynamics.md
#: ("Evidence for the leading-edge model") compares the four models with the papers.
DEFAULT_CASE_LEADING_EDGE = "normal"


@dataclass(frozen=True)
class AeroConfig:
    """Aerodynamics model choice and mesh.

    Attributes
    ----------
    model
        ``"vlm"``, ``"quasi_steady"``, ``"navier_stokes"`` or ``"none"``.
    wake
        ``"free"``, ``"rigid"`` or ``"none"`` (vortex lattice).
    n_chord, n_span
        Panels per wing.
    max_wake_age_periods
        Wake kept this many flapping periods (None: all).
    tip_chord_fraction
        Chord given to the collapsed wing tip (fraction of the largest chord).
    added_mass, rotational
        Quasi-steady options.
    added_mass_stabilization
        Stabilize the free coordinates against the vortex lattice's added mass
        (:mod:`papilio.simulate.added_mass`); used with ``model = "vlm"`` only.
    wake_eddy_viscosity_factor
        Eddy-viscosity factor delta of the free wake's vortex cores (vortex lattice): the
        squared core radius grows as ``4 alpha delta nu t`` with ``nu`` the air's kinematic
        viscosity (see :class:`papilio.aero.vlm.VortexLatticeModel`, ``core_growth``).
    navier_stokes
        Box and solver options of ``model = "navier_stokes"``
        (:class:`papilio.aero.ibm.config.NavierStokesConfig`; None for the other models).
    wake_solver, wake_tree_tolerance
        How the older wake rows' velocities are summed (``"auto"``, ``"direct"`` or
        ``"tree"``) and the tree code's target relative accuracy (vortex lattice; see
        :class:`papilio.aero.vlm.VortexLatticeModel`).
    leading_edge
        Leading-edge force model of the vortex lattice (:mod:`papilio.aero.vlm.leading_edge`):
        ``"attached"``, ``"normal"`` (the case default, chosen from the evidence in
        docs/aerodynamics.md), ``"separated"``, ``"lesp"`` or ``"shedding"`` (leading-edge
        vortex sheets shed where the LESP exceeds ``lesp_critical``, with the ``"lesp"`` loads:
        :mod:`papilio.aero.vlm.leading_edge_shedding`).
    lesp_critical
        Critical leading-edge suction parameter of ``leading_edge = "lesp"`` and
        ``"shedding"``.
    wake_core_radius
        Core radius [m] of newly shed wake filaments (vortex lattice); None: the thickness of
        the wing's boundary layers at the trailing edge,
        :func:`papilio.simulate.aero_setup.boundary_layer_core_radius`.
    symmetry
        Mirror symmetry of the vortex lattice (:mod:`papilio.aero.vlm.mirror`): ``"auto"``
        (default: used where the flight is mirror-symmetric by construction,
        :func:`papilio.simulate.runs.mirror_symmetric`), ``"mirror"`` (always; a step whose
        wings are not mirror images stops the run with a ConfigError) or ``"none"``.
    wake_precision
        Arithmetic of the free wake's convection velocities (vortex lattice): ``"double"``
        (default) or ``"mixed"`` (float32 per-segment arithmetic, 1.25-1.3x faster per flap
        on Intel, 1.5x on Zen 5; the prescribed B case uses it); see ``wake_precision`` of
        :class:`papilio.aero.vlm.VortexLatticeModel` and docs/performance.md for the load
        differences it makes).
    intersections
        What a vortex-lattice run does when two wings (or a wing and a body) pass through
        each other: ``"warn"`` (one warning with the time and depth, default), ``"error"``
        (stop with a ConfigError before the run; with passive wings, whose flown coordinates
        are checked flap by flap, with a DivergenceError that keeps the results) or
        ``"ignore"``. Other models are not checked: their loads do not depend on the wings
        seeing each other.
    """

    model: str = "vlm"
    wake: str = "rigid"
    n_chord: int = 4
    n_span: int = 8
    max_wake_age_periods: float | None = None
    tip_chord_fraction: float = 0.02
    added_mass: bool = False
    rotational: bool = False
    added_mass_stabilization: bool = True
    wake_eddy_viscosity_factor: float = 10.0
    #: ``model = "navier_stokes"``: box and time-step options (None otherwise).
    navier_stokes: NavierStokesConfig | None = None
    wake_solver: str = "auto"
    wake_tree_tolerance: float = 1e-4
    leading_edge: str = DEFAULT_CASE_LEADING_EDGE
    lesp_critical: float = DEFAULT_LESP_CRITICAL
    wake_core_radius: float | None = None
    intersections: str = "warn"
    symmetry: str = "auto"
    wake_precision: str = "double"


@dataclass(frozen=True)
class TimeConfig:
    """Time stepping.

    Attributes
    ----------
    flaps
        Number of simulated flaps (free flight: after the release).
    steps_per_flap
        Steps per flapping period (``dt = T / steps_per_flap``).
    integrator
        Time integrator of the free coordinates: ``"ab2"`` (second-order Adams-Bashforth,
        Yokoyama et al. 2013), ``"heun"`` or ``"rk4"``.
    """

    flaps: int = 3
    steps_per_flap: int = 100
    integrator: str = "ab2"


@dataclass(frozen=True)
class FreeFlightConfig:
    """Free-flight options.

    Attributes
    ----------
    prescribed_flaps
        Prescribed flaps before the release (the steady periodic state of Yokoyama et al. 2013 Sec.
        IV).
    max_displacement
        Divergence limit [m] of the thorax COM's distance from its position at the release.
    max_attitude
        Divergence limit [rad] of ``|phi_t|``.
    initial_state
        A saved state (:class:`papilio.simulate.SimulationState` ``.npz``, e.g. a periodic
        orbit written by ``papilio trim``) the free flight starts from instead of the
        prescribed lead-in; absolute path (the case file gives it relative to itself). It
        must have been saved for this case (same identity; the lead-in it ran counts as
        done) at the end of a whole flap.
    release_phase
        Phase of the flap, as a fraction of the period in ``[0, 1)``, at which the thorax is
        released: the lead-in starts at ``t = (release_phase - prescribed_flaps) T`` and the
        release is at ``t = release_phase T`` (0: the start of a downstroke, as Yokoyama et al.
        2013 Sec. IV do; they note that the trajectory depends on it). The free flaps are
        counted from the release.
    longitudinal
        Free only the longitudinal thorax coordinates (x_t, y_t and the pitch phi_t2); z_t,
        roll and yaw stay on their prescribed values (zero for a symmetric stroke). For a
        symmetric flight this is the 15-DOF flight without its one singularity: the thorax
        attitude's 1-2-3 Euler angles (Yokoyama et al. 2013) are singular at a pitch of
        +-90 deg, where roll and yaw become one rotation; a free flight that pitches through
        it has round-off roll and yaw amplified there by orders of magnitude, and a flight
        that tumbles through 270 deg diverged (docs/aerodynamics.md).
    """

    prescribed_flaps: int = 2
    max_displacement: float = 0.5
    max_attitude: float = 2.0 * math.pi
    initial_state: str | None = None
    release_phase: float = 0.0
    longitudinal: bool = False


#: ``wings.feathering`` values.
FEATHERING_MODES: tuple[str, ...] = ("prescribed", "passive")


@dataclass(frozen=True)
class WingsConfig:
    """How the wings' feathering angle moves (``[wings]``).

    ``"prescribed"`` (default): the feathering angle ``theta`` follows the kinematics like
    every joint. ``"passive"`` (Senda et al. 2012, Sec. 5.4): ``theta`` of each wing is a
    free coordinate driven by a torsion spring and damper at the wing root towards the
    kinematics' ``theta_d(t)`` -- Senda et al. 2012 "partially modified [the controller] by
    using PD-control so as to express the modeled passive torsion":
    ``tau = -k (theta - theta_d) - c (theta_dot - theta_d_dot)``, ``c = 2 zeta sqrt(k I)``
    with ``I`` the wing's moment of inertia about its feathering axis ``j_w`` at the joint
    (:func:`papilio.simulate.feathering.feathering_inertia`).

    Attributes
    ----------
    feathering
        ``"prescribed"`` or ``"passive"``.
    torsion_stiffness
        ``k`` [N m/rad]; Senda et al. 2012 measured 8.0e-4 on living butterflies.
    torsion_damping_ratio
        ``zeta`` (Senda et al. 2012 assume about 0.7).
    """

    feathering: str = "prescribed"
    torsion_stiffness: float = 8.0e-4
    torsion_damping_ratio: float = 0.7

    @property
    def passive(self) -> bool:
        """Whether the feathering is a free coordinate."""
        return self.feathering == "passive"


@dataclass(frozen=True)
class PerturbationConfig:
    """A perturbation added to the initial state of a free flight (``[perturbation]``).

    Applied at the release (the start of the free flight, after the prescribed lead-in; at
    the start when there is none), in the lab axes (x downstream, y up) of Yokoyama et al. 2013's
    coordinates: ``y_t += y``, ``theta_t += theta_t``, ``xdot_t += xdot``,
    ``ydot_t += ydot``, ``thetadot_t += thetadot_t``. For stability studies (Senda et al. 2012
    Fig. 11: flights from the same small perturbation) and for the controller tests.

    Attributes
    ----------
    y
        Vertical displacement of the thorax COM [m].
    theta_t
        Thorax pitch [rad], nose-up positive.
    xdot, ydot
        Thorax COM velocity [m/s], lab x (downstream) and y (up).
    thetadot_t
        Pitch rate [rad/s].
    """

    y: float = 0.0
    theta_t: float = 0.0
    xdot: float = 0.0
    ydot: float = 0.0
    thetadot_t: float = 0.0

    @property
    def is_zero(self) -> bool:
        """Whether every component is 0 (nothing to add)."""
        return not any((self.y, self.theta_t, self.xdot, self.ydot, self.thetadot_t))

    def deltas(self, n: int = 15) -> tuple[np.ndarray, np.ndarray]:
        """``(delta_q, delta_qd)`` (n,), Yokoyama et al. 2013's coordinates (y_t: 1, theta_t: 4).

        Parameters
        ----------
        n : int
            Number of generalized coordinates (15, in the order of Yokoyama et al. 2013).

        Returns
        -------
        delta_q : numpy.ndarray
            (n,) position perturbation [m, rad].
        delta_qd : numpy.ndarray
            (n,) velocity perturbation [m/s, rad/s].
        """
        dq, dqd = np.zeros(n), np.zeros(n)
        dq[1], dq[4] = self.y, self.theta_t
        dqd[0], dqd[1], dqd[4] = self.xdot, self.ydot, self.thetadot_t
        return dq, dqd


@dataclass(frozen=True)
class ControlConfig:
    """A sampled-data feedback law of a free flight (``[control]``; :mod:`papilio.control`).

    Attributes
    ----------
    law
        ``"none"`` or ``"lqr"`` (Senda et al. 2012 §6, :mod:`papilio.control.lqr`).
    gains
        The gains file (resolved against the case file's folder); ``""`` without a law.
    gains_sha256
        Digest of the gains file's contents when the case was loaded (in the case identity:
        a checkpoint of a flight with other gains is refused).
    inputs
        Design: the input set of ``papilio control`` (``"all"``, ``"abdomen"``, ``"wings"``).
    state_scales
        Design: ``(name, scale)`` Bryson scales overriding the defaults (Q).
    input_scale
        Design: Bryson scale of each input [rad] (R).
    max_input
        Design: saturation of each ``|delta u|`` [rad].
    """

    law: str = "none"
    gains: str = ""
    gains_sha256: str = ""
    inputs: str = "all"
    state_scales: tuple[tuple[str, float], ...] = ()
    input_scale: float = 0.05
    max_input: float = 0.2


#: ``control.law`` values.
CONTROL_LAWS: tuple[str, ...] = ("none", "lqr")
#: ``control.inputs`` values (see :data:`papilio.control.lqr.INPUT_SETS`).
CONTROL_INPUTS: tuple[str, ...] = ("all", "abdomen", "wings")


@dataclass(frozen=True)
class Case:
    """A validated case.

    Attributes
    ----------
    name, description
        Labels.
    mode
        One of :data:`MODES`.
    preset
        Preset name or ``""``.
    butterfly
        The animal.
    kinematics
        Joint kinematics.
    flow
        Air and gravity.
    thorax
        Prescribed thorax trajectory (lab frame).
    thorax_law
        The ``thorax.trajectory`` value.
    initial_velocity
        Thorax COM velocity ``(v_x, v_y)`` [m/s] at the start of an attitude-prescribed run
        (None: the trajectory's).
    aerodynamics
        Aerodynamics choice.
    time
        Stepping.
    free_flight
        Free-flight options.
    wings
        Feathering: prescribed or passive (:class:`WingsConfig`).
    perturbation
        Added to the initial free state (:class:`PerturbationConfig`).
    control
        Feedback law of a free flight (:class:`ControlConfig`).
    record_every
        ``results.nc`` keeps every n-th step (and the last); the summary is computed from
        every step.
    checkpoint_every_flaps
        ``papilio run`` saves ``DIR/checkpoint.npz`` every this many flaps (lead-in flaps of
        a free flight count; 0: no checkpoints).
    vtk_every_steps
        ``papilio run`` writes VTK frames of the wings, wake and body every this many steps
        when the aerodynamics is the vortex lattice (0: none).
    source
        File the case came from ("" if built in memory).
    """

    name: str
    description: str
    mode: str
    preset: str
    butterfly: Butterfly
    kinematics: FourierJointKinematics | FeiYangKinematics
    flow: FlowConfig
    thorax: ThoraxTrajectory
    thorax_law: str
    initial_velocity: tuple[float, float] | None
    aerodynamics: AeroConfig
    time: TimeConfig
    free_flight: FreeFlightConfig
    perturbation: PerturbationConfig = PerturbationConfig()
    wings: WingsConfig = WingsConfig()
    control: ControlConfig = ControlConfig()
    record_every: int = 1
    source: str = ""
    checkpoint_every_flaps: int = 1
    vtk_every_steps: int = 5

    @property
    def period(self) -> float:
        """Flapping period ``T`` [s]."""
        return float(self.kinematics.period)

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return self.period / self.time.steps_per_flap

    def with_flaps(self, flaps: int) -> Case:
        """The same case with another number of flaps (``--flaps``).

        Parameters
        ----------
        flaps : int
            Number of flaps (1 to :data:`MAX_FLAPS`).

        Returns
        -------
        Case
            The changed copy.
        """
        if isinstance(flaps, bool) or not isinstance(flaps, int) or not 1 <= flaps <= MAX_FLAPS:
            raise ConfigError(f"--flaps = {flaps!r}: must be an integer from 1 to {MAX_FLAPS}")
        return replace(self, time=replace(self.time, flaps=flaps))

    def with_time(self, **changes: Any) -> Case:
        """The same case with changed :class:`TimeConfig` fields.

        Returns
        -------
        Case
            The changed copy.
        """
        return replace(self, time=replace(self.time, **changes))




# ---------------------------------------------------------------------------- identity
def to_tree(obj: Any) -> Any:
    """Plain-data form of a (nested) dataclass: dicts, lists, str, bool, int, float, None.

    Floats stay Python floats (their JSON text, ``repr``, round-trips exactly); numpy arrays
    become nested lists; a function (e.g. a body-rotation pitch law, which the kinematics
    already determine) becomes its qualified name. Non-finite floats become the strings
    ``"nan"``, ``"inf"``, ``"-inf"`` so that the JSON stays standard.

    Parameters
    ----------
    obj : object
        A dataclass instance or plain value.

    Returns
    -------
    object
        The plain data.
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_tree(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {str(k): to_tree(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_tree(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_tree(obj.tolist())
    if isinstance(obj, bool | np.bool_):
        return bool(obj)
    if isinstance(obj, int | np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        x = float(obj)
        return x if math.isfinite(x) else str(x)
    if obj is None or isinstance(obj, str):
        return obj
    if callable(obj):
        return f"<function {getattr(obj, '__qualname__', type(obj).__name__)}>"
    raise TypeError(f"case_tree: cannot represent a {type(obj).__name__}")


def case_tree(case: Case) -> dict[str, Any]:
    """The whole validated case as plain data (see :func:`to_tree`), keyed by field name.

    Parameters
    ----------
    case : Case
        The validated case.

    Returns
    -------
    dict
        Field name to plain data.
    """
    return to_tree(case)


def case_json(case: Case) -> str:
    """Canonical JSON of :func:`case_tree` (sorted keys, no spaces): equal cases, equal text.

    Parameters
    ----------
    case : Case
        The validated case.

    Returns
    -------
    str
        The JSON text.
    """
    return json.dumps(case_tree(case), sort_keys=True, separators=(",", ":"))


def case_digest(case: Case) -> str:
    """SHA-256 (hex) of :func:`case_json`.

    Parameters
    ----------
    case : Case
        The validated case.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    return hashlib.sha256(case_json(case).encode()).hexdigest()


def flatten(tree: Any, path: str = "") -> dict[str, Any]:
    """``{"aerodynamics.n_chord": 4, "butterfly.bodies[0].mass": ..., ...}`` of a tree.

    Parameters
    ----------
    tree : object
        Plain data from :func:`to_tree`.
    path : str
        Key path of ``tree`` (prefix of the keys).

    Returns
    -------
    dict
        Key path to leaf value.
    """
    if isinstance(tree, dict):
        out: dict[str, Any] = {}
        for k, v in tree.items():
            out.update(flatten(v, f"{path}.{k}" if path else str(k)))
        return out if tree else {path: {}}
    if isinstance(tree, list) and any(isinstance(v, dict | list) for v in tree):
        out = {}
        for i, v in enumerate(tree):
            out.update(flatten(v, f"{path}[{i}]"))
        return out if tree else {path: []}
    return {path: tree}

