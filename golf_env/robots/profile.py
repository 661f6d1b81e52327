"""Robot profiles: YAML files describing a swing robot, its set-up, target speed and repeatability.

Schema (documented with examples in ``robot_profiles/README.md``)::

    name: iron-byron
    description: ...
    robot:
      style: passive-wrist            # or: programmed
      arm_length_m: 0.62
      passive_wrist: {hub_torque_Nm: 204.3, ...}   # optional overrides of PendulumDrive
      programmed: {t_s: [...], arm_deg: [...], club_deg: [...], roll_deg: [...]}  # style programmed
    setup: {handedness: right, path_deg: 0.0, attack_deg: -1.0, face_roll_deg: 0.0}
    target: {club_speed_mph: 109.0, strike_tolerance_m: 0.010}
    repeatability: {speed_sd_pct: 0.5, timing_sd_ms: 1.0, setup_sd_mm: [1.0, 1.0, 1.0], aim_sd_deg: 0.1}

Files are read with ``golf_env.files.read_yaml`` (no aliases, bounded) and validated: errors name the file and the field.

Calibration (``golf_env.robots.calibration``) sets the drive for a club so the *flexible* club's
face-centre speed at impact equals the target, struck on the face centre at the profile's attack
angle; ``sample`` gives the robot's jittered repeats as one batch motion.
"""

from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
from golf_env.club.catalog import get_club
from golf_env.club.properties import check_mapping, number_field, text_field
from golf_env.constants import MPH
from golf_env.dynamics.model import ModelOptions
from golf_env.dynamics.physics import DEFAULT_DT, DEFAULT_INTEGRATOR
from golf_env.errors import ConfigError, brief
from golf_env.files import read_yaml
from golf_env.motion.robot import TIMING_STEP, PendulumDrive, ProgrammedDrive, RobotBatch, SwingRobot
from golf_env.robots.calibration import BoundedCache, Calibration, calibrate, club_key, speed_sensitivities
STYLES = ("passive-wrist", "programmed")
_PASSIVE_FIELDS = {  # YAML name -> (PendulumDrive field, factor to SI)
    "hub_torque_Nm": ("hub_torque", 1.0), "arm_mass_kg": ("arm_mass", 1.0),
    "arm_inertia_kgm2": ("arm_inertia", 1.0), "arm_top_deg": ("arm_top", np.pi / 180),
    "wrist_cock_deg": ("beta0", np.pi / 180), "release_time_s": ("release_time", 1.0),
    "wrist_torque_max_Nm": ("wrist_torque_max", 1.0), "brake_time_s": ("brake_time", 1.0),
    "brake_ratio": ("brake_ratio", 1.0), "release_torque_Nm": ("release_torque", 1.0),
    "roll_rate_ratio": ("roll_rate_ratio", 1.0), "roll_open_deg": ("roll_open", np.pi / 180),
}
#: physical ranges of the profile fields (inclusive), checked on every profile file
RANGES = {"robot.passive_wrist.arm_top_deg": (-270.0, -20.0), "robot.passive_wrist.wrist_cock_deg": (-180.0, 0.0),
          "robot.passive_wrist.brake_ratio": (0.0, 1.5), "robot.passive_wrist.release_torque_Nm": (0.0, 1000.0),
          "robot.passive_wrist.hub_torque_Nm": (0.0, 5000.0), "robot.passive_wrist.arm_mass_kg": (0.0, 100.0),
          "robot.passive_wrist.arm_inertia_kgm2": (0.0, 50.0), "robot.passive_wrist.release_time_s": (0.0, 1.0),
          "robot.passive_wrist.brake_time_s": (0.0, 1.0), "robot.passive_wrist.wrist_torque_max_Nm": (0.0, 1000.0),
          "robot.passive_wrist.roll_rate_ratio": (0.0, 1.5), "robot.passive_wrist.roll_open_deg": (1.0, 150.0),
          "setup.path_deg": (-20.0, 20.0), "setup.attack_deg": (-15.0, 15.0), "setup.face_roll_deg": (-30.0, 30.0),
          "target.strike_tolerance_m": (1e-4, 0.02)}


def _ranged(d: dict, name: str, source: str, prefix: str, default=None) -> float:
    """number_field, then inside RANGES[prefix.name] (a ConfigError naming the field and the range)."""
    v = number_field(d, name, source, prefix, default)
    lo, hi = RANGES[f"{prefix}.{name}"]
    if not lo <= v <= hi:
        raise ConfigError(f"must be between {lo:g} and {hi:g}, got {v:g}", source, f"{prefix}.{name}")
    return v


