"""Fixed-step exponential RK4 (or classic RK4) for a batch of modal club states, with the face centre
and the impact detector updated at every step (numba kernels).

The modal system of ``ClubModel`` is

    q'' = F(d) - (D + G(omega)) q' - (Omega^2 + K(d)) q,

(with the exact head, the head's exact inertia and the shaft's exact potential on top:
``golf_env.dynamics.exact_head``).

**Schemes** (:data:`SCHEMES`; ``ClubPhysics(integrator=...)``):

* ``"etdrk4"`` (the default, at :data:`DEFAULT_STEP` ["etdrk4"] = 3 ms): each mode's own damped
  oscillator ``q_i'' = -omega_i^2 q_i - D_i q_i'`` (the diagonal of the linear model, ``L``) is
  integrated exactly and everything else, ``N(t, q, q') = q'' + omega^2 q + D q'`` (the drive, the
  coupling terms, the exact head), by Krogstad's fourth-order exponential Runge-Kutta method with the
  same four stage evaluations as RK4: S. Krogstad (2005), *Generalized integrating factor methods for
  stiff PDEs*, J. Comput. Phys. 203:72-88 (its "ETDRK4-B")::

      a = E(h/2) y + h/2 phi1(h/2) N(y)
      b = a + h phi2(h/2) (N(a) - N(y))
      c = E(h) y + h phi1(h) N(y) + 2 h phi2(h) (N(b) - N(y))
      y+ = E(h) y + h [(phi1 - 3 phi2 + 4 phi3) N(y) + 2 (phi2 - 2 phi3) (N(a) + N(b)) + (4 phi3 - phi2) N(c)]

  with ``E(t) = exp(t L)`` and ``phi_k(t) = phi_k(t L)`` 2x2 per mode (``etd_coefficients``). The top
  modes (~300 Hz) no longer bound the step (RK4 is stable only for h omega < 2.83: 1.5 ms), and a
  mode under a constant load is integrated exactly. Measured on the 32 validation cases (4 drivers x 8
  motions, undamped from rest) against classic RK4 at 0.125 ms: at 2 ms every impact metric within
  4.2e-4 deg, 1.1e-4 m/s and 2.6e-3 mm (classic RK4 at 1 ms: 4.0e-3 deg, 5.4e-4 m/s, 2.3e-3 mm);
  at 3 ms (the default; 2 ms before) 4.0e-3 deg, 5.2e-4 m/s and 0.014 mm, a quarter of the 0.01 deg /
  0.05 mm the study is held to and 1/25 of the model's own 0.1 deg / 1 mm against the beam elements, for
  1.5x fewer steps (at 2.5 ms 8.5e-4 deg, 6.7e-3 mm; at 4 ms 0.014 deg, 0.095 mm); Cox & Matthews' ETDRK4 (J. Comput. Phys. 176:430, 2002), whose
  stage c reuses a, was ten times less accurate at 2 ms (4.1e-3 deg, 0.048 mm) and was not kept.
* ``"rk4"``: classic RK4 (the default before; kept for the environments' older versions), at 1 ms.

with the drive coefficients ``d(t)`` (``golf_env.dynamics.drive``) computed here from the club
frame's kinematics at every RK4 stage time: an interval of ``k`` steps needs ``2k + 1`` samples
(step starts, midpoints and ends). The system matrices are assembled once per distinct sample (a
step's midpoint and end), so a step costs two assemblies and four matrix-vector products.

Layout for speed (one core, DESIGN section 8): members are integrated in *chunks of lanes*
(structure of arrays: every modal quantity is a flat block with entry i of lane l at ``i L + l``),
so the assembly of all lanes at one stage is a single matrix product ``(m m, 12) @ (12, L)`` (BLAS)
and the matrix-vector products run over contiguous lanes (SIMD); the kernel releases the GIL and
takes a range of chunks of ``LANES`` members, so threads step disjoint ranges of one batch
(``ClubPhysics``; not ``numba.prange``: numba's cache keys a compiled function by its code and
signature, not its flags, so a prange twin of this kernel loaded the serial one's cache entry and
ran on one core, and compiled fresh it failed numba's array analysis). A chunk of fewer than ``BLAS_MIN`` lanes (a single swing,
an environment with one club) assembles with plain loops instead; one member (L = 1) accumulates
in registers. Inside the loops nothing allocates: the club frame comes packed time-major,
(S, B, 24) (``drive.FRAME``, ``drive.pack_frames``), and everything is addressed by index.

At every node the kernel evaluates the face centre in W and updates a *streaming* impact
detector per member (the rule of DESIGN section 5: ``golf_env.impact``), and may stop a member a
few steps after its strike. Per-member status replaces exceptions: one diverging member is
stopped and flagged while the others go on.
"""

