"""Unsteady vortex-lattice (vortex-ring panel) aerodynamics with a free, rigid or no wake."""

from papilio.aero.vlm.lattice import (
    LiftingSurface,
    Planform,
    mesh_planform,
    mirror_nodes,
    rectangular_planform,
)

__all__ = [
    "LiftingSurface",
    "Planform",
    "mesh_planform",
    "mirror_nodes",
    "rectangular_planform",
]

from papilio.aero.vlm.solver import (  # noqa: E402
    AddedMassOperator,
    VortexLatticeModel,
    VortexLatticeState,
)

__all__ += ["AddedMassOperator", "VortexLatticeModel", "VortexLatticeState"]
