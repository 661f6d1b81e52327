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


# ---- calibration without a trial ------------------------------------------------------------------
@dataclass(frozen=True)
class MarkerSetSpec:
    """Where each marker sits on the club, as a lab measures it once per club (m): ``grip`` name ->
    position in the club frame C (x along the shaft from the butt, y toward the heel / toe-down, z
    lead), ``head`` name -> position in the head frame H (origin the shaft's tip point, axes parallel
    to W at square address). Read by :func:`load_marker_set`."""

    grip: dict
    head: dict
    source: str


def load_marker_set(path) -> MarkerSetSpec:
    """A marker-set YAML file::

        units: mm                 # m (default), cm or mm
        grip:                     # the grip cluster, in the club frame C
          GRIP1: [320, 100, 0]
          GRIP2: [320, -25.9, 96.6]
          GRIP3: [320, -70.7, -70.7]
        head:                     # the head cluster, in the head frame H
          HEAD1: [-15, -20, 30]
          ...

    Each cluster has exactly three markers (the pipeline's rigid fit); errors name the file and field."""
    from golf_env.files import read_yaml
    from golf_env.mocap.markers import UNIT_SCALE

    d = read_yaml(path, "a marker set")
    src = str(path)
    units = str(d.get("units", "m")).strip().lower()
    if units not in UNIT_SCALE:
        raise ConfigError(f"expected units m, cm or mm, got {units!r}", src, "units")
    out = {}
    for part in ("grip", "head"):
        block = d.get(part)
        if not isinstance(block, dict) or len(block) != 3:
            raise ConfigError(f"expected the three markers of the {part} cluster as NAME: [x, y, z], got "
                              f"{type(block).__name__ if not isinstance(block, dict) else len(block)}", src, part)
        pos = {}
        for name, xyz in block.items():
            try:
                v = np.asarray(xyz, dtype=float) * UNIT_SCALE[units]
            except (TypeError, ValueError):
                v = np.zeros(0)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ConfigError(f"expected [x, y, z] in {units}, got {xyz!r}", src, f"{part}.{name}")
            if np.linalg.norm(v) > 2.0:
                raise ConfigError(f"is {np.linalg.norm(v):.3g} m from the frame's origin; a club is about 1.2 m long: "
                                  f"are the units ({units}) right?", src, f"{part}.{name}")
            pos[str(name)] = v
        out[part] = pos
    unknown = set(d) - {"units", "grip", "head"}
    if unknown:
        raise ConfigError(f"unknown fields {sorted(unknown)}; expected units, grip, head", src, sorted(unknown)[0])
    return MarkerSetSpec(out["grip"], out["head"], src)


def _cluster_pose(x: np.ndarray):
    """(shape (k, 3), mean rotation, mean origin, rms) of a rigid cluster seen still in frames x (n, k, 3)."""
    shape = cluster_shape(x)
    R, p, rms = kabsch(shape, x)
    return shape, _mean_rotation(R), p.mean(axis=0), float(rms.mean())


def calibration_from_marker_set(spec: MarkerSetSpec, club, still: MarkerSet) -> ClubMarkerCalibration:
    """The calibration a marker-set file gives (no calibration markers needed): the clusters' shapes are
    the file's; ``residuals`` holds the RMS misfit of the file's shapes to the markers as seen at the still
    address (a wrong or mis-measured file shows there: 0.5-1 mm is a marker's own noise)."""
    grip, head = list(spec.grip), list(spec.head)
    P = np.array([spec.grip[m] for m in grip])
    Q = np.array([spec.head[m] for m in head])
    gc, hc = P.mean(axis=0), Q.mean(axis=0)
    res = {}
    for name, shape, markers in (("grip", P - gc, grip), ("head", Q - hc, head)):
        x = still.get(markers)
        x = x[np.all(np.isfinite(x), axis=(1, 2))]
        if len(x) == 0:
            raise ConfigError(f"the {name} markers {markers} are never all seen at the still address", still.source,
                              f"{name}_markers")
        res[f"{name}_rms_m"] = float(kabsch(shape, x)[2].mean())
    h = club.head
    return ClubMarkerCalibration(grip, head, P - gc, Q - hc, -gc, np.eye(3), np.asarray(h.face_center) - hc,
                                 np.asarray(h.face_normal), res)


def address_pose(club, lie_error_deg: float = 0.0, face_error_deg: float = 0.0, ball_radius: float = 0.021335,
                 lean_error_deg: float = 0.0):
    """The club at address as the address calibration assumes it, in W: the head soled at its spec lie
    (plus ``lie_error_deg``, the club more upright) with the face square to the target line (plus
    ``face_error_deg``, open) and no forward shaft lean (plus ``lean_error_deg``, the grip toward the
    target), its face centre touching the ball's back (``(-R_b, 0, 0)``); soled, the ground carries the
    head and the shaft is straight (no sag). Returns (R_WC, butt_W, R_WH, face centre W)."""
    from scipy.spatial.transform import Rotation

    lie, face, lean = np.radians(lie_error_deg), np.radians(face_error_deg), np.radians(lean_error_deg)
    # H parallel to W at square address; open: -z; forward lean turns the head about +y (delofts it)
    R_WH = Rotation.from_euler("zxy", [-face, lie, lean]).as_matrix()
    if club.head.handedness == "left":
        R_WH = np.diag([1.0, -1.0, 1.0]) @ R_WH @ np.diag([1.0, -1.0, 1.0])
    fc_W = np.array([-ball_radius, 0.0, 0.0])
    R_WC = R_WH @ club.head.R_CH.T
    tip_W = fc_W - R_WH @ np.asarray(club.head.face_center)
    return R_WC, tip_W - club.shaft.length * R_WC[:, 0], R_WH, fc_W


