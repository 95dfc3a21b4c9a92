"""Level-flight performance of Li et al. 2025's flyer (their Sec. 6.2, Fig. 30).

For each flight speed ``V`` the flyer is trimmed for steady level flight: the mean body pitch
``theta_0`` (Li et al.'s ``theta = theta_0 + |theta_a sin 2 pi t / T|``, ``theta_a`` kept) and
the flapping frequency (the crank rate) are solved so that over one flapping period the mean
aerodynamic lift equals the weight and the mean horizontal force (thrust minus the wings'
drag) is zero; the fuselage's drag is neglected, as Li et al. do (their Sec. 4). At the trim:

mechanical power
    The time mean of the power the wings deliver to the air,
    ``P(t) = -sum_wings (F . v_o + M_o . omega)`` (loads about each wing frame's origin ``o``),
    which in steady level flight equals the mean shaft and pitch-drive power. ``P_mech`` counts
    only its positive part (negative work is not recovered by a crank-rocker driven through a
    gearbox by a DC motor, and the wings carry no springs); the plain mean ``P_mean`` is the
    bound with perfect energy storage. Wing inertia is not included (the flyer model has no
    wing mass; its inertial power averages to zero over a cycle with perfect storage).
electrical power
    ``P_elec = P_mech / (eta_motor eta_gear) + P_avionics``.
endurance and range speeds
    The speed of least ``P_elec`` (Li et al.'s endurance speed, the tangent parallel to the
    speed axis) and of least ``P_elec / V`` (range speed, the tangent through the origin).
battery endurance
    ``E_battery * usable_fraction / P_elec``.

Assumptions stated (Li et al. give the motor, a 614 brushed motor rated 3.7 V and 2.4 W, but
not the battery or the efficiencies): :class:`PowerTrain`'s defaults, a 3.7 V 100 mAh LiPo
cell (a typical cell of about 3 g for a 20 g flyer) of which 80 % is usable, a coreless DC
motor efficiency of 50 %, a spur gearbox efficiency of 80 %, and 0.10 W for the control board
and receiver (an 8051-class MCU and an nRF24L01 at 3.3 V, about 30 mA).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from papilio.errors import ConfigError
from papilio.mechanism.flyer import (
    FLYER_MASS_KG,
    GRAVITY,
    FlyerConfig,
    flyer_aero_model,
    flyer_kinematics,
)


@dataclass(frozen=True)
class PowerTrain:
    """Battery, motor, gearbox and avionics (defaults: the stated assumptions above).

    Attributes
    ----------
    battery_voltage_V, battery_capacity_mAh
        Nominal cell voltage [V] and capacity [mAh].
    usable_fraction
        Fraction of the capacity used before cut-off.
    motor_efficiency, gear_efficiency
        Shaft power over electrical power of the motor; gearbox output over input.
    avionics_power_W
        Control board, receiver and sensor [W].
    """

    battery_voltage_V: float = 3.7
    battery_capacity_mAh: float = 100.0
    usable_fraction: float = 0.8
    motor_efficiency: float = 0.5
    gear_efficiency: float = 0.8
    avionics_power_W: float = 0.10

    @property
    def battery_energy_J(self) -> float:
        """Usable energy [J]."""
        return (self.battery_voltage_V * self.battery_capacity_mAh * 3.6
                * self.usable_fraction)

    def electrical_power(self, mechanical_power_W: float) -> float:
        """Electrical power drawn for a mechanical power.

        Parameters
        ----------
        mechanical_power_W
            Shaft power [W].

        Returns
        -------
        float
            Electrical power [W].
        """
        return (mechanical_power_W / (self.motor_efficiency * self.gear_efficiency)
                + self.avionics_power_W)


@dataclass(frozen=True)
class CycleMeans:
    """One flapping period's means (last period of the run).

    Attributes
    ----------
    lift, thrust
        Mean vertical and forward aerodynamic force [N].
    power_mean, power_positive
        Mean of ``P(t)`` and of its positive part [W] (module docstring).
    """

    lift: float
    thrust: float
    power_mean: float
    power_positive: float


def cycle_means(cfg: FlyerConfig) -> CycleMeans:
    """Mean lift, thrust and aerodynamic power of the flyer over its last periods.

    The last ``run.averaged_cycles`` periods are averaged.

    Runs the same prescribed motion as :func:`papilio.mechanism.flyer.simulate_flyer` (its
    kinematics, wings and aerodynamics model), keeping the loads' moments for the power.

    Parameters
    ----------
    cfg
        The flyer.

    Returns
    -------
    CycleMeans
        The means.
    """
    cfg = cfg.validate()
    kin = flyer_kinematics(cfg)
    model = flyer_aero_model(cfg, mirror=True)  # prescribed, symmetric motion
    n = cfg.run.steps_per_cycle
    dt = kin.period / n
    total = n * cfg.run.cycles
    lift, thrust, power = (np.empty(total) for _ in range(3))
    for k in range(total):
        t = k * dt
        ks = kin.surfaces(t)
        loads = model.start(t, ks) if k == 0 else model.step(t, ks)
        f = np.sum([ld.force for ld in loads], axis=0)
        thrust[k], lift[k] = f[0], f[2]
        power[k] = -sum(float(ld.force @ s.velocity + ld.moment @ s.angular_velocity)
                        for ld, s in zip(loads, ks, strict=True))
    sl = slice(total - n * cfg.run.averaged_cycles, total)
    if not np.all(np.isfinite(power[sl])):
        raise ConfigError("flyer performance: non-finite aerodynamic power; check the case")
    return CycleMeans(float(np.mean(lift[sl])), float(np.mean(thrust[sl])),
                      float(np.mean(power[sl])), float(np.mean(np.maximum(power[sl], 0.0))))


@dataclass(frozen=True)
class TrimPoint:
    """Level-flight trim at one speed.

    Attributes
    ----------
    speed
        [m/s].
    pitch_offset_deg
        ``theta_0`` [deg]; ``mean_pitch_deg`` adds the mean of ``|theta_a sin|``.
    mean_pitch_deg
        Mean body pitch over the period [deg].
    frequency_hz
        Flapping frequency [Hz].
    lift_N, thrust_N
        Mean lift and horizontal force at the trim [N] (weight and 0 if converged).
    power_mechanical_W, power_mean_W
        Positive-part and plain mean aerodynamic power [W].
    power_electrical_W
        [W] (:class:`PowerTrain`).
    endurance_s
        Battery endurance at this speed [s].
    converged
        Whether lift and thrust residuals are within 1 % of the weight.
    """

    speed: float
    pitch_offset_deg: float
    mean_pitch_deg: float
    frequency_hz: float
    lift_N: float
    thrust_N: float
    power_mechanical_W: float
    power_mean_W: float
    power_electrical_W: float
    endurance_s: float
    converged: bool


def trim_level_flight(cfg: FlyerConfig, speed: float, train: PowerTrain | None = None,
                      start: tuple[float, float] = (5.0, 6.0)) -> TrimPoint:
    """Solve ``theta_0`` and the frequency for lift = weight and thrust = 0 at ``speed``.

    Parameters
    ----------
    cfg
        The flyer (its ``flight.speed_m_s``, ``flight.pitch_mean_deg`` and
        ``mechanism.crank_hz`` are replaced).
    speed
        Flight speed [m/s], > 0.
    train
        Power train (default :class:`PowerTrain`).
    start
        Initial ``(theta_0 [deg], frequency [Hz])``.

    Returns
    -------
    TrimPoint
        The trim (``converged`` says whether lift and thrust balance within 1 %).
    """
    if not (math.isfinite(speed) and speed > 0.0):
        raise ConfigError(f"speed = {speed!r}: must be > 0 m/s")
    train = train or PowerTrain()
    weight = FLYER_MASS_KG * GRAVITY

    def at(x: np.ndarray) -> FlyerConfig:
        return replace(cfg, flight=replace(cfg.flight, speed_m_s=float(speed),
                                           pitch_mean_deg=float(x[0])),
                       mechanism=replace(cfg.mechanism, crank_hz=float(x[1])))

    def residual(x: np.ndarray) -> np.ndarray:
        m = cycle_means(at(x))
        return np.array([(m.lift - weight) / weight, m.thrust / weight])

    sol = least_squares(residual, np.asarray(start, dtype=float),
                        bounds=([-60.0, 1.0], [90.0, 30.0]), x_scale=[10.0, 1.0],
                        diff_step=1e-3, xtol=1e-8, ftol=1e-8)
    m = cycle_means(at(sol.x))
    theta_a = cfg.flight.pitch_amplitude_deg
    p_el = train.electrical_power(m.power_positive)
    return TrimPoint(
        speed=float(speed), pitch_offset_deg=float(sol.x[0]),
        mean_pitch_deg=float(sol.x[0] + 2.0 * theta_a / math.pi),
        frequency_hz=float(sol.x[1]), lift_N=m.lift, thrust_N=m.thrust,
        power_mechanical_W=m.power_positive, power_mean_W=m.power_mean,
        power_electrical_W=p_el, endurance_s=train.battery_energy_J / p_el,
        converged=bool(np.max(np.abs(residual(sol.x))) < 0.01))


def level_flight_performance(cfg: FlyerConfig | None = None,
                             speeds: Any = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
                             train: PowerTrain | None = None) -> dict[str, Any]:
    """Trim over speeds; the power curve, endurance and range speeds (module docstring).

    Parameters
    ----------
    cfg
        The flyer (default: Li et al. 2025's, quasi-steady).
    speeds
        Flight speeds [m/s], increasing.
    train
        Power train (default :class:`PowerTrain`).

    Returns
    -------
    dict
        ``points`` (one :class:`TrimPoint` as a dict per speed), ``endurance_speed_m_s``,
        ``range_speed_m_s`` (over the converged points; NaN if none), ``power_train``.
    """
    cfg = (cfg or FlyerConfig()).validate()
    train = train or PowerTrain()
    pts: list[TrimPoint] = []
    start = (5.0, 6.0)
    for v in speeds:
        p = trim_level_flight(cfg, float(v), train, start=start)
        pts.append(p)
        if p.converged:  # continuation: the next speed starts from this trim
            start = (p.pitch_offset_deg, p.frequency_hz)
    ok = [p for p in pts if p.converged]
    v_e = min(ok, key=lambda p: p.power_electrical_W).speed if ok else math.nan
    v_r = min(ok, key=lambda p: p.power_electrical_W / p.speed).speed if ok else math.nan
    return {"points": [p.__dict__ for p in pts], "endurance_speed_m_s": v_e,
            "range_speed_m_s": v_r, "power_train": train.__dict__}
