"""``golf_env/RobotSwing-v4``: a policy drives the swing robot from the top of the backswing.

The physics (``golf_env.envs.physics.SwingRobotPhysics``) is the passive-wrist robot of a profile
holding a flexible club; the task (``SwingTask``) turns its state into observations, rewards and
episode ends; ``RobotSwingEnv`` (one robot) and ``RobotSwingVectorEnv`` (N robots stepped as one
batch) are the Gymnasium faces of the same code.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from functools import cached_property

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from golf_env.club.catalog import load_club
from golf_env.club.shaft import BREAK_STRAIN
from golf_env.constants import MPH
from golf_env.dynamics.model import DEFAULT_HEAD, HEAD_MODELS, MAX_TIP_SLOPE_DEG, ModelOptions, shaft_loads_kernel
from golf_env.dynamics.physics import DEFAULT_INTEGRATOR, DIVERGED
from golf_env.envs.checks import check_integrator, check_options, check_running, checked_action
from golf_env.envs.physics import (ACTION_MODES, ENV_SIM_DT, INTERVAL_COUNT, INTERVAL_LIVE, INTERVAL_TAU,
                                   INTERVAL_W1, SwingRobotPhysics, robot_interval)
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
    #: the bending strain at which the shaft breaks (None: not checked): beyond it, or with the tip bent
    #: past MAX_TIP_SLOPE_DEG (the model's valid range), the episode ends as a failure, ``"overload"``,
    #: with the whole miss penalty
    break_strain: float | None = None

    @cached_property
    def params(self) -> np.ndarray:
        """The task's numbers for the compiled kernels (``_TASK`` order)."""
        attack = self.target_attack_deg is not None
        return np.array([self.target_speed, self.target_face_deg, self.target_path_deg, self.speed_weight,
                         self.face_weight, self.path_weight, self.strike_weight, self.miss_penalty, self.shaping_weight,
                         self.time_limit, float(attack), self.target_attack_deg if attack else 0.0, self.attack_weight])

    @cached_property
    def limits(self) -> np.ndarray:
        """(break strain, largest tip sine) for ``_finish`` (a break strain of 0: no overload check)."""
        return np.array([self.break_strain or 0.0, _MAX_TIP_SINE])

    def strike_terms(self, m: dict) -> dict:
        """The reward terms of strikes with impact metrics ``m`` (name -> (n,) arrays): the speed term
        times a factor exp(-weight |error|) per aim error, so any strike earns more than any miss; the
        terms are the factors' shares, summing to the product (``_strike_terms``)."""
        n = len(np.atleast_1d(m["club_speed_mps"]))
        M = np.column_stack([np.broadcast_to(np.asarray(m[k], dtype=float), (n,)) for k in METRICS])
        out = np.empty((n, 5))
        for i in range(n):
            _strike_terms(M[i], self.params, out[i])
        return dict(zip(TERMS[:5], out.T))

    def observation(self, ph: SwingRobotPhysics) -> np.ndarray:
        """Observations (n, len(OBSERVATION)) float32 (``_observe``)."""
        c = ph.club
        out = np.empty((ph.n, len(OBSERVATION)), dtype=np.float32)
        _observe(ph.joints.state, ph.roll, ph.roll_rate, c.q, c.qd, ph.model.tip_maps()[0], c.face_center(),
                 c.face_velocity(), ph.time, self.time_limit, _OBS_SCALE, out)
        return out

    def finish(self, ph: SwingRobotPhysics, speed_before: np.ndarray):
        """The outcome of a step and the observation after it, in one compiled call (``_finish``):
        (observation (n, 19) float32, reward (n,), terminated (n,), reason per member ("" while running),
        reward terms); ``speed_before`` (n,) the face-centre speeds before the step (the shaping's)."""
        n = ph.n
        outs = finish_outputs(n)
        now = ph.club.club_speed() if self.shaping_weight else _NO_SPEED
        _finish(*self.finish_args(ph, _per_member(now, n), _per_member(speed_before, n), outs))
        reward, done, code, terms, obs, _ = outs
        return obs, reward, done, REASONS[code], dict(zip(TERMS, terms.T))

    def finish_args(self, ph: SwingRobotPhysics, speed_now, speed_before, outs) -> tuple:
        """``_finish``'s arguments: the physics' state (views of its arrays, so the same tuple serves every
        step), the face-centre speeds (n,) after and before the step, the task's numbers and ``outs``
        (``finish_outputs``)."""
        c = ph.club
        S, r, _ = ph.model.strain_map()
        reward, done, code, terms, obs, loads = outs
        return (ph.strike, c.face_center(), c.face_velocity(), c.status, c.q, S, r, self.limits, ph.struck, ph.measured,
                ph.time, speed_now, speed_before, self.params, ph.joints.state, ph.roll, ph.roll_rate, c.qd,
                ph.model.tip_maps()[0], _OBS_SCALE, reward, done, code, terms, obs, loads)


#: where ``SwingTask.finish_args`` holds the face-centre velocity, the running status and the speed buffers
FINISH_VEL, FINISH_STATUS, FINISH_SPEED_NOW, FINISH_SPEED_BEFORE = 2, 3, 11, 12


def finish_outputs(n: int) -> tuple:
    """``_finish``'s output buffers for n members: reward (n,), terminated (n,), reason code (n,), terms
    (n, len(TERMS)), observation (n, 19) float32, shaft loads (2, n)."""
    return (np.empty(n), np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.int64), np.empty((n, len(TERMS))),
            np.empty((n, len(OBSERVATION)), dtype=np.float32), np.empty((2, n)))


