"""The grip-motion interface: prescribed 6-DOF motion of the club frame C in the world frame W.

Every source (a sampled CSV, an analytic swing, a robot, a mocap pipeline, a policy) provides
``kinematics(t)`` vectorised over ``t``; angular rates are in W (never body-frame, never Euler-angle
derivatives).
"""

from __future__ import annotations

from dataclasses import dataclass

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

    def drive(self, gravity: float = GRAVITY) -> np.ndarray:
        """Drive coefficients (n, 15) of the club model, everything expressed in C."""
        from golf_env.dynamics.model import drive_coefficients

        g = np.array([0.0, 0.0, -gravity])
        RT = np.swapaxes(self.R, -1, -2)
        A = np.einsum("nij,nj->ni", RT, self.acceleration - g)
        al = np.einsum("nij,nj->ni", RT, self.alpha)
        om = np.einsum("nij,nj->ni", RT, self.omega)
        return drive_coefficients(A, al, om)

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
