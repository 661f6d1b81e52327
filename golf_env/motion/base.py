"""The grip-motion interface: prescribed 6-DOF motion of the club frame C in the world frame W.

Every source (a sampled CSV, an analytic swing, a robot, a mocap pipeline, a policy) provides
``kinematics(t)`` vectorised over ``t``; angular rates are in W (never body-frame, never Euler-angle
derivatives).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

GRAVITY = 9.81


@dataclass
class FrameKinematics:
    """Kinematics of the club frame C in W at times ``t`` (arrays with leading dimension len(t)).

    Attributes
    ----------
    t : (n,) s
    position : (n, 3) m, butt point in W
    R : (n, 3, 3) rotation R_WC (columns: x_C, y_C, z_C in W)
    velocity : (n, 3) m/s, acceleration : (n, 3) m/s^2 (of the butt point, in W)
    omega : (n, 3) rad/s, alpha : (n, 3) rad/s^2 (angular velocity / acceleration of C, in W)
    """

    t: np.ndarray
    position: np.ndarray
    R: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray

    def __len__(self) -> int:
        return len(self.t)

    def map(self, fn) -> "FrameKinematics":
        """A new FrameKinematics with ``fn`` applied to every array field."""
        return FrameKinematics(*(fn(getattr(self, f.name)) for f in fields(self)))

    def select(self, index) -> "FrameKinematics":
        """The kinematics at ``index`` (an int, slice or index array) of the leading axis."""
        return self.map(lambda a: a[index])

    @staticmethod
    def concatenate(parts) -> "FrameKinematics":
        return FrameKinematics(*(np.concatenate([getattr(k, f.name) for k in parts]) for f in fields(FrameKinematics)))

    def drive(self, gravity: float = GRAVITY) -> np.ndarray:
        """Drive coefficients (n, 15) of the club model, everything expressed in C."""
        from golf_env.dynamics.model import frame_drive

        lead = self.R.shape[:-2]
        flat = lambda a: a.reshape((-1,) + a.shape[len(lead):])  # noqa: E731
        d = frame_drive(flat(self.R), flat(self.acceleration), flat(self.alpha), flat(self.omega), gravity)
        return d.reshape(lead + (15,))

    def point(self, p_C: np.ndarray):
        """Position and velocity in W of points with C-frame coordinates ``p_C`` (n, 3)."""
        r = self.position + np.einsum("nij,nj->ni", self.R, p_C)
        v = self.velocity + np.cross(self.omega, np.einsum("nij,nj->ni", self.R, p_C))
        return r, v


class GripMotion:
    """Base class of prescribed club-frame motions.

    Subclasses set ``t_start``/``t_end`` (s) and implement ``kinematics(t)``. Optional hints used
    by the impact finder: ``t_impact_hint`` (s), the nominal impact time, or None.
    """

    t_start: float = 0.0
    t_end: float = 0.0
    t_impact_hint: float | None = None
    name: str = "motion"

    def kinematics(self, t) -> FrameKinematics:  # pragma: no cover - interface
        raise NotImplementedError

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    def sample(self, dt: float) -> FrameKinematics:
        """Kinematics on a uniform grid of step ``dt`` covering [t_start, t_end]."""
        n = int(np.ceil(self.duration / dt - 1e-9))
        return self.kinematics(self.t_start + dt * np.arange(n + 1))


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
    """Another motion shifted rigidly by ``offset`` (m, W) and in time by ``time_shift`` (s)."""

    def __init__(self, motion: GripMotion, offset=(0.0, 0.0, 0.0), time_shift: float = 0.0):
        self.base = motion
        self.offset = np.asarray(offset, dtype=float)
        self.shift = float(time_shift)
        self.t_start, self.t_end = motion.t_start + self.shift, motion.t_end + self.shift
        hint = motion.t_impact_hint
        self.t_impact_hint = None if hint is None else hint + self.shift
        self.name = f"{motion.name}+offset"

    def kinematics(self, t) -> FrameKinematics:
        k = self.base.kinematics(np.atleast_1d(np.asarray(t, dtype=float)) - self.shift)
        k.t = k.t + self.shift
        k.position = k.position + self.offset
        return k


class MotionBatch:
    """Many variants of one base motion, evaluated together (batch-first, for campaigns and vector envs).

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
        t = np.asarray(t, dtype=float)
        B, n = t.shape
        s = self.speed_scale[:, None]
        tb = ((t - self.time_shift[:, None]) * s).ravel()
        k = self.base.kinematics(tb)
        s1 = np.repeat(self.speed_scale, n)[:, None]

        def shape(a, scale=None):
            a = a if scale is None else a * scale
            return a.reshape((B, n) + a.shape[1:])

        pos = shape(k.position) + self.offset[:, None, :]
        return FrameKinematics(t=t, position=pos, R=shape(k.R), velocity=shape(k.velocity, s1),
                               acceleration=shape(k.acceleration, s1**2), omega=shape(k.omega, s1),
                               alpha=shape(k.alpha, s1**2))

    def member(self, b: int) -> GripMotion:
        """Member b as an ordinary GripMotion."""
        hint = self.base.t_impact_hint
        one = MotionBatch(self.base, speed_scale=self.speed_scale[b: b + 1], time_shift=self.time_shift[b: b + 1],
                          offset=self.offset[b: b + 1])
        return BatchMember(self, b, one, None if hint is None else float(self.time_shift[b] + hint / self.speed_scale[b]))


class BatchMember(GripMotion):
    """Member ``b`` of a batch motion (``t_start``/``t_end`` arrays, ``base``) as an ordinary
    GripMotion: its kinematics are those of ``one_member``, a batch of just that member."""

    def __init__(self, batch, b: int, one_member, t_impact_hint: float | None = None):
        self._one = one_member
        self.t_start, self.t_end = float(batch.t_start[b]), float(batch.t_end[b])
        self.t_impact_hint = t_impact_hint
        self.name = f"{batch.base.name}[{b}]"
        self.handedness = getattr(batch, "handedness", getattr(batch.base, "handedness", "right"))

    def kinematics(self, t) -> FrameKinematics:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return self._one.kinematics(t[None]).select(0)
