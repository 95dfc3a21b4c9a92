"""Checkpoint identity (the whole validated case, floats exactly, the papilio version), damaged
checkpoint files, and the public ``state()`` / ``restore()`` of every stateful model."""

from __future__ import annotations

import copy
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from papilio.aero.interface import SurfaceKinematics
from papilio.aero.quasi_steady import QuasiSteadyModel, QuasiSteadyState
from papilio.aero.vlm import LiftingSurface, rectangular_planform
from papilio.cli import main
from papilio.dynamics import RK4, AdamsBashforth2, Heun
from papilio.errors import ConfigError
from papilio.io.case import case_from_mapping
from papilio.io.vtk import VtkSeriesWriter, read_pvd
from papilio.simulate import NullAerodynamics, Simulation
from papilio.simulate.checkpoint import SimulationState, case_identity, same_key_value


def _mapping(**aero) -> dict:
    return {"mode": "tethered", "animal": {"preset": "parantica_sita_b"},
            "flow": {"speed_m_s": 1.6}, "thorax": {"trajectory": "fixed"},
            "aerodynamics": {"model": "quasi_steady", "n_span": 3, "n_chord": 2, **aero},
            "time": {"flaps": 1, "steps_per_flap": 10}}


@pytest.fixture(scope="module")
def saved() -> SimulationState:
    """The state of a short quasi-steady tethered run after its flap."""
    sim = Simulation(case_from_mapping(_mapping()))
    sim.run()
    return sim.state()


@pytest.mark.parametrize(("change", "key"), [
    (lambda m: m["flow"].update(kinematic_viscosity_m2_s=1.5e-5), "flow.kinematic_viscosity"),
    (lambda m: m["aerodynamics"].update(wake_eddy_viscosity_factor=50.0),
     "aerodynamics.wake_eddy_viscosity_factor"),
    # a change far below repr()'s printed digits of a derived quantity but above round-off
    # (FLOAT_KEY_RTOL): a 1e-8 relative change of the thorax mass changes the bodies' masses
    # and inertias
    (lambda m: m["animal"].update(morphology={"thorax": {"mass_kg": 8.28e-5 * (1 + 1e-8)}}),
     "butterfly.thorax.mass"),
    (lambda m: m.update(output={"record_every": 2}), "record_every"),
])
def test_resume_with_any_differing_key_is_refused_naming_it(saved, change, key) -> None:
    m = _mapping()
    change(m)
    case = case_from_mapping(m)
    with pytest.raises(ConfigError) as info:
        Simulation.from_state(case, saved)
    msg = str(info.value)
    assert key in msg and "\n" not in msg
    assert msg.startswith("resume: the checkpoint was saved for another case")


def test_identity_keeps_floats_exactly() -> None:
    a = case_identity(case_from_mapping(_mapping()))
    m = _mapping()
    m["animal"]["morphology"] = {"thorax": {"mass_kg": float(np.nextafter(8.28e-5, 1.0))}}
    b = case_identity(case_from_mapping(m))
    assert a["sha256"] != b["sha256"]
    differ = sorted(k for k in a["keys"] if a["keys"][k] != b["keys"].get(k))
    assert "butterfly.thorax.mass" in differ


def test_round_off_in_derived_keys_may_resume(saved) -> None:
    """Another NumPy or CPU rounds a preset's derived numbers differently in the last digits
    (measured: 3e-13 relative in a wing's inertia between two installs); such a saved state
    must still load, and a real change (above) must not."""
    m = _mapping()
    m["animal"]["morphology"] = {"thorax": {"mass_kg": 8.28e-5 * (1 + 1e-13)}}
    case = case_from_mapping(m)
    a, b = saved.case["keys"], case_identity(case)["keys"]
    assert a["butterfly.thorax.mass"] != b["butterfly.thorax.mass"]  # the keys do differ
    assert all(same_key_value(a[k], b[k]) for k in a)
    sim = Simulation.from_state(case, saved)
    assert sim.state().time == saved.time


