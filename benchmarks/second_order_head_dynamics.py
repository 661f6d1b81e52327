"""Experiment for the validation issue: the reduced model plus the second-order inertial forces of the
head (and, at level 2, of the shaft's own mass), integrated in Python (DOP853), to test whether the
speed gap to the beam-element reference is the second-order dynamics: for each element with
position p0 + P q + s(q), s_i = 1/2 q^T H_i q, the forces quadratic in (q, qd) that a linear model
drops, P^T (-m (E s + 2 omega x s' + qd^T H qd)) + (H q)^T (-m (E P q + 2 omega x P qd)), and the
configuration-dependent mass m (P^T H q + (H q)^T P).

    python benchmarks/second_order_head_dynamics.py [CLUB] [0|1|2]   (linear | + head | + head and shaft)

Measured (default swing, no damping, from rest, 12 modes; reference: 32 beam elements, 1e-4 s), m/s:
  driver-S  linear 46.451   + head 46.596   + head and shaft 46.602   reference 46.562
  driver-L  linear 48.103   + head 48.644   + head and shaft 48.667   reference 48.481
The head's terms carry most of the gap; the shaft's add little. On the soft shaft they overshoot
by 0.19 m/s (its 7 deg of droop and 3.7 deg of bend loft: third order, or the head's rotational
second-order terms, which this experiment leaves out).
"""
import sys, numpy as np
from scipy.integrate import solve_ivp
from golf_env.club.catalog import get_club
from golf_env.dynamics.model import ClubModel, ModelOptions, _EYE
from golf_env.dynamics.outputs import head_point
from golf_env.motion import DefaultSwing
from golf_env.validation.compare import undamped
from golf_env.constants import BALL_RADIUS
from golf_env.geometry import skew
name = sys.argv[1] if len(sys.argv) > 1 else "driver-S"
#: 0: the linear model; 1: plus the head's second-order terms; 2: plus the shaft's too
level = int(sys.argv[2]) if len(sys.argv) > 2 else 1
extra = level > 0
club = undamped(get_club(name))
m = ClubModel.build(club, ModelOptions(n_modes=12))
raw, Phi = m.raw, m.Phi
cC, J, Hf, Hp = raw["cC"], raw["J_tip"], raw["H_fore"], raw["H_phi"]
n = raw["n"]
Hh = np.zeros((3, n, n)); Hh[0] = Hf
for i in range(3):
    e = _EYE[i]; Hphi = 0.5 * (np.outer(e, cC) + np.outer(cC, e)) - cC[i] * _EYE
    Hh[i] += J.T @ Hphi @ J + np.einsum("a,anm->nm", np.cross(_EYE, cC)[:, i], Hp)
# elements: (mass, P (3, m), H (3, m, m)) in modal coordinates; the head first
elements = [(club.head.mass, raw["P_el"][-1] @ Phi, np.einsum("ia,kij,jb->kab", Phi, Hh, Phi))]
if level > 1:  # shaft Gauss points: x = s - 1/2 int_clamp^s (v'^2 + w'^2)
    from golf_env.dynamics.basis import ShapeBasis
    nb = m.options.n_bend
    bend = ShapeBasis(nb, 2, club.shaft.clamp, club.shaft.length)
    fine = np.linspace(club.shaft.clamp, club.shaft.length, 2001)
    dps = bend(fine, 1)
    cum = np.concatenate([np.zeros((1, nb, nb)), np.cumsum(0.5 * (np.einsum("qi,qj->qij", dps[1:], dps[1:]) +
                          np.einsum("qi,qj->qij", dps[:-1], dps[:-1])) * np.diff(fine)[:, None, None], axis=0)])
    for e, se in enumerate(raw["s"]):
        D = np.array([[np.interp(se, fine, cum[:, i, j]) for j in range(nb)] for i in range(nb)])
        H = np.zeros((3, n, n))
        H[0][:nb, :nb] = -D
        H[0][nb:2 * nb, nb:2 * nb] = -D
        elements.append((raw["m_el"][e], raw["P_el"][e] @ Phi, np.einsum("ia,kij,jb->kab", Phi, H, Phi)))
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
        for me, Pe, He in elements:
            s = 0.5 * np.einsum("a,kab,b->k", q, He, q)
            sd = np.einsum("a,kab,b->k", q, He, qd)
            sdd2 = np.einsum("a,kab,b->k", qd, He, qd)
            Hq = np.einsum("kab,b->ka", He, q)  # (3, m)
            f = f + Pe.T @ (-me * (E @ s + 2 * np.cross(om, sd) + sdd2)) + Hq.T @ (
                -me * (E @ (Pe @ q) + 2 * np.cross(om, Pe @ qd)))
            Meff = Meff + me * (Pe.T @ Hq + Hq.T @ Pe)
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
print(name, ["linear", "head second order", "head and shaft second order"][level], "speed", np.linalg.norm(v).round(4),
      "t", round(ts[i] + u * 1e-4, 5))
