"""VTK XML files for ParaView: wing lattices, wakes, body spheroids, points and flow fields.

Formats written (VTK XML, version 1.0, little-endian, ``header_type="UInt64"``)
-------------------------------------------------------------------------------
``.vtp`` PolyData
    Quadrilateral surfaces (wing panels, wake rings, body spheroids) or vertices (tracers).
``.vti`` ImageData
    Point data on a uniform axis-aligned grid (flow fields, :mod:`papilio.analysis.flowfield`).
``.pvd`` Collection
    A time series: one ``<DataSet timestep=... file=...>`` per saved step. ParaView opens a
    ``.pvd`` as one animated data set.

Arrays are written either as ``format="ascii"`` (default; every float as Python's shortest
round-trip ``repr``, so reading back gives the exact values) or ``format="binary"`` (base64 of
a UInt64 byte count followed by the raw little-endian values; smaller files, also exact).
Every file is written atomically: to a temporary file in the same folder, then
:func:`os.replace`, so a reader (or a crash) never sees half a file.

Lattice conventions follow :mod:`papilio.aero.vlm.lattice`: a node grid ``(R + 1, C + 1, 3)``
gives points in row-major order (node ``(i, j)`` is point ``i (C + 1) + j``) and ``R C`` quads in
row-major order (quad ``(i, j)`` is cell ``i C + j``, corners ``(i, j), (i+1, j), (i+1, j+1),
(i, j+1)``), so a ring-strength array ``(R, C)`` is cell data as ``strengths.ravel()``.

Frames: points are written in the frame they are given in: the aerodynamics model's frame
(papilio.simulate drives it in the laboratory frame, x downstream, y up, Yokoyama et al. 2013's
figures' frame), unless a ``rotation`` is passed (e.g. :data:`papilio.dynamics.LAB_FROM_INERTIAL`
for a model driven in the inertial frame).
"""

from __future__ import annotations

import base64
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol
from xml.sax.saxutils import quoteattr

import numpy as np
from numpy.typing import ArrayLike, NDArray

from papilio.files import atomic_write_text

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

ENCODINGS = ("ascii", "binary")

_VTK_TYPES = {
    np.dtype(np.float64): "Float64",
    np.dtype(np.float32): "Float32",
    np.dtype(np.int64): "Int64",
    np.dtype(np.int32): "Int32",
    np.dtype(np.uint8): "UInt8",
}


# ---------------------------------------------------------------------------------- low level
def _array_values(values: NDArray[Any], encoding: str) -> str:
    """The text inside one <DataArray> element."""
    flat = np.ascontiguousarray(values).ravel()
    if encoding == "ascii":
        if flat.dtype.kind == "f":
            return " ".join(map(repr, flat.astype(np.float64).tolist()))
        return " ".join(map(str, flat.tolist()))
    raw = flat.astype(flat.dtype.newbyteorder("<"), copy=False).tobytes()
    header = np.array([len(raw)], dtype="<u8").tobytes()
    return base64.b64encode(header + raw).decode("ascii")


def data_array_xml(
    values: NDArray[Any], name: str | None, encoding: str, components: int | None = None
) -> str:
    """One ``<DataArray>`` element.

    Parameters
    ----------
    values
        The values (any shape; written flattened in C order). Booleans are written as UInt8,
        other integers as Int32 where they fit (else Int64), floats as Float64 unless
        already Float32.
    name
        The ``Name`` attribute, or None for none.
    encoding
        ``"ascii"`` or ``"binary"`` (base64 of a UInt64 byte count + little-endian values).
    components
        ``NumberOfComponents`` (default 1).

    Returns
    -------
    str
        The element's text.
    """
    values = np.asarray(values)
    if values.dtype.kind == "b":
        values = values.astype(np.uint8)
    elif values.dtype.kind in "iu" and values.dtype != np.uint8:
        # Int32 where the values fit (half the bytes of Int64; VTK reads either)
        fits = values.size == 0 or (values.min() >= -(2**31) and values.max() < 2**31)
        values = values.astype(np.int32 if fits else np.int64)
    elif values.dtype.kind == "f" and values.dtype not in _VTK_TYPES:
        values = values.astype(np.float64)
    vtk_type = _VTK_TYPES[values.dtype]
    if components is None:
        components = 1
    name_attr = f" Name={quoteattr(name)}" if name is not None else ""
    return (
        f'<DataArray type="{vtk_type}"{name_attr} NumberOfComponents="{components}" '
        f'format="{encoding}">{_array_values(values, encoding)}</DataArray>'
    )


