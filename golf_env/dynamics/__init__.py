"""Flexible-club dynamics (numpy/scipy/numba only): the club frame's kinematics and drive
coefficients, the Ritz model, the RK4 kernels with the streaming impact detector, head and shaft
outputs, and ``ClubPhysics`` (a stateful batch of clubs for step-wise control)."""

from golf_env.dynamics.drive import FrameKinematics, drive_coefficients, n_steps, pack_frames, stage_times
from golf_env.dynamics.model import ClubModel, ModelOptions, PointMap
from golf_env.dynamics.physics import DEFAULT_DT, DIVERGED, RUNNING, STOPPED, ClubPhysics

__all__ = ["ClubModel", "ModelOptions", "PointMap", "ClubPhysics", "FrameKinematics", "drive_coefficients",
           "pack_frames", "n_steps", "stage_times", "DEFAULT_DT", "RUNNING", "DIVERGED", "STOPPED"]
