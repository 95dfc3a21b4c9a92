"""``papilio run`` with ``model = "navier_stokes"``: results, checkpoint with the flow field,
.vti frames, and a restored simulation that holds the saved flow field (tiny grid; the
model-level continuation is checked in test_aero_ibm.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("jax")

from papilio.cli import main  # noqa: E402
from papilio.io.case import load_case  # noqa: E402
from papilio.simulate.checkpoint import SimulationState  # noqa: E402
from papilio.simulate.runs import Simulation  # noqa: E402

CASES = Path(__file__).resolve().parents[2] / "cases"


def _tiny_case(tmp_path: Path) -> Path:
    text = (CASES / "yokoyama2013_tethered_navier_stokes.toml").read_text()
    text = (text.replace("cells_per_chord = 6 ", "cells_per_chord = 4 ")
            .replace("box_chords = [12.0, 8.0, 8.0]", "box_chords = [8.0, 6.0, 6.0]")
            .replace("box_upstream_chords = 4.0", "box_upstream_chords = 3.0")
            .replace("flaps = 2 ", "flaps = 1 ")
            .replace("steps_per_flap = 100", "steps_per_flap = 10")
            .replace("vtk_every_steps = 25", "vtk_every_steps = 5"))
    p = tmp_path / "ns.toml"
    p.write_text(text)
    return p


def test_papilio_run_navier_stokes_writes_results_checkpoint_and_vti(tmp_path):
    case_path = _tiny_case(tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(case_path), "--out", str(out), "--quiet"]) == 0
    assert (out / "results.nc").exists()
    assert len(list((out / "vtk").glob("flow_*.vti"))) == 3  # t = 0, T/2, T
    st = SimulationState.load(out / "checkpoint.npz")
    case = load_case(case_path)
    flow = st.aero["flow"]
    assert flow["velocity"].shape[0] == 3 and np.all(np.isfinite(flow["velocity"]))
    # a resumed simulation starts from the saved flow field
    sim = Simulation.from_state(case, st)
    assert np.array_equal(np.asarray(sim.aero.solver.velocity), flow["velocity"])


def test_navier_stokes_free_flight_obeys_newton_after_the_release(tmp_path):
    """cases/yokoyama2013_free_flight_navier_stokes.toml on a tiny grid: after the release the
    thorax is free (tau_cont1 = 0) and the whole animal obeys Newton with the flow's loads,
    m dv_com = (F_air - m g e_y) dt over the free flap (as the panel method's free flight in
    tests/simulate/test_simulate_modes.py; the explicit loads' O(dt) lag is the tolerance: at
    40 steps per flap this grid's rough loads miss it by 12 % in x, at the case's 100 steps
    the balance holds to 2e-3)."""
    from flight_checks import assert_com_obeys_newton
    from papilio.outputs import generalized

    text = (CASES / "yokoyama2013_free_flight_navier_stokes.toml").read_text()
    for old, new in (("cells_per_chord = 6 ", "cells_per_chord = 4 "),
                     ("box_chords = [12.0, 8.0, 8.0]", "box_chords = [8.0, 6.0, 6.0]"),
                     ("box_upstream_chords = 4.0", "box_upstream_chords = 3.0"),
                     ("prescribed_flaps = 2", "prescribed_flaps = 1")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "ns_free.toml"
    path.write_text(text)
    case = load_case(path)
    ds = Simulation(case).run().dataset
    t = ds["time"].values
    free = t > -1e-12
    tau = generalized(ds, "tau_cont").values
    # longitudinal: x_t, y_t and the pitch are free (the rest held on zero by round-off forces)
    np.testing.assert_allclose(tau[t > 1e-12][:, [0, 1, 4]], 0.0, atol=0.0)
    q = generalized(ds, "q").values
    assert abs(q[-1, 4] - q[free][0, 4]) > 0.05  # the pitch is free and moves
    dv = assert_com_obeys_newton(ds, case, 2e-3)
    assert abs(dv[1]) > 0.1  # not 0 = 0
