"""Outputs of the club model for given states: head points, head rotation, grip wrench, energies and
the shaft's centreline (numpy over arrays of n states; ``ClubPhysics`` has compiled accessors).

Every function takes the model, the club frame's kinematics ``kin`` (a ``FrameKinematics`` of
length n) and modal states q, qd (and qdd) of shape (n, m). Results are in W (SI) unless noted.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from golf_env.dynamics.basis import ShapeBasis, gauss
from golf_env.dynamics.drive import N_DRIVE, FrameKinematics, pack_frames
from golf_env.dynamics.integrator import points_W
from golf_env.dynamics.model import ClubModel
from golf_env.geometry import cross3


def head_states(model: ClubModel, kin: FrameKinematics, q, qd) -> dict:
    """Head outputs for n states: modal q, qd (n, m) with kinematics ``kin`` of length n.

    Keys (arrays with leading n): q, qd, kin, R_WC, face_center, face_velocity, cg, cg_velocity
    (W; m, m/s), tip_deflection (toe-down, lead; m), tip_rotation (phi in C, rad), head_rotation
    (R_WH), face_normal (W).
    """
    head = model.club.head
    d = kin.drive(model.options.gravity)
    q, qd = np.atleast_2d(q), np.atleast_2d(qd)
    fc = head_point(model, kin, q, qd, d, head.face_center)
    cg = head_point(model, kin, q, qd, d, head.cg)
    tip, phi = model.tip_displacement(q)
    Rh = head_rotation(model, kin.R, phi)
    return dict(q=q, qd=qd, kin=kin, face_center=fc[0], face_velocity=fc[1], cg=cg[0], cg_velocity=cg[1],
                tip_deflection=tip, tip_rotation=phi, head_rotation=Rh, face_normal=Rh @ head.face_normal,
                R_WC=kin.R)


def head_state(model: ClubModel, kin: FrameKinematics, q, qd, t: float = 0.0) -> dict:
    """``head_states`` for a single state (kinematics of length 1), with scalar time ``t``."""
    s = head_states(model, kin, q, qd)
    out = {k: (v if k == "kin" else v[0]) for k, v in s.items()}
    out["t"] = t
    return out


def head_point(model, kin, q, qd, drive, offset_H):
    """Position and velocity in W (n, 3) of a head point (offset from the tip, in H) for n states: the
    integrator's compiled evaluation (``integrator.point_W``) of the model's second-order point
    (``ClubModel.point_in_C``, ``point_velocity_in_C``) with the drive (n, 15) for the axial stretch."""
    q, qd = np.atleast_2d(q), np.atleast_2d(qd)
    n = q.shape[0]
    frames = np.ascontiguousarray(pack_frames(kin.map(lambda a: np.asarray(a)[None]))[:, 0])
    out = np.empty((n, 6))
    points_W(np.ascontiguousarray(np.concatenate([q, qd], axis=1)), np.ascontiguousarray(drive, dtype=float),
             frames, *model.point_map(offset_H).arrays(), out)
    return out[:, :3], out[:, 3:]


def head_rotation(model, R_WC, phi):
    """R_WH (n, 3, 3) of the head from R_WC and the tip-section rotation vector phi (n, 3) in C."""
    return R_WC @ Rotation.from_rotvec(phi).as_matrix() @ model.raw["R_CH"]


def _elements(model, q, qd, qdd=None):
    """Per-node element positions/velocities/accelerations in C (first order) for whole-club sums."""
    raw = model.raw
    Phi = model.Phi
    qr, qdr = q @ Phi.T, qd @ Phi.T
    P, J = raw["P_el"], raw["J_el"]
    p = raw["p0_el"][None] + np.einsum("eai,ni->nea", P, qr)
    pd = np.einsum("eai,ni->nea", P, qdr)
    phid = np.einsum("eai,ni->nea", J, qdr)
    out = dict(p=p, pd=pd, phid=phid)
    if qdd is not None:
        qddr = qdd @ Phi.T
        out["pdd"] = np.einsum("eai,ni->nea", P, qddr)
        out["phidd"] = np.einsum("eai,ni->nea", J, qddr)
    return out


def _all_masses(model):
    raw = model.raw
    m = np.concatenate([raw["m_el"], raw["m_clamp"]])
    inertia = np.concatenate([raw["I_el"], raw["I_clamp"]], axis=0)
    return m, inertia


def grip_wrench(model, kin, q, qd, qdd):
    """Force and moment (about the butt) the hands apply, in W: Newton-Euler over every element."""
    raw = model.raw
    g = np.array([0.0, 0.0, -model.options.gravity])
    el = _elements(model, q, qd, qdd)
    nc = raw["m_clamp"].size
    n = q.shape[0]
    z = np.zeros((n, nc, 3))
    p = np.concatenate([el["p"], np.broadcast_to(raw["p0_clamp"], (n, nc, 3))], axis=1)
    pd = np.concatenate([el["pd"], z], axis=1)
    pdd = np.concatenate([el["pdd"], z], axis=1)
    phid = np.concatenate([el["phid"], z], axis=1)
    phidd = np.concatenate([el["phidd"], z], axis=1)
    m, inertia = _all_masses(model)
    RT = np.swapaxes(kin.R, 1, 2)
    w = np.einsum("nij,nj->ni", RT, kin.omega)
    al = np.einsum("nij,nj->ni", RT, kin.alpha)
    A = np.einsum("nij,nj->ni", RT, kin.acceleration - g)
    # absolute acceleration minus gravity, in C
    acc = (A[:, None] + cross3(al[:, None], p) + cross3(w[:, None], cross3(w[:, None], p))
           + 2 * cross3(w[:, None], pd) + pdd)
    f = m[None, :, None] * acc
    F_C = f.sum(axis=1)
    Om = w[:, None] + phid
    Omd = al[:, None] + phidd + cross3(w[:, None], phid)
    IOm = np.einsum("eab,neb->nea", inertia, Om)
    M_C = (cross3(p, f).sum(axis=1) + np.einsum("eab,neb->na", inertia, Omd)
           + cross3(Om, IOm).sum(axis=1))
    return np.einsum("nij,nj->ni", kin.R, F_C), np.einsum("nij,nj->ni", kin.R, M_C)


def club_energies(model, kin, q, qd):
    """Absolute kinetic, strain and gravitational potential energy (J) at each node, to second order in
    the deflections (the linear model's energies: with ``exact_head`` the energy its equations conserve
    differs from their sum at third order, ``tests/test_exact_head.py``)."""
    raw = model.raw
    el = _elements(model, q, qd)
    n = q.shape[0]
    nc = raw["m_clamp"].size
    p = np.concatenate([el["p"], np.broadcast_to(raw["p0_clamp"], (n, nc, 3))], axis=1)
    pd = np.concatenate([el["pd"], np.zeros((n, nc, 3))], axis=1)
    phid = np.concatenate([el["phid"], np.zeros((n, nc, 3))], axis=1)
    m, inertia = _all_masses(model)
    RT = np.swapaxes(kin.R, 1, 2)
    w = np.einsum("nij,nj->ni", RT, kin.omega)
    v0 = np.einsum("nij,nj->ni", RT, kin.velocity)
    v = v0[:, None] + cross3(w[:, None], p) + pd
    Om = w[:, None] + phid
    ke = 0.5 * np.einsum("e,nea,nea->n", m, v, v) + 0.5 * np.einsum("nea,eab,neb->n", Om, inertia, Om)
    # gravity potential to second order: first-order CG height + geometric term of the gravity load
    gz = model.options.gravity
    r = kin.position[:, None] + np.einsum("nij,nej->nei", kin.R, p)
    pe = gz * np.einsum("e,ne->n", m, r[..., 2])
    if gz:
        d_grav = np.zeros((n, N_DRIVE))
        d_grav[:, :3] = np.einsum("nij,j->ni", RT, np.array([0.0, 0.0, gz]))
        qr = q @ model.Phi.T
        Kg = np.einsum("nk,kij->nij", d_grav, raw["Kg"])
        pe = pe + 0.5 * np.einsum("ni,nij,nj->n", qr, Kg, qr)
    return {"kinetic": ke, "strain": model.strain_energy(q), "gravity": pe}


def shaft_centreline(model: ClubModel, kin: FrameKinematics, q, s, drive=None) -> np.ndarray:
    """W positions (n, len(s), 3) of the shaft axis at arclengths ``s`` (m from the butt) for modal q
    (n, m): the lateral deflections (v, w) of the shape functions and, to second order as the head's
    ``point_in_C``, the foreshortening ``-1/2 int_clamp^s (v'^2 + w'^2) ds`` along x_C; ``drive`` (n, 15)
    adds the quasi-static axial stretch, spread evenly over the flexible length. The rigid grip
    segment [0, clamp] does not bend; at s = L this is the head's tip point ``point_in_C(q, 0)``."""
    sh = model.club.shaft
    s = np.atleast_1d(np.asarray(s, dtype=float))
    q = np.atleast_2d(q)
    p = np.zeros((q.shape[0], s.size, 3))
    p[..., 0] = s
    flex = s > sh.clamp
    if np.any(flex):
        nb = model.options.n_bend
        x, w = gauss(0.0, 1.0, 12)
        span = s[flex] - sh.clamp

        def shapes():
            basis = ShapeBasis(nb, 2, sh.clamp, sh.length)
            # the shapes at the stations (k, nb), their slopes at 12 Gauss points per station (k * 12, nb)
            return basis(s[flex]), basis((sh.clamp + span[:, None] * x).ravel(), der=1)

        psi, dpsi = model.derived(("centreline", tuple(s[flex].tolist())), shapes)
        qr = q @ model.Phi.T
        p[:, flex, 1] = qr[:, :nb] @ psi.T
        p[:, flex, 2] = qr[:, nb: 2 * nb] @ psi.T
        # foreshortening: the slopes' quadratic form integrated from the clamp to each station
        slope_v = (qr[:, :nb] @ dpsi.T).reshape(q.shape[0], span.size, x.size)
        slope_w = (qr[:, nb: 2 * nb] @ dpsi.T).reshape(q.shape[0], span.size, x.size)
        p[:, flex, 0] -= 0.5 * span * ((slope_v**2 + slope_w**2) @ w)
        if drive is not None:
            stretch = np.asarray(drive)[..., :N_DRIVE] @ model.raw["U_axial"]
            p[:, flex, 0] += stretch[:, None] * ((s[flex] - sh.clamp) / (sh.length - sh.clamp))
    return kin.position[:, None, :] + np.einsum("nij,nkj->nki", kin.R, p)
