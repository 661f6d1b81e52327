"""``golf_env/RobotSwing-v0``: a policy drives the swing robot from the top of the backswing.

The physics (``golf_env.envs.physics.SwingRobotPhysics``) is the passive-wrist robot of a profile
holding a flexible club; the task (``SwingTask``) turns its state into observations, rewards and
episode ends; ``RobotSwingEnv`` (one robot) and ``RobotSwingVectorEnv`` (N robots stepped as one
batch) are the Gymnasium faces of the same code.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from golf_env.club.catalog import load_club
from golf_env.constants import MPH
from golf_env.dynamics.physics import DIVERGED
from golf_env.envs.physics import ACTION_MODES, SwingRobotPhysics
from golf_env.envs.rendering import RENDER_MODES, EnvRenderer
from golf_env.impact import MAX_SPEED, METRICS
from golf_env.robots import load_profile

#: joint accelerations (rad/s^2: arm, wrist, forearm roll) at action +-1 with action_mode="acceleration"
#: (iron-byron's torque law on driver-S peaks at 250 and 420 rad/s^2 in the arm and the wrist, and
#: does not roll)
ACCELERATION_MAX = (400.0, 1500.0, 1000.0)

#: observation entries (name, scale): the observation is the value over its scale, clipped to +-OBS_LIMIT
OBSERVATION = (("sin_arm", 1.0), ("cos_arm", 1.0), ("sin_wrist", 1.0), ("cos_wrist", 1.0), ("roll_rad", 2.0),
               ("arm_rate_radps", 20.0), ("club_rate_radps", 50.0), ("roll_rate_radps", 20.0),
               ("tip_toe_down_m", 0.05), ("tip_lead_m", 0.05), ("tip_toe_down_rate_mps", 2.0),
               ("tip_lead_rate_mps", 2.0), ("face_x_m", 1.0), ("face_y_m", 1.0), ("face_z_m", 1.0),
               ("face_vx_mps", 30.0), ("face_vy_mps", 30.0), ("face_vz_mps", 30.0), ("time_frac", 1.0))
OBS_LIMIT = 10.0
#: the face centre this far below the ball's centre (m) means the sole is in the ground
GROUND_Z = -0.06
#: the face centre this far past the ball's plane (m), moving toward the target below MISS_HEIGHT (m)
#: without a strike: the swing missed the ball
PAST_BALL_X = 0.15
MISS_HEIGHT = 0.3
#: a miss this far (m) from the ball (face centre's y, z past the ball) costs the whole miss penalty
MISS_SCALE = 0.5


@dataclass(frozen=True)
class SwingTask:
    """Observation, reward and episode ends of a swing (dm_control's Task).

    Reward at the strike: ``speed_weight`` x club speed / target speed, times the penalty factors
    exp(-``face_weight`` |face angle - target face|) (deg), exp(-``path_weight`` |club path - target
    path|) (deg) and exp(-``strike_weight`` x the strike's distance from the face centre) (mm), so a
    strike always earns more than a miss. A swing that ends without one costs ``miss_penalty``: all
    of it for a diverged club, one faster than any golf swing (90 m/s) or no strike within
    ``time_limit`` (the task's own limit, so a termination); for a miss past the ball or the head in
    the ground, half of it within a graze of the ball, growing to all of it 0.5 m away.
    ``shaping_weight`` x the face-centre speed gained over the step / target speed, the speed taken
    as 0 once the episode ends (potential-based shaping: it sums to ~0 over an episode, moving credit
    earlier without changing the best policy; default 0: with PPO's GAE it drew policies to whip the
    club past 90 m/s)."""

    target_speed: float
    target_face_deg: float = 0.0
    target_path_deg: float = 0.0
    speed_weight: float = 1.0
    face_weight: float = 0.03
    path_weight: float = 0.03
    strike_weight: float = 0.03
    miss_penalty: float = 1.0
    shaping_weight: float = 0.0
    time_limit: float = 0.6
    #: an attack-angle target (deg; None: no attack term) and its penalty factor's weight (per deg)
    target_attack_deg: float | None = None
    attack_weight: float = 0.03

    def strike_terms(self, m: dict) -> dict:
        """The reward terms of strikes with impact metrics ``m`` (name -> (n,) arrays): the speed term
        times a factor exp(-weight |error|) per aim error, so any strike earns more than any miss; the
        terms are the factors' shares, summing to the product."""
        off = 1e3 * np.hypot(m["impact_toe_offset_m"], m["impact_high_offset_m"])
        v = self.speed_weight * np.nan_to_num(m["club_speed_mps"]) / self.target_speed
        f_face = np.exp(-self.face_weight * np.abs(np.nan_to_num(m["face_angle_deg"]) - self.target_face_deg))
        f_path = np.exp(-self.path_weight * np.abs(np.nan_to_num(m["club_path_deg"]) - self.target_path_deg))
        f_off = np.exp(-self.strike_weight * np.nan_to_num(off))
        f_att = (np.ones_like(v) if self.target_attack_deg is None else
                 np.exp(-self.attack_weight * np.abs(np.nan_to_num(m["attack_angle_deg"]) - self.target_attack_deg)))
        return {"reward_speed": v, "reward_face": v * (f_face - 1.0), "reward_path": v * f_face * (f_path - 1.0),
                "reward_attack": v * f_face * f_path * (f_att - 1.0),
                "reward_strike": v * f_face * f_path * f_att * (f_off - 1.0)}

    def observation(self, ph: SwingRobotPhysics) -> np.ndarray:
        """Observations (n, len(OBSERVATION)) float32."""
        js = ph.joints.state
        c = ph.club
        P2 = ph.model.tip_maps()[0]
        tip = c.q @ P2.T
        tip_rate = c.qd @ P2.T
        beta = js[:, 1] - js[:, 0]
        raw = np.column_stack([np.sin(js[:, 0]), np.cos(js[:, 0]), np.sin(beta), np.cos(beta), ph.roll, js[:, 2],
                               js[:, 3], ph.roll_rate, tip, tip_rate, c.face_center(), c.face_velocity(),
                               ph.time / self.time_limit])
        scale = np.array([s for _, s in OBSERVATION])
        obs = raw / scale
        obs = np.where(np.isfinite(obs), obs, 0.0)
        return np.clip(obs, -OBS_LIMIT, OBS_LIMIT).astype(np.float32)

    def outcome(self, ph: SwingRobotPhysics, speed_before: np.ndarray):
        """(reward (n,), terminated (n,), reason per member ("" while running), reward terms)."""
        n = ph.n
        c = ph.club
        m = {k: ph.strike[:, i] for i, k in enumerate(METRICS)}
        measured = ph.struck & ph.measured
        # a strike beyond any golf swing's speed (a free-spinning wrist whipped by a strong hub) is a failure
        overspeed = measured & ~(np.nan_to_num(m["club_speed_mps"], nan=np.inf) <= MAX_SPEED)
        struck = measured & ~overspeed
        face = c.face_center()
        diverged = c.status == DIVERGED
        ground = face[:, 2] < GROUND_Z
        vel = c.face_velocity()
        missed = (face[:, 0] > PAST_BALL_X) & (face[:, 2] < MISS_HEIGHT) & (vel[:, 0] > 0) & ~ph.struck
        wide = ph.measured & ~ph.struck  # crossed the ball's plane outside the window
        terms = {"reward_speed": np.zeros(n), "reward_face": np.zeros(n), "reward_path": np.zeros(n),
                 "reward_attack": np.zeros(n), "reward_strike": np.zeros(n), "reward_miss": np.zeros(n),
                 "reward_shaping": np.zeros(n)}
        if np.any(struck):
            terms.update({k: np.where(struck, v, 0.0) for k, v in self.strike_terms(m).items()})
        timeout = ph.time >= self.time_limit - 1e-9
        fail = ~struck & (diverged | ground | missed | wide | overspeed | timeout)
        # a swing past the ball, into the ground or out of time is penalised by how far from the ball the
        # face centre was (half the penalty for a graze or a fat shot just behind the ball, all of it from
        # MISS_SCALE away); a divergence or an overspeed costs all of it: the policy learns where the ball is
        dist = np.where(missed | wide, np.hypot(face[:, 1], face[:, 2]), np.linalg.norm(face, axis=1))
        graded = 0.5 + 0.5 * np.minimum(1.0, np.nan_to_num(dist, nan=MISS_SCALE) / MISS_SCALE)
        full = diverged | overspeed | (timeout & ~(ground | missed | wide))  # hovering by the ball earns nothing
        terms["reward_miss"] = np.where(fail, -self.miss_penalty * np.where(full, 1.0, graded), 0.0)
        if self.shaping_weight:
            # potential-based (Ng et al. 1999): phi = the face-centre speed over the target, 0 at the end,
            # so the shaping sums to -phi(start) ~ 0 over an episode and leaves the best policy as it was
            after = np.where(struck | fail, 0.0, np.nan_to_num(c.club_speed()))
            terms["reward_shaping"] = self.shaping_weight * (after - np.nan_to_num(speed_before)) / self.target_speed
        reward = sum(terms.values())
        reason = np.where(struck, "strike", np.where(diverged, "diverged", np.where(overspeed, "overspeed", np.where(
            ground, "ground", np.where(missed | wide, "missed", np.where(timeout, "timeout", ""))))))
        return reward, struck | fail, reason, terms


def joint_commands(action, scales, action_mode: str = "torque") -> np.ndarray:
    """The physics' inputs (n, 3) of actions (n, 3) in [-1, 1] (clipped; a non-finite entry counts as 0).
    ``"torque"``: (hub torque, wrist torque, roll rate) with hub = hub_max (1 + 2 a0) / 3, from -1/3
    (braking) to 1 of ``hub_max``, so the zero action already drives the arm down; wrist = wrist_max a1;
    roll rate = roll_max a2. ``"acceleration"``: the arm's, wrist's and roll's angular accelerations,
    each its maximum times the action."""
    a = np.clip(np.asarray(action, dtype=float).reshape(-1, 3), -1.0, 1.0)
    a = np.where(np.isfinite(a), a, 0.0)
    if action_mode == "acceleration":
        return a * np.asarray(scales, dtype=float)
    return np.column_stack([scales[0] * (1.0 + 2.0 * a[:, 0]) / 3.0, scales[1] * a[:, 1], scales[2] * a[:, 2]])


def joint_actions(hub, wrist, roll_rate, scales) -> np.ndarray:
    """The actions (..., 3) that command these hub and wrist torques (N m) and roll rate (rad/s): the
    inverse of ``joint_commands`` (before its clipping)."""
    return np.stack(np.broadcast_arrays((3.0 * np.asarray(hub, dtype=float) / scales[0] - 1.0) / 2.0,
                                        np.asarray(wrist, dtype=float) / scales[1],
                                        np.asarray(roll_rate, dtype=float) / scales[2]), axis=-1)


def _arguments(club, profile, sim_dt, ctrl_dt, target_speed_mph, target_face_deg, target_path_deg, speed_weight,
               face_weight, path_weight, strike_weight, miss_penalty, shaping_weight, time_limit, hub_torque_max,
               wrist_torque_max, roll_rate_max, reset_noise_scale, action_mode="torque",
               acceleration_max=ACCELERATION_MAX):
    """The common construction of both env classes: (club, robot, task, action scales)."""
    spec = load_club(club)
    prof = load_profile(profile)
    if prof.style != "passive-wrist":
        raise gym.error.Error(f"RobotSwing drives a passive-wrist robot; profile {prof.name!r} is {prof.style}")
    spec = prof.mounted(spec)
    cal = prof.calibrate(spec)
    robot = prof.robot(spec, cal.scale, cal.placement, cal.attack_input_deg)
    drive = robot.drive
    target = (target_speed_mph * MPH) if target_speed_mph else prof.target_speed
    task = SwingTask(target_speed=target, target_face_deg=target_face_deg, target_path_deg=target_path_deg,
                     speed_weight=speed_weight, face_weight=face_weight, path_weight=path_weight,
                     strike_weight=strike_weight, miss_penalty=miss_penalty, shaping_weight=shaping_weight,
                     time_limit=time_limit)
    hub = hub_torque_max if hub_torque_max else 1.5 * drive.hub_torque
    wrist = wrist_torque_max if wrist_torque_max else 3.0 * max(drive.wrist_torque_max, drive.release_torque)
    scales = np.array([hub, wrist, roll_rate_max])
    if action_mode not in ACTION_MODES:
        raise gym.error.Error(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
    if action_mode == "acceleration":
        scales = np.asarray(acceleration_max, dtype=float).reshape(-1)
        if scales.shape != (3,) or not np.all(np.isfinite(scales)) or np.any(scales <= 0):
            raise gym.error.Error(f"acceleration_max must be three positive rad/s^2 (arm, wrist, roll), got "
                                  f"{acceleration_max!r}")
    return spec, robot, task, scales, float(reset_noise_scale)


_DOC_ARGS = """
    | Parameter | Type | Default | Description |
    |---|---|---|---|
    | `club` | str | `"driver-S"` | catalogue name or club YAML |
    | `profile` | str | `"iron-byron"` | passive-wrist robot profile: its rig, pendulum and calibrated placement |
    | `sim_dt` | float | `1e-3` | the club's RK4 step (s) |
    | `ctrl_dt` | float | `2e-3` | the control interval (s), a multiple of `sim_dt` (250-1000 Hz) |
    | `target_speed_mph` | float | the profile's | club speed the reward is relative to |
    | `target_face_deg`, `target_path_deg` | float | `0.0` | face angle and club path the reward wants |
    | `speed_weight` | float | `1.0` | the strike's reward per club speed over the target |
    | `face_weight`, `path_weight`, `strike_weight` | float | `0.03, 0.03, 0.03` | penalty factors exp(-w error): per deg of face and path, per mm off the face centre (5 deg or 5 mm: x0.86) |
    | `miss_penalty` | float | `1.0` | reward of a swing that ends without a strike |
    | `shaping_weight` | float | `0.0` | potential-based shaping: the face-centre speed gained per step (over the target), 0 at the end |
    | `time_limit` | float | `0.6` | seconds from the top before truncation |
    | `hub_torque_max`, `wrist_torque_max` | float | 1.5x the drive's hub, 3x its wrist | N m at action +-1 |
    | `roll_rate_max` | float | `40.0` | forearm roll rate (rad/s) at action +-1 |
    | `reset_noise_scale` | float | `0.01` | uniform noise (rad, rad/s) on the top pose |
    | `action_mode` | str | `"torque"` | `"torque"` (hub and wrist torques, roll rate) or `"acceleration"` (the arm's, wrist's and roll's angular accelerations: ideal servos) |
    | `acceleration_max` | tuple | `(400, 1500, 1000)` | rad/s^2 (arm, wrist, roll) at action +-1 in `"acceleration"` mode |
    | `render_mode` | str | `None` | `"rgb_array"` (headless frames, VTK) or `"human"` (live meshcat on 127.0.0.1) |
    | `width`, `height`, `camera` | int, int, str | `480, 360, "down-the-line"` | `rgb_array` frames; camera `"down-the-line"` or `"face-on"` |
    | `render_exaggerate` | float | `1.0` | magnify the club's deformation in the drawing |
"""


class RobotSwingEnv(gym.Env, EzPickle):
    """A swing robot driven from the top of the backswing by a policy.

    ## Description
    The passive-wrist robot of a profile (hub, arm, wrist hinge, forearm roll) holds a flexible club
    (the package's Rayleigh-beam model). Each step holds the hub and wrist torques and ramps the roll
    rate over one control interval (`ctrl_dt`); the club is advanced `ctrl_dt / sim_dt` RK4 steps on
    the rig's forward kinematics. The episode ends at the strike, measured as `golf_env.impact`
    measures any swing.

    ## Action Space
    `Box(-1, 1, (3,), float32)` (`joint_commands`): hub torque `hub_torque_max (1 + 2 a0) / 3` (from
    a third of it braking to all of it driving; the zero action drives the arm down at a third), wrist
    torque `wrist_torque_max a1` (N m, positive uncocks toward the target), roll rate
    `roll_rate_max a2` (rad/s, positive opens the face). With `action_mode="acceleration"` the three
    actions are the arm's, the wrist's (club relative to arm) and the forearm roll's angular
    accelerations, `acceleration_max` times the action (rad/s^2), held over the interval by ideal
    servos: the joint angles are exact quadratics in time and no torque limit applies.

    ## Observation Space
    `Box(-10, 10, (19,), float32)`, each entry the quantity over a scale (clipped at +-10):

    | index | observation | scale |
    |---|---|---|
    | 0-1 | sin, cos of the arm angle (in the swing plane, from hanging down) | 1 |
    | 2-3 | sin, cos of the wrist angle (club minus arm) | 1 |
    | 4 | forearm roll (rad) | 2 |
    | 5-7 | arm, club and roll rates (rad/s) | 20, 50, 20 |
    | 8-9 | tip deflection toe-down, lead (m, club frame) | 0.05 |
    | 10-11 | their rates (m/s) | 2 |
    | 12-14 | face-centre position (m, W: ball at the origin) | 1 |
    | 15-17 | face-centre velocity (m/s, W) | 30 |
    | 18 | time from the top / time_limit | 1 |

    ## Rewards
    At the strike: `speed_weight * club_speed / target_speed * exp(-face_weight |face - target_face|)
    * exp(-path_weight |path - target_path|) * exp(-strike_weight * strike_offset_mm)`; `-miss_penalty`
    for an episode that ends without one (half of it for a graze past the ball or a fat shot just
    behind it); optional potential-based shaping on the face-centre speed (`shaping_weight`). Every term is in `info` (`reward_speed`,
    `reward_face`, `reward_path`, `reward_strike`, `reward_miss`, `reward_shaping`).

    ## Starting State
    The profile's top of the backswing at rest, plus uniform noise of `reset_noise_scale` on the
    joint angles and rates; the club in quasi-static equilibrium.

    ## Episode End
    ### Termination
    The strike (`info["impact"]` holds the report's fields), the face centre in the ground
    (6 cm below the ball's centre), past the ball without a strike, or a diverged club
    (`info["failure"]`; the observation stays finite).
    No strike within `time_limit` (0.6 s) is a failure of the task (`info["failure"] == "timeout"`,
    terminated with the penalty: a policy cannot score by doing nothing).
    ### Truncation
    `max_episode_steps` of the registration (400 control steps), a safety net beyond `time_limit`.

    ## Arguments
    """ + _DOC_ARGS + """
    ## Version History
    * v0: initial version.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": 500}

    def __init__(self, club: str = "driver-S", profile: str = "iron-byron", sim_dt: float = 1e-3, ctrl_dt: float = 2e-3,
                 target_speed_mph: float | None = None, target_face_deg: float = 0.0, target_path_deg: float = 0.0,
                 speed_weight: float = 1.0, face_weight: float = 0.03, path_weight: float = 0.03,
                 strike_weight: float = 0.03, miss_penalty: float = 1.0, shaping_weight: float = 0.0,
                 time_limit: float = 0.6, hub_torque_max: float | None = None, wrist_torque_max: float | None = None,
                 roll_rate_max: float = 40.0, reset_noise_scale: float = 0.01, action_mode: str = "torque",
                 acceleration_max=ACCELERATION_MAX, render_mode: str | None = None, width: int = 480,
                 height: int = 360, camera: str = "down-the-line", render_exaggerate: float = 1.0):
        EzPickle.__init__(self, club, profile, sim_dt, ctrl_dt, target_speed_mph, target_face_deg, target_path_deg,
                          speed_weight, face_weight, path_weight, strike_weight, miss_penalty, shaping_weight,
                          time_limit, hub_torque_max, wrist_torque_max, roll_rate_max, reset_noise_scale, action_mode,
                          acceleration_max, render_mode, width, height, camera, render_exaggerate)
        self._renderer = EnvRenderer(render_mode, width, height, camera, render_exaggerate)
        self.club, self.robot, self.task, self._scales, self._noise = _arguments(
            club, profile, sim_dt, ctrl_dt, target_speed_mph, target_face_deg, target_path_deg, speed_weight,
            face_weight, path_weight, strike_weight, miss_penalty, shaping_weight, time_limit, hub_torque_max,
            wrist_torque_max, roll_rate_max, reset_noise_scale, action_mode, acceleration_max)
        self.action_mode = action_mode
        self.physics = SwingRobotPhysics(self.club, self.robot, 1, sim_dt, ctrl_dt, action_mode)
        self.dt = float(ctrl_dt)
        self.render_mode = render_mode
        self._new_episode = True
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}
        self.action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.observation_space = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (len(OBSERVATION),), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        noise = self.np_random.uniform(-self._noise, self._noise, 4)
        self.physics.reset(joint_noise=noise[None])
        self._new_episode = True
        if self.render_mode == "human":
            self.render()
        return self.task.observation(self.physics)[0], {"time_s": 0.0}

    def render(self):
        """``rgb_array``: the club now, (height, width, 3) uint8; ``human``: the live meshcat view."""
        frame = self._renderer.render(self.physics.club, 0, self._new_episode)
        self._new_episode = False
        return frame

    def close(self):
        self._renderer.close()

    def step(self, action):
        a = joint_commands(action, self._scales, self.action_mode)[0]
        ph = self.physics
        before = ph.club.club_speed().copy()
        ph.step(a[0:1], a[1:2], a[2:3])
        reward, done, reason, terms = self.task.outcome(ph, before)
        info = {"time_s": float(ph.time[0]), "club_speed_mps": float(np.nan_to_num(ph.club.club_speed()[0])),
                **{k: float(v[0]) for k, v in terms.items()}}
        if reason[0] == "strike":
            info["impact"] = {k: float(ph.strike[0, i]) for i, k in enumerate(METRICS)}
        elif reason[0]:
            info["failure"] = str(reason[0])
        if self.render_mode == "human":
            self.render()
        return self.task.observation(ph)[0], float(reward[0]), bool(done[0]), False, info


class RobotSwingVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` RobotSwing robots stepped as one batch (one ``SwingRobotPhysics`` of n members),
    the vector entry point of ``golf_env/RobotSwing-v0`` (``gym.make_vec``).

    Same-step autoreset (``metadata["autoreset_mode"]``): a member whose episode ends returns its
    first observation of the next episode, with the last one in ``info["final_obs"]`` and its info in
    ``info["final_info"]`` (masks ``_final_obs`` / ``_final_info``). It truncates itself after
    ``max_episode_steps`` (default ``time_limit / ctrl_dt + 100``, beyond the task's own time limit).
    ``info`` is a dict of arrays, each with
    its ``_key`` mask. The keyword arguments are ``RobotSwingEnv``'s.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 500,
                "autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int = 1, max_episode_steps: int | None = None, **kwargs):
        render_mode = kwargs.pop("render_mode", None)
        if render_mode not in (None, "rgb_array"):
            raise gym.error.Error(f"render_mode {render_mode!r}: the vector RobotSwing renders 'rgb_array' (a frame "
                                  "per member); for 'human' make a single RobotSwing-v0")
        render_keys = ("width", "height", "camera", "render_exaggerate")
        render_args = {k: kwargs.pop(k) for k in render_keys if k in kwargs}
        defaults = {k: p.default for k, p in inspect.signature(RobotSwingEnv.__init__).parameters.items()
                    if k not in ("self", "render_mode", *render_keys)}  # RobotSwingEnv's keywords, with its defaults
        unknown = set(kwargs) - set(defaults)
        if unknown:
            raise TypeError(f"unknown keyword arguments {sorted(unknown)}")
        args = {**defaults, **kwargs}
        self._kwargs = dict(num_envs=num_envs, max_episode_steps=max_episode_steps, render_mode=render_mode,
                            **render_args, **kwargs)
        sig = inspect.signature(RobotSwingEnv.__init__).parameters
        self._renderer = EnvRenderer(render_mode, *(render_args.get(k, sig[k].default) for k in render_keys))
        self.club, self.robot, self.task, self._scales, self._noise = _arguments(**args)
        self.num_envs = int(num_envs)
        self.action_mode = args["action_mode"]
        self.physics = SwingRobotPhysics(self.club, self.robot, self.num_envs, args["sim_dt"], args["ctrl_dt"],
                                         self.action_mode)
        self.dt = float(args["ctrl_dt"])
        self.max_episode_steps = (int(max_episode_steps) if max_episode_steps is not None
                                  else int(round(args["time_limit"] / self.dt)) + 100)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self.dt))}
        self.single_action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.single_observation_space = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (len(OBSERVATION),), np.float32)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._rngs = None

    def __getstate__(self):
        return self._kwargs

    def render(self):
        """``rgb_array``: a tuple of every member's frame now ((height, width, 3) uint8 each)."""
        if self.render_mode is None:
            return None
        return tuple(self._renderer.render(self.physics.club, i) for i in range(self.num_envs))

    def close_extras(self, **kwargs):
        self._renderer.close()

    def __setstate__(self, state):
        self.__init__(**state)

    def reset(self, *, seed=None, options=None):
        """All members to a new episode. ``seed`` s seeds member i's generator with s + i (as N single
        environments reset with seeds s, s + 1, ... draw the same start states)."""
        super().reset(seed=seed)
        if seed is not None or self._rngs is None:
            base = seed if seed is not None else int(self.np_random.integers(2**31))
            self._rngs = [gym.utils.seeding.np_random(int(base) + i)[0] for i in range(self.num_envs)]
        self._reset_members(np.ones(self.num_envs, dtype=bool))
        return self.task.observation(self.physics), {}

    def _reset_members(self, mask) -> None:
        noise = np.zeros((self.num_envs, 4))
        for i in np.nonzero(mask)[0]:
            noise[i] = self._rngs[i].uniform(-self._noise, self._noise, 4)
        self.physics.reset(mask, joint_noise=noise)
        self._steps[mask] = 0

    def step(self, actions):
        a = joint_commands(actions, self._scales, self.action_mode)
        ph = self.physics
        before = ph.club.club_speed().copy()
        ph.step(a[:, 0], a[:, 1], a[:, 2])
        self._steps += 1
        reward, terminated, reason, terms = self.task.outcome(ph, before)
        truncated = ~terminated & (self._steps >= self.max_episode_steps)
        obs = self.task.observation(ph)
        info = {"time_s": ph.time.copy(), "club_speed_mps": np.nan_to_num(ph.club.club_speed()), **terms}
        struck = reason == "strike"
        if np.any(struck):
            for i, k in enumerate(METRICS):
                info[k] = np.where(struck, ph.strike[:, i], 0.0)
                info["_" + k] = struck
        fail = (reason != "") & ~struck
        info["failure"] = np.where(fail, reason, "")
        info["_failure"] = fail
        for k in ("time_s", "club_speed_mps", *terms):
            info["_" + k] = np.ones(self.num_envs, dtype=bool)
        done = terminated | truncated
        if np.any(done):
            info["final_obs"] = np.where(done[:, None], obs, 0.0).astype(np.float32)
            info["_final_obs"] = done
            info["final_info"] = {k: v.copy() for k, v in info.items() if k not in ("final_obs", "_final_obs")}
            info["_final_info"] = done
            self._reset_members(done)
            obs = np.where(done[:, None], self.task.observation(ph), obs).astype(np.float32)
        return obs, reward.astype(np.float64), terminated, truncated, info
