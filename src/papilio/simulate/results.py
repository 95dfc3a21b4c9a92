"""The results dataset (``results.nc``) built from the step loop's records.

The variables, their dimensions, units (one each), ``long_name`` and frames are those of
:data:`papilio.outputs.VARIABLES` (documented in docs/outputs.md, generated from it); the
generalized quantities are written as ``*_translation`` [m, N, ...] and ``*_rotation``
[rad, N m, ...] pairs, joined back by :func:`papilio.outputs.generalized`.

Sign of the pitching moment: nose-up positive. The butterfly heads upstream (``-e_x``) with
``y`` up, so a nose-up rotation is about ``-e_z`` (lab), i.e. about ``j_I`` of Yokoyama et al.
2013's inertial frame, the axis of ``theta_t``; ``pitching_moment = -M_z(lab)`` (which is also
the thoracic component ``tau_air[phi_t2]`` of Yokoyama et al. 2013 when ``phi_t1 = 0``). The
same holds for ``sensor_torque`` (``-tau_cont[phi_t2]``: the longitudinal torque the butterfly
exerts on the force sensor, nose-up positive).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from papilio.dynamics import BODY_NAMES, COORDINATE_NAMES
from papilio.kinematics import SYMMETRIC_ANGLE_NAMES, joint_to_symmetric_angles
from papilio.outputs import DIMENSIONS, N_TRANSLATIONS, VARIABLES, split_names
from papilio.simulate.loop import StepRecord
from papilio.simulate.system import MultibodySystem

if TYPE_CHECKING:  # xarray (with pandas) costs ~0.5 s to import: only when results are built
    import xarray as xr

FloatArray = NDArray[np.float64]

AXES: tuple[str, str, str] = ("x", "y", "z")
#: Coordinates (indices in q) that carry each symmetric joint angle's power (left + right).
ANGLE_COORDINATES: dict[str, tuple[int, ...]] = {
    "beta": (9, 12),
    "theta_a": (6, 7, 8),
    "eta": (10, 13),
    "theta": (11, 14),
}


def _symmetric_rates(qd: FloatArray) -> FloatArray:
    """(beta, theta_a, eta, theta) rates from (..., 15) rates (left wing: Yokoyama et al. 2013)."""
    return np.stack([qd[..., 9], -qd[..., 8], -qd[..., 10], -qd[..., 11]], axis=-1)


def full_arrays(records: Sequence[StepRecord], system: MultibodySystem) -> dict[str, FloatArray]:
    """Stack the records and express them in the 15 coordinates of Yokoyama et al. 2013.

    Parameters
    ----------
    records : sequence of StepRecord
        The loop's records, in time order.
    system : MultibodySystem
        The system the records belong to.

    Returns
    -------
    dict
        ``t`` (N,), ``q``, ``qd``, ``qdd``, ``tau_air``, ``tau_extra``, ``tau_cont`` (N, 15),
        ``force``, ``moment`` (N, 3), ``body_force`` (N, 4, 3).
    """
    out: dict[str, list[Any]] = {k: [] for k in ("t", "q", "qd", "qdd", "tau_air", "tau_extra",
                                                 "tau_cont", "force", "moment", "body_force")}
    for r in records:
        q15, qd15 = system.to_full(r.q, r.qd)
        out["t"].append(r.t)
        out["q"].append(q15)
        out["qd"].append(qd15)
        out["qdd"].append(system.full_rates(r.qdd))
        out["tau_air"].append(system.full_force(r.tau_air))
        out["tau_extra"].append(system.full_force(r.tau_extra))
        out["tau_cont"].append(system.full_force(r.tau_cont))
        out["force"].append(r.force)
        out["moment"].append(r.moment)
        out["body_force"].append(r.body_force)
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def build_dataset(
    records: Sequence[StepRecord],
    system: MultibodySystem,
    attrs: Mapping[str, Any],
    tethered: bool = False,
) -> xr.Dataset:
    """The results dataset of a run.

    Parameters
    ----------
    records
        The loop's records, in time order.
    system
        The multibody system the records belong to.
    attrs
        Global attributes (case, mode, preset, ...; docs/outputs.md).
    tethered
        Add ``sensor_force`` and ``sensor_torque``.

    Returns
    -------
    xarray.Dataset
        The dataset (``results.nc`` schema).
    """
    import xarray as xr

    a = full_arrays(records, system)
    model = system.full_model
    q, qd = a["q"], a["qd"]
    n = len(a["t"])
    ek = np.array([model.kinetic_energy(q[i], qd[i]) for i in range(n)])
    ep = np.array([model.potential_energy(q[i]) for i in range(n)])
    com = np.array([model.center_of_mass(q[i], frame="lab") for i in range(n)]).reshape(n, 3)
    tau_cont = a["tau_cont"]
    power_joint = np.stack(
        [np.sum(tau_cont[:, list(ix)] * qd[:, list(ix)], axis=1)
         for ix in ANGLE_COORDINATES.values()], axis=1
    ) if n else np.zeros((0, 4))

    zeros4 = np.zeros((0, 4))
    tau_air, tau_extra = a["tau_air"], a["tau_extra"]
    data: dict[str, FloatArray] = {
        "joint_angles": joint_to_symmetric_angles(q[:, 6:]) if n else zeros4,
        "joint_rates": _symmetric_rates(qd) if n else zeros4,
        "aero_force": a["force"],
        "aero_moment": a["moment"],
        "lift": a["force"][:, 1] if n else np.zeros(0),
        "drag": a["force"][:, 0] if n else np.zeros(0),
        "pitching_moment": -a["moment"][:, 2] if n else np.zeros(0),
        "body_force": a["body_force"].reshape(n, 4, 3),
        "power_air": np.sum(tau_air * qd, axis=1),
        "power_1": np.sum(tau_cont[:, :6] * qd[:, :6], axis=1),
        "power_2": np.sum(tau_cont[:, 6:] * qd[:, 6:], axis=1),
        "power_joint": power_joint,
        "power_extra": np.sum(tau_extra * qd, axis=1),
        "energy_kinetic": ek,
        "energy_potential": ep,
        "energy_mechanical": ek + ep,
        "center_of_mass": com,
    }
    if tethered:
        data["sensor_force"] = -tau_cont[:, :3]
        data["sensor_torque"] = -tau_cont[:, 4]
    generalized = {"q": q, "qd": qd, "qdd": a["qdd"], "tau_air": tau_air,
                   "tau_cont": tau_cont, "tau_extra": tau_extra}
    for name, values in generalized.items():
        values = values.reshape(n, len(COORDINATE_NAMES))
        n_t, n_r = split_names(name)
        data[n_t], data[n_r] = values[:, :N_TRANSLATIONS], values[:, N_TRANSLATIONS:]
    unknown = sorted(set(data) - {v.name for v in VARIABLES})
    if unknown:  # a variable without a unit and a line in docs/outputs.md is a bug here
        raise KeyError(f"results variables {unknown} are not in papilio.outputs.VARIABLES")
    variables = {}
    for spec in VARIABLES:  # the schema's order, units and names
        if spec.name not in data:
            continue  # e.g. the sensor of a run that is not tethered
        var_attrs = {"units": spec.units, "long_name": spec.long_name}
        if spec.frame:
            var_attrs["frame"] = spec.frame
        variables[spec.name] = xr.Variable(spec.dims, data[spec.name], attrs=var_attrs)

    def label(dim: str, values: Sequence[str]) -> xr.Variable:
        return xr.Variable((dim,), list(values), attrs={"long_name": DIMENSIONS[dim][1]})

    coords = {
        "time": xr.Variable(("time",), a["t"] if n else np.zeros(0),
                            attrs={"units": "s", "long_name": DIMENSIONS["time"][1],
                                   "standard_name": "time"}),
        "translation": label("translation", COORDINATE_NAMES[:N_TRANSLATIONS]),
        "rotation": label("rotation", COORDINATE_NAMES[N_TRANSLATIONS:]),
        "angle": label("angle", SYMMETRIC_ANGLE_NAMES),
        "axis": label("axis", AXES),
        "body": label("body", BODY_NAMES),
    }
    import papilio

    created = datetime.now(UTC).isoformat(timespec="seconds")
    # CF global attributes (CF-1.10 sec. 2.6.2) where they apply
    attributes = {"Conventions": "CF-1.10",
                  "title": f"papilio simulation {attrs.get('case', '')}".strip(),
                  "history": f"{created} papilio {papilio.__version__}",
                  "papilio_version": papilio.__version__, "created": created}
    attributes.update({k: _attr(v) for k, v in attrs.items()})
    return xr.Dataset(variables, coords=coords, attrs=attributes)


def _attr(value: Any) -> Any:
    """netCDF-friendly attribute value (no None, no bools)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return int(value)
    return value


#: The netCDF engine of ``results.nc``: netCDF4/HDF5 through the netCDF-C library's Python
#: binding (netCDF4; its wheels carry the library). h5netcdf wrote the same format at about
#: 0.2 s per results file, 85% of a quick sweep point; netCDF4 writes it in 0.03 s.
NETCDF_ENGINE = "netcdf4"


def write_dataset(dataset: xr.Dataset, path: str) -> str:
    """Write ``dataset`` to ``path`` (netCDF4/HDF5) through a temporary file.

    The file appears only complete: it is written next to ``path`` and renamed over it.

    Parameters
    ----------
    dataset : xarray.Dataset
        The results.
    path : str
        Destination.

    Returns
    -------
    str
        The engine used, :data:`NETCDF_ENGINE`.
    """
    from papilio.files import atomic_output

    with atomic_output(path) as tmp:
        dataset.to_netcdf(tmp, engine=NETCDF_ENGINE)
    return NETCDF_ENGINE
