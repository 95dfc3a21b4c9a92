"""Joint angles as truncated Fourier series, in Yokoyama et al. 2013's form (Sec. II B).

Each symmetric joint angle is

    q(t) = C_0 + sum_{j=1}^{n} C_j cos(2 pi j f t + phi_j),       f = 1 / T,

with orders ``n`` = 2 for ``beta``, 1 for ``theta_a``, 3 for ``eta`` and 2 for ``theta``
(:data:`YOKOYAMA2013_ORDERS`), and the time origin where ``beta``'s first harmonic has phase 0
(``phi_beta1 = 0``): the downstroke is ``t < T/2`` (roughly) and the upstroke ``t > T/2``.
Derivatives are analytic.

Parameter vector
----------------
:meth:`FourierJointKinematics.pack` flattens the coefficients (for optimization and for
control on the Fourier parameters, Senda et al. 2012 Sec. 6): for each angle in
:data:`~papilio.kinematics.joint_angles.SYMMETRIC_ANGLE_NAMES` order,
``C_0, C_1, phi_1, C_2, phi_2, ...`` [rad], leaving out ``phi_beta1`` (fixed at 0 by the time
origin); optionally preceded by the period ``T`` [s]. :meth:`parameter_names` labels the entries
(``"beta.C0"``, ``"beta.C1"``, ``"beta.C2"``, ``"beta.phi2"``, ...). Amplitudes may be negative in
the vector (``-C`` at ``phi`` is ``C`` at ``phi + pi``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from papilio.errors import ConfigError
from papilio.kinematics.joint_angles import (
    SYMMETRIC_ANGLE_NAMES,
    FloatArray,
    SymmetricJointAngles,
)
from papilio.morphology import _validate as v

#: Fourier orders of Yokoyama et al. 2013: beta 2, theta_a 1, eta 3, theta 2.
YOKOYAMA2013_ORDERS: dict[str, int] = {"beta": 2, "theta_a": 1, "eta": 3, "theta": 2}


@dataclass(frozen=True)
class FourierSeries:
    """``q(t) = mean + sum_j amplitudes[j-1] cos(2 pi j f t + phases[j-1])``.

    Attributes
    ----------
    mean
        ``C_0`` [rad].
    amplitudes
        ``(C_1, ..., C_n)`` [rad].
    phases
        ``(phi_1, ..., phi_n)`` [rad], same length as ``amplitudes``.
    """

    mean: float
    amplitudes: tuple[float, ...] = ()
    phases: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "mean", float(self.mean))
        object.__setattr__(self, "amplitudes", tuple(float(c) for c in self.amplitudes))
        object.__setattr__(self, "phases", tuple(float(p) for p in self.phases))
        if len(self.amplitudes) != len(self.phases):
            raise ConfigError(
                f"Fourier series: {len(self.amplitudes)} amplitudes but {len(self.phases)} "
                "phases: need one phase per harmonic"
            )
        values = (self.mean, *self.amplitudes, *self.phases)
        if not all(math.isfinite(x) for x in values):
            raise ConfigError(f"Fourier series coefficients {values!r}: must be finite")

    @property
    def order(self) -> int:
        """Highest harmonic ``n``."""
        return len(self.amplitudes)

    @classmethod
    def zero(cls, order: int) -> FourierSeries:
        """The series that is identically 0, with ``order`` harmonics.

        Parameters
        ----------
        order : int
            Number of harmonics.

        Returns
        -------
        FourierSeries
            The zero series.
        """
        return cls(0.0, (0.0,) * order, (0.0,) * order)

    def evaluate(
        self, t: ArrayLike, frequency: float
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Value [rad], rate [rad/s] and acceleration [rad/s^2] at times ``t`` [s].

        Parameters
        ----------
        t
            Times [s], any shape.
        frequency
            Fundamental frequency ``f`` [Hz].

        Returns
        -------
        tuple of numpy.ndarray
            Value, rate and acceleration, each shaped like ``t``.
        """
        t = np.asarray(t, dtype=float)
        q = np.full(t.shape, self.mean)
        qd = np.zeros(t.shape)
        qdd = np.zeros(t.shape)
        if self.order == 0:
            return q, qd, qdd
        j = np.arange(1, self.order + 1, dtype=float)
        omega = 2.0 * math.pi * frequency * j
        c = np.asarray(self.amplitudes)
        arg = t[..., None] * omega + np.asarray(self.phases)
        cos, sin = np.cos(arg), np.sin(arg)
        q = q + cos @ c
        qd = -(sin @ (c * omega))
        qdd = -(cos @ (c * omega**2))
        return q, qd, qdd

    def cos_sin(self) -> tuple[FloatArray, FloatArray]:
        """Coefficients ``(a_j, b_j)`` of ``sum_j a_j cos(j w t) + b_j sin(j w t)`` [rad].

        ``a_j = C_j cos(phi_j)``, ``b_j = -C_j sin(phi_j)``.

        Returns
        -------
        a, b : numpy.ndarray
            Cosine and sine coefficients [rad], ``j = 1..n``.
        """
        c, p = np.asarray(self.amplitudes), np.asarray(self.phases)
        return c * np.cos(p), -c * np.sin(p)

    @classmethod
    def from_cos_sin(cls, mean: float, a: ArrayLike, b: ArrayLike) -> FourierSeries:
        """The series ``mean + sum_j a_j cos(j w t) + b_j sin(j w t)`` in amplitude-phase form.

        Parameters
        ----------
        mean
            ``C_0`` [rad].
        a, b
            Cosine and sine coefficients [rad], same length.

        Returns
        -------
        FourierSeries
            The same series in amplitude-phase form.
        """
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return cls(float(mean), tuple(np.hypot(a, b)), tuple(np.arctan2(-b, a)))

    def shifted(self, dt: float, frequency: float) -> FourierSeries:
        """The series of ``q(t + dt)``: ``phi_j -> phi_j + 2 pi j f dt`` (wrapped to (-pi, pi]).

        Parameters
        ----------
        dt
            Time shift [s].
        frequency
            Fundamental frequency [Hz].

        Returns
        -------
        FourierSeries
            The shifted series.
        """
        j = np.arange(1, self.order + 1, dtype=float)
        p = np.asarray(self.phases) + 2.0 * math.pi * frequency * j * dt
        p = np.pi - np.mod(np.pi - p, 2.0 * np.pi)
        return FourierSeries(self.mean, self.amplitudes, tuple(p))


