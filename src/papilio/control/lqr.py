"""Sampled-data LQR on the flapping parameters (Senda et al. 2012 §6).

Senda et al. 2012 (§6.1) write the periodic flapping flight as a sampled-data system whose
sampling time is the flapping period: the state ``delta x(t_k)`` is the body state at
``t_k = k T`` minus the periodic orbit's, the input ``delta u(t_k)`` the change of the Fourier
parameters of the joint trajectories (``theta_a``, ``beta``, ``eta``, ``theta``) held over
``[t_k, t_{k+1})``, and the controller the optimal regulator ``delta u = -K delta x`` (their
eq. 14). Linearized::

    delta x_{k+1} = A delta x_k + B delta u_k,

``A = df/dx`` the monodromy (Floquet) matrix of the once-per-period map ``f(x, p)`` (their
eq. 6; :mod:`papilio.analysis.floquet`) and ``B = df/dp``, here by central differences of
one-period flights (:func:`jacobians`). ``K`` minimizes ``sum_k dx_k' Q dx_k + du_k' R du_k``
(python-control's ``dlqr``; :func:`design_lqr`).

Weights (decision)
    Bryson's rule by default: ``Q = diag(1 / s_i^2)`` with ``s_i`` the state scales of the
    orbit tolerances (:data:`papilio.analysis.periodic.STATE_SCALES`: 0.5 mm, 0.01 rad,
    0.016 m/s, 0.016 m/s, 0.5 rad/s) and ``R = diag(1 / r^2)`` with ``r = 0.05`` rad, the
    largest wanted change of one Fourier parameter per flap; both can be set per name
    (``[control] state_scales``, ``input_scale_rad``).
Inputs
    ``"all"``: the mean and first-harmonic amplitude of each of the four joint angles;
    ``"abdomen"``: those of ``theta_a`` only (Yokoyama et al. 2013's conclusion that the
    abdomen is the likely control surface); ``"wings"``: those of ``beta``, ``eta``,
    ``theta``. See :data:`INPUT_SETS`.
Saturation
    Each ``|delta u_j|`` is clipped to ``max_input_rad`` (default 0.2 rad) in the nonlinear
    flight: far from the orbit the linear law would ask for joint motions the model (and the
    animal) cannot make.
Twice per period (``samples_per_period = 2``)
    The issue's option: sampling at ``t_k = k T / 2``, the input changed at each instant and
    held for half a period. The sampled system is then 2-periodic::

        dx(T/2) = A0 dx(0)   + B0 du0,        dx(T) = A1 dx(T/2) + B1 du1,

    with ``A = A1 A0`` the monodromy. ``A0``, ``B0`` come from the same one-period flights as
    ``A`` and ``B`` (their states at ``T/2``); ``A1 = A A0^-1`` (the half-period flow map is
    invertible) and ``B1 = B - A1 B0`` (an input held over the whole period is ``du0 = du1``).
    The gains ``K0``, ``K1`` minimize the same cost summed over both instants
    (:func:`design_periodic_lqr`: the period-2 Riccati equation, solved through the lifted
    once-per-period problem). The half-period instant is :class:`MidPeriodGains`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from papilio.errors import ConfigError

FloatArray = NDArray[np.float64]

#: ``--inputs`` choices: the Fourier parameters each set changes (those of the kinematics that
#: exist; mean ``C0`` and first-harmonic amplitude ``C1`` of each joint angle).
INPUT_SETS: dict[str, tuple[str, ...]] = {
    "all": ("theta_a.C0", "theta_a.C1", "beta.C0", "beta.C1", "eta.C0", "eta.C1",
            "theta.C0", "theta.C1"),
    "abdomen": ("theta_a.C0", "theta_a.C1"),
    "wings": ("beta.C0", "beta.C1", "eta.C0", "eta.C1", "theta.C0", "theta.C1"),
}
#: Default input scale of Bryson's rule [rad] (module notes).
DEFAULT_INPUT_SCALE = 0.05
#: Default saturation of each input [rad].
DEFAULT_MAX_INPUT = 0.2
#: Relative central-difference step on the parameters [rad].
DEFAULT_PARAMETER_STEP = 2e-3

#: ``many(points) -> states``: the once-per-period map at several ``(x, p)`` points (e.g. in
#: parallel); each result is the body state one period later.
MapMany = Callable[[Sequence[tuple[FloatArray, FloatArray]]], Sequence[FloatArray]]


def jacobians(many: MapMany, x0: ArrayLike, p0: ArrayLike, x_steps: ArrayLike | None,
              p_steps: ArrayLike) -> tuple[FloatArray | None, FloatArray]:
    """``A = df/dx`` and ``B = df/dp`` of the map by central differences, all flights at once.

    Parameters
    ----------
    many
        The map at several points (:data:`MapMany`).
    x0, p0
        The orbit's body state and parameters.
    x_steps
        (n,) steps in the states (None: ``A`` is not computed, e.g. it comes from the
        stability analysis).
    p_steps
        (m,) steps in the parameters [rad].

    Returns
    -------
    (A, B)
        (n, n) or None, and (n, m).
    """
    x0 = np.asarray(x0, dtype=float)
    p0 = np.asarray(p0, dtype=float)
    hp = np.asarray(p_steps, dtype=float)
    points: list[tuple[FloatArray, FloatArray]] = []
    for j, h in enumerate(hp):
        e = np.zeros_like(p0)
        e[j] = h
        points += [(x0, p0 + e), (x0, p0 - e)]
    hx = None if x_steps is None else np.asarray(x_steps, dtype=float)
    if hx is not None:
        for i, h in enumerate(hx):
            e = np.zeros_like(x0)
            e[i] = h
            points += [(x0 + e, p0), (x0 - e, p0)]
    out = [np.asarray(s, dtype=float) for s in many(points)]
    m = hp.size
    b = np.column_stack([(out[2 * j] - out[2 * j + 1]) / (2 * hp[j]) for j in range(m)]) \
        if m else np.zeros((x0.size, 0))
    a = None
    if hx is not None:
        a = np.column_stack([(out[2 * m + 2 * i] - out[2 * m + 2 * i + 1]) / (2 * hx[i])
                             for i in range(hx.size)])
    return a, b


@dataclass(frozen=True)
class LqrDesign:
    """A designed regulator ``delta u = -K delta x``.

    Attributes
    ----------
    gain
        (m, n) ``K``.
    riccati
        (n, n) ``S``, the solution of the discrete algebraic Riccati equation.
    multipliers
        (n,) closed-loop multipliers, the eigenvalues of ``A - B K``.
    """

    gain: FloatArray
    riccati: FloatArray
    multipliers: FloatArray

    @property
    def max_abs(self) -> float:
        """Largest closed-loop multiplier magnitude (< 1: stable)."""
        return float(np.max(np.abs(self.multipliers))) if self.multipliers.size else 0.0


def design_lqr(a: ArrayLike, b: ArrayLike, q: ArrayLike, r: ArrayLike) -> LqrDesign:
    """The discrete LQR of ``(A, B)`` with weights ``Q``, ``R`` (python-control ``dlqr``).

    Raises
    ------
    ConfigError
        If the shapes disagree, or no stabilizing solution exists (an unstable mode the
        inputs cannot reach); the message says which.

    Parameters
    ----------
    a
        (n, n) ``A``.
    b
        (n, m) ``B``.
    q
        (n, n) state weight.
    r
        (m, m) input weight.

    Returns
    -------
    LqrDesign
        Gain, Riccati solution, closed-loop multipliers.
    """
    import control

    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    q = np.asarray(q, dtype=float)
    r = np.asarray(r, dtype=float)
    n, m = b.shape
    if a.shape != (n, n) or q.shape != (n, n) or r.shape != (m, m):
        raise ConfigError(f"LQR shapes: A {a.shape}, B {b.shape}, Q {q.shape}, R {r.shape} "
                          "do not agree")
    try:
        k, s, e = control.dlqr(a, b, q, r)
    except Exception as err:  # slycot / scipy raise several types for the same cause
        mults = np.linalg.eigvals(a)
        raise ConfigError(f"LQR: no stabilizing gain for these inputs ({err}); open-loop "
                          f"multipliers |lambda| = {np.round(np.abs(mults), 3).tolist()}"
                          ) from None
    return LqrDesign(gain=np.asarray(k, dtype=float), riccati=np.asarray(s, dtype=float),
                     multipliers=np.asarray(e, dtype=complex))


@dataclass(frozen=True)
class PeriodicLqrDesign:
    """The regulator of a periodic sampled system: ``du_j = -K_j dx_j`` at phase ``j``.

    Attributes
    ----------
    gains
        ``K_j`` (m, n), one per phase.
    riccati
        ``S_j`` (n, n): the cost-to-go matrices at each phase's instant.
    multipliers
        (n,) eigenvalues of the closed-loop monodromy ``prod_j (A_j - B_j K_j)`` (the last
        phase leftmost).
    """

    gains: tuple[FloatArray, ...]
    riccati: tuple[FloatArray, ...]
    multipliers: FloatArray

    @property
    def max_abs(self) -> float:
        """Largest closed-loop multiplier magnitude (< 1: stable)."""
        return float(np.max(np.abs(self.multipliers))) if self.multipliers.size else 0.0


def design_periodic_lqr(a0: ArrayLike, b0: ArrayLike, a1: ArrayLike, b1: ArrayLike,
                        q: ArrayLike, r: ArrayLike) -> PeriodicLqrDesign:
    """The LQR of the 2-periodic system ``x' = A0 x + B0 u0``, ``x'' = A1 x' + B1 u1``.

    Cost ``sum (x' Q x + u' R u)`` over every instant, both phases. Solved through the lifted
    once-per-period system (state ``x`` at the period starts, input ``(u0, u1)``; the
    half-period state ``x' = A0 x + B0 u0`` enters the cost as a cross term) with
    :func:`scipy.linalg.solve_discrete_are`; its solution ``S0`` is the cost-to-go at the
    period start, and one backward Riccati step each gives ``K1``, ``S1`` and ``K0``.

    Parameters
    ----------
    a0, b0
        (n, n), (n, m): first half-period.
    a1, b1
        (n, n), (n, m): second half-period.
    q, r
        (n, n), (m, m): weights.

    Raises
    ------
    ConfigError
        If the shapes disagree or no stabilizing solution exists.

    Returns
    -------
    PeriodicLqrDesign
        ``K0``, ``K1``, ``S0``, ``S1`` and the closed-loop multipliers.
    """
    from scipy.linalg import block_diag, solve_discrete_are

    a0, b0, a1, b1, q, r = (np.asarray(v, dtype=float) for v in (a0, b0, a1, b1, q, r))
    n, m = b0.shape
    if any(x.shape != (n, n) for x in (a0, a1, q)) or b1.shape != (n, m) \
            or r.shape != (m, m):
        raise ConfigError(f"periodic LQR shapes: A0 {a0.shape}, B0 {b0.shape}, A1 {a1.shape}, "
                          f"B1 {b1.shape}, Q {q.shape}, R {r.shape} do not agree")
    a_l = a1 @ a0
    b_l = np.hstack([a1 @ b0, b1])
    q_l = q + a0.T @ q @ a0
    r_l = block_diag(r + b0.T @ q @ b0, r)
    s_l = np.hstack([a0.T @ q @ b0, np.zeros((n, m))])
    try:
        s0 = solve_discrete_are(a_l, b_l, q_l, r_l, s=s_l)
    except (np.linalg.LinAlgError, ValueError) as err:
        raise ConfigError(f"periodic LQR: no stabilizing gain for these inputs ({err}); "
                          f"open-loop multipliers |lambda| = "
                          f"{np.round(np.abs(np.linalg.eigvals(a_l)), 3).tolist()}") from None
    k1 = np.linalg.solve(r + b1.T @ s0 @ b1, b1.T @ s0 @ a1)
    s1 = q + a1.T @ s0 @ (a1 - b1 @ k1)
    s1 = 0.5 * (s1 + s1.T)
    k0 = np.linalg.solve(r + b0.T @ s1 @ b0, b0.T @ s1 @ a0)
    mults = np.linalg.eigvals((a1 - b1 @ k1) @ (a0 - b0 @ k0))
    if np.max(np.abs(mults)) >= 1.0:
        raise ConfigError(f"periodic LQR: the gains do not stabilize (max |lambda| = "
                          f"{np.max(np.abs(mults)):.3g})")
    return PeriodicLqrDesign(gains=(k0, k1), riccati=(0.5 * (s0 + s0.T), s1),
                             multipliers=np.asarray(mults, dtype=complex))


@dataclass(frozen=True)
class MidPeriodGains:
    """The half-period sampling instant of ``samples_per_period = 2`` (module notes).

    Attributes
    ----------
    gain
        (m, n) ``K1``, applied at ``t_k + T/2``.
    x_ref
        (n,) the orbit's body state at ``T/2``.
    a0, b0
        (n, n), (n, m): the first half-period's linear map.
    a1, b1
        (n, n), (n, m): the second half-period's.
    """

    gain: FloatArray
    x_ref: FloatArray
    a0: FloatArray
    b0: FloatArray
    a1: FloatArray
    b1: FloatArray

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (the gains file's ``"mid_period"``).

        Returns
        -------
        dict
            The fields as lists.
        """
        return {k: np.asarray(getattr(self, k)).tolist()
                for k in ("gain", "x_ref", "a0", "b0", "a1", "b1")}

    @classmethod
    def from_dict(cls, d: dict[str, Any], n: int, m: int) -> MidPeriodGains:
        """Read :meth:`to_dict`'s output for ``n`` states and ``m`` inputs.

        Parameters
        ----------
        d
            The dictionary.
        n, m
            States and inputs.

        Returns
        -------
        MidPeriodGains
            The half-period instant.
        """
        return cls(gain=np.array(d["gain"], float).reshape(m, n),
                   x_ref=np.array(d["x_ref"], float).reshape(n),
                   a0=np.array(d["a0"], float).reshape(n, n),
                   b0=np.array(d["b0"], float).reshape(n, m),
                   a1=np.array(d["a1"], float).reshape(n, n),
                   b1=np.array(d["b1"], float).reshape(n, m))


def bryson_weights(state_scales: Sequence[float], input_scales: Sequence[float]
                   ) -> tuple[FloatArray, FloatArray]:
    """``Q = diag(1 / s^2)``, ``R = diag(1 / r^2)`` (Bryson's rule, module notes).

    Parameters
    ----------
    state_scales
        (n,) largest wanted deviation of each state.
    input_scales
        (m,) largest wanted change of each input [rad].

    Returns
    -------
    tuple of numpy.ndarray
        ``Q`` (n, n) and ``R`` (m, m).
    """
    s = np.asarray(state_scales, dtype=float)
    r = np.asarray(input_scales, dtype=float)
    if np.any(~np.isfinite(s)) or np.any(s <= 0) or np.any(~np.isfinite(r)) or np.any(r <= 0):
        raise ConfigError(f"LQR scales {s.tolist()}, {r.tolist()}: must be > 0")
    return np.diag(1.0 / s**2), np.diag(1.0 / r**2)


@dataclass(frozen=True)
class LqrGains:
    """What a controlled flight needs: the gain and the orbit it regulates about.

    Saved as JSON beside the controlled case (:meth:`save`, :meth:`load`).

    Attributes
    ----------
    state_names, input_names
        Names of ``delta x`` (body state) and ``delta u`` (Fourier parameters).
    gain
        (m, n) ``K``.
    x_ref
        (n,) the orbit's body state at the sampling instants.
    p_ref
        (m,) the orbit's values of the input parameters [rad].
    q, r
        The weights used.
    a, b
        The linear model used.
    max_input
        Saturation of each ``|delta u_j|`` [rad].
    samples_per_period
        Sampling instants per flapping period (1: ``t_k = k T``; 2: ``t_k = k T / 2``).
    mid_period
        With 2 samples per period: the half-period instant's gain, reference state and
        half-period maps (:class:`MidPeriodGains`); ``gain``, ``x_ref`` are then the period
        start's and ``a``, ``b`` the whole period's.
    design_steps
        The central-difference steps ``a`` and ``b`` were computed with: ``{"state_step":
        state scales, "parameter_step_rad": rad}`` (empty: not recorded, the defaults of
        :mod:`papilio.control.design`); a redesign of the same orbit (the abdomen-only one of
        :mod:`papilio.control.experiments`) uses them.
    """

    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    gain: FloatArray
    x_ref: FloatArray
    p_ref: FloatArray
    q: FloatArray
    r: FloatArray
    a: FloatArray
    b: FloatArray
    max_input: float = DEFAULT_MAX_INPUT
    samples_per_period: int = 1
    mid_period: MidPeriodGains | None = None
    design_steps: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n, m = len(self.state_names), len(self.input_names)
        if np.shape(self.gain) != (m, n) or np.shape(self.x_ref) != (n,) \
                or np.shape(self.p_ref) != (m,):
            raise ConfigError(f"LQR gains: gain {np.shape(self.gain)}, x_ref "
                              f"{np.shape(self.x_ref)}, p_ref {np.shape(self.p_ref)} do not "
                              f"match {n} states and {m} inputs")
        if not (math.isfinite(self.max_input) and self.max_input > 0):
            raise ConfigError(f"LQR gains: max_input_rad = {self.max_input!r}: must be > 0")
        if self.samples_per_period not in (1, 2):
            raise ConfigError(f"LQR gains: samples_per_period = {self.samples_per_period!r}: "
                              "must be 1 (at the period starts) or 2 (also at mid-period)")
        if (self.samples_per_period == 2) != (self.mid_period is not None):
            raise ConfigError("LQR gains: samples_per_period = 2 needs the mid-period gains "
                              "(\"mid_period\") and 1 must not have them")

    def reference(self, phase: int = 0) -> tuple[FloatArray, FloatArray]:
        """``(K, x_ref)`` of sampling instant ``phase`` of the period (0: its start).

        Parameters
        ----------
        phase
            0, or 1 for the half-period instant (``samples_per_period = 2``).

        Returns
        -------
        tuple of numpy.ndarray
            The gain (m, n) and the orbit's state (n,) there.
        """
        if phase % self.samples_per_period == 0:
            return self.gain, self.x_ref
        assert self.mid_period is not None
        return self.mid_period.gain, self.mid_period.x_ref

    def delta_u(self, x: ArrayLike, phase: int = 0) -> FloatArray:
        """``delta u = clip(-K (x - x_ref), +-max_input)`` [rad] at instant ``phase``.

        Parameters
        ----------
        x
            (n,) body state.
        phase
            Sampling instant within the period (:meth:`reference`).

        Returns
        -------
        numpy.ndarray
            (m,) the input change [rad].
        """
        k, ref = self.reference(phase)
        du = -k @ (np.asarray(x, dtype=float) - ref)
        return np.clip(du, -self.max_input, self.max_input)

    @property
    def closed_loop_multipliers(self) -> FloatArray:
        """Eigenvalues of the closed-loop monodromy: ``A - B K``, or with two instants
        ``(A1 - B1 K1)(A0 - B0 K0)``."""
        mp = self.mid_period
        if mp is None:
            return np.linalg.eigvals(self.a - self.b @ self.gain)
        return np.linalg.eigvals((mp.a1 - mp.b1 @ mp.gain) @ (mp.a0 - mp.b0 @ self.gain))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (the gains file's contents).

        Returns
        -------
        dict
            The gains file's contents.
        """
        return {
            "law": "lqr",
            "reference": "Senda et al. 2012 §6: delta u(t_k) = -K delta x(t_k)",
            "state_names": list(self.state_names),
            "input_names": list(self.input_names),
            "gain": np.asarray(self.gain).tolist(),
            "x_ref": np.asarray(self.x_ref).tolist(),
            "p_ref": np.asarray(self.p_ref).tolist(),
            "Q": np.asarray(self.q).tolist(),
            "R": np.asarray(self.r).tolist(),
            "A": np.asarray(self.a).tolist(),
            "B": np.asarray(self.b).tolist(),
            "max_input_rad": float(self.max_input),
            "samples_per_period": int(self.samples_per_period),
            "closed_loop_multipliers": [[float(z.real), float(z.imag)]
                                        for z in self.closed_loop_multipliers],
            **({"mid_period": self.mid_period.to_dict()} if self.mid_period else {}),
            **({"design_steps": dict(self.design_steps)} if self.design_steps else {}),
        }

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the gains file (JSON, atomically).

        Parameters
        ----------
        path
            The gains file to write.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        from papilio.files import atomic_write_text

        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        return atomic_write_text(p, json.dumps(self.to_dict(), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> LqrGains:
        """Read a gains file.

        Raises
        ------
        ConfigError
            If it cannot be read or lacks a field (the message names the file and field).

        Parameters
        ----------
        path
            The gains file (JSON).

        Returns
        -------
        LqrGains
            The gains.
        """
        p = Path(path)
        try:
            d = json.loads(p.read_text(encoding="utf-8"))
        except OSError as err:
            raise ConfigError(f"control.gains = {str(p)!r}: cannot be read "
                              f"({err.strerror})") from None
        except json.JSONDecodeError as err:
            raise ConfigError(f"control.gains = {str(p)!r}: not valid JSON ({err})") from None
        try:
            n, m = len(d["state_names"]), len(d["input_names"])
            mid = (MidPeriodGains.from_dict(d["mid_period"], n, m) if "mid_period" in d
                   else None)
            return cls(
                state_names=tuple(d["state_names"]), input_names=tuple(d["input_names"]),
                gain=np.array(d["gain"], dtype=float).reshape(len(d["input_names"]),
                                                               len(d["state_names"])),
                x_ref=np.array(d["x_ref"], dtype=float), p_ref=np.array(d["p_ref"], dtype=float),
                q=np.array(d["Q"], dtype=float), r=np.array(d["R"], dtype=float),
                a=np.array(d["A"], dtype=float), b=np.array(d["B"], dtype=float),
                max_input=float(d.get("max_input_rad", DEFAULT_MAX_INPUT)),
                samples_per_period=int(d.get("samples_per_period", 1)), mid_period=mid,
                design_steps={str(k): float(v) for k, v in d.get("design_steps", {}).items()},
            )
        except (KeyError, TypeError, ValueError) as err:
            raise ConfigError(f"control.gains = {str(p)!r}: missing or bad field "
                              f"({err})") from None
