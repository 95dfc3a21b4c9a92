"""papilio.viz.figures and ``papilio plot``: every figure rendered headless to a PNG of the
expected size, datasets missing optional variables, the command's errors."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
import xarray as xr
from viz_datasets import make_dataset

from papilio.aero import SurfaceKinematics
from papilio.aero.vlm import LiftingSurface, VortexLatticeModel, mirror_nodes, rectangular_planform
from papilio.analysis.flowfield import TracerLine, UniformGrid, compute_flow_field
from papilio.cli import main
from papilio.dynamics.frames import LAB_FROM_INERTIAL, rot_x
from papilio.io.vtk import VtkSeriesWriter
from papilio.simulate.results import NETCDF_ENGINE
from papilio.viz import figures
from papilio.viz.scene import snapshot_from_model

HEIGHT, WIDTH = round(figures.FIGSIZE[1] * figures.DPI), round(figures.FIGSIZE[0] * figures.DPI)


def assert_png(path: Path) -> None:
    """A PNG of the fixed figure size that is not blank."""
    assert path.is_file() and path.stat().st_size > 0
    img = mpimg.imread(path)
    assert img.shape[:2] == (HEIGHT, WIDTH)
    assert img[..., :3].std() > 0.01  # something was drawn


def flapped_model(steps: int = 4) -> VortexLatticeModel:
    right = LiftingSurface.from_planform(rectangular_planform(1.0, 2.0), 2, 2)
    left = LiftingSurface(mirror_nodes(right.nodes), name="left")
    model = VortexLatticeModel([right, left], freestream=(1.0, 0.0, 0.1))

    def kin(t: float) -> list[SurfaceKinematics]:
        z = np.zeros(3)
        return [SurfaceKinematics(z, rot_x(0.4 * np.sin(2 * t))),
                SurfaceKinematics(z, rot_x(-0.4 * np.sin(2 * t)))]

    model.start(0.0, kin(0.0))
    for n in range(1, steps + 1):
        model.step(0.2 * n, kin(0.2 * n))
    return model


def write_results(ds: xr.Dataset, path: Path) -> None:
    """As papilio.simulate writes results.nc (netCDF4/HDF5)."""
    ds.to_netcdf(path, engine=NETCDF_ENGINE)


@pytest.mark.parametrize(
    "func",
    [figures.plot_joint_angles, figures.plot_aero_loads, figures.plot_sensor_loads,
     figures.plot_thorax_coordinates, figures.plot_joint_torques, figures.plot_powers,
     figures.plot_energy],
)
def test_each_dataset_figure_renders(tmp_path: Path, func) -> None:
    ds = make_dataset("tethered", n_time=21)
    assert_png(func(ds, tmp_path / "fig.png"))


def test_plot_all_skips_figures_of_other_modes(tmp_path: Path) -> None:
    tethered = {p.stem for p in figures.plot_all(make_dataset("tethered", 21), tmp_path / "a")}
    free = {p.stem for p in figures.plot_all(make_dataset("free_flight", 21, 3), tmp_path / "b")}
    common = {"joint_angles", "aero_loads", "joint_torques", "powers", "energy"}
    assert tethered == common | {"sensor_loads"}
    assert free == common | {"thorax_coordinates"}
    for p in (tmp_path / "b").iterdir():
        assert_png(p)


def test_dataset_missing_optional_variables_does_not_crash(tmp_path: Path) -> None:
    ds = make_dataset("prescribed", 21).drop_vars(
        ["power_joint", "energy_kinetic", "tau_cont_translation", "tau_cont_rotation",
         "translation", "rotation", "angle"]
    )
    ds.attrs.pop("period_s")
    ds.attrs.pop("weight_N")
    ds.attrs.pop("mode")
    paths = figures.plot_all(ds, tmp_path)
    assert {p.stem for p in paths} == {"joint_angles", "aero_loads", "thorax_coordinates",
                                      "powers"}
    for p in paths:
        assert_png(p)
    only_time = xr.Dataset(coords={"time": np.linspace(0, 1, 5)})
    assert figures.plot_all(only_time, tmp_path / "empty") == []
    with pytest.raises(figures.MissingData):
        figures.plot_joint_angles(only_time, tmp_path / "x.png")


def test_wings_and_wake_view(tmp_path: Path) -> None:
    snap = snapshot_from_model(flapped_model(), rotation=LAB_FROM_INERTIAL)
    assert_png(figures.plot_wings_and_wake(snap, tmp_path / "w.png", vertical_axis="y"))
    assert_png(figures.plot_wings_and_wake(snap, tmp_path / "w1.png", views=[(30.0, 20.0)]))
    with pytest.raises(ValueError, match="views"):
        figures.plot_wings_and_wake(snap, tmp_path / "w2.png", views=[])


def test_velocity_plane_and_tracers(tmp_path: Path) -> None:
    model = flapped_model()
    grid = UniformGrid.from_bounds((-0.5, 1.0, -1.0), (2.5, 1.0, 1.0), (7, 1, 5))
    field = compute_flow_field(model, grid)
    assert_png(figures.plot_velocity_plane(field, tmp_path / "v.png"))
    line = TracerLine((-0.5, -2.0, 0.3), (-0.5, 2.0, 0.3), 5, release_interval=0.2)
    for _ in range(3):
        line.advance(model, 0.2, frozen=True)
    snap = snapshot_from_model(model)
    assert_png(figures.plot_tracers(line, tmp_path / "t.png", snapshot=snap))


# ---------------------------------------------------------------------------------- CLI
def test_plot_command_redraws_figures(tmp_path: Path, capsys) -> None:
    write_results(make_dataset("tethered", 21), tmp_path / "results.nc")
    model = flapped_model(2)
    with VtkSeriesWriter(tmp_path) as writer:
        writer.add_step(0.4, model)
        writer.add_points("tracers", 0.4, np.random.default_rng(0).normal(size=(20, 3)),
                          {"age": np.linspace(0.0, 0.4, 20)})
    assert main(["plot", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.split()
    names = {Path(p).name for p in printed}
    assert {"aero_loads.png", "wings_and_wake.png", "tracers.png"} <= names
    assert "sensor_loads.png" in names and "thorax_coordinates.png" not in names  # mode read
    for p in printed:
        assert Path(p).parent == tmp_path / "figures"
        assert_png(Path(p))


@pytest.mark.parametrize("case", ["no_folder", "no_results", "garbage"])
def test_plot_command_errors_are_one_line(tmp_path: Path, capsys, case: str) -> None:
    target = tmp_path / "run"
    if case != "no_folder":
        target.mkdir()
    if case == "garbage":
        (target / "results.nc").write_bytes(b"not a netcdf file")
    assert main(["plot", str(target)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("papilio: error:") and "\n" not in err
    assert not (target / "figures").exists()


def test_reference_overlays_and_stacked_arrows(tmp_path: Path) -> None:
    ds, ref = make_dataset("free_flight", 21), make_dataset("free_flight", 31)
    ref["lift"] = 0.5 * ref["lift"]
    assert_png(figures.plot_aero_loads(ds, tmp_path / "l.png", reference=ref,
                                       reference_label="lumped vortex"))
    assert_png(figures.plot_thorax_coordinates(ds, tmp_path / "q.png", reference=ref,
                                               reference_label="no control"))
    with pytest.raises(figures.MissingData):
        figures.plot_aero_loads(ds, tmp_path / "x.png", reference=ds.drop_vars("lift"))
    model = flapped_model()
    grid = UniformGrid.from_bounds((-0.5, 0.5, -1.0), (2.5, 1.5, 1.0), (6, 3, 5))
    field = compute_flow_field(model, grid)
    assert_png(figures.plot_velocity_plane(field, tmp_path / "s.png", stack=True,
                                           rotation=LAB_FROM_INERTIAL))


def test_plot_all_reads_what_simulate_writes(tmp_path: Path) -> None:
    results = pytest.importorskip("papilio.simulate.results")
    path = tmp_path / "results.nc"
    results.write_dataset(make_dataset("free_flight", 21), str(path))
    stems = {p.stem for p in figures.plot_all(path, tmp_path / "figures")}
    assert "thorax_coordinates" in stems and "sensor_loads" not in stems


@pytest.mark.parametrize(("out", "why"), [("afile", "exists and is not a folder"),
                                          ("afile/sub", "is a file, not a folder"),
                                          ("", "give a folder name")])
def test_plot_out_that_is_not_a_folder_is_one_line(tmp_path: Path, capsys, out: str,
                                                   why: str) -> None:
    write_results(make_dataset("tethered", 21), tmp_path / "results.nc")
    (tmp_path / "afile").write_text("mine")
    arg = str(tmp_path / out) if out else out
    assert main(["plot", str(tmp_path), "--out", arg]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("papilio: error: --out = ") and why in err and "\n" not in err
    assert (tmp_path / "afile").read_text() == "mine" and not (tmp_path / "figures").exists()
