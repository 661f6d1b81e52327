"""The club model's input: kinematics of the club frame C, the drive coefficients and the stage times.

``FrameKinematics`` is what every grip-motion source produces (``golf_env.motion``) and what the
dynamics consume: butt position, rotation R_WC, velocity, acceleration, angular velocity and
angular acceleration of C, all in W. The model sees them through 15 *drive coefficients* in C
(``drive_coefficients``): ``A = R^T (a0 - g)`` (3), ``alpha_C`` (3), the six products of
``omega_C`` in the order of ``PAIRS``, and ``omega_C`` (3). Fixed-step RK4 samples the drive at
``2N + 1`` stage times (``stage_times``): every step start, midpoint and end.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from golf_env.constants import GRAVITY
from golf_env.errors import ConfigError

N_DRIVE = 12  # A (3), alpha (3), omega products (6): the coefficients the model's matrices multiply
N_COEFF = 15  # ... plus omega (3), which multiplies the gyroscopic matrices
PAIRS = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
PAIRS_ARRAY = np.array(PAIRS)


@dataclass
class FrameKinematics:
    """Kinematics of the club frame C in W at times ``t`` (arrays with leading shape ``t.shape``).

    Attributes
    ----------
    t : (n,) s (or (B, n) for a batch)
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

    def flat(self) -> "FrameKinematics":
        """Batch kinematics (B, n, ...) as one sequence (B n, ...)."""
        lead = self.t.ndim
        return self.map(lambda a: a.reshape((-1,) + a.shape[lead:]))

    @staticmethod
    def concatenate(parts, axis: int = 0) -> "FrameKinematics":
        return FrameKinematics(*(np.concatenate([getattr(k, f.name) for k in parts], axis=axis)
                                 for f in fields(FrameKinematics)))

    @staticmethod
    def stack(parts) -> "FrameKinematics":
        """Members (each (n, ...)) stacked into a batch (B, n, ...)."""
        return FrameKinematics(*(np.stack([getattr(k, f.name) for k in parts]) for f in fields(FrameKinematics)))

    def rigidly_moved(self, R=None, offset=None, time_shift: float = 0.0) -> "FrameKinematics":
        """The same motion seen after a rigid change of the world: rotated by ``R`` (3, 3) or (..., 3, 3)
        about the origin, then translated by ``offset`` (m), on a clock shifted by ``time_shift`` (s)."""
        k = self
        if R is not None:
            R = np.asarray(R, dtype=float)
            rot = (lambda v: v @ R.T) if R.ndim == 2 else (lambda v: np.einsum("...ij,...j->...i", R, v))
            k = FrameKinematics(t=k.t, position=rot(k.position), R=R @ k.R, velocity=rot(k.velocity),
                                acceleration=rot(k.acceleration), omega=rot(k.omega), alpha=rot(k.alpha))
        else:
            k = self.map(lambda a: a)
        if offset is not None:
            k.position = k.position + offset
        if time_shift:
            k.t = k.t + time_shift
        return k

    def time_scaled(self, scale) -> "FrameKinematics":
        """Rates multiplied by ``scale`` and accelerations by ``scale**2`` (broadcast against the leading
        axes): the kinematics of the same path run ``scale`` times faster (``t`` is left to the caller)."""
        s = np.asarray(scale, dtype=float)[..., None]
        return FrameKinematics(t=self.t, position=self.position, R=self.R, velocity=self.velocity * s,
                               acceleration=self.acceleration * (s * s), omega=self.omega * s,
                               alpha=self.alpha * (s * s))

    def drive(self, gravity: float = GRAVITY) -> np.ndarray:
        """Drive coefficients (..., 15) of the club model, everything expressed in C."""
        lead = self.R.shape[:-2]
        flat = lambda a: np.ascontiguousarray(a.reshape((-1,) + a.shape[len(lead):]), dtype=float)  # noqa: E731
        d = _frame_drive(flat(self.R), flat(self.acceleration), flat(self.alpha), flat(self.omega), float(gravity))
        return d.reshape(lead + (N_COEFF,))

    def point(self, p_C: np.ndarray):
        """Position and velocity in W of points with C-frame coordinates ``p_C`` (n, 3)."""
        r = self.position + np.einsum("nij,nj->ni", self.R, p_C)
        v = self.velocity + np.cross(self.omega, np.einsum("nij,nj->ni", self.R, p_C))
        return r, v


def drive_coefficients(A, alpha, omega) -> np.ndarray:
    """Drive coefficients (..., 15): the 12 of the module docstring plus omega (3), all in C."""
    A, alpha, omega = (np.asarray(x, dtype=float) for x in (A, alpha, omega))
    wp = [omega[..., i] * omega[..., j] for i, j in PAIRS]
    return np.concatenate([A, alpha, np.stack(wp, axis=-1), omega], axis=-1)


def frame_drive(R, acceleration, alpha, omega, gravity: float) -> np.ndarray:
    """Drive coefficients (n, 15) from W-frame kinematics: R_WC (n, 3, 3), a0, alpha, omega (n, 3)."""
    R, a, al, w = (np.ascontiguousarray(np.asarray(x, dtype=float)) for x in (R, acceleration, alpha, omega))
    return _frame_drive(R, a, al, w, float(gravity))


def _drive_sample(R, a, al, w, g, out):
    """Drive coefficients of one sample into ``out`` (15,): R (3, 3), a, al, w (3,) in W."""
    for i in range(3):  # C components: R^T x
        out[i] = R[0, i] * a[0] + R[1, i] * a[1] + R[2, i] * (a[2] + g)
        out[3 + i] = R[0, i] * al[0] + R[1, i] * al[1] + R[2, i] * al[2]
        out[12 + i] = R[0, i] * w[0] + R[1, i] * w[1] + R[2, i] * w[2]
    for k in range(6):  # the omega products, in the order of PAIRS (as drive_coefficients)
        out[6 + k] = out[12 + PAIRS_ARRAY[k, 0]] * out[12 + PAIRS_ARRAY[k, 1]]


def _frame_drive_py(R, a, al, w, g):
    n = R.shape[0]
    out = np.empty((n, N_COEFF))
    for p in range(n):
        _drive_sample(R[p], a[p], al[p], w[p], g, out[p])
    return out


try:
    import numba as _nb

    drive_sample = _nb.njit(cache=True, inline="always")(_drive_sample)
    _drive_sample = drive_sample
    _frame_drive = _nb.njit(cache=True)(_frame_drive_py)
except ImportError:  # pragma: no cover
    drive_sample = _drive_sample
    _frame_drive = _frame_drive_py


def n_steps(duration: float, dt: float, source: str, what: str = "motion lasts") -> int:
    """Whole RK4 steps of ``dt`` in ``duration`` (s); a ConfigError when there is not one."""
    N = int(np.floor(duration / dt + 1e-9))
    if N < 1:
        raise ConfigError(f"{what} {duration:g} s, shorter than one step of {dt:g} s", source, "t")
    return N


def stage_times(t_start, N: int, dt: float):
    """The 2N+1 RK4 stage times (nodes and half steps) from ``t_start`` (scalar or (B, 1))."""
    return t_start + 0.5 * dt * np.arange(2 * N + 1)