from __future__ import annotations

import numpy as np

from golf_env.dynamics.drive import FRAME, N_COEFF, N_DRIVE, drive_of_frame
from golf_env.dynamics.exact_head import exact_head_accel, scratch, shaft_system, unpack_exact

try:  # numba is a core dependency; the fallback keeps the package importable without it
    from golf_env.jit import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

#: Any modal coordinate beyond this (sqrt(kg) m; a metre of tip deflection is ~0.5) is divergence.
DIVERGENCE_LIMIT = 1.0e3
#: members per chunk of lanes (fits the per-chunk matrices in L2: 2 x 81 x 64 x 8 B = 83 kB)
LANES = 64
#: chunks with fewer lanes than this assemble with loops rather than BLAS
BLAS_MIN = 8
#: the slow-minimum threshold of the top-of-backswing rule (fraction of the peak face speed)
SLOW_FRACTION = 0.05

#: the integrators of the kernel (module docstring), the first the default
SCHEMES = ("etdrk4", "rk4")
#: each scheme's default step (s)
DEFAULT_STEP = {"etdrk4": 3e-3, "rk4": 1e-3}
#: classic RK4's stability bound on h omega for an undamped oscillator (2 sqrt 2)
RK4_LIMIT = 2.0 * np.sqrt(2.0)
# columns of etd_coefficients (per mode): E(h/2) and E(h) (2x2, row-major), then the second columns
# (q and q' rows) of phi1(h/2), phi2(h/2), phi1(h), phi2(h) and the update's W1, W2, W3
ETD_EH, ETD_E, ETD_P1H, ETD_P2H, ETD_P1, ETD_P2, ETD_W1, ETD_W2, ETD_W3 = 0, 4, 8, 10, 12, 14, 16, 18, 20
N_ETD = 22

# member status codes
RUNNING, DIVERGED, STOPPED = 0, 1, 2
# integer detector state (per member): streaming top, pending candidate, peak node, crossing node
DI_TOP, DI_PEND, DI_PEAK, DI_CROSS = 0, 1, 2, 3
N_DI = 4
# float detector state: vmax, face r and v at the previous node, speed two nodes back, crossing speed
DF_VMAX, DF_R, DF_V, DF_S2, DF_VC = 0, 1, 4, 7, 8
N_DF = 9


def _stage(b0, L, kf, g, Kf, Ff, Gf, damp, dn, Aw, Gw, fw, views, blas, bad):
    """Every lane's drive (dn) at one stage sample (the packed club frames kf (B, 24) of all members),
    and the assembled system Aw = sum_k d_k K_k, Gw = diag(damp) + sum_k omega_k G_k,
    fw = sum_k d_k F_k (flat lane blocks; ``views`` are their 2-D (rows, L) views and the BLAS
    operands). bad[l] is set for a lane whose sample is not finite."""
    m = damp.shape[0]
    mm = m * m
    for l in range(L):
        b = b0 + l
        drive_of_frame(kf, b, g, dn, l, L)
        x = 0.0
        for i in range(FRAME):
            x += kf[b, i]
        for k in range(N_COEFF):
            x += dn[k * L + l]
        if not np.isfinite(x):
            bad[l] = True
    if blas:
        A2, G2, f2, d2, w2d, KfT, FfT, GfT = views
        np.dot(KfT, d2, A2)
        np.dot(GfT, w2d, G2)
        np.dot(FfT, d2, f2)
    elif L == 1:  # one member: unit-stride loops over the matrix entries
        Aw[:] = 0.0
        Gw[:] = 0.0
        fw[:] = 0.0
        for k in range(12):
            dk = dn[k]
            for p in range(mm):
                Aw[p] += dk * Kf[k, p]
            for i in range(m):
                fw[i] += dk * Ff[k, i]
        for k in range(3):
            wk = dn[12 + k]
            for p in range(mm):
                Gw[p] += wk * Gf[k, p]
    else:
        Aw[:] = 0.0
        Gw[:] = 0.0
        fw[:] = 0.0
        for l in range(L):
            for k in range(12):
                dk = dn[k * L + l]
                for p in range(mm):
                    Aw[p * L + l] += dk * Kf[k, p]
                for i in range(m):
                    fw[i * L + l] += dk * Ff[k, i]
            for k in range(3):
                wk = dn[(12 + k) * L + l]
                for p in range(mm):
                    Gw[p * L + l] += wk * Gf[k, p]
    for i in range(m):
        for l in range(L):
            Gw[(i * m + i) * L + l] += damp[i]


