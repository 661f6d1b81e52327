"""``golf_env/SwingTuning-v2``: bounded corrections to a base swing toward a target delivery (club
speed, face angle, path and attack angle) with the mounted club.

* A robot profile base (``profile=``, default iron-byron; ``SwingTuningEnv``): the profile's torque law
  drives its calibrated passive-wrist robot and the policy adds corrections to the hub torque, the
  wrist torque and the forearm roll rate at every control step. The physics, the observation and
  the strike are ``RobotSwing-v3``'s; with zero corrections the swing is the profile's.
* A grip-motion base (``base=`` a grip CSV or a ``golf-env mocap`` folder; ``MotionTuningEnv``): a
  recorded motion is open-loop data, so the policy chooses once (one step) a tempo and a club
  rotation over the downswing (``golf_env.motion.corrections``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from golf_env.constants import MPH
from golf_env.dynamics.physics import DEFAULT_INTEGRATOR
from golf_env.envs.checks import check_integrator, check_running, checked_action
from golf_env.envs.physics import STRIKE_SIM_DT
from golf_env.envs.registration import ENV_SIM_DT_V3
from golf_env.envs.one_swing import OneSwingEnv
from golf_env.envs.robot_swing import RobotSwingEnv, SwingTask, joint_actions
from golf_env.errors import ConfigError, GolfEnvError
from golf_env.impact import METRICS, impact_table
from golf_env.motion.corrections import CorrectedMotion
from golf_env.motion.robot import law_torques
from golf_env.robots.calibration import model_for
from golf_env.simulate import simulate


class SwingTuningEnv(RobotSwingEnv):
    """Tune a robot's swing toward a target delivery with bounded corrections to its torque law.

    ## Description
    As `RobotSwing-v3`, but the profile's own torque law drives the robot and the action is a
    correction added to it: `residual_scale` of the full action range per unit action (the law's
    commands plus the correction are clipped to the robot's limits). Zero action swings the profile.

    ## Action Space
    `Box(-1, 1, (3,), float32)`: corrections to the hub-torque, wrist-torque and roll-rate actions of
    `RobotSwing-v3` (each `residual_scale` x the action at +-1).

    ## Observation Space
    `RobotSwing-v3`'s (19 float32).

    ## Rewards
    `RobotSwing-v3`'s, with an attack-angle factor exp(-attack_weight |attack - target_attack|); the
    targets default to the profile's delivery (its target speed, square face, zero path, its attack).

    ## Episode End
    `RobotSwing-v3`'s.

    ## Arguments
    | Parameter | Type | Default | Description |
    |---|---|---|---|
    | `club`, `profile` | str | `"driver-S"`, `"iron-byron"` | the mounted club and the base swing (a passive-wrist profile) |
    | `residual_scale` | float | `0.2` | the correction at action +-1, as a share of the full action range |
    | `target_speed_mph` | float | the profile's | club speed |
    | `target_face_deg`, `target_path_deg` | float | `0.0` | face angle and path |
    | `target_attack_deg` | float | the profile's | attack angle |
    | `attack_weight` | float | `0.03` | the attack factor's weight per deg |
    | other keywords | | | as `RobotSwing-v3` |

    ## Version History
    * v2: the club integrated by exponential RK4 at 1 ms, as `RobotSwing-v3` (v1: classic RK4 at 1 ms).
    * v1: the exact head (the club model's default).
    * v0: initial version (the first-order head; grip-CSV and recorded bases: `MotionTuningEnv`, with
      `base=`); gone: `gym.make` names v1.
    """

    def __init__(self, club: str = "driver-S", profile: str = "iron-byron", residual_scale: float = 0.2,
                 target_attack_deg: float | None = None, attack_weight: float = 0.03, **kwargs):
        if kwargs.get("action_mode", "torque") != "torque":
            raise ValueError("SwingTuning corrects the profile's torque law: action_mode must be 'torque'")
        kwargs.setdefault("sim_dt", ENV_SIM_DT_V3)  # v2's club step, RobotSwing-v3's (RobotSwing-v4 takes 2 ms)
        super().__init__(club=club, profile=profile, **kwargs)
        EzPickle.__init__(self, club, profile, residual_scale, target_attack_deg, attack_weight, **kwargs)
        if not 0 < residual_scale <= 2:
            raise ValueError(f"residual_scale must be in (0, 2], got {residual_scale}")
        self.residual_scale = float(residual_scale)
        attack = target_attack_deg if target_attack_deg is not None else self._profile_attack(profile)
        self.task = dataclasses.replace(self.task, target_attack_deg=float(attack), attack_weight=float(attack_weight))
        rig = self.robot.rig
        self._law = self.robot.drive.params(self.club, rig.plane, rig.arm_length)

    @staticmethod
    def _profile_attack(profile) -> float:
        from golf_env.robots import load_profile

        return load_profile(profile).attack_deg

    def base_action(self) -> np.ndarray:
        """The RobotSwing action that is the profile's torque law now (held over the coming interval)."""
        ph = self.physics
        hub, wrist = law_torques(self._law, ph.time[0] + 0.5 * self.dt, ph.joints.state[0])
        return joint_actions(hub, wrist, 0.0, self._scales)

    def step(self, action):
        check_running(self._ended, "SwingTuning")
        a = np.clip(checked_action(action, (3,), "SwingTuning"), -1.0, 1.0)
        return super().step(np.clip(self.base_action() + 2.0 * self.residual_scale * a, -1.0, 1.0))


#: the motion-base environment's observation: the base's delivery and the targets (name, scale)
MOTION_OBSERVATION = (("base_speed_mps", 50.0), ("base_face_deg", 10.0), ("base_path_deg", 10.0),
                      ("base_attack_deg", 10.0), ("base_loft_deg", 20.0), ("target_speed_mps", 50.0),
                      ("target_face_deg", 10.0), ("target_path_deg", 10.0), ("target_attack_deg", 10.0))


class MotionTuningEnv(OneSwingEnv, EzPickle):
    """Tune a recorded (or any sampled) grip motion toward a target delivery: one step.

    ## Description
    `golf_env/SwingTuning-v2` with `base=` a grip CSV or a `golf-env mocap` result folder (its
    `grip.csv`). A recorded motion is open-loop data, so the corrections are a coach's changes to
    the whole downswing, chosen once: the action sets the tempo from the top of the backswing and a
    club rotation about the butt that grows from the top to full size at the base's impact
    (`golf_env.motion.corrections.CorrectedMotion`); the mounted club is simulated on the corrected
    motion and its strike measured as every swing is (`golf_env.impact`). Zero action swings the base.

    ## Action Space
    `Box(-1, 1, (4,), float32)`: tempo `1 + tempo_range a0`; rotations `rotation_max_deg * a[1:]`
    (deg) about x_C (face roll, positive opens the face), y_C (the release: positive holds the shaft
    back toward lag, a later release) and z_C
    (the shaft plane).

    ## Observation Space
    `Box(-10, 10, (9,), float32)`: the base swing's club speed, face, path, attack and dynamic loft
    and the four targets, each over a scale (`MOTION_OBSERVATION`); the same every episode.

    ## Rewards
    `RobotSwing-v3`'s strike reward (`SwingTask.strike_terms`) with the attack factor; a swing that
    misses costs `miss_penalty` (`info["failure"]`).

    ## Episode End
    Terminates after the one step.

    ## Arguments
    | Parameter | Type | Default | Description |
    |---|---|---|---|
    | `base` | str | | a grip CSV or a `golf-env mocap` result folder |
    | `club` | str | `"driver-S"` | catalogue name or club YAML (mirrored for a left-handed motion) |
    | `target_speed_mph` | float | the base's | club speed |
    | `target_face_deg`, `target_path_deg` | float | `0.0` | face angle and club path |
    | `target_attack_deg` | float | the base's | attack angle |
    | `tempo_range` | float | `0.1` | tempo change at action +-1 |
    | `rotation_max_deg` | tuple | `(5, 5, 3)` | the rotations at action +-1 (roll, release, plane) |
    | `speed_weight`, `face_weight`, `path_weight`, `attack_weight`, `strike_weight` | float | `1, 0.03, 0.03, 0.03, 0.03` | as `RobotSwing-v3` |
    | `miss_penalty` | float | `1.0` | reward of a miss |
    | `render_mode`, `width`, `height`, `camera` | | `None, 480, 360, "face-on"` | the corrected swing's club at the strike |
    | `sim_dt`, `integrator` | float, str | `2e-3, "etdrk4"` | the club's step (s) and integrator (`golf_env.dynamics.ClubPhysics`) |

    ## Version History
    * v2: the club integrated by exponential RK4 at 2 ms (`integrator`, `sim_dt`; v1: classic RK4 at 1 ms).
    * v1: the exact head (the club model's default).
    * v0: initial version (the first-order head); gone: `gym.make` names v1.
    """

    def __init__(self, base: str, club: str = "driver-S", target_speed_mph: float | None = None,
                 target_face_deg: float = 0.0, target_path_deg: float = 0.0, target_attack_deg: float | None = None,
                 tempo_range: float = 0.1, rotation_max_deg=(5.0, 5.0, 3.0), speed_weight: float = 1.0,
                 face_weight: float = 0.03, path_weight: float = 0.03, attack_weight: float = 0.03,
                 strike_weight: float = 0.03, miss_penalty: float = 1.0, render_mode: str | None = None,
                 width: int = 480, height: int = 360, camera: str = "face-on", sim_dt: float = STRIKE_SIM_DT,
                 integrator: str = DEFAULT_INTEGRATOR):
        EzPickle.__init__(self, base, club, target_speed_mph, target_face_deg, target_path_deg, target_attack_deg,
                          tempo_range, rotation_max_deg, speed_weight, face_weight, path_weight, attack_weight,
                          strike_weight, miss_penalty, render_mode, width, height, camera, sim_dt, integrator)
        self._sim = {"dt": float(sim_dt), "integrator": check_integrator(integrator)}
        from golf_env.club.catalog import load_club
        from golf_env.motion.sampled import SampledGripMotion

        path = Path(base)
        csv = path / "grip.csv" if path.is_dir() else path
        if not csv.is_file():
            raise ConfigError("expected a grip CSV or a 'golf-env mocap' result folder (with grip.csv)", str(base),
                              "base")
        self.motion = SampledGripMotion.from_csv(csv)
        spec = load_club(club)
        self.club = spec.for_hand(self.motion.handedness) if self.motion.handedness else spec
        self.model = model_for(self.club)
        if not (0 < tempo_range <= 0.3):
            raise gym.error.Error(f"tempo_range must be in (0, 0.3], got {tempo_range!r}")
        self.tempo_range = float(tempo_range)
        self.rotation_max = np.asarray(rotation_max_deg, dtype=float).reshape(3)
        self.miss_penalty = float(miss_penalty)
        base_m, self._shown = self._strike(self.motion)
        if base_m is None:
            raise gym.error.Error(f"the club {self.club.name} misses the ball on the base motion {csv}")
        self.base_metrics = base_m
        self.t_impact = base_m["time_s"]
        self.t_top = max(self.motion.t_start, self.t_impact - base_m["downswing_time_s"])
        target = target_speed_mph * MPH if target_speed_mph else base_m["club_speed_mps"]
        attack = base_m["attack_angle_deg"] if target_attack_deg is None else float(target_attack_deg)
        self.task = SwingTask(target_speed=target, target_face_deg=target_face_deg, target_path_deg=target_path_deg,
                              speed_weight=speed_weight, face_weight=face_weight, path_weight=path_weight,
                              strike_weight=strike_weight, miss_penalty=miss_penalty, target_attack_deg=attack,
                              attack_weight=attack_weight)
        raw = np.array([base_m["club_speed_mps"], base_m["face_angle_deg"], base_m["club_path_deg"],
                        base_m["attack_angle_deg"], base_m["dynamic_loft_deg"], target, target_face_deg,
                        target_path_deg, attack])
        self._obs = np.clip(raw / np.array([s for _, s in MOTION_OBSERVATION]), -10, 10).astype(np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.observation_space = spaces.Box(-10.0, 10.0, (len(MOTION_OBSERVATION),), np.float32)
        self._init_rendering(render_mode, width, height, camera)
        self._base_swing = self._shown

    def _strike(self, motion):
        """(metrics dict or None for a miss, the SwingResult) of the club on ``motion``."""
        result = simulate(self.model.club, motion, model=self.model, **self._sim)
        table = impact_table(result)
        if not table.impact[0]:
            return None, result
        return {k: float(table.metrics[k][0]) for k in METRICS}, result

    def corrected(self, action) -> CorrectedMotion:
        """The base motion with the corrections of ``action`` (clipped to [-1, 1]; non-finite counts as 0)."""
        a = np.clip(np.nan_to_num(np.asarray(action, dtype=float).reshape(4), nan=0.0, posinf=1.0, neginf=-1.0), -1, 1)
        return CorrectedMotion(self.motion, self.t_top, self.t_impact, tempo=1.0 + self.tempo_range * a[0],
                               rotation_deg=self.rotation_max * a[1:])

    def step(self, action):
        motion = self.corrected(self._action(action, 4))
        info = {"tempo": motion.tempo, "rotation_deg": np.degrees(motion.theta).tolist()}
        try:
            m, self._shown = self._strike(motion)
        except GolfEnvError as exc:  # a diverged club on an extreme correction
            m, info["failure"] = None, str(exc)
        if m is None:
            info.setdefault("failure", "missed")
            reward = -self.miss_penalty
        else:
            info["impact"] = m
            terms = self.task.strike_terms({k: np.array([v]) for k, v in m.items()})
            info.update({k: float(v[0]) for k, v in terms.items()})
            reward = float(sum(v[0] for v in terms.values()))
            if not np.isfinite(reward):
                info["failure"], reward = "non-finite result", -self.miss_penalty
        self._rendered()
        return self._obs.copy(), float(reward), True, False, info


def make(base: str | None = None, **kwargs):
    """``golf_env/SwingTuning-v2``'s entry point: a robot profile base (``profile=``, the default
    iron-byron) -> ``SwingTuningEnv``, per control step; ``base=`` a grip CSV or a ``golf-env mocap``
    folder -> ``MotionTuningEnv``, one step."""
    if base is None:
        return SwingTuningEnv(**kwargs)
    return MotionTuningEnv(base, **kwargs)
