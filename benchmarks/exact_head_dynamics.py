"""Prototype (for the validation issue): the club with the head as an exact rigid body on the exact tip
frame and the shaft's exact potential energy, integrated in Python against the beam-element reference.
It is the target a consistent model has to reach, and it does: on the default swing its head
deformation agrees with the beam elements within 0.11 mm of lead and 0.02 deg (driver-S) and
0.37 mm / 0.06 deg (driver-L), where the first-order model is 2.4 / 2.2 mm off and the second-order
one (ModelOptions.second_order_inertia) 1.4 / 0.9 mm. Its lag track follows the reference's within
0.7 mm through the downswing (130 mm of lag on S, 182 mm on L). Too slow as it stands (Python,
~30 s a swing); the compiled version is the next step (README, validation).

What it keeps exact, with the reduced model's Ritz fields (v, w lateral displacements at arclength
s, theta the twist relative to the parallel-transported frame) and its 9 modes:
- the head: rigid body (mass, CG offset, full inertia) on the exact tip pose: position
  (s_c + int sqrt(1 - v'^2 - w'^2) ds, v(L), w(L)) and frame R_min(t_L) R_x(theta_L + Omega), with
  R_min the minimal rotation from x_C to the tip tangent t_L (closed form) and Omega the holonomy
  int (v' w'' - w' v'') / (1 + sqrt(1 - v'^2 - w'^2)) ds (exact: it matches the parallel transport to
  1e-5 deg at 50 deg of slope with 16 Gauss points; its leading term is the model's second-order
  twist); here computed by transport along 120 stations with Jacobians by differences;
- the shaft's potential: bending energy 1/2 EI |t'|^2 (the quadratic model keeps v''^2 + w''^2) and
  its own axial tension's work through the exact foreshortening (the head's load acts through its
  exact position: counting it in the shaft's tension too over-stiffens the bend);
- the rest as the linear model without its head: the shaft's inertia, gyroscopic and geometric terms.

    python benchmarks/exact_head_dynamics.py [CLUB ...]     (needs .[validation]; ~15 s per club)
"""
import sys
import dataclasses

import numpy as np
from scipy.spatial.transform import Rotation

from golf_env.club.catalog import get_club
from golf_env.constants import BALL_RADIUS
from golf_env.dynamics.basis import ShapeBasis, gauss
from golf_env.dynamics.model import ClubModel, ModelOptions, assemble_raw
from golf_env.dynamics.outputs import head_point
from golf_env.motion import DefaultSwing
from golf_env.validation.compare import compare_swing, undamped


def _vee(S):
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