#: the reward terms, in the kernels' order
TERMS = ("reward_speed", "reward_face", "reward_path", "reward_attack", "reward_strike", "reward_miss",
         "reward_shaping")
#: how an episode ends, by the kernels' codes
REASONS = np.array(["", "strike", "diverged", "overspeed", "ground", "missed", "timeout", "overload"])
_OBS_SCALE = np.array([sc for _, sc in OBSERVATION])
_NO_SPEED = np.zeros(1)  # the speeds the shaping would use, when there is no shaping


def _per_member(x, n: int) -> np.ndarray:
    """``x`` as an (n,) float array (a view when it is one already, else broadcast)."""
    x = np.asarray(x, dtype=float)
    return x if x.shape == (n,) else np.broadcast_to(x, (n,))
_MAX_TIP_SINE = np.sin(np.radians(MAX_TIP_SLOPE_DEG))
_M = {k: i for i, k in enumerate(METRICS)}
_SPEED, _FACE, _PATH, _ATTACK, _TOE, _HIGH = (_M["club_speed_mps"], _M["face_angle_deg"], _M["club_path_deg"],
                                              _M["attack_angle_deg"], _M["impact_toe_offset_m"],
                                              _M["impact_high_offset_m"])


def _nz(x, fill=0.0):
    return fill if x != x else x  # NaN -> fill (numba-friendly)


def _strike_terms_py(m, p, out):
    """The five strike terms of one strike's metrics m (METRICS order) with task numbers p (``params``)."""
    v = p[3] * _nz(m[_SPEED]) / p[0]
    f_face = np.exp(-p[4] * abs(_nz(m[_FACE]) - p[1]))
    f_path = np.exp(-p[5] * abs(_nz(m[_PATH]) - p[2]))
    off = 1e3 * np.sqrt(_nz(m[_TOE]) ** 2 + _nz(m[_HIGH]) ** 2)
    f_off = np.exp(-p[6] * off)
    f_att = np.exp(-p[12] * abs(_nz(m[_ATTACK]) - p[11])) if p[10] > 0.5 else 1.0
    out[0] = v
    out[1] = v * (f_face - 1.0)
    out[2] = v * f_face * (f_path - 1.0)
    out[3] = v * f_face * f_path * (f_att - 1.0)
    out[4] = v * f_face * f_path * f_att * (f_off - 1.0)


def _observe_py(js, roll, roll_rate, q, qd, P2, face, vel, time, time_limit, scale, out):
    """The observation (OBSERVATION order) of every member into out (n, 19) float32: each quantity over
    its scale, non-finite as 0, clipped to +-OBS_LIMIT."""
    n, m = q.shape
    raw = np.empty(len(scale))
    for i in range(n):
        beta = js[i, 1] - js[i, 0]
        raw[0], raw[1], raw[2], raw[3] = np.sin(js[i, 0]), np.cos(js[i, 0]), np.sin(beta), np.cos(beta)
        raw[4], raw[5], raw[6], raw[7] = roll[i], js[i, 2], js[i, 3], roll_rate[i]
        for a in range(2):
            t0, t1 = 0.0, 0.0
            for j in range(m):
                t0 += P2[a, j] * q[i, j]
                t1 += P2[a, j] * qd[i, j]
            raw[8 + a], raw[10 + a] = t0, t1
        for a in range(3):
            raw[12 + a], raw[15 + a] = face[i, a], vel[i, a]
        raw[18] = time[i] / time_limit
        for k in range(len(scale)):
            x = raw[k] / scale[k]
            x = x if np.isfinite(x) else 0.0
            out[i, k] = min(OBS_LIMIT, max(-OBS_LIMIT, x))


def _outcome_py(strike, face, vel, status, over, struck_any, measured, time, speed_now, speed_before, p, reward,
                done, code, terms):
    """Reward, end and its reason code (REASONS) and the terms (TERMS) of every member (see
    ``SwingTask``): a strike (measured, below MAX_SPEED) earns the strike terms; an overloaded shaft
    (``over`` (n,) > 1: its strain over the break strain or its tip slope over MAX_TIP_SLOPE_DEG), a
    divergence, an overspeed or a timeout while hovering costs the whole miss penalty; the ground, a
    miss past the ball or a crossing outside the window cost half of it within a graze of the ball,
    all of it MISS_SCALE away."""
    n = len(time)
    st = np.empty(5)
    for i in range(n):
        for k in range(terms.shape[1]):
            terms[i, k] = 0.0
        measured_strike = struck_any[i] and measured[i]
        spd = strike[i, _SPEED]
        overspeed = measured_strike and not (spd <= MAX_SPEED)  # NaN counts as an overspeed
        struck = measured_strike and not overspeed
        overload = over[i] > 1.0 and not struck
        diverged = status[i] == DIVERGED and not overload
        ground = face[i, 2] < GROUND_Z
        missed = face[i, 0] > PAST_BALL_X and face[i, 2] < MISS_HEIGHT and vel[i, 0] > 0 and not struck_any[i]
        wide = measured[i] and not struck_any[i]
        if struck:
            _strike_terms(strike[i], p, st)
            for k in range(5):
                terms[i, k] = st[k]
        timeout = time[i] >= p[9] - 1e-9
        fail = (not struck) and (overload or diverged or ground or missed or wide or overspeed or timeout)
        if missed or wide:
            dist = np.sqrt(face[i, 1] ** 2 + face[i, 2] ** 2)
        else:
            dist = np.sqrt(face[i, 0] ** 2 + face[i, 1] ** 2 + face[i, 2] ** 2)
        graded = 0.5 + 0.5 * min(1.0, _nz(dist, MISS_SCALE) / MISS_SCALE)
        full = overload or diverged or overspeed or (timeout and not (ground or missed or wide))
        if fail:
            terms[i, 5] = -p[7] * (1.0 if full else graded)
        if p[8] != 0.0:
            # potential-based (Ng et al. 1999): phi = the face-centre speed over the target, 0 at the end, so
            # the shaping sums to -phi(start) ~ 0 over an episode and leaves the best policy as it was
            after = 0.0 if (struck or fail) else _nz(speed_now[i])
            terms[i, 6] = p[8] * (after - _nz(speed_before[i])) / p[0]
        total = 0.0
        for k in range(terms.shape[1]):
            total += terms[i, k]
        reward[i] = total
        done[i] = struck or fail
        code[i] = (1 if struck else 7 if overload else 2 if diverged else 3 if overspeed else 4 if ground
                   else 5 if (missed or wide) else 6 if timeout else 0)


