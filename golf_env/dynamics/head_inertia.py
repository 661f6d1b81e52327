"""The head's inertial forces to second order in the deflections (a numba kernel of the integrator).

The linear model (``golf_env.dynamics.model``) keeps the head's inertial forces to first order in
the modal coordinates: constant mass, the gyroscopic and inertial stiffness of the moving frame,
and the geometric stiffness of its rigid-body loads acting through its second-order position. Its
kinematics are second order (the foreshortening, the tip rotation ``phi = J q + 1/2 q^T H q``, the
CG swung through ``exp(phi~) c``), so the consistent dynamics also keep the forces *quadratic* in
``(q, qd, qdd)``: the Coriolis force of the head's radial (foreshortening) velocity in the
spinning frame, the Euler and centrifugal forces on its second-order displacement, the
configuration-dependent mass, and their rotational counterparts. This module adds them.

Derivation (C frame; modal q, u = qd; the head of mass ``m``, CG offset ``c`` and inertia ``I0``
about its CG, both in C at rest). Its CG is ``p = p0 + P q + s(q)``, ``P = P_tip - c~ J``, with
the second-order part

    s = 1/2 (q^T H_f q) e_x + phi2 x c + 1/2 phi1 x (phi1 x c),   phi1 = J q,  phi2_a = 1/2 q^T H_a q,

its Jacobian ``P + S(q)`` (``S q'`` = ds/dt), its rotation ``R = exp(phi~)`` with angular velocity
``w = J u + D2(q) u``, ``D2 u = (q^T H_a u)_a + 1/2 phi1 x J u``. d'Alembert on the rigid head,
``Q = -(P + S)^T m a - (J + D2)^T (I_C Omega' + Omega x I_C Omega)`` with ``I_C = R I0 R^T``, expanded
in orders of (q, u, qdd) and truncated after the second: the linear model holds orders 0 and 1, so
the terms added are

    dQ = -m (P^T a2 + S^T a1) - J^T N2 - D2^T N1,     dM = m (P^T S + S^T P) + J^T (I0 D2 + I1 J) + D2^T I0 J,

with ``a1 = E P q + 2 omega x P u``, ``a2 = E s + 2 omega x s' + s''`` (``E x = alpha x x + omega x
(omega x x)``, ``s''`` the part quadratic in u) and ``N1``, ``N2`` the first- and second-order parts
of the head's inertial moment (``I1 = [phi1~, I0]``, ``I2`` the second-order part of ``R I0 R^T``).
The accelerations solve ``(1 + dM) qdd = f + dQ`` by Cholesky (dM is first order in q: its norm
reaches 0.3-0.4 of the unit modal mass on hard swings of a soft shaft). A test checks dQ and dM against the
second-order Taylor coefficients of the exact rigid-body force on the same kinematics.

Cubic terms are left out on purpose: the kinematics are exact to second order only, and keeping the
cubic part of the head's force on them (a consistent expansion needs third-order kinematics for
that) moves club speed 0.06-0.3 m/s further from the beam-element reference.
"""

from __future__ import annotations

import numpy as np

from golf_env.dynamics.cholesky import factor, solve
from golf_env.geometry import skew

try:
    import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


def _mat(I, x0, x1, x2):
    return (I[0, 0] * x0 + I[0, 1] * x1 + I[0, 2] * x2, I[1, 0] * x0 + I[1, 1] * x1 + I[1, 2] * x2,
            I[2, 0] * x0 + I[2, 1] * x1 + I[2, 2] * x2)


def _comm(f0, f1, f2, I0, out):
    """out = phi~ I0 - I0 phi~ (3, 3)."""
    for j in range(3):
        # phi~ (I0 e_j) - I0 (phi x e_j)
        a0, a1, a2 = _cross(f0, f1, f2, I0[0, j], I0[1, j], I0[2, j])
        e0 = 1.0 if j == 0 else 0.0
        e1 = 1.0 if j == 1 else 0.0
        e2 = 1.0 if j == 2 else 0.0
        b0, b1, b2 = _cross(f0, f1, f2, e0, e1, e2)
        b0, b1, b2 = _mat(I0, b0, b1, b2)
        out[0, j] = a0 - b0
        out[1, j] = a1 - b1
        out[2, j] = a2 - b2


