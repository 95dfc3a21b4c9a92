"""Fei & Yang 2016's prescribed flapping and body rotation (Eqs. 3-4).

Flapping angle (0 when the wings clap together at the top, growing as they open):

    a(t) = A_f / 2 (1 - cos 2 pi f t),

body angle (the thorax's long axis to the horizontal; 90 deg is a vertical body):

    beta_b(t) = beta_0 - dbeta sin 2 pi f t.

Fei & Yang 2016 flaps each wing about the body's long axis (its ``X_w``) and neglects the other wing
rotations, so in Yokoyama et al. 2013's joint angles (:mod:`papilio.kinematics.joint_angles`) the
flapping is exactly ``beta = pi/2 - a``, ``theta_a = eta = theta = 0``: a Fourier series with
``C_b0 = pi/2 - A_f/2``, ``C_b1 = A_f/2``, ``phi_b1 = 0``
(:meth:`FeiYangKinematics.joint_kinematics`).
The body angle is a prescribed thoracic pitch (Yokoyama et al. 2013's ``theta_t``, head up), not a
joint angle: the simulation that uses it must drive the thorax's attitude with it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from papilio.errors import ConfigError
from papilio.kinematics.fourier import YOKOYAMA2013_ORDERS, FourierJointKinematics, FourierSeries
from papilio.kinematics.joint_angles import FloatArray, SymmetricJointAngles
from papilio.morphology import _validate as v


def _check(name: str, value: float, positive: bool = False) -> float:
    if not math.isfinite(value) or (positive and value <= 0.0):
        bound = " > 0" if positive else ""
        raise ConfigError(f"{name} = {value!r}: must be a finite number{bound}")
    return float(value)


@dataclass(frozen=True)
class FlappingLaw:
    """``a(t) = A_f / 2 (1 - cos 2 pi f t)`` (Fei & Yang 2016, Eq. 3).

    Attributes
    ----------
    stroke_amplitude
        ``A_f`` [rad] (Fei & Yang 2016: 115 deg).
    frequency
        ``f`` [Hz], > 0 (Fei & Yang 2016: 10 Hz).
    """

    stroke_amplitude: float
    frequency: float

    def __post_init__(self) -> None:
        _check("stroke_amplitude", self.stroke_amplitude)
        _check("frequency", self.frequency, positive=True)

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(a, da/dt, d2a/dt2)`` [rad, rad/s, rad/s^2] at times ``t`` [s].

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        tuple of numpy.ndarray
            Angle, rate and acceleration, each shaped like ``t``.
        """
        t = np.asarray(t, dtype=float)
        w = 2.0 * math.pi * self.frequency
        h = 0.5 * self.stroke_amplitude
        c, s = np.cos(w * t), np.sin(w * t)
        return h * (1.0 - c), h * w * s, h * w * w * c