def _finish_py(strike, face, vel, status, q, S, r, limits, struck_any, measured, time, speed_now, speed_before, p,
               js, roll, roll_rate, qd, P2, scale, reward, done, code, terms, obs, loads):
    """What ``SwingTask.finish`` computes after a step, in one compiled call: the shaft's loads
    (``limits`` = (break strain, largest tip sine); no check with a break strain of 0), each member's
    overload (the larger ratio, NaN if either is), ``_outcome`` and ``_observe``."""
    n = q.shape[0]
    over = np.zeros(n)
    if limits[0] > 0.0:
        shaft_loads_kernel(q, S, r, loads)
        for i in range(n):
            a, b = loads[0, i] / limits[0], loads[1, i] / limits[1]
            over[i] = np.nan if (a != a or b != b) else (a if a >= b else b)  # as np.maximum
    _outcome(strike, face, vel, status, over, struck_any, measured, time, speed_now, speed_before, p, reward, done,
             code, terms)
    _observe(js, roll, roll_rate, q, qd, P2, face, vel, time, p[9], scale, obs)


def _commands_py(a, scales, acceleration, out):
    """``joint_commands`` of actions a (n, 3) into out (n, 3)."""
    for i in range(a.shape[0]):
        for k in range(3):
            x = a[i, k]
            x = min(1.0, max(-1.0, x)) if np.isfinite(x) else 0.0
            if acceleration or k > 0:
                out[i, k] = scales[k] * x
            else:
                out[i, k] = scales[0] * (1.0 + 2.0 * x) / 3.0


try:
    from golf_env.jit import numba as _nb

    _nz = _nb.njit(cache=True, inline="always")(_nz)
    _strike_terms = _nb.njit(cache=True)(_strike_terms_py)
    _observe = _nb.njit(cache=True)(_observe_py)
    _outcome = _nb.njit(cache=True)(_outcome_py)
    _commands = _nb.njit(cache=True)(_commands_py)
    _finish = _nb.njit(cache=True)(_finish_py)
except ImportError:  # pragma: no cover
    _strike_terms, _observe, _outcome, _commands = _strike_terms_py, _observe_py, _outcome_py, _commands_py
    _finish = _finish_py


def _speeds(vel, out):
    """The speeds (n,) of the velocities vel (n, 3) into out."""
    for i in range(out.shape[0]):
        out[i] = np.sqrt(vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1] + vel[i, 2] * vel[i, 2])


#: ``_env_step``'s results: done; a strike to measure; nothing done (an action entry is not finite, or a
#: running member is in its first interval)
STEP_DONE, STEP_MEASURE, STEP_NOT_TAKEN = 0, 1, 2


def _env_step_py(st, action) -> int:
    """A step in torque mode past the episode's first interval as one compiled call (``StepState`` st,
    actions (n, 3)): the commands (``_commands``), the physics' interval (``robot_interval`` on
    ``st.interval``, its torque, roll-rate and running-member buffers filled) and the face-centre
    speeds before and after it (``st.finish``'s speed buffers); then, unless a strike is to be
    measured (STEP_MEASURE: the caller measures it, ``SwingRobotPhysics.measure_done``, and calls
    ``_finish`` on ``st.finish`` itself), the outcome and the observation (``_finish``; STEP_DONE).
    STEP_NOT_TAKEN, with nothing changed, for a non-finite action entry or a running member in its first
    interval (the caller takes the step's other path)."""
    cmd = st.commands
    interval, fin = st.interval, st.finish
    tau, w1, live, count = interval[INTERVAL_TAU], interval[INTERVAL_W1], interval[INTERVAL_LIVE], \
        interval[INTERVAL_COUNT]
    status, vel = fin[FINISH_STATUS], fin[FINISH_VEL]
    for i in range(action.shape[0]):
        if status[i] == 0 and count[i] == 0:
            return STEP_NOT_TAKEN
        for k in range(3):
            if not np.isfinite(action[i, k]):
                return STEP_NOT_TAKEN
    _commands(action, st.scales, False, cmd)
    for i in range(cmd.shape[0]):
        tau[i, 0] = cmd[i, 0]
        tau[i, 1] = cmd[i, 1]
        w1[i] = cmd[i, 2]
        live[i] = status[i] == 0
    _speeds(vel, fin[FINISH_SPEED_BEFORE])
    measure = robot_interval(*interval)
    _speeds(vel, fin[FINISH_SPEED_NOW])
    if measure:
        return STEP_MEASURE
    _finish(*fin)
    return STEP_DONE


