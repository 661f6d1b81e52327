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
from golf_env.files import MAX_STEPS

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

    def drive(self, gravity: float = GRAVITY) -> np.ndarray:
        """Drive coefficients (..., 15) of the club model, everything expressed in C."""
        lead = self.R.shape[:-2]
        row = self.map(lambda a: np.asarray(a).reshape((1, -1) + np.shape(a)[len(lead):]))  # one member
        d = drives_of_frames(np.ascontiguousarray(pack_frames(row)[:, 0]), float(gravity))
        return d.reshape(lead + (N_COEFF,))


def drive_coefficients(A, alpha, omega) -> np.ndarray:
    """Drive coefficients (..., 15): the 12 of the module docstring plus omega (3), all in C."""
    A, alpha, omega = (np.asarray(x, dtype=float) for x in (A, alpha, omega))
    wp = [omega[..., i] * omega[..., j] for i, j in PAIRS]
    return np.concatenate([A, alpha, np.stack(wp, axis=-1), omega], axis=-1)


#: a packed club-frame sample (the kernels' unit): position 0:3, R_WC 3:12 (row-major), velocity
#: 12:15, acceleration 15:18, omega 18:21, alpha 21:24 (W, SI)
FRAME = 24


def _pack_frames_py(pos, R, vel, acc, om, al, out):
    """Club-frame arrays (B, S, ...) into the kernels' time-major packed layout out (S, B, 24)."""
    B, S = pos.shape[0], pos.shape[1]
    for b in range(B):
        for s in range(S):
            for a in range(3):
                out[s, b, a] = pos[b, s, a]
                out[s, b, 12 + a] = vel[b, s, a]
                out[s, b, 15 + a] = acc[b, s, a]
                out[s, b, 18 + a] = om[b, s, a]
                out[s, b, 21 + a] = al[b, s, a]
                for j in range(3):
                    out[s, b, 3 + 3 * a + j] = R[b, s, a, j]


def pack_frames(kin: "FrameKinematics") -> np.ndarray:
    """Batch kinematics (B, S, ...) as the kernels' packed club frames (S, B, 24), time-major."""
    B, S = kin.t.shape
    out = np.empty((S, B, FRAME))
    arrays = (np.asarray(kin.position, dtype=float), np.asarray(kin.R, dtype=float),
              np.asarray(kin.velocity, dtype=float), np.asarray(kin.acceleration, dtype=float),
              np.asarray(kin.omega, dtype=float), np.asarray(kin.alpha, dtype=float))
    _pack_frames(*arrays, out)
    return out


def _turn_into(src, p, f, w, c, sn, out, k, b):
    """out[k, b, f:f+3] = Rz (w src[p, f:f+3]), Rz the turn about Z with cosine c and sine sn."""
    x, y, z = src[p, f] * w, src[p, f + 1] * w, src[p, f + 2] * w
    out[k, b, f] = c * x - sn * y
    out[k, b, f + 1] = sn * x + c * y
    out[k, b, f + 2] = z


def _transform_pack_py(src, n, scale, cz, sz, offset, out):
    """Member-major packed frames src (B n, 24) into the time-major frames out (n, B, 24), member b's
    rates times scale[b] and accelerations times scale[b]^2 (the path run that much faster), turned
    about Z by the angle with cosine cz[b] and sine sz[b], then moved by offset[b] (m)."""
    B = scale.shape[0]
    for b in range(B):
        s = scale[b]
        s2 = s * s
        c, sn = cz[b], sz[b]
        for k in range(n):
            p = b * n + k
            _turn_into(src, p, 0, 1.0, c, sn, out, k, b)
            _turn_into(src, p, 12, s, c, sn, out, k, b)
            _turn_into(src, p, 15, s2, c, sn, out, k, b)
            _turn_into(src, p, 18, s, c, sn, out, k, b)
            _turn_into(src, p, 21, s2, c, sn, out, k, b)
            for j in range(3):  # R_WC row-major at 3:12: Rz R
                out[k, b, 3 + j] = c * src[p, 3 + j] - sn * src[p, 6 + j]
                out[k, b, 6 + j] = sn * src[p, 3 + j] + c * src[p, 6 + j]
                out[k, b, 9 + j] = src[p, 9 + j]
            for a in range(3):
                out[k, b, a] += offset[b, a]