def _attribute_block(tag: str, data: Mapping[str, ArrayLike], count: int, encoding: str) -> str:
    """<PointData> or <CellData> with one array per entry (scalars (n,) or vectors (n, k))."""
    parts = [f"<{tag}>"]
    for name, arr in data.items():
        a = np.asarray(arr)
        if a.shape[0] != count:
            raise ValueError(f"{tag} array {name!r}: {a.shape[0]} values for {count} entries")
        components = 1 if a.ndim == 1 else int(np.prod(a.shape[1:]))
        parts.append(data_array_xml(a.reshape(count, components), name, encoding, components))
    parts.append(f"</{tag}>")
    return "".join(parts)


def _check_encoding(encoding: str) -> None:
    if encoding not in ENCODINGS:
        raise ValueError(f"encoding = {encoding!r}: must be one of {', '.join(ENCODINGS)}")


def _header(kind: str) -> str:
    return (
        '<?xml version="1.0"?>\n'
        f'<VTKFile type="{kind}" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
    )


def polydata_xml(
    points: ArrayLike,
    polys: Sequence[Sequence[int]] | IntArray | None = None,
    verts: bool = False,
    point_data: Mapping[str, ArrayLike] | None = None,
    cell_data: Mapping[str, ArrayLike] | None = None,
    encoding: str = "ascii",
) -> str:
    """The text of a VTK XML PolyData file.

    Parameters
    ----------
    points
        (N, 3) point coordinates [m].
    polys
        (M, k) point indices of M polygons with k corners each (quads: k = 4), or None.
    verts
        If True (and ``polys`` is None), every point is also a vertex cell (point clouds).
    point_data
        Arrays of N values (or (N, k) vectors), keyed by name.
    cell_data
        Arrays of M values (one per polygon or vertex), keyed by name.
    encoding
        ``"ascii"`` or ``"binary"`` (base64).

    Returns
    -------
    str
        The file's text.
    """
    _check_encoding(encoding)
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n_points = pts.shape[0]
    if polys is not None and verts:
        raise ValueError("polydata: give polygons or vertices, not both")
    if polys is not None:
        conn = np.asarray(polys, dtype=np.int64)
        conn = conn.reshape(-1, conn.shape[-1] if conn.size else 4)
        n_polys, n_verts = conn.shape[0], 0
    else:
        conn = np.zeros((0, 4), dtype=np.int64)
        n_polys, n_verts = 0, (n_points if verts else 0)
    n_cells = n_polys + n_verts
    out = [
        _header("PolyData"),
        "<PolyData>\n",
        f'<Piece NumberOfPoints="{n_points}" NumberOfVerts="{n_verts}" NumberOfLines="0" '
        f'NumberOfStrips="0" NumberOfPolys="{n_polys}">\n',
        _attribute_block("PointData", point_data or {}, n_points, encoding),
        "\n",
        _attribute_block("CellData", cell_data or {}, n_cells, encoding),
        "\n<Points>",
        data_array_xml(pts, "Points", encoding, 3),
        "</Points>\n",
    ]
    if n_verts:
        out += [
            "<Verts>",
            data_array_xml(np.arange(n_points, dtype=np.int64), "connectivity", encoding),
            data_array_xml(np.arange(1, n_points + 1, dtype=np.int64), "offsets", encoding),
            "</Verts>\n",
        ]
    k = conn.shape[1]
    out += [
        "<Polys>",
        data_array_xml(conn.ravel(), "connectivity", encoding),
        data_array_xml(k * np.arange(1, n_polys + 1, dtype=np.int64), "offsets", encoding),
        "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n",
    ]
    return "".join(out)


def write_polydata(
    path: str | os.PathLike[str],
    points: ArrayLike,
    polys: Sequence[Sequence[int]] | IntArray | None = None,
    verts: bool = False,
    point_data: Mapping[str, ArrayLike] | None = None,
    cell_data: Mapping[str, ArrayLike] | None = None,
    encoding: str = "ascii",
) -> Path:
    """Write a VTK XML PolyData file (``.vtp``) atomically; see :func:`polydata_xml`.

    Parameters
    ----------
    path
        Destination (``.vtp``).
    points, polys, verts, point_data, cell_data, encoding
        As in :func:`polydata_xml`.

    Returns
    -------
    Path
        The written file.
    """
    text = polydata_xml(points, polys, verts, point_data, cell_data, encoding)
    return atomic_write_text(path, text)