try:
    from numba.core import types as _nbt
    from numba.experimental import structref as _structref

    @_structref.register
    class _StepType(_nbt.StructRef):
        def preprocess_fields(self, fields):
            return tuple((name, _nbt.unliteral(t)) for name, t in fields)

    class StepState(_structref.StructRefProxy):
        """The compiled step's arguments as one object (a numba structref: a call passes one argument,
        where its two tuples' ~75 arrays took ~7 us to unbox): ``interval``
        (``SwingRobotPhysics.interval_args``), ``finish`` (``SwingTask.finish_args``), the commands buffer
        (n, 3) and the action scales (3,) (``joint_commands``)."""

    _structref.define_proxy(StepState, _StepType, ["interval", "finish", "commands", "scales"])

    @_nb.njit(cache=True)
    def _step_state(interval, fin, commands, scales):
        """A ``StepState`` (made in a cached compiled function: the proxy's own constructor is compiled anew
        in every process, ~2 s for these tuples)."""
        return StepState(interval, fin, commands, scales)

    _speeds = _nb.njit(cache=True)(_speeds)
    _env_step = _nb.njit(cache=True)(_env_step_py)
except ImportError:  # pragma: no cover
    _step_state = _env_step = None


#: how much slower than real time a video of the frames plays: a frame per control step, played at
#: ``render_fps`` frames/s (a 0.3 s downswing takes 3 s on screen; in real time it would be a blur)
SLOW_MOTION = 10.0


def render_fps(ctrl_dt: float) -> int:
    """The ``metadata["render_fps"]`` of a control step of ``ctrl_dt`` s: :data:`SLOW_MOTION` times
    slower than real time (50 frames/s at the default 2 ms; Gymnasium's ``RecordVideo`` plays at it)."""
    return max(1, int(round(1.0 / (ctrl_dt * SLOW_MOTION))))


def joint_commands(action, scales, action_mode: str = "torque") -> np.ndarray:
    """The physics' inputs (n, 3) of actions (n, 3) in [-1, 1] (clipped; the environments refuse a
    non-finite entry before, ``checks.checked_action``).
    ``"torque"``: (hub torque, wrist torque, roll rate) with hub = hub_max (1 + 2 a0) / 3, from -1/3
    (braking) to 1 of ``hub_max``, so the zero action already drives the arm down; wrist = wrist_max a1;
    roll rate = roll_max a2. ``"acceleration"``: the arm's, wrist's and roll's angular accelerations,
    each its maximum times the action."""
    a = np.ascontiguousarray(action, dtype=float).reshape(-1, 3)
    out = np.empty_like(a)
    _commands(a, np.asarray(scales, dtype=float), action_mode == "acceleration", out)
    return out




def joint_actions(hub, wrist, roll_rate, scales) -> np.ndarray:
    """The actions (..., 3) that command these hub and wrist torques (N m) and roll rate (rad/s): the
    inverse of ``joint_commands`` (before its clipping)."""
    return np.stack(np.broadcast_arrays((3.0 * np.asarray(hub, dtype=float) / scales[0] - 1.0) / 2.0,
                                        np.asarray(wrist, dtype=float) / scales[1],
                                        np.asarray(roll_rate, dtype=float) / scales[2]), axis=-1)


def _arguments(club, profile, sim_dt, ctrl_dt, target_speed_mph, target_face_deg, target_path_deg, speed_weight,
               face_weight, path_weight, strike_weight, miss_penalty, shaping_weight, time_limit, hub_torque_max,
               wrist_torque_max, roll_rate_max, reset_noise_scale, action_mode="torque",
               acceleration_max=ACCELERATION_MAX, head_model=DEFAULT_HEAD, break_strain=BREAK_STRAIN,
               integrator=DEFAULT_INTEGRATOR):
    """The common construction of both env classes: (club, robot, task, action scales, noise, the club
    model's options); the robot is calibrated with the club's own step and integrator."""
    check_integrator(integrator)
    if head_model not in HEAD_MODELS:
        raise gym.error.Error(f"head_model must be one of {list(HEAD_MODELS)}, got {head_model!r}")
    if break_strain is not None and not (isinstance(break_strain, (int, float)) and 0.0 < break_strain < 0.1):
        raise gym.error.Error(f"break_strain must be None or a strain in (0, 0.1), got {break_strain!r}")
    spec = load_club(club)
    prof = load_profile(profile)
    if prof.style != "passive-wrist":
        raise gym.error.Error(f"RobotSwing drives a passive-wrist robot; profile {prof.name!r} is {prof.style}")
    spec = prof.mounted(spec)
    cal = prof.calibrate(spec, dt=sim_dt, integrator=integrator)
    robot = prof.robot(spec, cal.scale, cal.placement, cal.attack_input_deg)
    drive = robot.drive
    target = (target_speed_mph * MPH) if target_speed_mph else prof.target_speed
    task = SwingTask(target_speed=target, target_face_deg=target_face_deg, target_path_deg=target_path_deg,
                     speed_weight=speed_weight, face_weight=face_weight, path_weight=path_weight,
                     strike_weight=strike_weight, miss_penalty=miss_penalty, shaping_weight=shaping_weight,
                     time_limit=time_limit, break_strain=break_strain)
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
    return spec, robot, task, scales, float(reset_noise_scale), ModelOptions(**HEAD_MODELS[head_model])


