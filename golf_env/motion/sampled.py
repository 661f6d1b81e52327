"""Grip motion from samples: the grip CSV of DESIGN section 6, or arrays.

Positions are interpolated with a quintic spline (continuous acceleration). Orientations use a
rotation spline built as a quintic spline through the sign-continuous unit quaternions, renormalised:
its angular velocity ``omega_W = 2 vec(dq/dt q*)`` and acceleration ``alpha_W = 2 vec(d2q/dt2 q*)``
are in W and converge like h^5 (scipy's ``RotationSpline`` is cubic in the rotation vector, so its
angular acceleration is only piecewise linear, and its rates are body-frame). Euler angles are only
converted to rotations at the file edge, never differentiated.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicHermiteSpline, make_interp_spline
from scipy.spatial.transform import Rotation

from golf_env.errors import ConfigError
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
        if len(t) < 6:
            raise ConfigError(f"needs at least 6 samples for a quintic spline, got {len(t)}", source, "t")
        self.source = source
        self.name = name or Path(source).stem
        self.t_start, self.t_end = float(t[0]), float(t[-1])
        self.t_impact_hint = t_impact_hint
        self._t = t
        self._rot = QuaternionSpline(t, R)
        if velocity is not None:
            self._pos = CubicHermiteSpline(t, position, np.asarray(velocity, dtype=float))
            self._vel = (CubicHermiteSpline(t, velocity, np.asarray(acceleration, dtype=float))
                         if acceleration is not None else self._pos.derivative())
        else:
            self._pos = make_interp_spline(t, position, k=5)
            self._vel = self._pos.derivative()
        self._acc = self._vel.derivative()
        if omega is not None:
            om = np.asarray(omega, dtype=float)
            self._om = (CubicHermiteSpline(t, om, np.asarray(alpha, dtype=float)) if alpha is not None
                        else make_interp_spline(t, om, k=3))
            self._al = self._om.derivative()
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
        if self._om is not None:  # given rates: the rotation spline gives only the attitude
            Rm, om, al = self._rot.rotation(t), self._om(t), self._al(t)
        else:
            Rm, om, al = self._rot(t)
        return FrameKinematics(t=t, position=self._pos(t), R=Rm, velocity=self._vel(t), acceleration=self._acc(t),
                               omega=om, alpha=al)

    # ---- files --------------------------------------------------------------------------------
    @classmethod
    def from_csv(cls, path, **kw) -> "SampledGripMotion":
        """Read a grip CSV (header ``t,x,y,z,psi,theta,phi`` + optional derivative columns)."""
        path = Path(path)
        src = str(path)
        if not path.is_file():
            raise ConfigError("file not found", src)
        with path.open(newline="") as fh:
            rows = list(csv.reader(fh))
        if not rows:
            raise ConfigError("empty file", src)
        header = [h.strip() for h in rows[0]]
        missing = [c for c in POSE_COLUMNS if c not in header]
        if missing:
            raise ConfigError(f"missing column(s) {missing}; expected header {','.join(POSE_COLUMNS)} "
                              f"(+ optional {','.join(DERIV_COLUMNS)})", src, "header")
        unknown = [c for c in header if c not in POSE_COLUMNS + DERIV_COLUMNS]
        if unknown:
            raise ConfigError(f"unknown column(s) {unknown}", src, "header")
        data = np.empty((len(rows) - 1, len(header)))
        for i, row in enumerate(rows[1:]):
            if len(row) != len(header):
                raise ConfigError(f"row {i + 2} has {len(row)} values, the header has {len(header)}", src, f"row {i + 2}")
            for j, cell in enumerate(row):
                try:
                    data[i, j] = float(cell)
                except ValueError:
                    raise ConfigError(f"row {i + 2}: '{cell}' is not a number", src, header[j]) from None
        col = {h: data[:, j] for j, h in enumerate(header)}
        for h in header:
            bad = ~np.isfinite(col[h])
            if np.any(bad):
                r = int(np.argmax(bad)) + 2
                raise ConfigError(f"non-finite value (NaN or inf) at row {r} (t = {col['t'][r - 2]!r})", src, h)
        _check_samples(col["t"], {}, src)
        R = from_euler313(col["psi"], col["theta"], col["phi"])
        pos = np.stack([col["x"], col["y"], col["z"]], axis=1)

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


class QuaternionSpline:
    """C4 rotation interpolation: quintic spline of sign-continuous quaternions, renormalised.

    ``__call__(t)`` returns (R_WC (n, 3, 3), omega_W (n, 3), alpha_W (n, 3)).
    """

    def __init__(self, t, R):
        q = Rotation.from_matrix(R).as_quat()  # (x, y, z, w)
        flip = np.cumprod(np.where(np.einsum("ij,ij->i", q[1:], q[:-1]) < 0, -1.0, 1.0))
        q[1:] *= flip[:, None]
        self._p = make_interp_spline(t, q, k=5)
        self._p1 = self._p.derivative()
        self._p2 = self._p1.derivative()

    def rotation(self, t):
        """R_WC (n, 3, 3) alone."""
        p = self._p(t)
        return Rotation.from_quat(p / np.linalg.norm(p, axis=1, keepdims=True)).as_matrix()

    def __call__(self, t):
        p, p1, p2 = self._p(t), self._p1(t), self._p2(t)
        n = np.linalg.norm(p, axis=1, keepdims=True)
        pp1 = np.sum(p * p1, axis=1, keepdims=True)
        n1 = pp1 / n
        n2 = (np.sum(p1 * p1, axis=1, keepdims=True) + np.sum(p * p2, axis=1, keepdims=True)) / n - pp1**2 / n**3
        q = p / n
        q1 = p1 / n - p * n1 / n**2
        q2 = p2 / n - 2 * p1 * n1 / n**2 - p * n2 / n**2 + 2 * p * n1**2 / n**3
        R = Rotation.from_quat(q).as_matrix()
        return R, 2 * _vec_of_product_with_conjugate(q1, q), 2 * _vec_of_product_with_conjugate(q2, q)


def _vec_of_product_with_conjugate(a, q):
    """Vector part of a (x) q* for quaternions stored (x, y, z, w)."""
    av, aw = a[:, :3], a[:, 3:]
    qv, qw = q[:, :3], q[:, 3:]
    # (aw, av) (x) (qw, -qv): vector = -aw qv + qw av - av x qv
    return -aw * qv + qw * av - np.cross(av, qv)


def write_grip_csv(path, kin: FrameKinematics, derivatives: bool = True) -> None:
    """Write kinematics as a grip CSV (DESIGN section 6)."""
    eul = to_euler313(kin.R)
    cols = [kin.t[:, None], kin.position, eul]
    header = list(POSE_COLUMNS)
    if derivatives:
        cols += [kin.velocity, kin.omega, kin.acceleration, kin.alpha]
        header += DERIV_COLUMNS
    np.savetxt(path, np.hstack(cols), delimiter=",", header=",".join(header), comments="", fmt="%.10g")


def _check_samples(t, arrays: dict, source: str) -> None:
    if t.ndim != 1 or t.size < 2:
        raise ConfigError("needs a 1-D array of at least two times", source, "t")
    if not np.all(np.isfinite(t)):
        i = int(np.argmax(~np.isfinite(t)))
        raise ConfigError(f"non-finite time at sample {i}", source, "t")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        raise ConfigError(f"time must increase strictly: t[{i}] = {t[i]!r} s is followed by t[{i + 1}] = "
                          f"{t[i + 1]!r} s (CSV rows {i + 2} and {i + 3})", source, "t")
    for name, a in arrays.items():
        if a.shape[0] != t.size or not np.all(np.isfinite(a)):
            raise ConfigError(f"expected {t.size} finite samples", source, name)
