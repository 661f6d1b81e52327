"""A grip motion with bounded corrections to its downswing: a swing coach's changes to a recorded
swing (``golf_env/SwingTuning-v2`` with a grip-CSV or recorded base).

    CorrectedMotion(base, t_top, t_impact, tempo=1.05, rotation_deg=(roll, release, plane))

From the top of the backswing ``t_top`` on, the base is replayed faster or slower (``tempo``: the
clock's rate ramps from 1 to ``tempo`` over ``RAMP`` s, smoothly), and the club turns about its butt
by a rotation ``theta`` that grows from 0 at the top to its full value at the base's impact time
``t_impact`` (a C2 quintic ramp, on the corrected clock), about a fixed axis in the club frame C:
``rotation_deg = (about x_C: the face's roll, about y_C: the release / wrist hinge (positive turns
the shaft toward lag, -z_C: a later release), about z_C: the
shaft plane)``. Before the top the motion is the base's. The butt follows the base's path (on the
corrected clock). Every derivative is analytic:

    tau' = 1 + (tempo - 1) r(t)                 the corrected clock's rate
    R = R_b(tau) Q(u),  Q = exp(u [Theta]x)     u = u(tau), the ramp, Theta in C
    omega = tau' omega_b + R (du/dt) Theta
    alpha = tau'' omega_b + tau'^2 alpha_b + omega x (R du/dt Theta) + R (d2u/dt2) Theta
    v = tau' v_b,  a = tau'' v_b + tau'^2 a_b
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from golf_env.dynamics.drive import FrameKinematics
from golf_env.motion.base import GripMotion

#: seconds over which the clock's rate ramps from 1 to the tempo, from the top
RAMP = 0.05


def _smoothstep(x):
    """The quintic C2 step 0 -> 1 on [0, 1] and its first two derivatives (per unit x)."""
    x = np.clip(x, 0.0, 1.0)
    return x**3 * (10 - 15 * x + 6 * x * x), 30 * x * x * (1 - x) ** 2, 60 * x * (1 - x) * (1 - 2 * x)


class CorrectedMotion(GripMotion):
    """``base`` with a tempo and a club rotation from the top (module docstring)."""

    def __init__(self, base: GripMotion, t_top: float, t_impact: float, tempo: float = 1.0,
                 rotation_deg=(0.0, 0.0, 0.0)):
        if not base.t_start <= t_top < t_impact <= base.t_end:
            raise ValueError(f"expected t_start <= t_top < t_impact <= t_end, got {base.t_start:.4g}, {t_top:.4g}, "
                             f"{t_impact:.4g}, {base.t_end:.4g}")
        if not (np.isfinite(tempo) and 0.5 <= tempo <= 1.5):
            raise ValueError(f"tempo must be in [0.5, 1.5], got {tempo!r}")
        self.base, self.t_top, self.t_imp, self.tempo = base, float(t_top), float(t_impact), float(tempo)
        self.theta = np.radians(np.asarray(rotation_deg, dtype=float).reshape(3))
        # the corrected clock reaches the base's end at t_end: tau(t_end) = base.t_end
        self.t_start = base.t_start
        self.t_end = self._time_of(base.t_end)
        self.t_impact_hint = self._time_of(self.t_imp)
        self.handedness = base.handedness
        self.name = f"{base.name}+corrected"

    def _clock(self, t):
        """(tau, tau', tau'') at times t: tau = t before the top; after it the rate ramps to the tempo."""
        d = np.maximum(t - self.t_top, 0.0)
        k = self.tempo - 1.0
        r, dr, ddr = _smoothstep(d / RAMP)
        # integral of r over [0, d]: for x = d/RAMP < 1, RAMP (x^4 (5/2 - 3x + x^2)); after the ramp, + (d - RAMP)
        x = np.minimum(d / RAMP, 1.0)
        ramp_int = RAMP * x**4 * (2.5 - 3.0 * x + x * x) + np.maximum(d - RAMP, 0.0)
        tau = np.where(t > self.t_top, self.t_top + d + k * ramp_int, t)
        return tau, 1.0 + k * r, k * dr / RAMP

    def _time_of(self, tau_target: float) -> float:
        """The corrected time t at which the clock reads ``tau_target`` (bisection: tau is increasing)."""
        lo, hi = self.base.t_start, self.base.t_end + (self.base.t_end - self.base.t_start)
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if self._clock(np.array([mid]))[0][0] < tau_target:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def kinematics(self, t) -> FrameKinematics:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tau, dtau, ddtau = self._clock(t)
        b = self.base.kinematics(tau)
        # the rotation's ramp on the base's clock: u(tau) from the top to the base's impact
        span = self.t_imp - self.t_top
        u, du_dtau, ddu_dtau = _smoothstep((tau - self.t_top) / span)
        du = du_dtau / span * dtau
        ddu = ddu_dtau / span**2 * dtau**2 + du_dtau / span * ddtau
        Q = Rotation.from_rotvec(np.outer(u, self.theta)).as_matrix()
        R = b.R @ Q
        spin = np.einsum("nij,j->ni", R, self.theta)  # R Theta (W): the correction's axis times its size
        omega = dtau[:, None] * b.omega + du[:, None] * spin
        alpha = (ddtau[:, None] * b.omega + (dtau**2)[:, None] * b.alpha + np.cross(omega, du[:, None] * spin)
                 + ddu[:, None] * spin)
        return FrameKinematics(t=t, position=b.position, R=R, velocity=dtau[:, None] * b.velocity,
                               acceleration=ddtau[:, None] * b.velocity + (dtau**2)[:, None] * b.acceleration,
                               omega=omega, alpha=alpha)
