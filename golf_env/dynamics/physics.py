"""ClubPhysics: a stateful batch of flexible clubs for step-wise control (dm_control's ``Physics``).

The physics knows the club and its state; it knows nothing of rewards. Its input is the club
frame's kinematics at the integrator's stage times of each control interval, from any source (a robot rig's
forward kinematics, a recorded motion, a policy): a ``FrameKinematics`` of shape (n, 2k+1), or the
kernel's packed frames (2k+1, n, 24) (``golf_env.dynamics.drive.pack_frames``), the fast path.
Its outputs are named accessors on the members' current nodes, each a few microseconds, and a
per-member status instead of an exception:

    physics = ClubPhysics(model, n=8)                  # exponential RK4 at 3 ms (dt=, integrator=)
    physics.reset(kinematics_at_start)                 # quasi-static equilibrium, detector armed
    physics.step(kinematics_at_stage_times)            # k steps; a diverging member is flagged
    physics.start(kinematics_of_a_swing)               # reset + step of a whole swing, one kernel call
    physics.face_center(), physics.club_speed(), physics.status, physics.impact_node

``simulate`` is this object stepped once over a whole swing with its history kept.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from golf_env.constants import BALL_RADIUS, IMPACT_WINDOW
from golf_env.dynamics import integrator as ig
from golf_env.dynamics.exact_head import exact_pack
from golf_env.dynamics.drive import FRAME, N_COEFF, N_DRIVE, FrameKinematics, drives_of_frames, pack_frames
from golf_env.dynamics.model import ClubModel
from golf_env.dynamics.outputs import club_energies, grip_wrench, head_rotation, shaft_centreline
from golf_env.errors import ConfigError, SimulationError

#: the default integrator (``integrator.SCHEMES``) and its step (s)
DEFAULT_INTEGRATOR = ig.SCHEMES[0]
DEFAULT_DT = ig.DEFAULT_STEP[DEFAULT_INTEGRATOR]


#: a crossing slower than this (m/s) never stops a swing early (a waggle or a slow pass at address)
STRIKE_SPEED_MIN = 5.0
#: members of a masked reset per thread before the pool is used (each member runs as a lone club, ~5 us;
#: handing work to the pool costs ~50-100 us)
RESET_PER_THREAD = 16

RUNNING, DIVERGED, STOPPED = ig.RUNNING, ig.DIVERGED, ig.STOPPED
_EMPTY3 = np.zeros((0, 0, 0))
#: where ``ClubPhysics.stepper``'s face-track buffer and steps-done counts are among its arguments
STEPPER_FACE, STEPPER_DONE = -8, -7
_POOL = {}  # process id -> its pool (a forked child does not inherit its parent's threads)


def numba_threads() -> int:
    """numba's thread count now (``numba.set_num_threads``; 1 without numba)."""
    try:
        import numba
    except ImportError:  # pragma: no cover
        return 1
    return numba.get_num_threads()


def thread_pool():
    """The process's pool of worker threads for parallel batches (made on first use in each process, so a
    forked child gets its own: the parent's threads do not run there; sized to numba's largest thread
    count; idle, its threads end when the interpreter exits)."""
    pid = os.getpid()
    if pid not in _POOL:
        from concurrent.futures import ThreadPoolExecutor

        import numba

        _POOL.clear()
        _POOL[pid] = ThreadPoolExecutor(max_workers=numba.config.NUMBA_NUM_THREADS, thread_name_prefix="golf_env")
    return _POOL[pid]


@dataclass
class History:
    """Node outputs of one ``ClubPhysics.step`` (leading axes: member, node of the interval).

    Y (n, k+1, 2m) states [q, qd]; Ydd (n, k+1, m); drive (n, k+1, 15); face (n, k+1, 6) the
    face centre's position and velocity in W; n_done (n,) nodes completed (fewer when a member
    diverged or stopped).
    """

    Y: np.ndarray
    Ydd: np.ndarray
    drive: np.ndarray
    face: np.ndarray
    n_done: np.ndarray