def _series_from_table(table: Mapping[str, Any], path: str) -> FourierSeries:
    """One angle's series from ``mean_rad|mean_deg``, ``amplitudes_*``, ``phases_*``."""
    allowed = [f"{k}_{u}" for k in ("mean", "amplitudes", "phases") for u in ("rad", "deg")]
    v.check_keys(table, path, [], allowed)
    values: dict[str, Any] = {}
    for k in ("mean", "amplitudes", "phases"):
        given = [f"{k}_{u}" for u in ("rad", "deg") if f"{k}_{u}" in table]
        if len(given) != 1:
            raise ConfigError(
                f"{v.join(path, k + '_rad')}: give exactly one of {k}_rad or {k}_deg "
                f"(found {given or 'none'})"
            )
        key = given[0]
        scale = math.pi / 180.0 if key.endswith("_deg") else 1.0
        if k == "mean":
            values[k] = scale * v.get_float(table, path, key, unit=key[-3:])
        else:
            values[k] = [scale * x for x in v.get_float_list(table, path, key, unit=key[-3:])]
    if len(values["amplitudes"]) != len(values["phases"]):
        raise ConfigError(
            f"{path}: {len(values['amplitudes'])} amplitudes but {len(values['phases'])} phases:"
            " need one phase per harmonic"
        )
    return FourierSeries(values["mean"], tuple(values["amplitudes"]), tuple(values["phases"]))


