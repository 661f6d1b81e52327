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
``(M_shaft + Z^T M_z Z) qdd = f_shaft + dU + Z^T Q_z`` with the inverse mass kept from each node.

The kernel works in modes throughout (the slope and curvature fields at the Gauss points are one matrix
product of the modal state) and without reference counting (it allocates nothing). A chunk of
``HEAD_LANES`` or more lanes (batches, campaigns, vector environments) runs its lanes abreast
(``_head_lanes``: every per-lane scalar a row over 64 lanes, every loop SIMD over them), measured at
0.26 us per lane per stage with the kept inverse and 0.5 us with the mass formed and inverted (one lane
at a time: 0.7 and 1.2 us); a single club (``_head_each``) keeps each lane's scalars in registers.

``tests/test_exact_head.py`` checks this kernel against an independent transported-frame evaluation;
``benchmarks/head_models.py`` sets it beside the linear model's head against the beam elements.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from golf_env.dynamics.basis import ShapeBasis
from golf_env.dynamics.drive import N_COEFF
from golf_env.dynamics.linalg import invert_spd
from golf_env.dynamics.model import assemble_raw
from golf_env.geometry import sincos

try:
    from golf_env.jit import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

#: Gauss points of the tip integrals and the shaft's exact potential
N_GAUSS = 10
#: iterative refinements of a solve with the kept inverse mass (x <- x + M_kept^-1 (r - M x)): each
#: multiplies the error by I - M_kept^-1 M (``tests/test_exact_head.py``). With one, the 32 validation
#: swings sat up to 2.4e-4 deg from two; in the robot's extremes (the tip bent 28-40 deg, bang-bang
#: torques) one left RobotSwing at a 2 ms step diverging in 8 of 10,004 fuzzed episodes, two in none of
#: 40,001 (``benchmarks/fuzz_robot_swing.py``), as with a fresh inversion at every stage
KEPT_REFINEMENTS = 2
# header of the packed arrays: mass, n_bend, n_torsion, n_gauss, clamp station
_H = 5


def exact_pack(model) -> np.ndarray | None:
    """The kernel's arrays for a ``ClubModel`` in one flat array (None when ``exact_head`` is off):
    header, CG offset c (3) and inertia (3, 3) in C, tip rows in modes (v, w, v', w', theta) (5, m), Gauss
    weights (ng), the bending slopes and curvatures at the Gauss points in modes, ``D[j, k ng + p]`` for
    k = v', v'', w', w'' (m, 4 ng), EI (ng), the shaft's own tension per drive coefficient (12, ng), and
    the shaft-only mass matrix (m, m)."""
    if not model.options.exact_head:
        return None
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
    d1, d2 = B(g["s"], 1), B(g["s"], 2)  # (ng, nb)
    D = np.concatenate([d1 @ Phi[:nb], d2 @ Phi[:nb], d1 @ Phi[nb:2 * nb], d2 @ Phi[nb:2 * nb]]).T  # (m, 4 ng)
    Dvv, Dww, _ = sh.bending_stiffness(g["s"])
    head = np.array([club.head.mass, nb, nt, g["s"].size, sh.clamp])
    parts = (head, raw["cC"], raw["IC"], rows @ Phi, g["wq"], D, 0.5 * (Dvv + Dww), g["tension"],
             Phi.T @ bare["M"] @ Phi)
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
    """Views of an ``exact_pack``: mh, c, I0, rows, wg, D, EI, N, Ms, sc."""
    mh = xp[0]
    ng, sc = int(xp[3]), xp[4]
    o = _H
    c = xp[o:o + 3]
    o += 3
    I0 = xp[o:o + 9].reshape((3, 3))
    o += 9
    rows = xp[o:o + 5 * m].reshape((5, m))
    o += 5 * m
    wg = xp[o:o + ng]
    o += ng
    D = xp[o:o + 4 * ng * m].reshape((m, 4 * ng))
    o += 4 * ng * m
    EI = xp[o:o + ng]
    o += ng
    N = xp[o:o + 12 * ng].reshape((12, ng))
    o += 12 * ng
    Ms = xp[o:o + m * m].reshape((m, m))
    return mh, c, I0, rows, wg, D, EI, N, Ms, sc


#: chunks of at least this many lanes run the head lanes abreast (``_head_lanes``: SIMD over the lanes);
#: smaller ones one lane at a time with its scalars in registers (``_head_each``)
HEAD_LANES = 16
#: lanes per block of ``_head_lanes``: every row of a block's scratch has this constant length, so the
#: compiler sees the distance between any two of its fixed rows as a constant and vectorises the long loops
#: (the Gauss points, the head's algebra) without runtime alias checks; 64 rather than fewer because LLVM
#: fully unrolls a loop of 16 into scalar code instead of vectorising it
HB = 64
# rows of a lane block's scratch (``_head_lanes``), each HB long; first those of fixed count (constant
# offsets): the drive (15), a point's fields Fq (8: v', v'', w', w'' of q, then of u), its coefficients
# Co (10), the lanes' scalars (N_LS, LS_*), the head's terms (N_HEAD), two work rows T (cos and sin psi,
# then the inversion's pivot and row factor); then per mode
# (``_block_rows``): q, u, f (m each), Z's rows and the exact force (7 per mode: V[j, a] at 7 j + a), the
# right-hand side, solution, residual and its correction (4 per mode), M_z Z (6 per mode), the inverse
# mass matrix (m m, lane innermost: the lanes' kept inverses)
LS_XT, LS_XDD, LS_OM, LS_OMDD, LS_BAD, LS_TEN, LS_VL, LS_WL, LS_Y, LS_Z, LS_TH, LS_ZD, LS_ZX, LS_MX = (
    0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 17, 23)
N_LS = 29  # the Gauss sums x, x'', Omega, Omega'', failures, the tension, v, w, y, z, theta, z' (6), Z x, M_z Z x
# rows of the head's terms (``_tip_head``): 1 when the tip slope is below 90 deg, the generalized forces
# Q_z (6), M_z's lower triangle (21, entry (a, b) at 7 + _TRI[a, b])
N_HEAD = 28
R_DN = 0
R_FQ = R_DN + N_COEFF
R_CO = R_FQ + 8
R_S = R_CO + 10
R_HD = R_S + N_LS
R_T = R_HD + N_HEAD
N_FIXED = R_T + 2
O_DN, O_FQ, O_CO, O_S, O_HD, O_T = R_DN * HB, R_FQ * HB, R_CO * HB, R_S * HB, R_HD * HB, R_T * HB  # (flat offsets)
_TRI = np.zeros((6, 6), dtype=np.int64)
for _b in range(6):
    for _a in range(_b, 6):
        _TRI[_a, _b] = _TRI[_b, _a] = 6 * _b - _b * (_b - 1) // 2 + _a - _b


