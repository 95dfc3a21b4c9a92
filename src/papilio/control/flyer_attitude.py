"""PID attitude control of Li et al. 2025's robotic flyer as a free rigid body (§6.1).

Li et al. 2025 (§6.1, Figs. 26-27) close PID loops on the roll, pitch and yaw angles of their
flyer, with the moment inputs ``delta M_x``, ``delta M_y``, ``delta M_z``, and report the
responses to 10 deg steps (overshoots of about 2.7, 3.1 and 2.0 deg). This module builds the
same experiment on papilio's quasi-steady flyer model.

Decisions (stated once here)
----------------------------
Body and frames
    The flyer is one rigid body of Li et al. 2025's mass (20.6 g): rotation under the aerodynamic
    moment about the centre of mass plus the control moments; translation either held at
    the flight velocity (``translation = "held"``, the default) or free under the
    aerodynamic force and gravity (``"free"``, all six degrees of freedom). Held is the
    default because papilio's quasi-steady flyer does not carry its weight: at 0.5 m/s and
    a constant pitch of 33.6 deg the mean lift is about 0.06 N against the 0.20 N weight
    (``papilio flyer``'s prescribed flight gives 0.07 N; Li et al. 2025 report 0.29 N), so the
    free flyer sinks and slows within a second and its step responses become those of a
    falling vehicle. The wings are
    driven by the crank-rocker as in :mod:`papilio.mechanism.flyer` (same planform, hinge,
    flapping law, quasi-steady loads); their inertial reaction on the body is neglected and
    the body's inertia is constant (taken at zero flap). The flyer frames are those of
    :mod:`papilio.mechanism.flyer` (inertial x forward, z up, y left; body x forward, z up).
    Attitude is reported with Li et al. 2025's angles, yaw ``psi`` (positive to the right), pitch
    ``theta`` (nose up) and roll ``phi`` (right wing down), the z-y-x sequence
    ``R_Ib = P R_z(psi) R_y(theta) R_x(phi) P`` with ``P = diag(1, -1, -1)`` (the usual
    flight-mechanics sequence written in the forward-right-down axes ``P`` maps ours to). The
    body rates ``(p, q, r)`` and the control moments ``(dM_x, dM_y, dM_z)`` are taken in those
    forward-right-down body axes: a positive ``dM`` turns the vehicle toward a positive
    angle.
Inertia
    Li et al. 2025 give no inertia. The fuselage is a slender uniform rod of their fuselage
    length 0.161 m along body x, centred on the centre of mass, carrying
    ``1 - wing_mass_fraction`` of the mass; the wings are uniform thin plates of the flyer's
    planform at zero flap carrying ``wing_mass_fraction`` (default 0.1: 2 g of film and spars).
Flight condition
    Start in the case's level flight: speed ``flight.speed_m_s`` along +x, roll and yaw zero,
    pitch the cycle mean of Li et al. 2025's prescribed law, ``theta_0 + (2 / pi) theta_a``
    (33.6 deg with the defaults); rates zero.
Cycle-averaged model and tuning
    :func:`averaged_model` freezes the body in a state, flaps the wings through one period
    and averages the aerodynamic moment; central differences in the angles, Euler-angle rates
    and control moments give the linear model ``x'' = A_x x + A_v x' + B u`` of the three
    Euler angles about the start state (translation frozen at the start velocity). Each axis
    is tuned on its own diagonal entries (:class:`papilio.control.pid.AxisModel`) by pole
    placement (:func:`papilio.control.pid.place_pid`); the default poles are a pair at
    ``w = 2 pi f / 8`` (0.75 Hz at 6 Hz flapping, well below the flapping frequency so that
    the loop sees the averaged vehicle) with ``zeta = 0.8`` and a third pole at ``-w``.
    The mean aerodynamic moment at the start state is trimmed by preloading each loop's
    integral, so that the step starts from an equilibrium of the averaged model.
Flapping-model check
    :func:`simulate_step` integrates the free body with the time-varying quasi-steady loads
    (classical RK4, loads evaluated at every stage, ``run.steps_per_cycle`` steps per
    period), the PID loops sampled once per step (zero-order hold). The flapping makes the
    angles ripple at the flapping frequency; the step metrics of the flapping model are those
    of the centred one-period moving average of the angle (the ripple's peak-to-peak amplitude is
    reported beside them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from papilio.aero.interface import SurfaceKinematics
from papilio.control.pid import (
    AxisModel,
    PidGains,
    PidLoop,
    PoleSpec,
    StepMetrics,
    closed_loop,
    place_pid,
    step_metrics,
)
from papilio.dynamics.frames import rot_x, rot_y, rot_z
from papilio.errors import ConfigError, DivergenceError
from papilio.geometry import panel_centroids
from papilio.mechanism.flyer import (
    FLYER_MASS_KG,
    GRAVITY,
    FlyerConfig,
    flyer_aero_model,
    flyer_kinematics,
    wing_surfaces,
)

FloatArray = NDArray[np.float64]

#: Attitude axes, in the order of the state vectors.
AXES: tuple[str, ...] = ("roll", "pitch", "yaw")
#: ``translation`` options of :class:`FreeFlyer`.
TRANSLATIONS: tuple[str, ...] = ("held", "free")
#: Li et al. 2025's fuselage length [m] (§4.3).
FUSELAGE_LENGTH_M = 0.161
#: Li et al. 2025's overshoots [deg] of the 10 deg steps (§6.1, Fig. 27).
LI2025_OVERSHOOT_DEG: dict[str, float] = {"roll": 2.7, "pitch": 3.1, "yaw": 2.0}
#: Forward-right-down axes from ours (x forward, y left, z up): a half turn about x.
_P = np.diag([1.0, -1.0, -1.0])
#: The wing surface frame -> body frame at zero flap (see
#: :func:`papilio.mechanism.flyer.wing_surfaces`: a half turn about z_b).
_R_BS = np.diag([-1.0, -1.0, 1.0])


def body_rotation(roll: float, pitch: float, yaw: float) -> FloatArray:
    """``R_Ib`` (body -> inertial components) of Li et al. 2025's angles [rad] (module notes).

    Parameters
    ----------
    roll
        Roll angle [rad] (right wing down).
    pitch
        Pitch angle [rad] (nose up).
    yaw
        Yaw angle [rad] (nose right).

    Returns
    -------
    numpy.ndarray
        (3, 3) ``R_Ib``.
    """
    return _P @ rot_z(yaw) @ rot_y(pitch) @ rot_x(roll) @ _P


def euler_rates(angles: FloatArray, pqr: FloatArray) -> FloatArray:
    """Rates of (roll, pitch, yaw) [rad/s] from the forward-right-down body rates [rad/s].

    Parameters
    ----------
    angles
        (3,) roll, pitch, yaw [rad].
    pqr
        (3,) forward-right-down body rates [rad/s].

    Returns
    -------
    numpy.ndarray
        (3,) rates of roll, pitch, yaw [rad/s].
    """
    phi, th = angles[0], angles[1]
    p, q, r = pqr
    sp, cp, ct = math.sin(phi), math.cos(phi), math.cos(th)
    return np.array([
        p + (q * sp + r * cp) * math.tan(th),
        q * cp - r * sp,
        (q * sp + r * cp) / ct,
    ])


def body_rates(angles: FloatArray, rates: FloatArray) -> FloatArray:
    """Forward-right-down body rates (p, q, r) [rad/s] from the Euler-angle rates [rad/s].

    Parameters
    ----------
    angles
        (3,) roll, pitch, yaw [rad].
    rates
        (3,) their rates [rad/s].

    Returns
    -------
    numpy.ndarray
        (3,) ``(p, q, r)`` [rad/s].
    """
    phi, th = angles[0], angles[1]
    dphi, dth, dpsi = rates
    sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(th), math.cos(th)
    return np.array([
        dphi - dpsi * st,
        dth * cp + dpsi * ct * sp,
        -dth * sp + dpsi * ct * cp,
    ])


@dataclass(frozen=True)
class FlyerInertia:
    """Mass and inertia of the flyer.

    Attributes
    ----------
    mass
        Mass [kg].
    inertia
        (3, 3) inertia about the centre of mass [kg m^2], body axes (x forward, y left, z up).
    """

    mass: float
    inertia: FloatArray

    @classmethod
    def estimate(cls, cfg: FlyerConfig, wing_mass_fraction: float = 0.1,
                 fuselage_length: float = FUSELAGE_LENGTH_M) -> FlyerInertia:
        """The module's estimate: fuselage rod plus uniform wing plates (module notes).

        Parameters
        ----------
        cfg
            The flyer case (its wing geometry).
        wing_mass_fraction
            Share of Li et al. 2025's 20.6 g in the two wings, in [0, 1).
        fuselage_length
            Fuselage rod length [m].

        Returns
        -------
        FlyerInertia
            The estimate.
        """
        if not 0.0 <= wing_mass_fraction < 1.0:
            raise ConfigError(f"wing_mass_fraction = {wing_mass_fraction!r}: must be in [0, 1)")
        m = FLYER_MASS_KG
        m_f = (1.0 - wing_mass_fraction) * m
        inertia = np.zeros((3, 3))
        i_rod = m_f * fuselage_length**2 / 12.0
        inertia += np.diag([0.0, i_rod, i_rod])
        surfaces = wing_surfaces(cfg.wing)
        area = sum(s.area for s in surfaces)
        for s in surfaces:
            c = panel_centroids(s.nodes @ _R_BS.T).reshape(-1, 3)  # in the body frame
            dm = wing_mass_fraction * m * s.areas.reshape(-1) / area
            r2 = np.sum(c * c, axis=1)
            inertia += np.einsum("k,kij->ij", dm, r2[:, None, None] * np.eye(3)
                                 - c[:, :, None] * c[:, None, :])
        return cls(mass=m, inertia=inertia)


@dataclass
class FlyerState:
    """State of the free flyer.

    Attributes
    ----------
    position
        (3,) centre of mass [m], inertial frame.
    velocity
        (3,) its velocity [m/s], inertial frame.
    angles
        (3,) roll, pitch, yaw [rad] (module notes).
    pqr
        (3,) body rates [rad/s], forward-right-down body axes.
    """

    position: FloatArray
    velocity: FloatArray
    angles: FloatArray
    pqr: FloatArray

    def vector(self) -> FloatArray:
        """(12,) ``[position, velocity, angles, pqr]``.

        Returns
        -------
        numpy.ndarray
            (12,) the state.
        """
        return np.concatenate([self.position, self.velocity, self.angles, self.pqr])

    @classmethod
    def from_vector(cls, x: FloatArray) -> FlyerState:
        """Inverse of :meth:`vector`.

        Parameters
        ----------
        x
            (12,) state vector.

        Returns
        -------
        FlyerState
            The state.
        """
        x = np.asarray(x, dtype=float)
        return cls(x[0:3].copy(), x[3:6].copy(), x[6:9].copy(), x[9:12].copy())


class FreeFlyer:
    """Li et al. 2025's flyer as a free rigid body with quasi-steady flapping loads.

    Parameters
    ----------
    cfg
        The flyer case (``aero.model`` must be ``"quasi_steady"`` without added mass: the
        loads are evaluated at every Runge-Kutta stage, which needs a memoryless model).
    inertia
        Mass and inertia (default: :meth:`FlyerInertia.estimate`).
    translation
        ``"held"`` (default): the centre of mass keeps the start velocity, the three
        rotations are free; ``"free"``: all six degrees of freedom are free (module notes).
    """

    def __init__(self, cfg: FlyerConfig, inertia: FlyerInertia | None = None,
                 translation: str = "held") -> None:
        if translation not in TRANSLATIONS:
            raise ConfigError(f"translation = {translation!r}: must be one of "
                              f"{', '.join(TRANSLATIONS)}")
        self.translation = translation
        cfg = cfg.validate()
        if cfg.aero.model != "quasi_steady":
            raise ConfigError(f"aero.model = {cfg.aero.model!r}: the attitude-control model "
                              "needs 'quasi_steady'")
        if cfg.aero.added_mass:
            raise ConfigError("aero.added_mass = true: the attitude-control model evaluates "
                              "the loads at every Runge-Kutta stage and needs a memoryless "
                              "model; use added_mass = false")
        self.cfg = cfg
        self.kin = flyer_kinematics(cfg)
        self.period = self.kin.period
        self.inertia = inertia or FlyerInertia.estimate(cfg)
        # forward-right-down inertia (P I P) and its inverse
        self._i = _P @ self.inertia.inertia @ _P
        self._i_inv = np.linalg.inv(self._i)
        self.aero = flyer_aero_model(cfg)
        self._started = False

    def start_state(self) -> FlyerState:
        """The level-flight start state of the module notes.

        Returns
        -------
        FlyerState
            The start state.
        """
        f = self.cfg.flight
        pitch = math.radians(f.pitch_mean_deg + 2.0 / math.pi * abs(f.pitch_amplitude_deg))
        return FlyerState(np.zeros(3), np.array([f.speed_m_s, 0.0, 0.0]),
                          np.array([0.0, pitch, 0.0]), np.zeros(3))

    def wing_kinematics(self, t: float, state: FlyerState) -> list[SurfaceKinematics]:
        """Right and left wing kinematics (inertial frame) at ``t`` [s] in ``state``.

        The same composition as :meth:`papilio.mechanism.flyer.FlyerKinematics.surfaces`
        with the body's own pose and rates in place of the prescribed pitch.

        Parameters
        ----------
        t
            Time [s].
        state
            The body state.

        Returns
        -------
        list of papilio.aero.interface.SurfaceKinematics
            Right and left wing.
        """
        phi, phi_dot = self.kin.flap(t)
        r_ib = body_rotation(*state.angles)
        omega = r_ib @ (_P @ state.pqr)
        x_b = r_ib[:, 0]
        out = []
        for side in (1.0, -1.0):  # right wing flaps by R_x(-phi), left by R_x(+phi)
            rot = r_ib @ rot_x(-side * phi) @ _R_BS
            out.append(SurfaceKinematics(state.position.copy(), rot, state.velocity.copy(),
                                         omega - side * phi_dot * x_b))
        return out

    def loads(self, t: float, state: FlyerState) -> tuple[FloatArray, FloatArray]:
        """Aerodynamic force [N] (inertial) and moment about the centre of mass [N m]
        (forward-right-down body axes) at ``t`` [s].

        Parameters
        ----------
        t
            Time [s].
        state
            The body state.

        Returns
        -------
        tuple of numpy.ndarray
            Force (3,) [N] and moment (3,) [N m].
        """
        ks = self.wing_kinematics(t, state)
        if not self._started:
            loads = self.aero.start(t, ks)
            self._started = True
        else:
            loads = self.aero.step(t, ks)
        force = np.sum([ld.force for ld in loads], axis=0)
        moment_i = np.sum([ld.moment for ld in loads], axis=0)
        moment = _P @ (body_rotation(*state.angles).T @ moment_i)
        return force, moment

    def derivative(self, t: float, x: FloatArray, control_moment: FloatArray) -> FloatArray:
        """``dx/dt`` of the 12-vector state (:meth:`FlyerState.vector`) with the control
        moment [N m] (forward-right-down body axes).

        Parameters
        ----------
        t
            Time [s].
        x
            (12,) state (:meth:`FlyerState.vector`).
        control_moment
            (3,) control moments [N m], forward-right-down body axes.

        Returns
        -------
        numpy.ndarray
            (12,) ``dx/dt``.
        """
        s = FlyerState.from_vector(x)
        force, moment = self.loads(t, s)
        m = self.inertia.mass
        if self.translation == "free":
            acc = force / m + np.array([0.0, 0.0, -GRAVITY])
        else:
            acc = np.zeros(3)
        w = s.pqr
        wdot = self._i_inv @ (moment + control_moment - np.cross(w, self._i @ w))
        return np.concatenate([s.velocity, acc, euler_rates(s.angles, w), wdot])

    def state(self) -> dict[str, Any]:
        """Model memory (the quasi-steady model has none besides whether it has started).

        Returns
        -------
        dict
            The memory.
        """
        return {"started": self._started}

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from :meth:`state`.

        Parameters
        ----------
        state
            What :meth:`state` returned.
        """
        self._started = bool(state["started"])