@dataclass(frozen=True)
class FourierJointKinematics(SymmetricJointAngles):
    """The four symmetric joint angles as Fourier series with a common period.

    Attributes
    ----------
    period
        Flapping period ``T`` [s], > 0.
    beta, theta_a, eta, theta
        The series of each symmetric angle (see
        :mod:`papilio.kinematics.joint_angles` for their meaning and signs). ``beta``'s
        first-harmonic phase must be 0 (the time origin); use :meth:`aligned` otherwise.
    """

    period: float
    beta: FourierSeries
    theta_a: FourierSeries
    eta: FourierSeries
    theta: FourierSeries

    def __post_init__(self) -> None:
        if not (math.isfinite(self.period) and self.period > 0.0):
            raise ConfigError(f"kinematics.period_s = {self.period!r}: must be a finite number > 0")
        if self.beta.order >= 1 and self.beta.phases[0] != 0.0:
            raise ConfigError(
                f"kinematics.beta first-harmonic phase = {self.beta.phases[0]!r} rad: must be 0 "
                "(Yokoyama et al. 2013 puts the time origin there); shift the time with "
                "FourierJointKinematics.aligned(...)"
            )

    # ------------------------------------------------------------------ construction
    @classmethod
    def aligned(
        cls, period: float, beta: FourierSeries, theta_a: FourierSeries, eta: FourierSeries,
        theta: FourierSeries,
    ) -> tuple[FourierJointKinematics, float]:
        """Series with any phases, re-timed so that ``beta``'s first harmonic has phase 0.

        Parameters
        ----------
        period
            ``T`` [s].
        beta, theta_a, eta, theta
            Series in some time variable ``t'``.

        Returns
        -------
        (FourierJointKinematics, float)
            The kinematics in the new time ``t`` and the shift ``s`` [s] such that
            ``t' = t + s``: ``kinematics(t) = original(t + s)``.
        """
        f = 1.0 / period
        s = -beta.phases[0] / (2.0 * math.pi * f) if beta.order >= 1 else 0.0
        series = [x.shifted(s, f) for x in (beta, theta_a, eta, theta)]
        if beta.order >= 1:
            b = series[0]
            series[0] = FourierSeries(b.mean, b.amplitudes, (0.0, *b.phases[1:]))
        return cls(period, *series), s

    @classmethod
    def from_mapping(
        cls, data: Mapping[str, Any], path: str = "kinematics"
    ) -> FourierJointKinematics:
        """Kinematics from a ``[kinematics]`` table (case file or preset).

        Layout::

            law = "fourier"          # optional
            period_s = 0.112         # or frequency_hz
            [beta]     mean_rad | mean_deg, amplitudes_rad | amplitudes_deg (C_1..C_n),
                       phases_rad | phases_deg (phi_1..phi_n; beta's phi_1 must be 0)
            [theta_a]  same;  [eta]  same;  [theta]  same

        Parameters
        ----------
        data
            The table.
        path
            Its key path, for error messages.

        Returns
        -------
        FourierJointKinematics
            The kinematics.
        """
        if not isinstance(data, Mapping):
            raise ConfigError(f"{path} = {data!r}: must be a table (mapping)")
        v.check_keys(data, path, list(SYMMETRIC_ANGLE_NAMES),
                     ["law", "period_s", "frequency_hz"])
        if "law" in data and data["law"] != "fourier":
            raise ConfigError(f"{path}.law = {data['law']!r}: must be 'fourier' here")
        period = _period_from(data, path)
        series = {}
        for name in SYMMETRIC_ANGLE_NAMES:
            p = v.join(path, name)
            series[name] = _series_from_table(v.get_table(data, path, name), p)
        b = series["beta"]
        if b.order >= 1 and b.phases[0] != 0.0:
            key = "phases_deg" if "phases_deg" in data["beta"] else "phases_rad"
            raise ConfigError(
                f"{path}.beta.{key}[0] = {data['beta'][key][0]!r}: must be 0 "
                "(Yokoyama et al. 2013 puts the "
                "time origin where beta's first harmonic has phase 0)"
            )
        return cls(period, **series)

    def to_mapping(self) -> dict[str, Any]:
        """The ``[kinematics]`` table (radians) that :meth:`from_mapping` reads back.

        Returns
        -------
        dict
            The table.
        """
        out: dict[str, Any] = {"law": "fourier", "period_s": self.period}
        for name in SYMMETRIC_ANGLE_NAMES:
            s = self.series(name)
            out[name] = {"mean_rad": s.mean, "amplitudes_rad": list(s.amplitudes),
                         "phases_rad": list(s.phases)}
        return out

    # ------------------------------------------------------------------ access
    @property
    def frequency(self) -> float:
        """Flapping frequency ``f = 1 / T`` [Hz]."""
        return 1.0 / self.period

    def series(self, name: str) -> FourierSeries:
        """The series of one symmetric angle (``"beta"``, ``"theta_a"``, ``"eta"``, ``"theta"``).

        Parameters
        ----------
        name : str
            The angle's name.

        Returns
        -------
        FourierSeries
            Its series [rad].
        """
        if name not in SYMMETRIC_ANGLE_NAMES:
            raise KeyError(f"angle {name!r}: must be one of {SYMMETRIC_ANGLE_NAMES}")
        return getattr(self, name)

    @property
    def orders(self) -> dict[str, int]:
        """Fourier order of each angle."""
        return {n: self.series(n).order for n in SYMMETRIC_ANGLE_NAMES}

    def joint_kinematics(self) -> FourierJointKinematics:
        """This object (for symmetry with :meth:`FeiYangKinematics.joint_kinematics`).

        Returns
        -------
        FourierJointKinematics
            ``self``.
        """
        return self

    # ------------------------------------------------------------------ evaluation
    def symmetric_angles(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(q, qd, qdd)``, each ``(..., 4)`` ``(beta, theta_a, eta, theta)`` at times ``t`` [s].

        Units rad, rad/s, rad/s^2; derivatives analytic.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        tuple of numpy.ndarray
            ``(q, qd, qdd)``.
        """
        parts = [self.series(n).evaluate(t, self.frequency) for n in SYMMETRIC_ANGLE_NAMES]
        return tuple(np.stack([p[k] for p in parts], axis=-1) for k in range(3))  # type: ignore[return-value]

    # ------------------------------------------------------------------ parameter vector
    def parameter_names(self, include_period: bool = False) -> list[str]:
        """Labels of the entries of :meth:`pack` (see the module docstring).

        Parameters
        ----------
        include_period
            Whether the vector starts with the period ``"T"``.

        Returns
        -------
        list of str
            One label per entry.
        """
        names = ["T"] if include_period else []
        for name in SYMMETRIC_ANGLE_NAMES:
            names.append(f"{name}.C0")
            for j in range(1, self.series(name).order + 1):
                names.append(f"{name}.C{j}")
                if not (name == "beta" and j == 1):
                    names.append(f"{name}.phi{j}")
        return names

    def pack(self, include_period: bool = False) -> FloatArray:
        """The coefficients as one flat vector [rad] (period [s] first if asked).

        Parameters
        ----------
        include_period
            Whether to start the vector with ``T``.

        Returns
        -------
        numpy.ndarray
            The flat vector.
        """
        out: list[float] = [self.period] if include_period else []
        for name in SYMMETRIC_ANGLE_NAMES:
            s = self.series(name)
            out.append(s.mean)
            for j in range(s.order):
                out.append(s.amplitudes[j])
                if not (name == "beta" and j == 0):
                    out.append(s.phases[j])
        return np.asarray(out, dtype=float)

    def unpack(self, vector: ArrayLike, include_period: bool = False) -> FourierJointKinematics:
        """Kinematics with this object's orders (and period) from a :meth:`pack` vector.

        Parameters
        ----------
        vector
            Flat vector laid out as :meth:`parameter_names` says.
        include_period
            Whether the vector starts with ``T`` (else this object's period is kept).

        Returns
        -------
        FourierJointKinematics
            The new kinematics.
        """
        return self.from_vector(vector, self.orders, None if include_period else self.period)

    @classmethod
    def from_vector(
        cls, vector: ArrayLike, orders: Mapping[str, int] | None = None,
        period: float | None = None,
    ) -> FourierJointKinematics:
        """Kinematics from a flat parameter vector.

        Parameters
        ----------
        vector
            Flat vector (module docstring layout).
        orders
            Fourier order per angle; default :data:`YOKOYAMA2013_ORDERS`.
        period
            ``T`` [s]; if ``None`` the vector's first entry is the period.

        Returns
        -------
        FourierJointKinematics
            The kinematics.
        """
        x = np.asarray(vector, dtype=float).ravel()
        orders = dict(YOKOYAMA2013_ORDERS if orders is None else orders)
        n_expected = sum(1 + 2 * orders[n] for n in SYMMETRIC_ANGLE_NAMES) - (
            1 if orders["beta"] >= 1 else 0) + (1 if period is None else 0)
        if x.size != n_expected:
            raise ConfigError(
                f"Fourier parameter vector has {x.size} entries: orders {orders} "
                f"{'with' if period is None else 'without'} the period need {n_expected}"
            )
        i = 0
        if period is None:
            period = float(x[0])
            i = 1
        series: dict[str, FourierSeries] = {}
        for name in SYMMETRIC_ANGLE_NAMES:
            mean = float(x[i])
            i += 1
            amps: list[float] = []
            phases: list[float] = []
            for j in range(orders[name]):
                amps.append(float(x[i]))
                i += 1
                if name == "beta" and j == 0:
                    phases.append(0.0)
                else:
                    phases.append(float(x[i]))
                    i += 1
            series[name] = FourierSeries(mean, tuple(amps), tuple(phases))
        return cls(period, **series)


def _period_from(data: Mapping[str, Any], path: str) -> float:
    """``period_s`` or ``1 / frequency_hz`` from a kinematics table (exactly one of them)."""
    if ("period_s" in data) == ("frequency_hz" in data):
        raise ConfigError(f"{path}.period_s: give exactly one of {path}.period_s or "
                          f"{path}.frequency_hz")
    if "period_s" in data:
        return v.get_float(data, path, "period_s", positive=True, unit="s")
    return 1.0 / v.get_float(data, path, "frequency_hz", positive=True, unit="Hz")