def write_points(
    path: str | os.PathLike[str],
    points: ArrayLike,
    point_data: Mapping[str, ArrayLike] | None = None,
    encoding: str = "ascii",
) -> Path:
    """Write a point cloud (every point a vertex cell) as ``.vtp``, e.g. passive tracers.

    Parameters
    ----------
    path
        Destination (``.vtp``).
    points
        (N, 3) positions [m].
    point_data
        Arrays of N values (or (N, k)), keyed by name.
    encoding
        ``"ascii"`` or ``"binary"``.

    Returns
    -------
    Path
        The written file.
    """
    return write_polydata(path, points, verts=True, point_data=point_data, encoding=encoding)


def image_data_xml(
    origin: ArrayLike,
    spacing: ArrayLike,
    shape: Sequence[int],
    point_data: Mapping[str, ArrayLike],
    encoding: str = "ascii",
) -> str:
    """The text of a VTK XML ImageData file (uniform axis-aligned grid).

    Parameters
    ----------
    origin
        (3,) position of grid point (0, 0, 0) [m].
    spacing
        (3,) grid spacing along x, y, z [m].
    shape
        (nx, ny, nz) number of points along each axis (1 for a plane's normal axis).
    point_data
        Arrays of shape (nx, ny, nz) (scalars) or (nx, ny, nz, k) (vectors, tensors flattened
        to k components), keyed by name; they are written in VTK's order (x fastest).
    encoding
        ``"ascii"`` or ``"binary"``.

    Returns
    -------
    str
        The file's text.
    """
    _check_encoding(encoding)
    nx, ny, nz = (int(n) for n in shape)
    extent = f"0 {nx - 1} 0 {ny - 1} 0 {nz - 1}"
    o = " ".join(map(repr, np.asarray(origin, dtype=float).reshape(3).tolist()))
    s = " ".join(map(repr, np.asarray(spacing, dtype=float).reshape(3).tolist()))
    n_points = nx * ny * nz
    arrays = {}
    for name, arr in point_data.items():
        a = np.asarray(arr)
        if a.shape[:3] != (nx, ny, nz):
            raise ValueError(f"point data {name!r}: shape {a.shape} does not start with {shape}")
        a = a.reshape(nx, ny, nz, -1)
        arrays[name] = np.ascontiguousarray(a.transpose(2, 1, 0, 3)).reshape(n_points, -1)
    return "".join(
        [
            _header("ImageData"),
            f'<ImageData WholeExtent="{extent}" Origin="{o}" Spacing="{s}" '
            'Direction="1 0 0 0 1 0 0 0 1">\n',
            f'<Piece Extent="{extent}">\n',
            _attribute_block("PointData", arrays, n_points, encoding),
            "\n<CellData></CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n",
        ]
    )


def write_image_data(
    path: str | os.PathLike[str],
    origin: ArrayLike,
    spacing: ArrayLike,
    shape: Sequence[int],
    point_data: Mapping[str, ArrayLike],
    encoding: str = "ascii",
) -> Path:
    """Write a VTK XML ImageData file (``.vti``) atomically; see :func:`image_data_xml`.

    Parameters
    ----------
    path
        Destination (``.vti``).
    origin, spacing, shape, point_data, encoding
        As in :func:`image_data_xml`.

    Returns
    -------
    Path
        The written file.
    """
    return atomic_write_text(path, image_data_xml(origin, spacing, shape, point_data, encoding))


@dataclass(frozen=True)
class PvdEntry:
    """One data set of a ``.pvd`` collection.

    Attributes
    ----------
    time
        Time [s] of the step.
    file
        File name relative to the ``.pvd``'s folder.
    part
        Part index (several files at the same time step form one multiblock data set).
    """

    time: float
    file: str
    part: int = 0


