"""papilio.analysis: flow fields (velocity grids, Q-criterion, tracers)."""

from papilio.analysis.flowfield import (
    FlowField,
    TracerLine,
    UniformGrid,
    compute_flow_field,
    q_criterion,
    sample_velocity,
    velocity_gradient,
    vorticity,
)

__all__ = [
    "FlowField",
    "TracerLine",
    "UniformGrid",
    "compute_flow_field",
    "q_criterion",
    "sample_velocity",
    "velocity_gradient",
    "vorticity",
]
