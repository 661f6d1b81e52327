"""An analytic default drive: a planar, double-pendulum-like swing in an inclined plane.

Kinematics (prescribed, not forward dynamics): a hub (the golfer's lead shoulder) is fixed; the
arm of length ``arm_length`` turns about the normal of the swing plane by ``theta_a(t)``; the club
turns by ``theta_c(t) = theta_a + beta`` (``beta`` the wrist hinge, negative while cocked). The
swing plane contains the target line X and the club's shaft axis at square address, so at
``theta_a = theta_c = 0`` the rigid club sits at square address with the face centre at the ball.

Both angles are C2 quintic-Hermite curves through keyframes. The arm accelerates from the top,
peaks in mid-downswing and *decelerates* into impact while the wrist releases (the hands slow as
the club overtakes them, as in every recorded swing), so the grip angular velocity reaches about
40 rad/s at impact with ~0.27 s of downswing; both keep moving smoothly into the follow-through:
nothing is switched off at impact.
"""

from __future__ import annotations

import numpy as np

from golf_env.club.head import address_rotation
from golf_env.motion.base import FrameKinematics, GripMotion
from golf_env.motion.splines import QuinticHermite

BALL_RADIUS = 0.021335


def _planar_two_link_py(hub, e1, e2, nrm, R0, arm, ta, wa, aa, tc, wc, ac):
    """Club-frame kinematics of a planar arm + club: butt at hub + arm (sin ta e1 - cos ta e2),
    R_WC = Rot(normal, tc) R0 (Rodrigues), rates about the plane normal."""
    n = ta.size
    pos, vel, acc = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    om, al = np.empty((n, 3)), np.empty((n, 3))
    R = np.empty((n, 3, 3))
    K = np.array([[0.0, -nrm[2], nrm[1]], [nrm[2], 0.0, -nrm[0]], [-nrm[1], nrm[0], 0.0]])
    KR = K @ R0
    KKR = K @ KR
    for p in range(n):
        s, c = np.sin(ta[p]), np.cos(ta[p])
        for k in range(3):
            d = s * e1[k] - c * e2[k]
            dd = c * e1[k] + s * e2[k]
            pos[p, k] = hub[k] + arm * d
            vel[p, k] = arm * wa[p] * dd
            acc[p, k] = arm * (aa[p] * dd - wa[p] * wa[p] * d)
            om[p, k] = wc[p] * nrm[k]
            al[p, k] = ac[p] * nrm[k]
        sc, cc = np.sin(tc[p]), 1.0 - np.cos(tc[p])
        for i in range(3):
            for j in range(3):
                R[p, i, j] = R0[i, j] + sc * KR[i, j] + cc * KKR[i, j]
    return pos, vel, acc, R, om, al


try:
    import numba as _nb

    _planar_two_link = _nb.njit(cache=True)(_planar_two_link_py)
except ImportError:  # pragma: no cover
    _planar_two_link = _planar_two_link_py