def write_pvd(path: str | os.PathLike[str], entries: Sequence[PvdEntry]) -> Path:
    """Write a ParaView collection (``.pvd``) listing time steps, atomically.

    Parameters
    ----------
    path
        Destination (``.pvd``).
    entries
        The data sets, in time order.

    Returns
    -------
    Path
        The written file.
    """
    lines = [
        '<?xml version="1.0"?>',
        '<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">',
        "<Collection>",
    ]
    lines += [
        f'<DataSet timestep="{e.time!r}" group="" part="{e.part}" file={quoteattr(e.file)}/>'
        for e in entries
    ]
    lines += ["</Collection>", "</VTKFile>", ""]
    return atomic_write_text(path, "\n".join(lines))


# ---------------------------------------------------------------------------------- geometry
def lattice_quads(n_rows: int, n_cols: int, offset: int = 0) -> IntArray:
    """Quad connectivity of a ``(n_rows + 1, n_cols + 1)`` node grid, row-major.

    Parameters
    ----------
    n_rows, n_cols
        Number of quads along each grid direction.
    offset
        Added to every point index (for several grids in one file).

    Returns
    -------
    ndarray of int64
        (n_rows n_cols, 4) corners ``(i, j), (i+1, j), (i+1, j+1), (i, j+1)`` of quad (i, j).
    """
    i, j = np.meshgrid(np.arange(n_rows), np.arange(n_cols), indexing="ij")
    c = n_cols + 1
    a = i * c + j
    quads = np.stack([a, a + c, a + c + 1, a + 1], axis=-1).reshape(-1, 4)
    return quads.astype(np.int64) + offset


def _rotate(points: FloatArray, rotation: FloatArray | None) -> FloatArray:
    return points if rotation is None else points @ np.asarray(rotation, dtype=float).T


@dataclass(frozen=True)
class BodyShape:
    """A spheroidal body part drawn in 3D views (thorax, abdomen).

    Attributes
    ----------
    name
        Body name (``"thorax"``, ``"abdomen"``), as in :data:`papilio.dynamics.BODY_NAMES`.
    center
        (3,) centre of the spheroid [m] in the body's own frame (from its joint).
    semi_axes
        (3,) semi-axes [m] along the body frame's axes, e.g. ``(l, w, w)``.
    """

    name: str
    center: FloatArray
    semi_axes: FloatArray


def butterfly_body_shapes(butterfly: Any) -> list[BodyShape]:
    """Thorax and abdomen spheroids of a :class:`papilio.morphology.Butterfly`.

    Parameters
    ----------
    butterfly
        The morphology (uses ``thorax_shape`` and ``abdomen_shape``; Yokoyama et al. 2013 Sec. II B:
        the thorax is centred on its frame origin, the abdomen extends backward from its joint).

    Returns
    -------
    list of BodyShape
        ``[thorax, abdomen]``.
    """
    t, a = butterfly.thorax_shape, butterfly.abdomen_shape
    return [
        BodyShape("thorax", np.zeros(3), np.array([t.semi_length, t.semi_width, t.semi_width])),
        BodyShape(
            "abdomen",
            np.array([-a.semi_length, 0.0, 0.0]),
            np.array([a.semi_length, a.semi_width, a.semi_width]),
        ),
    ]


class Pose(Protocol):
    """Anything with a body frame's ``rotation`` (3, 3) and ``position`` (3,) (BodyState)."""

    rotation: FloatArray
    position: FloatArray


def spheroid_grid(
    shape: BodyShape, pose: Pose, n_lat: int = 12, n_lon: int = 16
) -> FloatArray:
    """Node grid of a body spheroid placed at a pose.

    Parameters
    ----------
    shape
        The spheroid in its body frame.
    pose
        The body frame's pose: ``rotation`` (3, 3), body axes as columns, and ``position`` (3,)
        [m], both in the world frame (e.g. :meth:`papilio.dynamics.ButterflyModel.body_states`).
    n_lat, n_lon
        Quads along the long axis (pole to pole) and around it.

    Returns
    -------
    ndarray
        (n_lat + 1, n_lon + 1, 3) surface nodes [m] in the world frame (the last column repeats
        the first, closing the surface).
    """
    u = np.linspace(0.0, np.pi, n_lat + 1)[:, None]
    v = np.linspace(0.0, 2.0 * np.pi, n_lon + 1)[None, :]
    a, b, c = np.asarray(shape.semi_axes, dtype=float)
    local = np.stack(
        np.broadcast_arrays(a * np.cos(u), b * np.sin(u) * np.cos(v), c * np.sin(u) * np.sin(v)),
        axis=-1,
    ) + np.asarray(shape.center, dtype=float)
    rot = np.asarray(pose.rotation, dtype=float)
    return local @ rot.T + np.asarray(pose.position, dtype=float)