_POSITIVE = {"hub_torque_Nm", "arm_mass_kg", "arm_inertia_kgm2", "release_time_s", "wrist_torque_max_Nm",
             "brake_time_s"}


def profiles_dir() -> Path:
    """Folder of the shipped profiles (inside the installed package, or the source tree)."""
    try:
        from importlib.resources import files

        p = Path(str(files("golf_env.robot_profiles")))
        if p.is_dir():
            return p
    except (ModuleNotFoundError, TypeError):
        pass
    return Path(__file__).resolve().parents[2] / "robot_profiles"


def list_profiles() -> list[str]:
    return sorted(p.stem for p in profiles_dir().glob("*.yaml"))


@dataclass(frozen=True)
class Repeatability:
    """Standard deviations of the robot's repeat swings."""

    speed_sd_pct: float = 0.0
    timing_sd_ms: float = 0.0
    setup_sd_mm: tuple = (0.0, 0.0, 0.0)
    aim_sd_deg: float = 0.0


#: the calibrated robot and its release-delayed twin that ``RobotProfile.sample`` jitters, by profile, club and
#: calibration (building one integrates its pendulum drive, ~3 ms: a campaign's tasks of one club and profile
#: share them; the robots are never modified)
SAMPLE_ROBOTS = BoundedCache(64)


@dataclass(frozen=True)
class RobotProfile:
    """A validated robot profile (see the module docstring)."""

    name: str
    style: str
    drive: object
    arm_length: float
    target_speed: float  # m/s
    handedness: str = "right"
    path_deg: float = 0.0
    attack_deg: float = 0.0
    face_roll_deg: float = 0.0
    strike_tolerance: float = 0.010
    repeatability: Repeatability = field(default_factory=Repeatability)
    description: str = ""
    source: str = ""
    raw: dict = field(default_factory=dict, repr=False, compare=False)
    path: str = field(default="", compare=False)  # the file it was read from (error messages)

    @property
    def target_speed_mph(self) -> float:
        return self.target_speed / MPH

    def key(self) -> str:
        return hashlib.sha1(json.dumps(self.raw, sort_keys=True, default=str).encode()).hexdigest()[:16]

    # ---- building swings ---------------------------------------------------------------------
    def mounted(self, club):
        """The club as this robot mounts it: mirrored when the robot's hand differs from the club's."""
        return club.for_hand(self.handedness)

    def robot(self, club, scale: float = 1.0, placement=(0.0, 0.0, 0.0), attack_deg: float | None = None,
              full_swing: bool = False, timing: float = 0.0) -> SwingRobot:
        """The profile's robot swinging ``club`` with the drive scaled by ``scale`` (1 = as written)."""
        club = self.mounted(club)
        drive = self.drive.scaled(scale)
        if timing:
            drive = drive.delayed(timing)
        return SwingRobot(club, drive, arm_length=self.arm_length, path_deg=self.path_deg,
                          attack_deg=self.attack_deg if attack_deg is None else attack_deg,
                          face_roll_deg=self.face_roll_deg, handedness=self.handedness, placement=placement,
                          full_swing=full_swing, name=self.name)

    def calibrate(self, club=None, use_cache: bool = True, full_swing: bool = False,
                  options: ModelOptions | None = None, dt: float = DEFAULT_DT,
                  integrator: str = DEFAULT_INTEGRATOR) -> Calibration:
        """This profile's calibration for ``club`` (the default driver if omitted) on the club model with
        ``options``, step ``dt`` and ``integrator`` (``golf_env.robots.calibration``)."""
        return calibrate(self, club if club is not None else get_club(), use_cache=use_cache, full_swing=full_swing,
                         options=options, dt=dt, integrator=integrator)

    def motion(self, club=None, full_swing: bool = False, options: ModelOptions | None = None,
               dt: float = DEFAULT_DT, integrator: str = DEFAULT_INTEGRATOR) -> SwingRobot:
        """The calibrated swing of ``club`` (the default driver if omitted), from the top, or with
        ``full_swing`` from address through the backswing (calibrated as such)."""
        club = self.mounted(club if club is not None else get_club())
        cal = self.calibrate(club, full_swing=full_swing, options=options, dt=dt, integrator=integrator)
        return self.robot(club, cal.scale, cal.placement, cal.attack_input_deg, full_swing=full_swing)

    def sample(self, n: int, seed: int | None = None, club=None, options: ModelOptions | None = None,
               dt: float = DEFAULT_DT, seeds=None, integrator: str = DEFAULT_INTEGRATOR) -> RobotBatch:
        """n repeat swings with the profile's jitter (a batch motion for ``simulate_batch``), drawn from
        one generator seeded ``seed``; or, with ``seeds`` (n integers), member b's jitter from its own
        generator seeded ``seeds[b]``, so any one swing of a campaign re-runs alone with its seed."""
        club = self.mounted(club if club is not None else get_club())
        if seeds is not None:
            seeds = [int(s) for s in seeds]
            if len(seeds) != n:
                raise ValueError(f"expected {n} seeds, got {len(seeds)}")
        rng = np.random.default_rng(seed)
        rep = self.repeatability
        cal = self.calibrate(club, options=options, dt=dt, integrator=integrator)
        key = (self.key(), club_key(club), float(cal.scale), tuple(float(x) for x in cal.placement),
               float(cal.attack_input_deg))  # (the profile's key covers its repeatability)
        robots = SAMPLE_ROBOTS.get(key)
        if robots is None:
            robots = SAMPLE_ROBOTS.put(key, (
                self.robot(club, cal.scale, cal.placement, cal.attack_input_deg),
                self.robot(club, cal.scale, cal.placement, cal.attack_input_deg, timing=TIMING_STEP)
                if rep.timing_sd_ms > 0 else None))
        base, perturbed = robots
        # speed_sd_pct is the spread of the club speed at impact. The flexible club's kick makes the
        # impact speed grow a little faster than the drive speed (elasticity e = dln v / dln s), and the
        # release-timing jitter adds its own share: the drive-speed jitter is what is left, over e
        e, dv = speed_sensitivities(self, club, cal, base, perturbed, options, dt, integrator)
        sd_v = 0.01 * rep.speed_sd_pct
        sd_t = dv * 1e-3 * rep.timing_sd_ms
        sd_speed = float(np.sqrt(max(sd_v**2 - sd_t**2, 0.0))) / e
        if seeds is None:
            z = [rng.standard_normal(n), rng.standard_normal(n), rng.standard_normal((n, 3)), rng.standard_normal(n)]
        else:  # per swing: speed, timing, set-up (3), aim
            zz = np.array([np.random.default_rng(s).standard_normal(6) for s in seeds]).reshape(n, 6)
            z = [zz[:, 0], zz[:, 1], zz[:, 2:5], zz[:, 5]]
        speed = 1.0 + sd_speed * z[0]
        timing = 1e-3 * rep.timing_sd_ms * z[1]
        offset = 1e-3 * np.asarray(rep.setup_sd_mm, dtype=float) * z[2]
        aim = np.radians(rep.aim_sd_deg) * z[3]
        return RobotBatch(base, perturbed, speed, timing, offset, aim, TIMING_STEP)