def _accel(L, q, v, w2, Aw, Gw, fw, out):
    """out = fw - Omega^2 q - Aw q - Gw v for every lane of the flat blocks (entry i of lane l at
    i L + l); one member (L = 1) accumulates each row in a register."""
    m = w2.shape[0]
    if L == 1:
        for i in range(m):
            a = fw[i] - w2[i] * q[i]
            for j in range(m):
                a -= Aw[i * m + j] * q[j] + Gw[i * m + j] * v[j]
            out[i] = a
    else:
        for i in range(m):
            for l in range(L):
                out[i * L + l] = fw[i * L + l] - w2[i] * q[i * L + l]
            for j in range(m):
                ij = (i * m + j) * L
                for l in range(L):
                    out[i * L + l] -= Aw[ij + l] * q[j * L + l] + Gw[ij + l] * v[j * L + l]


def _rhs(L, q, v, w2, Aw, Gw, fw, dn, xv, xs, out):
    """A stage's accelerations at (q, v): the linear model's (``_accel``), then with the exact head
    (``xv`` its unpacked arrays; None for the linear head: a compile-time branch) its accelerations
    from them, solved with the node's kept inverse mass."""
    _accel(L, q, v, w2, Aw, Gw, fw, out)
    if xv is not None:
        exact_head_accel(L, q, v, dn, xv, out, xs, L < 0)  # (False at run time: FRESH)


def point_W(q, v, o, st, dn, kf, kb, pm_c, pm_P, pm_J, pm_H, pm_U, pm_V, pm_L, out):
    """Position (out[0:3]) and velocity (out[3:6]) in W of a head point for one member: modal q, qd
    at q[o + j st], v[o + j st]; drive dn[o + k st]; the club frame packed in kf[kb] (``drive.FRAME``);
    out has 9 places (6:9 scratch).

    C-frame position (second order, ``ClubModel.point_in_C``): x = L + 1/2 q^T H[0] q + d . U (axial
    stretch), plus P q and the small rotation exp(phi~) c with phi_a = (J q)_a + 1/2 q^T H[1 + a] q;
    relative velocity its time derivative to second order (the axial stretch held):
    V qd + (q^T H[0] qd) e_x + phi2' x c + 1/2 (phi' x (phi x c) + phi x (phi' x c)), with
    phi2'_a = q^T H[1 + a] qd and phi' = J qd + phi2'.
    """
    m = pm_H.shape[1]
    phi0 = 0.0
    phi1 = 0.0
    phi2 = 0.0
    u0 = 0.0
    u1 = 0.0
    u2 = 0.0
    r0 = 0.0
    r1 = 0.0
    r2 = 0.0
    fore = 0.0
    fore_d = 0.0
    w0 = 0.0  # phi'
    w1 = 0.0
    w2 = 0.0
    s0 = 0.0  # phi2' (its second-order part)
    s1 = 0.0
    s2 = 0.0
    for j in range(m):
        qj = q[o + j * st]
        qdj = v[o + j * st]
        phi0 += pm_J[0, j] * qj
        phi1 += pm_J[1, j] * qj
        phi2 += pm_J[2, j] * qj
        u0 += pm_P[0, j] * qj
        u1 += pm_P[1, j] * qj
        u2 += pm_P[2, j] * qj
        r0 += pm_V[0, j] * qdj
        r1 += pm_V[1, j] * qdj
        r2 += pm_V[2, j] * qdj
        w0 += pm_J[0, j] * qdj
        w1 += pm_J[1, j] * qdj
        w2 += pm_J[2, j] * qdj
        h0 = 0.0
        h1 = 0.0
        h2 = 0.0
        h3 = 0.0
        for i in range(m):
            qi = q[o + i * st]
            h0 += pm_H[0, j, i] * qi
            h1 += pm_H[1, j, i] * qi
            h2 += pm_H[2, j, i] * qi
            h3 += pm_H[3, j, i] * qi
        fore += qj * h0
        phi0 += 0.5 * qj * h1
        phi1 += 0.5 * qj * h2
        phi2 += 0.5 * qj * h3
        fore_d += qdj * h0
        s0 += qdj * h1
        s1 += qdj * h2
        s2 += qdj * h3
    ax = 0.0
    for k in range(12):
        ax += dn[o + k * st] * pm_U[k]
    c0, c1, c2 = pm_c[0], pm_c[1], pm_c[2]
    pc0 = phi1 * c2 - phi2 * c1  # phi x c
    pc1 = phi2 * c0 - phi0 * c2
    pc2 = phi0 * c1 - phi1 * c0
    ppc0 = phi1 * pc2 - phi2 * pc1  # phi x (phi x c)
    ppc1 = phi2 * pc0 - phi0 * pc2
    ppc2 = phi0 * pc1 - phi1 * pc0
    p0 = (pm_L + 0.5 * fore) + ax + u0 + (c0 + pc0 + 0.5 * ppc0)
    p1 = u1 + (c1 + pc1 + 0.5 * ppc1)
    p2 = u2 + (c2 + pc2 + 0.5 * ppc2)
    # second-order part of the relative velocity
    w0 += s0
    w1 += s1
    w2 += s2
    wc0 = w1 * c2 - w2 * c1  # phi' x c
    wc1 = w2 * c0 - w0 * c2
    wc2 = w0 * c1 - w1 * c0
    r0 += fore_d + (s1 * c2 - s2 * c1) + 0.5 * ((w1 * pc2 - w2 * pc1) + (phi1 * wc2 - phi2 * wc1))
    r1 += (s2 * c0 - s0 * c2) + 0.5 * ((w2 * pc0 - w0 * pc2) + (phi2 * wc0 - phi0 * wc2))
    r2 += (s0 * c1 - s1 * c0) + 0.5 * ((w0 * pc1 - w1 * pc0) + (phi0 * wc1 - phi1 * wc0))
    for a in range(3):
        R0, R1, R2 = kf[kb, 3 + 3 * a], kf[kb, 4 + 3 * a], kf[kb, 5 + 3 * a]
        rp = R0 * p0 + R1 * p1 + R2 * p2
        out[a] = kf[kb, a] + rp
        out[3 + a] = R0 * r0 + R1 * r1 + R2 * r2  # R v_rel (omega x R p added below)
        out[6 + a] = rp
    o0, o1, o2 = kf[kb, 18], kf[kb, 19], kf[kb, 20]
    x0, x1, x2 = out[6], out[7], out[8]
    out[3] = kf[kb, 12] + (o1 * x2 - o2 * x1) + out[3]
    out[4] = kf[kb, 13] + (o2 * x0 - o0 * x2) + out[4]
    out[5] = kf[kb, 14] + (o0 * x1 - o1 * x0) + out[5]


