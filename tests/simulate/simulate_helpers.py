"""Shared builders for the simulate tests: small loops on the Yokoyama et al. 2013 individual B.

A module of its own, not the conftest: test files import it by a name no other test folder
uses (``from conftest import ...`` picks whichever folder's conftest pytest loaded last).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from papilio.dynamics import ButterflyModel, LongitudinalModel, Partition
from papilio.io.case import case_from_mapping
from papilio.outputs import generalized
from papilio.simulate import (
    AeroCoupling,
    FullSystem,
    LongitudinalSystem,
    NullAerodynamics,
    PrescribedMotion,
    Simulation,
    StepLoop,
    ThoraxTrajectory,
)
from papilio.simulate.aero_setup import build_aerodynamics

#: The shipped free flight of individual B (Yokoyama et al. 2013 Sec. IV).
FREE_FLIGHT_CASE = Path(__file__).resolve().parents[2] / "cases" / "yokoyama2013_free_flight.toml"


def make_loop(butterfly, kinematics, *, free=(), aero="none", gravity=9.80665, steps=100,
              integrator="ab2", longitudinal=False, u0=1.6, pitch=0.35, panels=(2, 4),
              added_mass=None):
    """A step loop on butterfly B with the given free coordinates and aerodynamics."""
    model = ButterflyModel(butterfly.bodies, butterfly.joints, gravity=gravity)
    system = LongitudinalSystem(LongitudinalModel(model)) if longitudinal else FullSystem(model)
    if aero == "none":
        aero_model = NullAerodynamics(2)
    else:
        aero_model = build_aerodynamics(butterfly, aero, 1.184, np.array([u0, 0.0, 0.0]),
                                        n_chord=panels[0], n_span=panels[1], wake="rigid")
    if added_mass == "lattice":  # the stabilization the runs use with the vortex lattice
        from papilio.simulate.added_mass import LatticeAddedMass
        from papilio.simulate.coupling import WING_BODIES

        added_mass = LatticeAddedMass(system, aero_model, WING_BODIES)
    motion = PrescribedMotion(kinematics, ThoraxTrajectory.fixed(pitch, 1 / kinematics.period))
    loop = StepLoop(system, AeroCoupling(system, aero_model), motion,
                    Partition.from_free(system.n, free), kinematics.period / steps,
                    integrator=integrator, added_mass=added_mass)
    return loop


def first_free_flap(**overrides: object) -> dict[str, float]:
    """One free flap of the shipped case (2 prescribed lead-in flaps), with dotted-key
    overrides of the case file; the thorax pitch [rad] and height change [m] at T/2 and T."""
    data = tomllib.loads(FREE_FLIGHT_CASE.read_text())
    data["time"]["flaps"] = 1
    data["output"] = {"vtk_every_steps": 0, "checkpoint_every_flaps": 0}
    # it turns past 360 deg within the flap (docs/aerodynamics.md): lift the limit to see T
    data["free_flight"]["max_attitude_deg"] = 3600.0
    for key, value in overrides.items():
        *path, last = key.split(".")
        table = data
        for k in path:
            table = table.setdefault(k, {})
        table[last] = value
    case = case_from_mapping(data)
    result = Simulation(case).run()
    ds = result.dataset
    t, q = ds["time"].values, generalized(ds, "q").values
    i0 = int(np.argmin(np.abs(t)))
    onset = result.summary["trailing_edge_first_from_s"]
    out = {"theta_0": float(q[i0, 4]),
           "te_first_phase": math.inf if onset is None else onset / case.period}
    for name, frac in (("half", 0.5), ("end", 1.0)):
        i = int(np.argmin(np.abs(t - frac * case.period)))
        out[f"theta_{name}"] = float(q[i, 4])
        out[f"dy_{name}"] = float(q[i, 1] - q[i0, 1])
    return out


#: The resolution on which the first free flap (normal leading edge) meets issue 13's
#: convergence target: 12 x 24 panels per wing, 200 steps per flap (docs/aerodynamics.md, "The
#: first free flap: convergence and causes"; the case's 6 x 12 at 100 steps is 0.4 rad away).
#: Measured (main at 494aa50): 4.796 rad, -27.50 mm; 18 x 36 panels 4.808 rad, -26.88 mm; 400
#: steps per flap 4.793 rad, -26.36 mm.
CONVERGED_FREE_FLIGHT = {"aerodynamics.n_chord": 12, "aerodynamics.n_span": 24,
                         "time.steps_per_flap": 200}


def assert_converged_free_flight(finer: dict[str, object]) -> None:
    """Issue 13 item 5 on :data:`CONVERGED_FREE_FLIGHT`: theta_t(T) within 0.05 rad and
    y_t(T) within 2 mm of the flight refined by the dotted keys ``finer``."""
    base = first_free_flap(**CONVERGED_FREE_FLIGHT)
    refined = first_free_flap(**{**CONVERGED_FREE_FLIGHT, **finer})
    assert refined["theta_end"] == pytest.approx(base["theta_end"], abs=0.05)
    assert refined["dy_end"] == pytest.approx(base["dy_end"], abs=2e-3)
