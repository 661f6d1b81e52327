"""``golf_env/SwingTuning-v0``: residual control on a robot profile's own swing.

The base motion is the profile's torque law (its calibrated passive-wrist robot); the policy adds
bounded corrections to the hub torque, the wrist torque and the forearm roll rate to reach a target
delivery (club speed, face angle, path and attack angle) with the mounted club. The physics, the
observation and the strike are ``RobotSwing-v0``'s; with zero corrections the swing is the profile's.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from gymnasium.utils import EzPickle

from golf_env.envs.robot_swing import RobotSwingEnv, joint_actions
from golf_env.motion.robot import law_torques


class SwingTuningEnv(RobotSwingEnv):
    """Tune a robot's swing toward a target delivery with bounded corrections to its torque law.

    ## Description
    As `RobotSwing-v0`, but the profile's own torque law drives the robot and the action is a
    correction added to it: `residual_scale` of the full action range per unit action (the law's
    commands plus the correction are clipped to the robot's limits). Zero action swings the profile.

    ## Action Space
    `Box(-1, 1, (3,), float32)`: corrections to the hub-torque, wrist-torque and roll-rate actions of
    `RobotSwing-v0` (each `residual_scale` x the action at +-1).

    ## Observation Space
    `RobotSwing-v0`'s (19 float32).

    ## Rewards
    `RobotSwing-v0`'s, with an attack-angle factor exp(-attack_weight |attack - target_attack|); the
    targets default to the profile's delivery (its target speed, square face, zero path, its attack).

    ## Episode End
    `RobotSwing-v0`'s.

    ## Arguments
    | Parameter | Type | Default | Description |
    |---|---|---|---|
    | `club`, `profile` | str | `"driver-S"`, `"iron-byron"` | the mounted club and the base swing (a passive-wrist profile) |
    | `residual_scale` | float | `0.2` | the correction at action +-1, as a share of the full action range |
    | `target_speed_mph` | float | the profile's | club speed |
    | `target_face_deg`, `target_path_deg` | float | `0.0` | face angle and path |
    | `target_attack_deg` | float | the profile's | attack angle |
    | `attack_weight` | float | `0.03` | the attack factor's weight per deg |
    | other keywords | | | as `RobotSwing-v0` |

    ## Version History
    * v0: initial version (robot-profile bases; grip-CSV and recorded bases are to come).
    """

    def __init__(self, club: str = "driver-S", profile: str = "iron-byron", residual_scale: float = 0.2,
                 target_attack_deg: float | None = None, attack_weight: float = 0.03, **kwargs):
        if kwargs.get("action_mode", "torque") != "torque":
            raise ValueError("SwingTuning corrects the profile's torque law: action_mode must be 'torque'")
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
        a = np.nan_to_num(np.clip(np.asarray(action, dtype=float).reshape(3), -1.0, 1.0), nan=0.0)
        return super().step(np.clip(self.base_action() + 2.0 * self.residual_scale * a, -1.0, 1.0))