def transform_pack(frames: np.ndarray, n: int, scale=None, aim=None, offset=None) -> np.ndarray:
    """Packed club frames of B members of n samples each, flat (B n, 24) member-major (the layout of
    ``GripMotion.packed``), as the kernels' time-major frames (n, B, 24) after the per-member time
    scaling ``scale`` (B,), rotation ``aim`` (B,) (rad, about Z) and translation ``offset`` (B, 3) (m),
    in one compiled pass."""
    B = frames.shape[0] // n
    scale = np.ones(B) if scale is None else np.asarray(scale, dtype=float)
    aim = np.zeros(B) if aim is None else np.asarray(aim, dtype=float)
    offset = np.zeros((B, 3)) if offset is None else np.ascontiguousarray(offset, dtype=float)
    out = np.empty((n, B, FRAME))
    _transform_pack(np.ascontiguousarray(frames, dtype=float), int(n), scale, np.cos(aim), np.sin(aim), offset, out)
    return out


def unpack_frames(frames: np.ndarray, t) -> "FrameKinematics":
    """Packed frames (S, B, 24) back as FrameKinematics (B, S, ...) at times t (B, S)."""
    f = np.swapaxes(frames, 0, 1)
    B, S = f.shape[:2]
    return FrameKinematics(t=np.asarray(t, dtype=float), position=f[..., 0:3].copy(), R=f[..., 3:12].reshape(B, S, 3, 3),
                           velocity=f[..., 12:15].copy(), acceleration=f[..., 15:18].copy(), omega=f[..., 18:21].copy(),
                           alpha=f[..., 21:24].copy())


def _drive_of_frame(kf, o, g, out, oo, st):
    """Drive coefficients of the packed frame kf[o] into out[oo + k st], k = 0..14 (the one place the
    formula is written: A = R^T (a - g), alpha_C, the omega products in the order of PAIRS, omega_C)."""
    for i in range(3):  # C components: R^T x, with R[a, i] at 3 + 3 a + i
        out[oo + i * st] = kf[o, 3 + i] * kf[o, 15] + kf[o, 6 + i] * kf[o, 16] + kf[o, 9 + i] * (kf[o, 17] + g)
        out[oo + (3 + i) * st] = kf[o, 3 + i] * kf[o, 21] + kf[o, 6 + i] * kf[o, 22] + kf[o, 9 + i] * kf[o, 23]
        out[oo + (12 + i) * st] = kf[o, 3 + i] * kf[o, 18] + kf[o, 6 + i] * kf[o, 19] + kf[o, 9 + i] * kf[o, 20]
    for k in range(6):
        out[oo + (6 + k) * st] = out[oo + (12 + PAIRS_ARRAY[k, 0]) * st] * out[oo + (12 + PAIRS_ARRAY[k, 1]) * st]


def _drives_of_frames_py(kf, g):
    """Drive coefficients (n, 15) of packed club frames kf (n, 24)."""
    n = kf.shape[0]
    out = np.empty(n * N_COEFF)
    for p in range(n):
        _drive_of_frame(kf, p, g, out, p * N_COEFF, 1)
    return out.reshape((n, N_COEFF))


try:
    from golf_env.jit import numba as _nb

    _pack_frames = _nb.njit(cache=True, nogil=True)(_pack_frames_py)
    drive_of_frame = _nb.njit(cache=True, inline="always")(_drive_of_frame)
    _drive_of_frame = drive_of_frame
    drives_of_frames = _nb.njit(cache=True)(_drives_of_frames_py)
    _turn_into = _nb.njit(cache=True, inline="always")(_turn_into)
    _transform_pack = _nb.njit(cache=True, nogil=True)(_transform_pack_py)
except ImportError:  # pragma: no cover
    _pack_frames, drive_of_frame = _pack_frames_py, _drive_of_frame
    drives_of_frames, _transform_pack = _drives_of_frames_py, _transform_pack_py


def n_steps(duration: float, dt: float, source: str, what: str = "motion lasts") -> int:
    """Whole RK4 steps of ``dt`` in ``duration`` (s); a ConfigError when there is not one, when ``dt``
    is not a positive finite step, or when there are more than ``MAX_STEPS`` (checked before any
    buffer is allocated)."""
    if not (np.isfinite(dt) and dt > 0):
        raise ConfigError(f"the RK4 step must be a positive finite number of seconds, got {float(dt)!r}", source, "dt")
    if not np.isfinite(duration):
        raise ConfigError(f"{what} {float(duration)!r} s", source, "t")
    N = int(np.floor(duration / dt + 1e-9))
    if N < 1:
        raise ConfigError(f"{what} {duration:g} s, shorter than one step of {dt:g} s", source, "t")
    if N > MAX_STEPS:
        raise ConfigError(f"{what} {duration:g} s: {N} steps of {dt:g} s, more than the {MAX_STEPS} accepted "
                          "(a larger step, or a shorter motion)", source, "dt")
    return N


def stage_times(t_start, N: int, dt: float):
    """The 2N+1 RK4 stage times (nodes and half steps) from ``t_start`` (scalar or (B, 1))."""
    return t_start + 0.5 * dt * np.arange(2 * N + 1)
