"""The head on its exact tip pose and the shaft's exact potential energy (a numba kernel of the integrator).

``ModelOptions(exact_head=True)``. The reduced model's Ritz fields are the lateral displacements
v(s), w(s) at arclength s and the twist theta(s) relative to the parallel-transported (Bishop) frame.
For an inextensible rod they fix the tip's pose exactly, in closed form:

* position ``(s_c + int sqrt(1 - v'^2 - w'^2) ds, v(L), w(L))``;
* frame ``F = R_min(t) R_x(psi)``: ``R_min`` the minimal rotation from x_C to the tip tangent
  ``t = (c, y, z)``, ``y = v'(L)``, ``z = w'(L)``, ``c = sqrt(1 - y^2 - z^2)``,
  ``R_min = [[c, -y, -z], [y, 1 - k y^2, -k y z], [z, -k y z, 1 - k z^2]]``, ``k = 1 / (1 + c)``,
  and ``psi = theta(L) + Omega`` with the holonomy ``Omega = int (v' w'' - w' v'') / (1 + sqrt(1 - v'^2
  - w'^2)) ds`` (whose leading term is the second-order model's kinematic twist).

So the head is treated as an exact rigid body in the tip's six coordinates ``z = (x, v, w, y, z,
psi)``: its angular velocity ``t x t' + (beta + psi') t`` with ``beta = -(y z' - z y') / (1 + c)``,
d'Alembert's force and mass in z, mapped to the modes by the Jacobian ``Z = dz/dq`` (rows of x and
Omega from a Gauss loop, the others constant), with the u-quadratic parts of x'' and Omega''. The
shaft's potential is exact too: its bending energy ``1/2 EI |t'|^2`` (the linear model keeps v''^2 +
w''^2) and its own axial tension's work through the exact foreshortening; the head's load acts through
its exact position. Everything else (the shaft's inertia, gyroscopic and geometric terms) is the linear
model without its head, whose matrices the integrator then uses. The accelerations solve
``(M_shaft + Z^T M_z Z) qdd = f_shaft + dU + Z^T Q_z`` by Cholesky.

``tests/test_exact_head.py`` checks this kernel against an independent transported-frame evaluation;
``benchmarks/head_models.py`` sets it beside the first- and second-order heads against the beam elements.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from golf_env.dynamics.basis import ShapeBasis
from golf_env.dynamics.cholesky import factor, solve
from golf_env.dynamics.model import assemble_raw

try:
    import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

#: Gauss points of the tip integrals and the shaft's exact potential
N_GAUSS = 10
# header of the packed arrays: mass, n_raw, n_bend, n_torsion, n_gauss, clamp station
_H = 6


def exact_pack(model) -> np.ndarray:
    """The kernel's arrays for a ``ClubModel`` in one flat array ([0.0] when ``exact_head`` is off):
    header, CG offset c (3) and inertia (3, 3) in C, Phi (n, m), tip rows in modes (v, w, v', w', theta)
    (5, m), Gauss weights, slopes and curvatures of the bending functions (ng, nb) x 2, EI (ng), the
    shaft's own tension per drive coefficient (12, ng), and the shaft-only mass matrix (m, m)."""
    if not model.options.exact_head:
        return np.zeros(1)
    club, opt, raw, Phi = model.club, model.options, model.raw, model.Phi
    sh, nb, nt = club.shaft, opt.n_bend, opt.n_torsion
    bare = _bare(model)
    g = assemble_raw(sh, _massless(club.head), dataclasses.replace(opt, n_quad=N_GAUSS))
    B, T = ShapeBasis(nb, 2, sh.clamp, sh.length), ShapeBasis(nt, 1, sh.clamp, sh.length)
    sL = np.array([sh.length])
    rows = np.zeros((5, Phi.shape[0]))
    rows[0, :nb] = B(sL)[0]
    rows[1, nb:2 * nb] = B(sL)[0]
    rows[2, :nb] = B(sL, 1)[0]
    rows[3, nb:2 * nb] = B(sL, 1)[0]
    rows[4, 2 * nb:] = T(sL)[0]
    Dvv, Dww, _ = sh.bending_stiffness(g["s"])
    head = np.array([club.head.mass, Phi.shape[0], nb, nt, g["s"].size, sh.clamp])
    parts = (head, raw["cC"], raw["IC"], Phi, rows @ Phi, g["wq"], B(g["s"], 1), B(g["s"], 2), 0.5 * (Dvv + Dww),
             g["tension"], Phi.T @ bare["M"] @ Phi)
    return np.concatenate([np.ravel(np.asarray(p, dtype=float)) for p in parts])


