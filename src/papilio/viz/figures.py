"""The papers' figures from a results dataset (PNG, drawn headless on matplotlib Agg canvases).

Every function reads only the variables of the results schema (:mod:`papilio.outputs`,
docs/outputs.md: time series over ``time``, SI units and radians; angles are drawn in
degrees) and writes one PNG of a fixed pixel size (``FIGSIZE`` x ``DPI``, no tight
cropping, so the size is known).
The time axis is ``t / T`` with ``T`` the dataset's ``period_s`` attribute (seconds when it is
missing).

=========================  ========================================================================
function                   paper figure
=========================  ========================================================================
plot_joint_angles          Senda et al. 2012 Fig. 5(a), Yokoyama et al. 2013 Fig. 2
                           (beta, theta_a, eta, theta)
plot_aero_loads            Senda et al. 2012 Fig. 5(b-d), Yokoyama et al. 2013 Figs. 7, 14, 16
                           (L, D, M)
plot_sensor_loads          Yokoyama et al. 2013 Fig. 4 (tethered: sensor forces/torque vs L, D, M)
plot_thorax_coordinates    Yokoyama et al. 2013 Figs. 3, 15, 17, Senda et al. 2012 Fig. 13
                           (x_t, y_t, theta_t)
plot_joint_torques         Yokoyama et al. 2013 Fig. 9
                           (tau_theta_a, tau_wl_beta, tau_wl_eta, tau_wl_theta)
plot_powers                Yokoyama et al. 2013 Fig. 10 (P_air, P_1, P_2)
plot_energy                kinetic and potential energy (checks)
plot_wings_and_wake        Smith et al. 1996 Fig. 5 (wake after a wing beat, side and front views)
plot_velocity_plane        Senda et al. 2012 Fig. 7
                           (velocity relative to the main stream on a plane)
plot_tracers               Yokoyama et al. 2013 Fig. 6 (passive tracers, top and side views)
=========================  ========================================================================

:func:`plot_all` makes every dataset figure the dataset supports.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike, NDArray

from papilio.outputs import generalized, open_results, split_names
from papilio.viz.canvas import agg_figure, save_png
from papilio.viz.scene import Snapshot, draw_snapshot

FloatArray = NDArray[np.float64]

#: Figure size [inch] and resolution [dot/inch]: every PNG is 960 x 720 pixels.
FIGSIZE: tuple[float, float] = (8.0, 6.0)
DPI: int = 120

_ANGLE_LABELS = {"beta": r"$\beta$", "theta_a": r"$\theta_a$", "eta": r"$\eta$",
                 "theta": r"$\theta$"}


class MissingData(KeyError):
    """The dataset lacks a variable a figure needs (plot_all skips that figure)."""


def _require(ds: Any, *names: str) -> None:
    missing = [n for n in names if n not in ds.variables]
    if missing:
        raise MissingData(f"dataset has no {', '.join(missing)}")


def _has(ds: Any, name: str) -> bool:
    return name in ds.variables


def _phase(ds: Any) -> tuple[FloatArray, str]:
    """Time axis values and label: t / T when the period is known, else t [s]."""
    t = np.asarray(ds["time"].values, dtype=float)
    period = ds.attrs.get("period_s")
    if period is not None and float(period) > 0:
        return t / float(period), "t / T"
    return t, "t [s]"


def _coordinate(ds: Any, var: str, name: str) -> FloatArray:
    """One generalized coordinate's series (``var`` of :data:`papilio.outputs.GENERALIZED`)."""
    try:
        da = generalized(ds, var)
    except KeyError as err:
        raise MissingData(str(err)) from None
    return np.asarray(da.sel(coordinate=name).values, dtype=float)


def _require_generalized(ds: Any, name: str) -> None:
    if name not in ds.variables:
        _require(ds, *split_names(name))


