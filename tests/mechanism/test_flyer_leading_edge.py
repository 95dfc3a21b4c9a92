"""Li et al. 2025's flyer on the panel method with each leading-edge model (issue: flight-worthy
loads, the flyer item): every model runs, and the chosen default's mean lift and thrust stand
against the paper's as docs/aerodynamics.md ("Li et al. 2025's flyer") reports.

Reference: Li et al. 2025 Sec. 4.4: mean lift 0.294 N and thrust 0.189 N from their XFlow CFD
(0.288 / 0.204 N from their quasi-steady model) at 0.5 m/s. On the case's mesh (20 x 4 panels
per wing, 120 steps per cycle, 3 cycles) papilio's `attached` model gives 0.082 / 0.143 N:
0.28 and 0.76 of the CFD numbers; every other model gives a mean *downforce* and at most 0.36
of the thrust (table in the docs). The gap in lift is not the leading-edge model's: papilio's
quasi-steady model on the same kinematics gives 0.069 N, and the paper's own reading of its
quasi-steady model (CL normal to the wing, one element per wing) 0.086 N.

This test runs a coarser lattice (12 x 3 panels, 60 steps, 2 cycles: 4-6 s per model on a
loaded 2-core machine), on which `attached` gives 0.071 / 0.146 N (0.24 / 0.77 of the CFD
numbers); on the case mesh the loads alternate from period 4 on (lift 0.080 / 0.100 / 0.081 /
0.099 N in periods 4-7, mean 0.090 / thrust 0.134 N: 0.31 / 0.71; docs/aerodynamics.md).
The bands hold all three with the spread between them again on each side: lift 0.15-0.45
and thrust 0.55-1.0 of the CFD numbers. They fail if the default's lift changes
sign or reaches the paper's, or its thrust leaves the paper's order.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from papilio.aero.vlm.leading_edge import FORCE_MODELS
from papilio.errors import ConfigError
from papilio.mechanism.flyer import (
    FLYER_LEADING_EDGE,
    FlyerConfig,
    config_from_dict,
    load_config,
    simulate_flyer,
)

CASE = Path(__file__).resolve().parents[2] / "cases" / "flyer_li2025.toml"
#: Li et al. 2025 Sec. 4.4, XFlow CFD: mean lift and thrust [N].
CFD_LIFT_N, CFD_THRUST_N = 0.294, 0.189


def _coarse(model: str) -> FlyerConfig:
    cfg = load_config(CASE)
    return replace(cfg, wing=replace(cfg.wing, n_span=12, n_chord=3),
                   aero=replace(cfg.aero, model="vlm", leading_edge=model),
                   run=replace(cfg.run, steps_per_cycle=60, cycles=2)).validate()


def test_the_flyer_case_keys_of_the_leading_edge() -> None:
    """aero.leading_edge is a flyer case key (default FLYER_LEADING_EDGE, which the shipped case
    states); a bad name is refused naming the key, and a changed one with the quasi-steady
    model (which has no such option) too."""
    assert FlyerConfig().aero.leading_edge == FLYER_LEADING_EDGE == "attached"
    assert load_config(CASE).aero.leading_edge == FLYER_LEADING_EDGE
    cfg = config_from_dict({"aero": {"model": "vlm", "leading_edge": "lesp",
                                     "lesp_critical": 0.3}})
    assert (cfg.aero.leading_edge, cfg.aero.lesp_critical) == ("lesp", 0.3)
    with pytest.raises(ConfigError, match="aero.leading_edge"):
        config_from_dict({"aero": {"model": "vlm", "leading_edge": "suction"}})
    with pytest.raises(ConfigError, match="aero.leading_edge = 'normal'.*quasi_steady"):
        config_from_dict({"aero": {"leading_edge": "normal"}})


def test_the_flyer_wake_age_reaches_the_panel_method() -> None:
    """aero.max_wake_age_periods (panel method) becomes the lattice's wake age in seconds,
    periods of the crank (1 / crank_hz); none by default; refused when not positive or with
    the quasi-steady model."""
    from papilio.mechanism.flyer import flyer_aero_model

    assert flyer_aero_model(config_from_dict({"aero": {"model": "vlm"}})).max_wake_age is None
    cfg = config_from_dict({"aero": {"model": "vlm", "max_wake_age_periods": 2.5},
                            "mechanism": {"crank_hz": 5.0}})
    assert flyer_aero_model(cfg).max_wake_age == pytest.approx(2.5 / 5.0, rel=1e-15)
    with pytest.raises(ConfigError, match="aero.max_wake_age_periods"):
        config_from_dict({"aero": {"model": "vlm", "max_wake_age_periods": 0.0}})
    with pytest.raises(ConfigError, match="aero.max_wake_age_periods = 2.0.*quasi_steady"):
        config_from_dict({"aero": {"max_wake_age_periods": 2.0}})


def test_the_flyer_averages_its_last_periods() -> None:
    """run.averaged_cycles: the means are over the last N periods (the samples kept start N
    periods before the end, endpoint excluded); more than run.cycles is refused naming both."""
    cfg = config_from_dict({"run": {"cycles": 3, "averaged_cycles": 2, "steps_per_cycle": 40}})
    res = simulate_flyer(cfg)
    period = 1.0 / cfg.mechanism.crank_hz
    assert len(res.time) == 80
    assert res.time[0] == pytest.approx(period, rel=1e-12)
    assert res.mean_lift == pytest.approx(float(res.lift.mean()), rel=1e-12)
    with pytest.raises(ConfigError, match=r"run.averaged_cycles = 4: at most run.cycles \(3\)"):
        config_from_dict({"run": {"cycles": 3, "averaged_cycles": 4}})


@pytest.mark.slow
def test_each_leading_edge_model_runs_and_the_default_stands_against_li2025() -> None:
    """Every leading-edge model runs the flyer (finite means, the run records its model);
    `lesp`, which keeps part of the suction, lies between `normal` (none) and `attached` (all)
    in mean lift and thrust; the default's lift and thrust are within the bands of the module
    docstring of Li et al. 2025's CFD numbers."""
    res = {m: simulate_flyer(_coarse(m)) for m in FORCE_MODELS}
    for m, r in res.items():
        assert math.isfinite(r.mean_lift) and math.isfinite(r.mean_thrust), m
        assert r.summary()["leading_edge"] == m
    for attr in ("mean_lift", "mean_thrust"):
        lo, hi = sorted((getattr(res["normal"], attr), getattr(res["attached"], attr)))
        assert lo <= getattr(res["lesp"], attr) <= hi, attr
    d = res[FLYER_LEADING_EDGE]
    assert 0.15 <= d.mean_lift / CFD_LIFT_N <= 0.45
    assert 0.55 <= d.mean_thrust / CFD_THRUST_N <= 1.0
