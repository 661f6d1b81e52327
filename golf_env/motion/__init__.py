"""Grip motion sources: the ``GripMotion`` interface, sampled CSV motion and the default swing."""

from __future__ import annotations

from pathlib import Path

from golf_env.errors import ConfigError
from golf_env.motion.base import FrameKinematics, GripMotion, HeldGripMotion, MotionBatch, TranslatedGripMotion
from golf_env.motion.default_swing import DefaultSwing
from golf_env.motion.sampled import SampledGripMotion, write_grip_csv

BUILTIN_MOTIONS = {
    "default": "analytic downswing from the top, ~47 m/s, 0.27 s (DefaultSwing)",
    "default-full": "address, backswing and the default downswing (DefaultSwing(full_swing=True))",
}


def get_motion(name_or_path, club=None) -> GripMotion:
    """A motion by built-in name, robot profile (name or YAML path, calibrated for ``club``) or grip CSV."""
    from golf_env.motion.profile import list_profiles, load_profile

    key = str(name_or_path)
    if key == "default":
        return DefaultSwing(club)
    if key == "default-full":
        return DefaultSwing(club, full_swing=True)
    p = Path(key)
    if key in list_profiles() or p.suffix.lower() in (".yaml", ".yml"):
        return load_profile(key).motion(club)
    if p.suffix.lower() == ".csv" or p.exists():
        return SampledGripMotion.from_csv(p)
    raise ConfigError(f"unknown motion '{key}': not a built-in ({', '.join(BUILTIN_MOTIONS)}), not a robot profile "
                      f"({', '.join(list_profiles())}) and not a CSV file", "motion")


__all__ = ["FrameKinematics", "GripMotion", "HeldGripMotion", "MotionBatch", "TranslatedGripMotion", "DefaultSwing", "SampledGripMotion", "write_grip_csv", "get_motion",
           "BUILTIN_MOTIONS"]
