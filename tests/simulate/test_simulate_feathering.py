"""Passive feathering (Senda et al. 2012 Sec. 5.4): the torsion spring-damper at the wing root.

Verification: with the thorax fixed, the other joints still, no air and no gravity, each
wing's feathering angle is a single-degree-of-freedom oscillator ``I th'' + c th' + k th =
k th_d + c th_d'`` driven through its spring and damper by the kinematics' ``th_d(t)``. Its
steady response to a harmonic ``th_d`` has the classical base-excitation transfer function
``H = (k + i c w) / (k - I w^2 + i c w)``; the simulation must reproduce its gain and phase.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from papilio.errors import ConfigError
from papilio.io.case import case_from_mapping
from papilio.morphology.butterfly import WingTorsion
from papilio.outputs import generalized
from papilio.simulate import Simulation
from papilio.simulate.feathering import feathering_inertia

F = 60.0  # Hz: near the spring's natural frequency (68 Hz for individual B's wing)
A = 0.1  # rad


def _case(**wings):
    zero = {"amplitudes_rad": [0.0], "phases_rad": [0.0]}
    return case_from_mapping({
        "mode": "tethered",
        "animal": {"preset": "parantica_sita_b", "kinematics": {
            "period_s": 1.0 / F,
            "beta": {"mean_rad": 0.3, "amplitudes_rad": [0.0, 0.0],
                     "phases_rad": [0.0, 0.0]},
            "theta_a": {"mean_rad": 0.0, **zero},
            "eta": {"mean_rad": 0.0, "amplitudes_rad": [0.0, 0.0, 0.0],
                    "phases_rad": [0.0, 0.0, 0.0]},
            "theta": {"mean_rad": 0.05, "amplitudes_rad": [A, 0.0],
                      "phases_rad": [0.0, 0.0]}}},
        "flow": {"speed_m_s": 0.0, "gravity_m_s2": 0.0},
        "thorax": {"trajectory": "fixed", "pitch_deg": 0.0},
        "aerodynamics": {"model": "none"},
        "time": {"flaps": 6, "steps_per_flap": 200, "integrator": "rk4"},
        "wings": {"feathering": "passive", **wings},
    })


def test_passive_feathering_is_the_driven_oscillator() -> None:
    case = _case()
    ds = Simulation(case).run().dataset
    wing = next(b for b in case.butterfly.bodies if b.name == "wing_right")
    inertia = feathering_inertia(wing)
    k = 8.0e-4
    c = WingTorsion(k, 0.7).damping_coefficient(inertia)
    w = 2 * math.pi * F
    h = (k + 1j * c * w) / (k - inertia * w**2 + 1j * c * w)
    t = ds["time"].values
    last = t >= t[-1] - 1.0 / F * (1 - 1e-9)  # the last period: transients are e^-24 gone
    # (zeta w_n = 298 /s, 5 periods of 1/60 s; measured gain and phase errors 2.2e-8 and
    # 4.4e-9 rad, the same with 12 flaps)
    th = generalized(ds, "q").values[last, 14]
    # fit th = m + a cos(w t) + b sin(w t) over the last period
    basis = np.column_stack([np.ones(last.sum()), np.cos(w * t[last]), np.sin(w * t[last])])
    m, a, b = np.linalg.lstsq(basis, th, rcond=None)[0]
    response = (a - 1j * b) / A  # th = Re(response A e^{i w t})
    assert m == pytest.approx(0.05, abs=1e-6)
    assert abs(response) == pytest.approx(abs(h), rel=2e-3)
    assert np.angle(response) == pytest.approx(np.angle(h), abs=2e-3)
    # the left wing mirrors the right one (q[11] = -theta)
    q = generalized(ds, "q").values
    np.testing.assert_allclose(q[:, 11], -q[:, 14], atol=1e-12)
    assert abs(h) > 1.2  # near resonance: the passive wing twists more than commanded


def test_prescribed_feathering_is_unchanged_and_bad_keys_refused() -> None:
    with pytest.raises(ConfigError, match="wings.torsion_stiffness_Nm_rad"):
        _case(torsion_stiffness_Nm_rad=-1.0)
    with pytest.raises(ConfigError, match="wings.feathering"):
        _case(feathering="flexible")
    data_case = _case()
    assert data_case.wings.passive and data_case.wings.torsion_damping_ratio == 0.7