class ExactHeadClub:
    """The prototype's equations of motion in the reduced model's 9 modes (see the module docstring)."""

    def __init__(self, club):
        opt = ModelOptions(n_modes=9)
        self.m = m = ClubModel.build(club, opt)
        raw, Phi = m.raw, m.Phi
        self.Phi, self.nm, nb, nt = Phi, m.n_modes, opt.n_bend, opt.n_torsion
        self.nb = nb
        bare = assemble_raw(club.shaft, dataclasses.replace(club.head, mass=0.0, inertia=np.zeros((3, 3))), opt)
        self.Ks = np.einsum("ia,kij,jb->kab", Phi, bare["K"], Phi)
        self.Gs = np.einsum("ia,kij,jb->kab", Phi, bare["G"], Phi)
        self.Fs = np.einsum("ia,ki->ka", Phi, bare["F"])
        self.Ms = Phi.T @ bare["M"] @ Phi
        self.tension = bare["tension"]  # the shaft's own: the head's load acts through its exact position
        sh = club.shaft
        self.sc, self.L = sh.clamp, sh.length
        self.mh, self.c, self.I0 = club.head.mass, raw["cC"], raw["IC"]
        B, T = ShapeBasis(nb, 2, sh.clamp, sh.length), ShapeBasis(nt, 1, sh.clamp, sh.length)
        self.sf = np.linspace(sh.clamp, sh.length, 121)
        self.b1f, self.dsf = B(self.sf, 1), np.diff(self.sf)
        self.bL, self.tL = B(np.array([sh.length]))[0], T(np.array([sh.length]))[0]
        sq, self.wq = gauss(sh.clamp, sh.length, 40)
        self.d1q, self.d2q = B(sq, 1), B(sq, 2)
        Dvv, Dww, _ = sh.bending_stiffness(sq)
        self.EI = 0.5 * (Dvv + Dww)
        sg, self.wg = gauss(sh.clamp, sh.length, 16)  # the closed form's tip integrals
        self.d1g, self.d2g = B(sg, 1), B(sg, 2)
        self.b1L = B(np.array([sh.length]), 1)[0]

    def fields(self, q):
        r = self.Phi @ q
        return r[: self.nb], r[self.nb: 2 * self.nb], r[2 * self.nb:]

    def tip_pose(self, q):
        """Exact tip: CG position and frame, by parallel transport along the Ritz tangent."""
        a, b, c3 = self.fields(q)
        vp, wp = self.b1f @ a, self.b1f @ b
        t = np.stack([np.sqrt(1 - vp**2 - wp**2), vp, wp], 1)
        ax = np.cross(t[:-1], t[1:])
        sn, cs = np.linalg.norm(ax, axis=1), np.einsum("ij,ij->i", t[:-1], t[1:])
        F = np.eye(3)
        for R in Rotation.from_rotvec(ax / np.maximum(sn, 1e-300)[:, None] * np.arctan2(sn, cs)[:, None]).as_matrix():
            F = R @ F
        th = self.tL @ c3
        ct, st = np.cos(th), np.sin(th)
        F = F @ np.array([[1, 0, 0], [0, ct, -st], [0, st, ct]])
        x = self.sc + np.sum(0.5 * (t[1:, 0] + t[:-1, 0]) * self.dsf)
        return np.array([x, self.bL @ a, self.bL @ b]) + F @ self.c, F

    def head(self, q, u, d):
        """The head's generalized inertial force and mass (d'Alembert on the exact pose)."""
        al, om, A = d[3:6], d[12:15], d[0:3]
        p, F = self.tip_pose(q)
        n, h, hu = self.nm, 1e-6, 1e-4
        Jp, Jw = np.zeros((3, n)), np.zeros((3, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = h
            (pp, Fp), (pm, Fm) = self.tip_pose(q + e), self.tip_pose(q - e)
            Jp[:, j], Jw[:, j] = (pp - pm) / (2 * h), _vee((Fp - Fm) / (2 * h) @ F.T)
        (pP, FP), (pM, FM) = self.tip_pose(q + hu * u), self.tip_pose(q - hu * u)

        def rate(qq, ff):  # angular velocity along u at qq
            f1, f2 = self.tip_pose(qq + 1e-6 * u)[1], self.tip_pose(qq - 1e-6 * u)[1]
            return _vee((f1 - f2) / 2e-6 @ ff.T)

        pdd = (pP - 2 * p + pM) / hu**2
        wdd = (rate(q + hu * u, FP) - rate(q - hu * u, FM)) / (2 * hu)
        w0, pd = Jw @ u, Jp @ u
        a = A + np.cross(al, p) + np.cross(om, np.cross(om, p)) + 2 * np.cross(om, pd) + pdd
        IC = F @ self.I0 @ F.T
        Om, Omd = om + w0, al + np.cross(om, w0) + wdd
        Q = -(Jp.T @ (self.mh * a) + Jw.T @ (IC @ Omd + np.cross(Om, IC @ Om)))
        return Q, self.mh * Jp.T @ Jp + Jw.T @ IC @ Jw

    def head_closed(self, q, u, d):
        """The same force and mass in closed form: the tip's six coordinates z = (x, v, w, v', w', psi)
        (psi = theta_L + Omega), their Jacobian Z and u-quadratic accelerations from a Gauss loop, the head's
        exact rigid-body dynamics in z, mapped back with Z (the recipe for the compiled kernel)."""
        a, b, c3 = self.fields(q)
        ar, br, cr = self.fields(u)
        nb, Phi = self.nb, self.Phi
        d1, d2, wq = self.d1g, self.d2g, self.wg
        V1, V2, W1, W2 = d1 @ a, d2 @ a, d1 @ b, d2 @ b
        V1d, V2d, W1d, W2d = d1 @ ar, d2 @ ar, d1 @ br, d2 @ br
        s2 = V1**2 + W1**2
        r = np.sqrt(1 - s2)
        s2d, s2dd = 2 * (V1 * V1d + W1 * W1d), 2 * (V1d**2 + W1d**2)
        # x_tip = s_c + int r ds
        x = self.sc + wq @ r
        gx_a, gx_b = d1.T @ (-wq * V1 / r), d1.T @ (-wq * W1 / r)
        xdd = wq @ (-s2dd / (2 * r) - s2d**2 / (4 * r**3))
        # holonomy Omega = int g(s2) h, g = 1 / (1 + r)
        g = 1 / (1 + r)
        g1 = 1 / (2 * r * (1 + r) ** 2)
        g2 = g1**2 * (1 + r) * (1 + 3 * r) / r
        h = V1 * W2 - W1 * V2
        hd = V1d * W2 + V1 * W2d - W1d * V2 - W1 * V2d
        hdd = 2 * (V1d * W2d - W1d * V2d)
        Om = wq @ (g * h)
        gO_a = d1.T @ (wq * (2 * g1 * V1 * h + g * W2)) + d2.T @ (wq * (-g * W1))
        gO_b = d1.T @ (wq * (2 * g1 * W1 * h - g * V2)) + d2.T @ (wq * (g * V1))
        Omdd = wq @ (g2 * s2d**2 * h + g1 * s2dd * h + 2 * g1 * s2d * hd + g * hdd)
        # Z (6, m): rows x, v, w, y = v'(L), z = w'(L), psi
        Z = np.zeros((6, Phi.shape[0]))
        Z[0, :nb], Z[0, nb:2 * nb] = gx_a, gx_b
        Z[1, :nb], Z[2, nb:2 * nb] = self.bL, self.bL
        Z[3, :nb], Z[4, nb:2 * nb] = self.b1L, self.b1L
        Z[5, 2 * nb:] = self.tL
        Z[5, :nb] += gO_a
        Z[5, nb:2 * nb] += gO_b
        Zm = Z @ Phi
        zq = Z @ (Phi @ q)  # not the coordinates themselves for x and psi: set those directly
        y, z, psi = self.b1L @ a, self.b1L @ b, self.tL @ c3 + Om
        zd = Zm @ u
        yd, zdd_, psid = zd[3], zd[4], zd[5]
        del zq
        # the head in z: F = R_min(t) R_x(psi)
        c = np.sqrt(1 - y * y - z * z)
        k = 1 / (1 + c)
        Rm = np.array([[c, -y, -z], [y, 1 - k * y * y, -k * y * z], [z, -k * y * z, 1 - k * z * z]])
        cp, sp = np.cos(psi), np.sin(psi)
        F = Rm @ np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
        t = Rm[:, 0]
        Fc = F @ self.c
        p = np.array([x, self.bL @ a, self.bL @ b]) + Fc
        td = np.array([-(y * yd + z * zdd_) / c, yd, zdd_])
        beta = -(y * zdd_ - z * yd) / (1 + c)
        w = np.cross(t, td) + (beta + psid) * t
        Jw = np.zeros((3, 6))
        Jw[:, 3] = np.cross(t, [-y / c, 1, 0]) + z / (1 + c) * t
        Jw[:, 4] = np.cross(t, [-z / c, 0, 1]) - y / (1 + c) * t
        Jw[:, 5] = t
        Jp = np.zeros((3, 6))
        Jp[:, :3] = np.eye(3)
        for j in (3, 4, 5):
            Jp[:, j] = np.cross(Jw[:, j], Fc)
        cd = td[0]
        cdd = -(yd**2 + zdd_**2) / c - (y * yd + z * zdd_) ** 2 / c**3
        betad = (y * zdd_ - z * yd) * cd / (1 + c) ** 2
        wdq = np.cross(t, [cdd, 0, 0]) + betad * t + (beta + psid) * td
        zddq = np.array([xdd, 0, 0, 0, 0, Omdd])
        wdq = wdq + Jw @ zddq
        pdq = Jp @ zddq + np.cross(wdq - Jw @ zddq, Fc) + np.cross(w, np.cross(w, Fc))
        al, om, A = d[3:6], d[12:15], d[0:3]
        pd = Jp @ zd
        acc = A + np.cross(al, p) + np.cross(om, np.cross(om, p)) + 2 * np.cross(om, pd) + pdq
        IC = F @ self.I0 @ F.T
        Om_, Omd = om + w, al + np.cross(om, w) + wdq
        Qz = -(Jp.T @ (self.mh * acc) + Jw.T @ (IC @ Omd + np.cross(Om_, IC @ Om_)))
        Mz = self.mh * Jp.T @ Jp + Jw.T @ IC @ Jw
        return Zm.T @ Qz, Zm.T @ Mz @ Zm

    def shaft_potential(self, q, d):
        """The shaft's exact-minus-quadratic potential force: bending |t'|^2 and its tension's foreshortening."""
        a, b, _ = self.fields(q)
        vp, vpp, wp, wpp = self.d1q @ a, self.d2q @ a, self.d1q @ b, self.d2q @ b
        s2, Aq = vp**2 + wp**2, vp * vpp + wp * wpp
        EI, wq = self.EI, self.wq
        gvp = wq * EI * (Aq * vpp / (1 - s2) + Aq**2 * vp / (1 - s2) ** 2)
        gwp = wq * EI * (Aq * wpp / (1 - s2) + Aq**2 * wp / (1 - s2) ** 2)
        gvpp, gwpp = wq * EI * Aq / (1 - s2) * vp, wq * EI * Aq / (1 - s2) * wp
        N = d[:12] @ self.tension
        dfx = -0.5 + 0.5 / np.sqrt(1 - s2)  # d/d(s2) of 1 - s2/2 - sqrt(1 - s2)
        gvp, gwp = gvp + wq * N * dfx * 2 * vp, gwp + wq * N * dfx * 2 * wp
        g = np.zeros(self.Phi.shape[0])
        g[: self.nb] = self.d1q.T @ gvp + self.d2q.T @ gvpp
        g[self.nb: 2 * self.nb] = self.d1q.T @ gwp + self.d2q.T @ gwpp
        return -(self.Phi.T @ g)

    def accel(self, t, q, u, swing):
        d = swing.kinematics(np.array([t])).drive(self.m.options.gravity)[0]
        K = np.diag(self.m.omega2) + np.einsum("k,kij->ij", d[:12], self.Ks)
        f = d[:12] @ self.Fs - K @ q - np.einsum("k,kij->ij", d[12:], self.Gs) @ u + self.shaft_potential(q, d)
        Q, Mh = self.head_closed(q, u, d)
        return np.linalg.solve(self.Ms + Mh, f + Q)

    def strike(self, swing, dt=2.5e-4, t_end=0.285):
        """RK4 from rest; the tip's deflection and rotation at the face centre's crossing of the ball's plane."""
        n = self.nm
        t, q, u = 0.0, np.zeros(n), np.zeros(n)
        ts, Y = [0.0], [np.zeros(2 * n)]
        while t < t_end - 1e-12:
            k1 = self.accel(t, q, u, swing)
            q2, u2 = q + dt / 2 * u, u + dt / 2 * k1
            k2 = self.accel(t + dt / 2, q2, u2, swing)
            q3, u3 = q + dt / 2 * u2, u + dt / 2 * k2
            k3 = self.accel(t + dt / 2, q3, u3, swing)
            q4, u4 = q + dt * u3, u + dt * k3
            k4 = self.accel(t + dt, q4, u4, swing)
            q, u, t = q + dt / 6 * (u + 2 * u2 + 2 * u3 + u4), u + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
            ts.append(t)
            Y.append(np.r_[q, u])
        ts, Y = np.array(ts), np.array(Y)
        kin = swing.kinematics(ts)
        face = self.m.club.head.face_center
        fc, _ = head_point(self.m, kin, Y[:, :n], Y[:, n:], kin.drive(self.m.options.gravity), face)
        g = fc[:, 0] + BALL_RADIUS
        i = np.nonzero((g[:-1] < 0) & (g[1:] >= 0) & (ts[1:] > 0.2))[0][0]
        w = -g[i] / (g[i + 1] - g[i])
        qi = (1 - w) * Y[i, :n] + w * Y[i + 1, :n]
        a, b, _ = self.fields(qi)
        rv = np.degrees(Rotation.from_matrix(self.tip_pose(qi)[1]).as_rotvec())
        return {"time_s": ts[i] + w * dt, "lead_deflection_m": self.bL @ b, "toe_down_deflection_m": self.bL @ a,
                "loft_change_deg": -rv[1], "droop_deg": rv[2], "closure_deg": -rv[0]}


def check_closed_form(club, seed=0):
    """Largest relative difference of the closed form's head force and mass from the transported frame's
    with 1,201 stations (its discretization error is ~1e-5)."""
    ex = ExactHeadClub(club)
    B = ShapeBasis(ex.nb, 2, ex.sc, ex.L)
    ex.sf = np.linspace(ex.sc, ex.L, 1201)
    ex.b1f, ex.dsf = B(ex.sf, 1), np.diff(ex.sf)
    rng = np.random.default_rng(seed)
    q = rng.normal(size=ex.nm) * np.array([0.06, 0.04, 0.001, 0.003, 0.001, 0.0006, 0.0006, 0.0001, 0.0001])
    u = rng.normal(size=ex.nm)
    d = np.zeros(15)
    d[:6] = rng.normal(size=6) * [300, 300, 300, 100, 100, 100]
    om = rng.normal(size=3) * 30
    d[12:15] = om
    for k, (i, j) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]):
        d[6 + k] = om[i] * om[j]
    (Q1, M1), (Q2, M2) = ex.head(q, u, d), ex.head_closed(q, u, d)
    return np.abs(Q1 - Q2).max() / np.abs(Q1).max(), np.abs(M1 - M2).max() / np.abs(M1).max()