def _block_rows(m):
    """Rows of a lane block (``HB`` each) for m modes: the first rows of q, u, f, V, R, M_z Z, the inverse
    mass, and the count."""
    rq = N_FIXED
    return rq, rq + m, rq + 2 * m, rq + 3 * m, rq + 10 * m, rq + 14 * m, rq + 20 * m, rq + 20 * m + m * m


def _body(mh, c, I0):
    """The head's mass, CG offset c (3) and inertia I0 (3, 3) as 13 scalars (``_tip_head``)."""
    return (mh, c[0], c[1], c[2], I0[0, 0], I0[0, 1], I0[0, 2], I0[1, 0], I0[1, 1], I0[1, 2], I0[2, 0], I0[2, 1],
            I0[2, 2])


def scratch_size(xv, m, L):
    """Length of the flat scratch buffer ``scratch_views`` lays out for L lanes (xv: ``unpack_exact``'s
    arrays)."""
    ng = xv[4].shape[0]
    return 20 * m + 36 + 24 * ng + N_HEAD + _n_blocks(L) * _block_rows(m)[-1] * HB


def _n_blocks(L):
    """The lane blocks of ``HB`` a scratch for L lanes holds: none below ``HEAD_LANES`` (those lanes run
    one at a time, ``_head_each``)."""
    return (L + HB - 1) // HB if L >= HEAD_LANES else 0


def scratch_views(buf, xv, m, Minv):
    """The kernel's scratch as views of one flat buffer, for the lanes of Minv (L, m, m) (each lane's
    inverse mass matrix, kept from its node: the integrator's state).

    One lane at a time (``_head_each``): vectors (20, m) (rows 0-5 Z (6, m): x, v, w, y, z, psi; 6 the
    shaft's exact force, 7 the right-hand side, 8 the solution, 9 the residual, 10 its correction; 12 q,
    13 u; 14-19 M_z Z), M_z (6, 6), the Gauss points' fields and coefficients G (6, 4 ng) (rows: the
    fields v', v'', w', w'' at every point of q, of u; the coefficients of x, Omega and dU; the tension)
    and the head's terms (N_HEAD,). Lanes abreast (``_head_lanes``): the blocks of ``HB`` lanes, flat
    (``R_*``, ``_block_rows``)."""
    ng = xv[4].shape[0]
    o = 20 * m
    vec = buf[0:o].reshape((20, m))
    Mz = buf[o:o + 36].reshape((6, 6))
    o += 36
    G = buf[o:o + 24 * ng].reshape((6, 4 * ng))
    o += 24 * ng
    H1 = buf[o:o + N_HEAD]
    o += N_HEAD
    return (vec, Mz, G, H1, Minv, buf[o:])


def scratch(xv, m, Minv):
    """A fresh scratch (``scratch_views`` of a new buffer, zeroed) for the lanes of Minv (L, m, m): in the
    lane blocks the constant rows of Z (v, w, y, z) and the kept inverses."""
    L = Minv.shape[0]
    xs = scratch_views(np.zeros(scratch_size(xv, m, L)), xv, m, Minv)
    rows, W = xv[3], xs[5]
    _, _, _, rv, _, _, rmi, size = _block_rows(m)
    for blk in range(_n_blocks(L)):
        l0, w0 = blk * HB, blk * size * HB
        for j in range(m):
            for a in range(4):
                for l in range(HB):
                    W[w0 + (rv + 7 * j + 1 + a) * HB + l] = rows[a, j]
        for l in range(min(HB, L - l0)):
            for i in range(m):
                for j in range(m):
                    W[w0 + (rmi + i * m + j) * HB + l] = Minv[l0 + l, i, j]
    return xs


def exact_head_accel(L, q, v, dn, xv, acc, xs, fresh):
    """Replace every lane's accelerations (xv = ``unpack_exact(exact_pack(model), m)``, xs = ``scratch``):
    on entry acc holds the headless linear model's right-hand side f (flat lane blocks, entry i of lane l
    at i L + l); on exit ``(M_s + Z^T M_z Z)^-1 (f + dU + Z^T Q_z)`` (module docstring). dn: the stage's
    drive (A 0:3, alpha 3:6, omega products 6:12, omega 12:15). A lane whose mass matrix is not positive
    definite, or whose slope reaches 90 deg, gets NaN (divergence).

    ``fresh``: form the mass matrix, invert it (Gauss-Jordan, which also checks positive definiteness) and
    keep the inverse per lane in xs; otherwise solve with the kept inverse and :data:`KEPT_REFINEMENTS`
    steps of iterative refinement against the current matrix (the error is ||I - M_kept^-1 M|| to the
    power KEPT_REFINEMENTS + 1 of the solution): the integrator inverts at every node and reuses it for
    the next step's three stages.

    ``HEAD_LANES`` or more lanes run abreast (``_head_lanes``), fewer one at a time (``_head_each``):
    the same arithmetic in another order of summation (the lanes agree to ~1e-15 relative)."""
    vec, Mz, G, H1, Minv, W = xs
    if L >= HEAD_LANES:
        _head_lanes(L, q, v, dn, xv, acc, Minv, W, fresh)
    else:
        _head_each(L, q, v, dn, xv, acc, vec, Mz, G, H1, Minv, fresh)