class ClubPhysics:
    """n clubs of one model, advanced together with a fixed-step integrator (exponential RK4 by default).

    Parameters
    ----------
    model : ClubModel
    n : int
        Batch size.
    dt : float
        Step (s; default 3 ms, the default integrator's).
    integrator : str
        ``"etdrk4"`` (default: each mode's oscillator exact, the rest fourth order) or ``"rk4"`` (classic
        RK4, stable only while dt times the top mode's angular frequency stays below 2.83: a ConfigError
        says so otherwise); ``golf_env.dynamics.integrator``.
    ball_radius, window : float
        The impact rule's numbers (m) for the streaming detector.
    parallel : bool, optional
        Step ranges of whole chunks of lanes on as many threads as numba's thread count (a pool; the
        kernel releases the GIL; default: when n exceeds one chunk). Each chunk is integrated as in a
        serial run, so the numbers are the serial run's.

    State and outputs (all arrays with leading axis n; W frame, SI): ``q``, ``qd``, ``qdd``
    (modal), ``time`` (s), ``status`` (RUNNING / DIVERGED / STOPPED), ``impact_node`` (the node
    before the face centre's crossing of x = -R_b, or -1), ``bracket`` (n, 4, 3m) the states
    [q, qd, qdd] at the nodes impact_node - 1 .. impact_node + 2, and the accessors below.
    """

    def __init__(self, model: ClubModel, n: int = 1, dt: float = DEFAULT_DT, ball_radius: float = BALL_RADIUS,
                 window: float = IMPACT_WINDOW, parallel: bool | None = None, lanes: int = ig.LANES,
                 integrator: str = DEFAULT_INTEGRATOR):
        if n < 1:
            raise ValueError(f"ClubPhysics needs n >= 1 members, got {n}")
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        if integrator not in ig.SCHEMES:
            raise ValueError(f"integrator must be one of {', '.join(ig.SCHEMES)}, got {integrator!r}")
        w_top = float(np.sqrt(np.max(model.omega2)))
        if integrator == "rk4" and dt * w_top >= ig.RK4_LIMIT:
            raise ConfigError(f"classic RK4 is unstable at this step for the club's top mode ({w_top / (2 * np.pi):.0f} "
                              f"Hz: dt omega = {dt * w_top:.2f}, the bound 2.83): expected dt < {ig.RK4_LIMIT / w_top:.2e}"
                              f" s, or integrator 'etdrk4'", model.club.name, "dt")
        self.model, self.n, self.dt, self.integrator = model, int(n), float(dt), integrator
        self.ball_radius, self.window = float(ball_radius), float(window)
        self.lanes = int(lanes)
        self.parallel = (n > lanes) if parallel is None else bool(parallel)
        m = model.n_modes
        self._sys = model.derived("system_arrays", lambda: ig.system_arrays(model))
        head = model.club.head
        self.face_map = model.point_map(head.face_center)
        self.cg_map = model.point_map(head.cg)
        self._pm = self.face_map.arrays()
        self.y = np.zeros((n, 2 * m))
        self.ydd = np.zeros((n, m))
        self.node = np.zeros(n, dtype=np.int64)
        self.t0 = np.zeros(n)
        self.status = np.full(n, DIVERGED, dtype=np.int64)  # nothing runs before reset
        self._di = np.zeros((n, ig.N_DI), dtype=np.int64)
        self._df = np.zeros((n, ig.N_DF))
        self._yprev = np.zeros((n, 2, 3 * m))
        self.bracket = np.zeros((n, 4, 3 * m))
        self._dcur = np.zeros((n, N_COEFF))
        self._kcur = np.zeros((n, 24))
        self._n_done = np.zeros(n, dtype=np.int64)
        self._dnorm = np.zeros(n)
        self._gravity = float(model.options.gravity)
        self.stop_after = -1
        self.strike_speed = STRIKE_SPEED_MIN
        #: node (from reset) at which each member's motion ends; it integrates no further
        self.last_node = np.full(n, np.iinfo(np.int64).max, dtype=np.int64)
        # the kernel's arguments that are the same arrays at every call (updated in place)
        self._exact = model.derived("exact_pack", lambda: exact_pack(model))  # None: the linear model's head
        self._etd = (model.derived(("etd", self.dt), lambda: ig.etd_coefficients(model.omega2, model.damping, self.dt))
                     if integrator == "etdrk4" else np.zeros((0, ig.N_ETD)))
        #: the exact head's inverse mass matrix at each member's current node (kept for its next step)
        self._minv = np.zeros((n, m, m) if self._exact is not None else (0, m, m))
        self._state = (self.y, self.ydd, self._minv, self.node, self.status, self._di, self._df, self._yprev,
                       self.bracket)
        self._const = (*self._sys, *self._pm, self._exact, self._etd, self.ball_radius, self.window)
        self._outs = (self._n_done, self._dcur, self._kcur, self._dnorm)

    # ---- state -----------------------------------------------------------------------------------
    @property
    def n_modes(self) -> int:
        return self.model.n_modes

    @property
    def q(self) -> np.ndarray:
        return self.y[:, : self.n_modes]

    @property
    def qd(self) -> np.ndarray:
        return self.y[:, self.n_modes:]

    @property
    def qdd(self) -> np.ndarray:
        return self.ydd

    @property
    def time(self) -> np.ndarray:
        """Time (s) of each member's current node."""
        return self.t0 + self.dt * self.node

    @property
    def impact_node(self) -> np.ndarray:
        """Node index (from the member's reset) just before the face centre crossed x = -R_b toward the
        target within the window after the top of the backswing (streaming rule), or -1."""
        return self._di[:, ig.DI_CROSS]

    @property
    def top_node(self) -> np.ndarray:
        """The streaming detector's top-of-backswing node (from the member's reset)."""
        return self._di[:, ig.DI_TOP]

    def quasi_static(self, drive: np.ndarray) -> np.ndarray:
        """States [q, 0] (len(drive), 2m) in quasi-static equilibrium under drive coefficients (.., 15)."""
        d = np.atleast_2d(drive)
        y = np.zeros((d.shape[0], 2 * self.n_modes))
        y[:, : self.n_modes] = self.model.quasi_static(d)
        return y

    def reset(self, kinematics, mask=None, state=None, t0=None) -> None:
        """Start members at the club frame's first sample.

        ``kinematics``: a FrameKinematics with arrays (n, ...) or (n, S, ...), or packed frames (S, n, 24)
        (``drive.pack_frames``, then ``t0`` (n,) gives the start times); only sample 0 is used, for all n
        members even with a mask. ``mask`` (n,) bool: the members to reset (default all, in chunks of lanes);
        with a mask each member starts as a lone club does (its own chunk of one lane: the scalar head,
        whichever members reset with it; cheaper than the chunks' 64 lanes for a few). ``state``: None
        or "quasi-static" (equilibrium under gravity and the initial frame acceleration), "rest"
        (undeformed at rest relative to C), or modal states (n, 2m) or (2m,).
        """
        frames, sel, keep = self._arm(kinematics, mask, state, t0)
        self._run(frames[:1], first=True, members=None if mask is None else sel)  # (a mask: one lane each)
        self.status[~sel] = keep[~sel]  # a non-finite start was flagged by the kernel at node 0

    def start(self, kinematics, state=None, t0=None, history: bool | str = False) -> History | None:
        """``reset`` every member at sample 0 of ``kinematics`` and ``step`` it through the rest, in one
        kernel call (a whole swing: the numbers are reset's and step's, bit for bit)."""
        frames, _, _ = self._arm(kinematics, None, state, t0)
        if frames.shape[0] % 2 == 0:
            raise ValueError(f"a swing needs 2k+1 stage samples per member, got {frames.shape[0]}")
        return self._run(frames, first=True, history=history)

    def _arm(self, kinematics, mask, state, t0):
        """The start states of ``reset`` set (node 0, start times, RUNNING) for the members of ``mask``, the
        others parked; returns (packed frames, the mask, the statuses before)."""
        frames, times = self._frames(kinematics, t0)
        if times is None:
            raise ValueError("packed frames need the members' start times t0")
        times = np.broadcast_to(np.asarray(times, dtype=float), (self.n,))
        first = frames[:1]
        sel = np.ones(self.n, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        if sel.shape != (self.n,):
            raise ValueError(f"mask must have shape ({self.n},), got {sel.shape}")
        if state is None or (isinstance(state, str) and state == "quasi-static"):  # (only the members reset)
            y0 = np.zeros((self.n, 2 * self.n_modes))
            y0[sel] = self.quasi_static(drives_of_frames(np.ascontiguousarray(first[0][sel]), self._gravity))
        elif isinstance(state, str) and state == "rest":
            y0 = np.zeros((self.n, 2 * self.n_modes))
        else:
            y0 = np.broadcast_to(np.asarray(state, dtype=float), (self.n, 2 * self.n_modes))
            if y0.shape[-1] != 2 * self.n_modes:
                raise ValueError(f"state needs {2 * self.n_modes} modal values [q, qd], got {y0.shape[-1]}")
        self.y[sel] = y0[sel]
        self.node[sel] = 0
        self.t0[sel] = times[sel]
        keep = self.status.copy()
        self.status[sel] = RUNNING
        self.status[~sel] = DIVERGED  # park the others for this call
        return frames, sel, keep

    def step(self, kinematics, history: bool | str = False) -> History | None:
        """Advance every RUNNING member by k steps: ``kinematics`` (a FrameKinematics (n, 2k+1, ...) or
        packed frames (2k+1, n, 24)) at the 2k+1 stage times of each member's interval (sample 0 is the
        current node, already integrated). Members that diverge are flagged DIVERGED (their state kept
        as at the interval's start, finite); with ``stop_after`` >= 0 a member is STOPPED that many
        steps after its strike. Returns the interval's node outputs when ``history`` is True (states,
        accelerations, drive, face track) or "face" (the face track only)."""
        frames, _ = self._frames(kinematics, None)
        if frames.shape[0] < 3 or frames.shape[0] % 2 == 0:
            raise ValueError(f"a step needs 2k+1 >= 3 stage samples per member, got {frames.shape[0]}")
        return self._run(frames, first=False, history=history)

    def stepper(self, k: int, members: slice = slice(None)) -> tuple:
        """The serial kernel's arguments for stepping ``members`` (a slice, default all; each per-member
        array is its view, so threads may step disjoint slices at once) ``k`` steps from inside another
        compiled function (``integrate_serial(*args)``, as ``step(frames, history="face")`` does): its
        packed frames (2k+1, members, 24) at ``args[9]`` and the face track (members, k + 1, 6) at
        ``args[STEPPER_FACE]`` are buffers the caller fills and reads, the steps done per member at
        ``args[STEPPER_DONE]``; the scalar settings (``stop_after``, ``strike_speed``) are taken as they
        are now."""
        n = len(range(self.n)[members])
        face = np.empty((n, k + 1, 6))
        return self._kernel_args(np.zeros((2 * k + 1, n, FRAME)), False, (_EMPTY3, _EMPTY3, _EMPTY3, face), members)

    def _kernel_args(self, frames, first: bool, outs, members: slice = slice(None)) -> tuple:
        """The RK4 kernel's arguments (``integrator._integrate``'s order) for ``members``: the state,
        packed ``frames``, the settings, ``outs`` (history Y, Ydd, drive, face track), the node outputs and
        every chunk of lanes."""
        state, node_outs = (tuple(a[members] for a in arrays) for arrays in (self._state, self._outs))
        n = len(range(self.n)[members])
        return (*state, frames, self._gravity, self.dt, first, *self._const, int(self.stop_after),
                float(self.strike_speed), self.last_node[members], *outs, *node_outs, self.lanes, 0,
                -(-n // self.lanes))

    def _chunk_cuts(self) -> list[int]:
        """Chunk indices cutting the batch's chunks of lanes into contiguous ranges, one per numba thread
        (at most one per chunk; one range when not parallel)."""
        nch = -(-self.n // self.lanes)
        parts = min(nch, numba_threads()) if self.parallel else 1
        return [nch * i // parts for i in range(parts + 1)]

    def _member_cuts(self, members) -> list[int]:
        """Member indices cutting a masked reset's members (n,) bool, each run as its own chunk of one lane
        (the kernel skips one with nothing running), into ranges with equal shares of them: one range below
        :data:`RESET_PER_THREAD` members a thread (the pool's hand-off costs about that many)."""
        busy = np.nonzero(members)[0]
        if busy.size == 0:
            return [0, 0]
        parts = max(1, min(busy.size // RESET_PER_THREAD, numba_threads())) if self.parallel else 1
        return [int(busy[0]), *(int(busy[busy.size * i // parts]) for i in range(1, parts)), int(busy[-1]) + 1]

    def member_slices(self) -> list[slice]:
        """The members of each range of ``_chunk_cuts``: how a parallel batch is spread over threads, each
        chunk integrated as in a serial run."""
        c = self._chunk_cuts()
        return [slice(self.lanes * a, min(self.lanes * b, self.n)) for a, b in zip(c[:-1], c[1:])]

    def _frames(self, kinematics, t0):
        """(packed frames (S, n, 24), start times (n,)) of a step's or reset's input."""
        if isinstance(kinematics, np.ndarray):
            if kinematics.ndim != 3 or kinematics.shape[1:] != (self.n, FRAME):
                raise ValueError(f"packed frames must be shaped (samples, {self.n}, {FRAME}), got {kinematics.shape}")
            return kinematics, t0
        kin = _stage_kinematics(kinematics, self.n)
        return pack_frames(kin), np.asarray(kin.t, dtype=float)[:, 0]

    def _run(self, frames: np.ndarray, first: bool, history: bool | str = False, members=None) -> History | None:
        """The kernel over ``frames`` (``_kernel_args``): in chunks of lanes on threads by ``_chunk_cuts``, or, for
        ``members`` (n,) bool, each member its own one-lane chunk, on threads by ``_member_cuts``."""
        n, m = self.n, self.n_modes
        k = (frames.shape[0] - 1) // 2
        if history:
            full = history is True
            hist = History(*(np.empty((n, k + 1, w)) if full else _EMPTY3 for w in (2 * m, m, N_COEFF)),
                           np.empty((n, k + 1, 6)), self._n_done)
            outs = (hist.Y, hist.Ydd, hist.drive, hist.face)
            if not full:
                hist.Y = hist.Ydd = hist.drive = None
        else:
            hist = None
            outs = (_EMPTY3,) * 4
        args = self._kernel_args(np.ascontiguousarray(frames), first, outs)
        if members is not None:  # each member its own chunk of one lane: the numbers of a lone club
            args, cuts = args[:-3] + (1, 0, 0), self._member_cuts(members)
        else:
            cuts = self._chunk_cuts()
        if len(cuts) == 2:
            ig.integrate_serial(*args[:-2], cuts[0], cuts[1])
        else:  # disjoint ranges of chunks (the kernel releases the GIL), each integrated as in a serial run
            list(thread_pool().map(lambda c: ig.integrate_serial(*args[:-2], c[0], c[1]), zip(cuts[:-1], cuts[1:])))
        if hist is not None:
            hist.n_done = self._n_done.copy()
        return hist

    def raise_if_diverged(self, source: str = "swing") -> None:
        """SimulationError naming the first diverged member, its time and state norm (if any)."""
        bad = np.nonzero(self.status == DIVERGED)[0]
        if bad.size:
            b = int(bad[0])
            what = f"member {b} of {self.n}" if self.n > 1 else source
            o = self.model.options
            hint = ("; or, with exact_head, the shaft bent beyond the head model's range (its mass matrix lost "
                    "positive definiteness, or the tip slope reached 90 deg)") if o.exact_head else ""
            raise SimulationError(f"integration diverged ({what}; step {self.dt:g} s; reduce dt or n_modes{hint})",
                                  float(self.time[b] + self.dt * self._n_done[b]), float(self._dnorm[b]))

    # ---- accessors (current node of each member) ---------------------------------------------------
    def kinematics(self) -> FrameKinematics:
        """The club frame at each member's current node."""
        k = self._kcur
        return FrameKinematics(t=self.time, position=k[:, 0:3], R=k[:, 3:12].reshape(-1, 3, 3), velocity=k[:, 12:15],
                               acceleration=k[:, 15:18], omega=k[:, 18:21], alpha=k[:, 21:24])

    @property
    def drive(self) -> np.ndarray:
        """Drive coefficients (n, 15) at each member's current node."""
        return self._dcur

    def face_center(self) -> np.ndarray:
        """Face-centre position (n, 3) in W (m)."""
        return self._df[:, ig.DF_R: ig.DF_R + 3]

    def face_velocity(self) -> np.ndarray:
        """Face-centre velocity (n, 3) in W (m/s)."""
        return self._df[:, ig.DF_V: ig.DF_V + 3]

    def club_speed(self) -> np.ndarray:
        """Face-centre speed (n,) (m/s), the launch-monitor club speed."""
        v = self.face_velocity()
        return np.sqrt(np.einsum("ni,ni->n", v, v))

    def point(self, point_map) -> tuple[np.ndarray, np.ndarray]:
        """Position and velocity (n, 3) in W of a head point given by its ``ClubModel.point_map``."""
        out = np.empty((self.n, 6))
        ig.points_W(self.y, self._dcur, self._kcur, *point_map.arrays(), out)
        return out[:, :3], out[:, 3:]

    def cg(self) -> tuple[np.ndarray, np.ndarray]:
        """Head CG position and velocity (n, 3) in W."""
        return self.point(self.cg_map)

    def tip_deflection(self) -> np.ndarray:
        """Tip translation (n, 2) relative to the undeformed club: (toe-down along y_C, lead along z_C), m."""
        return self.model.tip_displacement(self.q)[0]

    def tip_rotation(self) -> np.ndarray:
        """Rotation vector phi (n, 3) of the tip section relative to the undeformed club, in C (rad)."""
        return self.model.tip_displacement(self.q)[1]

    def head_rotation(self) -> np.ndarray:
        """R_WH (n, 3, 3) of the head."""
        return head_rotation(self.model, self._kcur[:, 3:12].reshape(-1, 3, 3), self.tip_rotation())

    def face_normal(self) -> np.ndarray:
        """Unit face normal (n, 3) in W."""
        return self.head_rotation() @ self.model.club.head.face_normal

    def shaft_centreline(self, s) -> np.ndarray:
        """W positions (n, len(s), 3) of the shaft axis at arclengths s (m from the butt), second order
        in the bending with the axial stretch (``golf_env.dynamics.outputs.shaft_centreline``)."""
        return shaft_centreline(self.model, self.kinematics(), self.q, s, self._dcur)

    def shaft_tension(self) -> np.ndarray:
        """Axial force at the clamp (n,) (N), positive in tension (quasi-static)."""
        return self._dcur[:, :N_DRIVE] @ self.model.raw["tension"][:, 0]

    def grip_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        """Force and moment (about the butt) the hands apply, (n, 3) each, in W."""
        return grip_wrench(self.model, self.kinematics(), self.q, self.qd, self.qdd)

    def energies(self) -> dict:
        """Kinetic, strain and gravitational potential energy (n,) (J)."""
        return club_energies(self.model, self.kinematics(), self.q, self.qd)


def _stage_kinematics(kin: FrameKinematics, n: int) -> FrameKinematics:
    """Kinematics as (n, S, ...) arrays: accepts (n, S, ...) or one sample per member (n, ...)."""
    t = np.asarray(kin.t, dtype=float)
    if t.ndim == 1:
        if t.shape[0] != n:
            raise ValueError(f"kinematics for {n} members expected, got {t.shape[0]} samples")
        return kin.map(lambda a: np.asarray(a)[:, None])
    if t.ndim != 2 or t.shape[0] != n:
        raise ValueError(f"kinematics must be shaped (n={n}, samples), got {t.shape}")
    return kin