def head_second_order(L, q, v, dn, hm, hc, hI, hP, hJ, hH, hT, acc, scr, I1, I2):
    """Add the head's second-order inertial forces to every lane's accelerations (in place).

    q, v, acc: flat lane blocks (entry i of lane l at i L + l); acc holds the linear model's
    accelerations f on entry and ``(1 + dM)^-1 (f + dQ)`` on exit. dn: the stage's drive (15 per lane,
    coefficient k of lane l at k L + l): alpha (3:6) and omega (12:15) are read. hm (kg), hc (3,) CG
    offset in C (m), hI (3, 3) inertia in C (kg m^2), hP (3, m) tip translation, hJ (3, m) tip
    rotation, hH (4, m, m) foreshortening and rotation Hessians (``ClubModel.point_map(cg)``), hT
    (m, m, m) the mass change per coordinate (``mass_tensor``).
    scr, I1 and I2: ``scratch_views`` (a (21 + m, m) block, two (3, 3)). A lane whose mass matrix is not positive definite
    (a deflection far outside the model's range) gets NaN accelerations, which the integrator flags
    as divergence.
    """
    m = hJ.shape[1]
    c0, c1, c2 = hc[0], hc[1], hc[2]
    for l in range(L):
        for i in range(m):
            scr[8, i] = q[i * L + l]
            scr[9, i] = v[i * L + l]
        # Hessian products: rows 0-3 H_k q, rows 4-7 H_k u (eight independent sums: no latency chain)
        for j in range(m):
            s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
            for i in range(m):
                qi, ui = scr[8, i], scr[9, i]
                h0, h1, h2, h3 = hH[0, j, i], hH[1, j, i], hH[2, j, i], hH[3, j, i]
                s0 += h0 * qi
                s1 += h1 * qi
                s2 += h2 * qi
                s3 += h3 * qi
                s4 += h0 * ui
                s5 += h1 * ui
                s6 += h2 * ui
                s7 += h3 * ui
            scr[0, j], scr[1, j], scr[2, j], scr[3, j] = s0, s1, s2, s3
            scr[4, j], scr[5, j], scr[6, j], scr[7, j] = s4, s5, s6, s7
        p10 = p11 = p12 = 0.0  # phi1 = J q
        w10 = w11 = w12 = 0.0  # omega1 = J u
        t0 = t1 = t2 = 0.0  # P_tip q
        r0 = r1 = r2 = 0.0  # P_tip u
        fq = fu = fuu = 0.0
        f20 = f21 = f22 = 0.0  # phi2 = 1/2 q^T H_a q
        g10 = g11 = g12 = 0.0  # q^T H_a u
        g20 = g21 = g22 = 0.0  # u^T H_a u
        for j in range(m):
            qj, uj = scr[8, j], scr[9, j]
            p10 += hJ[0, j] * qj
            p11 += hJ[1, j] * qj
            p12 += hJ[2, j] * qj
            w10 += hJ[0, j] * uj
            w11 += hJ[1, j] * uj
            w12 += hJ[2, j] * uj
            t0 += hP[0, j] * qj
            t1 += hP[1, j] * qj
            t2 += hP[2, j] * qj
            r0 += hP[0, j] * uj
            r1 += hP[1, j] * uj
            r2 += hP[2, j] * uj
            fq += qj * scr[0, j]
            fu += uj * scr[0, j]
            fuu += uj * scr[4, j]
            f20 += 0.5 * qj * scr[1, j]
            f21 += 0.5 * qj * scr[2, j]
            f22 += 0.5 * qj * scr[3, j]
            g10 += uj * scr[1, j]
            g11 += uj * scr[2, j]
            g12 += uj * scr[3, j]
            g20 += uj * scr[5, j]
            g21 += uj * scr[6, j]
            g22 += uj * scr[7, j]
        # (the frame's translational acceleration A acts only through S q: the linear model's geometric stiffness)
        al0, al1, al2 = dn[3 * L + l], dn[4 * L + l], dn[5 * L + l]
        o0, o1, o2 = dn[12 * L + l], dn[13 * L + l], dn[14 * L + l]
        # second-order CG displacement s, its rate s' and the u-quadratic part of s''
        pc0, pc1, pc2 = _cross(p10, p11, p12, c0, c1, c2)  # phi1 x c
        wc0, wc1, wc2 = _cross(w10, w11, w12, c0, c1, c2)  # omega1 x c
        x0, x1, x2 = _cross(p10, p11, p12, pc0, pc1, pc2)
        y0, y1, y2 = _cross(f20, f21, f22, c0, c1, c2)
        s0, s1, s2 = 0.5 * fq + y0 + 0.5 * x0, y1 + 0.5 * x1, y2 + 0.5 * x2
        x0, x1, x2 = _cross(w10, w11, w12, pc0, pc1, pc2)
        y0, y1, y2 = _cross(p10, p11, p12, wc0, wc1, wc2)
        z0, z1, z2 = _cross(g10, g11, g12, c0, c1, c2)
        sd0, sd1, sd2 = fu + z0 + 0.5 * (x0 + y0), z1 + 0.5 * (x1 + y1), z2 + 0.5 * (x2 + y2)
        x0, x1, x2 = _cross(w10, w11, w12, wc0, wc1, wc2)
        z0, z1, z2 = _cross(g20, g21, g22, c0, c1, c2)
        sdd0, sdd1, sdd2 = fuu + z0 + x0, z1 + x1, z2 + x2
        # a2 = E s + 2 omega x s' + s''
        x0, x1, x2 = _cross(o0, o1, o2, s0, s1, s2)
        y0, y1, y2 = _cross(o0, o1, o2, x0, x1, x2)
        z0, z1, z2 = _cross(al0, al1, al2, s0, s1, s2)
        x0, x1, x2 = _cross(o0, o1, o2, sd0, sd1, sd2)
        a20, a21, a22 = z0 + y0 + 2.0 * x0 + sdd0, z1 + y1 + 2.0 * x1 + sdd1, z2 + y2 + 2.0 * x2 + sdd2
        # a1 = E (P q) + 2 omega x (P u), P q = P_tip q + phi1 x c
        e0, e1, e2 = t0 + pc0, t1 + pc1, t2 + pc2
        x0, x1, x2 = _cross(o0, o1, o2, e0, e1, e2)
        y0, y1, y2 = _cross(o0, o1, o2, x0, x1, x2)
        z0, z1, z2 = _cross(al0, al1, al2, e0, e1, e2)
        x0, x1, x2 = _cross(o0, o1, o2, r0 + wc0, r1 + wc1, r2 + wc2)
        a10, a11, a12 = z0 + y0 + 2.0 * x0, z1 + y1 + 2.0 * x1, z2 + y2 + 2.0 * x2
        # the head's inertial moment, first (N1) and second (N2) order parts
        _comm(p10, p11, p12, hI, I1)
        _comm(f20, f21, f22, hI, I2)
        for j in range(3):  # + 1/2 phi1~^2 I0 + 1/2 I0 phi1~^2 - phi1~ I0 phi1~, column j
            ej0 = 1.0 if j == 0 else 0.0
            ej1 = 1.0 if j == 1 else 0.0
            ej2 = 1.0 if j == 2 else 0.0
            b0, b1, b2 = _cross(p10, p11, p12, hI[0, j], hI[1, j], hI[2, j])
            b0, b1, b2 = _cross(p10, p11, p12, b0, b1, b2)  # phi1~^2 I0 e_j
            d0, d1, d2 = _cross(p10, p11, p12, ej0, ej1, ej2)
            k0, k1, k2 = _cross(p10, p11, p12, d0, d1, d2)
            k0, k1, k2 = _mat(hI, k0, k1, k2)  # I0 phi1~^2 e_j
            n0, n1, n2 = _mat(hI, d0, d1, d2)
            n0, n1, n2 = _cross(p10, p11, p12, n0, n1, n2)  # phi1~ I0 phi1~ e_j
            I2[0, j] += 0.5 * (b0 + k0) - n0
            I2[1, j] += 0.5 * (b1 + k1) - n1
            I2[2, j] += 0.5 * (b2 + k2) - n2
        wv0 = g10 + 0.5 * (p11 * w12 - p12 * w11)  # w2 = D2 u
        wv1 = g11 + 0.5 * (p12 * w10 - p10 * w12)
        wv2 = g12 + 0.5 * (p10 * w11 - p11 * w10)
        Io0, Io1, Io2 = _mat(hI, o0, o1, o2)
        x0, x1, x2 = _cross(o0, o1, o2, w10, w11, w12)  # omega x omega1
        n10, n11, n12 = _mat(hI, x0, x1, x2)
        y0, y1, y2 = _mat(I1, al0, al1, al2)
        n10, n11, n12 = n10 + y0, n11 + y1, n12 + y2
        z0, z1, z2 = _mat(hI, w10, w11, w12)
        k0, k1, k2 = _mat(I1, o0, o1, o2)
        y0, y1, y2 = _cross(o0, o1, o2, z0 + k0, z1 + k1, z2 + k2)
        n10, n11, n12 = n10 + y0, n11 + y1, n12 + y2
        y0, y1, y2 = _cross(w10, w11, w12, Io0, Io1, Io2)
        n10, n11, n12 = n10 + y0, n11 + y1, n12 + y2
        # N2 = I0 (omega x w2 + g2) + I1 (omega x omega1) + I2 alpha + omega x (I0 w2 + I1 omega1 + I2 omega)
        #      + omega1 x (I0 omega1 + I1 omega) + w2 x I0 omega
        y0, y1, y2 = _cross(o0, o1, o2, wv0, wv1, wv2)
        n20, n21, n22 = _mat(hI, y0 + g20, y1 + g21, y2 + g22)
        y0, y1, y2 = _mat(I1, x0, x1, x2)
        n20, n21, n22 = n20 + y0, n21 + y1, n22 + y2
        y0, y1, y2 = _mat(I2, al0, al1, al2)
        n20, n21, n22 = n20 + y0, n21 + y1, n22 + y2
        b0, b1, b2 = _mat(hI, wv0, wv1, wv2)
        d0, d1, d2 = _mat(I1, w10, w11, w12)
        e0, e1, e2 = _mat(I2, o0, o1, o2)
        y0, y1, y2 = _cross(o0, o1, o2, b0 + d0 + e0, b1 + d1 + e1, b2 + d2 + e2)
        n20, n21, n22 = n20 + y0, n21 + y1, n22 + y2
        y0, y1, y2 = _cross(w10, w11, w12, z0 + k0, z1 + k1, z2 + k2)
        n20, n21, n22 = n20 + y0, n21 + y1, n22 + y2
        y0, y1, y2 = _cross(wv0, wv1, wv2, Io0, Io1, Io2)
        n20, n21, n22 = n20 + y0, n21 + y1, n22 + y2
        # dQ = -m (P^T a2 + S^T a1) - J^T N2 - D2^T N1, as coefficients of the rows of P_tip, J, H_f q, H_a q:
        #   P^T x = P_tip^T x + J^T (c x x);  D2^T y = sum_a y_a H_a q + 1/2 J^T (y x phi1);
        #   S^T x = x_0 H_f q + sum_a (c x x)_a H_a q + 1/2 J^T ((phi1.c) x + (phi1.x) c - 2 (c.x) phi1)
        cp = p10 * c0 + p11 * c1 + p12 * c2
        ca1 = c0 * a10 + c1 * a11 + c2 * a12
        pa1 = p10 * a10 + p11 * a11 + p12 * a12
        ta0, ta1, ta2 = _cross(c0, c1, c2, a20, a21, a22)
        tb0, tb1, tb2 = _cross(c0, c1, c2, a10, a11, a12)
        tn0, tn1, tn2 = _cross(n10, n11, n12, p10, p11, p12)
        vj0 = -hm * (ta0 + 0.5 * (cp * a10 + pa1 * c0 - 2.0 * ca1 * p10)) - n20 - 0.5 * tn0
        vj1 = -hm * (ta1 + 0.5 * (cp * a11 + pa1 * c1 - 2.0 * ca1 * p11)) - n21 - 0.5 * tn1
        vj2 = -hm * (ta2 + 0.5 * (cp * a12 + pa1 * c2 - 2.0 * ca1 * p12)) - n22 - 0.5 * tn2
        gf = -hm * a10
        gh0, gh1, gh2 = -hm * tb0 - n10, -hm * tb1 - n11, -hm * tb2 - n12
        for j in range(m):
            scr[10, j] = acc[j * L + l] - hm * (hP[0, j] * a20 + hP[1, j] * a21 + hP[2, j] * a22) + (
                hJ[0, j] * vj0 + hJ[1, j] * vj1 + hJ[2, j] * vj2) + scr[0, j] * gf + (
                scr[1, j] * gh0 + scr[2, j] * gh1 + scr[3, j] * gh2)
        # (1 + dM) qdd = f + dQ: dM is linear in q, dM = sum_r q_r hT[r] (``mass_tensor``; lower triangle)
        for i in range(m):
            for j in range(i + 1):
                scr[21 + i, j] = 0.0
            scr[21 + i, i] = 1.0
        for r in range(m):
            qr = scr[8, r]
            for i in range(m):
                for j in range(i + 1):
                    scr[21 + i, j] += qr * hT[r, i, j]
        if not factor(scr[21:21 + m], scr[11], m):  # not positive definite: far outside the model's range
            for j in range(m):
                acc[j * L + l] = np.nan  # flagged as divergence by the integrator
            continue
        solve(scr[21:21 + m], scr[11], scr[10], m)
        for j in range(m):
            acc[j * L + l] = scr[10, j]


