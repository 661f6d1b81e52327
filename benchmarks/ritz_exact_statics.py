"""Where the reduced model's large-bend error lives (for the validation issue): the club under a uniform
load field, as the exact Kirchhoff rod (shooting) and as the reduced model's Ritz fields with the
*exact* inextensible-rod energy and kinematics, minimised numerically.

The fields are the model's: lateral displacements v(s), w(s) at arclength s (8 clamped functions
each) and the twist theta(s) relative to the parallel-transported (Bishop) frame (3 functions).
Exactly, the tangent is t = (sqrt(1 - v'^2 - w'^2), v', w'), the bending energy 1/2 EI |t'|^2 (the
quadratic model keeps v''^2 + w''^2), the twist energy 1/2 GJ theta'^2, the shaft's points at
(s_c + int sqrt(1 - v'^2 - w'^2), v, w) and the head at the tip with the transported frame turned by
theta(L). Variants swap one part back to the reduced model's second-order form:

    exact    everything exact
    head2    the head at the model's second-order position (tip foreshortening, exp(phi~) c to 2nd order)
    shaft2   the shaft's bending energy quadratic and its points' foreshortening second order

    python benchmarks/ritz_exact_statics.py     (about a minute)

Measured: "exact" matches the rod within 0.001 deg at 15 and 24 deg of bend (twist included), so the
Ritz fields are not the limit; the reduced model's 0.45 / 1.67 deg over-bend is the truncation of
energy and kinematics after second order, and both the head's (head2: 0.36 / 1.51 deg) and the
shaft's parts (shaft2: 0.54 / 2.25 deg) carry it.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from golf_env.club.catalog import get_club
from golf_env.dynamics.basis import ShapeBasis, gauss
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.validation.static_rod import solve_static

NB, NT = 8, 3
LOADS = (np.array([2300.0, -150.0, 400.0]), np.array([2300.0, -300.0, 800.0]))  # m/s^2 per kg, in C


class RitzRod:
    """The Ritz fields of the reduced model with the exact rod energy (see the module docstring)."""

    def __init__(self, club, variant):
        sh, hd = club.shaft, club.head
        self.variant, self.L, self.sc = variant, sh.length, sh.clamp
        self.s, self.w = gauss(sh.clamp, sh.length, 80)
        B, T = ShapeBasis(NB, 2, sh.clamp, sh.length), ShapeBasis(NT, 1, sh.clamp, sh.length)
        self.d1, self.d2, self.t1 = B(self.s, 1), B(self.s, 2), T(self.s, 1)
        Dvv, Dww, _ = sh.bending_stiffness(self.s)
        self.EI, self.GJ = 0.5 * (Dvv + Dww), sh.GJ(self.s)
        self.sf = np.linspace(sh.clamp, sh.length, 801)
        self.b0, self.b1, self.tL = B(self.sf), B(self.sf, 1), T(np.array([sh.length]))[0]
        self.mu_f, self.ds_f = sh.mass_per_length(self.sf), np.gradient(self.sf)
        self.c, self.mh = hd.R_CH @ hd.cg, hd.mass
        self.model = ClubModel.build(club, ModelOptions(n_bend=NB, n_torsion=NT, n_modes=None, gravity=0.0))

    def frame(self, x):
        a, b = x[:NB], x[NB:2 * NB]
        vp, wp = self.b1 @ a, self.b1 @ b
        t = np.stack([np.sqrt(1 - vp**2 - wp**2), vp, wp], 1)
        ax = np.cross(t[:-1], t[1:])
        sn, cs = np.linalg.norm(ax, axis=1), np.einsum("ij,ij->i", t[:-1], t[1:])
        F = np.eye(3)
        for R in Rotation.from_rotvec(ax / np.maximum(sn, 1e-300)[:, None] * np.arctan2(sn, cs)[:, None]).as_matrix():
            F = R @ F  # parallel transport: the minimal rotation taking t_k to t_k+1
        return F @ Rotation.from_rotvec([self.tL @ x[2 * NB:], 0.0, 0.0]).as_matrix(), t, vp, wp

    def energy(self, x, g):
        a, b, c3 = x[:NB], x[NB:2 * NB], x[2 * NB:]
        vp, vpp, wp, wpp = self.d1 @ a, self.d2 @ a, self.d1 @ b, self.d2 @ b
        k2 = vpp**2 + wpp**2
        if self.variant != "shaft2":
            k2 = k2 + (vp * vpp + wp * wpp) ** 2 / (1 - vp**2 - wp**2)
        U = 0.5 * np.sum(self.w * self.EI * k2) + 0.5 * np.sum(self.w * self.GJ * (self.t1 @ c3) ** 2)
        F, t, vpf, wpf = self.frame(x)
        slope2 = vpf**2 + wpf**2
        if self.variant == "shaft2":
            xs = self.sf - np.concatenate([[0.0], np.cumsum(0.25 * (slope2[1:] + slope2[:-1]) * np.diff(self.sf))])
        else:
            xs = self.sc + np.concatenate([[0.0], np.cumsum(0.5 * (t[1:, 0] + t[:-1, 0]) * np.diff(self.sf))])
        r = np.stack([xs, self.b0 @ a, self.b0 @ b], 1)
        if self.variant == "head2":
            m, c = self.model, self.c
            phi, f1 = m.tip_rotation_vector(x), m.raw["J_tip"] @ x
            x_tip = self.L - np.sum(0.25 * (slope2[1:] + slope2[:-1]) * np.diff(self.sf))
            ph = np.array([x_tip, r[-1, 1], r[-1, 2]]) + c + np.cross(phi, c) + 0.5 * np.cross(f1, np.cross(f1, c))
        else:
            ph = r[-1] + F @ self.c
        return U - np.sum(self.ds_f * self.mu_f * (r @ g)) - self.mh * g @ ph

    def solve(self, g):
        """Equilibrium by Newton-like steps with the reduced model's stiffness (gradient by differences)."""
        m = self.model
        d = np.zeros(12)
        d[:3] = -g
        K = m.raw["Ke"] + np.einsum("k,kij->ij", d, m.raw["K"])
        x = m.Phi @ m.quasi_static(d)
        for _ in range(80):
            h = 1e-7
            grad = np.array([(self.energy(x + h * e, g) - self.energy(x - h * e, g)) / (2 * h) for e in np.eye(x.size)])
            dx = np.linalg.solve(K, grad)
            x = x - dx
            if np.abs(dx).max() < 1e-8:
                break
        return x


def main():
    club = get_club("driver-S")
    for g in LOADS:
        rod = solve_static(club, g, rtol=1e-9, steps=2)
        rows = [("exact rod (shooting)", np.degrees(Rotation.from_matrix(rod.Q_tip).as_rotvec()))]
        model = None
        for variant in ("exact", "head2", "shaft2"):
            rr = RitzRod(club, variant)
            model = rr.model
            rows.append((f"Ritz fields, {variant}", np.degrees(Rotation.from_matrix(rr.frame(rr.solve(g))[0]).as_rotvec())))
        d = np.zeros(12)
        d[:3] = -g
        rows.append(("reduced model (second order)", np.degrees(model.tip_rotation_vector(model.Phi @ model.quasi_static(d)))))
        print(f"load {g.tolist()} m/s^2 per kg: tip rotation vector in C, deg      twist    phi_y    phi_z   bend - rod's")
        for name, rv in rows:
            print(f"  {name:<34} {rv[0]:8.3f} {rv[1]:8.3f} {rv[2]:8.3f}   {rv[1] - rows[0][1][1]:+.3f}")


if __name__ == "__main__":
    main()
