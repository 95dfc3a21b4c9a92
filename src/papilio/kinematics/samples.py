"""Measured joint trajectories: samples over one period, interpolated smoothly and periodically.

CSV layout
----------
A header row, then one row per sample; blank lines and lines starting with ``#`` are skipped.
Columns (any order): ``time_s`` and one column per symmetric angle, ``beta``, ``theta_a``,
``eta``, ``theta``, each with its unit suffix ``_rad`` or ``_deg`` (e.g. ``beta_deg``). All four
angles are required. Times must increase strictly and span less than one period, unless the
last row closes the period (its time is ``t_0 + T`` and its angles repeat the first row's);
without a closing row pass the period explicitly.

Interpolation is a periodic cubic spline per angle (``scipy.interpolate.CubicSpline`` with
``bc_type="periodic"``), so angle, rate and acceleration are continuous and periodic; times
outside the sampled period are wrapped into it.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from papilio.errors import ConfigError
from papilio.kinematics.fourier import YOKOYAMA2013_ORDERS, FourierJointKinematics, FourierSeries
from papilio.kinematics.joint_angles import (
    SYMMETRIC_ANGLE_NAMES,
    FloatArray,
    SymmetricJointAngles,
)

if TYPE_CHECKING:
    from scipy.interpolate import CubicSpline

#: Largest mismatch [rad] between the first row and a closing last row.
CLOSURE_TOLERANCE: float = 1e-6


@dataclass(frozen=True)
class SampledJointKinematics(SymmetricJointAngles):
    """Symmetric joint angles sampled over one period, periodic cubic-spline interpolation.

    Build with :meth:`from_arrays` or :meth:`from_csv`.

    Attributes
    ----------
    period
        ``T`` [s].
    times
        ``(N,)`` sample times [s], strictly increasing, ``times[-1] < times[0] + T``.
    values
        ``(N, 4)`` ``(beta, theta_a, eta, theta)`` [rad] at the sample times.
    """

    period: float
    times: FloatArray
    values: FloatArray
    _spline: CubicSpline = field(repr=False, compare=False)

    @classmethod
    def from_arrays(
        cls, times: ArrayLike, values: ArrayLike, period: float | None = None,
        source: str = "samples",
    ) -> SampledJointKinematics:
        """Samples from arrays.

        Parameters
        ----------
        times
            ``(N,)`` sample times [s], strictly increasing.
        values
            ``(N, 4)`` angles [rad] in :data:`SYMMETRIC_ANGLE_NAMES` order.
        period
            ``T`` [s]. If ``None``, the last sample must close the period (module docstring).
        source
            Name used in error messages (e.g. the file name).

        Returns
        -------
        SampledJointKinematics
            The kinematics.
        """
        t = np.asarray(times, dtype=float).ravel()
        y = np.asarray(values, dtype=float)
        if y.ndim != 2 or y.shape != (t.size, 4):
            raise ConfigError(f"{source}: angles have shape {y.shape}: need ({t.size}, 4)")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
            raise ConfigError(f"{source}: times and angles must be finite numbers")
        if t.size < 3:
            raise ConfigError(f"{source}: {t.size} samples: need at least 3 per period")
        dt = np.diff(t)
        if np.any(dt <= 0.0):
            k = int(np.argmax(dt <= 0.0))
            raise ConfigError(f"{source}: time_s[{k + 1}] = {float(t[k + 1])!r} does not "
                              f"exceed time_s[{k}] = {float(t[k])!r}: times must increase "
                              "strictly")
        closes = np.max(np.abs(y[-1] - y[0])) <= CLOSURE_TOLERANCE
        if period is None:
            if not closes:
                raise ConfigError(
                    f"{source}: the last row's angles differ from the first row's by "
                    f"{np.max(np.abs(y[-1] - y[0])):.3g} rad: give the period, or end the "
                    "samples with a row that repeats the first one at t_0 + T"
                )
            period = float(t[-1] - t[0])
            t, y = t[:-1], y[:-1]
        else:
            if not (math.isfinite(period) and period > 0.0):
                raise ConfigError(f"{source}: period = {period!r}: must be a finite number > 0")
            span = t[-1] - t[0]
            if abs(span - period) <= 1e-12 * period and closes:
                t, y = t[:-1], y[:-1]
            elif span >= period:
                raise ConfigError(
                    f"{source}: samples span {float(span)!r} s: must be shorter than the period "
                    f"{period!r} s (or end with a closing row equal to the first)"
                )
        if t.size < 3:
            raise ConfigError(f"{source}: {t.size} distinct samples per period: need at least 3")
        t_ext = np.append(t, t[0] + period)
        y_ext = np.vstack([y, y[:1]])
        from scipy.interpolate import CubicSpline  # lazy: scipy.interpolate costs ~0.4 s

        spline = CubicSpline(t_ext, y_ext, bc_type="periodic", axis=0)
        return cls(period=float(period), times=t, values=y, _spline=spline)

    @classmethod
    def from_csv(
        cls, path: str | PathLike[str], period: float | None = None
    ) -> SampledJointKinematics:
        """Samples from a CSV file (module docstring layout).

        Parameters
        ----------
        path
            The file.
        period
            ``T`` [s], or ``None`` when the last row closes the period.

        Returns
        -------
        SampledJointKinematics
            The kinematics.

        Raises
        ------
        papilio.errors.ConfigError
            Naming the file, the row or column and what is expected.
        """
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"{p}: cannot read the joint-angle file ({exc.strerror})") from exc
        lines = [(i + 1, ln) for i, ln in enumerate(text.splitlines())
                 if ln.strip() and not ln.lstrip().startswith("#")]
        if not lines:
            raise ConfigError(f"{p}: empty: need a header row and samples")
        rows = list(csv.reader([ln for _, ln in lines]))
        header = [h.strip() for h in rows[0]]
        col: dict[str, tuple[int, float]] = {}
        time_col = None
        for j, h in enumerate(header):
            if h == "time_s":
                time_col = j
                continue
            base, _, unit = h.rpartition("_")
            if base in SYMMETRIC_ANGLE_NAMES and unit in ("rad", "deg"):
                if base in col:
                    raise ConfigError(f"{p}: column {base!r} given twice in the header")
                col[base] = (j, math.pi / 180.0 if unit == "deg" else 1.0)
            else:
                raise ConfigError(
                    f"{p}: header column {h!r}: must be 'time_s' or one of "
                    f"{[n + '_rad' for n in SYMMETRIC_ANGLE_NAMES]} (or *_deg)"
                )
        missing = [n for n in SYMMETRIC_ANGLE_NAMES if n not in col]
        if time_col is None or missing:
            need = (["time_s"] if time_col is None else []) + [n + "_rad|_deg" for n in missing]
            raise ConfigError(f"{p}: header lacks columns {need}")
        times: list[float] = []
        values: list[list[float]] = []
        for (lineno, _), row in zip(lines[1:], rows[1:], strict=True):
            if len(row) != len(header):
                raise ConfigError(f"{p}, line {lineno}: {len(row)} fields: the header has "
                                  f"{len(header)}")
            try:
                times.append(float(row[time_col]))
                values.append([float(row[col[n][0]]) * col[n][1] for n in SYMMETRIC_ANGLE_NAMES])
            except ValueError as exc:
                raise ConfigError(f"{p}, line {lineno}: {exc}: every field must be a number"
                                  ) from exc
        if not times:
            raise ConfigError(f"{p}: no samples after the header")
        return cls.from_arrays(np.array(times), np.array(values), period, source=str(p))

    # ------------------------------------------------------------------ evaluation
    @property
    def frequency(self) -> float:
        """``1 / T`` [Hz]."""
        return 1.0 / self.period

    def symmetric_angles(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(q, qd, qdd)`` each ``(..., 4)`` [rad, rad/s, rad/s^2] at times ``t`` [s].

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        tuple of numpy.ndarray
            ``(q, qd, qdd)``.
        """
        t = np.asarray(t, dtype=float)
        tau = self.times[0] + np.mod(t - self.times[0], self.period)
        s = self._spline
        return s(tau), s(tau, 1), s(tau, 2)

    def fit_fourier(
        self, orders: dict[str, int] | None = None
    ) -> tuple[FourierJointKinematics, float]:
        """Least-squares Fourier series of the samples, re-timed to Yokoyama et al. 2013's t = 0.

        Parameters
        ----------
        orders
            Order per angle; default :data:`~papilio.kinematics.YOKOYAMA2013_ORDERS`.

        Returns
        -------
        (FourierJointKinematics, float)
            The fit in the new time ``t`` and the shift ``s`` [s] with
            ``fit(t) ~ samples(t + s)`` (see :meth:`FourierJointKinematics.aligned`).
        """
        orders = dict(YOKOYAMA2013_ORDERS if orders is None else orders)
        w = 2.0 * math.pi / self.period
        series = []
        for k, name in enumerate(SYMMETRIC_ANGLE_NAMES):
            n = orders[name]
            if self.times.size < 2 * n + 1:
                raise ConfigError(f"{self.times.size} samples cannot fit {name} to order {n}: "
                                  f"need at least {2 * n + 1}")
            j = np.arange(1, n + 1)
            arg = np.outer(self.times, j) * w
            design = np.hstack([np.ones((self.times.size, 1)), np.cos(arg), np.sin(arg)])
            coef, *_ = np.linalg.lstsq(design, self.values[:, k], rcond=None)
            series.append(FourierSeries.from_cos_sin(coef[0], coef[1:n + 1], coef[n + 1:]))
        return FourierJointKinematics.aligned(self.period, *series)