def test_same_key_value_compares_numbers_to_round_off_only() -> None:
    assert same_key_value([0.2800000000000006, 2.0], [0.2799999999999997, 2.0])
    assert not same_key_value([0.28, 2.0], [0.28 * (1 + 1e-9), 2.0])
    assert not same_key_value([1.0, 2.0], [[1.0], 2.0])  # another shape
    assert not same_key_value([1.0, 2.0], [1.0, 2.0, 3.0])
    assert not same_key_value("rk4", "rk2")
    assert same_key_value(0.0, 0.0) and not same_key_value(0.0, 1e-300)


def test_more_flaps_and_other_labels_may_resume(saved) -> None:
    m = _mapping()
    m["time"]["flaps"] = 2
    m["name"] = "renamed"
    m["description"] = "another label"
    sim = Simulation.from_state(case_from_mapping(m), saved)
    ds = sim.run().dataset
    assert ds["time"].values[-1] == pytest.approx(2 * sim.case.period, rel=1e-12)


def test_another_papilio_version_is_refused(saved) -> None:
    other = copy.deepcopy(saved)
    other.case["papilio_version"] = "0.0.1"
    with pytest.raises(ConfigError, match="papilio version 0.0.1 wrote the checkpoint"):
        Simulation.from_state(case_from_mapping(_mapping()), other)


def test_another_aerodynamics_model_class_is_refused(saved) -> None:
    case = case_from_mapping(_mapping())
    with pytest.raises(ConfigError, match="aerodynamics model QuasiSteadyModel"):
        Simulation.from_state(case, saved, aero=NullAerodynamics(2))


