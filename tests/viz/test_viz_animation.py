"""papilio.viz.animation and scene: snapshots recorded from a running model, MP4/GIF files
read back with imageio (frame count and size)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import imageio.v2 as iio2
import imageio.v3 as iio3
import numpy as np
import pytest

from papilio.aero import SurfaceKinematics
from papilio.aero.vlm import LiftingSurface, VortexLatticeModel, mirror_nodes, rectangular_planform
from papilio.dynamics.frames import rot_x
from papilio.io.vtk import BodyShape, VtkSeriesWriter
from papilio.viz import animation
from papilio.viz.animation import record_snapshots, render_frames, write_animation
from papilio.viz.scene import SnapshotRecorder, snapshot_from_model, snapshot_from_vtk

SHAPES = [BodyShape("thorax", np.zeros(3), np.array([0.4, 0.1, 0.1]))]


def model() -> VortexLatticeModel:
    right = LiftingSurface.from_planform(rectangular_planform(1.0, 2.0), 1, 2)
    left = LiftingSurface(mirror_nodes(right.nodes), name="left")
    return VortexLatticeModel([right, left], freestream=(1.0, 0.0, 0.0))


def kin(t: float) -> list[SurfaceKinematics]:
    z = np.zeros(3)
    return [SurfaceKinematics(z, rot_x(0.5 * np.sin(3 * t))),
            SurfaceKinematics(z, rot_x(-0.5 * np.sin(3 * t)))]


def pose(t: float) -> dict[str, SimpleNamespace]:
    return {"thorax": SimpleNamespace(rotation=np.eye(3), position=np.array([0.2, 0.0, 0.0]))}


@pytest.fixture(scope="module")
def snapshots():
    return record_snapshots(model(), kin, 0.1 * np.arange(7), every=2, body_poses=pose,
                            body_shapes=SHAPES)


def test_recorder_keeps_every_nth_step(snapshots) -> None:
    assert [round(s.time, 12) for s in snapshots] == [0.0, 0.2, 0.4, 0.6]
    last = snapshots[-1]
    assert len(last.wings) == 2 and len(last.wakes) == 2 and len(last.bodies) == 1
    assert last.wakes[0].shape == (7, 3, 3)  # six rows shed after six steps
    assert last.wake_circulation[0].shape == (6, 2)
    recorder = SnapshotRecorder(every=3)
    m = model()
    m.start(0.0, kin(0.0))
    kept = [recorder.record(m) is not None for _ in range(7)]
    assert kept == [True, False, False, True, False, False, True]


def test_snapshot_copies_do_not_follow_the_model() -> None:
    m = model()
    m.start(0.0, kin(0.0))
    m.step(0.1, kin(0.1))
    snap = snapshot_from_model(m)
    before = snap.wakes[0].copy()
    m.step(0.2, kin(0.2))
    np.testing.assert_array_equal(snap.wakes[0], before)


def test_snapshot_from_vtk_matches_snapshot_from_model(tmp_path: Path) -> None:
    m = model()
    m.start(0.0, kin(0.0))
    for n in (1, 2, 3):
        m.step(0.1 * n, kin(0.1 * n))
    writer = VtkSeriesWriter(tmp_path, body_shapes=SHAPES)
    writer.add_step(0.3, m, body_poses=pose(0.3))
    vtk = tmp_path / "vtk"
    back = snapshot_from_vtk(vtk / "wings_000000.vtp", vtk / "wake_000000.vtp",
                             vtk / "body_000000.vtp", 0.3)
    direct = snapshot_from_model(m, body_poses=pose(0.3), body_shapes=SHAPES)
    for a, b in zip((*back.wings, *back.wakes, *back.bodies),
                    (*direct.wings, *direct.wakes, *direct.bodies), strict=True):
        np.testing.assert_array_equal(a, b)
    for a, b in zip((*back.wing_circulation, *back.wake_circulation),
                    (*direct.wing_circulation, *direct.wake_circulation), strict=True):
        np.testing.assert_array_equal(a, b)


def test_frames_have_fixed_size(snapshots) -> None:
    frames = render_frames(snapshots[:2], view="side", vertical_axis="z")
    assert [f.shape for f in frames] == [(480, 640, 3)] * 2
    assert frames[0].dtype == np.uint8
    assert not np.array_equal(frames[0], frames[1])  # the wings moved


def test_mp4_reads_back_with_the_frame_count(tmp_path: Path, snapshots) -> None:
    path = write_animation(snapshots, tmp_path / "flap.mp4", fps=4)
    assert path == tmp_path / "flap.mp4"
    reader = iio2.get_reader(path, format="FFMPEG")
    try:
        assert reader.count_frames() == len(snapshots)
        assert reader.get_data(0).shape == (480, 640, 3)
    finally:
        reader.close()
    assert [p.name for p in tmp_path.iterdir()] == ["flap.mp4"]


def test_gif_and_fallback(tmp_path: Path, snapshots, monkeypatch) -> None:
    gif = write_animation(snapshots[:3], tmp_path / "a.gif", fps=5)
    assert iio3.imread(gif, index=None).shape[:3] == (3, 480, 640)

    def broken(*args, **kwargs):
        raise RuntimeError("no ffmpeg here")

    monkeypatch.setattr(animation, "_write_mp4", broken)
    with pytest.warns(UserWarning, match="GIF"):
        out = write_animation(snapshots[:2], tmp_path / "b.mp4", fps=5)
    assert out == tmp_path / "b.gif"
    assert iio3.imread(out, index=None).shape[0] == 2
    assert not (tmp_path / "b.mp4").exists()
    with pytest.raises(ValueError, match="mp4 or .gif"):
        write_animation(snapshots, tmp_path / "c.avi")


def test_record_snapshots_carries_tracers(tmp_path: Path) -> None:
    from papilio.analysis.flowfield import TracerLine

    line = TracerLine((-0.5, -1.0, 0.2), (-0.5, 1.0, 0.2), 4, release_interval=0.1)
    snaps = record_snapshots(model(), kin, 0.1 * np.arange(4), tracers=line)
    assert [len(s.tracers) for s in snaps] == [4, 8, 12, 16]
    np.testing.assert_array_equal(snaps[-1].tracers, line.positions)
    path = write_animation(snaps, tmp_path / "t.gif", fps=5, view="top")
    assert iio3.imread(path, index=None).shape[0] == 4