class DefaultSwing(GripMotion):
    """The built-in drive: a planar double pendulum (arm + wrist-hinged rigid club) in the swing plane.

    Forward dynamics of two links about a fixed hub (the lead shoulder), in the plane through the
    target line and the shaft at square address: the arm (inertia ``arm_inertia`` about the hub,
    mass ``arm_mass`` with its CG at mid-length) is driven by a hub torque that ramps up from the top
    and brakes (by ``brake_ratio``) from ``brake_time``; the wrist holds the cock angle ``beta0`` with a
    torque-limited hold (``wrist_torque_max``) let go smoothly at ``release_time``, after which it
    applies a modest uncocking torque ``release_torque``. The club is the rigid version of the club
    being simulated (mass, CG, inertia about the butt). So the release, the hands slowing before
    impact and the late rise of the club's angular velocity are what a double pendulum does, and the
    flexible shaft riding on this grip motion sees only the bending loads of a lightly loaded wrist.
    Gravity acts in the plane. t = 0 is the top; impact (club angle 0) is at ``downswing_time``
    (~0.275 s); the hub is placed so that the rigid face centre is then on the ball's back.

    The default parameters come from ``benchmarks/tune_default_swing.py``: 47 m/s, 42 rad/s of grip
    angular velocity at impact, hands at 13 m/s peak and 1.7 m/s at impact, and shaft deflections
    in the published ranges.

    Parameters
    ----------
    club : ClubSpec, optional
        The club (lie, inertia, face centre); the default catalogue driver if omitted.
    hub_torque : float
        Peak hub torque (N m); sets the speed.
    arm_length, arm_mass, arm_inertia : float
        Hub to butt (m), arm mass (kg), arm inertia about the hub (kg m^2).
    arm_top, beta0 : float
        Arm angle at the top from hanging down (rad, negative = back) and the wrist cock (rad).
    release_time, brake_time : float
        Times after the top (s) at which the wrist hold is let go and the hub starts braking.
    wrist_torque_max, release_torque, brake_ratio : float
        Wrist hold limit (N m), uncocking torque after release (N m), braking torque / hub torque.
    full_swing : bool
        Start at address (0.3 s at rest), take the club back to the top (0.8 s, quintic keyframes),
        then swing down; otherwise start at rest at the top (t = 0).
    follow_through : float
        Time simulated after impact (s).
    """

    def __init__(self, club=None, hub_torque: float = 204.3, arm_length: float = 0.62, arm_mass: float = 7.0,
                 arm_inertia: float = 0.926, arm_top: float = -2.663, beta0: float = -1.2306,
                 release_time: float = 0.1861, wrist_torque_max: float = 15.0, brake_time: float = 0.2025,
                 brake_ratio: float = 0.9548, release_torque: float = 22.36, full_swing: bool = False,
                 follow_through: float = 0.03):
        from scipy.integrate import solve_ivp

        if club is None:
            from golf_env.club.catalog import get_club

            club = get_club()
        self.name = "default-swing" + ("-full" if full_swing else "")
        self.R_addr = address_rotation(club.head.lie)
        e1 = np.array([1.0, 0.0, 0.0])
        e2 = -self.R_addr[:, 0]  # up the shaft toward the golfer
        self.e1, self.e2, self.normal = e1, e2, np.cross(e1, e2)
        self.arm_length = r = arm_length
        m2, l2, I2, _ = _rigid_club(club, self.normal, self.R_addr)
        gp = -9.81 * e2[2]  # gravity component along -e2 (positive)
        m1, l1, I1 = arm_mass, 0.5 * arm_length, arm_inertia
        k_hold, c_hold = 400.0, 8.0

        def torques(t, y):
            """Hub and wrist torques (N m); t and the rows of y may be arrays."""
            th1, th2, w1, w2 = y
            ramp = 0.5 * (1 + np.tanh((t - 0.04) / 0.02))
            brake = 0.5 * (1 + np.tanh((t - brake_time) / 0.03))
            tau_h = hub_torque * (ramp - (1.0 + brake_ratio) * brake)
            hold = 0.5 * (1.0 - np.tanh((t - release_time) / 0.02))
            beta, beta_d = th2 - th1, w2 - w1
            tau_w = (-hold * wrist_torque_max * np.tanh((k_hold * (beta - beta0) + c_hold * beta_d) / wrist_torque_max)
                     + (1.0 - hold) * release_torque)
            return tau_h, tau_w

        def accel(t, y):
            """Angular accelerations (arm, club) of the two-link pendulum (vectorised over t)."""
            th1, th2, w1, w2 = y
            tau_h, tau_w = torques(t, y)
            c12, s12 = np.cos(th1 - th2), np.sin(th1 - th2)
            m11, m12, m22 = I1 + m2 * r * r, m2 * r * l2 * c12, I2
            b1 = tau_h - tau_w - m2 * r * l2 * s12 * w2**2 - (m1 * l1 + m2 * r) * gp * np.sin(th1)
            b2 = tau_w + m2 * r * l2 * s12 * w1**2 - m2 * l2 * gp * np.sin(th2)
            det = m11 * m22 - m12 * m12
            return np.array([(m22 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det])

        def f(t, y):
            a = accel(t, y)
            return [y[2], y[3], a[0], a[1]]

        hit = lambda t, y: y[1]  # noqa: E731  club angle crosses the bottom of the arc
        hit.terminal = False
        hit.direction = 1
        sol = solve_ivp(f, (0.0, 0.6), [arm_top, arm_top + beta0, 0.0, 0.0], method="DOP853", rtol=1e-10,
                        atol=1e-12, dense_output=True, events=hit, max_step=2e-3)
        if not sol.t_events[0].size:
            raise RuntimeError("default swing: the club never reached the bottom of the arc; raise hub_torque")
        T = float(sol.t_events[0][0])
        # resample the pendulum solution as C2 quintic Hermite curves with exact rates and accelerations
        # at 0.5 ms knots (interpolation error ~1e-12 rad), so evaluation is vectorised
        tk = np.linspace(0.0, T + follow_through + 0.02, int(np.ceil((T + follow_through + 0.02) / 5e-4)) + 1)
        yk = sol.sol(tk)
        ak = accel(tk, yk)
        self._down = (QuinticHermite(tk, yk[0], yk[2], ak[0]), QuinticHermite(tk, yk[1], yk[3], ak[1]))
        self.wrist_torque = lambda t: torques(t, sol.sol(t))[1]  # N m, for diagnostics
        if full_swing:
            # address: hands where they are at impact (same shaft lean), face 1.2 deg of club turn
            # (about 1.4 cm) behind the ball; 0.3 s still, then a 0.8 s backswing to the top
            back, addr, a0 = 0.80, 0.30, -0.012
            lean = float(sol.sol(T)[0])
            arm_keys = [(-back - addr, lean, 0.0, 0.0), (-back, lean, 0.0, 0.0), (-0.5 * back, -1.3, -3.5, 0.0),
                        (0.0, arm_top, 0.0, float(accel(0.0, sol.y[:, 0])[0]))]
            club_keys = [(-back - addr, a0, 0.0, 0.0), (-back, a0, 0.0, 0.0), (-0.5 * back, -1.8, -5.0, 0.0),
                         (0.0, arm_top + beta0, 0.0, float(accel(0.0, sol.y[:, 0])[1]))]
            self._back = (_path(arm_keys), _path(club_keys))
            self.t_start = -back - addr
        else:
            self._back = None
            self.t_start = 0.0
        # hub placed so that the rigid face centre is on the ball's back at T (club angle 0)
        fc_C = np.array([club.shaft.length, 0.0, 0.0]) + club.head.R_CH @ club.head.face_center
        ta_T = float(sol.sol(T)[0])
        butt_T = np.array([-BALL_RADIUS, 0.0, 0.0]) - self.R_addr @ fc_C
        self.hub = butt_T - r * (np.sin(ta_T) * e1 - np.cos(ta_T) * e2)
        self.t_end = T + follow_through
        self.t_impact_hint = T
        self.downswing_time = T
        self.shaft_lean_deg = float(np.degrees(ta_T))

    # --- kinematics ---------------------------------------------------------------------------
    def _angles(self, t):
        """(theta_arm, theta_club) and their first and second derivatives, each (len(t),)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        arm, club = self._down
        (ta, wa, aa), (tc, wc, ac) = arm.evaluate(t), club.evaluate(t)
        out = [ta, tc, wa, wc, aa, ac]
        if self._back is not None and np.any(t < 0):
            neg = t < 0
            (bta, bwa, baa), (btc, bwc, bac) = self._back[0].evaluate(t[neg]), self._back[1].evaluate(t[neg])
            for j, val in enumerate([bta, btc, bwa, bwc, baa, bac]):
                out[j] = out[j].copy()
                out[j][neg] = val
        return out

    def kinematics(self, t) -> FrameKinematics:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        ta, tc, wa, wc, aa, ac = self._angles(t)
        pos, vel, acc, R, om, al = _planar_two_link(self.hub, self.e1, self.e2, self.normal, self.R_addr,
                                                    self.arm_length, ta, wa, aa, tc, wc, ac)
        return FrameKinematics(t=t, position=pos, R=R, velocity=vel, acceleration=acc, omega=om, alpha=al)

    def joint_angles(self, t):
        """(theta_arm, theta_club) in rad at t."""
        a = self._angles(t)
        return a[0], a[1]


def _rigid_club(club, normal, R_addr):
    """Mass, CG distance from the butt, inertia about the hinge axis, and face-centre distance."""
    sh, hd = club.shaft, club.head
    s, w = np.polynomial.legendre.leggauss(64)
    s = 0.5 * sh.length * (s + 1)
    w = 0.5 * sh.length * w
    mu = sh.mass_per_length(s)
    ms = float(np.sum(w * mu))
    cg_C = np.array([sh.length, 0.0, 0.0]) + hd.R_CH @ hd.cg
    n_C = R_addr.T @ normal  # hinge axis in C
    # distance from the hinge axis through the butt
    perp = lambda p: p - np.dot(p, n_C) * n_C  # noqa: E731
    mc = ms + hd.mass
    first = ms * 0 + np.sum(w * mu * s)  # shaft points lie on x_C, perpendicular to n_C
    r_head = perp(cg_C)
    lc = (first + hd.mass * np.linalg.norm(r_head)) / mc
    I_head = hd.mass * np.dot(r_head, r_head) + n_C @ (hd.R_CH @ hd.inertia @ hd.R_CH.T) @ n_C
    Ih = float(np.sum(w * mu * s**2) + I_head)
    fc = np.linalg.norm(np.array([sh.length, 0, 0]) + hd.R_CH @ hd.face_center)
    return mc, lc, Ih, fc


def _path(keys) -> QuinticHermite:
    """Quintic path through keyframes ``(t, angle, rate, accel)``.

    An angle given as None is placed so that the angle changes on both sides of it are in
    proportion to the trapezoid integrals of the rates (or, for the last knot, equal to it).
    """
    t = [k[0] for k in keys]
    y = [k[1] for k in keys]
    dy = [k[2] for k in keys]
    ddy = [k[3] for k in keys]
    trap = lambda i, j: (t[j] - t[i]) * (dy[i] + dy[j]) / 2  # noqa: E731
    for i in range(1, len(y)):
        if y[i] is not None:
            continue
        nxt = next((j for j in range(i + 1, len(y)) if y[j] is not None), None)
        if nxt is None:
            y[i] = y[i - 1] + trap(i - 1, i)
        else:
            w1, w2 = trap(i - 1, i), trap(i, nxt)
            y[i] = y[i - 1] + (y[nxt] - y[i - 1]) * w1 / (w1 + w2)
    return QuinticHermite(t, np.array(y, dtype=float), dy, ddy)