def points_W(y, dcur, kcur, pm_c, pm_P, pm_J, pm_H, pm_U, pm_V, pm_L, out):
    """A head point in W for every member at its current node: y (B, 2m), dcur (B, 15), kcur
    (B, 24) as the kernel leaves them; out (B, 6) = [r, v]."""
    B = y.shape[0]
    m = pm_H.shape[1]
    face = np.empty(9)
    for b in range(B):
        point_W(y[b], y[b, m:], 0, 1, dcur[b], kcur, b, pm_c, pm_P, pm_J, pm_H, pm_U, pm_V, pm_L, face)
        for a in range(6):
            out[b, a] = face[a]


def _detect_node(k, face, b, di, df, ball_radius, window):
    """Update member b's streaming detector with its face centre (r, v) = face[0:6] at node k.

    Streaming form of the rule in ``golf_env.impact`` (top of the backswing = last reversal or slow
    speed minimum before the speed peak seen so far; impact = first crossing of x = -R_b toward the
    target within the window after the top). Returns 1 when a crossing was recorded at this node.
    """
    s_k = np.sqrt(face[3] ** 2 + face[4] ** 2 + face[5] ** 2)
    if k == 0:
        df[b, DF_VMAX] = s_k
        di[b, DI_PEAK] = 0
        di[b, DI_TOP] = 0
        di[b, DI_PEND] = -1
        di[b, DI_CROSS] = -1
        df[b, DF_S2] = s_k
        for a in range(3):
            df[b, DF_R + a] = face[a]
            df[b, DF_V + a] = face[3 + a]
        return 0
    v_prev0, v_prev1, v_prev2 = df[b, DF_V], df[b, DF_V + 1], df[b, DF_V + 2]
    s_prev = np.sqrt(v_prev0 ** 2 + v_prev1 ** 2 + v_prev2 ** 2)
    vmax = df[b, DF_VMAX] if df[b, DF_VMAX] > s_k else s_k
    if k >= 2:  # candidate top at j = k - 1
        dot = v_prev0 * face[3] + v_prev1 * face[4] + v_prev2 * face[5]
        slow = s_prev <= df[b, DF_S2] and s_prev <= s_k and s_prev < SLOW_FRACTION * vmax
        if dot <= 0.0 or slow:
            di[b, DI_PEND] = k - 1
    if s_k > df[b, DF_VMAX]:
        df[b, DF_VMAX] = s_k
        di[b, DI_PEAK] = k
        if di[b, DI_PEND] > di[b, DI_TOP]:
            di[b, DI_TOP] = di[b, DI_PEND]
            if di[b, DI_CROSS] >= 0 and di[b, DI_CROSS] < di[b, DI_TOP]:
                di[b, DI_CROSS] = -1  # the strike came before the (new) top: not an impact
    found = 0
    n = k - 1
    if di[b, DI_CROSS] < 0 and n >= di[b, DI_TOP]:
        g0 = df[b, DF_R] + ball_radius
        g1 = face[0] + ball_radius
        near0 = abs(df[b, DF_R + 1]) < window and abs(df[b, DF_R + 2]) < window
        near1 = abs(face[1]) < window and abs(face[2]) < window
        if g0 < 0.0 and g1 >= 0.0 and (near0 or near1) and (v_prev0 > 0.0 or face[3] > 0.0):
            di[b, DI_CROSS] = n
            df[b, DF_VC] = s_k
            found = 1
    df[b, DF_S2] = s_prev
    for a in range(3):
        df[b, DF_R + a] = face[a]
        df[b, DF_V + a] = face[3 + a]
    return found