@dataclass(frozen=True)
class AveragedModel:
    """Cycle-averaged linear attitude model about a state (module notes).

    Attributes
    ----------
    a_angle, a_rate
        (3, 3) derivatives of the mean Euler-angle accelerations by the angles [1/s^2] and
        the Euler-angle rates [1/s] (rows, columns: roll, pitch, yaw).
    b
        (3, 3) derivatives by the control moments [1/(kg m^2)].
    trim_moment
        (3,) control moments [N m] that cancel the mean aerodynamic moment at the state.
    """

    a_angle: FloatArray
    a_rate: FloatArray
    b: FloatArray
    trim_moment: FloatArray

    def axis(self, i: int) -> AxisModel:
        """The diagonal (decoupled) model of axis ``i``.

        Parameters
        ----------
        i
            Axis index (0 roll, 1 pitch, 2 yaw).

        Returns
        -------
        papilio.control.pid.AxisModel
            The diagonal model.
        """
        return AxisModel(b=float(self.b[i, i]), a_v=float(self.a_rate[i, i]),
                         a_x=float(self.a_angle[i, i]))

    def state_space(self):  # noqa: ANN201 - control.StateSpace
        """``x = [angles, rates]``, ``u = control moments``, ``y = angles`` (python-control).

        Returns
        -------
        control.StateSpace
            The linear model.
        """
        import control

        a = np.block([[np.zeros((3, 3)), np.eye(3)], [self.a_angle, self.a_rate]])
        b = np.vstack([np.zeros((3, 3)), self.b])
        c = np.hstack([np.eye(3), np.zeros((3, 3))])
        return control.ss(a, b, c, np.zeros((3, 3)))


