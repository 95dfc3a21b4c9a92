"""``[aerodynamics] model = "navier_stokes"`` in case files (no JAX needed to read them)."""

from __future__ import annotations

from pathlib import Path

import pytest

from papilio.aero.ibm.config import NavierStokesConfig, parse_navier_stokes
from papilio.errors import ConfigError
from papilio.io.case import load_case

CASES = Path(__file__).resolve().parents[2] / "cases"


@pytest.mark.parametrize("name, mode", [("yokoyama2013_tethered_navier_stokes", "tethered"),
                                        ("yokoyama2013_free_flight_navier_stokes", "free_flight")])
def test_shipped_navier_stokes_case_reads(name, mode):
    case = load_case(str(CASES / f"{name}.toml"))
    ns = case.aerodynamics.navier_stokes
    assert case.aerodynamics.model == "navier_stokes" and case.mode == mode
    assert isinstance(ns, NavierStokesConfig)
    assert ns.box_chords == (12.0, 8.0, 8.0) and ns.cells_per_chord == 6.0


@pytest.mark.parametrize("table, word", [
    ({"box_chords": [1.0, 2.0]}, "box_chords"),
    ({"box_chords": [4.0, 2.0, 2.0], "box_upstream_chords": 5.0}, "box_upstream_chords"),
    ({"cells_per_chord": 1}, "cells_per_chord"),
    ({"cfl": 1.5}, "cfl"),
    ({"ns_dt_s": -1.0}, "ns_dt_s"),
    ({"mdf_iterations": 0}, "mdf_iterations"),
    ({"precision": "half"}, "precision"),
    ({"scheme": "euler"}, "scheme"),
    ({"x_filter": 1.0}, "x_filter"),
])
def test_bad_navier_stokes_keys_name_the_key(table, word):
    with pytest.raises(ConfigError, match=word):
        parse_navier_stokes(table)


def test_navier_stokes_keys_refused_with_another_model(tmp_path):
    text = (CASES / "yokoyama2013_tethered.toml").read_text().replace(
        'model = "vlm"', 'model = "vlm"\ncells_per_chord = 8')
    p = tmp_path / "c.toml"
    p.write_text(text)
    with pytest.raises(ConfigError, match="cells_per_chord"):
        load_case(p)
