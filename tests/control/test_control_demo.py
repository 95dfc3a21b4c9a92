"""``papilio demo``: the controlled free-wake flight of individual B and the open loop beside it.

Two flaps instead of the demo's ten (a free-wake flap of the 4 x 8 lattice costs about 1-3 s):
the demo starts from the shipped orbit perturbed by ``theta_t + 0.05 rad``, the summary's
deviations are measured against the orbit's pitch at each sampling phase (the shipped
controller samples at the period start and at mid-period), and the figure of Senda et al. 2012
Fig. 13 is written.
"""

from __future__ import annotations

import json
from argparse import Namespace
from pathlib import Path

import numpy as np
import pytest

from papilio.commands import demo
from papilio.control.lqr import LqrGains
from papilio.io.case import load_case


@pytest.mark.slow
def test_controlled_demo_flies_the_free_wake_orbit_with_and_without_control(tmp_path: Path,
                                                                             capsys) -> None:
    path = demo.controlled_case_path()
    assert path.is_file(), f"{path} is missing"
    case = load_case(path)
    assert case.aerodynamics.model == "vlm" and case.aerodynamics.wake == "free"
    gains = LqrGains.load(case.control.gains)
    out = tmp_path / "demo"
    rc = demo.main(Namespace(out=str(out), flaps=2, json=True, quiet=True, overwrite=False))
    assert rc == 0
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["wake"] == "free" and summary["control_law"] == "lqr"
    phases = gains.samples_per_period
    dev = np.array(summary["control_theta_t_deviation_rad"])
    assert dev.size == 2 * phases + 1
    assert dev[0] == pytest.approx(0.05, abs=1e-12)  # the demo's start perturbation
    # the open loop starts where the closed loop does, judged against the same references
    dev_open = np.array(summary["open_loop_theta_t_deviation_rad"])
    assert dev_open[0] == pytest.approx(dev[0], abs=1e-12)
    # with two samples per period the mid-period sample is compared with the mid-period
    # reference, which is 0.38 rad above the period start's: against the wrong one the open
    # loop's first mid-period deviation would read 0.41 rad (measured), against the right one
    # 0.03 rad
    refs = [gains.reference(j)[1][gains.state_names.index("theta_t")] for j in range(phases)]
    assert phases == 1 or abs(refs[1] - refs[0]) > 0.2
    assert np.all(np.abs(dev_open[: 2 * phases]) < 0.2)
    for name in ("with_without_control.png", "open_loop/results.nc", "flap.mp4",
                 "flow_plane.vti"):
        assert (out / name).is_file(), name
