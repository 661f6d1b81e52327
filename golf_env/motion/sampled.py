"""Grip motion from samples: the grip CSV of DESIGN section 6, or arrays.

Positions are interpolated with a quintic spline (continuous acceleration). Orientations use a
rotation spline built as a quintic spline through the sign-continuous unit quaternions, renormalised:
its angular velocity ``omega_W = 2 vec(dq/dt q*)`` and acceleration ``alpha_W = 2 vec(d2q/dt2 q*)``
are in W and converge like h^5 (scipy's ``RotationSpline`` is cubic in the rotation vector, so its
angular acceleration is only piecewise linear, and its rates are body-frame). Euler angles are only
converted to rotations at the file edge, never differentiated.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicHermiteSpline, PPoly, make_interp_spline
from scipy.spatial.transform import Rotation

from golf_env.errors import ConfigError, brief
from golf_env.files import csv_rows, float_table, text_lines
from golf_env.motion.base import FrameKinematics, GripMotion
from golf_env.motion.euler import from_euler313, to_euler313

POSE_COLUMNS = ["t", "x", "y", "z", "psi", "theta", "phi"]
DERIV_COLUMNS = ["vx", "vy", "vz", "wx", "wy", "wz", "ax", "ay", "az", "alphax", "alphay", "alphaz"]


class SampledGripMotion(GripMotion):
    """Club-frame motion through sampled poses.

    Parameters
    ----------
    t : (n,) strictly increasing times (s)
    position : (n, 3) butt position in W (m)
    R : (n, 3, 3) rotations R_WC
    velocity, omega : (n, 3), optional
        Butt velocity and angular velocity in W at the samples; with them, position and rotation
        rates use Hermite interpolation of the given derivatives.
    acceleration, alpha : (n, 3), optional
        Butt acceleration and angular acceleration in W (Hermite for the rates).
    source : str
        Name used in error messages.
    """

    def __init__(self, t, position, R, velocity=None, omega=None, acceleration=None, alpha=None,
                 source: str = "<arrays>", name: str | None = None, t_impact_hint: float | None = None):
        t = np.asarray(t, dtype=float)
        position = np.asarray(position, dtype=float)
        R = np.asarray(R, dtype=float)
        _check_samples(t, {"position": position, "R": R}, source)
        if position.shape != (t.size, 3) or R.shape != (t.size, 3, 3):
            raise ConfigError(f"expected position (n, 3) and R (n, 3, 3) for {t.size} samples, got {position.shape} "
                              f"and {R.shape}", source, "R")
        err = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(R)
        if np.any(err > 1e-6) or np.any(det <= 0):
            i = int(np.argmax((err > 1e-6) | (det <= 0)))
            raise ConfigError(f"sample {i} is not a rotation matrix (|R^T R - I| = {err[i]:.2g}, det = {det[i]:.3g})",
                              source, "R")
        if len(t) < 6:
            raise ConfigError(f"needs at least 6 samples for a quintic spline, got {len(t)}", source, "t")
        self.source = source
        self.name = name or Path(source).stem
        self.t_start, self.t_end = float(t[0]), float(t[-1])
        self.t_impact_hint = t_impact_hint
        self._t = t
        self._rot = QuaternionSpline(t, R)
        if velocity is not None:
            pos = CubicHermiteSpline(t, position, np.asarray(velocity, dtype=float))
            vel = (CubicHermiteSpline(t, velocity, np.asarray(acceleration, dtype=float))
                   if acceleration is not None else None)
        else:
            pos, vel = make_interp_spline(t, position, k=5), None
        # position, velocity, acceleration: one polynomial and its derivatives, or position and a rate polynomial
        self._pos = Piecewise(pos)
        self._vel = None if vel is None else Piecewise(vel)
        if omega is not None:
            om = np.asarray(omega, dtype=float)
            self._om = Piecewise(CubicHermiteSpline(t, om, np.asarray(alpha, dtype=float)) if alpha is not None
                                 else make_interp_spline(t, om, k=3))
        else:
            self._om = None

    @property
    def times(self) -> np.ndarray:
        """The sample times (s)."""
        return self._t

    def kinematics(self, t) -> FrameKinematics:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if np.any(t < self.t_start - 1e-12) or np.any(t > self.t_end + 1e-12):
            raise ValueError(f"{self.source}: t outside the motion's range [{self.t_start}, {self.t_end}] s")
        t = np.clip(t, self.t_start, self.t_end)
        if self._vel is None:
            p = self._pos(t, 2)
            pos, vel, acc = p[0], p[1], p[2]
        else:
            pos = self._pos(t, 0)[0]
            v = self._vel(t, 1)
            vel, acc = v[0], v[1]
        if self._om is not None:  # given rates: the rotation spline gives only the attitude
            w = self._om(t, 1)
            Rm, om, al = self._rot.rotation(t), w[0], w[1]
        else:
            Rm, om, al = self._rot(t)
        return FrameKinematics(t=t, position=pos, R=Rm, velocity=vel, acceleration=acc, omega=om, alpha=al)

    # ---- files --------------------------------------------------------------------------------
    @classmethod
    def from_csv(cls, path, **kw) -> "SampledGripMotion":
        """Read a grip CSV (header ``t,x,y,z,psi,theta,phi`` + optional derivative columns)."""
        path = Path(path)
        src = str(path)
        rows = csv_rows(text_lines(path, "a grip CSV"), src)
        header = [h.strip() for h in next(rows)[1]]
        twice = sorted({h for h in header if header.count(h) > 1})
        if twice:
            raise ConfigError(f"column(s) {twice} appear more than once", src, "header")
        missing = [c for c in POSE_COLUMNS if c not in header]
        if missing:
            raise ConfigError(f"missing column(s) {missing}; expected header {','.join(POSE_COLUMNS)} "
                              f"(+ optional {','.join(DERIV_COLUMNS)})", src, "header")
        unknown = [c for c in header if c not in POSE_COLUMNS + DERIV_COLUMNS]
        if unknown:
            raise ConfigError(f"unknown column(s) {', '.join(brief(c, 30) for c in unknown[:5])}", src, "header")
        data = float_table(rows, header, src)
        col = {h: data[:, j] for j, h in enumerate(header)}
        for h in header:
            bad = ~np.isfinite(col[h])
            if np.any(bad):
                r = int(np.argmax(bad)) + 2
                raise ConfigError(f"non-finite value (NaN or inf) at row {r} (t = {brief(col['t'][r - 2])})", src, h)
        _check_samples(col["t"], {}, src)
        R = from_euler313(col["psi"], col["theta"], col["phi"])
        pos = np.stack([col["x"], col["y"], col["z"]], axis=1)
        check_plausible(col["t"], pos, R, src)

        def group(names):
            if all(n in col for n in names):
                return np.stack([col[n] for n in names], axis=1)
            if any(n in col for n in names):
                raise ConfigError(f"give all of {names} or none", src, "header")
            return None

        return cls(col["t"], pos, R, velocity=group(["vx", "vy", "vz"]), omega=group(["wx", "wy", "wz"]),
                   acceleration=group(["ax", "ay", "az"]), alpha=group(["alphax", "alphay", "alphaz"]),
                   source=src, **kw)

    @classmethod
    def from_motion(cls, motion: GripMotion, dt: float = 0.002) -> "SampledGripMotion":
        k = motion.sample(dt)
        return cls(k.t, k.position, k.R, velocity=k.velocity, omega=k.omega, acceleration=k.acceleration,
                   alpha=k.alpha, source=f"<sampled {motion.name}>", name=motion.name,
                   t_impact_hint=motion.t_impact_hint)


class Piecewise:
    """A scipy spline (BSpline or PPoly) as piecewise polynomials evaluated with their derivatives in
    one compiled pass: ``self(t, nder)`` -> array (nder + 1, n, dims) of the value and derivatives."""

    def __init__(self, spline):
        if isinstance(spline, PPoly):
            x, c = np.asarray(spline.x, dtype=float), np.asarray(spline.c, dtype=float)
        else:  # a BSpline: its Taylor coefficients at the left end of every knot interval
            k = spline.k
            x = np.unique(spline.t[k: len(spline.t) - k])
            c = np.stack([spline(x[:-1], nu=r) / math.factorial(r) for r in range(k, -1, -1)])
        keep = np.diff(x) > 0
        self.x = np.ascontiguousarray(np.append(x[:-1][keep], x[-1]))
        self.c = np.ascontiguousarray(c[:, keep].reshape(c.shape[0], int(keep.sum()), -1))

    def __call__(self, t, nder: int = 0) -> np.ndarray:
        t = np.ascontiguousarray(np.atleast_1d(np.asarray(t, dtype=float)))
        out = np.empty((nder + 1, t.size, self.c.shape[2]))
        _pp_eval(self.x, self.c, t, nder, out)
        return out


def _pp_eval_py(x, c, t, nder, out):
    """Value and derivatives up to nder of piecewise polynomials (c[j, i, d]: coefficient of
    (t - x_i)^(K-1-j) on piece i) at times t (the end pieces are continued beyond x)."""
    K, m, dims = c.shape
    for p in range(t.size):
        i = np.searchsorted(x, t[p], side="right") - 1
        i = min(max(i, 0), m - 1)
        dt = t[p] - x[i]
        for d in range(dims):
            for r in range(nder + 1):  # r-th derivative by Horner on the differentiated coefficients
                acc = 0.0
                for j in range(K - r):
                    power = K - 1 - j
                    f = 1.0
                    for e in range(r):
                        f *= power - e
                    acc = acc * dt + f * c[j, i, d]
                out[r, p, d] = acc


def _quaternion_rates_py(P, R, om, al, rates):
    """From the quaternion spline's value and derivatives P (3, n, 4) (x, y, z, w): the unit quaternion's
    rotation R (n, 3, 3) and, with ``rates``, omega = 2 vec(q' q*) and alpha = 2 vec(q'' q*) (W)."""
    n = P.shape[1]
    q = np.empty(4)
    q1 = np.empty(4)
    q2 = np.empty(4)
    for k in range(n):
        p0, p1, p2 = P[0, k], P[1, k], P[2, k]
        nn = np.sqrt(p0[0] ** 2 + p0[1] ** 2 + p0[2] ** 2 + p0[3] ** 2)
        for a in range(4):
            q[a] = p0[a] / nn
        x, y, z, w = q[0], q[1], q[2], q[3]
        R[k, 0, 0], R[k, 0, 1], R[k, 0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
        R[k, 1, 0], R[k, 1, 1], R[k, 1, 2] = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
        R[k, 2, 0], R[k, 2, 1], R[k, 2, 2] = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)
        if not rates:
            continue
        pp1 = p0[0] * p1[0] + p0[1] * p1[1] + p0[2] * p1[2] + p0[3] * p1[3]
        n1 = pp1 / nn
        n2 = (p1[0] ** 2 + p1[1] ** 2 + p1[2] ** 2 + p1[3] ** 2
              + p0[0] * p2[0] + p0[1] * p2[1] + p0[2] * p2[2] + p0[3] * p2[3]) / nn - pp1 ** 2 / nn ** 3
        for a in range(4):
            q1[a] = p1[a] / nn - p0[a] * n1 / nn ** 2
            q2[a] = p2[a] / nn - 2 * p1[a] * n1 / nn ** 2 - p0[a] * n2 / nn ** 2 + 2 * p0[a] * n1 ** 2 / nn ** 3
        for out, a_ in ((om, q1), (al, q2)):  # 2 vec(a q*) = 2 (-a_w q_v + q_w a_v - a_v x q_v)
            av0, av1, av2, aw = a_[0], a_[1], a_[2], a_[3]
            out[k, 0] = 2 * (-aw * x + w * av0 - (av1 * z - av2 * y))
            out[k, 1] = 2 * (-aw * y + w * av1 - (av2 * x - av0 * z))
            out[k, 2] = 2 * (-aw * z + w * av2 - (av0 * y - av1 * x))


try:
    from golf_env.jit import numba as _nb

    _pp_eval = _nb.njit(cache=True, nogil=True)(_pp_eval_py)
    _quaternion_rates = _nb.njit(cache=True, nogil=True)(_quaternion_rates_py)
except ImportError:  # pragma: no cover
    _pp_eval, _quaternion_rates = _pp_eval_py, _quaternion_rates_py


class QuaternionSpline:
    """C4 rotation interpolation: quintic spline of sign-continuous quaternions, renormalised.

    ``__call__(t)`` returns (R_WC (n, 3, 3), omega_W (n, 3), alpha_W (n, 3)).
    """

    def __init__(self, t, R):
        q = Rotation.from_matrix(R).as_quat()  # (x, y, z, w)
        flip = np.cumprod(np.where(np.einsum("ij,ij->i", q[1:], q[:-1]) < 0, -1.0, 1.0))
        q[1:] *= flip[:, None]
        self._p = Piecewise(make_interp_spline(t, q, k=5))

    def _eval(self, t, rates: bool):
        P = self._p(t, 2 if rates else 0)
        n = P.shape[1]
        R, om, al = np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 3))
        _quaternion_rates(P, R, om, al, rates)
        return R, om, al

    def rotation(self, t):
        """R_WC (n, 3, 3) alone."""
        return self._eval(t, False)[0]

    def __call__(self, t):
        return self._eval(t, True)