_DOC_ARGS = """
    | Parameter | Type | Default | Description |
    |---|---|---|---|
    | `club` | str | `"driver-S"` | catalogue name or club YAML |
    | `profile` | str | `"iron-byron"` | passive-wrist robot profile: its rig, pendulum and calibrated placement |
    | `sim_dt` | float | `2e-3` | the club's integrator step (s; `ENV_SIM_DT`: one step per control step; v3: 1 ms) |
    | `ctrl_dt` | float | `2e-3` | the control interval (s), a multiple of `sim_dt` (250-1000 Hz) |
    | `integrator` | str | `"etdrk4"` | the club's integrator (`golf_env.dynamics.integrator`): `"etdrk4"` (exponential RK4, each mode's oscillator exact), or `"rk4"` (classic RK4, as v2 and older: it needs `sim_dt=1e-3`, and a 2 ms step is refused as unstable for the club's top mode) |
    | `target_speed_mph` | float | the profile's | club speed the reward is relative to |
    | `target_face_deg`, `target_path_deg` | float | `0.0` | face angle and club path the reward wants |
    | `speed_weight` | float | `1.0` | the strike's reward per club speed over the target |
    | `face_weight`, `path_weight`, `strike_weight` | float | `0.03, 0.03, 0.03` | penalty factors exp(-w error): per deg of face and path, per mm off the face centre (5 deg or 5 mm: x0.86) |
    | `miss_penalty` | float | `1.0` | reward of a swing that ends without a strike |
    | `shaping_weight` | float | `0.0` | potential-based shaping: the face-centre speed gained per step (over the target), 0 at the end |
    | `time_limit` | float | `0.6` | seconds from the top without a strike before the episode terminates as a failure (`info["failure"] == "timeout"`, the miss penalty) |
    | `hub_torque_max`, `wrist_torque_max` | float | 1.5x the drive's hub, 3x its wrist | N m at action +-1 |
    | `roll_rate_max` | float | `40.0` | forearm roll rate (rad/s) at action +-1 |
    | `reset_noise_scale` | float | `0.01` | uniform noise (rad, rad/s) on the top pose |
    | `action_mode` | str | `"torque"` | `"torque"` (hub and wrist torques, roll rate) or `"acceleration"` (the arm's, wrist's and roll's angular accelerations: ideal servos) |
    | `acceleration_max` | tuple | `(400, 1500, 1000)` | rad/s^2 (arm, wrist, roll) at action +-1 in `"acceleration"` mode |
    | `break_strain` | float | `0.008` | the shaft's break strain (`None`: unchecked, as v1): the episode ends as `"overload"` beyond it or with the tip past 40 deg |
    | `head_model` | str | `"exact"` | the club model's head (`golf-env simulate --inertia`): `"exact"`, or `"first-order"` (linear in the deflections: 1.4-1.7x the steps/s of one env, 1.4-2.5x vectorised, 1.0-1.3x PPO's, `benchmarks/bench_env.py`; face angle up to ~1 deg off on soft shafts) |
    | `render_mode` | str | `None` | `"rgb_array"` (headless frames, VTK) or `"human"` (live meshcat on 127.0.0.1) |
    | `width`, `height`, `camera` | int, int, str | `480, 360, "down-the-line"` | `rgb_array` frames; camera `"down-the-line"` or `"face-on"` |
    | `render_exaggerate` | float | `1.0` | magnify the club's deformation in the drawing |
"""