def _figure(layout: str | None = "constrained") -> Figure:
    """A figure on its own Agg canvas: headless, and pyplot's global state is never touched.

    The constrained layout keeps twin-axis labels inside the fixed-size canvas.
    """
    return agg_figure(FIGSIZE, DPI, layout)


def _new_figure(rows: int = 1, sharex: bool = True) -> tuple[Any, Any]:
    fig = _figure()
    axes = fig.subplots(rows, 1, sharex=sharex, squeeze=False)
    return fig, axes[:, 0]


def _with_reference(ds: Any, reference: Any | None, label: str) -> list[tuple[Any, str, str]]:
    """``(dataset, line style, label suffix)``: the run solid, a reference run dotted."""
    runs = [(ds, "-", "")]
    if reference is not None:
        runs.append((reference, ":", f" ({label})"))
    return runs


def _twin_legend(ax: Any, ax2: Any) -> None:
    """One legend for both y axes of a twinned plot (lines labelled ``_...`` left out)."""
    lines = [ln for ln in ax.get_lines() + ax2.get_lines() if not ln.get_label().startswith("_")]
    ax.legend(lines, [ln.get_label() for ln in lines], loc="best", fontsize="small")


def _save(fig: Any, path: str | os.PathLike[str]) -> Path:
    """Save a PNG atomically (temporary file + os.replace) and close the figure."""
    return save_png(fig, path, DPI)


def _mode(ds: Any) -> str | None:
    """The run mode; netCDF3 files written by papilio.simulate store it as ``mode_``."""
    mode = ds.attrs.get("mode", ds.attrs.get("mode_"))
    return None if mode is None else str(mode)


#: Longest one-line figure title [characters]; a longer one puts the case on a second line
#: (a long case name, e.g. yokoyama2013_free_flight_navier_stokes, ran off the figure).
TITLE_LINE = 60


def _title(ds: Any, what: str) -> str:
    case = ds.attrs.get("case")
    mode = _mode(ds)
    bits = [b for b in (case, mode) if b]
    if not bits:
        return what
    line = f"{what} ({', '.join(bits)})"
    return line if len(line) <= TITLE_LINE else f"{what}\n({', '.join(bits)})"


# ---------------------------------------------------------------------------------- figures
def plot_joint_angles(ds: Any, path: str | os.PathLike[str]) -> Path:
    """The four symmetric joint angles (beta, theta_a, eta, theta) [deg] over t / T.

    Parameters
    ----------
    ds
        Results dataset with ``joint_angles`` (time, angle) [rad].
    path
        Output PNG.

    Returns
    -------
    Path
        The PNG.
    """
    _require(ds, "joint_angles")
    x, xlabel = _phase(ds)
    fig, (ax,) = _new_figure()
    angles = ds["joint_angles"]
    names = [str(a) for a in ds["angle"].values] if "angle" in ds.coords else list(_ANGLE_LABELS)
    for k, name in enumerate(names):
        ax.plot(x, np.degrees(angles.isel(angle=k).values), label=_ANGLE_LABELS.get(name, name))
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("joint angle [deg]")
    ax.set_title(_title(ds, "Joint angles"))
    ax.legend(loc="best")
    return _save(fig, path)


