"""From the four symmetric joint angles to the nine joint Euler angles (Yokoyama et al. 2013 II B).

Bilaterally symmetric flapping leaves four independent joint angles, in this order
(:data:`SYMMETRIC_ANGLE_NAMES`):

``beta``     approximate flapping angle (positive: wings up),
``theta_a``  abdominal pitch (positive: the abdomen's posterior end up),
``eta``      approximate lead-lag angle (positive: wing tips forward),
``theta``    approximate feathering angle (positive: leading edges up).

Each joint frame is oriented from the thorax frame by 1-3-2 Euler angles (about ``i_t``, the new
``k'``, the new ``j''``; :mod:`papilio.dynamics.frames`), and

    phi_a  = (0, 0, -theta_a),
    phi_wl = (beta + pi, -eta, -theta),
    phi_wr = (-beta, -eta, theta).

The nine angles are stacked ``(phi_a, phi_wl, phi_wr)`` (the order of Yokoyama et al. 2013's
``theta_2`` and of :attr:`papilio.morphology.Butterfly.joints`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Names of the four symmetric joint angles, in array order.
SYMMETRIC_ANGLE_NAMES: tuple[str, ...] = ("beta", "theta_a", "eta", "theta")
#: Names of the nine joint Euler angles, in array order.
JOINT_ANGLE_NAMES: tuple[str, ...] = (
    "phi_a1", "phi_a2", "phi_a3",
    "phi_wl1", "phi_wl2", "phi_wl3",
    "phi_wr1", "phi_wr2", "phi_wr3",
)

#: (9, 4) linear part of the symmetric map ``phi = SYMMETRIC_MAP @ (beta, theta_a, eta, theta)
#: + SYMMETRIC_OFFSET`` (Senda et al. 2012's longitudinal restriction; also used by
#: :data:`papilio.dynamics.RESTRICTION_MATRIX`).
_MAP = np.zeros((9, 4))
_MAP[2, 1] = -1.0  # phi_a3 = -theta_a
_MAP[3, 0] = 1.0  # phi_wl1 = beta + pi
_MAP[4, 2] = -1.0  # phi_wl2 = -eta
_MAP[5, 3] = -1.0  # phi_wl3 = -theta
_MAP[6, 0] = -1.0  # phi_wr1 = -beta
_MAP[7, 2] = -1.0  # phi_wr2 = -eta
_MAP[8, 3] = 1.0  # phi_wr3 = theta
_OFFSET = np.zeros(9)
_OFFSET[3] = math.pi
_MAP.setflags(write=False)
_OFFSET.setflags(write=False)
SYMMETRIC_MAP = _MAP
#: (9,) offset [rad] of the symmetric map (``phi_wl1 = beta + pi``).
SYMMETRIC_OFFSET = _OFFSET


@dataclass(frozen=True)
class JointAngles:
    """The nine joint Euler angles and their first two time derivatives.

    Attributes
    ----------
    angles
        ``(..., 9)`` ``(phi_a, phi_wl, phi_wr)`` [rad], 1-3-2 Euler angles from the thorax frame.
    rates
        ``(..., 9)`` time derivatives [rad/s].
    accelerations
        ``(..., 9)`` second time derivatives [rad/s^2].
    """

    angles: FloatArray
    rates: FloatArray
    accelerations: FloatArray

    def joint(self, child: str) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(angles, rates, accelerations)``, each ``(..., 3)``, of one joint.

        Parameters
        ----------
        child
            ``"abdomen"``, ``"wing_left"`` or ``"wing_right"``.

        Returns
        -------
        tuple of numpy.ndarray
            Angles [rad], rates [rad/s] and accelerations [rad/s^2].
        """
        index = {"abdomen": 0, "wing_left": 1, "wing_right": 2}
        if child not in index:
            raise KeyError(f"joint {child!r}: must be one of {tuple(index)}")
        s = slice(3 * index[child], 3 * index[child] + 3)
        return self.angles[..., s], self.rates[..., s], self.accelerations[..., s]


def symmetric_to_joint_angles(
    q: ArrayLike, qd: ArrayLike | None = None, qdd: ArrayLike | None = None
) -> JointAngles:
    """Map the symmetric angles (and rates, accelerations) to the nine joint Euler angles.

    Parameters
    ----------
    q
        ``(..., 4)`` ``(beta, theta_a, eta, theta)`` [rad].
    qd, qdd
        ``(..., 4)`` their first and second time derivatives [rad/s, rad/s^2]; zeros if omitted.

    Returns
    -------
    JointAngles
        ``(..., 9)`` angles, rates and accelerations.
    """
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise ValueError(f"symmetric angles must have shape (..., 4), got {q.shape}")
    qd = np.zeros_like(q) if qd is None else np.asarray(qd, dtype=float)
    qdd = np.zeros_like(q) if qdd is None else np.asarray(qdd, dtype=float)
    return JointAngles(angles=q @ _MAP.T + _OFFSET, rates=qd @ _MAP.T,
                       accelerations=qdd @ _MAP.T)


def joint_to_symmetric_angles(phi: ArrayLike) -> FloatArray:
    """Recover ``(beta, theta_a, eta, theta)`` [rad] from ``(..., 9)`` symmetric joint angles.

    Uses the left-wing and abdomen components as Yokoyama et al. 2013 does for its torques (Sec. III
    B 1): ``theta_a = -phi_a3``, ``beta = phi_wl1 - pi``, ``eta = -phi_wl2``, ``theta = -phi_wl3``.

    Parameters
    ----------
    phi
        ``(..., 9)`` joint Euler angles [rad].

    Returns
    -------
    numpy.ndarray
        ``(..., 4)`` ``(beta, theta_a, eta, theta)`` [rad].
    """
    p = np.asarray(phi, dtype=float)
    return np.stack([p[..., 3] - math.pi, -p[..., 2], -p[..., 4], -p[..., 5]], axis=-1)


class SymmetricJointAngles:
    """Base of the joint trajectories: :meth:`joint_angles` from the subclass's symmetric angles.

    The butterfly flaps symmetrically, so every trajectory prescribes the four symmetric angles
    ``(beta, theta_a, eta, theta)`` and maps them to the nine joint Euler angles the same way
    (:func:`symmetric_to_joint_angles`); this class holds that mapping once for
    :class:`~papilio.kinematics.FourierJointKinematics`,
    :class:`~papilio.kinematics.SampledJointKinematics` and
    :class:`~papilio.kinematics.FeiYangKinematics`.
    """

    __slots__ = ()

    def joint_angles(self, t: ArrayLike) -> JointAngles:
        """The nine joint Euler angles, rates and accelerations at times ``t`` [s].

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        JointAngles
            Angles [rad], rates [rad/s], accelerations [rad/s^2].
        """
        return symmetric_to_joint_angles(*self.symmetric_angles(t))


@runtime_checkable
class JointTrajectory(Protocol):
    """Anything that prescribes the four symmetric joint angles as functions of time.

    Implemented by :class:`~papilio.kinematics.FourierJointKinematics`,
    :class:`~papilio.kinematics.SampledJointKinematics` and
    :class:`~papilio.kinematics.FeiYangKinematics`.
    """

    @property
    def period(self) -> float:
        """Period [s] of the motion."""
        ...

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
        ...

    def joint_angles(self, t: ArrayLike) -> JointAngles:
        """The nine joint Euler angles and derivatives at times ``t`` [s].

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        JointAngles
            Angles [rad], rates [rad/s], accelerations [rad/s^2].
        """
        ...
