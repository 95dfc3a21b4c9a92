"""What a run writes: the ``results.nc`` variables (one unit each) and the summary keys.

One table per output, read by the writer and by the documentation:
:func:`papilio.simulate.results.build_dataset` takes each variable's dimensions, units,
``long_name`` and frame from :data:`VARIABLES`, and ``docs/outputs.md`` is generated from this
module (:mod:`papilio.docs_gen`), so the reference cannot drift from the files.

One unit per variable (CF-1.10 sec. 3.1): the generalized quantities of Yokoyama et al. 2013
(15 coordinates: the thorax COM position ``x_t, y_t, z_t`` [m] and 12 angles [rad]) are split
into a ``*_translation`` variable over the ``translation`` dimension (lengths, forces) and a
``*_rotation`` variable over ``rotation`` (angles, torques). :func:`generalized` joins them back
into one (time, coordinate) array in Yokoyama et al. 2013's order, which is what the analyses
index (``q[:, 4]`` is ``theta_t = phi_t2``).

This module imports nothing heavy (numpy; xarray only inside :func:`generalized`), so the
figures (:mod:`papilio.viz`) read the schema without importing the simulation.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Frame attribute of vectors in the laboratory axes.
LAB = "lab (x downstream, y up, z = x cross y)"
#: Frame attribute of generalized forces (conjugate to the generalized coordinates).
GENERALIZED_FRAME = "generalized (conjugate to q)"

#: Dimensions of ``results.nc``: name -> (units of the coordinate variable or "", long_name).
DIMENSIONS: dict[str, tuple[str, str]] = {
    "time": ("s", "time (free flight: 0 at the release, the prescribed lead-in before it)"),
    "translation": ("", "translational generalized coordinate: thorax COM x_t, y_t, z_t "
                        "(lab axes; Yokoyama et al. 2013 order 0-2)"),
    "rotation": ("", "rotational generalized coordinate: phi_t1..3, phi_a1..3, phi_wl1..3, "
                     "phi_wr1..3 (Yokoyama et al. 2013 order 3-14)"),
    "angle": ("", "symmetric joint angle (beta, theta_a, eta, theta)"),
    "axis": ("", "lab axis (x downstream, y up, z = x cross y)"),
    "body": ("", "rigid body (thorax, abdomen, wing_left, wing_right)"),
}

#: The 15 generalized coordinates in Yokoyama et al. 2013's order (the labels of
#: ``translation`` + ``rotation``; equal to :data:`papilio.dynamics.COORDINATE_NAMES`, which a
#: test checks: this module must not import the dynamics).
GENERALIZED_COORDINATES: tuple[str, ...] = (
    "x_t", "y_t", "z_t", "phi_t1", "phi_t2", "phi_t3", "phi_a1", "phi_a2", "phi_a3",
    "phi_wl1", "phi_wl2", "phi_wl3", "phi_wr1", "phi_wr2", "phi_wr3",
)
#: Number of translational generalized coordinates (x_t, y_t, z_t), first in the order.
N_TRANSLATIONS = 3


@dataclass(frozen=True)
class Variable:
    """One data variable of ``results.nc``.

    Attributes
    ----------
    name
        Variable name.
    dims
        Its dimensions (names in :data:`DIMENSIONS`).
    units
        Its one unit (parseable by pint and UDUNITS).
    long_name
        What it is.
    frame
        Axes of a vector ("" for scalars).
    when
        "" when every run writes it, else the runs that do (e.g. ``"tethered"``).
    """

    name: str
    dims: tuple[str, ...]
    units: str
    long_name: str
    frame: str = ""
    when: str = ""


#: Generalized quantities: name -> (translation units, rotation units, long_name, frame).
GENERALIZED: dict[str, tuple[str, str, str, str]] = {
    "q": ("m", "rad", "generalized coordinates (Yokoyama et al. 2013 theta)", ""),
    "qd": ("m/s", "rad/s", "generalized velocities", ""),
    "qdd": ("m/s^2", "rad/s^2", "generalized accelerations", ""),
    "tau_air": ("N", "N m", "aerodynamic generalized force", GENERALIZED_FRAME),
    "tau_cont": ("N", "N m", "control generalized force: thorax tau_cont1, joints tau_cont2 "
                             "(zero on free coordinates)", GENERALIZED_FRAME),
    "tau_extra": ("N", "N m", "other known generalized forces (springs, dampers)",
                  GENERALIZED_FRAME),
}


def split_names(name: str) -> tuple[str, str]:
    """The two ``results.nc`` variables of a generalized quantity.

    Parameters
    ----------
    name : str
        A key of :data:`GENERALIZED` (``"q"``, ``"tau_cont"``, ...).

    Returns
    -------
    tuple of str
        ``(name + "_translation", name + "_rotation")``.
    """
    return f"{name}_translation", f"{name}_rotation"


def _generalized_variables() -> list[Variable]:
    out = []
    for name, (u_t, u_r, long_name, frame) in GENERALIZED.items():
        n_t, n_r = split_names(name)
        out.append(Variable(n_t, ("time", "translation"), u_t,
                            f"{long_name}, translational part (x_t, y_t, z_t)", frame))
        out.append(Variable(n_r, ("time", "rotation"), u_r,
                            f"{long_name}, rotational part (phi_t1 .. phi_wr3)", frame))
    return out


#: Every data variable of ``results.nc``, in the order written.
VARIABLES: tuple[Variable, ...] = (
    *_generalized_variables(),
    Variable("joint_angles", ("time", "angle"), "rad",
             "symmetric joint angles (beta, theta_a, eta, theta)"),
    Variable("joint_rates", ("time", "angle"), "rad/s", "rates of the symmetric joint angles"),
    Variable("aero_force", ("time", "axis"), "N", "total aerodynamic force on the animal", LAB),
    Variable("aero_moment", ("time", "axis"), "N m",
             "aerodynamic moment about the thorax centre of mass", LAB),
    Variable("lift", ("time",), "N", "aerodynamic lift (force component up, +y)", LAB),
    Variable("drag", ("time",), "N", "aerodynamic drag (force component downstream, +x)", LAB),
    Variable("pitching_moment", ("time",), "N m",
             "aerodynamic pitching moment about the thorax COM, nose-up positive "
             "(about -z lab = j_I)", LAB),
    Variable("body_force", ("time", "body", "axis"), "N", "aerodynamic force on each body", LAB),
    Variable("power_air", ("time",), "W", "aerodynamic power tau_air . qd"),
    Variable("power_1", ("time",), "W", "power of the extra thorax control tau_cont1 . qd_1"),
    Variable("power_2", ("time",), "W", "power of the joint control tau_cont2 . qd_2"),
    Variable("power_joint", ("time", "angle"), "W",
             "joint control power per symmetric angle (left + right wing)"),
    Variable("power_extra", ("time",), "W", "power of the other known forces (springs, dampers)"),
    Variable("energy_kinetic", ("time",), "J", "kinetic energy"),
    Variable("energy_potential", ("time",), "J", "gravitational potential energy (zero at y = 0)"),
    Variable("energy_mechanical", ("time",), "J", "mechanical energy (kinetic + potential)"),
    Variable("center_of_mass", ("time", "axis"), "m", "centre of mass of the animal", LAB),
    Variable("sensor_force", ("time", "axis"), "N",
             "force on the tether sensor -tau_cont1 (x streamwise, y upward)", LAB, "tethered"),
    Variable("sensor_torque", ("time",), "N m",
             "longitudinal torque on the sensor -tau_cont1[phi_t2], nose-up positive", "",
             "tethered"),
)

#: :data:`VARIABLES` by name.
VARIABLE_BY_NAME: dict[str, Variable] = {v.name: v for v in VARIABLES}


def generalized(ds: Any, name: str) -> Any:
    """A generalized quantity as one (time, coordinate) array, Yokoyama et al. 2013 order.

    Joins ``name_translation`` and ``name_rotation`` (:func:`split_names`) along a
    ``coordinate`` dimension labelled :data:`GENERALIZED_COORDINATES`, so that
    ``generalized(ds, "q")[:, 4]`` is ``theta_t`` and ``.sel(coordinate="phi_t2")`` works.
    The joined array has no ``units`` attribute (it mixes two); it carries
    ``units_translation`` and ``units_rotation``. A dataset written before the split (one
    ``name`` variable over ``coordinate``) is returned as it is.

    Parameters
    ----------
    ds : xarray.Dataset
        A results dataset.
    name : str
        A key of :data:`GENERALIZED`.

    Returns
    -------
    xarray.DataArray
        (time, coordinate) values.
    """
    import xarray as xr

    if name in ds.variables:
        return ds[name]
    n_t, n_r = split_names(name)
    if n_t not in ds.variables or n_r not in ds.variables:
        raise KeyError(f"results dataset has no {n_t} / {n_r}")
    values = np.concatenate([np.asarray(ds[n_t].values), np.asarray(ds[n_r].values)], axis=-1)
    coords = {"coordinate": list(GENERALIZED_COORDINATES)}
    if "time" in ds.coords:
        coords["time"] = ds["time"].values
    u_t, u_r, long_name, _ = GENERALIZED[name]
    out = xr.DataArray(values, dims=("time", "coordinate"), coords=coords, attrs={
        "long_name": long_name, "units_translation": u_t, "units_rotation": u_r})
    return out.rename(name)


#: Keys of the run summary (``papilio run --json``, ``summary.json`` of the demo):
#: name -> (unit, runs that have it (a key of :data:`SUMMARY_WHEN`), meaning). Means are over
#: the last complete flap.
SUMMARY_KEYS: dict[str, tuple[str, str, str]] = {
    "case": ("", "", "case name"),
    "mode": ("", "", "run mode (tethered, prescribed, free_flight, attitude_prescribed)"),
    "aerodynamics": ("", "", "aerodynamics model (vlm, quasi-steady, navier-stokes, none)"),
    "wake": ("", "", "wake model of the vortex lattice (free, rigid, none; none for others)"),
    "leading_edge": ("", "", "leading-edge model of the vortex lattice (\"\" for others)"),
    "period_s": ("s", "", "flapping period T"),
    "dt_s": ("s", "", "time step"),
    "flaps": ("", "", "simulated flaps (free flight: after the release)"),
    "t_end_s": ("s", "", "last time of the run (free flight: from the release)"),
    "mean_lift_N": ("N", "", "mean aerodynamic force up (+y lab)"),
    "mean_drag_N": ("N", "", "mean aerodynamic force downstream (+x lab): positive is drag, "
                             "negative is thrust"),
    "mean_pitching_moment_Nm": ("N m", "", "mean aerodynamic moment about the thorax COM, "
                                           "nose-up positive"),
    "weight_N": ("N", "", "weight m g of the animal"),
    "lift_to_weight": ("", "", "mean_lift_N / weight_N"),
    "St": ("", "", "Strouhal number (Yokoyama et al. 2013 Sec. II B)"),
    "Re": ("", "", "Reynolds number on the mean chord"),
    "k": ("", "", "reduced frequency (NaN without a free stream)"),
    "Fr": ("", "", "Froude number"),
    "mean_power_air_W": ("W", "", "mean aerodynamic power tau_air . qd"),
    "mean_power_1_W": ("W", "", "mean power of the thorax control tau_cont1"),
    "mean_power_2_W": ("W", "", "mean power of the joint control tau_cont2"),
    "lift_roughness": ("", "", "lift residual RMS about an 8-harmonic fit / weight "
                               "(papilio.simulate.roughness)"),
    "lift_residual_max": ("", "", "largest lift residual / weight"),
    "pitching_moment_roughness": ("", "", "pitching-moment residual RMS / the abdomen's "
                                          "gravity torque"),
    "abdomen_gravity_torque_Nm": ("N m", "", "mean gravity torque of the abdomen about the "
                                             "thorax COM"),
    "trailing_edge_first_from_s": ("s", "vlm", "start of the first stretch (>= 0.1 T) in which "
                                               "a wing moves trailing edge first, outside the "
                                               "panel method's validity "
                                               "(papilio.simulate.validity); null if none"),
    "trailing_edge_first_fraction": ("", "vlm", "fraction of the last flap's instants with a "
                                                "wing trailing edge first"),
    "mean_upward_force_N": ("N", "tethered", "mean sensor force up (Yokoyama et al. 2013 "
                                             "Sec. III A)"),
    "mean_streamwise_force_N": ("N", "tethered", "mean sensor force downstream"),
    "mean_sensor_torque_Nm": ("N m", "tethered", "mean sensor torque, nose-up positive"),
    "peak_upward_force_N": ("N", "tethered", "largest sensor force up"),
    "peak_upward_force_phase": ("", "tethered", "t / T (mod 1) of the largest upward force"),
    "peak_lift_phase": ("", "tethered", "t / T (mod 1) of the largest lift"),
    "thorax_pitch_start_rad": ("rad", "free", "theta_t at the release (attitude_prescribed: "
                                              "at the start)"),
    "thorax_pitch_end_rad": ("rad", "free", "theta_t at the end"),
    "thorax_pitch_flap_ends_rad": ("rad", "free", "theta_t at the end of each free flap (list)"),
    "thorax_dx_m": ("m", "free", "thorax COM displacement along +x lab (downstream) from the "
                                 "release to the end"),
    "thorax_dy_m": ("m", "free", "thorax COM displacement along +y lab (up; Senda et al. 2012's "
                                 "z) from the release to the end"),
    "thorax_vx_end_m_s": ("m/s", "free", "thorax COM velocity along +x lab at the end"),
    "thorax_vy_end_m_s": ("m/s", "free", "thorax COM velocity along +y lab at the end"),
    "wall_s": ("s", "", "wall-clock time of the run"),
    "intersections": ("", "", "wings passing through each other or a body (vortex lattice, "
                              "aerodynamics.intersections): one message each (list, usually "
                              "empty)"),
    "results": ("", "", "path of results.nc"),
    "results_engine": ("", "", "netCDF engine that wrote it (netcdf4: netCDF4/HDF5 format)"),
    "checkpoints": ("", "checkpointed", "checkpoints written"),
    "checkpoint_mean_s": ("s", "checkpointed", "mean wall-clock time of one checkpoint"),
    "vtk_frames": ("", "vlm", "VTK frames written (output.vtk_every_steps)"),
    "figures": ("", "figures", "paths of the figures in DIR/figures/"),
    "files": ("", "", "every file the run wrote (the manifest's list)"),
    "diverged": ("", "diverged", "why a free flight stopped at the run's limits"),
    "control_*": ("", "controlled", "the feedback law's own summary, prefixed control_ "
                                    "(papilio.control.sampled)"),
    "diverged_at_s": ("s", "diverged", "time the free flight left the divergence limits"),
}

#: The runs named in :data:`SUMMARY_KEYS`: what each label means.
SUMMARY_WHEN: dict[str, str] = {
    "": "every run",
    "tethered": "mode = tethered",
    "free": "mode = free_flight or attitude_prescribed",
    "checkpointed": "runs that wrote a checkpoint (output.checkpoint_every_flaps > 0)",
    "vlm": "vortex-lattice runs with VTK frames (output.vtk_every_steps > 0)",
    "figures": "runs whose figures were drawn",
    "diverged": "a free flight that left the divergence limits",
    "controlled": "free flights with a [control] law",
}

#: Global attributes of ``results.nc``: name -> (unit, meaning). Flags are 0/1 integers and
#: missing values empty strings (netCDF attributes have no booleans and no null).
GLOBAL_ATTRIBUTES: dict[str, tuple[str, str]] = {
    "Conventions": ("", "CF-1.10"),
    "title": ("", "papilio simulation CASE"),
    "history": ("", "creation time and papilio version"),
    "papilio_version": ("", "the version that wrote the file"),
    "created": ("", "creation time, ISO 8601 UTC"),
    "case": ("", "case name"),
    "mode": ("", "run mode"),
    "preset": ("", "animal preset (\"\" for a complete animal in the case)"),
    "source": ("", "the case file"),
    "aerodynamics": ("", "vlm, quasi-steady, navier-stokes or none"),
    "wake": ("", "wake model of the vortex lattice (none for the other models)"),
    "leading_edge": ("", "leading-edge model of the vortex lattice (none for the others)"),
    "n_chord": ("", "panels per wing, chordwise"),
    "n_span": ("", "panels per wing, spanwise"),
    "period_s": ("s", "flapping period T"),
    "flaps": ("", "simulated flaps (free flight: after the release)"),
    "dt_s": ("s", "time step"),
    "steps_per_flap": ("", "steps per flapping period"),
    "integrator": ("", "time integrator of the free coordinates"),
    "prescribed_flaps_before_release": ("", "prescribed lead-in flaps of a free flight"),
    "release_time_s": ("s", "time of the release (0; NaN when there is none)"),
    "flight_speed_m_s": ("m/s", "free-stream speed u0 (air along +x lab)"),
    "density_kg_m3": ("kg/m^3", "air density"),
    "gravity_m_s2": ("m/s^2", "gravity, along -y lab"),
    "weight_N": ("N", "weight m g"),
    "St": ("", "Strouhal number"),
    "Re": ("", "Reynolds number"),
    "k": ("", "reduced frequency"),
    "Fr": ("", "Froude number"),
    "thorax_trajectory": ("", "the thorax.trajectory law"),
    "coupling": ("", "how the loads and the dynamics are coupled"),
    "added_mass_stabilization": ("", "1 when the added-mass stabilization was used"),
    "case_json": ("", "the whole validated case, canonical JSON (floats exact)"),
    "diverged_at_s": ("s", "a free flight that left the divergence limits: when"),
}

#: Files of a run folder (``papilio run CASE --out DIR``): pattern -> (when, what).
RUN_FOLDER: dict[str, tuple[str, str]] = {
    "results.nc": ("every run", "the time series (netCDF4/HDF5, CF-1.10; below)"),
    "summary.json": ("papilio demo", "the run's scalars (below); `papilio run` prints them "
                                     "(`--json`: as one JSON line)"),
    "checkpoint.npz": ("output.checkpoint_every_flaps > 0",
                       "the state at the last whole flap (papilio.simulate.checkpoint: format "
                       "version, SHA-256 checksum, the case identity; `papilio run --resume` "
                       "continues from it and refuses a case that differs, naming the key)"),
    ".papilio-files.json": ("every run", "manifest: the files this run wrote (what "
                                         "`--overwrite` removes)"),
    "figures/*.png": ("every run", "the papers' figures (below), 960 x 720 pixels"),
    "vtk/wings_NNNNNN.vtp, vtk/wings.pvd": (
        "vortex lattice, output.vtk_every_steps > 0",
        "wing panels, lab frame [m]; cell data circulation [m^2/s], pressure_jump [Pa], "
        "surface"),
    "vtk/wake_NNNNNN.vtp, vtk/wake.pvd": (
        "vortex lattice, output.vtk_every_steps > 0",
        "wake rings; cell data circulation [m^2/s], age [s], surface; point data age [s]"),
    "vtk/body_NNNNNN.vtp, vtk/body.pvd": (
        "vortex lattice, output.vtk_every_steps > 0", "thorax and abdomen spheroids"),
    "vtk/flow_NNNNNN.vti, vtk/flow.pvd": (
        "navier_stokes, output.vtk_every_steps > 0", "the flow field on the grid"),
}


#: Files written by early versions in netCDF3 (through scipy) stored the global attribute
#: ``mode`` under this name (scipy's writer keeps its own ``mode`` there); read back as ``mode``.
_SCIPY_MODE_ATTR = "mode_"


def open_results(path: str | os.PathLike[str]) -> Any:
    """Open a ``results.nc`` into memory (either netCDF engine), schema attributes restored.

    The one reader of results files (:func:`papilio.simulate.open_results`, the figures and
    ``papilio plot``). The data are loaded and the file closed, so a later run may replace it.

    Parameters
    ----------
    path
        The file.

    Returns
    -------
    xarray.Dataset
        The loaded dataset (the file is closed).
    """
    import xarray as xr

    with xr.open_dataset(path) as ds:
        data = ds.load()
    if _SCIPY_MODE_ATTR in data.attrs and "mode" not in data.attrs:
        data.attrs["mode"] = data.attrs.pop(_SCIPY_MODE_ATTR)
    return data