@dataclass(frozen=True)
class BodyRotationLaw:
    """``beta_b(t) = beta_0 - dbeta sin 2 pi f t`` (Fei & Yang 2016, Eq. 4).

    Attributes
    ----------
    initial_angle
        ``beta_0`` [rad], the body angle at ``t = 0`` (Fei & Yang 2016: 70 to 90 deg).
    amplitude
        ``dbeta`` [rad] (Fei & Yang 2016: 25 to 40 deg; 27 deg in its forward flight).
    frequency
        ``f`` [Hz], > 0.
    """

    initial_angle: float
    amplitude: float
    frequency: float

    def __post_init__(self) -> None:
        _check("initial_angle", self.initial_angle)
        _check("amplitude", self.amplitude)
        _check("frequency", self.frequency, positive=True)

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(beta_b, d/dt, d2/dt2)`` [rad, rad/s, rad/s^2] at times ``t`` [s].

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        tuple of numpy.ndarray
            Angle, rate and acceleration, each shaped like ``t``.
        """
        t = np.asarray(t, dtype=float)
        w = 2.0 * math.pi * self.frequency
        c, s = np.cos(w * t), np.sin(w * t)
        return (self.initial_angle - self.amplitude * s, -self.amplitude * w * c,
                self.amplitude * w * w * s)


@dataclass(frozen=True)
class FeiYangKinematics(SymmetricJointAngles):
    """Fei & Yang 2016's flapping and body rotation at one frequency.

    Attributes
    ----------
    flapping
        The flapping law.
    body_rotation
        The body-rotation law (same frequency).
    """

    flapping: FlappingLaw
    body_rotation: BodyRotationLaw

    def __post_init__(self) -> None:
        if self.flapping.frequency != self.body_rotation.frequency:
            raise ConfigError(
                f"flapping frequency {self.flapping.frequency!r} Hz and body-rotation frequency "
                f"{self.body_rotation.frequency!r} Hz: Fei & Yang 2016 uses one frequency for both"
            )

    @classmethod
    def from_degrees(
        cls, frequency: float = 10.0, stroke_amplitude_deg: float = 115.0,
        initial_body_angle_deg: float = 70.0, rotational_amplitude_deg: float = 27.0,
    ) -> FeiYangKinematics:
        """From Fei & Yang 2016's parameters in degrees (defaults: its Table I forward flight).

        Parameters
        ----------
        frequency
            ``f`` [Hz].
        stroke_amplitude_deg, initial_body_angle_deg, rotational_amplitude_deg
            ``A_f``, ``beta_0``, ``dbeta`` [deg].

        Returns
        -------
        FeiYangKinematics
            The kinematics (radians inside).
        """
        d = math.pi / 180.0
        return cls(FlappingLaw(stroke_amplitude_deg * d, frequency),
                   BodyRotationLaw(initial_body_angle_deg * d, rotational_amplitude_deg * d,
                                   frequency))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], path: str = "kinematics") -> FeiYangKinematics:
        """From a ``[kinematics]`` table with ``law = "fei_yang"``.

        Keys: ``frequency_hz``, ``stroke_amplitude_deg``, ``initial_body_angle_deg``,
        ``rotational_amplitude_deg`` (all required).

        Parameters
        ----------
        data
            The table.
        path
            Its key path, for error messages.

        Returns
        -------
        FeiYangKinematics
            The kinematics.
        """
        keys = ["law", "frequency_hz", "stroke_amplitude_deg", "initial_body_angle_deg",
                "rotational_amplitude_deg"]
        v.check_keys(data, path, keys)
        if data["law"] != "fei_yang":
            raise ConfigError(f"{path}.law = {data['law']!r}: must be 'fei_yang' here")
        return cls.from_degrees(
            frequency=v.get_float(data, path, "frequency_hz", positive=True, unit="Hz"),
            stroke_amplitude_deg=v.get_float(data, path, "stroke_amplitude_deg", lower=0.0,
                                             upper=180.0, unit="deg"),
            initial_body_angle_deg=v.get_float(data, path, "initial_body_angle_deg",
                                               lower=-180.0, upper=180.0, unit="deg"),
            rotational_amplitude_deg=v.get_float(data, path, "rotational_amplitude_deg",
                                                 lower=0.0, upper=180.0, unit="deg"),
        )

    @property
    def period(self) -> float:
        """``1 / f`` [s]."""
        return 1.0 / self.flapping.frequency

    def joint_kinematics(self) -> FourierJointKinematics:
        """The flapping as Yokoyama et al. 2013 Fourier joint kinematics (exact; see the module).

        Returns
        -------
        FourierJointKinematics
            The equivalent Fourier kinematics.
        """
        h = 0.5 * self.flapping.stroke_amplitude
        beta = FourierSeries(0.5 * math.pi - h, (h, 0.0), (0.0, 0.0))
        zero = {n: FourierSeries.zero(YOKOYAMA2013_ORDERS[n]) for n in ("theta_a", "eta", "theta")}
        return FourierJointKinematics(self.period, beta, **zero)

    def symmetric_angles(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(q, qd, qdd)`` each ``(..., 4)`` at times ``t`` [s]: ``beta = pi/2 - a``, rest 0.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        tuple of numpy.ndarray
            ``(q, qd, qdd)`` [rad, rad/s, rad/s^2].
        """
        a, ad, add = self.flapping.evaluate(t)
        z = np.zeros_like(a)
        q = np.stack([0.5 * math.pi - a, z, z, z], axis=-1)
        qd = np.stack([-ad, z, z, z], axis=-1)
        qdd = np.stack([-add, z, z, z], axis=-1)
        return q, qd, qdd

    def body_pitch(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Prescribed thoracic pitch ``theta_t = beta_b(t)`` [rad] with its derivatives.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        tuple of numpy.ndarray
            ``(theta_t, rate, acceleration)`` [rad, rad/s, rad/s^2], each shaped like ``t``.
        """
        return self.body_rotation.evaluate(t)