def _mean_moment(flyer: FreeFlyer, state: FlyerState, n: int) -> FloatArray:
    """Mean aerodynamic moment [N m] (forward-right-down) over one period, body frozen."""
    ts = flyer.period * np.arange(n) / n
    return np.mean([flyer.loads(float(t), state)[1] for t in ts], axis=0)


def averaged_model(flyer: FreeFlyer, state: FlyerState | None = None,
                   d_angle: float = 1e-3, d_rate: float = 1e-2) -> AveragedModel:
    """Linearize the cycle-averaged attitude dynamics about ``state`` (module notes).

    Parameters
    ----------
    flyer
        The free flyer.
    state
        The state (default: :meth:`FreeFlyer.start_state`); its translation is frozen.
    d_angle, d_rate
        Central-difference steps in the angles [rad] and Euler-angle rates [rad/s].

    Returns
    -------
    AveragedModel
        The linear model and the trim moments.
    """
    s0 = state or flyer.start_state()
    n = flyer.cfg.run.steps_per_cycle
    rates0 = euler_rates(s0.angles, s0.pqr)

    def mean_acc(angles: FloatArray, rates: FloatArray, u: FloatArray) -> FloatArray:
        s = replace(s0, angles=angles, pqr=body_rates(angles, rates))
        m = _mean_moment(flyer, s, n)
        # Euler-angle accelerations of the averaged body under the mean moment plus u
        w = s.pqr
        wdot = flyer._i_inv @ (m + u - np.cross(w, flyer._i @ w))
        h = 1e-6
        a1 = euler_rates(angles + h * rates, w + h * wdot)
        a0 = euler_rates(angles - h * rates, w - h * wdot)
        return (a1 - a0) / (2.0 * h)

    trim = -_mean_moment(flyer, s0, n)
    a_angle = np.empty((3, 3))
    a_rate = np.empty((3, 3))
    b = np.empty((3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = 1.0
        a_angle[:, j] = (mean_acc(s0.angles + d_angle * e, rates0, trim)
                         - mean_acc(s0.angles - d_angle * e, rates0, trim)) / (2 * d_angle)
        a_rate[:, j] = (mean_acc(s0.angles, rates0 + d_rate * e, trim)
                        - mean_acc(s0.angles, rates0 - d_rate * e, trim)) / (2 * d_rate)
        b[:, j] = (mean_acc(s0.angles, rates0, trim + 1e-4 * e)
                   - mean_acc(s0.angles, rates0, trim - 1e-4 * e)) / 2e-4
    return AveragedModel(a_angle=a_angle, a_rate=a_rate, b=b, trim_moment=trim)


def default_pole_spec(flyer: FreeFlyer) -> PoleSpec:
    """The module's default poles: ``w = 2 pi f / 8``, ``zeta = 0.8``, ``n = 1``.

    Parameters
    ----------
    flyer
        The flyer (its flapping period).

    Returns
    -------
    papilio.control.pid.PoleSpec
        The poles.
    """
    return PoleSpec(omega=2.0 * math.pi / flyer.period / 8.0, zeta=0.8, n=1.0)


@dataclass
class AttitudeDesign:
    """The tuned attitude controller.

    Attributes
    ----------
    model
        The averaged linear model it was tuned on.
    spec
        The pole target.
    gains
        Axis name -> gains.
    """

    model: AveragedModel
    spec: PoleSpec
    gains: dict[str, PidGains] = field(default_factory=dict)


def design_attitude_pid(flyer: FreeFlyer, spec: PoleSpec | None = None) -> AttitudeDesign:
    """Tune the three PID loops on the averaged model (module notes).

    Parameters
    ----------
    flyer
        The flyer.
    spec
        Pole target (default :func:`default_pole_spec`).

    Returns
    -------
    AttitudeDesign
        Model, poles and gains.
    """
    model = averaged_model(flyer)
    spec = spec or default_pole_spec(flyer)
    gains = {name: place_pid(model.axis(i), spec) for i, name in enumerate(AXES)}
    return AttitudeDesign(model=model, spec=spec, gains=gains)


def closed_loop_averaged(design: AttitudeDesign):  # noqa: ANN201 - control.StateSpace
    """The coupled averaged model (all three axes) under the three PID loops.

    States ``[angles, rates, error integrals]`` (9), inputs the three references [rad],
    outputs the three angles [rad] (changes from the start state). The design is per axis;
    this is the check that the cross-couplings of the averaged model do not undo it.

    Parameters
    ----------
    design
        The tuned controller.

    Returns
    -------
    control.StateSpace
        The closed loop.
    """
    import control

    m = design.model
    kp = np.diag([design.gains[a].kp for a in AXES])
    ki = np.diag([design.gains[a].ki for a in AXES])
    kd = np.diag([design.gains[a].kd for a in AXES])
    z3, i3 = np.zeros((3, 3)), np.eye(3)
    # u = kp (r - x) + ki z - kd x';  x'' = A_x x + A_v x' + B u;  z' = r - x
    a = np.block([
        [z3, i3, z3],
        [m.a_angle - m.b @ kp, m.a_rate - m.b @ kd, m.b @ ki],
        [-i3, z3, z3],
    ])
    b = np.vstack([z3, m.b @ kp, i3])
    c = np.hstack([i3, z3, z3])
    return control.ss(a, b, c, np.zeros((3, 3)))


def linear_step(design: AttitudeDesign, axis: str, step: float, duration: float,
                n: int = 2001) -> tuple[FloatArray, FloatArray]:
    """Step response of the averaged (decoupled) axis model with its PID (python-control).

    Returns ``(time [s], angle change [rad])``.

    Parameters
    ----------
    design
        The tuned controller.
    axis
        ``"roll"``, ``"pitch"`` or ``"yaw"``.
    step
        Reference step [rad].
    duration
        Time span [s].
    n
        Number of samples.

    Returns
    -------
    tuple of numpy.ndarray
        Times [s] and angle changes [rad].
    """
    import control

    i = AXES.index(axis)
    t = np.linspace(0.0, duration, n)
    resp = control.step_response(closed_loop(design.model.axis(i), design.gains[axis]), t)
    return t, step * np.asarray(resp.outputs, dtype=float).reshape(-1)


@dataclass
class StepRun:
    """A step run on the flapping model.

    Attributes
    ----------
    time
        (n,) times [s] (the step at 0).
    angles
        (n, 3) roll, pitch, yaw [rad].
    moments
        (n, 3) control moments [N m] applied over the step that starts at each time.
    position
        (n, 3) centre of mass [m], inertial frame.
    """

    time: FloatArray
    angles: FloatArray
    moments: FloatArray
    position: FloatArray


def simulate_step(flyer: FreeFlyer, design: AttitudeDesign, steps: dict[str, float],
                  duration: float) -> StepRun:
    """Free flight from the start state with reference steps [rad] on the given axes.

    Raises
    ------
    DivergenceError
        If the state becomes non-finite or the pitch reaches +-85 deg (Euler singularity).

    Parameters
    ----------
    flyer
        The free flyer.
    design
        The tuned controller.
    steps
        Axis name -> reference step [rad].
    duration
        Simulated time [s].

    Returns
    -------
    StepRun
        The run.
    """
    n_per = flyer.cfg.run.steps_per_cycle
    dt = flyer.period / n_per
    n = int(math.ceil(duration / dt))
    s0 = flyer.start_state()
    ref = s0.angles.copy()
    for name, val in steps.items():
        ref[AXES.index(name)] += val
    loops = [PidLoop(design.gains[a], integral=design.model.trim_moment[i] / design.gains[a].ki)
             for i, a in enumerate(AXES)]
    x = s0.vector()
    times = dt * np.arange(n + 1)
    angles = np.empty((n + 1, 3))
    moments = np.zeros((n + 1, 3))
    pos = np.empty((n + 1, 3))
    for k in range(n + 1):
        t = float(times[k])
        ang, pqr = x[6:9], x[9:12]
        rates = euler_rates(ang, pqr)
        u = np.array([lp.output(ref[i], ang[i], rates[i]) for i, lp in enumerate(loops)])
        angles[k], moments[k], pos[k] = ang, u, x[0:3]
        if k == n:
            break
        for i, lp in enumerate(loops):
            lp.advance(ref[i], ang[i], dt)
        k1 = flyer.derivative(t, x, u)
        k2 = flyer.derivative(t + 0.5 * dt, x + 0.5 * dt * k1, u)
        k3 = flyer.derivative(t + 0.5 * dt, x + 0.5 * dt * k2, u)
        k4 = flyer.derivative(t + dt, x + dt * k3, u)
        x = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not np.all(np.isfinite(x)) or abs(x[7]) > math.radians(85.0):
            raise DivergenceError(f"flyer attitude step: the state left its bounds at "
                                  f"t = {t + dt:.4g} s (pitch {math.degrees(x[7]):.4g} deg)",
                                  time=t + dt)
    return StepRun(time=times, angles=angles, moments=moments, position=pos)


def cycle_mean(signal: FloatArray, n_per: int) -> FloatArray:
    """Centred one-period moving average (near the ends: over the samples available).

    Parameters
    ----------
    signal
        (n,) samples, uniform in time.
    n_per
        Samples per period.

    Returns
    -------
    numpy.ndarray
        (n,) the moving average.
    """
    x = np.asarray(signal, dtype=float)
    c = np.cumsum(np.concatenate([[0.0], x]))
    k = np.arange(x.size)
    lo = np.maximum(0, k - n_per // 2)
    hi = np.minimum(x.size, lo + n_per)
    lo = np.maximum(0, hi - n_per)
    return (c[hi] - c[lo]) / (hi - lo)


def attitude_step_study(cfg: FlyerConfig, steps_deg: dict[str, float],
                        duration: float = 3.0, spec: PoleSpec | None = None,
                        translation: str = "held") -> dict[str, Any]:
    """Li et al. 2025's experiment: one step run per axis on the flapping model, plus the
    averaged model's response.

    Parameters
    ----------
    cfg
        The flyer case.
    steps_deg
        Axis name (roll, pitch, yaw) -> reference step [deg].
    duration
        Simulated time after each step [s].
    spec
        Pole target (default :func:`default_pole_spec`).
    translation
        ``"held"`` or ``"free"`` (see :class:`FreeFlyer`).

    Returns
    -------
    dict
        ``{"axes": {axis: {"overshoot_deg", "rise_time_s", "settling_time_s",
        "steady_state_error_deg", "ripple_deg", "averaged_model": {...},
        "li2025_overshoot_deg"}}, "gains": {axis: {kp, ki, kd}}, "design": {...},
        "runs": {axis: StepRun}, "linear": {axis: (t, y)}}``.
    """
    for name, val in steps_deg.items():
        if name not in AXES:
            raise ConfigError(f"--step {name}={val}: axis must be one of {', '.join(AXES)}")
        if not math.isfinite(val) or val == 0.0 or abs(val) > 45.0:
            raise ConfigError(f"--step {name}={val}: must be a non-zero angle within +-45 deg")
    if not duration > 0.0:
        raise ConfigError(f"duration = {duration!r}: must be > 0 s")
    flyer = FreeFlyer(cfg, translation=translation)
    design = design_attitude_pid(flyer, spec)
    n_per = flyer.cfg.run.steps_per_cycle
    axes: dict[str, Any] = {}
    runs: dict[str, StepRun] = {}
    linear: dict[str, tuple[FloatArray, FloatArray]] = {}
    for name, val_deg in steps_deg.items():
        i = AXES.index(name)
        step = math.radians(val_deg)
        run = simulate_step(FreeFlyer(cfg, flyer.inertia, translation), design, {name: step},
                            duration)
        runs[name] = run
        a0 = run.angles[0, i]
        mean = cycle_mean(run.angles[:, i], n_per)
        m: StepMetrics = step_metrics(run.time, mean, step, initial=a0)
        tail = run.angles[-n_per:, i]
        t_lin, y_lin = linear_step(design, name, step, duration)
        linear[name] = (t_lin, y_lin)
        lm = step_metrics(t_lin, y_lin, step)
        axes[name] = {
            **m.as_dict(),
            "ripple_deg": math.degrees(float(tail.max() - tail.min())),
            "averaged_model": lm.as_dict(),
            "li2025_overshoot_deg": LI2025_OVERSHOOT_DEG[name],
        }
    return {
        "axes": axes,
        "gains": {a: g.as_dict() for a, g in design.gains.items()},
        "design": {
            "translation": translation, "omega_rad_s": design.spec.omega,
            "zeta": design.spec.zeta, "n": design.spec.n,
            "inertia_kg_m2": np.diag(flyer.inertia.inertia).tolist(),
            "axis_models": {a: vars(design.model.axis(i)) for i, a in enumerate(AXES)},
            "trim_moment_Nm": design.model.trim_moment.tolist(),
        },
        "runs": runs,
        "linear": linear,
    }


def plot_step_responses(study: dict[str, Any], path: str | Path, n_per: int) -> Path:
    """Figure: the step responses (flapping model, its cycle mean, averaged model) (PNG).

    Parameters
    ----------
    study
        :func:`attitude_step_study`'s result.
    path
        Output file [PNG].
    n_per
        Steps per flapping period (for the cycle mean).

    Returns
    -------
    pathlib.Path
        The PNG written.
    """
    from matplotlib.figure import Figure

    runs = study["runs"]
    fig = Figure(figsize=(4.2 * max(1, len(runs)), 3.6), constrained_layout=True)
    axs = fig.subplots(1, max(1, len(runs)), squeeze=False)[0]
    for ax, (name, run) in zip(axs, runs.items(), strict=False):
        i = AXES.index(name)
        a0 = run.angles[0, i]
        y = np.degrees(run.angles[:, i] - a0)
        ax.plot(run.time, y, color="0.7", lw=0.8, label="flapping model")
        ax.plot(run.time, np.degrees(cycle_mean(run.angles[:, i], n_per) - a0), color="C0",
                label="flapping model, cycle mean")
        t_lin, y_lin = study["linear"][name]
        ax.plot(t_lin, np.degrees(y_lin), "--", color="C1", label="averaged linear model")
        m = study["axes"][name]
        ax.set_title(f"{name}: overshoot {m['overshoot_deg']:.2f} deg "
                     f"(Li 2025: {m['li2025_overshoot_deg']:g})", fontsize=9)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{name} change [deg]")
        ax.grid(True, alpha=0.3)
    axs[0].legend(fontsize=7)
    from papilio.viz.canvas import save_png  # matplotlib only when a figure is drawn

    return save_png(fig, path, dpi=120)
