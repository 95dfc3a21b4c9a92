"""``papilio control``: the LQR of an orbit folder, its gains file and controlled case."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from case_texts import QUASI_STEADY_FREE_FLIGHT
from papilio.analysis.orbit import PeriodicOrbit
from papilio.analysis.trim import find_periodic_orbit
from papilio.cli import main
from papilio.control.lqr import LqrGains
from papilio.io.case import load_case
from papilio.simulate import Simulation


@pytest.fixture(scope="module")
def orbit_dir(tmp_path_factory) -> Path:
    # one trim iteration: not periodic, but an orbit folder with a start state and a map
    d = tmp_path_factory.mktemp("control")
    src = d / "qs_free.toml"
    src.write_text(QUASI_STEADY_FREE_FLIGHT)
    res = find_periodic_orbit(load_case(src), ("beta.C0", "theta_a.C0"), max_iterations=1)
    PeriodicOrbit.from_trim(res).save(d / "orbit", source=src)
    return d / "orbit"


def test_control_cli_designs_and_writes_a_runnable_controlled_case(orbit_dir: Path,
                                                                   tmp_path: Path,
                                                                   capsys) -> None:
    out = tmp_path / "ctl"
    assert main(["control", str(orbit_dir), "--out", str(out), "--inputs", "abdomen",
                 "--workers", "1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data)[:3] == ["gain", "closed_loop_multipliers", "max_abs"]
    g = LqrGains.load(out / "controlled_gains.json")
    assert g.input_names == ("theta_a.C0", "theta_a.C1")
    assert g.state_names == ("y_t", "theta_t", "xdot_t", "ydot_t", "thetadot_t")
    np.testing.assert_allclose(np.array(data["gain"]), g.gain, rtol=0, atol=0)
    lam = np.linalg.eigvals(g.a - g.b @ g.gain)
    assert data["max_abs"] == pytest.approx(np.max(np.abs(lam)), rel=1e-12)
    assert data["max_abs"] < 1.0 < data["open_loop_max_abs"]
    # the orbit's own map: B's column of theta_a.C0 from two independent flights
    pmap = PeriodicOrbit.load(orbit_dir).period_map(parameters=["theta_a.C0", "theta_a.C1"])
    h = 2e-3
    up = pmap(pmap.x0, pmap.p0 + [h, 0.0])
    down = pmap(pmap.x0, pmap.p0 - [h, 0.0])
    np.testing.assert_allclose(g.b[:, 0], (up - down) / (2 * h), rtol=1e-10, atol=1e-12)
    # the controlled case flies from the orbit's start with the controller sampling
    case = load_case(out / "controlled.toml")
    assert case.control.law == "lqr" and case.control.inputs == "abdomen"
    sim = Simulation(case.with_flaps(2))
    sim.run()
    s = sim.controller.summary()
    assert s["samples"] == 3
    assert s["max_abs_delta_u_rad"] > 0.0


def test_control_cli_bad_input(orbit_dir: Path, tmp_path: Path, capsys) -> None:
    assert main(["control", str(tmp_path / "nothing"), "--out", str(tmp_path / "o")]) == 2
    assert "not a periodic orbit" in capsys.readouterr().err
    assert main(["control", str(orbit_dir), "--out", str(tmp_path / "o"),
                 "--stability", str(tmp_path)]) == 2
    assert "stability.json" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
