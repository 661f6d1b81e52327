"""The physics of the swing-robot environments (dm_control's Physics): n swing robots, each holding a
flexible club, advanced one control interval at a time. It knows joints, clubs and strikes; it knows
no reward.

* The **robot**: the passive-wrist robot of a profile (``golf_env.robots``), its rig placed as the
  profile's calibration places it (the ball meets the face centre when the robot swings the
  profile's way). A swing starts from rest at the top; the club is set in quasi-static equilibrium
  under gravity at reset and again under the frame's acceleration when the first action is applied,
  the start ``golf_env.simulate`` uses. Its arm and wrist are the rigid double pendulum stepped with hub and wrist torques
  (``PendulumJoints``, RK4 at half the club's step); the forearm roll about the shaft follows a commanded rate,
  ramped linearly over each interval (its angle quadratic, the rate continuous).
* The **club**: a ``ClubPhysics`` batch stepped on the rig's forward kinematics at the integrator's stage
  times of each interval, with the streaming impact detector armed.
* The **strike**: when a member's face centre crosses the ball's plane, the physics finishes the
  two steps after it and measures the strike exactly as ``golf_env.impact`` does a simulated swing
  (the bracketing states, Newton on the continuous solution with the grip motion interpolated from
  the joints' samples: quintic in the arm and club angles, exact in the roll).
"""

from __future__ import annotations

import numpy as np

from golf_env.constants import BALL_RADIUS
from golf_env.dynamics import ClubPhysics
from golf_env.dynamics.drive import FRAME
from golf_env.dynamics.integrator import DI_CROSS, integrate_serial
from golf_env.dynamics.physics import (DEFAULT_INTEGRATOR, DIVERGED, STEPPER_DONE, STEPPER_FACE, STOPPED,
                                      thread_pool)
from golf_env.impact import HEAD_STATE, METRICS, polish_strikes
from golf_env.motion.robot import PendulumJoints, pendulum_advance, rig_joint_frames
from golf_env.motion.splines import cubic_hermite_root, quintic_hermite_state
from golf_env.robots.calibration import model_for

#: what an action sets: the joints' torques and the roll rate, or the three joints' accelerations
ACTION_MODES = ("torque", "acceleration")
#: the club's step in RobotSwing-v4 (s): one exponential RK4 step per 2 ms control step. With the exact
#: head's kept-inverse solves refined once, 8 of 10,004 fuzzed episodes (bang-bang corners of the action
#: space, the tip bent 28-40 deg) diverged at 2 ms: the refinement had stopped converging there (the same
#: episodes ran with a fresh inversion at every stage); refined twice (``exact_head.KEPT_REFINEMENTS``),
#: none of 40,001 did (``benchmarks/fuzz_robot_swing.py``, seeds 0-3)
ENV_SIM_DT = 2e-3
#: the club's step in the one-swing environments (ClubFitting-v2, SwingTuning-v2 on a recorded base):
#: exponential RK4 at 2 ms, the library's default when they were versioned (now 3 ms,
#: ``golf_env.dynamics.DEFAULT_DT``), kept so that their dynamics and ids stay as they are
STRIKE_SIM_DT = 2e-3
#: intervals of joint samples kept for the strike's exact grip motion
_KEEP = 3
#: face-centre nodes kept for the strike's bracket
_RING = 16
#: the buffers among ``SwingRobotPhysics.interval_args``: torques, roll-rate targets, running members
INTERVAL_TAU, INTERVAL_W1, INTERVAL_LIVE = 2, 10, 14
#: and the interval counters (n,)
INTERVAL_COUNT = 20