def plot_aero_loads(
    ds: Any,
    path: str | os.PathLike[str],
    reference: Any | None = None,
    reference_label: str = "reference",
) -> Path:
    """Aerodynamic lift and drag [N] (left axis) and pitching moment [N m] (right axis).

    Lift is the aerodynamic force component up (+y, lab), drag downstream (+x), the pitching
    moment is about the thorax centre of mass, nose up positive, as papilio.simulate writes
    them.
    Yokoyama et al. 2013 Figs. 7, 14, 16 draw them this way; Senda et al. 2012 Fig. 5 compares two
    aerodynamic models with the experiment: pass the other run as ``reference`` (drawn dotted).

    Parameters
    ----------
    ds
        Results dataset with ``lift``, ``drag``, ``pitching_moment``.
    path
        Output PNG.
    reference
        Optional second dataset with the same variables (another model, measurements).
    reference_label
        Its legend label.

    Returns
    -------
    Path
        The PNG.
    """
    _require(ds, "lift", "drag", "pitching_moment")
    if reference is not None:
        _require(reference, "lift", "drag", "pitching_moment")
    fig, (ax,) = _new_figure()
    ax2 = ax.twinx()
    for data, style, suffix in _with_reference(ds, reference, reference_label):
        x, xlabel = _phase(data)
        ax.plot(x, data["lift"].values, color="C0", ls=style, label=f"lift L{suffix}")
        ax.plot(x, data["drag"].values, color="C1", ls=style, label=f"drag D{suffix}")
        ax2.plot(x, data["pitching_moment"].values, color="C2", ls="--" if style == "-" else ":",
                 label=f"pitching moment M{suffix}")
    ax.axhline(0.0, color="0.7", lw=0.6, label="_zero")
    weight = ds.attrs.get("weight_N")
    if weight is not None:
        ax.axhline(float(weight), color="0.4", ls="-.", lw=0.8, label="weight mg")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("force [N]")
    ax2.set_ylabel("pitching moment [N m] (nose up +)")
    _twin_legend(ax, ax2)
    ax.set_title(_title(ds, "Aerodynamic forces and pitching moment"))
    return _save(fig, path)


def plot_sensor_loads(ds: Any, path: str | os.PathLike[str]) -> Path:
    """Tethered runs: sensor upward / streamwise force and torque with the aerodynamic L, D, M.

    Yokoyama et al. 2013 Fig. 4: (a) upward force and lift, (b) streamwise force and drag,
    (c) longitudinal torque and aerodynamic pitching moment.

    Parameters
    ----------
    ds
        Results dataset with ``sensor_force`` (time, axis) [N] and ``sensor_torque`` [N m];
        ``lift``, ``drag``, ``pitching_moment`` are overlaid where present.
    path
        Output PNG.

    Returns
    -------
    Path
        The PNG.
    """
    _require(ds, "sensor_force", "sensor_torque")
    x, xlabel = _phase(ds)
    fig, axes = _new_figure(3)
    force = np.asarray(ds["sensor_force"].values, dtype=float)
    panels = [
        (axes[0], force[:, 1], "upward force", "lift", "force [N]"),
        (axes[1], force[:, 0], "streamwise force", "drag", "force [N]"),
        (axes[2], np.asarray(ds["sensor_torque"].values, dtype=float), "longitudinal torque",
         "pitching_moment", "torque [N m]"),
    ]
    for ax, series, label, aero, ylabel in panels:
        ax.plot(x, series, color="k", label=label)
        if _has(ds, aero):
            ax.plot(x, ds[aero].values, color="C0", ls="--", label=aero.replace("_", " "))
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_ylabel(ylabel)
        ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel(xlabel)
    axes[0].set_title(_title(ds, "Sensor loads (tethered)"))
    return _save(fig, path)


