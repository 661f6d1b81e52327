"""From cleaned markers to the club's 6-DOF motion: rigid-cluster fits, the static calibration that
locates the butt point, shaft axis and face relative to the marker clusters, and the lab -> world
transform from the address pose.

Calibration trial (``calibrate_club_markers``): the club held still (at address, or on a stand)
with, besides the grip triad and the head markers, a ``BUTT`` marker on the butt cap (on the shaft
axis), a ``TIP`` marker on the shaft just above the hosel, and three markers on the face
(``FACE_C`` at the face centre, ``FACE_HEEL`` and ``FACE_TOP``). Least-squares rigid fits over all
its frames give the shaft axis and butt point in the grip triad's frame and the face centre and
normal in the head cluster's frame, with the fit residuals; the club frame's roll about the shaft
is set by the face normal and the club's loft and face angle (``ClubSpec``). Nothing is assumed
about where the clusters sit on the club.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from golf_env.dynamics.basis import ShapeBasis
from golf_env.dynamics.drive import drive_coefficients
from golf_env.dynamics.model import ClubModel
from golf_env.errors import ConfigError
from golf_env.geometry import skew
from golf_env.mocap.markers import MarkerSet

CAL_MARKERS = ["BUTT", "TIP", "FACE_C", "FACE_HEEL", "FACE_TOP"]


def kabsch(ref: np.ndarray, x: np.ndarray):
    """Best rigid transforms x ~ R ref + p for each frame: ref (k, 3), x (n, k, 3) -> R (n,3,3), p (n,3), rms (n,)."""
    rc = ref.mean(axis=0)
    xc = x.mean(axis=1)
    H = np.einsum("ki,nkj->nij", ref - rc, x - xc[:, None])
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(np.einsum("nij,njk->nik", Vt.transpose(0, 2, 1), U.transpose(0, 2, 1))))
    D = np.zeros((x.shape[0], 3, 3))
    D[:, 0, 0] = D[:, 1, 1] = 1.0
    D[:, 2, 2] = d
    R = np.einsum("nji,njk,nlk->nil", Vt, D, U)
    p = xc - np.einsum("nij,j->ni", R, rc)
    fit = np.einsum("nij,kj->nki", R, ref) + p[:, None]
    rms = np.sqrt(np.mean(np.sum((fit - x) ** 2, axis=2), axis=1))
    return R, p, rms


def cluster_shape(x: np.ndarray) -> np.ndarray:
    """Mean shape (k, 3) of a rigid cluster seen in frames x (n, k, 3), in its own centred frame."""
    ref = x[0] - x[0].mean(axis=0)
    for _ in range(3):  # Procrustes: align every frame to the current mean shape, average
        R, p, _ = kabsch(ref, x)
        local = np.einsum("nji,nkj->nki", R, x - p[:, None])
        ref = local.mean(axis=0)
        ref -= ref.mean(axis=0)
    return ref


@dataclass
class ClubMarkerCalibration:
    """Where the club is relative to its marker clusters (from a static calibration trial).

    Grip-cluster frame quantities: ``grip_shape`` (k, 3), ``butt`` (3,) and the rotation
    ``R_gC`` (C axes in the grip frame). Head-cluster frame: ``head_shape``, ``face_center`` and
    ``face_normal``. ``residuals``: RMS rigid-fit residuals (m) of each cluster over the trial.
    """

    grip_markers: list
    head_markers: list
    grip_shape: np.ndarray
    head_shape: np.ndarray
    butt: np.ndarray
    R_gC: np.ndarray
    face_center: np.ndarray
    face_normal: np.ndarray
    residuals: dict


def calibrate_club_markers(trial: MarkerSet, club, grip_markers, head_markers, sag_correction: bool = True,
                           tip_marker_s: float | None = None) -> ClubMarkerCalibration:
    """Static calibration (see the module docstring); errors name missing markers.

    With ``sag_correction`` the club's own quasi-static bending under gravity in the trial's pose
    (from the club model) is taken out of the TIP marker and of the face normal, which otherwise
    tilt the shaft axis and the roll by a few tenths of a degree. ``tip_marker_s``: arclength of the
    TIP marker from the butt (default: its measured distance from BUTT).
    """
    g = trial.get(grip_markers)
    h = trial.get(head_markers)
    extra = trial.get(CAL_MARKERS)
    ok = np.all(np.isfinite(g), axis=(1, 2)) & np.all(np.isfinite(h), axis=(1, 2)) & np.all(np.isfinite(extra), axis=(1, 2))
    if ok.sum() < 10:
        raise ConfigError(f"the calibration trial needs at least 10 frames with all of {grip_markers + head_markers + CAL_MARKERS} "
                          f"visible, found {int(ok.sum())}", trial.source, "markers")
    g, h, extra = g[ok], h[ok], extra[ok]
    gs, hs = cluster_shape(g), cluster_shape(h)
    Rg, pg, rms_g = kabsch(gs, g)
    Rh, ph, rms_h = kabsch(hs, h)
    to_g = lambda y: np.einsum("nji,nj->ni", Rg, y - pg).mean(axis=0)  # noqa: E731  (world -> grip frame)
    to_h = lambda y: np.einsum("nji,nj->ni", Rh, y - ph).mean(axis=0)  # noqa: E731
    butt, tip = to_g(extra[:, 0]), to_g(extra[:, 1])
    fc, heel, top = to_h(extra[:, 2]), to_h(extra[:, 3]), to_h(extra[:, 4])
    n = np.cross(heel - fc, top - fc)
    n /= np.linalg.norm(n)
    R_hg = _mean_rotation(np.einsum("nji,njk->nik", Rg, Rh))  # head frame -> grip frame (rigid in the trial)
    n_g = R_hg @ n
    R_gC = _frame_from_axis_and_normal(tip - butt, n_g, club, trial.source)
    if sag_correction:
        model = ClubModel.build(club)
        R_WC = _mean_rotation(Rg) @ R_gC
        d = drive_coefficients(R_WC.T @ np.array([0.0, 0.0, model.options.gravity]), np.zeros(3), np.zeros(3))
        q = model.quasi_static(d)
        s_tip = float(np.linalg.norm(tip - butt)) if tip_marker_s is None else tip_marker_s
        sh = club.shaft
        nb = model.options.n_bend
        qr = model.Phi @ q
        psi = ShapeBasis(nb, 2, sh.clamp, sh.length)(np.array([s_tip]))[0] if s_tip > sh.clamp else np.zeros(nb)
        defl_C = np.array([0.0, qr[:nb] @ psi, qr[nb: 2 * nb] @ psi])
        phi = model.tip_displacement(q[None])[1][0]
        tip = tip - R_gC @ defl_C
        undo = R_gC @ (np.eye(3) - skew(phi)) @ R_gC.T  # first order: the head's static rotation taken out
        n_g = undo @ n_g
        R_gC = _frame_from_axis_and_normal(tip - butt, n_g / np.linalg.norm(n_g), club, trial.source)
    return ClubMarkerCalibration(list(grip_markers), list(head_markers), gs, hs, butt, R_gC, fc, n,
                                 {"grip_rms_m": float(rms_g.mean()), "head_rms_m": float(rms_h.mean()),
                                  "shaft_axis_from_butt_to_tip_m": float(np.linalg.norm(tip - butt))})


def _mean_rotation(Rs):
    U, _, Vt = np.linalg.svd(np.mean(Rs, axis=0))
    return U @ Vt


def _frame_from_axis_and_normal(axis_g, n_g, club, source):
    """C axes in the grip frame: x_C along the measured shaft axis, rolled so that the measured face
    normal has the transverse direction the club's loft and face angle give it in C."""
    x_C = axis_g / np.linalg.norm(axis_g)
    n_C = club.head.R_CH @ club.head.face_normal
    a_C = n_C - n_C[0] * np.array([1.0, 0.0, 0.0])
    a_g = n_g - (n_g @ x_C) * x_C
    if np.linalg.norm(a_g) < 1e-6:
        raise ConfigError("the face normal is parallel to the shaft: check the FACE markers", source, "FACE_C")
    e_a = a_g / np.linalg.norm(a_g)
    ang = np.arctan2(a_C[2], a_C[1])  # the normal's transverse direction, from y_C toward z_C
    y_C = np.cos(ang) * e_a - np.sin(ang) * np.cross(x_C, e_a)
    return np.column_stack([x_C, y_C, np.cross(x_C, y_C)])


def club_frames(ms: MarkerSet, cal: ClubMarkerCalibration):
    """Per frame: butt position (n, 3), R_WC (n, 3, 3), grip-fit residual (n,) in the capture's frame."""
    R, p, rms = kabsch(cal.grip_shape, ms.get(cal.grip_markers))
    butt = p + np.einsum("nij,j->ni", R, cal.butt)
    return butt, R @ cal.R_gC, rms


def face_track(ms: MarkerSet, cal: ClubMarkerCalibration):
    """Measured face centre (n, 3) and face normal (n, 3) from the head cluster."""
    R, p, _ = kabsch(cal.head_shape, ms.get(cal.head_markers))
    return p + np.einsum("nij,j->ni", R, cal.face_center), np.einsum("nij,j->ni", R, cal.face_normal)