def _damaged_files(tmp_path: Path, good: Path) -> dict[str, Path]:
    data = good.read_bytes()
    out = {}
    out["truncated"] = tmp_path / "truncated.npz"
    out["truncated"].write_bytes(data[: len(data) // 2])
    out["empty"] = tmp_path / "empty.npz"
    out["empty"].write_bytes(b"")
    out["random"] = tmp_path / "random.npz"
    out["random"].write_bytes(np.random.default_rng(1).bytes(4096))
    out["no_header"] = tmp_path / "no_header.npz"
    np.savez(out["no_header"], x=np.zeros(3))
    out["bad_state"] = tmp_path / "bad_state.npz"
    np.savez(out["bad_state"], __header__=np.array(json.dumps(
        {"format": "papilio-checkpoint", "version": 2, "state": {"loop": {}}})))
    out["bit_flip"] = tmp_path / "bit_flip.npz"
    flipped = bytearray(data)
    with zipfile.ZipFile(good) as z:  # damage the last data byte of the largest array
        info = max(z.infolist(), key=lambda i: i.compress_size)
    extra = int.from_bytes(data[info.header_offset + 28: info.header_offset + 30], "little")
    at = info.header_offset + 30 + len(info.filename) + extra + info.compress_size - 1
    flipped[at] ^= 0x01
    out["bit_flip"].write_bytes(bytes(flipped))
    out["folder"] = tmp_path / "folder.npz"
    out["folder"].mkdir()
    return out


def test_damaged_checkpoints_are_refused_on_one_line(tmp_path: Path, saved) -> None:
    good = saved.save(tmp_path / "good.npz")
    for name, path in _damaged_files(tmp_path, good).items():
        with pytest.raises(ConfigError) as info:
            SimulationState.load(path)
        msg = str(info.value)
        assert "\n" not in msg and "checkpoint" in msg, name
        assert "pickle" not in msg, name  # no numpy advice to allow pickles


def test_cli_resume_from_a_damaged_checkpoint_one_line(tmp_path: Path, capsys) -> None:
    case = tmp_path / "c.toml"
    case.write_text('mode = "tethered"\n[animal]\npreset = "parantica_sita_b"\n'
                    '[aerodynamics]\nmodel = "quasi_steady"\n[time]\nflaps = 1\n'
                    'steps_per_flap = 10\n[output]\ncheckpoint_every_flaps = 1\n')
    out = tmp_path / "out"
    out.mkdir()
    (out / "checkpoint.npz").write_bytes(b"PK\x03\x04 damaged")
    rc = main(["run", str(case), "--out", str(out), "--quiet", "--resume"])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "damaged" in err


# ------------------------------------------------------------------------- model states
def _plate() -> LiftingSurface:
    return LiftingSurface.from_planform(rectangular_planform(0.1, 0.3), 2, 4)


def _kin(t: float) -> list[SurfaceKinematics]:
    return [SurfaceKinematics(np.array([0.0, 0.0, 0.01 * np.sin(7 * t)]), np.eye(3),
                              np.array([0.0, 0.0, 0.07 * np.cos(7 * t)]), np.zeros(3))]


def test_quasi_steady_state_restore_continues_identically() -> None:
    a = QuasiSteadyModel([_plate()], 1.2, (1.0, 0.0, 0.0), added_mass=True)
    a.start(0.0, _kin(0.0))
    a.step(0.01, _kin(0.01))
    saved = a.state()
    expected = [a.step(0.01 * n, _kin(0.01 * n))[0].force for n in (2, 3)]
    b = QuasiSteadyModel([_plate()], 1.2, (1.0, 0.0, 0.0), added_mass=True)
    b.restore(saved)
    got = [b.step(0.01 * n, _kin(0.01 * n))[0].force for n in (2, 3)]
    np.testing.assert_array_equal(np.array(got), np.array(expected))
    # the added-mass term depends on the restored history: without it the loads differ
    c = QuasiSteadyModel([_plate()], 1.2, (1.0, 0.0, 0.0), added_mass=True)
    c.restore(QuasiSteadyState())
    assert not np.array_equal(c.step(0.02, _kin(0.02))[0].force, expected[0])


def test_state_is_a_copy_later_steps_do_not_change() -> None:
    from papilio.aero.vlm import VortexLatticeModel

    m = VortexLatticeModel([_plate()], freestream=(1.0, 0.0, 0.0), wake="free")
    m.start(0.0, _kin(0.0))
    m.step(0.01, _kin(0.01))
    st = m.state()
    before = [np.array(g) for g in st.circulation]
    m.step(0.02, _kin(0.02))
    assert st.time == 0.01 and m.time == 0.02
    for g0, g in zip(before, st.circulation, strict=True):
        np.testing.assert_array_equal(g0, g)


@pytest.mark.parametrize("cls", [AdamsBashforth2, Heun, RK4])
def test_integrator_state_restore(cls) -> None:
    def acc(t, q, qd):
        return -4.0 * q - 0.1 * qd

    a = cls(acc)
    q, qd = np.array([1.0]), np.array([0.0])
    for k in range(3):
        q, qd = a.step(0.1 * k, q, qd, 0.1)
    b = cls(acc)
    b.restore(a.state())
    qa, _ = a.step(0.3, q, qd, 0.1)
    qb, _ = b.step(0.3, q, qd, 0.1)
    np.testing.assert_array_equal(qa, qb)


def test_vtk_writer_restore_drops_later_frames_and_keeps_extra_counts(tmp_path: Path) -> None:
    from papilio.aero.vlm import VortexLatticeModel

    m = VortexLatticeModel([_plate()], freestream=(1.0, 0.0, 0.0), wake="free")
    m.start(0.0, _kin(0.0))
    w = VtkSeriesWriter(tmp_path)
    w.add_step(0.0, m)
    w.add_points("tracers", 0.0, np.zeros((2, 3)))
    saved = json.loads(json.dumps(w.state()))  # as it is kept in a checkpoint
    for n in (1, 2):
        m.step(0.01 * n, _kin(0.01 * n))
        w.add_step(0.01 * n, m)
        w.add_points("tracers", 0.01 * n, np.zeros((2, 3)))
    assert (tmp_path / "vtk" / "wings_000002.vtp").exists()
    r = VtkSeriesWriter(tmp_path)
    removed = r.restore(saved)
    names = sorted(p.name for p in removed)
    assert names == ["tracers_000001.vtp", "tracers_000002.vtp", "wake_000001.vtp",
                     "wake_000002.vtp", "wings_000001.vtp", "wings_000002.vtp"]
    assert r.n_steps == 1
    assert [e.time for e in read_pvd(tmp_path / "vtk" / "wings.pvd")] == [0.0]
    # the extra series continues with the next index, not over the kept frame
    path = r.add_points("tracers", 0.05, np.zeros((2, 3)))
    assert path.name == "tracers_000001.vtp"
    assert [e.time for e in read_pvd(tmp_path / "vtk" / "tracers.pvd")] == [0.0, 0.05]