def write_grip_csv(path, kin: FrameKinematics, derivatives: bool = True) -> None:
    """Write kinematics as a grip CSV (DESIGN section 6)."""
    eul = to_euler313(kin.R)
    cols = [kin.t[:, None], kin.position, eul]
    header = list(POSE_COLUMNS)
    if derivatives:
        cols += [kin.velocity, kin.omega, kin.acceleration, kin.alpha]
        header += DERIV_COLUMNS
    np.savetxt(path, np.hstack(cols), delimiter=",", header=",".join(header), comments="", fmt="%.10g")


#: a grip CSV describes one swing: at least and at most this long (s) ...
MIN_DURATION = 0.1
MAX_DURATION = 30.0
#: ... with the butt point slower than this (m/s; hands reach ~8 m/s, the butt of a tour drive ~10) ...
MAX_GRIP_SPEED = 40.0
#: ... and the club frame turning slower than this (rad/s; a tour drive peaks near 50)
MAX_GRIP_RATE = 200.0


def check_plausible(t, position, R, source: str) -> None:
    """Refuse samples that cannot be a golf swing in seconds, metres and radians (a ConfigError that
    names the likely unit mistake): a duration outside [:data:`MIN_DURATION`, :data:`MAX_DURATION`], a butt speed beyond
    :data:`MAX_GRIP_SPEED` or a rotation rate beyond :data:`MAX_GRIP_RATE` between samples."""
    span = float(t[-1] - t[0])
    if span < MIN_DURATION:
        raise ConfigError(f"the samples span {span:.4g} s; a swing lasts at least {MIN_DURATION:g} s: are the times in "
                          "seconds?", source, "t")
    if span > MAX_DURATION:
        hint = " the times look like milliseconds" if span / 1000.0 <= MAX_DURATION else ""
        raise ConfigError(f"the samples span {span:.4g} s; a swing lasts seconds (at most {MAX_DURATION:g} s "
                          f"accepted):{hint or ' are the times in seconds?'}", source, "t")
    dt = np.diff(t)
    speed = np.linalg.norm(np.diff(position, axis=0), axis=1) / dt
    if speed.max() > MAX_GRIP_SPEED:
        i = int(np.argmax(speed))
        raise ConfigError(f"the grip moves at {speed[i]:.4g} m/s between t = {t[i]:.4g} and {t[i + 1]:.4g} s, faster "
                          f"than the {MAX_GRIP_SPEED:g} m/s of any swing: are the positions in metres (not mm or cm)?",
                          source, "x,y,z")
    rel = np.einsum("nji,njk->nik", R[:-1], R[1:])  # R_i^T R_{i+1}
    angle = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
    rate = angle / dt
    if rate.max() > MAX_GRIP_RATE:
        i = int(np.argmax(rate))
        raise ConfigError(f"the club turns at {rate[i]:.4g} rad/s between t = {t[i]:.4g} and {t[i + 1]:.4g} s, faster "
                          f"than the {MAX_GRIP_RATE:g} rad/s of any swing: are the Euler angles in radians (not "
                          "degrees), and sampled often enough?", source, "psi,theta,phi")


def _check_samples(t, arrays: dict, source: str) -> None:
    if t.ndim != 1 or t.size < 2:
        raise ConfigError("needs a 1-D array of at least two times", source, "t")
    if not np.all(np.isfinite(t)):
        i = int(np.argmax(~np.isfinite(t)))
        raise ConfigError(f"non-finite time at sample {i}", source, "t")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        raise ConfigError(f"time must increase strictly: t[{i}] = {brief(t[i])} s is followed by t[{i + 1}] = "
                          f"{brief(t[i + 1])} s (CSV rows {i + 2} and {i + 3})", source, "t")
    for name, a in arrays.items():
        if a.shape[0] != t.size or not np.all(np.isfinite(a)):
            raise ConfigError(f"expected {t.size} finite samples", source, name)