def main():
    names = sys.argv[1:] or ["driver-S", "driver-L"]
    dq, dm = check_closed_form(undamped(get_club(names[0])))
    print(f"closed-form tip pose against the transported frame (1,201 stations): force {dq:.1e}, mass {dm:.1e}")
    keys = ("lead_deflection_m", "toe_down_deflection_m", "loft_change_deg", "droop_deg", "closure_deg")
    labels = ("lead mm", "toe-down mm", "loft change", "droop", "closure")
    print(f"{'default swing, minus beam elements':<34}" + "".join(f"{k:>12}" for k in labels) + "   (deg)")
    for name in names:
        club = undamped(get_club(name))
        ex = ExactHeadClub(club)
        proto = ex.strike(DefaultSwing())
        for label, options in (("first order", ModelOptions()), ("second order", ModelOptions(second_order_inertia=True))):
            r = compare_swing(club, DefaultSwing(), options=options)["metrics"]
            if label == "first order":
                ref = {k: r[k]["reference"] for k in keys}
            print(f"{name + ' ' + label:<34}" + "".join(
                f"{r[k]['difference'] * (1e3 if k.endswith('_m') else 1):+12.2f}" for k in keys))
        print(f"{name + ' exact head and potential':<34}" + "".join(
            f"{(proto[k] - ref[k]) * (1e3 if k.endswith('_m') else 1):+12.2f}" for k in keys))


if __name__ == "__main__":
    main()