class RobotSwingEnv(gym.Env, EzPickle):
    """A swing robot driven from the top of the backswing by a policy.

    ## Description
    The passive-wrist robot of a profile (hub, arm, wrist hinge, forearm roll) holds a flexible club
    (the package's Rayleigh-beam model). Each step holds the hub and wrist torques and ramps the roll
    rate over one control interval (`ctrl_dt`); the club is advanced `ctrl_dt / sim_dt` integrator steps on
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
    (6 cm below the ball's centre), past the ball without a strike, the shaft overloaded (`"overload"`:
    past its break strain or its tip past 40 deg), or (with `break_strain=None`, v1) a diverged club
    (`info["failure"]`; the observation stays finite).
    No strike within `time_limit` (0.6 s) is a failure of the task (`info["failure"] == "timeout"`,
    terminated with the penalty: a policy cannot score by doing nothing).
    ### Truncation
    `max_episode_steps` of the registration (400 control steps), a safety net beyond `time_limit`.

    ## Arguments
    """ + _DOC_ARGS + """
    ## Version History
    * v4: the club in one exponential RK4 step of 2 ms per control step (`sim_dt=2e-3`; v3: two of
      1 ms), the robot calibrated with it: ~1.6x the steps per second. The exact head's kept-inverse
      solves are refined twice (once before, which stopped converging in the robot's extremes: at 2 ms 8
      of 10,004 fuzzed episodes diverged; now none of 40,001). Scripted strikes move by < 0.01 deg and
      0.01 m/s against v3.
    * v3: the club integrated by exponential RK4 (`integrator="etdrk4"`) at `sim_dt` 1 ms, two steps per
      control step as before (v2 and older: classic RK4); the robot is calibrated with the club's own
      step and integrator. Impact metrics move by < 0.004 deg against v2 (v2's own step error).
    * v2: the shaft breaks: a bending strain past `break_strain` (`BREAK_STRAIN`, 0.8 %, graphite's) or
      the tip bent past `MAX_TIP_SLOPE_DEG` (40 deg, the model's valid range) ends the episode as a
      failure, `info["failure"] == "overload"`, with the whole miss penalty; v1 went on until the
      model diverged (24 % of random-action episodes).
    * v1: the exact head (`head_model="exact"`, the club model's default); the vector env's info as
      Gymnasium's vector convention has it (the strike's metrics nested under `impact`, every field
      masked), NEXT_STEP autoreset by default (`autoreset_mode=`).
    * v0: the first-order head (`head_model="first-order"`), kept as it was for policies trained on
      it (the shipped PPO); its vector env resets SAME_STEP by default.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": 50}

    def __init__(self, club: str = "driver-S", profile: str = "iron-byron", sim_dt: float = ENV_SIM_DT,
                 ctrl_dt: float = 2e-3,
                 target_speed_mph: float | None = None, target_face_deg: float = 0.0, target_path_deg: float = 0.0,
                 speed_weight: float = 1.0, face_weight: float = 0.03, path_weight: float = 0.03,
                 strike_weight: float = 0.03, miss_penalty: float = 1.0, shaping_weight: float = 0.0,
                 time_limit: float = 0.6, hub_torque_max: float | None = None, wrist_torque_max: float | None = None,
                 roll_rate_max: float = 40.0, reset_noise_scale: float = 0.01, action_mode: str = "torque",
                 acceleration_max=ACCELERATION_MAX, head_model: str = DEFAULT_HEAD, render_mode: str | None = None,
                 width: int = 480,
                 height: int = 360, camera: str = "down-the-line", render_exaggerate: float = 1.0,
                 break_strain: float | None = BREAK_STRAIN, integrator: str = DEFAULT_INTEGRATOR):
        EzPickle.__init__(self, club, profile, sim_dt, ctrl_dt, target_speed_mph, target_face_deg, target_path_deg,
                          speed_weight, face_weight, path_weight, strike_weight, miss_penalty, shaping_weight,
                          time_limit, hub_torque_max, wrist_torque_max, roll_rate_max, reset_noise_scale, action_mode,
                          acceleration_max, head_model, render_mode, width, height, camera, render_exaggerate,
                          break_strain, integrator)
        self._renderer = EnvRenderer(render_mode, width, height, camera, render_exaggerate)
        self.club, self.robot, self.task, self._scales, self._noise, options = _arguments(
            club, profile, sim_dt, ctrl_dt, target_speed_mph, target_face_deg, target_path_deg, speed_weight,
            face_weight, path_weight, strike_weight, miss_penalty, shaping_weight, time_limit, hub_torque_max,
            wrist_torque_max, roll_rate_max, reset_noise_scale, action_mode, acceleration_max, head_model,
            break_strain, integrator)
        self.action_mode = action_mode
        self.profile = str(profile)  # the robot profile (a name or a YAML) whose robot this env drives
        self.physics = SwingRobotPhysics(self.club, self.robot, 1, sim_dt, ctrl_dt, action_mode, options, integrator)
        self.dt = float(ctrl_dt)
        self.render_mode = render_mode
        self._new_episode = True
        self._ended = True  # reset() first
        self._compiled = None  # the compiled step's state (made on first use)
        self.metadata = {**self.metadata, "render_fps": render_fps(self.dt)}
        self.action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.observation_space = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (len(OBSERVATION),), np.float32)

    def reset(self, *, seed=None, options=None):
        check_options(options, (), "RobotSwing")
        super().reset(seed=seed)
        noise = self.np_random.uniform(-self._noise, self._noise, 4)
        self.physics.reset(joint_noise=noise[None])
        self._new_episode = True
        self._ended = False
        if self.render_mode == "human":
            self.render()
        return self.task.observation(self.physics)[0], {"time_s": 0.0}

    def render(self):
        """``rgb_array``: the robot's arm and the club now, (height, width, 3) uint8; ``human``: the live
        meshcat view."""
        frame = self._renderer.render(self.physics.club, 0, self._new_episode, hub=self.physics.rig.hub_in_world)
        self._new_episode = False
        return frame

    def close(self):
        self._renderer.close()

    def step(self, action):
        check_running(self._ended, "RobotSwing")
        ph = self.physics
        out = self._step_compiled(action) if _env_step is not None and ph.compiled_allowed() else None
        if out is not None:
            obs, reward, done, reason, terms, speed = out
        else:
            cmd = joint_commands(checked_action(action, (3,), "RobotSwing"), self._scales, self.action_mode)[0]
            before = ph.club.club_speed() if self.task.shaping_weight else _NO_SPEED  # only the shaping needs it
            ph.step(cmd[0:1], cmd[1:2], cmd[2:3])
            o, r, d, why, t = self.task.finish(ph, before)
            obs, reward, done, reason = o[0], float(r[0]), bool(d[0]), str(why[0])
            terms, speed = [float(v[0]) for v in t.values()], float(ph.club.club_speed()[0])
        info = {"time_s": float(ph.time[0]), "club_speed_mps": speed if speed == speed else 0.0,
                **dict(zip(TERMS, terms))}
        if reason == "strike":
            info["impact"] = dict(zip(METRICS, ph.strike[0].tolist()))
        elif reason:
            info["failure"] = reason
        if self.render_mode == "human":
            self.render()
        self._ended = done
        return obs, reward, done, False, info

    def _step_compiled(self, action):
        """``step`` as one compiled call (``_env_step``) on a ``StepState`` made on first use (again if the
        task was replaced): (observation, reward, terminated, reason, terms (TERMS order), club speed), or
        None when the call did not take the step (``STEP_NOT_TAKEN``: the other path does, and refuses a
        non-finite action)."""
        a = np.ascontiguousarray(action, dtype=float)  # (a strided view would compile another kernel)
        if a.shape != (3,):
            return None
        if self._compiled is None or self._compiled[0] is not self.task:
            ph = self.physics
            outs, speeds = finish_outputs(1), np.zeros(2)
            fin = self.task.finish_args(ph, speeds[0:1], speeds[1:2], outs)
            state = _step_state(ph.interval_args(), fin, np.empty((1, 3)), np.asarray(self._scales, dtype=float))
            self._compiled = (self.task, state, fin, outs, speeds)
        _, state, fin, outs, speeds = self._compiled
        taken = _env_step(state, a.reshape(1, 3))
        if taken == STEP_NOT_TAKEN:
            return None
        if taken == STEP_MEASURE:
            self.physics.measure_done()
            _finish(*fin)
        reward, done, code, terms, obs, _ = outs
        return obs[0].copy(), float(reward[0]), bool(done[0]), str(REASONS[code[0]]), terms[0].tolist(), \
            float(speeds[0])


def _put(info: dict, key: str, values, mask, n: int) -> None:
    """Members ``mask`` of ``values`` into ``info[key]`` with its ``_key`` mask, as Gymnasium's
    ``VectorEnv._add_info`` batches a scalar every member's info may hold: float64 for numbers (zeros
    where absent), an object array for strings (None where absent)."""
    if not np.any(mask):
        return
    values = np.asarray(values)
    if key not in info:
        info[key] = np.full(n, None, dtype=object) if values.dtype.kind in "OUS" else np.zeros(n, dtype=np.float64)
        info["_" + key] = np.zeros(n, dtype=bool)
    info[key][mask] = values[mask]
    info["_" + key] = info["_" + key] | mask


def _put_nested(info: dict, key: str, fields: dict, mask, n: int) -> None:
    """``fields`` (name -> (n,) values) of members ``mask`` nested under ``info[key]`` with the ``_key``
    mask, as ``_add_info`` nests a dict in a member's info."""
    if not np.any(mask):
        return
    sub = info.setdefault(key, {})
    for k, v in fields.items():
        _put(sub, k, v, mask, n)
    info["_" + key] = info.get("_" + key, np.zeros(n, dtype=bool)) | mask


class RobotSwingVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` RobotSwing robots stepped as one batch (one ``SwingRobotPhysics`` of n members),
    the vector entry point of ``golf_env/RobotSwing-v4`` (``gym.make_vec``).

    Autoreset as Gymnasium defines it (``autoreset_mode``, in ``metadata["autoreset_mode"]``):
    ``NEXT_STEP`` (Gymnasium's default) returns a finished member's last observation, and on the next
    step resets it (its action ignored; reward 0, not terminated, not truncated, the reset's info);
    ``SAME_STEP`` (what the SB3 adapter needs) resets it at once, returning its first observation of
    the next episode, with the last one in ``info["final_obs"]`` and its info in ``info["final_info"]``
    (masks ``_final_obs`` / ``_final_info``). ``info`` is exactly what a ``SyncVectorEnv`` of single
    RobotSwing envs in the same mode gives: every field a (num_envs,) array with its ``_field`` mask,
    the strike's metrics nested under ``impact`` as the single env nests them. It truncates a member
    after ``max_episode_steps`` (default ``time_limit / ctrl_dt + 100``, beyond the task's own time
    limit, as the registration's TimeLimit). The other keyword arguments are ``RobotSwingEnv``'s.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50,
                "autoreset_mode": gym.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, max_episode_steps: int | None = None,
                 autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP, **kwargs):
        modes = (gym.vector.AutoresetMode.NEXT_STEP, gym.vector.AutoresetMode.SAME_STEP)
        try:
            autoreset_mode = gym.vector.AutoresetMode(autoreset_mode)
        except ValueError:
            raise gym.error.Error(f"autoreset_mode {autoreset_mode!r}: expected one of {[m.value for m in modes]}") from None
        if autoreset_mode == gym.vector.AutoresetMode.DISABLED:
            raise gym.error.Error("autoreset_mode DISABLED is not supported: members reset themselves (NEXT_STEP or "
                                  "SAME_STEP)")
        render_mode = kwargs.pop("render_mode", None)
        if render_mode not in (None, "rgb_array"):
            raise gym.error.Error(f"render_mode {render_mode!r}: the vector RobotSwing renders 'rgb_array' (a frame "
                                  "per member); for 'human' make a single RobotSwing-v4")
        render_keys = ("width", "height", "camera", "render_exaggerate")
        render_args = {k: kwargs.pop(k) for k in render_keys if k in kwargs}
        defaults = {k: p.default for k, p in inspect.signature(RobotSwingEnv.__init__).parameters.items()
                    if k not in ("self", "render_mode", *render_keys)}  # RobotSwingEnv's keywords, with its defaults
        unknown = set(kwargs) - set(defaults)
        if unknown:
            raise TypeError(f"unknown keyword arguments {sorted(unknown)}")
        args = {**defaults, **kwargs}
        self._kwargs = dict(num_envs=num_envs, max_episode_steps=max_episode_steps, autoreset_mode=autoreset_mode,
                            render_mode=render_mode, **render_args, **kwargs)
        self.autoreset_mode = autoreset_mode
        sig = inspect.signature(RobotSwingEnv.__init__).parameters
        self._renderer = EnvRenderer(render_mode, *(render_args.get(k, sig[k].default) for k in render_keys),
                                     trail=False)  # one renderer draws every member
        self.club, self.robot, self.task, self._scales, self._noise, options = _arguments(**args)
        self.num_envs = int(num_envs)
        self.action_mode = args["action_mode"]
        self.physics = SwingRobotPhysics(self.club, self.robot, self.num_envs, args["sim_dt"], args["ctrl_dt"],
                                         self.action_mode, options, args["integrator"])
        self.dt = float(args["ctrl_dt"])
        self.max_episode_steps = (int(max_episode_steps) if max_episode_steps is not None
                                  else int(round(args["time_limit"] / self.dt)) + 100)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": render_fps(self.dt), "autoreset_mode": autoreset_mode}
        self.single_action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.single_observation_space = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (len(OBSERVATION),), np.float32)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)  # NEXT_STEP: members that reset on the next step
        self._rngs = None

    def __getstate__(self):
        return self._kwargs

    def render(self):
        """``rgb_array``: a tuple of every member's frame now ((height, width, 3) uint8 each)."""
        if self.render_mode is None:
            return None
        hub = self.physics.rig.hub_in_world
        return tuple(self._renderer.render(self.physics.club, i, hub=hub) for i in range(self.num_envs))

    def close_extras(self, **kwargs):
        self._renderer.close()

    def __setstate__(self, state):
        self.__init__(**state)

    def reset(self, *, seed=None, options=None):
        """All members to a new episode. ``seed`` s seeds member i's generator with s + i (as N single
        environments reset with seeds s, s + 1, ... draw the same start states)."""
        check_options(options, (), "RobotSwing vector env")
        super().reset(seed=seed)
        if seed is not None or self._rngs is None:
            base = seed if seed is not None else int(self.np_random.integers(2**31))
            self._rngs = [gym.utils.seeding.np_random(int(base) + i)[0] for i in range(self.num_envs)]
        self._reset_members(np.ones(self.num_envs, dtype=bool))
        self._autoreset[:] = False
        return self.task.observation(self.physics), self._reset_info(np.ones(self.num_envs, dtype=bool), {})

    def _reset_info(self, mask, info: dict) -> dict:
        """The single env's reset info ({"time_s": 0.0}) of members ``mask`` into ``info``."""
        _put(info, "time_s", np.zeros(self.num_envs), mask, self.num_envs)
        return info

    def _reset_members(self, mask) -> None:
        noise = np.zeros((self.num_envs, 4))
        for i in np.nonzero(mask)[0]:
            noise[i] = self._rngs[i].uniform(-self._noise, self._noise, 4)
        self.physics.reset(mask, joint_noise=noise)
        self._steps[mask] = 0

    def step(self, actions):
        n = self.num_envs
        check_running(self._rngs is None, "RobotSwing vector env")
        a = joint_commands(checked_action(actions, (n, 3), "RobotSwing vector env"), self._scales, self.action_mode)
        ph = self.physics
        before = ph.club.club_speed().copy()
        ph.step(a[:, 0], a[:, 1], a[:, 2])
        self._steps += 1
        obs, reward, terminated, reason, terms = self.task.finish(ph, before)
        truncated = ~terminated & (self._steps >= self.max_episode_steps)
        struck = reason == "strike"
        fail = (reason != "") & ~struck
        stepped = np.ones(n, dtype=bool)
        if self.autoreset_mode == gym.vector.AutoresetMode.NEXT_STEP and np.any(self._autoreset):
            # the members that ended on the last step reset now, their actions ignored
            stepped = ~self._autoreset
            self._reset_members(self._autoreset)
            obs = np.where(stepped[:, None], obs, self.task.observation(ph)).astype(np.float32)
            reward = np.where(stepped, reward, 0.0)
            terminated, truncated = terminated & stepped, truncated & stepped
        strike = {k: ph.strike[:, i] for i, k in enumerate(METRICS)}
        step = {"time_s": ph.time.copy(), "club_speed_mps": np.nan_to_num(ph.club.club_speed()), **terms}

        def step_info(info, mask):  # the single env's step info of members ``mask``
            for k, v in step.items():
                _put(info, k, v, mask, n)
            _put_nested(info, "impact", strike, mask & struck, n)
            _put(info, "failure", reason, mask & fail, n)
            return info

        done = terminated | truncated
        info = {}
        if self.autoreset_mode == gym.vector.AutoresetMode.SAME_STEP and np.any(done):
            final_obs = np.full(n, None, dtype=object)
            for i in np.nonzero(done)[0]:
                final_obs[i] = obs[i].copy()
            info = {"final_obs": final_obs, "_final_obs": done.copy(), "final_info": step_info({}, done),
                    "_final_info": done.copy()}
            self._reset_members(done)
            obs = np.where(done[:, None], self.task.observation(ph), obs).astype(np.float32)
            step_info(info, ~done)
            self._reset_info(done, info)
        else:
            step_info(info, stepped)
            self._reset_info(~stepped, info)
            self._autoreset = done
        return obs, reward.astype(np.float64), terminated, truncated, info


def vector_v0(num_envs: int = 1, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP, **kwargs) -> RobotSwingVectorEnv:
    """The vector entry point of ``golf_env/RobotSwing-v0``: same-step autoreset by default, as v0 had."""
    return RobotSwingVectorEnv(num_envs, autoreset_mode=autoreset_mode, **kwargs)