def lattice_polydata(
    grids: Sequence[FloatArray],
    cell_data: Mapping[str, Sequence[ArrayLike]] | None = None,
    point_data: Mapping[str, Sequence[ArrayLike]] | None = None,
    rotation: FloatArray | None = None,
) -> tuple[FloatArray, IntArray, dict[str, NDArray[Any]], dict[str, NDArray[Any]]]:
    """Merge several node grids into one point set and quad list (with a ``grid`` index).

    Parameters
    ----------
    grids
        Node grids ``(R_k + 1, C_k + 1, 3)`` [m].
    cell_data
        Per name, one ``(R_k, C_k)`` array per grid.
    point_data
        Per name, one ``(R_k + 1, C_k + 1)`` array per grid.
    rotation
        Optional (3, 3) matrix applied to every point (``p' = R p``).

    Returns
    -------
    points, quads, point_data, cell_data
        Merged arrays; ``cell_data["surface"]`` holds each quad's grid index.
    """
    pts, quads, surface = [], [], []
    offset = 0
    for k, g in enumerate(grids):
        g = np.asarray(g, dtype=float)
        r, c = g.shape[0] - 1, g.shape[1] - 1
        pts.append(g.reshape(-1, 3))
        quads.append(lattice_quads(r, c, offset))
        surface.append(np.full(r * c, k, dtype=np.int64))
        offset += g.shape[0] * g.shape[1]
    points = _rotate(np.concatenate(pts) if pts else np.zeros((0, 3)), rotation)
    cells = {
        name: np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
        for name, arrays in (cell_data or {}).items()
    }
    cells["surface"] = np.concatenate(surface) if surface else np.zeros(0, dtype=np.int64)
    points_data = {
        name: np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
        for name, arrays in (point_data or {}).items()
    }
    connectivity = np.concatenate(quads) if quads else np.zeros((0, 4), dtype=np.int64)
    return points, connectivity, points_data, cells


# ---------------------------------------------------------------------------------- series
@dataclass
class _Series:
    pvd: str
    entries: list[PvdEntry] = field(default_factory=list)


