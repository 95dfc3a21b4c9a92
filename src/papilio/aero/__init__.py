"""Aerodynamics models behind one interface (:class:`AerodynamicModel`)."""

from papilio.aero.interface import AerodynamicModel, SurfaceKinematics, SurfaceLoads

__all__ = ["AerodynamicModel", "SurfaceKinematics", "SurfaceLoads"]
