"""Which runs mirror the vortex lattice (aerodynamics.symmetry), and that it changes nothing."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from papilio.errors import ConfigError
from papilio.io.case import load_case
from papilio.simulate import Simulation
from papilio.simulate.runs import mirror_symmetric

CASES = Path(__file__).resolve().parents[2] / "cases"


def _with(case, **aero):
    return replace(case, aerodynamics=replace(case.aerodynamics, **aero))


def test_symmetric_flights_are_mirrored_and_others_not() -> None:
    tethered = load_case(CASES / "yokoyama2013_tethered.toml")
    prescribed = load_case(CASES / "yokoyama2013_prescribed.toml")
    longitudinal = load_case(CASES / "yokoyama2013_free_flight.toml")
    assert longitudinal.free_flight.longitudinal
    six_dof = replace(longitudinal, free_flight=replace(longitudinal.free_flight,
                                                        longitudinal=False))
    assert mirror_symmetric(tethered)
    assert mirror_symmetric(prescribed)
    assert mirror_symmetric(longitudinal)
    assert not mirror_symmetric(six_dof)  # lateral motion free: never automatically
    assert not mirror_symmetric(_with(prescribed, symmetry="none"))
    assert not mirror_symmetric(_with(prescribed, model="quasi_steady"))
    passive = replace(tethered, wings=replace(tethered.wings, feathering="passive"))
    assert not mirror_symmetric(passive)
    assert mirror_symmetric(_with(passive, symmetry="mirror"))
    with pytest.raises(ConfigError, match="aerodynamics.symmetry"):
        mirror_symmetric(_with(six_dof, symmetry="mirror"))


def test_bad_symmetry_names_the_field(tmp_path: Path) -> None:
    text = (CASES / "yokoyama2013_prescribed.toml").read_text()
    path = tmp_path / "case.toml"
    path.write_text(text.replace('[aerodynamics]\n', '[aerodynamics]\nsymmetry = "left"\n', 1))
    with pytest.raises(ConfigError, match="aerodynamics.symmetry"):
        load_case(path)


def test_mirrored_prescribed_flight_equals_the_full_computation() -> None:
    """Prescribed flight of individual B, coarse and short: every recorded series of the
    mirrored run equals the full computation's to round-off (1e-12 of its largest value)."""
    case = load_case(CASES / "yokoyama2013_prescribed.toml").with_flaps(1)
    case = replace(case, time=replace(case.time, steps_per_flap=30))
    # double precision: float32 wake arithmetic would break the full computation's symmetry
    # at ~1e-6 (the case's own setting is mixed, which the mirror keeps exact)
    case = _with(case, n_chord=2, n_span=4, wake_precision="double")
    runs = {}
    for symmetry in ("none", "auto"):
        sim = Simulation(_with(case, symmetry=symmetry))
        runs[symmetry] = sim.run().dataset
        assert (sim.aero.mirror is not None) == (symmetry == "auto")
    compared = 0
    for name in runs["none"].data_vars:
        full = np.asarray(runs["none"][name].values, dtype=float)
        mirrored = np.asarray(runs["auto"][name].values, dtype=float)
        if full.size == 0 or not np.all(np.isfinite(full)):
            continue
        scale = max(float(np.max(np.abs(full))), 1e-300)
        assert np.max(np.abs(mirrored - full)) <= 1e-12 * scale, name
        compared += 1
    assert compared > 10
    force = np.asarray(runs["auto"]["aero_force"].values)
    assert np.all(force[:, 2] == 0.0)  # no side force at all: symmetric by construction


def _with_wake_precision(text: str, precision: str) -> str:
    """The case text with ``aerodynamics.wake_precision`` set to ``precision`` (the key
    replaced where the case has it, added otherwise)."""
    lines = [line for line in text.splitlines(keepends=True)
             if not line.startswith("wake_precision")]
    text = "".join(lines)
    return text.replace("[aerodynamics]\n", f'[aerodynamics]\nwake_precision = "{precision}"\n', 1)


def test_wake_precision_key_reaches_the_lattice(tmp_path: Path) -> None:
    text = (CASES / "yokoyama2013_prescribed.toml").read_text()
    path = tmp_path / "case.toml"
    for precision in ("double", "mixed"):  # the case's own setting and the other
        path.write_text(_with_wake_precision(text, precision))
        assert Simulation(load_case(path)).aero.wake_precision == precision
    path.write_text(_with_wake_precision(text, "half"))
    with pytest.raises(ConfigError, match="aerodynamics.wake_precision"):
        load_case(path)