def plot_thorax_coordinates(
    ds: Any,
    path: str | os.PathLike[str],
    reference: Any | None = None,
    reference_label: str = "reference",
) -> Path:
    """Thorax position x_t, y_t [mm] about their means and pitch theta_t [deg] (right axis).

    Yokoyama et al. 2013 Figs. 3, 15, 17; Senda et al. 2012 Fig. 13 compares flights with and
    without feedback control: pass the other run as ``reference`` (drawn dotted; its means are its
    own).

    Parameters
    ----------
    ds
        Results dataset with ``q_translation`` (x_t, y_t: lab) and ``q_rotation``
        (phi_t2 = theta_t).
    path
        Output PNG.
    reference
        Optional second dataset with the same variables.
    reference_label
        Its legend label.

    Returns
    -------
    Path
        The PNG.
    """
    _require_generalized(ds, "q")
    if reference is not None:
        _require_generalized(reference, "q")
    fig, (ax,) = _new_figure()
    ax2 = ax.twinx()
    for data, style, suffix in _with_reference(ds, reference, reference_label):
        x, xlabel = _phase(data)
        xt = _coordinate(data, "q", "x_t")
        yt = _coordinate(data, "q", "y_t")
        pitch = _coordinate(data, "q", "phi_t2")
        ax.plot(x, 1e3 * (xt - xt.mean()), color="C0", ls=style,
                label=r"$x_t - \bar{x}_t$" + suffix)
        ax.plot(x, 1e3 * (yt - yt.mean()), color="C1", ls=style,
                label=r"$y_t - \bar{y}_t$" + suffix)
        ax2.plot(x, np.degrees(pitch), color="C3", ls="--" if style == "-" else ":",
                 label=r"$\theta_t$" + suffix)
    ax.axhline(0.0, color="0.7", lw=0.6, label="_zero")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("thorax position [mm]")
    ax2.set_ylabel(r"pitch $\theta_t$ [deg]")
    _twin_legend(ax, ax2)
    ax.set_title(_title(ds, "Thorax coordinates"))
    return _save(fig, path)


def plot_joint_torques(ds: Any, path: str | os.PathLike[str]) -> Path:
    """Joint torques of the abdomen and the left wing [N m] (Yokoyama et al. 2013 Fig. 9).

    From the joint part of ``tau_cont``: ``tau_theta_a = -tau_a3``,
    ``tau_wl_beta = tau_wl1``, ``tau_wl_eta = -tau_wl2``, ``tau_wl_theta = -tau_wl3``.

    Parameters
    ----------
    ds
        Results dataset with ``tau_cont_rotation`` (time, rotation) [N m].
    path
        Output PNG.

    Returns
    -------
    Path
        The PNG.
    """
    _require_generalized(ds, "tau_cont")
    x, xlabel = _phase(ds)
    series = [
        (r"$\tau_{\theta_a}$", -_coordinate(ds, "tau_cont", "phi_a3")),
        (r"$\tau_{wl\beta}$", _coordinate(ds, "tau_cont", "phi_wl1")),
        (r"$\tau_{wl\eta}$", -_coordinate(ds, "tau_cont", "phi_wl2")),
        (r"$\tau_{wl\theta}$", -_coordinate(ds, "tau_cont", "phi_wl3")),
    ]
    fig, (ax,) = _new_figure()
    for label, y in series:
        ax.plot(x, y, label=label)
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("joint torque [N m]")
    ax.legend(loc="best")
    ax.set_title(_title(ds, "Joint torques"))
    return _save(fig, path)


def plot_powers(ds: Any, path: str | os.PathLike[str]) -> Path:
    """Power by the air, the extra control forces and the joints [W] (Yokoyama et al. 2013 Fig. 10).

    Parameters
    ----------
    ds
        Results dataset with ``power_air``, ``power_1``, ``power_2`` [W]; ``power_joint``
        (time, angle) is drawn thin where present.
    path
        Output PNG.

    Returns
    -------
    Path
        The PNG.
    """
    _require(ds, "power_air", "power_1", "power_2")
    x, xlabel = _phase(ds)
    fig, (ax,) = _new_figure()
    ax.plot(x, ds["power_air"].values, label=r"$P_{air}$")
    ax.plot(x, ds["power_1"].values, label=r"$P_1$")
    ax.plot(x, ds["power_2"].values, label=r"$P_2$")
    if _has(ds, "power_joint"):
        names = [str(a) for a in ds["angle"].values] if "angle" in ds.coords else []
        for k in range(ds["power_joint"].shape[1]):
            name = names[k] if k < len(names) else str(k)
            ax.plot(x, ds["power_joint"].isel(angle=k).values, lw=0.7, ls=":",
                    label=f"P({_ANGLE_LABELS.get(name, name)})")
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("power [W]")
    ax.legend(loc="best", fontsize="small", ncol=2)
    ax.set_title(_title(ds, "Powers"))
    return _save(fig, path)