def unpack(hp, m):
    """(hm, hc, hI, hP, hJ, hH, hT) views of a ``head_pack`` for m modes (hm = 0 and empty arrays when off)."""
    hm = hp[0]
    k = 1 if hm > 0.0 else 0
    sizes = (3 * k, 9 * k, 3 * m * k, 3 * m * k, 4 * m * m * k, m * m * m * k)
    o = 1
    c = hp[o: o + sizes[0]]
    o += sizes[0]
    i0 = hp[o: o + sizes[1]].reshape((3 * k, 3 * k))
    o += sizes[1]
    p = hp[o: o + sizes[2]].reshape((3 * k, m * k))
    o += sizes[2]
    j = hp[o: o + sizes[3]].reshape((3 * k, m * k))
    o += sizes[3]
    h = hp[o: o + sizes[4]].reshape((4 * k, m * k, m * k))
    o += sizes[4]
    t = hp[o: o + sizes[5]].reshape((m * k, m * k, m * k))
    return hm, c, i0, p, j, h, t


def scratch_size(hp, m):
    """Length of the flat buffer ``scratch_views`` lays out (1 when off)."""
    return (21 + m) * m + 18 if hp[0] > 0.0 else 1


def scratch_views(buf, m):
    """(block (21 + m, m), I1 (3, 3), I2 (3, 3)) as views of one flat buffer."""
    if m == 0:  # off: empty views
        return buf[:0].reshape((21, 0)), buf[:0].reshape((0, 0)), buf[:0].reshape((0, 0))
    o = (21 + m) * m
    return buf[:o].reshape((21 + m, m)), buf[o:o + 9].reshape((3, 3)), buf[o + 9:o + 18].reshape((3, 3))


