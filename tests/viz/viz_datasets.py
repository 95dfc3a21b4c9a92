"""Synthetic results datasets in the results schema (papilio.outputs), for figure tests.

A module of its own, not the conftest: test files import it by a name no other test folder
uses (``from conftest import ...`` picks whichever folder's conftest pytest loaded last).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from papilio.outputs import split_names

COORDINATE_NAMES = (
    "x_t", "y_t", "z_t", "phi_t1", "phi_t2", "phi_t3", "phi_a1", "phi_a2", "phi_a3",
    "phi_wl1", "phi_wl2", "phi_wl3", "phi_wr1", "phi_wr2", "phi_wr3",
)
ANGLES = ("beta", "theta_a", "eta", "theta")
AXES = ("x", "y", "z")
BODIES = ("thorax", "abdomen", "wing_left", "wing_right")
PERIOD = 0.136


def make_dataset(mode: str = "prescribed", n_time: int = 41, flaps: int = 1) -> xr.Dataset:
    """A small dataset with every schema variable filled with smooth periodic data."""
    t = np.linspace(0.0, flaps * PERIOD, n_time)
    w = 2 * np.pi / PERIOD
    s, c = np.sin(w * t), np.cos(w * t)
    ja = np.stack([np.radians(60) * c + 0.3, 0.2 * s, 0.1 * np.sin(2 * w * t), 0.4 * s], -1)
    q = np.zeros((n_time, 15))
    if mode != "tethered":
        q[:, 0] = 2e-3 * s
        q[:, 1] = 5e-3 * c
        q[:, 4] = np.radians(20) + 0.2 * s
    else:
        q[:, 4] = np.radians(20)
    q[:, 8] = -ja[:, 1]
    q[:, 9], q[:, 10], q[:, 11] = ja[:, 0] + np.pi, -ja[:, 2], -ja[:, 3]
    q[:, 12], q[:, 13], q[:, 14] = -ja[:, 0], -ja[:, 2], ja[:, 3]
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    tau = 1e-5 * np.stack([np.sin(w * t + k) for k in range(15)], -1)
    force = np.stack([1e-3 * s, 3e-3 * (1 + c), np.zeros_like(t)], -1)
    moment = np.stack([np.zeros_like(t), np.zeros_like(t), 2e-5 * s], -1)

    def var(dims: tuple[str, ...], values: np.ndarray, units: str, name: str, **kw: str):
        return xr.Variable(dims, values, {"units": units, "long_name": name, **kw})

    data = {}
    for name, values, (u_t, u_r) in (("q", q, ("m", "rad")), ("qd", qd, ("m/s", "rad/s")),
                                     ("qdd", qdd, ("m/s^2", "rad/s^2")),
                                     ("tau_air", tau, ("N", "N m")),
                                     ("tau_cont", 2 * tau, ("N", "N m"))):
        n_t, n_r = split_names(name)
        data[n_t] = var(("time", "translation"), values[:, :3], u_t, name)
        data[n_r] = var(("time", "rotation"), values[:, 3:], u_r, name)
    data.update({
        "joint_angles": var(("time", "angle"), ja, "rad", "symmetric joint angles"),
        "joint_rates": var(("time", "angle"), np.gradient(ja, t, axis=0), "rad/s", "rates"),
        "aero_force": var(("time", "axis"), force, "N", "aerodynamic force", frame="lab"),
        "aero_moment": var(("time", "axis"), moment, "N m", "aerodynamic moment", frame="lab"),
        "lift": var(("time",), force[:, 1], "N", "lift"),
        "drag": var(("time",), force[:, 0], "N", "drag"),
        "pitching_moment": var(("time",), moment[:, 2], "N m", "pitching moment"),
        "body_force": var(("time", "body", "axis"),
                          np.repeat(force[:, None, :] / 2, 4, axis=1), "N", "body force",
                          frame="lab"),
        "power_air": var(("time",), -1e-3 * (1 + s**2), "W", "power of the air"),
        "power_1": var(("time",), 1e-5 * s, "W", "power of the extra control"),
        "power_2": var(("time",), 1e-3 * (1 + s**2), "W", "power of the joints"),
        "power_joint": var(("time", "angle"), 2.5e-4 * np.stack([1 + s**2] * 4, -1), "W",
                           "power per joint angle"),
        "energy_kinetic": var(("time",), 1e-5 * (1 + s**2), "J", "kinetic energy"),
        "energy_potential": var(("time",), 1e-5 * c, "J", "potential energy"),
    })
    if mode == "tethered":
        data["sensor_force"] = var(("time", "axis"), force - [0, 3.3e-3, 0], "N",
                                   "sensor force", frame="lab")
        data["sensor_torque"] = var(("time",), moment[:, 2] + 2.5e-5, "N m", "sensor torque")
    attrs = {
        "case": "synthetic", "mode": mode, "preset": "parantica_sita_b", "aerodynamics": "vlm",
        "wake": "free", "period_s": PERIOD, "flaps": flaps, "dt_s": float(t[1] - t[0]),
        "flight_speed_m_s": 1.6, "density_kg_m3": 1.225, "weight_N": 3.3e-3, "St": 0.3,
        "Re": 1500.0, "k": 0.4, "Fr": 1.0, "papilio_version": "0.1.0",
        "created": "2026-12-13T00:00:00",
    }
    coords = {
        "time": ("time", t, {"units": "s", "long_name": "time"}),
        "translation": ("translation", list(COORDINATE_NAMES[:3])),
        "rotation": ("rotation", list(COORDINATE_NAMES[3:])),
        "angle": ("angle", list(ANGLES)),
        "axis": ("axis", list(AXES)),
        "body": ("body", list(BODIES)),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)
