"""Grip motion sources (kinematics only): the ``GripMotion`` and ``BatchMotion`` interfaces, sampled CSV
motion, the default swing, swing-robot rigs and drive laws. Nothing here runs the club model."""

from __future__ import annotations

from pathlib import Path

from golf_env.errors import ConfigError
from golf_env.motion.base import (BatchMember, BatchMotion, FrameKinematics, GripMotion, HeldGripMotion, MotionBatch,
                                  MotionList, TranslatedGripMotion)
from golf_env.motion.default_swing import DefaultSwing
from golf_env.motion.sampled import SampledGripMotion, write_grip_csv

BUILTIN_MOTIONS = {
    "default": "analytic downswing from the top, ~47 m/s, 0.27 s (DefaultSwing)",
    "default-full": "address, backswing and the default downswing (DefaultSwing(full_swing=True))",
}


def get_motion(name_or_path, club=None) -> GripMotion:
    """A built-in motion by name (``BUILTIN_MOTIONS``) or a grip CSV by path; robot profiles, which are
    calibrated on the club model, are resolved by ``golf_env.robots.get_motion``."""
    key = str(name_or_path)
    if key == "default":
        return DefaultSwing(club)
    if key == "default-full":
        return DefaultSwing(club, full_swing=True)
    p = Path(key)
    if p.suffix.lower() == ".csv" or p.exists():
        return SampledGripMotion.from_csv(p)
    raise ConfigError(f"unknown motion '{key}': not a built-in ({', '.join(BUILTIN_MOTIONS)}) and not a CSV file "
                      "(robot profiles: golf_env.robots.get_motion)", "motion")


__all__ = ["FrameKinematics", "GripMotion", "BatchMotion", "BatchMember", "HeldGripMotion", "MotionBatch", "MotionList",
           "TranslatedGripMotion", "DefaultSwing", "SampledGripMotion", "write_grip_csv", "get_motion",
           "BUILTIN_MOTIONS"]