if _HAVE_NUMBA:
    _inline = numba.njit(cache=True, inline="always")
    _cross = _inline(_cross)
    _mat = _inline(_mat)
    _comm = _inline(_comm)
    # called once per stage and chunk of lanes, not inlined: inlined in the integrator's five stage calls
    # of two kernels it tripled their compile time
    head_second_order = numba.njit(cache=True, fastmath={"reassoc", "contract", "arcp"})(head_second_order)
    _head_second_order_call = head_second_order
    unpack = numba.njit(cache=True)(unpack)
    scratch_size = numba.njit(cache=True)(scratch_size)
    scratch_views = numba.njit(cache=True)(scratch_views)
else:  # pragma: no cover
    _head_second_order_call = head_second_order



def mass_tensor(m_h, c, I0, P_tip, J, H) -> np.ndarray:
    """T (m, m, m) with the head's mass change ``dM(q) = sum_r q_r T[r]`` (dM is linear in q):
    ``dM = m_h (P^T S + S^T P) + J^T Y + Y^T J``, ``Y = I0 D2 + 1/2 I1 J``, for q = e_r; P = P_tip - c~ J,
    S e_j = (H_f q)_j e_x + h_j x c + 1/2 (J_j x (phi1 x c) + phi1 x (J_j x c)),
    D2 e_j = h_j + 1/2 phi1 x J_j, I1 = phi1~ I0 - I0 phi1~, phi1 = J e_r, h_j = ((H_a q)_j)_a."""
    m = J.shape[1]
    P = P_tip + np.cross(J.T, c).T  # P e_j = P_tip e_j + J e_j x c
    T = np.zeros((m, m, m))
    for r in range(m):
        f1 = J[:, r]
        hf, hp = H[0][:, r], H[1:][:, :, r]  # (m,), (3, m)
        pc = np.cross(f1, c)
        S = (np.outer(np.array([1.0, 0.0, 0.0]), hf) + np.cross(hp.T, c).T
             + 0.5 * (np.cross(J.T, pc).T + np.cross(f1, np.cross(J.T, c)).T))
        D2 = hp + 0.5 * np.cross(f1, J.T).T
        I1 = skew(f1) @ I0 - I0 @ skew(f1)
        Y = I0 @ D2 + 0.5 * I1 @ J
        T[r] = m_h * (P.T @ S + S.T @ P) + J.T @ Y + Y.T @ J
    return T