def _point_terms(V1, V2, W1, W2, V1d, V2d, W1d, W2d, w, EI, Nt):
    """One Gauss point's terms from the slope and curvature fields (V1 = v', V2 = v'', W1 = w', W2 = w''
    and their rates) with its weight w, EI and the shaft's own tension Nt: (ok (the slope below 90 deg),
    then its parts of x, x''_quad, Omega, Omega''_quad, and the coefficients on the fields (v', w') of
    x's Jacobian row, (v', v'', w', w'') of Omega's and of minus the exact potential's gradient)."""
    sl = V1 * V1 + W1 * W1
    ok = sl < 1.0  # (not: a slope of 90 deg, or NaN)
    r = np.sqrt(1.0 - sl if ok else 1.0)
    ir = 1.0 / r
    ir2 = ir * ir
    sd = 2.0 * (V1 * V1d + W1 * W1d)
    sdd = 2.0 * (V1d * V1d + W1d * W1d)
    g = 1.0 / (1.0 + r)
    g1 = 0.5 * ir * g * g
    g2 = g1 * g1 * (1.0 + 3.0 * r) * ir * (1.0 + r)
    h = V1 * W2 - W1 * V2
    hd = V1d * W2 + V1 * W2d - W1d * V2 - W1 * V2d
    hdd = 2.0 * (V1d * W2d - W1d * V2d)
    # the shaft's exact potential beyond the linear model's: 1/2 EI (V1 V2 + W1 W2)^2 / (1 - s2) and its
    # own tension N through the foreshortening beyond second order, N (1 - s2/2 - r)
    Aq = V1 * V2 + W1 * W2
    e = w * EI * ir2
    tn = w * Nt * (ir - 1.0)
    wir = w * ir
    return (ok, w * r, -w * (0.5 * sdd + 0.25 * sd * sd * ir2) * ir, w * g * h,
            w * (g2 * sd * sd * h + g1 * sdd * h + 2.0 * g1 * sd * hd + g * hdd),
            -wir * V1, -wir * W1,
            w * (2.0 * g1 * V1 * h + g * W2), -w * g * W1, w * (2.0 * g1 * W1 * h - g * V2), w * g * V1,
            -(e * (Aq * V2 + Aq * Aq * V1 * ir2) + tn * V1), -e * Aq * V1,
            -(e * (Aq * W2 + Aq * Aq * W1 * ir2) + tn * W1), -e * Aq * W1)