# ---- loading -----------------------------------------------------------------------------------
def load_profile(name_or_path) -> RobotProfile:
    """A profile by shipped name (``golf-env profiles``) or by YAML path."""
    if isinstance(name_or_path, RobotProfile):
        return name_or_path
    key = str(name_or_path)
    p = Path(key)
    if p.suffix.lower() not in (".yaml", ".yml"):
        p = profiles_dir() / f"{key}.yaml"
        if not p.is_file():
            raise ConfigError(f"unknown robot profile '{key}'; shipped profiles: {', '.join(list_profiles())}",
                              "profile")
    return profile_from_dict(read_yaml(p, "a robot profile"), str(p))


def profile_from_dict(d: dict, source: str = "<dict>") -> RobotProfile:
    check_mapping(d, {"name", "description", "source", "robot", "setup", "target", "repeatability"}, source, None,
                  "profile sections")
    for sec in ("robot", "target"):
        if sec not in d:
            raise ConfigError("is required", source, sec)
    robot = d["robot"]
    check_mapping(robot, {"style", "arm_length_m", "passive_wrist", "programmed"}, source, "robot", "robot fields")
    style = robot.get("style")
    if style not in STYLES:
        raise ConfigError(f"unknown drive style {brief(style)}; expected one of {', '.join(STYLES)}", source, "robot.style")
    arm = number_field(robot, "arm_length_m", source, "robot", 0.62)
    if not 0.2 <= arm <= 1.5:
        raise ConfigError(f"must be a positive link length between 0.2 and 1.5 m, got {arm}", source,
                          "robot.arm_length_m")
    if style == "passive-wrist":
        pw = robot.get("passive_wrist", {}) or {}
        check_mapping(pw, set(_PASSIVE_FIELDS), source, "robot.passive_wrist", "passive-wrist parameters")
        kw = {}
        for yname, (fname, factor) in _PASSIVE_FIELDS.items():
            if yname in pw:
                v = _ranged(pw, yname, source, "robot.passive_wrist")
                if yname in _POSITIVE and v <= 0:
                    raise ConfigError(f"must be positive, got {v}", source, f"robot.passive_wrist.{yname}")
                kw[fname] = v * factor
        drive = PendulumDrive(**kw)
    else:
        if "programmed" not in robot:
            raise ConfigError("is required for style 'programmed'", source, "robot.programmed")
        pr = robot["programmed"]
        check_mapping(pr, {"t_s", "arm_deg", "club_deg", "roll_deg"}, source, "robot.programmed", "keyframes")
        arrays = {}
        for k in ("t_s", "arm_deg", "club_deg", "roll_deg"):
            if k not in pr:
                if k == "roll_deg":
                    continue
                raise ConfigError("is required", source, f"robot.programmed.{k}")
            try:
                a = np.asarray(pr[k], dtype=float)
            except (TypeError, ValueError):
                raise ConfigError("expected a list of numbers", source, f"robot.programmed.{k}") from None
            if a.ndim != 1 or a.size < 6 or not np.all(np.isfinite(a)):
                raise ConfigError("expected a list of at least 6 finite numbers", source, f"robot.programmed.{k}")
            arrays[k] = a
        n = arrays["t_s"].size
        for k, a in arrays.items():
            if a.size != n:
                raise ConfigError(f"has {a.size} keyframes, t_s has {n}", source, f"robot.programmed.{k}")
        if np.any(np.diff(arrays["t_s"]) <= 0):
            raise ConfigError("keyframe times must increase strictly", source, "robot.programmed.t_s")
        deg = np.pi / 180
        drive = ProgrammedDrive(t=tuple(arrays["t_s"]), arm=tuple(arrays["arm_deg"] * deg),
                                club=tuple(arrays["club_deg"] * deg),
                                roll=tuple(arrays["roll_deg"] * deg) if "roll_deg" in arrays else None)
    setup = d.get("setup", {}) or {}
    check_mapping(setup, {"handedness", "path_deg", "attack_deg", "face_roll_deg"}, source, "setup", "set-up fields")
    hand = setup.get("handedness", "right")
    if hand not in ("right", "left"):
        raise ConfigError(f"expected 'right' or 'left', got {brief(hand)}", source, "setup.handedness")
    target = d["target"]
    check_mapping(target, {"club_speed_mph", "club_speed_mps", "strike_tolerance_m"}, source, "target", "target fields")
    if "club_speed_mph" in target and "club_speed_mps" in target:
        raise ConfigError("give the club speed once, in mph or in m/s, not both", source, "target.club_speed_mps")
    if "club_speed_mph" in target:
        speed = number_field(target, "club_speed_mph", source, "target") * MPH
    elif "club_speed_mps" in target:
        speed = number_field(target, "club_speed_mps", source, "target")
    else:
        raise ConfigError("is required (or club_speed_mps)", source, "target.club_speed_mph")
    if not 2.0 < speed < 70.0:
        raise ConfigError(f"club speed {speed / MPH:.1f} mph is outside 5-155 mph", source, "target.club_speed_mph")
    rep = d.get("repeatability", {}) or {}
    check_mapping(rep, {f.name for f in fields(Repeatability)}, source, "repeatability", "repeatability fields")
    rkw = {}
    for k in ("speed_sd_pct", "timing_sd_ms", "aim_sd_deg"):
        if k in rep:
            v = number_field(rep, k, source, "repeatability")
            if v < 0:
                raise ConfigError(f"a standard deviation must be >= 0, got {v}", source, f"repeatability.{k}")
            rkw[k] = v
    if "setup_sd_mm" in rep:
        try:
            sd = np.broadcast_to(np.asarray(rep["setup_sd_mm"], dtype=float), (3,))
        except (TypeError, ValueError):
            raise ConfigError("expected a number or three numbers (x, y, z) in mm", source,
                              "repeatability.setup_sd_mm") from None
        if np.any(sd < 0) or not np.all(np.isfinite(sd)):
            raise ConfigError("standard deviations must be finite and >= 0", source, "repeatability.setup_sd_mm")
        rkw["setup_sd_mm"] = tuple(float(x) for x in sd)
    return RobotProfile(
        name=text_field(d.get("name", Path(source).stem), source, "name"), style=style, drive=drive, arm_length=arm, target_speed=speed,
        handedness=hand, path_deg=_ranged(setup, "path_deg", source, "setup", 0.0),
        attack_deg=_ranged(setup, "attack_deg", source, "setup", 0.0),
        face_roll_deg=_ranged(setup, "face_roll_deg", source, "setup", 0.0),
        strike_tolerance=_ranged(target, "strike_tolerance_m", source, "target", 0.010),
        repeatability=Repeatability(**rkw), description=text_field(d.get("description", ""), source, "description", long=True),
        source=text_field(d.get("source", ""), source, "source", long=True), raw=copy.deepcopy(d), path=source)


