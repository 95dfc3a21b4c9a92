"""papilio.simulate: run modes on one step loop coupling the multibody model and aerodynamics.

- :mod:`~papilio.simulate.coupling`: wing kinematics to the aerodynamics, loads back as
  generalized forces.
- :mod:`~papilio.simulate.motion`: prescribed thorax trajectories and joint angles.
- :mod:`~papilio.simulate.loop`: the fixed-step loop (partition, AB2, explicit coupling, hooks).
- :mod:`~papilio.simulate.results`: the results dataset (``results.nc``).
- :mod:`~papilio.simulate.runs`: tethered / prescribed / free-flight / attitude-prescribed runs.
- :mod:`~papilio.simulate.null`: the aerodynamics-off model.
- :mod:`~papilio.simulate.checkpoint`: saved states (checkpoints, resume, perturbed restarts).
"""

from papilio.outputs import open_results
from papilio.simulate.checkpoint import SimulationState
from papilio.simulate.coupling import WING_BODIES, AeroCoupling, CoupledLoads
from papilio.simulate.loop import DivergenceLimits, StepLoop, StepRecord
from papilio.simulate.motion import (
    PrescribedMotion,
    ThoraxTrajectory,
    yokoyama2013_default_trajectory,
)
from papilio.simulate.null import NullAerodynamics
from papilio.simulate.results import build_dataset, write_dataset
from papilio.simulate.runs import (
    FREE_COORDINATES,
    RunResult,
    Simulation,
    run_case,
    summarize,
)
from papilio.simulate.system import FullSystem, LongitudinalSystem

__all__ = [
    "FREE_COORDINATES",
    "WING_BODIES",
    "AeroCoupling",
    "CoupledLoads",
    "DivergenceLimits",
    "FullSystem",
    "LongitudinalSystem",
    "NullAerodynamics",
    "PrescribedMotion",
    "RunResult",
    "Simulation",
    "SimulationState",
    "StepLoop",
    "StepRecord",
    "ThoraxTrajectory",
    "build_dataset",
    "open_results",
    "run_case",
    "yokoyama2013_default_trajectory",
    "summarize",
    "write_dataset",
]
