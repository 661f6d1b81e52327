"""The grip-motion interface: prescribed 6-DOF motion of the club frame C in the world frame W.

Every source (a sampled CSV, an analytic swing, a robot, a mocap pipeline, a policy) provides
``kinematics(t)`` vectorised over ``t``; angular rates are in W (never body-frame, never Euler-angle
derivatives).
"""

from __future__ import annotations

import numpy as np

from golf_env.dynamics.drive import FrameKinematics, pack_frames, transform_pack, unpack_frames

__all__ = ["FrameKinematics", "GripMotion", "BatchMotion", "BatchMember", "HeldGripMotion", "MotionBatch", "MotionList",
           "TranslatedGripMotion"]


class GripMotion:
    """Base class of prescribed club-frame motions.

    Subclasses set ``t_start``/``t_end`` (s) and implement ``kinematics(t)``. ``t_impact_hint`` (s)
    is the nominal impact time, or None; ``handedness`` ("right", "left") is the hand of the golfer
    or robot the motion belongs to, or None when unknown (a motion of either hand).
    """

    t_start: float = 0.0
    t_end: float = 0.0
    t_impact_hint: float | None = None
    handedness: str | None = None
    name: str = "motion"

    def kinematics(self, t) -> FrameKinematics:  # pragma: no cover - interface
        raise NotImplementedError

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    def packed(self, t) -> np.ndarray:
        """The kinematics at times t (1-D, s) as packed club frames (len(t), 24) (``drive.FRAME``
        layout); a motion that computes packed frames natively (a robot's rig) overrides it."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return pack_frames(self.kinematics(t).map(lambda a: np.asarray(a)[None])).reshape(t.size, -1)

    def sample(self, dt: float) -> FrameKinematics:
        """Kinematics on a uniform grid of step ``dt`` covering [t_start, t_end]."""
        n = int(np.ceil(self.duration / dt - 1e-9))
        return self.kinematics(self.t_start + dt * np.arange(n + 1))


class BatchMotion:
    """Base class of B motions evaluated together (batch-first, for campaigns and vector envs).

    Subclasses set ``handedness`` and ``name`` and implement ``__len__``, ``t_start``/``t_end``
    ((B,) arrays, s), ``kinematics(t)`` for member times ``t`` of shape (B, n) (arrays (B, n, ...))
    and ``subset(index)`` (the members ``index`` as a BatchMotion of their own).
    """

    handedness: str | None = None
    name: str = "batch"

    def __len__(self) -> int:  # pragma: no cover - interface
        raise NotImplementedError

    @property
    def t_start(self) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    @property
    def t_end(self) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def kinematics(self, t) -> FrameKinematics:  # pragma: no cover - interface
        raise NotImplementedError

    def frames(self, t) -> np.ndarray:
        """The kinematics at member times t (B, n) as the integrator's packed frames (n, B, 24)
        (``golf_env.dynamics.drive.FRAME``); subclasses may produce them directly."""
        return pack_frames(self.kinematics(t))

    def subset(self, index) -> "BatchMotion":  # pragma: no cover - interface
        raise NotImplementedError

    def member_hint(self, b: int) -> float | None:
        """Nominal impact time of member b (s), or None."""
        return None

    def member(self, b: int) -> GripMotion:
        """Member b as an ordinary GripMotion."""
        return BatchMember(self, b)


class BatchMember(GripMotion):
    """Member ``b`` of a BatchMotion as an ordinary GripMotion (its kinematics are those of the
    one-member batch ``batch.subset([b])``)."""

    def __init__(self, batch: BatchMotion, b: int):
        self._one = batch.subset(np.array([b]))
        self.t_start, self.t_end = float(batch.t_start[b]), float(batch.t_end[b])
        self.t_impact_hint = batch.member_hint(b)
        self.name = f"{batch.name}[{b}]"
        self.handedness = batch.handedness

    def kinematics(self, t) -> FrameKinematics:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return self._one.kinematics(t[None]).select(0)


class MotionList(BatchMotion):
    """A list of GripMotions seen as a BatchMotion (each member evaluated by its own ``kinematics``)."""

    def __init__(self, motions):
        self.motions = list(motions)
        if not self.motions:
            raise ValueError("a batch needs at least one motion")
        hands = {m.handedness for m in self.motions} - {None}
        if len(hands) > 1:
            raise ValueError(f"a batch must be of one hand, got {sorted(hands)}")
        self.handedness = hands.pop() if hands else None
        self.name = f"{self.motions[0].name} +{len(self.motions) - 1}" if len(self.motions) > 1 else self.motions[0].name

    def __len__(self) -> int:
        return len(self.motions)

    @property
    def t_start(self) -> np.ndarray:
        return np.array([m.t_start for m in self.motions])

    @property
    def t_end(self) -> np.ndarray:
        return np.array([m.t_end for m in self.motions])

    def kinematics(self, t) -> FrameKinematics:
        t = np.asarray(t, dtype=float)
        return FrameKinematics.stack([m.kinematics(tb) for m, tb in zip(self.motions, t)])

    def subset(self, index) -> "MotionList":
        return MotionList([self.motions[int(i)] for i in np.atleast_1d(index)])

    def member_hint(self, b: int) -> float | None:
        return self.motions[b].t_impact_hint

    def member(self, b: int) -> GripMotion:
        return self.motions[b]


class HeldGripMotion(GripMotion):
    """The club frame held still (optionally spinning steadily about a fixed axis through the butt).

    Parameters
    ----------
    R0 : (3, 3) rotation R_WC at t = 0
    position : (3,) butt position (m)
    duration : float (s)
    omega : (3,) constant angular velocity in W (rad/s); zero holds the club still
    """

    def __init__(self, R0, position=(0.0, 0.0, 0.0), duration: float = 0.3, omega=(0.0, 0.0, 0.0)):
        self.R0 = np.asarray(R0, dtype=float)
        self.p0 = np.asarray(position, dtype=float)
        self.w = np.asarray(omega, dtype=float)
        self.t_start, self.t_end = 0.0, float(duration)
        self.name = "held" if not np.any(self.w) else "steady-rotation"

    def kinematics(self, t) -> FrameKinematics:
        from scipy.spatial.transform import Rotation

        t = np.atleast_1d(np.asarray(t, dtype=float))
        n = t.size
        R = Rotation.from_rotvec(np.outer(t, self.w)).as_matrix() @ self.R0
        z = np.zeros((n, 3))
        return FrameKinematics(t=t, position=np.tile(self.p0, (n, 1)), R=R, velocity=z, acceleration=z.copy(),
                               omega=np.tile(self.w, (n, 1)), alpha=z.copy())


class TranslatedGripMotion(GripMotion):
    """Another motion moved rigidly, rotated by ``rotation`` (3, 3) about the origin of W (default
    none), then shifted by ``offset`` (m, W), and in time by ``time_shift`` (s)."""

    def __init__(self, motion: GripMotion, offset=(0.0, 0.0, 0.0), time_shift: float = 0.0, rotation=None):
        self.base = motion
        self.rotation = None if rotation is None else np.asarray(rotation, dtype=float)
        self.offset = np.asarray(offset, dtype=float)
        self.shift = float(time_shift)
        self.t_start, self.t_end = motion.t_start + self.shift, motion.t_end + self.shift
        hint = motion.t_impact_hint
        self.t_impact_hint = None if hint is None else hint + self.shift
        self.handedness = motion.handedness
        self.name = f"{motion.name}+offset"

    def kinematics(self, t) -> FrameKinematics:
        k = self.base.kinematics(np.atleast_1d(np.asarray(t, dtype=float)) - self.shift)
        return k.rigidly_moved(R=self.rotation, offset=self.offset, time_shift=self.shift)


class MotionBatch(BatchMotion):
    """Many variants of one base motion, evaluated together in one call of the base's ``kinematics``.

    Member b is ``base`` time-scaled by ``speed_scale[b]`` (rates scale by s, accelerations by s^2:
    a consistent faster or slower swing), delayed by ``time_shift[b]`` (s) and translated by
    ``offset[b]`` (m, W): ``kin_b(t) = base(s_b (t - tau_b)) + o_b``.

    Parameters
    ----------
    base : GripMotion
    n : int, optional
        Batch size when all arrays are left at their defaults.
    speed_scale, time_shift : (B,) arrays
    offset : (B, 3) array
    """

    def __init__(self, base: GripMotion, n: int | None = None, speed_scale=None, time_shift=None, offset=None):
        sizes = [len(a) for a in (speed_scale, time_shift, offset) if a is not None]
        B = n if n is not None else (sizes[0] if sizes else 1)
        self.base = base
        self.speed_scale = np.ones(B) if speed_scale is None else np.asarray(speed_scale, dtype=float)
        self.time_shift = np.zeros(B) if time_shift is None else np.asarray(time_shift, dtype=float)
        self.offset = np.zeros((B, 3)) if offset is None else np.asarray(offset, dtype=float)
        if not (self.speed_scale.shape == (B,) and self.time_shift.shape == (B,) and self.offset.shape == (B, 3)):
            raise ValueError("speed_scale (B,), time_shift (B,) and offset (B, 3) must share the batch size")
        if np.any(self.speed_scale <= 0):
            raise ValueError("speed_scale must be positive")
        self.handedness = base.handedness
        self.name = f"{base.name} x{B}"

    def __len__(self) -> int:
        return self.speed_scale.size

    @property
    def t_start(self) -> np.ndarray:
        return self.time_shift + self.base.t_start / self.speed_scale

    @property
    def t_end(self) -> np.ndarray:
        return self.time_shift + self.base.t_end / self.speed_scale

    def kinematics(self, t) -> FrameKinematics:
        """Kinematics for member times ``t`` of shape (B, n): arrays (B, n, ...)."""
        return unpack_frames(self.frames(t), t)

    def frames(self, t) -> np.ndarray:
        """Packed frames (n, B, 24): the base evaluated once at every member's scaled times, then scaled
        and moved in one compiled pass."""
        t = np.asarray(t, dtype=float)
        B, n = t.shape
        tb = ((t - self.time_shift[:, None]) * self.speed_scale[:, None]).ravel()
        return transform_pack(self.base.packed(tb), n, scale=self.speed_scale, offset=self.offset)

    def subset(self, index) -> "MotionBatch":
        i = np.atleast_1d(index)
        return MotionBatch(self.base, speed_scale=self.speed_scale[i], time_shift=self.time_shift[i],
                           offset=self.offset[i])

    def member_hint(self, b: int) -> float | None:
        hint = self.base.t_impact_hint
        return None if hint is None else float(self.time_shift[b] + hint / self.speed_scale[b])
