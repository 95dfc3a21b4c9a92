"""Checks of a flight's results shared by tests in several folders (imported as
``flight_checks``: pytest puts ``tests/`` on the import path through its conftest)."""

from __future__ import annotations

from typing import Any

import numpy as np


def assert_com_obeys_newton(ds: Any, case: Any, rel_tolerance: float) -> np.ndarray:
    """After the release the whole animal obeys Newton: ``m dv_com = (F_air - m g e_y) dt``
    over the free part of a run, integrated (the finite-difference accelerations of the
    recorded centre of mass telescope to the change of its velocity; midpoint rule for the
    loads).

    Parameters
    ----------
    ds
        The run's results dataset (``time`` [s], ``center_of_mass`` [m], ``aero_force`` [N],
        lab axes x downstream, y up).
    case
        Its case (``dt``, ``butterfly.total_mass``, ``flow.gravity``).
    rel_tolerance
        Allowed difference, as a fraction of the largest component of the impulse.

    Returns
    -------
    numpy.ndarray
        (3,) the velocity change of the centre of mass [m/s].
    """
    t = ds["time"].values
    free = t > -1e-12
    dt = case.dt
    c = ds["center_of_mass"].values[free]
    m = case.butterfly.total_mass
    dv = (c[-1] - c[-2]) / dt - (c[1] - c[0]) / dt
    impulse = (ds["aero_force"].values[free][1:-1].sum(axis=0) * dt / m
               + np.array([0.0, -case.flow.gravity, 0.0]) * dt * (len(c) - 2))
    np.testing.assert_allclose(dv, impulse, rtol=0, atol=rel_tolerance * np.abs(impulse).max())
    return dv