def _tip_head(y, z, cp, sp, yd, zdz, psid, xd, vd, wd, xt, vL, wL, xdd, Omdd, A0, A1, A2, al0, al1, al2, o0, o1, o2,
              body, out, oo, so):
    """The head on the tip pose z = (x, v, w, y, z, psi) (cp, sp: cos and sin psi) with its rates and
    the u-quadratic x'' and Omega'' (Gauss sums), in the club frame moving with the drive's linear and
    angular acceleration A, alpha and angular velocity omega, of the head ``body`` = (m, c (3), I0 (9,
    row-major)) (``_body``), into out[oo + k so] for the N_HEAD rows k: 1 if the tangent is below 90 deg
    else 0, Q_z (6) (d'Alembert's force on z), M_z's lower triangle (21, ``_TRI``), with
    ``M_z = m Jp^T Jp + Jw^T IC Jw`` and ``Q_z = -(Jp^T m a + Jw^T N)``."""
    mh, c0, c1, c2, i00, i01, i02, i10, i11, i12, i20, i21, i22 = body
    cc2 = 1.0 - y * y - z * z
    ok = cc2 > 0.0
    ct = np.sqrt(cc2 if ok else 1.0)
    ict = 1.0 / ct
    k = 1.0 / (1.0 + ct)
    # F = R_min R_x(psi); Fc = F c; t = first column
    r00, r01, r02 = ct, -y, -z
    r10, r11, r12 = y, 1.0 - k * y * y, -k * y * z
    r20, r21, r22 = z, -k * y * z, 1.0 - k * z * z
    # the frame's columns 1, 2 (the first is t): F = [t, R_min (0, cp, sp), R_min (0, -sp, cp)]
    f01, f02 = cp * r01 + sp * r02, -sp * r01 + cp * r02
    f11, f12 = cp * r11 + sp * r12, -sp * r11 + cp * r12
    f21, f22 = cp * r21 + sp * r22, -sp * r21 + cp * r22
    F0 = r00 * c0 + f01 * c1 + f02 * c2
    F1 = r10 * c0 + f11 * c1 + f12 * c2
    F2 = r20 * c0 + f21 * c1 + f22 * c2
    t0, t1, t2 = r00, r10, r20
    p0, p1, p2 = xt + F0, vL + F1, wL + F2
    td0 = -(y * yd + z * zdz) * ict
    td1, td2 = yd, zdz
    beta = -(y * zdz - z * yd) * k
    bp = beta + psid
    w0 = t1 * td2 - t2 * td1 + bp * t0
    w1 = t2 * td0 - t0 * td2 + bp * t1
    w2 = t0 * td1 - t1 * td0 + bp * t2
    # angular Jacobian columns (y, z, psi): t x (dt/dy) + (z k) t, t x (dt/dz) - (y k) t, t; dt/dy = (-y/c, 1, 0)
    a0 = -y * ict
    jy0 = -t2 + z * k * t0
    jy1 = t2 * a0 + z * k * t1
    jy2 = t0 - t1 * a0 + z * k * t2
    a0 = -z * ict
    jz0 = t1 - y * k * t0
    jz1 = t2 * a0 - t0 - y * k * t1
    jz2 = -t1 * a0 - y * k * t2
    # translational Jacobian: x, v, w unit columns; y, z, psi: Jw x Fc
    py0, py1, py2 = jy1 * F2 - jy2 * F1, jy2 * F0 - jy0 * F2, jy0 * F1 - jy1 * F0
    pz0, pz1, pz2 = jz1 * F2 - jz2 * F1, jz2 * F0 - jz0 * F2, jz0 * F1 - jz1 * F0
    pt0, pt1, pt2 = t1 * F2 - t2 * F1, t2 * F0 - t0 * F2, t0 * F1 - t1 * F0
    # u-quadratic accelerations: w' = t x t'' + beta' t + (beta + psi') t' (+ Jw z''_quad), p'' likewise
    yz = y * yd + z * zdz
    cdd = -(yd * yd + zdz * zdz) * ict - yz * yz * ict * ict * ict
    betad = (y * zdz - z * yd) * td0 * k * k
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
    pd0 = xd + py0 * yd + pz0 * zdz + pt0 * psid
    pd1 = vd + py1 * yd + pz1 * zdz + pt1 * psid
    pd2 = wd + py2 * yd + pz2 * zdz + pt2 * psid
    # absolute acceleration (less gravity) of the CG in C
    op0 = o1 * p2 - o2 * p1
    op1 = o2 * p0 - o0 * p2
    op2 = o0 * p1 - o1 * p0
    ac0 = A0 + (al1 * p2 - al2 * p1) + (o1 * op2 - o2 * op1) + 2.0 * (o1 * pd2 - o2 * pd1) + pq0
    ac1 = A1 + (al2 * p0 - al0 * p2) + (o2 * op0 - o0 * op2) + 2.0 * (o2 * pd0 - o0 * pd2) + pq1
    ac2 = A2 + (al0 * p1 - al1 * p0) + (o0 * op1 - o1 * op0) + 2.0 * (o0 * pd1 - o1 * pd0) + pq2
    # inertia in C: IC = F I0 F^T (symmetric: its lower triangle), F's rows (r00, f01, f02) ...
    fi00 = r00 * i00 + f01 * i10 + f02 * i20
    fi01 = r00 * i01 + f01 * i11 + f02 * i21
    fi02 = r00 * i02 + f01 * i12 + f02 * i22
    fi10 = r10 * i00 + f11 * i10 + f12 * i20
    fi11 = r10 * i01 + f11 * i11 + f12 * i21
    fi12 = r10 * i02 + f11 * i12 + f12 * i22
    fi20 = r20 * i00 + f21 * i10 + f22 * i20
    fi21 = r20 * i01 + f21 * i11 + f22 * i21
    fi22 = r20 * i02 + f21 * i12 + f22 * i22
    ic00 = fi00 * r00 + fi01 * f01 + fi02 * f02
    ic10 = fi10 * r00 + fi11 * f01 + fi12 * f02
    ic11 = fi10 * r10 + fi11 * f11 + fi12 * f12
    ic20 = fi20 * r00 + fi21 * f01 + fi22 * f02
    ic21 = fi20 * r10 + fi21 * f11 + fi22 * f12
    ic22 = fi20 * r20 + fi21 * f21 + fi22 * f22
    Om0, Om1, Om2 = o0 + w0, o1 + w1, o2 + w2
    b0 = al0 + (o1 * w2 - o2 * w1) + wq0
    b1 = al1 + (o2 * w0 - o0 * w2) + wq1
    b2 = al2 + (o0 * w1 - o1 * w0) + wq2
    IO0 = ic00 * Om0 + ic10 * Om1 + ic20 * Om2
    IO1 = ic10 * Om0 + ic11 * Om1 + ic21 * Om2
    IO2 = ic20 * Om0 + ic21 * Om1 + ic22 * Om2
    N0 = ic00 * b0 + ic10 * b1 + ic20 * b2 + (Om1 * IO2 - Om2 * IO1)
    N1 = ic10 * b0 + ic11 * b1 + ic21 * b2 + (Om2 * IO0 - Om0 * IO2)
    N2 = ic20 * b0 + ic21 * b1 + ic22 * b2 + (Om0 * IO1 - Om1 * IO0)
    # M_z: the x, v, w block m I; (y|z|psi, x|v|w) m Jp; the (y, z, psi) block m Jp^T Jp + Jw^T IC Jw
    iy0 = ic00 * jy0 + ic10 * jy1 + ic20 * jy2
    iy1 = ic10 * jy0 + ic11 * jy1 + ic21 * jy2
    iy2 = ic20 * jy0 + ic21 * jy1 + ic22 * jy2
    iz0 = ic00 * jz0 + ic10 * jz1 + ic20 * jz2
    iz1 = ic10 * jz0 + ic11 * jz1 + ic21 * jz2
    iz2 = ic20 * jz0 + ic21 * jz1 + ic22 * jz2
    it0 = ic00 * t0 + ic10 * t1 + ic20 * t2
    it1 = ic10 * t0 + ic11 * t1 + ic21 * t2
    it2 = ic20 * t0 + ic21 * t1 + ic22 * t2
    out[oo] = 1.0 if ok else 0.0
    out[oo + 1 * so] = -mh * ac0
    out[oo + 2 * so] = -mh * ac1
    out[oo + 3 * so] = -mh * ac2
    out[oo + 4 * so] = -(mh * (py0 * ac0 + py1 * ac1 + py2 * ac2) + jy0 * N0 + jy1 * N1 + jy2 * N2)
    out[oo + 5 * so] = -(mh * (pz0 * ac0 + pz1 * ac1 + pz2 * ac2) + jz0 * N0 + jz1 * N1 + jz2 * N2)
    out[oo + 6 * so] = -(mh * (pt0 * ac0 + pt1 * ac1 + pt2 * ac2) + t0 * N0 + t1 * N1 + t2 * N2)
    out[oo + 7 * so] = mh
    out[oo + 8 * so] = 0.0
    out[oo + 9 * so] = 0.0
    out[oo + 10 * so] = mh * py0
    out[oo + 11 * so] = mh * pz0
    out[oo + 12 * so] = mh * pt0
    out[oo + 13 * so] = mh
    out[oo + 14 * so] = 0.0
    out[oo + 15 * so] = mh * py1
    out[oo + 16 * so] = mh * pz1
    out[oo + 17 * so] = mh * pt1
    out[oo + 18 * so] = mh
    out[oo + 19 * so] = mh * py2
    out[oo + 20 * so] = mh * pz2
    out[oo + 21 * so] = mh * pt2
    out[oo + 22 * so] = mh * (py0 * py0 + py1 * py1 + py2 * py2) + (jy0 * iy0 + jy1 * iy1 + jy2 * iy2)
    out[oo + 23 * so] = mh * (pz0 * py0 + pz1 * py1 + pz2 * py2) + (jz0 * iy0 + jz1 * iy1 + jz2 * iy2)
    out[oo + 24 * so] = mh * (pt0 * py0 + pt1 * py1 + pt2 * py2) + (t0 * iy0 + t1 * iy1 + t2 * iy2)
    out[oo + 25 * so] = mh * (pz0 * pz0 + pz1 * pz1 + pz2 * pz2) + (jz0 * iz0 + jz1 * iz1 + jz2 * iz2)
    out[oo + 26 * so] = mh * (pt0 * pz0 + pt1 * pz1 + pt2 * pz2) + (t0 * iz0 + t1 * iz1 + t2 * iz2)
    out[oo + 27 * so] = mh * (pt0 * pt0 + pt1 * pt1 + pt2 * pt2) + (t0 * it0 + t1 * it1 + t2 * it2)


