"""Swing robots as a lab runs them: profiles (``robot_profiles/*.yaml``), calibration of a profile for a
club on the flexible club model, and jittered repeats. The robot's kinematics (rig, drive laws) are in
``golf_env.motion.robot``."""

from __future__ import annotations

from pathlib import Path

from golf_env.errors import ConfigError
from golf_env.motion import BUILTIN_MOTIONS
from golf_env.motion import get_motion as get_builtin_motion
from golf_env.robots.calibration import Calibration, calibrate
from golf_env.robots.profile import RobotProfile, list_profiles, load_profile, profiles_dir


def get_motion(name_or_path, club=None):
    """A motion by built-in name, robot profile (name or YAML path, calibrated for ``club``) or grip CSV."""
    key = str(name_or_path)
    if key in BUILTIN_MOTIONS:
        return get_builtin_motion(key, club)
    if key in list_profiles() or Path(key).suffix.lower() in (".yaml", ".yml"):
        return load_profile(key).motion(club)
    if Path(key).suffix.lower() == ".csv" or Path(key).exists():
        return get_builtin_motion(key, club)
    raise ConfigError(f"unknown motion '{key}': not a built-in ({', '.join(BUILTIN_MOTIONS)}), not a robot "
                      f"profile ({', '.join(list_profiles())}) and not a CSV file", "motion")


__all__ = ["RobotProfile", "Calibration", "calibrate", "list_profiles", "load_profile", "profiles_dir", "get_motion"]