def _put_state(q, v, a, l, L, out, b, j):
    """Lane l of the flat lane blocks q, v, a into out[b, j, 0:3m] = [q, qd, qdd]."""
    m = q.shape[0] // L
    for i in range(m):
        out[b, j, i] = q[i * L + l]
        out[b, j, m + i] = v[i * L + l]
        out[b, j, 2 * m + i] = a[i * L + l]


def _integrate(y, ydd, minv, k0, status, di, df, yprev, Yc,
               fr, g, h, first,
               w2, damp, Kf, KfT, Ff, FfT, Gf, GfT,
               pm_c, pm_P, pm_J, pm_H, pm_U, pm_V, pm_L,
               xpack, etd,
               ball_radius, window, stop_after, strike_speed, last,
               Y, Ydd, Dn, FTr, n_done, dcur, kcur, dnorm, lanes, c_lo, c_hi):
    """Advance every RUNNING member of the chunks ``c_lo`` to ``c_hi`` (exclusive; chunk c holds the
    members ``c lanes`` to ``(c + 1) lanes``: threads may run disjoint ranges of one batch at once) by
    ``(S - 1) / 2`` steps: fr (S, B, 24) the packed club frames
    (``drive.FRAME``) of every member at the S stage samples (time-major: one sample of all members
    is contiguous).

    State (in/out, per member b): y (B, 2m) [q, qd], ydd (B, m) modal accelerations, minv (B, m, m) the
    exact head's inverse mass at the current node ((0, m, m) without it), k0 (B,) node
    counter, status (B,), detector di (B, 4) / df (B, 9), yprev (B, 2, 3m) the last two nodes'
    [q, qd, qdd] (node k at k mod 2), Yc (B, 4, 3m) the nodes n - 1 .. n + 2 around the recorded
    crossing (from node n to n + 1). ``first`` (reset): sample 0 is the initial node (its
    accelerations, face and detector are computed); otherwise it is the current node, already done.
    Outputs over the interval's nodes (sizes 0 to skip): Y (B, k+1, 2m), Ydd (B, k+1, m), Dn
    (B, k+1, 15) drive, FTr (B, k+1, 6) face centre r, v in W; n_done (B,) nodes of this interval
    completed; dcur (B, 15) and kcur (B, 24) the drive and the packed club frame at each member's
    current node. A member that diverges (or meets a non-finite club-frame sample) is flagged
    DIVERGED, keeps the interval's starting state in y and its diverged state's norm in dnorm.
    ``stop_after`` >= 0: a member stops that many steps after its crossing (when the crossing speed
    >= ``strike_speed``); a member is complete (stays RUNNING, integrates no further) at its node
    ``last[b]``. ``xpack``: None for the linear model's head, or the exact head's packed arrays
    (``exact_head.exact_pack``; the matrices are then the headless club's): numba compiles one kernel
    per case, so the default's stage loops carry none of the exact head's code.
    """
    B = y.shape[0]
    m = w2.shape[0]
    mm = m * m
    S = fr.shape[0]
    N = (S - 1) // 2
    keepY = Y.shape[0] > 0
    keepYdd = Ydd.shape[0] > 0
    keepD = Dn.shape[0] > 0
    keepF = FTr.shape[0] > 0
    nch = (B + lanes - 1) // lanes
    for c in range(c_lo, min(c_hi, nch)):
        b0 = c * lanes
        L = min(lanes, B - b0)
        nlive = 0
        for l in range(L):
            n_done[b0 + l] = 0
            nlive += status[b0 + l] == RUNNING
        if nlive == 0:  # (before the chunk's scratch is made: a reset of a few members skips the other chunks)
            continue
        blas = L >= BLAS_MIN
        q = np.empty(m * L)
        v = np.empty(m * L)
        qt = np.empty(m * L)
        vt = np.empty(m * L)
        v2 = np.empty(m * L)
        v3 = np.empty(m * L)
        a1 = np.empty(m * L)
        a2 = np.empty(m * L)
        a3 = np.empty(m * L)
        a4 = np.empty(m * L)
        dn = np.empty(N_COEFF * L)
        Aw = np.empty(mm * L)
        Gw = np.empty(mm * L)
        fw = np.empty(m * L)
        views = (Aw.reshape((mm, L)), Gw.reshape((mm, L)), fw.reshape((m, L)), dn[: 12 * L].reshape((12, L)),
                 dn[12 * L: 15 * L].reshape((3, L)), KfT, FfT, GfT)
        face = np.empty(9)
        if xpack is not None:  # the exact head: its arrays unpacked and its scratch made once per chunk
            xv = unpack_exact(xpack, m)
            xs = scratch(xv, m, minv[b0:b0 + L])  # (with the lanes' inverse masses, kept from node to node)
        else:
            xv = None
            xs = None
        bad = np.zeros(L, dtype=np.bool_)
        live = np.zeros(L, dtype=np.bool_)
        for l in range(L):
            b = b0 + l
            live[l] = status[b] == RUNNING
            for i in range(m):
                q[i * L + l] = y[b, i]
                v[i * L + l] = y[b, m + i]
                a1[i * L + l] = ydd[b, i]
        hh = 0.5 * h
        for n in range(N + 1):
            if n == 0:
                if not first:  # node 0 is the current node: only its outputs are written
                    for l in range(L):
                        if not live[l]:
                            continue
                        b = b0 + l
                        n_done[b] = 1
                        if keepY:
                            for i in range(m):
                                Y[b, 0, i] = q[i * L + l]
                                Y[b, 0, m + i] = v[i * L + l]
                        if keepYdd:
                            for i in range(m):
                                Ydd[b, 0, i] = a1[i * L + l]
                        if keepD:
                            for k in range(N_COEFF):
                                Dn[b, 0, k] = dcur[b, k]
                        if keepF:
                            for a in range(3):
                                FTr[b, 0, a] = df[b, DF_R + a]
                                FTr[b, 0, 3 + a] = df[b, DF_V + a]
                    continue
                _stage(b0, L, fr[0], g, Kf, Ff, Gf, damp, dn, Aw, Gw, fw, views, blas, bad)
                _accel(L, q, v, w2, Aw, Gw, fw, a1)
            else:
                _stage(b0, L, fr[2 * n - 1], g, Kf, Ff, Gf, damp, dn, Aw, Gw, fw, views, blas, bad)
                if etd.shape[0] > 0:  # Krogstad's ETDRK4 on the modes' damped oscillators (module docstring)
                    for i in range(m):  # a1 becomes N(y) (the node's accelerations are formed anew after the step);
                        for l in range(L):  # stage a = E(h/2) y + h/2 phi1(h/2) N(y)
                            p = i * L + l
                            a1[p] = a1[p] + w2[i] * q[p] + damp[i] * v[p]
                            qt[p] = etd[i, ETD_EH] * q[p] + etd[i, ETD_EH + 1] * v[p] + hh * etd[i, ETD_P1H] * a1[p]
                            v2[p] = (etd[i, ETD_EH + 2] * q[p] + etd[i, ETD_EH + 3] * v[p]
                                     + hh * etd[i, ETD_P1H + 1] * a1[p])
                    _rhs(L, qt, v2, w2, Aw, Gw, fw, dn, xv, xs, a2)
                    for i in range(m):  # N(a); stage b = a + h phi2(h/2) (N(a) - N(y))
                        for l in range(L):
                            p = i * L + l
                            a2[p] += w2[i] * qt[p] + damp[i] * v2[p]
                            dN = a2[p] - a1[p]
                            qt[p] += h * etd[i, ETD_P2H] * dN
                            v3[p] = v2[p] + h * etd[i, ETD_P2H + 1] * dN
                    _rhs(L, qt, v3, w2, Aw, Gw, fw, dn, xv, xs, a3)
                    _stage(b0, L, fr[2 * n], g, Kf, Ff, Gf, damp, dn, Aw, Gw, fw, views, blas, bad)
                    for i in range(m):  # N(b); stage c = E(h) y + h phi1(h) N(y) + 2 h phi2(h) (N(b) - N(y))
                        for l in range(L):
                            p = i * L + l
                            a3[p] += w2[i] * qt[p] + damp[i] * v3[p]
                            dN = 2.0 * (a3[p] - a1[p])
                            qt[p] = (etd[i, ETD_E] * q[p] + etd[i, ETD_E + 1] * v[p]
                                     + h * (etd[i, ETD_P1] * a1[p] + etd[i, ETD_P2] * dN))
                            vt[p] = (etd[i, ETD_E + 2] * q[p] + etd[i, ETD_E + 3] * v[p]
                                     + h * (etd[i, ETD_P1 + 1] * a1[p] + etd[i, ETD_P2 + 1] * dN))
                    _rhs(L, qt, vt, w2, Aw, Gw, fw, dn, xv, xs, a4)
                    for i in range(m):  # y' = E(h) y + h (W1 N(y) + W2 (N(a) + N(b)) + W3 N(c))
                        for l in range(L):
                            p = i * L + l
                            n23 = a2[p] + a3[p]
                            n4 = a4[p] + w2[i] * qt[p] + damp[i] * vt[p]
                            qn = etd[i, ETD_E] * q[p] + etd[i, ETD_E + 1] * v[p] + h * (
                                etd[i, ETD_W1] * a1[p] + etd[i, ETD_W2] * n23 + etd[i, ETD_W3] * n4)
                            v[p] = etd[i, ETD_E + 2] * q[p] + etd[i, ETD_E + 3] * v[p] + h * (
                                etd[i, ETD_W1 + 1] * a1[p] + etd[i, ETD_W2 + 1] * n23 + etd[i, ETD_W3 + 1] * n4)
                            q[p] = qn
                    _accel(L, q, v, w2, Aw, Gw, fw, a1)
                else:  # classic RK4
                    for p in range(m * L):
                        v2[p] = v[p] + hh * a1[p]
                        qt[p] = q[p] + hh * v[p]
                    _rhs(L, qt, v2, w2, Aw, Gw, fw, dn, xv, xs, a2)
                    for p in range(m * L):
                        v3[p] = v[p] + hh * a2[p]
                        qt[p] = q[p] + hh * v2[p]
                    _rhs(L, qt, v3, w2, Aw, Gw, fw, dn, xv, xs, a3)
                    _stage(b0, L, fr[2 * n], g, Kf, Ff, Gf, damp, dn, Aw, Gw, fw, views, blas, bad)
                    for p in range(m * L):
                        vt[p] = v[p] + h * a3[p]
                        qt[p] = q[p] + h * v3[p]
                    _rhs(L, qt, vt, w2, Aw, Gw, fw, dn, xv, xs, a4)
                    for p in range(m * L):
                        q[p] += h / 6.0 * (v[p] + 2.0 * v2[p] + 2.0 * v3[p] + vt[p])
                        v[p] += h / 6.0 * (a1[p] + 2.0 * a2[p] + 2.0 * a3[p] + a4[p])
                    _accel(L, q, v, w2, Aw, Gw, fw, a1)
            if xv is not None:  # (both branches) the node's exact-head accelerations, its mass factored anew
                exact_head_accel(L, q, v, dn, xv, a1, xs, L > 0)  # (True at run time: FRESH)
            # per-member bookkeeping at node n of the interval (global node k0 + n)
            kn = fr[2 * n]
            for l in range(L):
                if not live[l]:
                    continue
                b = b0 + l
                diverged = bad[l]
                nrm = 0.0
                for i in range(m):
                    qi, vi = q[i * L + l], v[i * L + l]
                    if not (abs(qi) < DIVERGENCE_LIMIT and abs(vi) < 1.0e3 * DIVERGENCE_LIMIT):
                        diverged = True
                    nrm += qi * qi + vi * vi
                if diverged:  # y keeps the interval's starting state; dnorm the norm of the diverged one
                    status[b] = DIVERGED
                    live[l] = False
                    nlive -= 1
                    dnorm[b] = np.sqrt(nrm)
                    continue
                if keepY:
                    for i in range(m):
                        Y[b, n, i] = q[i * L + l]
                        Y[b, n, m + i] = v[i * L + l]
                if keepYdd:
                    for i in range(m):
                        Ydd[b, n, i] = a1[i * L + l]
                for k in range(N_COEFF):
                    dcur[b, k] = dn[k * L + l]
                for i in range(FRAME):
                    kcur[b, i] = kn[b, i]
                if keepD:
                    for k in range(N_COEFF):
                        Dn[b, n, k] = dn[k * L + l]
                point_W(q, v, l, L, dn, kn, b, pm_c, pm_P, pm_J, pm_H, pm_U, pm_V, pm_L, face)
                if keepF:
                    for a in range(6):
                        FTr[b, n, a] = face[a]
                k = k0[b] + n
                if _detect_node(k, face, b, di, df, ball_radius, window):
                    for i in range(3 * m):  # nodes n - 1, n (the crossing's start), n + 1
                        Yc[b, 0, i] = yprev[b, k % 2, i]
                        Yc[b, 1, i] = yprev[b, (k + 1) % 2, i]
                    _put_state(q, v, a1, l, L, Yc, b, 2)
                elif di[b, DI_CROSS] >= 0 and k == di[b, DI_CROSS] + 2:
                    _put_state(q, v, a1, l, L, Yc, b, 3)
                _put_state(q, v, a1, l, L, yprev, b, k % 2)
                n_done[b] = n + 1
                if k >= last[b]:  # the member's motion ends here
                    live[l] = False
                    nlive -= 1
                    continue
                cross = di[b, DI_CROSS]
                if (stop_after >= 0 and cross >= 0 and k >= cross + 1 + stop_after
                        and df[b, DF_VC] >= strike_speed):
                    status[b] = STOPPED
                    live[l] = False
                    nlive -= 1
            if nlive == 0:
                break
        for l in range(L):
            b = b0 + l
            if n_done[b] == 0 or status[b] == DIVERGED:  # not running, or kept its starting state
                continue
            for i in range(m):
                y[b, i] = q[i * L + l]
                y[b, m + i] = v[i * L + l]
                ydd[b, i] = a1[i * L + l]
            k0[b] += n_done[b] - 1


