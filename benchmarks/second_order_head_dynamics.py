"""Experiment for the validation issue: the reduced model plus the head's second-order inertial forces,
integrated in Python (DOP853), to test whether the speed gap to the beam-element reference is the
second-order dynamics of the head (foreshortening and rotation of its CG: E s, 2 omega x s', s'' and
their Jacobian terms).

    python benchmarks/second_order_head_dynamics.py [CLUB] [1|0]

Measured (default swing, no damping, from rest; reference: 32 beam elements, 1e-4 s):
  driver-S  linear 46.451   with the head's second-order terms 46.596   reference 46.562 m/s
  driver-L  linear 48.103   with the head's second-order terms 48.644   reference 48.481 m/s
The head's terms carry most of the gap (and overshoot on the soft shaft: the shaft's own
second-order inertia and the head's rotational terms are not in this experiment).
"""
import sys, numpy as np
from dataclasses import replace
from scipy.integrate import solve_ivp
from golf_env.club import ClubSpec
from golf_env.club.catalog import get_club
from golf_env.dynamics.model import ClubModel, ModelOptions, _EYE
from golf_env.dynamics.outputs import head_point
from golf_env.motion import DefaultSwing
from golf_env.constants import BALL_RADIUS
from golf_env.geometry import skew
name = sys.argv[1] if len(sys.argv) > 1 else "driver-S"
extra = sys.argv[2] != "0" if len(sys.argv) > 2 else True
c0 = get_club(name); club = ClubSpec(c0.name, replace(c0.shaft, damping_ratio=0.0), c0.head)
m = ClubModel.build(club, ModelOptions(n_modes=12))
raw, Phi = m.raw, m.Phi
cC, J, Hf, Hp = raw["cC"], raw["J_tip"], raw["H_fore"], raw["H_phi"]
n = raw["n"]
Hh = np.zeros((3, n, n)); Hh[0] = Hf
for i in range(3):
    e = _EYE[i]; Hphi = 0.5 * (np.outer(e, cC) + np.outer(cC, e)) - cC[i] * _EYE
    Hh[i] += J.T @ Hphi @ J + np.einsum("a,anm->nm", np.cross(_EYE, cC)[:, i], Hp)
Hm = np.einsum("ia,kij,jb->kab", Phi, Hh, Phi)
Ph = raw["P_el"][-1] @ Phi
mh = club.head.mass
swing = DefaultSwing()
def rhs(t, y):
    k = swing.kinematics(np.array([t]))
    d = k.drive(m.options.gravity)[0]
    q, qd = y[:m.n_modes], y[m.n_modes:]
    Keff, G, F = m.system_matrices(d)
    f = F - Keff @ q - G @ qd
    Meff = np.eye(m.n_modes)
    if extra:
        om = d[12:15]
        al = d[3:6]
        Om = skew(om)
        E = skew(al) + Om @ Om
        s = 0.5 * np.einsum("a,kab,b->k", q, Hm, q)
        sd = np.einsum("a,kab,b->k", q, Hm, qd)
        sdd2 = np.einsum("a,kab,b->k", qd, Hm, qd)
        Hq = np.einsum("kab,b->ka", Hm, q)  # (3, m)
        f = f + Ph.T @ (-mh * (E @ s + 2 * np.cross(om, sd) + sdd2)) + Hq.T @ (-mh * (E @ (Ph @ q) + 2 * np.cross(om, Ph @ qd)))
        Meff = Meff + mh * (Ph.T @ Hq + Hq.T @ Ph)
    qdd = np.linalg.solve(Meff, f)
    return np.concatenate([qd, qdd])
t_end = 0.29
sol = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * m.n_modes), method="DOP853", rtol=1e-9, atol=1e-12, dense_output=True, max_step=2e-4)
ts = np.arange(0.2, t_end, 1e-4)
Y = sol.sol(ts).T
kin = swing.kinematics(ts)
fc, fv = head_point(m, kin, Y[:, :m.n_modes], Y[:, m.n_modes:], kin.drive(m.options.gravity), club.head.face_center)
g = fc[:, 0] + BALL_RADIUS
i = np.nonzero((g[:-1] < 0) & (g[1:] >= 0))[0][0]; u = -g[i] / (g[i+1] - g[i])
v = (1-u) * fv[i] + u * fv[i+1]
print(name, "extra" if extra else "linear", "speed", np.linalg.norm(v).round(4), "t", ts[i] + u * 1e-4)
