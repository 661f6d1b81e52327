"""The flexible club as a floating-frame Rayleigh-Ritz model.

Frames and coordinates
----------------------
The club frame C (origin at the butt, ``x_C`` along the undeformed shaft) has a prescribed motion:
butt position ``r0(t)``, rotation ``R(t) = R_WC``, angular velocity ``omega`` and acceleration ``alpha``.
Relative to C, a shaft section at ``s`` (clamp <= s <= L) moves by ``v(s)`` along ``y_C`` and
``w(s)`` along ``z_C`` and twists by ``theta(s)`` about ``x_C``:

    v = sum_k a_k psi_k(s),   w = sum_k b_k psi_k(s),   theta = sum_k c_k chi_k(s).

The section rotation vector (first order) is ``phi = (theta, -w', v')`` in C. Raw coordinates are
``q = [a, b, c]``. The rigid head hangs on the tip section: its CG sits at
``p_tip + exp(phi~) c_C``, with the tip's rotation vector to second order (``theta'`` being the
torsional curvature and the section's x axis the tangent):

    phi_x = theta + 1/2 int (v' w'' - w' v'') ds,   phi_y = -w' + 1/2 theta v',   phi_z = v' + 1/2 theta w'

i.e. ``phi = J q + 1/2 q^T H_phi q``. The head's loads do work through its second-order part: the
stiffness gains ``(c x F) . H_phi`` (through the CG's position) and ``(I alpha + omega~ I omega) . H_phi``
(its rotational inertia), the moment x slope coupling that twists a bent shaft. For an isotropic
section the elastic energy ``1/2 EI (v''^2 + w''^2) + 1/2 GJ theta'^2`` is exact to third order in
these coordinates, so no cubic elastic terms are needed.

Equations of motion (d'Alembert / Lagrange, all loads of the moving frame)
--------------------------------------------------------------------------
Every material element (a Gauss point of the shaft with its mass and section inertia, and the head)
has a C-frame position ``p = p0 + P q + 1/2 q^T H q`` and rotation ``phi = J q``. With
``A = R^T (a0 - g)`` (frame acceleration minus gravity, in C), ``E = alpha~ + omega~^2``:

    M q'' + (C + G(omega)) q' + (K_e + K(A, alpha, omega)) q = F(A, alpha, omega)

* ``M = sum m P^T P + J^T I J`` (constant),
* ``G = sum 2 m P^T omega~ P + J^T (I omega~ + omega~ I - (I omega)~) J`` (gyroscopic, skew),
* ``K`` collects the inertial stiffness ``m P^T E P``, the second-order (Lagrangian) rotational terms
  of each element's inertia, and the geometric stiffness ``-sum F . H`` of the rigid-body loads on
  the second-order positions. For the shaft that last term is the classical
  ``int N(s) psi' psi'^T ds`` with the axial tension ``N(s)`` from centripetal, Euler, translational
  and gravity loads of the shaft beyond ``s`` and of the head: the centrifugal stiffening a model
  must have (Kane, Ryan and Banerjee 1987).
* ``F = -sum m P^T (A + E p0) - J^T (I alpha + omega~ I omega)``.

All time-varying terms are linear in the 12 *drive coefficients*
``d = [A_x, A_y, A_z, alpha_x, alpha_y, alpha_z, wx^2, wy^2, wz^2, wx wy, wx wz, wy wz]`` (and ``G`` in
``omega``), so their matrices are computed once per club. The model is then reduced to the lowest
``n_modes`` free-vibration modes of the club at rest (mass-normalised, so ``M = I``), with modal
damping ``2 zeta omega_i``. The axial stretch (first axial mode near 1 kHz) is quasi-static:
``u_tip = int_clamp^L N / EA ds``, added to the tip position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from golf_env.club.head import HeadSpec
from golf_env.club.shaft import ShaftSpec
from golf_env.club.spec import ClubSpec
from golf_env.constants import GRAVITY
from golf_env.dynamics.basis import ShapeBasis, gauss
from golf_env.dynamics.drive import N_DRIVE, PAIRS
from golf_env.errors import ConfigError
from golf_env.geometry import cross3, skew

_EYE = np.eye(3)
_SK = [skew(_EYE[k]) for k in range(3)]


def _pair_terms(fn):
    """For omega products: list over PAIRS of T_ii or (T_ij + T_ji), given fn(i, j) -> T_ij."""
    out = []
    for i, j in PAIRS:
        out.append(fn(i, i) if i == j else fn(i, j) + fn(j, i))
    return out


@dataclass
class ModelOptions:
    """Discretisation and physics switches of the club model.

    Attributes
    ----------
    n_bend : int
        Ritz functions per bending plane (>= 3).
    n_torsion : int
        Ritz functions for torsion (>= 1).
    n_modes : int or None
        Retained modes of the resting club (None keeps all ``2 n_bend + n_torsion``).
    n_quad : int
        Gauss points along the flexible shaft.
    geometric_stiffening : bool
        Include the geometric (tension) stiffness. Switch off only to demonstrate its necessity.
    rotary_inertia : bool
        Include section rotary inertia (Rayleigh beam). False gives an Euler-Bernoulli beam.
    second_order_rotation : bool
        The tip section's rotation to second order in the deflections (the kinematic twist
        ``1/2 int (v' w'' - w' v'') ds`` and the slope corrections ``1/2 theta v'``, ``1/2 theta w'``), in
        the head's kinematics, its outputs and the stiffness of the head's loads (the moment x slope
        twist coupling). False gives the first-order rotation ``(theta, -w', v')`` of earlier versions.
        (With ``exact_head`` the dynamics take the exact pose; this switch then sets the output maps.)
    exact_head : bool
        The head as an exact rigid body on its exact tip pose and the shaft's exact potential energy
        (``golf_env.dynamics.exact_head``: closed form in the tip's six coordinates), the rest the linear
        model without its head. On by default: it agrees with the beam elements within 0.1 deg, 1 mm and
        0.1 m/s on every validation case (README, validation). False gives the head's inertia linear
        in the deflections of earlier versions (~2.4x cheaper per swing; its closure, so face angle, is
        up to ~1 deg off at 8-13 deg of tip bend).
    gravity : float
        Gravitational acceleration (m/s^2) along -Z_W; 0 switches gravity off.
    """

    n_bend: int = 5
    n_torsion: int = 2
    n_modes: int | None = 9
    n_quad: int = 40
    geometric_stiffening: bool = True
    rotary_inertia: bool = True
    second_order_rotation: bool = True
    exact_head: bool = True
    gravity: float = GRAVITY


#: stations along the flexible shaft at which ``ClubModel.bending_strain`` is evaluated
STRAIN_STATIONS = 25
#: the tip slope (deg) beyond which the reduced model leaves its valid range: its shaft inertia and
#: gyroscopic terms are those of moderate rotations (the exact head is exact at any slope); scripted
#: swings bend the catalogue shafts to 9-19 deg, and random-action episodes that diverge pass 50 deg
#: first (``benchmarks/fuzz_robot_swing.py``)
MAX_TIP_SLOPE_DEG = 40.0

#: the head treatments by name (``golf-env simulate|validate --inertia``): the ModelOptions fields they set
HEAD_MODELS = {"exact": {"exact_head": True}, "first-order": {"exact_head": False}}
#: the name of ``ModelOptions()``'s head treatment
DEFAULT_HEAD = "exact"


@dataclass
class ClubModel:
    """Assembled, modally reduced club model. Build with ``ClubModel.build(club, options)``.

    Modal arrays (m = number of retained modes):

    ``omega2`` (m,) squared natural frequencies (rad^2/s^2) of the club at rest,
    ``damping`` (m,) modal damping ``2 zeta omega``,
    ``K`` (12, m, m), ``F`` (12, m), ``G`` (3, m, m): drive-coefficient matrices,
    ``Phi`` (n_raw, m): raw Ritz coordinates of each mode.
    """

    club: ClubSpec
    options: ModelOptions
    omega2: np.ndarray
    damping: np.ndarray
    K: np.ndarray
    F: np.ndarray
    G: np.ndarray
    Phi: np.ndarray
    raw: dict = field(repr=False)  # raw-coordinate matrices and output maps
    _derived: dict = field(default_factory=dict, repr=False, compare=False)

    def derived(self, key, make):
        """A quantity derived from this (immutable) model, computed once by ``make()`` and kept."""
        if key not in self._derived:
            self._derived[key] = make()
        return self._derived[key]

    @property
    def n_modes(self) -> int:
        return self.omega2.size

    @property
    def natural_frequencies_hz(self) -> np.ndarray:
        return np.sqrt(np.maximum(self.omega2, 0.0)) / (2 * np.pi)

    # ------------------------------------------------------------------------------------------
    @classmethod
    def build(cls, club: ClubSpec, options: ModelOptions | None = None) -> "ClubModel":
        opt = options or ModelOptions()
        if opt.n_bend < 1 or opt.n_torsion < 1:
            raise ConfigError(f"n_bend ({opt.n_bend}) and n_torsion ({opt.n_torsion}) must be >= 1", "model options",
                              "n_bend")
        n_raw = 2 * opt.n_bend + opt.n_torsion
        if opt.n_modes is not None and not 1 <= opt.n_modes <= n_raw:
            raise ConfigError(f"n_modes = {opt.n_modes}, but the model has {n_raw} Ritz functions (2 n_bend + "
                              f"n_torsion = 2 x {opt.n_bend} + {opt.n_torsion}): give 1 to {n_raw}", "model options",
                              "n_modes")
        raw = assemble_raw(club.shaft, club.head, opt)
        M, Ke = raw["M"], raw["Ke"]
        w2, Phi = _eigh(Ke, M)
        m = len(w2) if opt.n_modes is None else opt.n_modes
        w2, Phi = w2[:m], Phi[:, :m]
        # fix the sign of each mode: largest raw component positive (reproducible output)
        idx = np.argmax(np.abs(Phi), axis=0)
        Phi = Phi * np.sign(Phi[idx, np.arange(m)])
        K = np.einsum("ia,kij,jb->kab", Phi, raw["K"], Phi)
        G = np.einsum("ia,kij,jb->kab", Phi, raw["G"], Phi)
        F = np.einsum("ia,ki->ka", Phi, raw["F"])
        zeta = club.shaft.damping_ratio
        damping = 2.0 * zeta * np.sqrt(np.maximum(w2, 0.0))
        return cls(club=club, options=opt, omega2=w2, damping=damping, K=np.ascontiguousarray(K),
                   F=np.ascontiguousarray(F), G=np.ascontiguousarray(G), Phi=Phi, raw=raw)

    # ---- output maps (modal coordinates -> C-frame kinematics) ---------------------------------
    def tip_maps(self):
        """Modal maps (P2 (2, m), J3 (3, m), H3 (3, m, m)) of the tip translation (toe-down, lead) and
        rotation vector ``phi = J3 q + 1/2 q^T H3 q``."""
        return self.derived("tip_maps", lambda: (np.ascontiguousarray(self.raw["P_tip"][1:] @ self.Phi),
                                                 np.ascontiguousarray(self.raw["J_tip"] @ self.Phi),
                                                 np.ascontiguousarray(self._modal_H_phi())))

    def _modal_H_phi(self):
        return np.einsum("ia,kij,jb->kab", self.Phi, self.raw["H_phi"], self.Phi)

    def tip_rotation_vector(self, qr):
        """Rotation vector phi (..., 3) of the tip section in C, second order, for raw coordinates qr."""
        return qr @ self.raw["J_tip"].T + 0.5 * np.einsum("...i,kij,...j->...k", qr, self.raw["H_phi"], qr)

    def tip_displacement(self, q):
        """Tip translation (v, w) and rotation vector phi (3, second order) in C, for modal q (..., m)."""
        r = q @ self.Phi.T
        return r @ self.raw["P_tip"][1:].T, self.tip_rotation_vector(r)

    def point_in_C(self, q, offset_H, drive=None):
        """C-frame position of a head point (offset from the tip, in H), second order in q.

        ``drive`` (..., 15) adds the quasi-static axial stretch of the shaft.
        """
        raw = self.raw
        qr = q @ self.Phi.T
        phi = self.tip_rotation_vector(qr)
        uv = qr @ raw["P_tip"].T  # (0, v, w)
        fore = 0.5 * np.einsum("...i,ij,...j->...", qr, raw["H_fore"], qr)
        c = raw["R_CH"] @ np.asarray(offset_H, dtype=float)
        rot_c = _rotate_small(phi, c)
        p = np.zeros(np.shape(q)[:-1] + (3,))
        p[..., 0] = raw["L"] + fore
        if drive is not None:
            p[..., 0] += drive[..., :N_DRIVE] @ raw["U_axial"]
        p = p + uv + rot_c
        return p, phi

    def point_velocity_in_C(self, q, qd, offset_H):
        """Relative velocity (d/dt in C) of a head point (..., 3): the time derivative of
        ``point_in_C`` to second order in (q, qd), the axial stretch held:
        ``P qd + (q^T H_fore qd) e_x + phi' x c + 1/2 (phi' x (phi x c) + phi x (phi' x c))`` with
        ``phi'_a = (J qd)_a + q^T H_phi[a] qd``."""
        raw = self.raw
        c = raw["R_CH"] @ np.asarray(offset_H, dtype=float)
        qr, qdr = q @ self.Phi.T, qd @ self.Phi.T
        phi = self.tip_rotation_vector(qr)
        phid = qdr @ raw["J_tip"].T + np.einsum("...i,kij,...j->...k", qr, raw["H_phi"], qdr)
        v = qdr @ raw["P_tip"].T + cross3(phid, c)
        v[..., 0] += np.einsum("...i,ij,...j->...", qr, raw["H_fore"], qdr)
        pc = cross3(phi, c)
        return v + 0.5 * (cross3(phid, pc) + cross3(phi, cross3(phid, c)))

    def point_map(self, offset_H) -> "PointMap":
        """Modal maps of a head point (offset from the tip, in H) for compiled evaluation (``PointMap``)."""
        key = ("point_map", tuple(np.asarray(offset_H, dtype=float).tolist()))
        return self.derived(key, lambda: self._point_map(offset_H))

    def _point_map(self, offset_H) -> "PointMap":
        raw, Phi = self.raw, self.Phi
        c = raw["R_CH"] @ np.asarray(offset_H, dtype=float)
        V = (raw["P_tip"] - skew(c) @ raw["J_tip"]) @ Phi
        H = np.concatenate([(Phi.T @ raw["H_fore"] @ Phi)[None], self._modal_H_phi()], axis=0)
        arrays = (c, raw["P_tip"] @ Phi, raw["J_tip"] @ Phi, H, raw["U_axial"], V)
        return PointMap(*(np.ascontiguousarray(a, dtype=float) for a in arrays), L=float(raw["L"]))

    def strain_energy(self, q):
        return 0.5 * np.sum(self.omega2 * q**2, axis=-1)

    def strain_map(self):
        """(S (2 k + 2, m), r (k,), s (k,)): the rows of S map modal coordinates to the curvatures v'' then
        w'' (1/m) at the :data:`STRAIN_STATIONS` k stations s of the flexible shaft (clamp to tip), then
        to the tip slopes v'(L), w'(L); r is the section's radius at the stations, ``sqrt(2 rho I /
        rho A)`` (the RMS radius of a thin tube: I / A = (r_o^2 + r_i^2) / 4; on the catalogue shafts
        7.5 mm at the butt to 3.9 mm at the tip, their 15.2 and 8.5 mm tubes)."""
        def make():
            sh, nb = self.club.shaft, self.options.n_bend
            s = np.linspace(sh.clamp, sh.length, STRAIN_STATIONS)
            B = ShapeBasis(nb, 2, sh.clamp, sh.length)
            d2, t1 = B(s, 2), B(np.array([sh.length]), 1)
            r = np.sqrt(2.0 * np.asarray(sh.rotary_inertia(s), dtype=float) / np.asarray(sh.mass_per_length(s),
                                                                                            dtype=float))
            Pv, Pw = self.Phi[:nb], self.Phi[nb:2 * nb]
            return np.ascontiguousarray(np.concatenate([d2 @ Pv, d2 @ Pw, t1 @ Pv, t1 @ Pw])), r, s
        return self.derived("strain_map", make)

    def shaft_loads(self, q):
        """(strain, tip sine) (...,) for modal q (..., m): the largest bending strain in the shaft's fibres,
        ``kappa(s) r(s)`` over the stations of ``strain_map`` with the curvature kappa = |(v'', w'')| (its
        small-slope form) and r the section's RMS radius (the outer fibre's strain is ~5 % more on a 1 mm
        wall); and |(v'(L), w'(L))|, the sine of the tip's slope (the exact tangent of the inextensible
        shaft). NaN where q is not finite."""
        S, r, _ = self.strain_map()
        q = np.asarray(q, dtype=float)
        out = np.empty((2, math.prod(q.shape[:-1])))
        _shaft_loads(np.ascontiguousarray(q.reshape(-1, q.shape[-1])), S, r, out)
        return out[0].reshape(q.shape[:-1]), out[1].reshape(q.shape[:-1])

    def bending_strain(self, q):
        """The largest bending strain (...,) in the shaft's fibres for modal q (..., m) (``shaft_loads``)."""
        return self.shaft_loads(q)[0]

    def tip_slope_deg(self, q):
        """The shaft's slope at the tip (...,) (deg from the grip's axis) for modal q (..., m); 90 where the
        tangent is past it (``shaft_loads``)."""
        return np.degrees(np.arcsin(np.minimum(self.shaft_loads(q)[1], 1.0)))

    def quasi_static(self, drive) -> np.ndarray:
        """Modal coordinates in quasi-static equilibrium under drive coefficients (..., 15)."""
        d = np.asarray(drive, dtype=float)[..., :N_DRIVE]
        A = np.diag(self.omega2) + np.einsum("...k,kij->...ij", d, self.K)
        return np.linalg.solve(A, (d @ self.F)[..., None])[..., 0]

    def system_matrices(self, drive):
        """(Keff, G, F) of the modal system for one set of drive coefficients (15,)."""
        d = np.asarray(drive, dtype=float)
        Keff = np.diag(self.omega2) + np.einsum("k,kij->ij", d[:N_DRIVE], self.K)
        G = np.einsum("k,kij->ij", d[N_DRIVE:], self.G) + np.diag(self.damping)
        return Keff, G, d[:N_DRIVE] @ self.F


def _shaft_loads(q, S, r, out):
    """``ClubModel.shaft_loads`` of modal states q (n, m) with the ``strain_map`` (S, r) into out (2, n):
    the largest strain over the stations and the tip slope's sine (compiled: an environment checks them
    every step). Each member's curvatures are summed over the modes in order, with the stations abreast
    (S's columns as rows: the station loop is unit-stride and SIMD; 0.27 -> 0.13 us a member)."""
    n, m = q.shape
    k = r.shape[0]
    St = np.ascontiguousarray(S.T)  # (m, 2k + 2)
    c = np.empty(2 * k + 2)
    for i in range(n):
        for j in range(2 * k + 2):
            c[j] = 0.0
        for a in range(m):
            x = q[i, a]
            row = St[a]
            for j in range(2 * k + 2):
                c[j] += row[j] * x
        worst = 0.0
        bad = False
        for j in range(k):
            e = np.sqrt(c[j] * c[j] + c[k + j] * c[k + j]) * r[j]
            bad |= not e == e
            worst = max(worst, e)
        out[0, i] = np.nan if bad else worst
        out[1, i] = np.sqrt(c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1])


try:  # numba is a core dependency; the fallback keeps the package importable without it
    from golf_env.jit import numba as _nb

    _shaft_loads = _nb.njit(cache=True)(_shaft_loads)
except ImportError:  # pragma: no cover
    pass
#: the compiled ``shaft_loads`` for another compiled caller: (q (n, m), S, r, out (2, n)) with ``strain_map``'s
#: S and r
shaft_loads_kernel = _shaft_loads


@dataclass(frozen=True)
class PointMap:
    """A head point as modal maps (m = modes): its C-frame position is, to second order,
    ``(L + 1/2 q^T H[0] q + d . U, 0, 0) + P q + exp(phi~) c`` with the tip rotation
    ``phi_a = (J q)_a + 1/2 q^T H[1 + a] q``, and its velocity relative to C is ``V q'`` (as
    ``ClubModel.point_in_C`` / ``point_velocity_in_C``).

    c (3,) offset in C; P, J, V (3, m); H (4, m, m) foreshortening and rotation Hessians; U (12,) axial
    stretch per drive coefficient; L (m).
    """

    c: np.ndarray
    P: np.ndarray
    J: np.ndarray
    H: np.ndarray
    U: np.ndarray
    V: np.ndarray
    L: float

    def arrays(self) -> tuple:
        return (self.c, self.P, self.J, self.H, self.U, self.V, self.L)


def _rotate_small(phi, c):
    """exp(phi~) c to second order: c + phi x c + 1/2 phi x (phi x c)."""
    pc = cross3(phi, c)
    return c + pc + 0.5 * cross3(phi, pc)


def _eigh(K, M):
    from scipy.linalg import eigh

    w2, V = eigh(K, M)
    return w2, V


def assemble_raw(shaft: ShaftSpec, head: HeadSpec, opt: ModelOptions) -> dict:
    """Raw Ritz matrices of the club (see module docstring)."""
    nb, nt = opt.n_bend, opt.n_torsion
    n = 2 * nb + nt
    ia, ib, ic = slice(0, nb), slice(nb, 2 * nb), slice(2 * nb, n)
    L, sc = shaft.length, shaft.clamp
    bend = ShapeBasis(nb, 2, sc, L)
    tors = ShapeBasis(nt, 1, sc, L)
    s, wq = gauss(sc, L, opt.n_quad)

    psi, dpsi, ddpsi = bend(s), bend(s, 1), bend(s, 2)
    chi, dchi = tors(s), tors(s, 1)
    mu = shaft.mass_per_length(s)
    rhoI = shaft.rotary_inertia(s) if opt.rotary_inertia else np.zeros_like(s)
    rhoJ = shaft.polar_inertia(s) if opt.rotary_inertia else np.zeros_like(s)

    # --- shaft elements at the Gauss points
    nq = s.size
    P = np.zeros((nq, 3, n))
    P[:, 1, ia] = psi
    P[:, 2, ib] = psi
    J = np.zeros((nq, 3, n))
    J[:, 0, ic] = chi
    J[:, 1, ib] = -dpsi
    J[:, 2, ia] = dpsi
    m_el = mu * wq
    I_el = np.zeros((nq, 3, 3))
    I_el[:, 0, 0] = rhoJ * wq
    I_el[:, 1, 1] = rhoI * wq
    I_el[:, 2, 2] = rhoI * wq
    p0 = np.zeros((nq, 3))
    p0[:, 0] = s

    # --- tip maps
    sL = np.array([L])
    P_tip = np.zeros((3, n))
    P_tip[1, ia] = bend(sL)[0]
    P_tip[2, ib] = bend(sL)[0]
    J_tip = np.zeros((3, n))
    J_tip[0, ic] = tors(sL)[0]
    J_tip[1, ib] = -bend(sL, 1)[0]
    J_tip[2, ia] = bend(sL, 1)[0]
    # foreshortening of the tip: x_tip = L - 1/2 int (v'^2 + w'^2)  ->  H_fore
    D2 = np.einsum("q,qi,qj->ij", wq, dpsi, dpsi)
    H_fore = np.zeros((n, n))
    H_fore[ia, ia] = -D2
    H_fore[ib, ib] = -D2
    # tip rotation vector to second order, phi_a = (J_tip q)_a + 1/2 q^T H_phi[a] q: with theta' the torsional
    # curvature and the section's x axis along the tangent (v', w'), the rotation vector is
    #   phi_x = theta + 1/2 int (v' w'' - w' v'') ds,  phi_y = -w' + 1/2 theta v',  phi_z = v' + 1/2 theta w'
    H_phi = np.zeros((3, n, n))
    if opt.second_order_rotation:
        S = np.einsum("q,qi,qj->ij", wq, dpsi, ddpsi)
        S = S - S.T  # int (psi_i' psi_j'' - psi_i'' psi_j') ds
        H_phi[0][ia, ib] = 0.5 * S
        H_phi[0][ib, ia] = 0.5 * S.T
        tw = 0.5 * np.outer(tors(sL)[0], bend(sL, 1)[0])  # 1/2 chi(L) psi'(L)^T
        H_phi[1][ic, ia] = tw
        H_phi[1][ia, ic] = tw.T
        H_phi[2][ic, ib] = tw
        H_phi[2][ib, ic] = tw.T

    # --- head element
    R_CH = head.R_CH
    cC = R_CH @ head.cg
    IC = R_CH @ head.inertia @ R_CH.T
    mh = head.mass
    p0h = np.array([L, 0.0, 0.0]) + cC
    Ph = P_tip - skew(cC) @ J_tip
    # second-order position of the head CG, per component i: H_fore (x only) + J^T Hphi_i J
    Hh = np.zeros((3, n, n))
    Hh[0] = H_fore
    for i in range(3):
        e = _EYE[i]
        Hphi = 0.5 * (np.outer(e, cC) + np.outer(cC, e)) - cC[i] * _EYE
        Hh[i] += J_tip.T @ Hphi @ J_tip
        Hh[i] += np.einsum("a,anm->nm", np.cross(_EYE, cC)[:, i], H_phi)  # (1/2 q^T H_phi q) x c

    # stack all elements (shaft points + head)
    P_all = np.concatenate([P, Ph[None]], axis=0)
    J_all = np.concatenate([J, J_tip[None]], axis=0)
    m_all = np.concatenate([m_el, [mh]])
    I_all = np.concatenate([I_el, IC[None]], axis=0)
    p0_all = np.concatenate([p0, p0h[None]], axis=0)

    M = np.einsum("e,eai,eaj->ij", m_all, P_all, P_all) + np.einsum("eai,eab,ebj->ij", J_all, I_all, J_all)

    # elastic stiffness
    Ke = np.zeros((n, n))
    Dvv, Dww, Dvw = shaft.bending_stiffness(s)  # curvature (v'', w'') stiffness, principal axes at the spine angle
    Ke[ia, ia] = np.einsum("q,qi,qj->ij", wq * Dvv, ddpsi, ddpsi)
    Ke[ib, ib] = np.einsum("q,qi,qj->ij", wq * Dww, ddpsi, ddpsi)
    Ke[ia, ib] = np.einsum("q,qi,qj->ij", wq * Dvw, ddpsi, ddpsi)
    Ke[ib, ia] = Ke[ia, ib].T
    Ke[ic, ic] = np.einsum("q,qi,qj->ij", wq * shaft.GJ(s), dchi, dchi)

    # --- drive-coefficient matrices
    Kd = np.zeros((N_DRIVE, n, n))
    Fd = np.zeros((N_DRIVE, n))
    Gd = np.zeros((3, n, n))
    mP = m_all[:, None, None] * P_all
    PTP = lambda E: np.einsum("eai,ab,ebj->ij", mP, E, P_all)  # noqa: E731
    JIJ = lambda Ie: np.einsum("eai,eab,ebj->ij", J_all, Ie, J_all)  # noqa: E731
    Ie_k = [I_all @ _EYE[k] for k in range(3)]  # (ne, 3): I e_k

    # translational acceleration A: only forcing (and geometric stiffness below)
    for k in range(3):
        Fd[k] = -np.einsum("eai,a->i", mP, _EYE[k])
    # angular acceleration alpha_k
    for k in range(3):
        Kd[3 + k] = PTP(_SK[k])
        Kr = I_all @ _SK[k] - 0.5 * skew(Ie_k[k])
        Kd[3 + k] += JIJ(Kr)
        Fd[3 + k] = -np.einsum("eai,ea->i", mP, p0_all @ _SK[k].T) - np.einsum("eai,ea->i", J_all, Ie_k[k])
    # omega products
    Ttr = _pair_terms(lambda i, j: np.outer(_EYE[i], _EYE[j]) - (i == j) * _EYE)

    def Trot(i, j):
        return (_SK[i] @ I_all @ _SK[j]
                - 0.5 * (np.einsum("ea,b->eab", Ie_k[i], _EYE[j]) + np.einsum("a,eb->eab", _EYE[i], Ie_k[j]))
                + I_all[:, i, j][:, None, None] * _EYE)

    Trr = _pair_terms(Trot)
    Tf = _pair_terms(lambda i, j: np.einsum("ab,eb->ea", _SK[i], Ie_k[j]))  # omega~ I omega terms
    for p in range(6):
        Kd[6 + p] = PTP(Ttr[p]) + JIJ(Trr[p])
        Fd[6 + p] = -np.einsum("eai,ea->i", mP, p0_all @ Ttr[p].T) - np.einsum("eai,ea->i", J_all, Tf[p])
    # gyroscopic
    for k in range(3):
        Gd[k] = 2.0 * PTP(_SK[k]) + JIJ(I_all @ _SK[k] + _SK[k] @ I_all - skew(Ie_k[k]))

    # --- geometric stiffness: tension N(s) per drive coefficient, and the head's second-order terms
    # loads per unit mass in C (A + E p0) for each coefficient, at p0
    def unit_load(p0v):
        out = np.zeros((N_DRIVE,) + p0v.shape)
        for k in range(3):
            out[k] = _EYE[k]
            out[3 + k] = p0v @ _SK[k].T
        for p in range(6):
            out[6 + p] = p0v @ Ttr[p].T
        return out

    load_shaft = unit_load(p0)  # (12, nq, 3)
    load_head = unit_load(p0h)  # (12, 3)
    # I alpha + omega~ I omega of the head per coefficient (minus its inertial moment, C frame)
    moment_head = np.zeros((N_DRIVE, 3))
    for k in range(3):
        moment_head[3 + k] = IC @ _EYE[k]
    for p, T in enumerate(_pair_terms(lambda i, j: _SK[i] @ IC @ _EYE[j])):
        moment_head[6 + p] = T
    # tension N_k(s_q) = -int_s^L mu load_x ds - m_h load_head_x  (evaluated at Gauss points)
    Ns = _tension_at(s, shaft.mass_per_length, load_shaft[..., 0], L) - mh * load_head[:, 0][:, None]
    Kg = np.zeros((N_DRIVE, n, n))
    if opt.geometric_stiffening:
        for k in range(N_DRIVE):
            Dk = np.einsum("q,qi,qj->ij", wq * (Ns[k] + mh * load_head[k, 0]), dpsi, dpsi)
            Kg[k][ia, ia] += Dk
            Kg[k][ib, ib] += Dk
            Kg[k] += mh * np.einsum("i,inm->nm", load_head[k], Hh)
            Kg[k] += np.einsum("a,anm->nm", moment_head[k], H_phi)  # the head's inertial moment x phi_2
        Kd += Kg
    # quasi-static axial stretch at the tip: int N / EA
    U_axial = np.einsum("q,kq->k", wq / shaft.EA(s), Ns)

    # rigid clamp segment [0, s_c] (hands): only for whole-club outputs (wrench, energy)
    if sc > 0:
        s_cl, w_cl = gauss(0.0, sc, 12)
        m_cl = shaft.mass_per_length(s_cl) * w_cl
        I_cl = np.zeros((s_cl.size, 3, 3))
        if opt.rotary_inertia:
            I_cl[:, 0, 0] = shaft.polar_inertia(s_cl) * w_cl
            I_cl[:, 1, 1] = I_cl[:, 2, 2] = shaft.rotary_inertia(s_cl) * w_cl
    else:
        s_cl, m_cl, I_cl = np.zeros(0), np.zeros(0), np.zeros((0, 3, 3))
    p0_cl = np.zeros((s_cl.size, 3))
    p0_cl[:, 0] = s_cl

    return dict(M=M, Ke=Ke, K=Kd, F=Fd, G=Gd, Kg=Kg, P_tip=P_tip, J_tip=J_tip, H_fore=H_fore, H_phi=H_phi, R_CH=R_CH,
                cC=cC, IC=IC, L=L, n=n, nb=nb, nt=nt, s=s, wq=wq, tension=Ns, U_axial=U_axial,
                P_el=P_all, J_el=J_all, m_el=m_all, I_el=I_all, p0_el=p0_all, m_clamp=m_cl, I_clamp=I_cl,
                p0_clamp=p0_cl)


def _tension_at(s, mu_fn, load_x, L):
    """-int_{s_q}^{L} mu(s) load_x(s) ds at each station s_q, for each coefficient: (12, nq).

    Every coefficient's axial load per unit mass is affine in s (``a_k + b_k s``), so the integral
    is done with Gauss quadrature on each sub-interval [s_q, L], exact for polynomial mu up to
    high degree and accurate for tables.
    """
    b = (load_x[:, -1] - load_x[:, 0]) / (s[-1] - s[0])
    a = load_x[:, 0] - b * s[0]
    xg, wg = np.polynomial.legendre.leggauss(24)
    out = np.zeros((load_x.shape[0], s.size))
    for q, sq in enumerate(s):
        x = 0.5 * (L - sq) * (xg + 1) + sq
        w = 0.5 * (L - sq) * wg * mu_fn(x)
        out[:, q] = -(a * w.sum() + b * (w @ x))
    return out
