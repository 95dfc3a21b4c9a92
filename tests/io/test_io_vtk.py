"""papilio.io.vtk: every writer's output read back (own XML parser and meshio) and compared."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import meshio
import numpy as np
import pytest

from papilio.aero import SurfaceKinematics
from papilio.aero.vlm import LiftingSurface, VortexLatticeModel, mirror_nodes, rectangular_planform
from papilio.dynamics.frames import LAB_FROM_INERTIAL, rot_x
from papilio.io.vtk import (
    BodyShape,
    PvdEntry,
    VtkSeriesWriter,
    butterfly_body_shapes,
    data_array_xml,
    image_data_xml,
    lattice_quads,
    read_pvd,
    read_vtk_xml,
    spheroid_grid,
    write_image_data,
    write_points,
    write_polydata,
    write_pvd,
)

RNG = np.random.default_rng(7)


def tiny_model(n_chord: int = 2, n_span: int = 2) -> VortexLatticeModel:
    """Two rectangular half-wings (chord 1 m, span 2 m each) in a 1 m/s stream."""
    right = LiftingSurface.from_planform(rectangular_planform(1.0, 2.0), n_chord, n_span)
    left = LiftingSurface(mirror_nodes(right.nodes), name="left")
    return VortexLatticeModel([right, left], freestream=(1.0, 0.0, 0.1), wake="free")


def flap(t: float) -> list[SurfaceKinematics]:
    phi, rate = 0.4 * np.sin(2.0 * t), 0.8 * np.cos(2.0 * t)
    z = np.zeros(3)
    return [
        SurfaceKinematics(z, rot_x(phi), z, np.array([rate, 0.0, 0.0])),
        SurfaceKinematics(z, rot_x(-phi), z, np.array([-rate, 0.0, 0.0])),
    ]


@pytest.mark.parametrize("encoding", ["ascii", "binary"])
def test_polydata_round_trip_is_exact(tmp_path: Path, encoding: str) -> None:
    points = RNG.normal(size=(12, 3))
    quads = lattice_quads(2, 3)
    cell = {
        "circulation": RNG.normal(size=6),
        "surface": np.arange(6),
        "vec": RNG.normal(size=(6, 3)),
    }
    pdata = {"age": RNG.random(12)}
    path = write_polydata(tmp_path / "a.vtp", points, quads, point_data=pdata, cell_data=cell,
                          encoding=encoding)
    back = read_vtk_xml(path)
    assert back["type"] == "PolyData"
    np.testing.assert_array_equal(back["points"], points)
    np.testing.assert_array_equal(back["polys"], quads)
    for name, arr in cell.items():
        np.testing.assert_array_equal(back["cell_data"][name], arr)
    np.testing.assert_array_equal(back["point_data"]["age"], pdata["age"])
    assert back["cell_data"]["surface"].dtype == np.int32  # integers that fit: Int32
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left


def test_lattice_quads_connectivity() -> None:
    quads = lattice_quads(2, 3, offset=5)
    # node (i, j) of a (3, 4) grid is 4 i + j; quad (1, 2) is cell 1 * 3 + 2
    np.testing.assert_array_equal(quads[5], np.array([4 + 2, 8 + 2, 8 + 3, 4 + 3]) + 5)
    assert quads.shape == (6, 4)


@pytest.mark.parametrize("encoding", ["ascii", "binary"])
def test_data_arrays_read_by_meshio(tmp_path: Path, encoding: str) -> None:
    """The DataArray encoding (ascii and base64 binary, UInt64 header) as an independent
    reader (meshio's VTU reader) understands it."""
    points = RNG.normal(size=(9, 3))
    quads = lattice_quads(2, 2)
    values = RNG.normal(size=4)
    text = (
        '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" '
        'byte_order="LittleEndian" header_type="UInt64"><UnstructuredGrid>'
        '<Piece NumberOfPoints="9" NumberOfCells="4"><Points>'
        + data_array_xml(points, "Points", encoding, 3)
        + "</Points><Cells>"
        + data_array_xml(quads.ravel(), "connectivity", encoding)
        + data_array_xml(4 * np.arange(1, 5), "offsets", encoding)
        + data_array_xml(np.full(4, 9, dtype=np.uint8), "types", encoding)
        + "</Cells><CellData>"
        + data_array_xml(values, "circulation", encoding)
        + "</CellData></Piece></UnstructuredGrid></VTKFile>\n"
    )
    path = tmp_path / "check.vtu"
    path.write_text(text)
    mesh = meshio.read(path)
    np.testing.assert_array_equal(mesh.points, points)
    np.testing.assert_array_equal(mesh.cells_dict["quad"], quads)
    np.testing.assert_array_equal(mesh.cell_data["circulation"][0].ravel(), values)


@pytest.mark.parametrize("encoding", ["ascii", "binary"])
def test_image_data_point_order_is_x_fastest(tmp_path: Path, encoding: str) -> None:
    nx, ny, nz = 3, 4, 2
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    scalar = i + 10.0 * j + 100.0 * k
    vector = np.stack([i, j, k], axis=-1).astype(float)
    path = write_image_data(tmp_path / "g.vti", (0.5, -1.0, 2.0), (0.1, 0.2, 0.3), (nx, ny, nz),
                            {"s": scalar, "v": vector}, encoding=encoding)
    back = read_vtk_xml(path)
    assert back["type"] == "ImageData"
    np.testing.assert_array_equal(back["extent"], [0, nx - 1, 0, ny - 1, 0, nz - 1])
    np.testing.assert_array_equal(back["origin"], [0.5, -1.0, 2.0])
    np.testing.assert_array_equal(back["spacing"], [0.1, 0.2, 0.3])
    # VTK point id = i + nx (j + ny k)
    pid = 1 + nx * (2 + ny * 1)
    assert back["point_data"]["s"][pid] == 1 + 20 + 100
    np.testing.assert_array_equal(back["point_data"]["v"][pid], [1, 2, 1])
    np.testing.assert_array_equal(
        back["point_data"]["s"], scalar.transpose(2, 1, 0).ravel()
    )


def test_image_data_rejects_wrong_shape() -> None:
    with pytest.raises(ValueError, match="point data"):
        image_data_xml((0, 0, 0), (1, 1, 1), (2, 2, 2), {"s": np.zeros((2, 2, 3))})


def test_points_and_pvd_round_trip(tmp_path: Path) -> None:
    pts = RNG.normal(size=(5, 3))
    back = read_vtk_xml(write_points(tmp_path / "p.vtp", pts, {"age": np.arange(5.0)}))
    np.testing.assert_array_equal(back["points"], pts)
    assert back["n_verts"] == 5
    np.testing.assert_array_equal(back["point_data"]["age"], np.arange(5.0))
    entries = [PvdEntry(0.1, "a_000000.vtp"), PvdEntry(0.30000000000000004, "a_000001.vtp", 1)]
    assert read_pvd(write_pvd(tmp_path / "a.pvd", entries)) == entries


def test_failed_write_leaves_nothing(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="CellData"):
        write_polydata(tmp_path / "bad.vtp", np.zeros((4, 3)), lattice_quads(1, 1),
                       cell_data={"c": np.zeros(3)})
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("encoding", ["ascii", "binary"])
def test_series_writer_matches_model_state(tmp_path: Path, encoding: str) -> None:
    model = tiny_model()
    model.start(0.0, flap(0.0))
    poses = {"thorax": SimpleNamespace(rotation=rot_x(0.3), position=np.array([0.2, 0.0, 0.1]))}
    shapes = [BodyShape("thorax", np.zeros(3), np.array([0.4, 0.1, 0.1]))]
    writer = VtkSeriesWriter(tmp_path, body_shapes=shapes, encoding=encoding)
    times = [0.1, 0.2, 0.3]
    for t in times:
        loads = model.step(t, flap(t))
        files = writer.add_step(t, model, loads, body_poses=poses)
        assert [f.parent for f in files] == [tmp_path / "vtk"] * 3
    writer.close()
    vtk = tmp_path / "vtk"
    for series in ("wings", "wake", "body"):
        entries = read_pvd(vtk / f"{series}.pvd")
        assert [e.time for e in entries] == times
        assert all((vtk / e.file).is_file() for e in entries)
    wings = read_vtk_xml(vtk / "wings_000002.vtp")
    np.testing.assert_array_equal(
        wings["points"], np.concatenate([g.reshape(-1, 3) for g in model.placed_panel_nodes()])
    )
    np.testing.assert_array_equal(
        wings["cell_data"]["circulation"], np.concatenate([c.ravel() for c in model.circulation])
    )
    np.testing.assert_array_equal(
        wings["cell_data"]["pressure_jump"],
        np.concatenate([ld.pressure_jump.ravel() for ld in loads]),
    )
    np.testing.assert_array_equal(wings["cell_data"]["surface"], np.repeat([0, 1], 4))
    wake = read_vtk_xml(vtk / "wake_000002.vtp")
    w0, w1 = model.wakes
    assert w0.n_rows == 3
    np.testing.assert_array_equal(
        wake["points"], np.concatenate([w0.nodes.reshape(-1, 3), w1.nodes.reshape(-1, 3)])
    )
    np.testing.assert_array_equal(
        wake["cell_data"]["circulation"], np.concatenate([w0.strengths.ravel(),
                                                          w1.strengths.ravel()])
    )
    np.testing.assert_allclose(
        wake["cell_data"]["age"][:2], 0.5 * (w0.ages[0] + w0.ages[1]), rtol=0, atol=1e-15
    )
    np.testing.assert_array_equal(wake["point_data"]["age"][:3], np.full(3, w0.ages[0]))
    body = read_vtk_xml(vtk / "body_000000.vtp")
    np.testing.assert_array_equal(
        body["points"], spheroid_grid(shapes[0], poses["thorax"]).reshape(-1, 3)
    )


def test_series_writer_rotation_and_no_loads(tmp_path: Path) -> None:
    model = tiny_model(1, 1)
    model.start(0.0, flap(0.0))
    model.step(0.1, flap(0.1))
    with VtkSeriesWriter(tmp_path, subdir="", rotation=LAB_FROM_INERTIAL) as writer:
        writer.add_step(0.1, model)
    wings = read_vtk_xml(tmp_path / "wings_000000.vtp")
    expected = np.concatenate([g.reshape(-1, 3) for g in model.placed_panel_nodes()])
    np.testing.assert_allclose(wings["points"], expected @ LAB_FROM_INERTIAL.T, atol=1e-15)
    assert "pressure_jump" not in wings["cell_data"]
    assert (tmp_path / "wings.pvd").is_file()
    with pytest.raises(RuntimeError, match="closed"):
        writer.add_step(0.2, model)


def test_spheroid_grid_lies_on_the_spheroid() -> None:
    shape = BodyShape("abdomen", np.array([-0.01, 0.0, 0.0]), np.array([0.01, 0.003, 0.003]))
    rot, pos = rot_x(0.7) @ rot_x(0.2), np.array([0.1, -0.2, 0.3])
    grid = spheroid_grid(shape, SimpleNamespace(rotation=rot, position=pos), 6, 8)
    assert grid.shape == (7, 9, 3)
    local = (grid - pos) @ rot - shape.center
    np.testing.assert_allclose(np.sum((local / shape.semi_axes) ** 2, axis=-1), 1.0, rtol=1e-12)


def test_butterfly_body_shapes_from_preset() -> None:
    from papilio.morphology import load_preset

    b = load_preset("parantica_sita_b")
    thorax, abdomen = butterfly_body_shapes(b)
    assert thorax.semi_axes[0] == b.thorax_shape.semi_length
    assert abdomen.center[0] == -b.abdomen_shape.semi_length


def test_series_writer_points_and_flow_fields(tmp_path: Path) -> None:
    from papilio.analysis.flowfield import FlowField, UniformGrid

    grid = UniformGrid.from_bounds((0, 0, 0), (1, 1, 0), (3, 2, 1))
    writer = VtkSeriesWriter(tmp_path, rotation=LAB_FROM_INERTIAL)
    pts = [RNG.normal(size=(4, 3)), RNG.normal(size=(6, 3))]
    for n, p in enumerate(pts):
        writer.add_points("tracers", 0.1 * n, p, {"age": np.arange(len(p), dtype=float)})
        vel = RNG.normal(size=(*grid.shape, 3))
        writer.add_flow_field("flow", 0.1 * n, FlowField(grid, vel))
    writer.close()
    vtk = tmp_path / "vtk"
    assert [e.file for e in read_pvd(vtk / "tracers.pvd")] == ["tracers_000000.vtp",
                                                               "tracers_000001.vtp"]
    back = read_vtk_xml(vtk / "tracers_000001.vtp")
    np.testing.assert_allclose(back["points"], pts[1] @ LAB_FROM_INERTIAL.T, atol=1e-15)
    assert back["n_verts"] == 6
    flow = read_vtk_xml(vtk / "flow_000001.vti")
    np.testing.assert_array_equal(flow["point_data"]["velocity"],
                                  vel.transpose(2, 1, 0, 3).reshape(-1, 3))
    assert [e.time for e in read_pvd(vtk / "flow.pvd")] == [0.0, 0.1]
    with pytest.raises(ValueError, match="reserved"):
        VtkSeriesWriter(tmp_path / "x").add_points("wake", 0.0, np.zeros((1, 3)))


def test_body_spheroids_follow_the_dynamics_poses(tmp_path: Path) -> None:
    """Thorax and abdomen drawn from ButterflyModel.body_states: the abdomen's rear pole is
    2 l_a behind its joint along -i_a, the thorax's nose l_t ahead of its COM along i_t."""
    from papilio.dynamics import ButterflyModel
    from papilio.morphology import load_preset

    b = load_preset("parantica_sita_b")
    dyn = ButterflyModel(b.bodies, b.joints)
    q = np.zeros(15)
    q[0:3] = [0.01, 0.02, -0.003]
    q[4] = np.radians(20.0)  # thorax pitch
    q[8] = -0.3  # theta_a = 0.3 rad, abdomen tip up
    states = dyn.body_states(q)
    shapes = butterfly_body_shapes(b)
    with VtkSeriesWriter(tmp_path, body_shapes=shapes) as writer:
        model = tiny_model(1, 1)
        model.start(0.0, flap(0.0))
        writer.add_step(0.0, model, body_poses=states)
    body = read_vtk_xml(tmp_path / "vtk" / "body_000000.vtp")
    n_nodes = (12 + 1) * (16 + 1)
    thorax, abdomen = body["points"][:n_nodes], body["points"][n_nodes:]
    i_t, i_a = states["thorax"].rotation[:, 0], states["abdomen"].rotation[:, 0]
    np.testing.assert_allclose(thorax[0], states["thorax"].position
                               + b.thorax_shape.semi_length * i_t, atol=1e-15)
    np.testing.assert_allclose(abdomen[-1], states["abdomen"].position
                               - 2 * b.abdomen_shape.semi_length * i_a, atol=1e-15)
    np.testing.assert_array_equal(body["cell_data"]["surface"][[0, -1]], [0, 1])