def plot_energy(ds: Any, path: str | os.PathLike[str]) -> Path:
    """Kinetic, potential and mechanical energy [J] (their changes from the first instant).

    Parameters
    ----------
    ds
        Results dataset with ``energy_kinetic`` and ``energy_potential`` [J].
    path
        Output PNG.

    Returns
    -------
    Path
        The PNG.
    """
    _require(ds, "energy_kinetic", "energy_potential")
    x, xlabel = _phase(ds)
    ek = np.asarray(ds["energy_kinetic"].values, dtype=float)
    ep = np.asarray(ds["energy_potential"].values, dtype=float)
    fig, (ax,) = _new_figure()
    ax.plot(x, ek - ek[0], label=r"$E_k - E_k(0)$")
    ax.plot(x, ep - ep[0], label=r"$E_p - E_p(0)$")
    ax.plot(x, ek + ep - ek[0] - ep[0], color="k", lw=0.8, label=r"$E - E(0)$")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("energy change [J]")
    ax.legend(loc="best")
    ax.set_title(_title(ds, "Energy"))
    return _save(fig, path)


def plot_wings_and_wake(
    snapshot: Snapshot,
    path: str | os.PathLike[str],
    views: Sequence[str | tuple[float, float]] = ("perspective", "side", "front"),
    vertical_axis: str = "y",
) -> Path:
    """3D views of wings, body and wake at one instant (Smith et al. 1996 Fig. 5).

    Parameters
    ----------
    snapshot
        The geometry (e.g. :func:`papilio.viz.scene.snapshot_from_model` after a wing beat).
    path
        Output PNG.
    views
        One to four named views (:data:`papilio.viz.scene.VIEWS`) or (elevation, azimuth)
        pairs [deg], drawn side by side.
    vertical_axis
        The data axis drawn upward: ``"y"`` (default: laboratory frame) or ``"z"``.

    Returns
    -------
    Path
        The PNG.
    """
    n = len(views)
    if not 1 <= n <= 4:
        raise ValueError(f"views: 1 to 4 needed, got {n}")
    fig = _figure(layout=None)  # axes placed by hand below
    top = 0.93
    rects = {
        1: [(0.0, 0.0, 1.0, top)],
        2: [(0.0, 0.0, 0.5, top), (0.5, 0.0, 0.5, top)],
        3: [(0.0, 0.45, 1.0, top - 0.45), (0.0, 0.0, 0.5, 0.47), (0.5, 0.0, 0.5, 0.47)],
        4: [(0.0, 0.465, 0.5, 0.465), (0.5, 0.465, 0.5, 0.465), (0.0, 0.0, 0.5, 0.465),
            (0.5, 0.0, 0.5, 0.465)],
    }[n]
    for view, rect in zip(views, rects, strict=True):
        ax = fig.add_axes(rect, projection="3d")
        zoom = 0.95 if view == "perspective" or not isinstance(view, str) else 1.15
        draw_snapshot(ax, snapshot, view=view, vertical_axis=vertical_axis, zoom=zoom)
        ax.set_title(view if isinstance(view, str) else f"elev {view[0]}, azim {view[1]}",
                     fontsize="small", y=0.92)
    fig.suptitle(f"Wings and wake, t = {snapshot.time:.4g} s")
    return _save(fig, path)