def _head_each(L, q, v, dn, xv, acc, vec, Mz, G, H1, Minv, fresh):
    """``exact_head_accel`` one lane at a time (each lane's scalars in registers: a single club)."""
    m = acc.shape[0] // L
    mh, c, I0, rows, wg, D, EI, Nt, Ms, sc = xv
    body = _body(mh, c, I0)
    ng = wg.shape[0]
    P4 = 4 * ng
    for l in range(L):
        for j in range(m):
            vec[12, j] = q[j * L + l]
            vec[13, j] = v[j * L + l]
        for P in range(P4):
            G[0, P] = 0.0
            G[1, P] = 0.0
        for j in range(m):  # fields at the Gauss points (columns of D, contiguous over the points)
            qj, uj = vec[12, j], vec[13, j]
            for P in range(P4):
                G[0, P] += D[j, P] * qj
                G[1, P] += D[j, P] * uj
        for p in range(ng):  # the shaft's own tension at the points
            G[5, p] = 0.0
        for k in range(12):
            dk = dn[k * L + l]
            for p in range(ng):
                G[5, p] += dk * Nt[k, p]
        xt = sc
        xdd = 0.0
        Om = 0.0
        Omdd = 0.0
        bad = False
        for p in range(ng):
            (ok, dx, dxdd, dOm, dOmdd, G[2, p], G[2, 2 * ng + p], G[3, p], G[3, ng + p], G[3, 2 * ng + p],
             G[3, 3 * ng + p], G[4, p], G[4, ng + p], G[4, 2 * ng + p], G[4, 3 * ng + p]) = _point_terms(
                G[0, p], G[0, ng + p], G[0, 2 * ng + p], G[0, 3 * ng + p],
                G[1, p], G[1, ng + p], G[1, 2 * ng + p], G[1, 3 * ng + p], wg[p], EI[p], G[5, p])
            G[2, ng + p] = 0.0
            G[2, 3 * ng + p] = 0.0
            bad |= not ok
            xt += dx
            xdd += dxdd
            Om += dOm
            Omdd += dOmdd
        if bad:
            for j in range(m):
                acc[j * L + l] = np.nan
            continue
        # Z in modes: rows x, v, w, y, z, psi (v .. z constant); zd = Z u; the exact force dU
        zd0 = zd1 = zd2 = zd3 = zd4 = zd5 = 0.0
        vL = wL = yv = zw = th = 0.0
        for j in range(m):
            zx = 0.0
            zo = 0.0
            fu = 0.0
            for P in range(P4):
                zx += D[j, P] * G[2, P]
                zo += D[j, P] * G[3, P]
                fu += D[j, P] * G[4, P]
            zo += rows[4, j]
            vec[0, j] = zx
            vec[1, j] = rows[0, j]
            vec[2, j] = rows[1, j]
            vec[3, j] = rows[2, j]
            vec[4, j] = rows[3, j]
            vec[5, j] = zo
            vec[6, j] = fu
            qj, uj = vec[12, j], vec[13, j]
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
            zd5 += zo * uj
        psi = th + Om
        sp, cp = sincos(psi)
        _tip_head(yv, zw, cp, sp, zd3, zd4, zd5, zd0, zd1, zd2, xt, vL, wL, xdd, Omdd,
                  dn[l], dn[L + l], dn[2 * L + l], dn[3 * L + l], dn[4 * L + l], dn[5 * L + l], dn[12 * L + l],
                  dn[13 * L + l], dn[14 * L + l], body, H1, 0, 1)
        if H1[0] == 0.0:
            for j in range(m):
                acc[j * L + l] = np.nan
            continue
        # the right-hand side f + dU + Z^T Q_z
        for j in range(m):
            vec[7, j] = (acc[j * L + l] + vec[6, j] + vec[0, j] * H1[1] + vec[1, j] * H1[2]
                         + vec[2, j] * H1[3] + vec[3, j] * H1[4] + vec[4, j] * H1[5] + vec[5, j] * H1[6])
        for a_ in range(6):
            for b_ in range(6):
                Mz[a_, b_] = H1[7 + _TRI[a_, b_]]
        Mi = Minv[l]
        if fresh:  # M = M_s + Z^T (M_z Z), inverted; the inverse kept for the step's stages
            MZ = G  # (G's first 6 m places: the fields are spent)
            for j in range(m):  # MZ = M_z Z
                z0, z1, z2, z3, z4, z5 = vec[0, j], vec[1, j], vec[2, j], vec[3, j], vec[4, j], vec[5, j]
                for a_ in range(6):
                    MZ[a_, j] = (Mz[a_, 0] * z0 + Mz[a_, 1] * z1 + Mz[a_, 2] * z2 + Mz[a_, 3] * z3 + Mz[a_, 4] * z4
                                 + Mz[a_, 5] * z5)
            for i in range(m):
                z0, z1, z2, z3, z4, z5 = vec[0, i], vec[1, i], vec[2, i], vec[3, i], vec[4, i], vec[5, i]
                for j in range(m):
                    Mi[i, j] = (Ms[i, j] + z0 * MZ[0, j] + z1 * MZ[1, j] + z2 * MZ[2, j] + z3 * MZ[3, j]
                                + z4 * MZ[4, j] + z5 * MZ[5, j])
            if not invert_spd(Mi, m):
                for i in range(m):
                    Mi[i, 0] = np.nan  # the kept inverse is unusable too
                    acc[i * L + l] = np.nan
                continue
            _sym_matvec(Mi, vec[7], vec[8], m)
            for i in range(m):
                acc[i * L + l] = vec[8, i]
        else:  # x = M_kept^-1 r, then KEPT_REFINEMENTS times x + M_kept^-1 (r - M x), M x = M_s x + Z^T (M_z (Z x))
            _sym_matvec(Mi, vec[7], vec[8], m)
            for _ in range(KEPT_REFINEMENTS):
                z0 = z1 = z2 = z3 = z4 = z5 = 0.0
                for j in range(m):
                    x = vec[8, j]
                    z0 += vec[0, j] * x
                    z1 += vec[1, j] * x
                    z2 += vec[2, j] * x
                    z3 += vec[3, j] * x
                    z4 += vec[4, j] * x
                    z5 += vec[5, j] * x
                _sym_matvec(Ms, vec[8], vec[9], m)
                for a_ in range(6):
                    x = (Mz[a_, 0] * z0 + Mz[a_, 1] * z1 + Mz[a_, 2] * z2 + Mz[a_, 3] * z3 + Mz[a_, 4] * z4
                         + Mz[a_, 5] * z5)
                    for i in range(m):
                        vec[9, i] += vec[a_, i] * x
                for i in range(m):
                    vec[9, i] = vec[7, i] - vec[9, i]
                _sym_matvec(Mi, vec[9], vec[10], m)
                for i in range(m):
                    vec[8, i] += vec[10, i]
            for i in range(m):
                acc[i * L + l] = vec[8, i]