class VtkSeriesWriter:
    """Write wings, wakes and (optionally) body spheroids of saved steps, with ``.pvd`` series.

    Files go to ``directory / subdir`` (default ``DIR/vtk/``)::

        wings_000000.vtp ...  wings.pvd   panels of every wing (cell data: circulation [m^2/s],
                                          pressure_jump [Pa] when loads are given, surface)
        wake_000000.vtp  ...  wake.pvd    wake rings of every wing (cell data: circulation
                                          [m^2/s], age [s], surface; point data: age [s])
        body_000000.vtp  ...  body.pvd    thorax / abdomen spheroids (cell data: surface)
        NAME_000000.vtp  ...  NAME.pvd    point sets given to :meth:`add_points` (tracers)
        NAME_000000.vti  ...  NAME.pvd    flow fields given to :meth:`add_flow_field`

    Each ``.pvd`` is rewritten (atomically) after every step, so a run that stops early still
    leaves a series ParaView can open; :meth:`close` writes them a last time.

    Parameters
    ----------
    directory
        Run folder; the files go to ``directory / subdir``.
    subdir
        Sub-folder name (``"vtk"``); ``""`` writes into ``directory`` itself.
    rotation
        Optional (3, 3) matrix applied to every point (e.g.
        :data:`papilio.dynamics.LAB_FROM_INERTIAL` to write laboratory-frame coordinates);
        default: the aerodynamics model's (inertial) frame as it is.
    body_shapes
        Spheroids to draw when :meth:`add_step` gets body poses (e.g.
        :func:`butterfly_body_shapes`).
    encoding
        ``"binary"`` (default: base64, about half the size of ascii and as exact) or
        ``"ascii"``.
    """

    def __init__(
        self,
        directory: str | os.PathLike[str],
        subdir: str = "vtk",
        rotation: ArrayLike | None = None,
        body_shapes: Sequence[BodyShape] = (),
        encoding: str = "binary",
    ) -> None:
        _check_encoding(encoding)
        self.directory = Path(directory) / subdir if subdir else Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.rotation = None if rotation is None else np.asarray(rotation, dtype=float)
        self.body_shapes = list(body_shapes)
        self.encoding = encoding
        self._series = {name: _Series(f"{name}.pvd") for name in ("wings", "wake", "body")}
        self._extra_counts: dict[str, int] = {}
        self._count = 0
        self._closed = False

    @property
    def n_steps(self) -> int:
        """Number of steps written so far."""
        return self._count

    def state(self) -> dict[str, Any]:
        """What the writer has written, as plain data (JSON-able) for a checkpoint.

        Returns
        -------
        dict
            ``{"count": steps written, "extra_counts": {series: steps},
            "series": {series: [[time, file name], ...]}}``.
        """
        return {
            "count": self._count,
            "extra_counts": dict(self._extra_counts),
            "series": {name: [[e.time, e.file] for e in s.entries]
                       for name, s in self._series.items()},
        }

    def restore(self, state: Mapping[str, Any]) -> list[Path]:
        """Continue the series from a :meth:`state` (a resumed run).

        The frames written after that state (by a run that went on past its checkpoint) are
        deleted and the ``.pvd`` collections rewritten, so the series holds exactly what an
        uninterrupted run would have written up to the state's instant.

        Parameters
        ----------
        state : mapping
            A state from :meth:`state`.

        Returns
        -------
        list of Path
            The stale frame files removed.
        """
        self._count = int(state["count"])
        self._extra_counts = {str(k): int(v) for k, v in state["extra_counts"].items()}
        self._series = {name: _Series(f"{name}.pvd") for name in ("wings", "wake", "body")}
        for name, entries in state["series"].items():
            self._series[name] = _Series(f"{name}.pvd",
                                         [PvdEntry(float(t), str(f)) for t, f in entries])
        removed = []
        pattern = re.compile(r"(.+)_(\d{6})\.vt[pi]")
        for path in sorted(self.directory.glob("*_[0-9][0-9][0-9][0-9][0-9][0-9].vt?")):
            m = pattern.fullmatch(path.name)
            if m is None:
                continue
            name, index = m.group(1), int(m.group(2))
            kept = self._count if name in ("wings", "wake", "body") else \
                self._extra_counts.get(name, 0)
            if index >= kept:
                path.unlink(missing_ok=True)
                removed.append(path)
        for series in self._series.values():
            if not series.entries:
                (self.directory / series.pvd).unlink(missing_ok=True)
        self._write_collections()
        return removed

    def add_step(
        self,
        time: float,
        model: Any,
        loads: Sequence[Any] | None = None,
        body_poses: Mapping[str, Pose] | None = None,
    ) -> list[Path]:
        """Write the model's current wings and wakes (and bodies) as one saved step.

        Parameters
        ----------
        time
            Simulation time [s] of the step (the ``.pvd`` time stamp).
        model
            A :class:`papilio.aero.vlm.VortexLatticeModel` after ``start``/``step``.
        loads
            The list of :class:`papilio.aero.SurfaceLoads` the last ``step`` returned; gives
            the ``pressure_jump`` cell data (omitted when None).
        body_poses
            Body poses keyed by name (e.g. ``ButterflyModel.body_states(q, frame=...)`` in the
            aerodynamics model's frame) for the spheroids in ``body_shapes``.

        Returns
        -------
        list of Path
            The files written for this step.
        """
        if self._closed:
            raise RuntimeError("VtkSeriesWriter.add_step: the writer is closed")
        index = self._count
        written = [self._write_wings(index, time, model, loads)]
        if getattr(model, "wake_model", "free") != "none":
            written.append(self._write_wake(index, time, model))
        if body_poses is not None and self.body_shapes:
            written.append(self._write_bodies(index, time, body_poses))
        self._count += 1
        self._write_collections()
        return written

    def _add(self, series: str, index: int, time: float, text: str, ext: str = "vtp") -> Path:
        name = f"{series}_{index:06d}.{ext}"
        path = atomic_write_text(self.directory / name, text)
        self._series.setdefault(series, _Series(f"{series}.pvd"))
        self._series[series].entries.append(PvdEntry(float(time), name))
        return path

    def _extra_index(self, series: str) -> int:
        if series in ("wings", "wake", "body"):
            raise ValueError(f"series name {series!r} is reserved")
        if self._closed:
            raise RuntimeError("VtkSeriesWriter: the writer is closed")
        index = self._extra_counts.get(series, 0)
        self._extra_counts[series] = index + 1
        return index

    def add_points(
        self,
        series: str,
        time: float,
        points: ArrayLike,
        point_data: Mapping[str, ArrayLike] | None = None,
    ) -> Path:
        """Write a point set (e.g. passive tracers) as one step of its own ``series.pvd``.

        Parameters
        ----------
        series
            Series name (file stem), e.g. ``"tracers"``.
        time
            Time [s] of the step.
        points
            (N, 3) positions [m], the model's frame (``rotation`` is applied).
        point_data
            Arrays of N values keyed by name (e.g. tracer ``age`` [s]).

        Returns
        -------
        Path
            The file written.
        """
        index = self._extra_index(series)
        pts = _rotate(np.asarray(points, dtype=float).reshape(-1, 3), self.rotation)
        path = self._add(series, index, time, polydata_xml(
            pts, verts=True, point_data=point_data, encoding=self.encoding
        ))
        self._write_collections()
        return path

    def add_flow_field(self, series: str, time: float, field: Any) -> Path:
        """Write a :class:`papilio.analysis.flowfield.FlowField` as one step of ``series.pvd``.

        The grid is written as it is (ImageData is axis-aligned, so ``rotation`` is not
        applied: flow fields stay in the model's frame).

        Parameters
        ----------
        series
            Series name (file stem), e.g. ``"flow"``.
        time
            Time [s] of the step.
        field
            The flow field (velocity, disturbance, vorticity and Q-criterion are written).

        Returns
        -------
        Path
            The file written.
        """
        index = self._extra_index(series)
        name = f"{series}_{index:06d}.vti"
        path = field.write_vti(self.directory / name, encoding=self.encoding)
        self._series.setdefault(series, _Series(f"{series}.pvd"))
        self._series[series].entries.append(PvdEntry(float(time), name))
        self._write_collections()
        return path

    def _write_wings(
        self, index: int, time: float, model: Any, loads: Sequence[Any] | None
    ) -> Path:
        grids = model.placed_panel_nodes()
        cell_data: dict[str, list[ArrayLike]] = {"circulation": list(model.circulation)}
        if loads is not None:
            cell_data["pressure_jump"] = [ld.pressure_jump for ld in loads]
        pts, quads, pdata, cdata = lattice_polydata(grids, cell_data, None, self.rotation)
        return self._add("wings", index, time, polydata_xml(
            pts, quads, point_data=pdata, cell_data=cdata, encoding=self.encoding
        ))

    def _write_wake(self, index: int, time: float, model: Any) -> Path:
        # the trailing-edge wakes, then any leading-edge sheets (leading_edge = "shedding")
        wakes = [*model.wakes, *getattr(model, "leading_edge_wakes", [])]
        grids = [w.nodes for w in wakes]
        cell_age = [
            np.broadcast_to(0.5 * (w.ages[:-1] + w.ages[1:])[:, None], w.strengths.shape)
            for w in wakes
        ]
        point_age = [np.broadcast_to(w.ages[:, None], w.nodes.shape[:2]) for w in wakes]
        pts, quads, pdata, cdata = lattice_polydata(
            grids,
            {"circulation": [w.strengths for w in wakes], "age": cell_age},
            {"age": point_age},
            self.rotation,
        )
        return self._add("wake", index, time, polydata_xml(
            pts, quads, point_data=pdata, cell_data=cdata, encoding=self.encoding
        ))

    def _write_bodies(self, index: int, time: float, poses: Mapping[str, Pose]) -> Path:
        grids = [spheroid_grid(s, poses[s.name]) for s in self.body_shapes if s.name in poses]
        pts, quads, pdata, cdata = lattice_polydata(grids, None, None, self.rotation)
        return self._add("body", index, time, polydata_xml(
            pts, quads, point_data=pdata, cell_data=cdata, encoding=self.encoding
        ))

    def _write_collections(self) -> list[Path]:
        return [
            write_pvd(self.directory / s.pvd, s.entries)
            for s in self._series.values()
            if s.entries
        ]

    def close(self) -> list[Path]:
        """Write the ``.pvd`` collections a last time; returns their paths.

        Returns
        -------
        list of pathlib.Path
            The ``.pvd`` files.
        """
        paths = self._write_collections()
        self._closed = True
        return paths

    def __enter__(self) -> VtkSeriesWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# ---------------------------------------------------------------------------------- reading
