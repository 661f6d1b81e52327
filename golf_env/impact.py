"""Impact detection and the impact metrics: every angle is defined here, once (DESIGN section 5).

World frame W: ball centre at the origin, X toward the target, Z up, Y toward a right-handed
golfer. **Impact** is the first time *in the downswing* that the face centre, moving toward the
target (v_x > 0), passes the plane ``x = -R_b`` while within ``window`` (0.1 m) of the ball in y and
z. The downswing starts at the top of the backswing: the last reversal of the head's motion before
the head's speed peak. The crossing time is found by root finding (Brent) on the
continuous solution (Hermite interpolation of the club state, exact grip motion), not by picking
a sample. No crossing -> ``ImpactReport(impact=False, reason=..., closest approach)``.

Metrics (signs for a right-handed golfer; ``n`` the face normal, ``v`` the face-centre velocity):

* ``club_speed_mps`` = |v|; ``cg_speed_mps``;
* ``dynamic_loft_deg`` = atan2(n_z, |n_xy|); ``face_angle_deg`` = atan2(-n_y, n_x) (open/right +);
* ``attack_angle_deg`` = atan2(v_z, |v_xy|) (up +); ``club_path_deg`` = atan2(-v_y, v_x) (in-to-out +);
* ``face_to_path_deg`` = face - path; ``spin_loft_deg`` = angle between v and n;
* ``dynamic_lie_deg``: angle of the tip section of the shaft above the ground, in the vertical
  plane across the target line (the face-on view);
* ``impact_toe_offset_m`` / ``impact_high_offset_m``: where the ball touches the face relative to
  the face centre, along the face's toe and up directions;
* deformation, from the tip-section rotation vector phi (in C) relative to the undeformed club:
  ``loft_change_deg`` = -phi_y, ``droop_deg`` = phi_z (toe-down +), ``closure_deg`` = -phi_x (closing +),
  ``lead_deflection_m`` (along z_C), ``toe_down_deflection_m`` (along y_C).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from golf_env.club.head import MIRROR, mirror_matrix
from golf_env.motion.base import FrameKinematics
from golf_env.motion.splines import cubic_hermite_basis, cubic_hermite_root

BALL_RADIUS = 0.021335  # m
WINDOW = 0.1  # m
MPS_TO_MPH = 1.0 / 0.44704


@dataclass
class ImpactReport:
    """Impact metrics of one swing (flat dict with units in the names) or the reason for a miss."""

    impact: bool
    metrics: dict = field(default_factory=dict)
    reason: str = ""
    closest_approach: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        if self.impact:
            return {"impact": True, **self.metrics}
        return {"impact": None, "reason": self.reason, "closest_approach": self.closest_approach}

    def to_json(self, path=None, **kw) -> str:
        s = json.dumps(self.to_dict(), indent=2, default=float, **kw)
        if path is not None:
            with open(path, "w") as fh:
                fh.write(s + "\n")
        return s

    def __getitem__(self, key):
        return self.metrics[key]

    def table(self) -> str:
        """A printable two-column table."""
        if not self.impact:
            ca = ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                           for k, v in self.closest_approach.items())
            return f"NO IMPACT: {self.reason}\nclosest approach: {ca}"
        rows = []
        for k, v in self.metrics.items():
            label, unit = _split_unit(k)
            if unit == "mps":
                rows.append((label, f"{v:9.3f} m/s  ({v * MPS_TO_MPH:6.1f} mph)"))
            elif isinstance(v, float):
                rows.append((label, f"{v:9.3f} {UNIT_LABEL.get(unit, unit)}"))
            else:
                rows.append((label, str(v)))
        w = max(len(r[0]) for r in rows)
        return "\n".join(f"{a:<{w}}  {b}" for a, b in rows)


UNIT_LABEL = {"deg": "deg", "m": "m", "s": "s", "N": "N", "radps": "rad/s", "mps": "m/s", "": ""}


def _split_unit(key: str):
    for u in ("mps", "deg", "radps", "m", "s", "N"):
        if key.endswith("_" + u):
            return key[: -len(u) - 1], u
    return key, ""


def downswing_start(fc_velocity: np.ndarray):
    """Node index of the top of the backswing, from face-centre velocities (N+1, 3) or (B, N+1, 3):
    the last reversal of the head's motion (or speed minimum below 5 % of the peak) before the
    downswing's speed peak; 0 when the motion starts at the top. A waggle or a slow pass near the
    ball at address comes before the top, so it is never taken for the strike."""
    v = np.asarray(fc_velocity)
    one = v.ndim == 2
    v = v[None] if one else v
    speed = np.linalg.norm(v, axis=2)
    i_peak = np.argmax(speed, axis=1)
    vmax = speed[np.arange(len(v)), i_peak]
    dots = np.einsum("bij,bij->bi", v[:, :-1], v[:, 1:])
    j = np.arange(1, speed.shape[1] - 1)
    reversal = dots[:, 1:] <= 0.0
    slow_min = ((speed[:, 1:-1] <= speed[:, :-2]) & (speed[:, 1:-1] <= speed[:, 2:])
                & (speed[:, 1:-1] < 0.05 * vmax[:, None]))
    ok = (reversal | slow_min) & (j[None] < i_peak[:, None])
    top = np.where(ok, j[None], 0).max(axis=1)
    return int(top[0]) if one else top


class _Swings:
    """A SwingResult or BatchResult seen as B swings: node arrays and exact kinematics at any time."""

    def __init__(self, res):
        from golf_env.simulate import BatchResult

        self.model = res.model
        m = self.model.n_modes
        if isinstance(res, BatchResult):
            self.t, self.q, self.qd, self.qdd = res.t, res.Y[..., :m], res.Y[..., m:], res.Ydd
            N = res.t.shape[1] - 1
            self.drive = res.drive[:, 0: 2 * N + 1: 2]
            self._batch = res
            mot = res.motions
            if hasattr(mot, "member"):
                self._kin = lambda tt: mot.kinematics(tt).map(lambda a: a.reshape((-1,) + a.shape[2:]))
            else:
                self._kin = lambda tt: FrameKinematics.concatenate([res.motion(b).kinematics(tt[b])
                                                                    for b in range(len(tt))])
        else:
            self.t, self.q, self.qd, self.qdd = res.t[None], res.q[None], res.qd[None], res.qdd[None]
            self.drive = res.drive[None]
            self._batch = None
            self._kin = lambda tt: res.motion.kinematics(tt[0])
            self._node_kin = res.kin
        self.B = self.t.shape[0]

    def node_kinematics(self):
        if self._batch is None:
            return self._node_kin
        return self._kin(self.t)

    def kinematics_at(self, tstar):
        return self._kin(np.asarray(tstar, dtype=float)[:, None])






def _hermite(t, y, yd, tstar):
    """Cubic Hermite between nodes for each member: t (B, N+1) uniform, y/yd (B, N+1, k), tstar (B,)."""
    B = t.shape[0]
    step = t[:, 1] - t[:, 0]
    i = np.clip(np.floor((tstar - t[:, 0]) / step + 1e-9).astype(int), 0, t.shape[1] - 2)
    rows = np.arange(B)
    h = t[rows, i + 1] - t[rows, i]
    u = ((tstar - t[rows, i]) / h)[:, None]
    h = h[:, None]
    h00, h10, h01, h11 = cubic_hermite_basis(u)
    return h00 * y[rows, i] + h10 * h * yd[rows, i] + h01 * y[rows, i + 1] + h11 * h * yd[rows, i + 1]


def find_impacts(res, ball_radius: float = BALL_RADIUS, window: float = WINDOW) -> list:
    """ImpactReports for a SwingResult (one) or a BatchResult (every member), vectorised over members.

    The crossing is bracketed on the node values, located on the cubic Hermite track of the face
    centre, then polished by Newton iterations on the exact continuous solution (Hermite club state,
    exact grip motion) to |x + R_b| < 1e-10 m.
    """
    from golf_env.simulate import _head_point

    sw = _Swings(res)
    model, B = sw.model, sw.B
    n1 = sw.t.shape[1]
    m = model.n_modes
    kin = sw.node_kinematics()
    fc = model.club.head.face_center
    r, v = _head_point(model, kin, sw.q.reshape(-1, m), sw.qd.reshape(-1, m), sw.drive.reshape(-1, 15), fc)
    r, v = r.reshape(B, n1, 3), v.reshape(B, n1, 3)
    reports = [None] * B
    tstar = np.full(B, np.nan)
    tops = downswing_start(v)
    for b in range(B):
        j0 = int(tops[b])
        g = r[b, :, 0] + ball_radius
        near = (np.abs(r[b, :, 1]) < window) & (np.abs(r[b, :, 2]) < window)
        idx = np.nonzero((g[j0:-1] < 0) & (g[j0 + 1:] >= 0) & (near[j0:-1] | near[j0 + 1:])
                         & ((v[b, j0:-1, 0] > 0) | (v[b, j0 + 1:, 0] > 0)))[0]
        if idx.size == 0:
            reports[b] = _miss(sw.t[b], r[b], v[b], g, j0)
            continue
        n = j0 + idx[0]
        # root of the Hermite track of x on [t_n, t_n+1] by bisection
        ta, tb = sw.t[b, n], sw.t[b, n + 1]
        h = tb - ta
        tstar[b] = ta + cubic_hermite_root(g[n], v[b, n, 0] * h, g[n + 1], v[b, n + 1, 0] * h) * h
    live = np.nonzero(np.isfinite(tstar))[0]
    if live.size:
        ts = tstar[live]
        for _ in range(2):  # Newton polish on the exact continuous solution (from a ~1e-8 m start)
            r_fc, v_fc = _states_at(sw, live, ts, face_only=True)
            ts = ts - (r_fc[:, 0] + ball_radius) / v_fc[:, 0]
        st = _states_at(sw, live, ts)
        for k, b in enumerate(live):
            s = {key: (val[k] if isinstance(val, np.ndarray) else val) for key, val in st.items() if key != "kin"}
            s["kin"] = st["kin"].select(slice(k, k + 1))
            s["t"] = float(ts[k])
            if abs(s["face_center"][1]) >= window or abs(s["face_center"][2]) >= window or s["face_velocity"][0] <= 0:
                reports[b] = _miss(sw.t[b], r[b], v[b], r[b, :, 0] + ball_radius, tops[b])
                continue
            reports[b] = ImpactReport(True, impact_metrics(s, ball_radius, t_top=sw.t[b, tops[b]],
                                                           handedness=model.club.head.handedness))
    return reports


def _states_at(sw, members, ts, face_only: bool = False):
    """Head states of ``members`` at times ``ts`` on the continuous solution (or, with ``face_only``,
    just the face centre's position and velocity)."""
    from golf_env.simulate import _head_point, head_states

    q = _hermite(sw.t[members], sw.q[members], sw.qd[members], ts)
    qd = _hermite(sw.t[members], sw.qd[members], sw.qdd[members], ts)
    tt = np.full(sw.B, np.nan)
    tt[members] = ts
    if sw._batch is None:
        kin = sw.kinematics_at(ts)
    else:
        full = np.where(np.isfinite(tt), tt, sw.t[:, 0])
        kin = sw.kinematics_at(full).select(members)
    if face_only:
        return _head_point(sw.model, kin, q, qd, kin.drive(sw.model.options.gravity), sw.model.club.head.face_center)
    return head_states(sw.model, kin, q, qd)




def _miss(t, r, v, g, j0) -> ImpactReport:
    dist = np.linalg.norm(r, axis=1)
    k = int(np.argmin(dist))
    crossed = np.any((g[j0:-1] < 0) & (g[j0 + 1:] >= 0))
    reason = ("the face centre crossed the plane x = -R_b only outside the 0.1 m window around the ball"
              if crossed else "the face centre never reached the ball's plane x = -R_b moving toward the target")
    return ImpactReport(False, reason=reason, closest_approach={
        "time_s": float(t[k]), "distance_to_ball_center_m": float(dist[k]),
        "face_center_x_m": float(r[k, 0]), "face_center_y_m": float(r[k, 1]), "face_center_z_m": float(r[k, 2]),
        "club_speed_mps": float(np.linalg.norm(v[k]))})


def find_impact(result, ball_radius: float = BALL_RADIUS, window: float = WINDOW) -> ImpactReport:
    """Detect impact on one SwingResult and compute its report."""
    return find_impacts(result, ball_radius, window)[0]


def _mirror_state(s: dict) -> dict:
    """A left-handed state seen in the mirror (XZ-plane): the right-handed swing it is the image of."""
    out = dict(s)
    for k in ("face_normal", "face_velocity", "cg_velocity", "face_center", "cg"):
        out[k] = MIRROR * s[k]
    out["R_WC"] = mirror_matrix(s["R_WC"])
    out["tip_rotation"] = np.array([-1.0, 1.0, -1.0]) * s["tip_rotation"]  # a pseudo-vector in the mirrored C
    out["tip_deflection"] = np.array([-1.0, 1.0]) * s["tip_deflection"]
    return out


def face_metrics(face_normal, face_velocity) -> dict:
    """The TrackMan-style delivery metrics of a face (normal n, face-centre velocity v, both in W):
    club speed, dynamic loft, face angle, attack angle, club path, face to path, spin loft."""
    n = np.asarray(face_normal, dtype=float)
    n = n / np.linalg.norm(n)
    v = np.asarray(face_velocity, dtype=float)
    speed = float(np.linalg.norm(v))
    face = np.degrees(np.arctan2(-n[1], n[0]))
    path = np.degrees(np.arctan2(-v[1], v[0]))
    return {
        "club_speed_mps": speed,
        "dynamic_loft_deg": float(np.degrees(np.arctan2(n[2], np.hypot(n[0], n[1])))),
        "face_angle_deg": float(face),
        "attack_angle_deg": float(np.degrees(np.arctan2(v[2], np.hypot(v[0], v[1])))),
        "club_path_deg": float(path),
        "face_to_path_deg": float(face - path),
        "spin_loft_deg": float(np.degrees(np.arccos(np.clip(np.dot(n, v) / speed, -1.0, 1.0)))),
    }


def impact_metrics(s: dict, ball_radius: float = BALL_RADIUS, t_top: float | None = None,
                   handedness: str = "right") -> dict:
    """All impact metrics from the head state dict at the impact time (as ``SwingResult.at(t)`` gives it).

    For a left-handed club the metrics are those of the mirror-image (right-handed) swing, so signs
    read the same for both hands (face open positive, path in-to-out positive, toe-down positive).
    """
    if handedness == "left":
        s = _mirror_state(s)
    n = s["face_normal"] / np.linalg.norm(s["face_normal"])
    vc = s["cg_velocity"]
    phi = s["tip_rotation"]
    fm = face_metrics(n, s["face_velocity"])
    # lower-shaft tangent (butt -> tip) of the deformed tip section, in W
    R_WC = s["R_WC"]
    from scipy.spatial.transform import Rotation

    tangent = R_WC @ Rotation.from_rotvec(phi).apply(np.array([1.0, 0.0, 0.0]))
    lie = np.degrees(np.arctan2(-tangent[2], abs(tangent[1])))
    # where the ball touches the face, relative to the face centre
    up = np.array([0.0, 0.0, 1.0]) - n[2] * n
    up /= np.linalg.norm(up)
    toe = np.cross(n, up)
    contact = -ball_radius * n  # ball centre (origin) minus R_b along the face normal
    d = contact - s["face_center"]
    kin = s["kin"]
    m = {
        "time_s": float(s["t"]),
        "club_speed_mps": fm["club_speed_mps"],
        "cg_speed_mps": float(np.linalg.norm(vc)),
        **{k: fm[k] for k in ("dynamic_loft_deg", "face_angle_deg", "attack_angle_deg", "club_path_deg",
                              "face_to_path_deg", "spin_loft_deg")},
        "dynamic_lie_deg": float(lie),
        "impact_toe_offset_m": float(d @ toe),
        "impact_high_offset_m": float(d @ up),
        "loft_change_deg": float(-np.degrees(phi[1])),
        "droop_deg": float(np.degrees(phi[2])),
        "closure_deg": float(-np.degrees(phi[0])),
        "lead_deflection_m": float(s["tip_deflection"][1]),
        "toe_down_deflection_m": float(s["tip_deflection"][0]),
        "grip_speed_mps": float(np.linalg.norm(kin.velocity[0])),
        "grip_angular_speed_radps": float(np.linalg.norm(kin.omega[0])),
    }
    if t_top is not None:
        m["downswing_time_s"] = float(s["t"] - t_top)
    return m