def _seen_frames(still: MarkerSet, grip_markers, head_markers, what: str):
    """The grip and head clusters (n, 3, 3) over the frames of ``still`` where all six are seen (at
    least 10, or a ConfigError)."""
    g, h = still.get(grip_markers), still.get(head_markers)
    ok = np.all(np.isfinite(g), axis=(1, 2)) & np.all(np.isfinite(h), axis=(1, 2))
    if ok.sum() < 10:
        raise ConfigError(f"the {what} calibration needs at least 10 frames with all of "
                          f"{list(grip_markers) + list(head_markers)} seen, found {int(ok.sum())}", still.source,
                          "markers")
    return g[ok], h[ok]


def _calibration_at_pose(g, h, club, grip_markers, head_markers, R_lab_C, butt, R_lab_H, fc) -> ClubMarkerCalibration:
    """The calibration that places the club at a pose in the lab (club frame ``R_lab_C`` with its butt
    at ``butt``; the head frame ``R_lab_H`` with its face centre at ``fc``) over the frames where the
    grip and head clusters ``g``, ``h`` (n, 3, 3) are seen (``_seen_frames``): each cluster's mean pose
    there ties it to the club."""
    gs, Rg, pg, rms_g = _cluster_pose(g)
    hs, Rh, ph, rms_h = _cluster_pose(h)
    n_H = np.asarray(club.head.face_normal)
    return ClubMarkerCalibration(list(grip_markers), list(head_markers), gs, hs, Rg.T @ (butt - pg), Rg.T @ R_lab_C,
                                 Rh.T @ (fc - ph), Rh.T @ R_lab_H @ n_H,
                                 {"grip_rms_m": rms_g, "head_rms_m": rms_h})


def calibration_from_address(still: MarkerSet, club, grip_markers, head_markers, R_LW, origin,
                             lie_error_deg: float = 0.0, face_error_deg: float = 0.0) -> ClubMarkerCalibration:
    """The calibration the address gives: the club taken to be at :func:`address_pose` (in the world
    frame ``p_W = R_LW (p_lab - origin)``) over the still address frames ``still``, which places the
    club frame against the grip and head clusters. ``lie_error_deg`` / ``face_error_deg`` shift the
    assumption (for the sensitivity of the results to it)."""
    R_WC, butt_W, R_WH, fc_W = address_pose(club, lie_error_deg, face_error_deg)
    g, h = _seen_frames(still, grip_markers, head_markers, "address")
    return _calibration_at_pose(g, h, club, grip_markers, head_markers, R_LW.T @ R_WC, R_LW.T @ butt_W + origin,
                                R_LW.T @ R_WH, R_LW.T @ fc_W + origin)


#: the errors of the capture-alone calibration's assumptions, for its sensitivities: lie, face (which is
#: also the error in the target line X: the face is square to it) and forward lean (deg), the grip
#: cluster's centroid off the shaft axis toward y_C and z_C (m), the tip along the shaft (m)
CAPTURE_ASSUMPTIONS = ("lie", "face", "lean", "grip_offset_y", "grip_offset_z", "tip_along_shaft")


def calibration_from_capture(still: MarkerSet, club, grip_markers, head_markers, R_LW,
                             errors: dict | None = None) -> ClubMarkerCalibration:
    """The calibration from the capture alone (no trial, marker set or ball), over the frames ``still``
    (the still address, or the first frames of a capture trimmed to the swing):

    - the club stands as :func:`address_pose` has it (soled at its spec lie, the face square to the
      target line X of ``R_LW``, no forward lean, a straight shaft); X itself is an assumption, and an
      error in it is a ``face`` error (the face is square to X);
    - the shaft axis passes through the grip cluster's centroid (a cluster clipped around or beside
      the shaft: its offset from the axis is the error ``grip_offset_y`` / ``grip_offset_z``);
    - the shaft's tip point is level, along the shaft, with the head cluster's centroid (markers on
      the crown near the hosel: the error ``tip_along_shaft``, positive toward the butt).

    The club's place along the ground does not matter here: the world origin is set apart
    (``pipeline.lab_to_world``). ``errors`` (``CAPTURE_ASSUMPTIONS`` -> deg or m) shift the
    assumptions, for the sensitivity of the results to them."""
    e = {k: 0.0 for k in CAPTURE_ASSUMPTIONS}
    e.update(errors or {})
    R_WC, _, R_WH, _ = address_pose(club, e["lie"], e["face"], lean_error_deg=e["lean"])
    R_lab_C, R_lab_H = R_LW.T @ R_WC, R_LW.T @ R_WH
    g, h = _seen_frames(still, grip_markers, head_markers, "capture")
    pg, ph = g.mean(axis=(0, 1)), h.mean(axis=(0, 1))
    x, y, z = R_lab_C.T
    axis_point = pg - e["grip_offset_y"] * y - e["grip_offset_z"] * z  # a point on the shaft axis
    tip = axis_point + ((ph - axis_point) @ x - e["tip_along_shaft"]) * x
    butt = tip - club.shaft.length * x
    fc = tip + R_lab_H @ np.asarray(club.head.face_center)
    return _calibration_at_pose(g, h, club, grip_markers, head_markers, R_lab_C, butt, R_lab_H, fc)