# FRESH: the exact head's ``fresh`` flag is passed as a run-time boolean (``L > 0``, ``L < 0``), not the
# literal True / False: numba compiles a call with a literal argument as its own specialisation, and the
# head's two copies doubled its compile time (the lanes-abreast head is the kernel's largest part)

if _HAVE_NUMBA:
    # the kernel's helpers are inlined (numba IR): a call with array arguments costs reference counting
    _inline = numba.njit(cache=True, inline="always")
    _stage = _inline(_stage)
    _accel = _inline(_accel)
    _rhs = _inline(_rhs)
    point_W = _inline(point_W)
    _detect_node = _inline(_detect_node)
    _put_state = _inline(_put_state)
    points_W = numba.njit(cache=True)(points_W)
    integrate_serial = numba.njit(cache=True, nogil=True)(_integrate)
else:  # pragma: no cover
    integrate_serial = _integrate


def _phi(A, t):
    """exp(t A) and phi_1, phi_2, phi_3 (t A) of a 2x2 A, from one exponential of the augmented matrix
    [[t A, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], 0] (no cancellation for small t A)."""
    from scipy.linalg import expm

    Z = np.zeros((8, 8))
    Z[:2, :2] = t * A
    for k in range(3):
        Z[2 * k:2 * k + 2, 2 * k + 2:2 * k + 4] = np.eye(2)
    X = expm(Z)
    return X[:2, :2], X[:2, 2:4], X[:2, 4:6], X[:2, 6:8]