def _massless(head):
    return dataclasses.replace(head, mass=0.0, inertia=np.zeros((3, 3)))


def _bare(model):
    """The raw matrices of the model's club without its head (its mass and inertia)."""
    return model.derived("bare_raw", lambda: assemble_raw(model.club.shaft, _massless(model.club.head), model.options))


def shaft_system(model):
    """(K, G, F) modal drive-coefficient matrices of the club without its head (the integrator's linear
    part when ``exact_head`` is on)."""
    bare, Phi = _bare(model), model.Phi
    return (np.einsum("ia,kij,jb->kab", Phi, bare["K"], Phi), np.einsum("ia,kij,jb->kab", Phi, bare["G"], Phi),
            np.einsum("ia,ki->ka", Phi, bare["F"]))


def unpack_exact(xp, m):
    """Views of an ``exact_pack`` (empty when off): mh, c, I0, Phi, rows, wg, d1, d2, EI, N, Ms, sc, nb, nt."""
    mh = xp[0]
    if not mh > 0.0:
        z1 = xp[0:0]
        z2 = z1.reshape((0, 0))
        return mh, z1, z2, z2, z2, z1, z2, z2, z1, z2, z2, 0.0, 0, 0
    n, nb, nt, ng, sc = int(xp[1]), int(xp[2]), int(xp[3]), int(xp[4]), xp[5]
    o = _H
    c = xp[o:o + 3]
    o += 3
    I0 = xp[o:o + 9].reshape((3, 3))
    o += 9
    Phi = xp[o:o + n * m].reshape((n, m))
    o += n * m
    rows = xp[o:o + 5 * m].reshape((5, m))
    o += 5 * m
    wg = xp[o:o + ng]
    o += ng
    d1 = xp[o:o + ng * nb].reshape((ng, nb))
    o += ng * nb
    d2 = xp[o:o + ng * nb].reshape((ng, nb))
    o += ng * nb
    EI = xp[o:o + ng]
    o += ng
    N = xp[o:o + 12 * ng].reshape((12, ng))
    o += 12 * ng
    Ms = xp[o:o + m * m].reshape((m, m))
    return mh, c, I0, Phi, rows, wg, d1, d2, EI, N, Ms, sc, nb, nt


def scratch_size(xp, m, L):
    """Length of the flat scratch buffer ``scratch_views`` lays out (1 when off)."""
    if not xp[0] > 0.0:
        return 1
    n, ng = int(xp[1]), int(xp[4])
    return (18 + m) * max(n, m, 6) + 90 + 6 * max(m, 6) + 10 * ng + 6 + L * (m * m + m)


def scratch_views(buf, xp, m, L):
    """The kernel's scratch as views of one flat buffer: a block (raw fields, Z (6, m), the mass matrix,
    vectors), the head's Jacobians Jw, Jp (3, 6), frame and inertia (3, 3), M_z (6, 6), M_z Z (6, m),
    Q_z (6), the Gauss loop's coefficients (10, n_gauss), and each of L lanes' Cholesky factor (m, m)
    with its reciprocal pivots (m)."""
    if not xp[0] > 0.0:  # off: empty views
        e2 = buf[:0].reshape((0, 0))
        e3 = buf[:0].reshape((0, 0, 0))
        return (e2, e2, e2, e2, e2, e2, e2, buf[:0], e2, e3, e2)
    n, ng = int(xp[1]), int(xp[4])
    w, wz, r0 = max(n, m, 6), max(m, 6), 18 + m
    o = r0 * w
    scr = buf[0:o].reshape((r0, w))
    Jw = buf[o:o + 18].reshape((3, 6))
    Jp = buf[o + 18:o + 36].reshape((3, 6))
    Fm = buf[o + 36:o + 45].reshape((3, 3))
    IC = buf[o + 45:o + 54].reshape((3, 3))
    Mz = buf[o + 54:o + 90].reshape((6, 6))
    o += 90
    MZ = buf[o:o + 6 * wz].reshape((6, wz))
    o += 6 * wz
    cf = buf[o:o + 10 * ng].reshape((10, ng))
    o += 10 * ng
    qz = buf[o:o + 6]
    o += 6
    fac = buf[o:o + L * m * m].reshape((L, m, m))
    o += L * m * m
    rec = buf[o:o + L * m].reshape((L, m))
    return (scr, Jw, Jp, Fm, IC, Mz, MZ, qz, cf, fac, rec)


