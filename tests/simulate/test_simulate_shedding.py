"""A butterfly run with ``leading_edge = "shedding"``: its sheet cores and its checkpoints."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from papilio.aero.vlm.leading_edge_shedding import SHEET_CORE_CHORDS
from papilio.io.case import case_from_mapping
from papilio.simulate import Simulation
from papilio.simulate.checkpoint import SimulationState


def _case():
    return case_from_mapping({
        "mode": "free_flight", "animal": {"preset": "parantica_sita_b"},
        "flow": {"speed_m_s": 1.6}, "thorax": {"trajectory": "yokoyama2013_default"},
        "aerodynamics": {"model": "vlm", "n_span": 3, "n_chord": 2, "wake": "free",
                         "leading_edge": "shedding"},
        "time": {"flaps": 1, "steps_per_flap": 12},
        "free_flight": {"prescribed_flaps": 1, "max_attitude_deg": 3600.0},
    })


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::papilio.simulate.validity.TrailingEdgeFirstWarning")
def test_shedding_free_flight_checkpoint_continues_exactly(tmp_path: Path) -> None:
    case = _case()
    sim = Simulation(case)
    b = case.butterfly
    assert sim.aero.leading_edge_core_radius == pytest.approx(  # type: ignore[attr-defined]
        SHEET_CORE_CHORDS * b.wing_area / b.wing_tip_length)
    box: list[SimulationState] = []
    sim.run(on_flap=lambda s: box.append(s.state()) if not box else None)
    sheets = box[0].aero.leading_edge_wakes
    assert sheets is not None and any(np.any(w.strengths) for w in sheets)  # shed by then
    loaded = SimulationState.load(box[0].save(tmp_path / "s.npz"))
    a = sim.result().dataset
    c = Simulation.from_state(case, loaded).run().dataset
    for name in ("lift", "drag", "pitching_moment", "q_rotation"):
        np.testing.assert_array_equal(a[name].values, c[name].values)