def etd_coefficients(omega2, damping, h: float) -> np.ndarray:
    """(m, N_ETD) the ETDRK4 coefficients of each mode's oscillator L = [[0, 1], [-omega_i^2, -D_i]] for
    the step h (s): columns ``ETD_*`` (module docstring). Only the second columns of the phi functions
    are kept: N acts on the velocity alone."""
    w2, d = np.asarray(omega2, dtype=float), np.asarray(damping, dtype=float)
    out = np.zeros((w2.size, N_ETD))
    for i in range(w2.size):
        A = np.array([[0.0, 1.0], [-w2[i], -d[i]]])
        Eh, P1h, P2h, _ = _phi(A, 0.5 * h)
        E, P1, P2, P3 = _phi(A, h)
        out[i, ETD_EH:ETD_EH + 4] = Eh.ravel()
        out[i, ETD_E:ETD_E + 4] = E.ravel()
        for col, P in ((ETD_P1H, P1h), (ETD_P2H, P2h), (ETD_P1, P1), (ETD_P2, P2), (ETD_W1, P1 - 3 * P2 + 4 * P3),
                       (ETD_W2, 2 * (P2 - 2 * P3)), (ETD_W3, 4 * P3 - P2)):
            out[i, col:col + 2] = P[:, 1]
    return out


def system_arrays(model):
    """The model's matrices in the layouts the kernel reads (both row blocks and BLAS transposes); with
    ``exact_head`` those of the club without its head (the kernel adds the head)."""
    m = model.n_modes
    if model.options.exact_head:
        K, G, F = shaft_system(model)
    else:
        K, G, F = model.K, model.G, model.F
    Kf = np.ascontiguousarray(K.reshape(N_DRIVE, m * m))
    Gf = np.ascontiguousarray(G.reshape(3, m * m))
    Ff = np.ascontiguousarray(F)
    return (np.ascontiguousarray(model.omega2), np.ascontiguousarray(model.damping), Kf, np.ascontiguousarray(Kf.T),
            Ff, np.ascontiguousarray(Ff.T), Gf, np.ascontiguousarray(Gf.T))