def scratch(xp, m, L=1):
    """A fresh scratch (``scratch_views`` of a new buffer)."""
    return scratch_views(np.zeros(scratch_size(xp, m, L)), xp, m, L)


def exact_head_accel(L, q, v, dn, xv, acc, xs, fresh):
    """Replace every lane's accelerations (xv = ``unpack_exact(exact_pack(model), m)``): on entry acc holds the headless linear model's right-hand side
    f (flat lane blocks, entry i of lane l at i L + l); on exit ``(M_s + Z^T M_z Z)^-1 (f + dU + Z^T Q_z)``
    (module docstring). dn: the stage's drive (A 0:3, alpha 3:6, omega products 6:12, omega 12:15). A lane
    whose mass matrix is not positive definite, or whose slope reaches 90 deg, gets NaN (divergence).

    ``fresh``: factor the mass matrix (Cholesky, kept per lane in xs); otherwise solve with the kept factor
    and one step of iterative refinement against the current matrix (the mass changes by ~1e-3 over a
    step, so the error is ~1e-6 of it): the integrator factors at every node and reuses it for the next
    step's three stages."""
    m = acc.shape[0] // L
    mh, c, I0, Phi, rows, wg, d1, d2, EI, Nt, Ms, sc, nb, nt = xv
    scr, Jw, Jp, Fm, IC, Mz, MZ, Qz, cf, fac, rec = xs
    n = Phi.shape[0]
    ng = wg.shape[0]
    c0, c1, c2 = c[0], c[1], c[2]
    # scratch rows: 0 a|b|c3 raw q, 1 raw u, 2 gx (raw, bending a|b), 3 gO, 4 shaft force (raw), 5-10 Z (6, m),
    # 11 .. 11 + m the mass matrix, then rhs, solution
    R_Z = 5
    R_M = 11
    R_F = 11 + m
    R_X = 12 + m
    for l in range(L):
        for i in range(n):
            x = 0.0
            y = 0.0
            for j in range(m):
                x += Phi[i, j] * q[j * L + l]
                y += Phi[i, j] * v[j * L + l]
            scr[0, i] = x
            scr[1, i] = y
            scr[2, i] = 0.0
            scr[3, i] = 0.0
            scr[4, i] = 0.0  # (the torsion entries stay 0)
        xt = sc
        xdd = 0.0
        Om = 0.0
        Omdd = 0.0
        bad = False
        for p in range(ng):
            V1 = V2 = W1 = W2 = 0.0
            V1d = V2d = W1d = W2d = 0.0
            for i in range(nb):
                s1, s2_ = d1[p, i], d2[p, i]
                qa, qb, ua, ub = scr[0, i], scr[0, nb + i], scr[1, i], scr[1, nb + i]
                V1 += s1 * qa
                V2 += s2_ * qa
                W1 += s1 * qb
                W2 += s2_ * qb
                V1d += s1 * ua
                V2d += s2_ * ua
                W1d += s1 * ub
                W2d += s2_ * ub
            sl = V1 * V1 + W1 * W1
            if not sl < 1.0:
                bad = True
                break
            r = np.sqrt(1.0 - sl)
            ir = 1.0 / r  # 1 - sl = r^2
            ir2 = ir * ir
            sd = 2.0 * (V1 * V1d + W1 * W1d)
            sdd = 2.0 * (V1d * V1d + W1d * W1d)
            w = wg[p]
            xt += w * r
            xdd -= w * (0.5 * sdd + 0.25 * sd * sd * ir2) * ir
            g = 1.0 / (1.0 + r)
            g1 = 0.5 * ir * g * g
            g2 = g1 * g1 * (1.0 + 3.0 * r) * ir / g
            h = V1 * W2 - W1 * V2
            hd = V1d * W2 + V1 * W2d - W1d * V2 - W1 * V2d
            hdd = 2.0 * (V1d * W2d - W1d * V2d)
            Om += w * g * h
            Omdd += w * (g2 * sd * sd * h + g1 * sdd * h + 2.0 * g1 * sd * hd + g * hdd)
            # the shaft's exact potential beyond the linear model's: 1/2 EI (V1 V2 + W1 W2)^2 / (1 - s2) and
            # its own tension N through the foreshortening beyond second order, N (1 - s2/2 - r)
            Aq = V1 * V2 + W1 * W2
            e = w * EI[p] * ir2
            N = 0.0
            for k in range(12):
                N += dn[k * L + l] * Nt[k, p]
            tn = w * N * (ir - 1.0)
            gV1 = e * (Aq * V2 + Aq * Aq * V1 * ir2) + tn * V1
            gW1 = e * (Aq * W2 + Aq * Aq * W1 * ir2) + tn * W1
            gV2 = e * Aq * V1
            gW2 = e * Aq * W1
            wir = w * ir
            # Jacobian rows: x (-V1 / r, -W1 / r on the slopes), Omega
            oV1 = w * (2.0 * g1 * V1 * h + g * W2)
            oW1 = w * (2.0 * g1 * W1 * h - g * V2)
            oV2 = -w * g * W1
            oW2 = w * g * V1
            # per-point coefficients on the slope (d1) and curvature (d2) functions, projected after the loop
            cf[0, p] = -wir * V1
            cf[1, p] = -wir * W1
            cf[2, p] = oV1
            cf[3, p] = oV2
            cf[4, p] = oW1
            cf[5, p] = oW2
            cf[6, p] = -gV1
            cf[7, p] = -gV2
            cf[8, p] = -gW1
            cf[9, p] = -gW2
        if bad:
            for j in range(m):
                acc[j * L + l] = np.nan
            continue
        for i in range(nb):
            x0 = x1 = x2 = x3 = x4 = x5 = 0.0
            for p in range(ng):
                s1, s2_ = d1[p, i], d2[p, i]
                x0 += cf[0, p] * s1
                x1 += cf[1, p] * s1
                x2 += cf[2, p] * s1 + cf[3, p] * s2_
                x3 += cf[4, p] * s1 + cf[5, p] * s2_
                x4 += cf[6, p] * s1 + cf[7, p] * s2_
                x5 += cf[8, p] * s1 + cf[9, p] * s2_
            scr[2, i], scr[2, nb + i] = x0, x1
            scr[3, i], scr[3, nb + i] = x2, x3
            scr[4, i], scr[4, nb + i] = x4, x5
        # Z in modes: rows x, v, w, y, z, psi; zd = Z u
        zd0 = zd1 = zd2 = zd3 = zd4 = zd5 = 0.0
        vL = wL = yv = zw = th = 0.0
        for j in range(m):
            zx = 0.0
            zo = 0.0
            for i in range(2 * nb):
                zx += scr[2, i] * Phi[i, j]
                zo += scr[3, i] * Phi[i, j]
            scr[R_Z, j] = zx
            scr[R_Z + 1, j] = rows[0, j]
            scr[R_Z + 2, j] = rows[1, j]
            scr[R_Z + 3, j] = rows[2, j]
            scr[R_Z + 4, j] = rows[3, j]
            scr[R_Z + 5, j] = rows[4, j] + zo
            qj, uj = q[j * L + l], v[j * L + l]
            vL += rows[0, j] * qj
            wL += rows[1, j] * qj
            yv += rows[2, j] * qj
            zw += rows[3, j] * qj
            th += rows[4, j] * qj
            zd0 += zx * uj
            zd1 += rows[0, j] * uj
            zd2 += rows[1, j] * uj
            zd3 += rows[2, j] * uj
            zd4 += rows[3, j] * uj
            zd5 += (rows[4, j] + zo) * uj
        psi = th + Om
        y, z = yv, zw
        cc2 = 1.0 - y * y - z * z
        if not cc2 > 0.0:
            for j in range(m):
                acc[j * L + l] = np.nan
            continue
        ct = np.sqrt(cc2)
        k = 1.0 / (1.0 + ct)
        cp, sp = np.cos(psi), np.sin(psi)
        # F = R_min R_x(psi); Fc = F c; t = first column
        r00, r01, r02 = ct, -y, -z
        r10, r11, r12 = y, 1.0 - k * y * y, -k * y * z
        r20, r21, r22 = z, -k * y * z, 1.0 - k * z * z
        # R_x(psi) c
        e0, e1, e2 = c0, cp * c1 - sp * c2, sp * c1 + cp * c2
        F0 = r00 * e0 + r01 * e1 + r02 * e2
        F1 = r10 * e0 + r11 * e1 + r12 * e2
        F2 = r20 * e0 + r21 * e1 + r22 * e2
        t0, t1, t2 = r00, r10, r20
        p0, p1, p2 = xt + F0, vL + F1, wL + F2
        yd, zdz, psid = zd3, zd4, zd5
        td0 = -(y * yd + z * zdz) / ct
        td1, td2 = yd, zdz
        beta = -(y * zdz - z * yd) / (1.0 + ct)
        bp = beta + psid
        w0 = t1 * td2 - t2 * td1 + bp * t0
        w1 = t2 * td0 - t0 * td2 + bp * t1
        w2 = t0 * td1 - t1 * td0 + bp * t2
        # angular Jacobian columns (y, z, psi) and translational Jacobian columns (x, v, w: unit; y, z, psi: Jw x Fc)
        a0, a1, a2 = -y / ct, 1.0, 0.0
        jy0 = t1 * a2 - t2 * a1 + z / (1.0 + ct) * t0
        jy1 = t2 * a0 - t0 * a2 + z / (1.0 + ct) * t1
        jy2 = t0 * a1 - t1 * a0 + z / (1.0 + ct) * t2
        a0, a1, a2 = -z / ct, 0.0, 1.0
        jz0 = t1 * a2 - t2 * a1 - y / (1.0 + ct) * t0
        jz1 = t2 * a0 - t0 * a2 - y / (1.0 + ct) * t1
        jz2 = t0 * a1 - t1 * a0 - y / (1.0 + ct) * t2
        for i in range(3):
            for jj in range(6):
                Jw[i, jj] = 0.0
                Jp[i, jj] = 1.0 if i == jj else 0.0
        Jw[0, 3], Jw[1, 3], Jw[2, 3] = jy0, jy1, jy2
        Jw[0, 4], Jw[1, 4], Jw[2, 4] = jz0, jz1, jz2
        Jw[0, 5], Jw[1, 5], Jw[2, 5] = t0, t1, t2
        for jj in range(3, 6):
            u0, u1, u2 = Jw[0, jj], Jw[1, jj], Jw[2, jj]
            Jp[0, jj] = u1 * F2 - u2 * F1
            Jp[1, jj] = u2 * F0 - u0 * F2
            Jp[2, jj] = u0 * F1 - u1 * F0
        # u-quadratic accelerations: w' = t x t'' + beta' t + (beta + psi') t' (+ Jw z''_quad), p'' likewise
        cdd = -(yd * yd + zdz * zdz) / ct - (y * yd + z * zdz) ** 2 / (ct * ct * ct)
        betad = (y * zdz - z * yd) * td0 / ((1.0 + ct) * (1.0 + ct))
        wq0 = betad * t0 + bp * td0  # t x t'' with t'' = (c'', 0, 0) has no x component
        wq1 = t2 * cdd + betad * t1 + bp * td1
        wq2 = -t1 * cdd + betad * t2 + bp * td2
        # + Jw z''_quad (psi'' = Omega''), and p''_quad = x'' e_x + Jp_psi Omega'' + wq x Fc + w x (w x Fc)
        wq0 += t0 * Omdd
        wq1 += t1 * Omdd
        wq2 += t2 * Omdd
        x0 = w1 * F2 - w2 * F1
        x1 = w2 * F0 - w0 * F2
        x2 = w0 * F1 - w1 * F0
        pq0 = xdd + (wq1 * F2 - wq2 * F1) + (w1 * x2 - w2 * x1)
        pq1 = (wq2 * F0 - wq0 * F2) + (w2 * x0 - w0 * x2)
        pq2 = (wq0 * F1 - wq1 * F0) + (w0 * x1 - w1 * x0)
        # p' = Jp z'
        pd0 = zd0 + Jp[0, 3] * yd + Jp[0, 4] * zdz + Jp[0, 5] * psid
        pd1 = zd1 + Jp[1, 3] * yd + Jp[1, 4] * zdz + Jp[1, 5] * psid
        pd2 = zd2 + Jp[2, 3] * yd + Jp[2, 4] * zdz + Jp[2, 5] * psid
        A0, A1, A2 = dn[0 * L + l], dn[1 * L + l], dn[2 * L + l]
        al0, al1, al2 = dn[3 * L + l], dn[4 * L + l], dn[5 * L + l]
        o0, o1, o2 = dn[12 * L + l], dn[13 * L + l], dn[14 * L + l]
        # absolute acceleration (less gravity) of the CG in C
        op0 = o1 * p2 - o2 * p1
        op1 = o2 * p0 - o0 * p2
        op2 = o0 * p1 - o1 * p0
        ac0 = A0 + (al1 * p2 - al2 * p1) + (o1 * op2 - o2 * op1) + 2.0 * (o1 * pd2 - o2 * pd1) + pq0
        ac1 = A1 + (al2 * p0 - al0 * p2) + (o2 * op0 - o0 * op2) + 2.0 * (o2 * pd0 - o0 * pd2) + pq1
        ac2 = A2 + (al0 * p1 - al1 * p0) + (o0 * op1 - o1 * op0) + 2.0 * (o0 * pd1 - o1 * pd0) + pq2
        # inertia in C: F I0 F^T, F = R_min R_x(psi)
        Fm[0, 0], Fm[0, 1], Fm[0, 2] = r00, cp * r01 + sp * r02, -sp * r01 + cp * r02
        Fm[1, 0], Fm[1, 1], Fm[1, 2] = r10, cp * r11 + sp * r12, -sp * r11 + cp * r12
        Fm[2, 0], Fm[2, 1], Fm[2, 2] = r20, cp * r21 + sp * r22, -sp * r21 + cp * r22
        for i in range(3):  # IC = Fm (I0 Fm^T), with MZ's first rows as scratch
            for jj in range(3):
                MZ[i, jj] = I0[i, 0] * Fm[jj, 0] + I0[i, 1] * Fm[jj, 1] + I0[i, 2] * Fm[jj, 2]
        for i in range(3):
            for jj in range(3):
                IC[i, jj] = Fm[i, 0] * MZ[0, jj] + Fm[i, 1] * MZ[1, jj] + Fm[i, 2] * MZ[2, jj]
        Om0, Om1, Om2 = o0 + w0, o1 + w1, o2 + w2
        b0 = al0 + (o1 * w2 - o2 * w1) + wq0
        b1 = al1 + (o2 * w0 - o0 * w2) + wq1
        b2 = al2 + (o0 * w1 - o1 * w0) + wq2
        I_b0 = IC[0, 0] * b0 + IC[0, 1] * b1 + IC[0, 2] * b2
        I_b1 = IC[1, 0] * b0 + IC[1, 1] * b1 + IC[1, 2] * b2
        I_b2 = IC[2, 0] * b0 + IC[2, 1] * b1 + IC[2, 2] * b2
        IO0 = IC[0, 0] * Om0 + IC[0, 1] * Om1 + IC[0, 2] * Om2
        IO1 = IC[1, 0] * Om0 + IC[1, 1] * Om1 + IC[1, 2] * Om2
        IO2 = IC[2, 0] * Om0 + IC[2, 1] * Om1 + IC[2, 2] * Om2
        N0 = I_b0 + (Om1 * IO2 - Om2 * IO1)
        N1 = I_b1 + (Om2 * IO0 - Om0 * IO2)
        N2 = I_b2 + (Om0 * IO1 - Om1 * IO0)
        # Q_z = -(Jp^T m a + Jw^T N), M_z = m Jp^T Jp + Jw^T IC Jw
        for jj in range(6):
            Qz[jj] = -(mh * (Jp[0, jj] * ac0 + Jp[1, jj] * ac1 + Jp[2, jj] * ac2)
                       + Jw[0, jj] * N0 + Jw[1, jj] * N1 + Jw[2, jj] * N2)
        for i in range(3):  # IC Jw into MZ's first rows (3, 6)
            for b_ in range(6):
                MZ[i, b_] = IC[i, 0] * Jw[0, b_] + IC[i, 1] * Jw[1, b_] + IC[i, 2] * Jw[2, b_]
        for a_ in range(6):
            for b_ in range(a_ + 1):
                x = mh * (Jp[0, a_] * Jp[0, b_] + Jp[1, a_] * Jp[1, b_] + Jp[2, a_] * Jp[2, b_])
                x += Jw[0, a_] * MZ[0, b_] + Jw[1, a_] * MZ[1, b_] + Jw[2, a_] * MZ[2, b_]
                Mz[a_, b_] = x
                Mz[b_, a_] = x
        # the modal system: rhs = f + dU + Z^T Q_z; M = M_s + Z^T M_z Z
        for j in range(m):
            x = acc[j * L + l]
            for i in range(2 * nb):
                x += Phi[i, j] * scr[4, i]
            for jj in range(6):
                x += scr[R_Z + jj, j] * Qz[jj]
            scr[R_F, j] = x
        for a_ in range(6):
            for j in range(m):
                x = 0.0
                for b_ in range(6):
                    x += Mz[a_, b_] * scr[R_Z + b_, j]
                MZ[a_, j] = x
        if fresh:
            for i in range(m):
                for j in range(i + 1):
                    x = Ms[i, j]
                    for a_ in range(6):
                        x += scr[R_Z + a_, i] * MZ[a_, j]
                    fac[l, i, j] = x
            ok = factor(fac[l], rec[l], m)
            if not ok:
                for j in range(m):
                    rec[l, j] = np.nan  # the kept factor is unusable too
                    acc[j * L + l] = np.nan
                continue
            solve(fac[l], rec[l], scr[R_F], m)
        else:
            for j in range(m):
                scr[R_X, j] = scr[R_F, j]
            solve(fac[l], rec[l], scr[R_F], m)  # x0 with the kept factor
            # residual r - (M_s + Z^T M_z Z) x0, solved with the same factor and added
            for a_ in range(6):
                x = 0.0
                for j in range(m):
                    x += scr[R_Z + a_, j] * scr[R_F, j]
                Qz[a_] = x  # Z x0
            for i in range(m):
                x = scr[R_X, i]
                for j in range(m):
                    x -= Ms[i, j] * scr[R_F, j]
                for a_ in range(6):
                    x -= MZ[a_, i] * Qz[a_]  # (M_z Z)^T (Z x0) = Z^T M_z Z x0 (M_z symmetric)
                scr[R_M, i] = x
            solve(fac[l], rec[l], scr[R_M], m)
            for j in range(m):
                scr[R_F, j] += scr[R_M, j]
        for j in range(m):
            acc[j * L + l] = scr[R_F, j]


if _HAVE_NUMBA:
    unpack_exact = numba.njit(cache=True)(unpack_exact)
    exact_head_accel = numba.njit(cache=True)(exact_head_accel)
    scratch_size = numba.njit(cache=True)(scratch_size)
    scratch_views = numba.njit(cache=True)(scratch_views)


def accelerations(model, q, qd, drive, f) -> np.ndarray:
    """The kernel's accelerations for one state: modal q, qd (m,), drive (15,) and the headless linear
    model's right-hand side f (m,) (for tests and diagnostics)."""
    xp = exact_pack(model)
    acc = np.array(f, dtype=float)
    if not xp[0] > 0.0:
        return acc
    m = acc.size
    exact_head_accel(1, np.asarray(q, dtype=float), np.asarray(qd, dtype=float), np.asarray(drive, dtype=float),
                     unpack_exact(xp, m), acc, scratch(xp, m), True)
    return acc