def _head_lanes(L, q, v, dn, xv, acc, Minv, W, fresh):
    """``exact_head_accel`` with the lanes abreast, in blocks of ``HB``: every per-lane quantity a row of
    the block (lane innermost), so the fields, the Gauss points, the head's rigid-body algebra
    (``_tip_head``), Z, the mass matrix, its inversion and the solves all run as SIMD loops over the
    lanes (``_head_block``)."""
    m = acc.shape[0] // L
    size = _block_rows(m)[-1] * HB
    for l0 in range(0, L, HB):
        w0 = (l0 // HB) * size
        _head_block(L, l0, min(HB, L - l0), m, q, v, dn, xv, acc, Minv, W[w0:w0 + size], fresh)


def _sl(r, n):
    """The rows r .. r + n of a lane block (flat, ``HB`` per row) as a slice: viewed, it is indexed
    ``[k HB + l]`` for row r + k, lane l."""
    return slice(r * HB, (r + n) * HB)


def _head_block(L, l0, nb, m, q, v, dn, xv, acc, Minv, B, fresh):
    """One block of ``_head_lanes``: lanes l0 .. l0 + nb of the chunk, its rows B (flat, ``HB`` per row).

    Every loop over the lanes runs over nv of them (nb rounded up to whole unrolled vectors; the lanes
    beyond nb compute on zeros and are never read) and addresses the block's fixed rows at constant
    offsets from B, its per-mode rows through views (slices) made outside the loop, with indices that
    cannot be negative (so numba adds no wraparound): the compiler sees every access as affine and its
    distance to the others as constant or checkable at run time, and vectorises every loop (the rates
    in ``benchmarks/bench_batch.py``)."""
    mh, c, I0, rows, wg, D, EI, Nt, Ms, sc = xv
    body = _body(mh, c, I0)
    ng = wg.shape[0]
    rq, ru, rf, rv, rr, rz, rmi, _ = _block_rows(m)
    nv = min(HB, (nb + 15) // 16 * 16)
    # the lanes' state, drive and right-hand side into the block
    for j in range(m):
        qs, vs, fs = q[j * L + l0:j * L + l0 + nb], v[j * L + l0:j * L + l0 + nb], acc[j * L + l0:j * L + l0 + nb]
        Q, U, Fr = B[_sl(rq + j, 1)], B[_sl(ru + j, 1)], B[_sl(rf + j, 1)]
        for l in range(nb):
            Q[l] = qs[l]
            U[l] = vs[l]
            Fr[l] = fs[l]
    for k in range(N_COEFF):
        ds = dn[k * L + l0:k * L + l0 + nb]
        Dk = B[_sl(R_DN + k, 1)]
        for l in range(nb):
            Dk[l] = ds[l]
    for l in range(nv):
        B[O_S + LS_XT * HB + l] = sc
    for r_ in range(1, LS_ZX):
        for l in range(nv):
            B[O_S + r_ * HB + l] = 0.0
    for j in range(m):
        V = B[_sl(rv + 7 * j, 7)]
        for l in range(nv):
            V[l] = 0.0
            V[5 * HB + l] = 0.0
            V[6 * HB + l] = 0.0
    for p in range(ng):
        # the fields v', v'', w', w'' of q (Fq rows 0-3) and of u (4-7) at the point, the shaft's tension
        for k in range(8):
            for l in range(nv):
                B[O_FQ + k * HB + l] = 0.0
        for j in range(m):
            d0, d1, d2, d3 = D[j, p], D[j, ng + p], D[j, 2 * ng + p], D[j, 3 * ng + p]
            Q, U = B[_sl(rq + j, 1)], B[_sl(ru + j, 1)]
            for l in range(nv):
                qj, uj = Q[l], U[l]
                B[O_FQ + l] += d0 * qj
                B[O_FQ + HB + l] += d1 * qj
                B[O_FQ + 2 * HB + l] += d2 * qj
                B[O_FQ + 3 * HB + l] += d3 * qj
                B[O_FQ + 4 * HB + l] += d0 * uj
                B[O_FQ + 5 * HB + l] += d1 * uj
                B[O_FQ + 6 * HB + l] += d2 * uj
                B[O_FQ + 7 * HB + l] += d3 * uj
        for l in range(nv):
            x = 0.0
            for k in range(12):
                x += B[O_DN + k * HB + l] * Nt[k, p]
            B[O_S + LS_TEN * HB + l] = x
        w, e = wg[p], EI[p]
        for l in range(nv):
            (ok, dx, dxdd, dOm, dOmdd, c0, c1, c2, c3, c4, c5, c6, c7, c8, c9) = _point_terms(
                B[O_FQ + l], B[O_FQ + HB + l], B[O_FQ + 2 * HB + l], B[O_FQ + 3 * HB + l], B[O_FQ + 4 * HB + l],
                B[O_FQ + 5 * HB + l], B[O_FQ + 6 * HB + l], B[O_FQ + 7 * HB + l], w, e, B[O_S + LS_TEN * HB + l])
            B[O_S + LS_BAD * HB + l] += 0.0 if ok else 1.0
            B[O_S + LS_XT * HB + l] += dx
            B[O_S + LS_XDD * HB + l] += dxdd
            B[O_S + LS_OM * HB + l] += dOm
            B[O_S + LS_OMDD * HB + l] += dOmdd
            B[O_CO + l] = c0
            B[O_CO + HB + l] = c1
            B[O_CO + 2 * HB + l] = c2
            B[O_CO + 3 * HB + l] = c3
            B[O_CO + 4 * HB + l] = c4
            B[O_CO + 5 * HB + l] = c5
            B[O_CO + 6 * HB + l] = c6
            B[O_CO + 7 * HB + l] = c7
            B[O_CO + 8 * HB + l] = c8
            B[O_CO + 9 * HB + l] = c9
        # the point's part of Z's x row (V[j, 0]) and psi row (V[j, 5]), and of the exact force (V[j, 6])
        for j in range(m):
            d0, d1, d2, d3 = D[j, p], D[j, ng + p], D[j, 2 * ng + p], D[j, 3 * ng + p]
            V = B[_sl(rv + 7 * j, 7)]
            for l in range(nv):
                V[l] += d0 * B[O_CO + l] + d2 * B[O_CO + HB + l]
                V[5 * HB + l] += (d0 * B[O_CO + 2 * HB + l] + d1 * B[O_CO + 3 * HB + l] + d2 * B[O_CO + 4 * HB + l]
                                  + d3 * B[O_CO + 5 * HB + l])
                V[6 * HB + l] += (d0 * B[O_CO + 6 * HB + l] + d1 * B[O_CO + 7 * HB + l] + d2 * B[O_CO + 8 * HB + l]
                                  + d3 * B[O_CO + 9 * HB + l])
    # the tip's v, w, y, z, theta and the rates z' = Z u
    for j in range(m):
        r0, r1, r2, r3, r4 = rows[0, j], rows[1, j], rows[2, j], rows[3, j], rows[4, j]
        V, Q, U = B[_sl(rv + 7 * j, 7)], B[_sl(rq + j, 1)], B[_sl(ru + j, 1)]
        for l in range(nv):
            V[5 * HB + l] += r4
        for l in range(nv):
            qj, uj = Q[l], U[l]
            B[O_S + LS_VL * HB + l] += r0 * qj
            B[O_S + LS_WL * HB + l] += r1 * qj
            B[O_S + LS_Y * HB + l] += r2 * qj
            B[O_S + LS_Z * HB + l] += r3 * qj
            B[O_S + LS_TH * HB + l] += r4 * qj
            B[O_S + LS_ZD * HB + l] += V[l] * uj
            B[O_S + (LS_ZD + 1) * HB + l] += r0 * uj
            B[O_S + (LS_ZD + 2) * HB + l] += r1 * uj
            B[O_S + (LS_ZD + 3) * HB + l] += r2 * uj
            B[O_S + (LS_ZD + 4) * HB + l] += r3 * uj
            B[O_S + (LS_ZD + 5) * HB + l] += V[5 * HB + l] * uj
    for l in range(nv):
        psi = B[O_S + LS_TH * HB + l] + B[O_S + LS_OM * HB + l]
        B[O_T + HB + l], B[O_T + l] = sincos(psi)  # (branch-free: SIMD, where the C library's are scalar calls)
    for l in range(nv):
        _tip_head(B[O_S + LS_Y * HB + l], B[O_S + LS_Z * HB + l], B[O_T + l], B[O_T + HB + l],
                  B[O_S + (LS_ZD + 3) * HB + l], B[O_S + (LS_ZD + 4) * HB + l], B[O_S + (LS_ZD + 5) * HB + l],
                  B[O_S + LS_ZD * HB + l], B[O_S + (LS_ZD + 1) * HB + l], B[O_S + (LS_ZD + 2) * HB + l],
                  B[O_S + LS_XT * HB + l], B[O_S + LS_VL * HB + l], B[O_S + LS_WL * HB + l], B[O_S + LS_XDD * HB + l],
                  B[O_S + LS_OMDD * HB + l], B[O_DN + l], B[O_DN + HB + l], B[O_DN + 2 * HB + l], B[O_DN + 3 * HB + l],
                  B[O_DN + 4 * HB + l], B[O_DN + 5 * HB + l], B[O_DN + 12 * HB + l], B[O_DN + 13 * HB + l],
                  B[O_DN + 14 * HB + l], body, B, O_HD + l, HB)
    # the right-hand side f + dU + Z^T Q_z (R[j, 0])
    for j in range(m):
        V, Fr, R = B[_sl(rv + 7 * j, 7)], B[_sl(rf + j, 1)], B[_sl(rr + 4 * j, 4)]
        for l in range(nv):
            R[l] = (Fr[l] + V[6 * HB + l] + V[l] * B[O_HD + HB + l] + V[HB + l] * B[O_HD + 2 * HB + l]
                    + V[2 * HB + l] * B[O_HD + 3 * HB + l] + V[3 * HB + l] * B[O_HD + 4 * HB + l]
                    + V[4 * HB + l] * B[O_HD + 5 * HB + l] + V[5 * HB + l] * B[O_HD + 6 * HB + l])
    if fresh:  # M = M_s + Z^T (M_z Z), inverted lanes abreast (Gauss-Jordan in ``invert_spd``'s order)
        for j in range(m):
            V, Z = B[_sl(rv + 7 * j, 7)], B[_sl(rz + 6 * j, 6)]
            for l in range(nv):
                for a in range(6):
                    x = 0.0
                    for b in range(6):
                        x += B[O_HD + (7 + _TRI[a, b]) * HB + l] * V[b * HB + l]
                    Z[a * HB + l] = x
        for i in range(m):
            V = B[_sl(rv + 7 * i, 7)]
            for j in range(m):
                ms, Z, M = Ms[i, j], B[_sl(rz + 6 * j, 6)], B[_sl(rmi + i * m + j, 1)]
                for l in range(nv):
                    M[l] = (ms + V[l] * Z[l] + V[HB + l] * Z[HB + l] + V[2 * HB + l] * Z[2 * HB + l]
                            + V[3 * HB + l] * Z[3 * HB + l] + V[4 * HB + l] * Z[4 * HB + l]
                            + V[5 * HB + l] * Z[5 * HB + l])
        for k in range(m):
            Mk = B[_sl(rmi + k * m, m)]
            for l in range(nv):
                p_ = Mk[k * HB + l]
                B[O_S + LS_BAD * HB + l] += 0.0 if p_ > 0.0 else 1.0
                B[O_T + l] = 1.0 / p_
                Mk[k * HB + l] = 1.0
            for j in range(m):
                for l in range(nv):
                    Mk[j * HB + l] *= B[O_T + l]
            for i in range(m):
                if i == k:
                    continue
                Mi = B[_sl(rmi + i * m, m)]
                for l in range(nv):
                    B[O_T + HB + l] = Mi[k * HB + l]
                    Mi[k * HB + l] = 0.0
                for j in range(m):
                    Mij, Mkj = Mi[_sl(j, 1)], Mk[_sl(j, 1)]
                    for l in range(nv):
                        Mij[l] -= B[O_T + HB + l] * Mkj[l]
        _block_matvec(B, rmi, rr, rr + 1, m, nv)
        for l in range(nb):
            for i in range(m):
                for j in range(m):
                    Minv[l0 + l, i, j] = B[(rmi + i * m + j) * HB + l]
        for i in range(m):
            X, out = B[_sl(rr + 4 * i + 1, 1)], acc[i * L + l0:i * L + l0 + nb]
            for l in range(nb):
                out[l] = X[l]
    else:  # x = M_kept^-1 r, then KEPT_REFINEMENTS times x + M_kept^-1 (r - M x), M x = M_s x + Z^T (M_z (Z x))
        _block_matvec(B, rmi, rr, rr + 1, m, nv)
        for _ in range(KEPT_REFINEMENTS):
            for a in range(6):
                for l in range(nv):
                    B[O_S + (LS_ZX + a) * HB + l] = 0.0
            for j in range(m):
                V, X = B[_sl(rv + 7 * j, 7)], B[_sl(rr + 4 * j + 1, 1)]
                for l in range(nv):
                    x = X[l]
                    for a in range(6):
                        B[O_S + (LS_ZX + a) * HB + l] += V[a * HB + l] * x
            for l in range(nv):
                for a in range(6):
                    x = 0.0
                    for b in range(6):
                        x += B[O_HD + (7 + _TRI[a, b]) * HB + l] * B[O_S + (LS_ZX + b) * HB + l]
                    B[O_S + (LS_MX + a) * HB + l] = x
            for i in range(m):
                V, R = B[_sl(rv + 7 * i, 7)], B[_sl(rr + 4 * i, 4)]
                for l in range(nv):
                    x = 0.0
                    for a in range(6):
                        x += V[a * HB + l] * B[O_S + (LS_MX + a) * HB + l]
                    R[2 * HB + l] = R[l] - x
                for j in range(m):
                    ms, X = Ms[j, i], B[_sl(rr + 4 * j + 1, 1)]
                    for l in range(nv):
                        R[2 * HB + l] -= ms * X[l]
            _block_matvec(B, rmi, rr + 2, rr + 3, m, nv)
            for i in range(m):
                R = B[_sl(rr + 4 * i, 4)]
                for l in range(nv):
                    R[HB + l] += R[3 * HB + l]
        for i in range(m):
            R, out = B[_sl(rr + 4 * i, 4)], acc[i * L + l0:i * L + l0 + nb]
            for l in range(nb):
                out[l] = R[HB + l]
    for l in range(nb):  # a lane past the head model's range (slope, tangent, mass matrix) diverges
        if B[O_S + LS_BAD * HB + l] > 0.0 or B[O_HD + l] == 0.0:
            for i in range(m):
                acc[i * L + l0 + l] = np.nan
                if fresh:
                    B[(rmi + i * m) * HB + l] = np.nan  # the kept inverse is unusable too
                    Minv[l0 + l, i, 0] = np.nan


def _block_matvec(B, ra, rx, ry, m, nv):
    """y = A x for every lane of a block: A symmetric (m, m) from row ra (entry (i, j) at row ra + i m + j),
    x and y vectors in R's layout (entry j at row 4 j from rx, ry); lanes 0 .. nv."""
    for i in range(m):
        Y = B[_sl(ry + 4 * i, 1)]
        for l in range(nv):
            Y[l] = 0.0
    for j in range(m):
        X = B[_sl(rx + 4 * j, 1)]
        for i in range(m):
            A, Y = B[_sl(ra + j * m + i, 1)], B[_sl(ry + 4 * i, 1)]
            for l in range(nv):
                Y[l] += A[l] * X[l]


def _sym_matvec(A, x, out, m):
    """out = A x for a symmetric A (m, m), as a sum of its rows (contiguous, vectorised)."""
    for i in range(m):
        out[i] = 0.0
    for j in range(m):
        y = x[j]
        for i in range(m):
            out[i] += A[j, i] * y


if _HAVE_NUMBA:
    unpack_exact = numba.njit(cache=True)(unpack_exact)
    # reductions may be reassociated (vectorised); no finite-math assumption, so NaN checks stay; numpy's
    # error model: a float division is not checked for a zero divisor (none can occur: every divisor is
    # a square root the slope checks keep positive, 1 plus one, or a pivot checked positive), which lets
    # the compiler keep the Gauss loop's arithmetic in registers (see benchmarks/bench_batch.py)
    _kernel = numba.njit(cache=True, fastmath={"reassoc", "contract"}, _nrt=False, error_model="numpy")
    _inline_kernel = numba.njit(cache=True, fastmath={"reassoc", "contract"}, _nrt=False, error_model="numpy",
                                inline="always")
    # inlined in numba's IR: the per-lane bodies the lane loops vectorise (a call would stop that); the rest
    # are plain calls (numba's IR inlining of the block and of ~30 row views took 8-14 s more to compile
    # the head, for no measured gain: 1,573-1,919 against 1,831-1,993 swings/s in one A/B)
    sincos = _inline_kernel(sincos)
    _point_terms = _inline_kernel(_point_terms)
    _tip_head = _inline_kernel(_tip_head)
    _sym_matvec = _inline_kernel(_sym_matvec)
    _block_matvec = _kernel(_block_matvec)
    _block_rows = _kernel(_block_rows)
    _sl = _kernel(_sl)
    _body = _kernel(_body)
    _head_block = _kernel(_head_block)
    _head_each = _kernel(_head_each)
    _head_lanes = _kernel(_head_lanes)
    exact_head_accel = _kernel(exact_head_accel)
    _n_blocks = numba.njit(cache=True)(_n_blocks)
    scratch_size = numba.njit(cache=True)(scratch_size)
    scratch_views = numba.njit(cache=True)(scratch_views)
    scratch = numba.njit(cache=True)(scratch)


def accelerations(model, q, qd, drive, f) -> np.ndarray:
    """The kernel's accelerations for one state: modal q, qd (m,), drive (15,) and the headless linear
    model's right-hand side f (m,) (for tests and diagnostics)."""
    xp = exact_pack(model)
    acc = np.array(f, dtype=float)
    if xp is None:
        return acc
    m = acc.size
    xv = unpack_exact(xp, m)
    exact_head_accel(1, np.asarray(q, dtype=float), np.asarray(qd, dtype=float), np.asarray(drive, dtype=float),
                     xv, acc, scratch(xv, m, np.zeros((1, m, m))), True)
    return acc