def head_arrays(model) -> tuple:
    """(hm, hc, hI, hP, hJ, hH, hT) of ``head_second_order`` for a ``ClubModel``; hm = 0 when the model's
    ``second_order_inertia`` is off (the kernel then skips the head's terms)."""
    raw = model.raw
    cg = model.point_map(model.club.head.cg)
    o = model.options
    hm = float(model.club.head.mass) if o.second_order_inertia and not o.exact_head else 0.0
    hI = np.ascontiguousarray(raw["IC"], dtype=float)
    return (hm, cg.c, hI, cg.P, cg.J, cg.H, np.ascontiguousarray(mass_tensor(hm, cg.c, hI, cg.P, cg.J, cg.H)))


def head_pack(model) -> np.ndarray:
    """``head_arrays`` packed in one flat array (the integrator's argument: one array unboxes faster
    than seven); ``unpack`` returns the views. Just [0.0] when the terms are off."""
    a = head_arrays(model)
    if a[0] == 0.0:
        return np.zeros(1)
    return np.concatenate([np.array([a[0]])] + [np.ravel(x) for x in a[1:]])


def accelerations(model, q, qd, drive, f) -> np.ndarray:
    """``(1 + dM)^-1 (f + dQ)`` for one state: modal q, qd (m,), drive coefficients (15,) and the
    linear model's accelerations f (m,) (the kernel's evaluation, for tests and diagnostics)."""
    hm, hc, hI, hP, hJ, hH, hT = head_arrays(model)
    acc = np.array(f, dtype=float)
    m = acc.size
    if hm == 0.0:  # switched off: the kernel adds nothing (integrator._accel)
        return acc
    scr, I1, I2 = scratch_views(np.zeros((21 + m) * m + 18), m)
    _head_second_order_call(1, np.asarray(q, dtype=float), np.asarray(qd, dtype=float),
                            np.asarray(drive, dtype=float), hm, hc, hI, hP, hJ, hH, hT, acc, scr, I1, I2)
    return acc