class SwingRobotPhysics:
    """n swing robots with flexible clubs (see the module docstring).

    Parameters
    ----------
    club : ClubSpec
    robot : SwingRobot
        The calibrated robot whose rig, pendulum parameters and top-of-backswing pose are used.
    n : int
    sim_dt : float
        The club's integrator step (s).
    ctrl_dt : float
        The control interval (s), a whole number of ``sim_dt``.
    action_mode, options : str, ModelOptions
        The actions' meaning (``ACTION_MODES``) and the club model's options.
    integrator : str
        The club's integrator (``ClubPhysics``).

    State (leading axis n): ``joints.state`` (arm angle, club angle, their rates; rad, rad/s),
    ``roll`` and ``roll_rate`` (rad, rad/s), ``time`` (s from the top), ``club`` (the ClubPhysics),
    ``struck`` (bool), ``strike`` (n, len(METRICS)) and ``head_state`` (n, HEAD_STATE) of the members
    that struck (NaN otherwise).
    """

    #: step in torque mode as one compiled call per range of members (``robot_interval``; the members starting
    #: an episode first get their club's start, ``_start_clubs``) (False: the kernels one by one from Python;
    #: the same numbers, tests/test_envs.py)
    compiled_step = True

    def __init__(self, club, robot, n: int = 1, sim_dt: float = ENV_SIM_DT, ctrl_dt: float = 2e-3,
                 action_mode: str = "torque", options=None, integrator: str = DEFAULT_INTEGRATOR):
        k = ctrl_dt / sim_dt
        if not (k >= 1 and abs(k - round(k)) < 1e-9):
            raise ValueError(f"ctrl_dt ({ctrl_dt} s) must be a whole number of sim_dt ({sim_dt} s)")
        self.k = int(round(k))
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
        self.action_mode = action_mode
        self.n, self.sim_dt, self.ctrl_dt = int(n), float(sim_dt), float(ctrl_dt)
        self.club_spec = club
        self.rig = robot.rig
        drive = robot.drive
        self.model = model_for(club, options)  # (options: the club model's ModelOptions, default its own)
        # the joints' RK4 at the club's half step (the stage spacing): 1 ms at v4's 2 ms step
        self.joints = PendulumJoints(club, self.rig.plane, self.rig.arm_length, arm_mass=drive.arm_mass,
                                     arm_inertia=drive.arm_inertia, n=self.n, substep=0.5 * self.sim_dt)
        self.top = np.array([drive.arm_top, drive.arm_top + drive.beta0, 0.0, 0.0])
        self.club = ClubPhysics(self.model, self.n, self.sim_dt, integrator=integrator)
        self.club.stop_after = 2
        n_s = 2 * self.k + 1
        self._stage = 0.5 * self.sim_dt * np.arange(n_s)
        self.roll = np.zeros(self.n)
        self.roll_rate = np.zeros(self.n)
        self.time = np.zeros(self.n)
        self.intervals = np.zeros(self.n, dtype=np.int64)
        # the last _KEEP intervals' joint samples: (n, _KEEP, samples, 3 joints, 3 = angle / rate / acc)
        self._track = np.zeros((self.n, _KEEP, n_s, 3, 3))
        self._track_t0 = np.zeros((self.n, _KEEP))
        self._face = np.zeros((self.n, _RING, 6))
        self.struck = np.zeros(self.n, dtype=bool)
        self.measured = np.zeros(self.n, dtype=bool)
        self.strike = np.full((self.n, len(METRICS)), np.nan)
        self.head_state = np.full((self.n, HEAD_STATE), np.nan)
        # the compiled step's buffers (torque mode): torques, roll-rate targets, joint samples, the club's
        # kernel arguments (made on first use)
        self._tau, self._w1, self._live = np.empty((self.n, 2)), np.empty(self.n), np.zeros(self.n, dtype=bool)
        self._ys, self._jacc = np.empty((self.n, n_s, 4)), np.empty((self.n, n_s, 2))
        self._intervals = {}  # robot_interval's arguments per range of members (made on first use)
        self._done = np.zeros(self.n, dtype=bool)

    # ---- reset / step ----------------------------------------------------------------------------
    def reset(self, mask=None, joint_noise=None) -> None:
        """Members ``mask`` (default all) at the top of the backswing, at rest (``joint_noise`` (n, 4)
        added to the joint state), the club in quasi-static equilibrium, time 0."""
        sel = np.ones(self.n, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        state = np.broadcast_to(self.top, (self.n, 4)).copy()
        if joint_noise is not None:
            state += joint_noise
        self.joints.reset(state, sel)
        self.roll[sel] = 0.0
        self.roll_rate[sel] = 0.0
        self.time[sel] = 0.0
        self.intervals[sel] = 0
        self._track_t0[sel] = np.inf  # no interval kept yet
        self.struck[sel] = False
        self.measured[sel] = False
        self.strike[sel] = np.nan
        self.head_state[sel] = np.nan
        ang = self.joints.state[:, :2]
        rate = self.joints.state[:, 2:]
        z = np.zeros((self.n, 1, 2))
        frames = self._frames(ang[:, None], rate[:, None], z, self.roll[:, None], self.roll_rate[:, None],
                              np.zeros((self.n, 1)))
        self.club.reset(frames, mask=sel, t0=np.zeros(self.n))
        face = np.concatenate([self.club.face_center(), self.club.face_velocity()], axis=1)
        self._face[sel, 0] = face[sel]

    def step(self, hub_torque, wrist_torque, roll_rate) -> None:
        """Advance every member one control interval: hub and wrist torques (n,) (N m) held, the roll
        rate ramped linearly from its present value to ``roll_rate`` (n,) (rad/s). With
        ``action_mode="acceleration"`` the three inputs are instead the arm's, the wrist's and the
        roll's angular accelerations (rad/s^2), held (ideal servos, ``PendulumJoints.step_accelerations``).
        Members that struck (and were measured), diverged or stopped stay where they are."""
        k, h = self.k, self.ctrl_dt
        live = self.club.status == 0
        if self.compiled_allowed():
            self.joints.torques(hub_torque, wrist_torque, self._tau)
            self._w1[:] = np.asarray(roll_rate, dtype=float).reshape(-1)
            self._live[:] = live
            first = live & (self.intervals == 0)
            if first.any():
                self._start_clubs(first)
            parts = self.club.member_slices()
            if len(parts) == 1:
                done = robot_interval(*self.interval_args())
            else:  # disjoint ranges of members on threads (the kernel releases the GIL)
                done = any(list(thread_pool().map(lambda m: robot_interval(*self.interval_args(m)), parts)))
            if done:
                self.measure_done()
            return
        if self.action_mode == "acceleration":
            ang, rate, acc = self.joints.step_accelerations(hub_torque, wrist_torque, h, 2 * k)
            roll_rate = self.roll_rate + h * np.asarray(roll_rate, dtype=float).reshape(-1)
        else:
            ang, rate, acc = self.joints.step(hub_torque, wrist_torque, h, 2 * k)
        w1 = np.empty(self.n)  # (broadcast over the members)
        w1[:] = np.asarray(roll_rate, dtype=float).reshape(-1)
        roll, wr, ar = _roll_ramp(self.roll, self.roll_rate, w1, self._stage, h)
        frames = self._frames(ang, rate, acc, roll, wr, ar)
        first = live & (self.intervals == 0)
        if first.any():
            # the club starts in quasi-static equilibrium under gravity and the frame's acceleration at
            # the first instant, as the core's simulate() starts a swing: the acceleration is known only
            # now, from the first action (at reset the robot was at rest)
            self.club.reset(frames, mask=first, t0=np.zeros(self.n))
        hist = self.club.step(frames, history="face")
        # keep the joint samples and the face nodes (for the strike), then move time on
        _keep_interval(live, ang, rate, acc, roll, wr, ar, hist.face, hist.n_done, k, self._track, self._track_t0,
                       self._face, self.intervals, self.time, self.roll, self.roll_rate, h)
        self._check_strikes()

    def compiled_allowed(self) -> bool:
        """Whether ``step`` takes the compiled interval (``robot_interval``: the same kernels in the same order
        as the Python path's calls one by one, so the same numbers): ``compiled_step`` and torque mode."""
        return self.compiled_step and self.action_mode == "torque"

    def _start_clubs(self, first) -> None:
        """The clubs of the members ``first`` (running, in their first interval) started in quasi-static
        equilibrium under the interval's first club frame (``step`` with the torques and roll-rate targets
        in their buffers), as the Python path does from the interval's frames: the joints' accelerations
        at its start (``pendulum_advance`` recording its start only), the roll ramp's first sample, the
        rig's frame."""
        idx = np.nonzero(first)[0]
        ys, acc = np.empty((idx.size, 1, 4)), np.empty((idx.size, 1, 2))
        pendulum_advance(self.joints.params, self.joints.state[idx], self._tau[idx], 0.0, 0, 1, ys, acc)
        roll, wr, ar = _roll_ramp(self.roll[idx], self.roll_rate[idx], self._w1[idx], self._stage[:1], self.ctrl_dt)
        frames = np.zeros((1, self.n, FRAME))  # (the others' rows are not read: only the members reset are)
        frames[:, idx] = self._frames(ys[:, :, 0:2], ys[:, :, 2:4], acc, roll, wr, ar)
        self.club.reset(frames, mask=first, t0=np.zeros(self.n))

    def interval_args(self, members: slice = slice(None)) -> tuple:
        """``robot_interval``'s arguments for ``members`` (a slice, default all; made on first use, the same
        arrays after, each per-member array a view; the club's settings, such as ``stop_after``, as they
        are then). Three are views of buffers a caller fills before each call: the hub and wrist torques
        (n, 2) at ``INTERVAL_TAU``, the roll-rate targets (n,) at ``INTERVAL_W1`` and the running members
        (n,) at ``INTERVAL_LIVE``. When a call returns True, ``measure_done``."""
        key = members.indices(self.n)[:2]
        if key not in self._intervals:
            k, h, m = self.k, self.ctrl_dt, members
            hs, per = self.joints.substeps(h, 2 * k)
            self._intervals[key] = (self.joints.params, self.joints.state[m], self._tau[m], hs, 2 * k * per, per,
                                    self._ys[m], self._jacc[m], self.roll[m], self.roll_rate[m], self._w1[m],
                                    self._stage, h, self.rig.kernel_args, self._live[m], self.club.stepper(k, m), k,
                                    self._track[m], self._track_t0[m], self._face[m], self.intervals[m], self.time[m],
                                    self.struck[m], self.measured[m], self._done[m])
        return self._intervals[key]

    def measure_done(self) -> None:
        """Measure the strikes the last ``robot_interval`` call flagged (it returned True)."""
        self._measure(self._done)

    def _check_strikes(self) -> None:
        """Measure the members whose strike is bracketed (two nodes integrated after the crossing)."""
        crossed = self.club.impact_node
        self.struck |= crossed >= 0
        done = self.struck & ~self.measured & ((self.club.status == STOPPED) | (self.club.node >= crossed + 2))
        if done.any():
            self._measure(done)

    # ---- the strike ------------------------------------------------------------------------------
    def _measure(self, which) -> None:
        """The strike report of the members ``which`` (their crossing is bracketed: two nodes after it
        have been integrated), computed for them alone."""
        c = self.club
        idx = np.nonzero(which)[0]
        k = idx.size
        cross = c.impact_node[idx]
        live = (cross >= 0) & (c.status[idx] != DIVERGED)
        nodes = np.maximum(cross, 1)[:, None] + np.arange(-1, 3)
        tb = np.ascontiguousarray(self.sim_dt * nodes)
        f0 = self._face[idx, np.maximum(cross, 0) % _RING]
        f1 = self._face[idx, (np.maximum(cross, 0) + 1) % _RING]
        t_root = np.zeros(k)
        for j in np.nonzero(live)[0]:
            u = cubic_hermite_root(f0[j, 0] + BALL_RADIUS, f0[j, 3] * self.sim_dt, f1[j, 0] + BALL_RADIUS,
                                   f1[j, 3] * self.sim_dt)
            t_root[j] = self.sim_dt * (cross[j] + u)
        grid = (tb, np.zeros(k), np.full(k, self.sim_dt), cross, c.node[idx] - 1)
        hit, out, head = polish_strikes(self.model, live, np.ascontiguousarray(c.bracket[idx]), grid, t_root,
                                        lambda ts: self._frames_at(ts, idx), np.zeros(k))
        self.measured[idx] = True
        self.strike[idx] = out
        self.head_state[idx] = head
        self.struck[idx[~hit]] = False  # crossed outside the window: no strike

    def _frames_at(self, ts, rows) -> np.ndarray:
        """Packed club frames (k, 24) of the members ``rows`` (k,) at their times ts (k,), from the kept joint
        samples."""
        t0 = self._track_t0[rows]  # (k, _KEEP)
        # the kept interval holding ts: the latest that starts at or before it
        start = np.where(t0 <= ts[:, None] + 1e-12, t0, -np.inf)
        slot = np.argmax(start, axis=1)
        tr = self._track[rows, slot]  # (k, samples, 3, 3)
        h = 0.5 * self.sim_dt
        r = np.arange(rows.size)
        x = (ts - t0[r, slot]) / h
        i = np.clip(np.floor(x).astype(np.int64), 0, tr.shape[1] - 2)
        s = (x - i)[:, None]
        a, b = tr[r, i], tr[r, i + 1]  # (k, 3 joints, 3)
        y, v, acc = quintic_hermite_state(a[..., 0], a[..., 1], a[..., 2], b[..., 0], b[..., 1], b[..., 2], h, s)
        # the roll is quadratic within an interval: its samples' linear rate is exact
        y[:, 2] = a[:, 2, 0] + a[:, 2, 1] * s[:, 0] * h + 0.5 * a[:, 2, 2] * (s[:, 0] * h) ** 2
        v[:, 2] = a[:, 2, 1] + a[:, 2, 2] * s[:, 0] * h
        acc[:, 2] = a[:, 2, 2]
        return self._frames(y[:, None, :2], v[:, None, :2], acc[:, None, :2], y[:, None, 2], v[:, None, 2],
                            acc[:, None, 2])[0]

    def _frames(self, ang, rate, acc, roll, wr, ar) -> np.ndarray:
        """Packed club frames (S, n, 24) of joint samples: angles / rates / accelerations (n, S, 2) of arm
        and club, roll (n, S) with its rate and acceleration (the rig's compiled forward kinematics)."""
        return self.rig.joint_frames(ang, rate, acc, roll, wr, ar)


def _roll_ramp_py(roll0, w0, w1, stage, h):
    """The forearm roll over an interval at the stage offsets ``stage`` (S,): its rate ramped linearly
    from w0 to w1 (n,) over h, so the angle is quadratic; (roll, rate, acceleration) (n, S) each."""
    n, S = roll0.size, stage.size
    roll, wr, ar = np.empty((n, S)), np.empty((n, S)), np.empty((n, S))
    for i in range(n):
        a = (w1[i] - w0[i]) / h
        for j in range(S):
            s = stage[j]
            roll[i, j] = roll0[i] + w0[i] * s + 0.5 * a * s * s
            wr[i, j] = w0[i] + a * s
            ar[i, j] = a
    return roll, wr, ar


def _keep_interval_py(live, ang, rate, acc, roll, wr, ar, face, n_done, k, track, track_t0, ring, intervals, time,
                      roll_now, roll_rate, h):
    """After an interval: keep its joint samples (for the strike's exact frames) and the face nodes it
    integrated (a member may stop inside it), and move the live members' roll, time and interval on."""
    n, S = roll.shape
    keep, rsz = track.shape[1], ring.shape[1]
    for i in range(n):
        slot = intervals[i] % keep
        for j in range(S):
            track[i, slot, j, 0, 0], track[i, slot, j, 0, 1], track[i, slot, j, 0, 2] = ang[i, j, 0], rate[i, j, 0], \
                acc[i, j, 0]
            track[i, slot, j, 1, 0], track[i, slot, j, 1, 1], track[i, slot, j, 1, 2] = ang[i, j, 1], rate[i, j, 1], \
                acc[i, j, 1]
            track[i, slot, j, 2, 0], track[i, slot, j, 2, 1], track[i, slot, j, 2, 2] = roll[i, j], wr[i, j], ar[i, j]
        track_t0[i, slot] = time[i]
        if live[i]:
            node0 = intervals[i] * k
            for j in range(1, k + 1):
                if j < n_done[i]:
                    for a in range(6):
                        ring[i, (node0 + j) % rsz, a] = face[i, j, a]
            roll_now[i] = roll[i, S - 1]
            roll_rate[i] = wr[i, S - 1]
            time[i] = time[i] + h
            intervals[i] = intervals[i] + 1


def robot_interval_py(jp, jstate, tau, hs, nsub, per, ys, jacc, roll, roll_rate, w1, stage, h, rig, live, club, k,
                       track, track_t0, ring, intervals, time, struck, measured, done):
    """One control interval of every member in torque mode, the kernels ``SwingRobotPhysics.step`` calls
    one by one: the joints (``pendulum_advance``: RK4 substeps of hs under the torques tau (n, 2)), the
    roll ramped to w1 (n,), the rig's frames into the club stepper's frame buffer (``club``:
    ``ClubPhysics.stepper``'s arguments), the club's k steps, the interval kept (``_keep_interval``), and
    ``_check_strikes``'s flags: ``struck`` |= crossed, ``done`` = the struck, unmeasured members stopped
    or two nodes past their crossing; returns whether any is done."""
    pendulum_advance(jp, jstate, tau, hs, nsub, per, ys, jacc)
    ro, wr, ar = _roll_ramp(roll, roll_rate, w1, stage, h)
    ang, rate = ys[:, :, 0:2], ys[:, :, 2:4]
    rig_joint_frames(*rig, ang, rate, jacc, ro, wr, ar, club[9])
    integrate_serial(*club)
    n_done, face = club[STEPPER_DONE], club[STEPPER_FACE]
    _keep_interval(live, ang, rate, jacc, ro, wr, ar, face, n_done, k, track, track_t0, ring, intervals, time, roll,
                   roll_rate, h)
    node, status, di = club[3], club[4], club[5]
    any_done = False
    for i in range(struck.shape[0]):
        cross = di[i, DI_CROSS]
        struck[i] = struck[i] or cross >= 0
        done[i] = struck[i] and not measured[i] and (status[i] == STOPPED or node[i] >= cross + 2)
        any_done = any_done or done[i]
    return any_done


try:
    from golf_env.jit import numba as _nb

    _roll_ramp = _nb.njit(cache=True)(_roll_ramp_py)
    _keep_interval = _nb.njit(cache=True)(_keep_interval_py)
    robot_interval = _nb.njit(cache=True, nogil=True)(robot_interval_py)
except ImportError:  # pragma: no cover
    _roll_ramp, _keep_interval, robot_interval = _roll_ramp_py, _keep_interval_py, robot_interval_py