def read_vtk_xml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read back a file written by this module (PolyData or ImageData, ascii or binary).

    A small reader for tests and quick checks, not a general VTK reader.

    Parameters
    ----------
    path
        A ``.vtp`` or ``.vti`` written here.

    Returns
    -------
    dict
        ``type``; ``point_data`` and ``cell_data`` (name -> array (n,) or (n, k)); for PolyData
        ``points`` (N, 3), ``polys`` (M, k) and ``n_verts``; for ImageData ``origin``,
        ``spacing``, ``extent`` (6,).
    """
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    kind = root.attrib["type"]
    out: dict[str, Any] = {"type": kind}

    def parse(elem: ET.Element) -> NDArray[Any]:
        vtk_type = elem.attrib["type"]
        dtype = np.dtype({v: k for k, v in _VTK_TYPES.items()}[vtk_type]).newbyteorder("<")
        text = (elem.text or "").strip()
        if elem.attrib.get("format") == "binary":
            raw = base64.b64decode(text)
            n = int(np.frombuffer(raw[:8], dtype="<u8")[0])
            values = np.frombuffer(raw[8 : 8 + n], dtype=dtype)
        elif not text:
            values = np.zeros(0, dtype=dtype)
        else:
            values = np.array(text.split(), dtype=dtype)
        k = int(elem.attrib.get("NumberOfComponents", "1"))
        values = values.astype(dtype.newbyteorder("="))
        return values.reshape(-1, k) if k > 1 else values

    piece = root.find(f"{kind}/Piece")
    if piece is None:
        raise ValueError(f"{path}: no <{kind}><Piece> element")
    for tag, key in (("PointData", "point_data"), ("CellData", "cell_data")):
        block = piece.find(tag)
        out[key] = {} if block is None else {e.attrib["Name"]: parse(e) for e in block}
    if kind == "PolyData":
        pts = piece.find("Points/DataArray")
        if pts is None:
            raise ValueError(f"{path}: no <Points> array")
        out["points"] = parse(pts).reshape(-1, 3)
        arrays = {e.attrib["Name"]: parse(e) for e in piece.findall("Polys/DataArray")}
        conn, offsets = arrays["connectivity"], arrays["offsets"]
        k = int(offsets[0]) if offsets.size else 4
        out["polys"] = conn.reshape(-1, k)
        out["n_verts"] = int(piece.attrib["NumberOfVerts"])
    elif kind == "ImageData":
        image = root.find("ImageData")
        if image is None:
            raise ValueError(f"{path}: no <ImageData> element")
        out["origin"] = np.array(image.attrib["Origin"].split(), dtype=float)
        out["spacing"] = np.array(image.attrib["Spacing"].split(), dtype=float)
        out["extent"] = np.array(image.attrib["WholeExtent"].split(), dtype=int)
    return out


def image_point_array(frame: Mapping[str, Any], name: str) -> NDArray[Any]:
    """A point-data array of an ImageData frame on its grid: the inverse of
    :func:`image_data_xml`'s layout (VTK's order, x fastest).

    Parameters
    ----------
    frame
        :func:`read_vtk_xml` of a ``.vti`` file.
    name
        The point-data array.

    Returns
    -------
    ndarray
        Shape ``(nx, ny, nz)`` for scalars, ``(nx, ny, nz, k)`` for ``k`` components.

    Raises
    ------
    KeyError
        If the frame has no point data ``name``.
    """
    ext = np.asarray(frame["extent"], dtype=int)
    nx, ny, nz = ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1
    flat = np.asarray(frame["point_data"][name])
    k = flat.shape[1] if flat.ndim > 1 else 1
    grid = flat.reshape(nz, ny, nx, k).transpose(2, 1, 0, 3)
    return grid[..., 0] if flat.ndim == 1 else grid


def read_pvd(path: str | os.PathLike[str]) -> list[PvdEntry]:
    """Read the entries of a ``.pvd`` collection.

    Parameters
    ----------
    path
        The ``.pvd`` file.

    Returns
    -------
    list of PvdEntry
        In file order.
    """
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    return [
        PvdEntry(float(e.attrib["timestep"]), e.attrib["file"], int(e.attrib.get("part", 0)))
        for e in root.iter("DataSet")
    ]
