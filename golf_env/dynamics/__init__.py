"""Flexible-club dynamics: Ritz basis, equations of motion, integrator (numpy/scipy/numba only)."""

from golf_env.dynamics.integrator import ClubStepper
from golf_env.dynamics.model import ClubModel, ModelOptions, drive_coefficients, skew

__all__ = ["ClubModel", "ModelOptions", "ClubStepper", "drive_coefficients", "skew"]
