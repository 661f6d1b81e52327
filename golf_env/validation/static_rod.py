"""A geometrically exact static reference: the club as a Kirchhoff rod with the rigid head, under a
uniform load field, solved by shooting (no small-deflection assumption anywhere).

It shares only the club spec with ``golf_env.dynamics``: it checks the reduced model's second-order
kinematics (foreshortening, the tip rotation to second order, the moment-slope twist coupling) in
quasi-static equilibrium, where both models must agree to third order in the deflection.

Rod (C frame, arc length s from the butt; the hands clamp [0, s_c]): position r(s), section rotation
Q(s) (columns: the section's x, y, z axes in C), internal force n(s) and moment m(s) that the part
beyond s exerts on the part before it (C components). Inextensible and unshearable:

    r' = Q e1,   Q' = Q k~,   k = D^-1 Q^T m,   n' = -mu(s) g,   m' = -r' x n

with D = diag(GJ, [[Dww, -Dvw], [-Dvw, Dvv]]) the section stiffness in the section frame (the same
EI_y / EI_z / spine convention as the club spec). ``g`` is the load per unit mass (m/s^2, C frame; the
reduced model's ``-A``). Clamp: r(s_c) = (s_c, 0, 0), Q(s_c) = I. Tip: the head, rigid on the tip
section, carries the load m_h g at its CG, so n(L) = m_h g and m(L) = (Q(L) c) x m_h g with c the
CG offset in C at rest (``R_CH cg``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import root


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


@dataclass(frozen=True)
class RodSolution:
    """Tip of the loaded rod: position (3,) and section rotation Q (3, 3) in C, and the head's CG (3,)."""

    tip: np.ndarray
    Q_tip: np.ndarray
    cg: np.ndarray
    residual: float


def _section_stiffness(shaft, s):
    """The section stiffness D (3, 3) mapping the section-frame curvature (twist, about y, about z) to
    the moment: the body curvature about y is -w'' and about z is v'' (small strains)."""
    Dvv, Dww, Dvw = (float(x) for x in shaft.bending_stiffness(s))
    return np.array([[float(shaft.GJ(s)), 0.0, 0.0], [0.0, Dww, -Dvw], [0.0, -Dvw, Dvv]])


def solve_static(club, load_per_mass, rtol: float = 1e-11, steps: int = 8) -> RodSolution:
    """Equilibrium of the clamped club under the uniform load field ``load_per_mass`` (3,) in C,
    reached by load continuation in ``steps`` (each shooting solve starts from the previous one)."""
    shaft, head = club.shaft, club.head
    g_full = np.asarray(load_per_mass, dtype=float)
    c = head.R_CH @ head.cg
    x = None
    for frac in np.linspace(1.0 / steps, 1.0, steps):
        sol, x = _solve(shaft, head, c, frac * g_full, rtol, x)
    return sol


def _solve(shaft, head, c, g, rtol, x0):
    sc, L = shaft.clamp, shaft.length
    F_h = head.mass * g

    def rhs(s, y):
        Q = y[3:12].reshape(3, 3)
        n, mom = y[12:15], y[15:18]
        k = np.linalg.solve(_section_stiffness(shaft, s), Q.T @ mom)
        t = Q[:, 0]
        return np.concatenate([t, (Q @ _skew(k)).ravel(), -float(shaft.mass_per_length(s)) * g, -np.cross(t, n)])

    def shoot(x):
        y0 = np.concatenate([[sc, 0.0, 0.0], np.eye(3).ravel(), x[:3], x[3:]])
        sol = solve_ivp(rhs, (sc, L), y0, method="DOP853", rtol=rtol, atol=1e-13)
        return sol.y[:, -1]

    def residual(x):
        y = shoot(x)
        Q = y[3:12].reshape(3, 3)
        return np.concatenate([y[12:15] - F_h, y[15:18] - np.cross(Q @ c, F_h)])

    if x0 is None:  # the undeformed rod's statics
        xs = np.linspace(sc, L, 401)
        w = np.gradient(xs) * shaft.mass_per_length(xs)
        n0 = F_h + w.sum() * g
        m0 = np.cross(np.array([L - sc, 0.0, 0.0]) + c, F_h) + np.cross(
            np.stack([xs - sc, 0 * xs, 0 * xs], axis=1), w[:, None] * g).sum(axis=0)
        x0 = np.concatenate([n0, m0])
    sol = root(residual, x0, method="hybr", tol=1e-14)
    res = float(np.abs(residual(sol.x)).max())
    if res > 1e-6:
        raise RuntimeError(f"static rod: shooting did not converge (residual {res:.2e})")
    y = shoot(sol.x)
    Q = y[3:12].reshape(3, 3)
    return RodSolution(tip=y[:3], Q_tip=Q, cg=y[:3] + Q @ c, residual=res), sol.x