def plot_velocity_plane(
    field: Any,
    path: str | os.PathLike[str],
    relative: bool = True,
    show_q: bool = True,
    rotation: ArrayLike | None = None,
    axes: tuple[int, int] | None = None,
    stack: bool = False,
) -> Path:
    """Velocity arrows on a plane of a flow field over a Q map (Senda et al. 2012 Fig. 7).

    Parameters
    ----------
    field
        A :class:`papilio.analysis.flowfield.FlowField` on a grid one point thick along one
        axis (a plane); thicker grids are drawn at their middle slice along the thinnest axis.
    path
        Output PNG.
    relative
        Draw the velocity relative to the main stream (``velocity - freestream``).
    show_q
        Colour the plane by the Q-criterion [1/s^2] (in-plane derivatives on a plane).
    rotation
        Optional (3, 3) matrix turning positions and velocities for display (e.g. inertial ->
        laboratory); the plotted axes are then chosen in the turned frame.
    axes
        The two (turned-frame) axes drawn horizontally and vertically; default the two axes
        along which the grid extends.
    stack
        Draw the arrows of every slice along the thinnest axis projected on one plane
        (Senda et al. 2012 Fig. 7 draws the arrows of a 0.12 m deep box at once); the Q map
        stays the middle slice's.

    Returns
    -------
    Path
        The PNG.
    """
    grid = field.grid
    shape = np.asarray(grid.shape)
    normal = int(np.argmin(shape))
    take = [slice(None)] * 3
    take[normal] = slice(int(shape[normal]) // 2, int(shape[normal]) // 2 + 1)
    arrows = tuple([slice(None)] * 3) if stack else tuple(take)
    all_pts = grid.points()
    pts = all_pts[tuple(take)].reshape(-1, 3)
    vel = np.asarray(field.velocity, dtype=float)
    if relative:
        vel = vel - np.asarray(field.freestream, dtype=float)
    arrow_pts = all_pts[arrows].reshape(-1, 3)
    vel = vel[arrows].reshape(-1, 3)
    q = field.q_criterion()[tuple(take)].reshape(-1) if show_q else None
    rot = None if rotation is None else np.asarray(rotation, dtype=float)
    if rot is not None:
        pts, arrow_pts, vel = pts @ rot.T, arrow_pts @ rot.T, vel @ rot.T
    if axes is None:
        extent = np.ptp(pts, axis=0)
        order = np.argsort(extent)[::-1]
        axes = (int(min(order[:2])), int(max(order[:2])))
    a, b = axes
    in_plane = [k for k in range(3) if k != normal]
    n1, n2 = (int(shape[in_plane[0]]), int(shape[in_plane[1]]))
    fig, (ax,) = _new_figure()
    if q is not None and n1 > 1 and n2 > 1 and np.ptp(pts[:, a]) > 0 and np.ptp(pts[:, b]) > 0:
        lim = float(np.max(np.abs(q))) or 1.0
        sc = ax.tripcolor(pts[:, a], pts[:, b], q, cmap="RdBu_r", vmin=-lim, vmax=lim,
                          shading="gouraud")
        fig.colorbar(sc, ax=ax, label=r"Q [s$^{-2}$]")
    ax.quiver(arrow_pts[:, a], arrow_pts[:, b], vel[:, a], vel[:, b], angles="xy",
              pivot="tail", width=0.002)
    names = "xyz"
    ax.set_xlabel(f"{names[a]} [m]")
    ax.set_ylabel(f"{names[b]} [m]")
    ax.set_aspect("equal", adjustable="datalim")
    what = "relative to the main stream" if relative else "air velocity"
    ax.set_title(f"Velocity {what}, t = {field.time:.4g} s")
    return _save(fig, path)


def plot_tracers(
    tracers: Any,
    path: str | os.PathLike[str],
    views: Sequence[tuple[int, int]] = ((0, 2), (0, 1)),
    snapshot: Snapshot | None = None,
    rotation: ArrayLike | None = None,
) -> Path:
    """Passive tracers in two projections (Yokoyama et al. 2013 Fig. 6: top view and side view).

    Parameters
    ----------
    tracers
        A :class:`papilio.analysis.flowfield.TracerLine` (or anything with ``positions``
        (N, 3) and ``age`` (N,)).
    path
        Output PNG.
    views
        Pairs of (turned-frame) axes, one panel each; default (x, z) "top" and (x, y) "side"
        for laboratory coordinates (x downstream, y up).
    snapshot
        Optional wings to draw as outlines (same frame as the tracers before ``rotation``).
    rotation
        Optional (3, 3) matrix turning every position for display (e.g. inertial ->
        laboratory).

    Returns
    -------
    Path
        The PNG.
    """
    rot = None if rotation is None else np.asarray(rotation, dtype=float)
    pts = np.asarray(tracers.positions, dtype=float).reshape(-1, 3)
    age = np.asarray(tracers.age, dtype=float).reshape(-1)
    if rot is not None:
        pts = pts @ rot.T
    fig, axes_ = _new_figure(len(views), sharex=False)
    names = "xyz"
    for ax, (a, b) in zip(axes_, views, strict=True):
        sc = ax.scatter(pts[:, a], pts[:, b], c=age, s=2.0, cmap="viridis")
        if snapshot is not None:
            for wing in snapshot.wings:
                g = np.asarray(wing, dtype=float)
                g = g @ rot.T if rot is not None else g
                outline = np.concatenate([g[0], g[1:, -1], g[-1, ::-1], g[::-1, 0]])
                ax.plot(outline[:, a], outline[:, b], color="k", lw=0.8)
        ax.set_xlabel(f"{names[a]} [m]")
        ax.set_ylabel(f"{names[b]} [m]")
        ax.set_aspect("equal", adjustable="box")
        fig.colorbar(sc, ax=ax, label="age [s]")
    axes_[0].set_title(f"Passive tracers, t = {float(getattr(tracers, 'time', 0.0)):.4g} s")
    return _save(fig, path)


# ---------------------------------------------------------------------------------- all
#: (file stem, function, modes it applies to or None for all) in plot_all's order.
DATASET_FIGURES = (
    ("joint_angles", plot_joint_angles, None),
    ("aero_loads", plot_aero_loads, None),
    ("sensor_loads", plot_sensor_loads, ("tethered",)),
    ("thorax_coordinates", plot_thorax_coordinates,
     ("prescribed", "free_flight", "attitude_prescribed")),
    ("joint_torques", plot_joint_torques, None),
    ("powers", plot_powers, None),
    ("energy", plot_energy, None),
)


def plot_all(
    dataset: Any,
    out_dir: str | os.PathLike[str],
    snapshot: Snapshot | None = None,
    vertical_axis: str = "y",
) -> list[Path]:
    """Make every figure the dataset supports; skip those it lacks the variables for.

    Figures for one kind of run are skipped on the others: the sensor loads on runs that are
    not tethered, the thorax coordinates on tethered runs (the thorax is fixed). A dataset
    without a ``mode`` attribute gets both.

    Parameters
    ----------
    dataset
        An :class:`xarray.Dataset` following the results schema, or the path of a
        ``results.nc``.
    out_dir
        Folder for the PNGs (created if missing).
    snapshot
        Optional geometry for :func:`plot_wings_and_wake` (``wings_and_wake.png``).
    vertical_axis
        Up axis of the snapshot's coordinates (``"y"``, default: laboratory frame, or ``"z"``).

    Returns
    -------
    list of Path
        The PNGs written, in :data:`DATASET_FIGURES` order.
    """
    ds = open_results(dataset) if isinstance(dataset, str | os.PathLike) else dataset
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    mode = _mode(ds)
    written = []
    for stem, func, modes in DATASET_FIGURES:
        if modes is not None and mode is not None and mode not in modes:
            continue
        try:
            written.append(func(ds, out / f"{stem}.png"))
        except MissingData:
            continue
    if snapshot is not None:
        written.append(
            plot_wings_and_wake(snapshot, out / "wings_and_wake.png", vertical_axis=vertical_axis)
        )
    return written
