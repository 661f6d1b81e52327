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
from scipy.optimize import brentq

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


def downswing_start(result) -> int:
    """Node index of the top of the backswing: the last reversal of the head's motion before the
    downswing's speed peak (0 when the motion starts at the top). A waggle or a slow pass near the
    ball at address comes before the top and is therefore never taken for the strike."""
    r, v = result.face_center
    speed = np.linalg.norm(v, axis=1)
    i_close = int(np.argmax(speed))
    vmax = speed[: i_close + 1].max() if i_close > 0 else speed.max()
    dots = np.einsum("ij,ij->i", v[:-1], v[1:])
    for j in range(i_close - 1, 0, -1):
        reversal = dots[j] <= 0.0
        slow_min = speed[j] <= speed[j - 1] and speed[j] <= speed[j + 1] and speed[j] < 0.05 * vmax
        if reversal or slow_min:
            return j
    return 0


def find_impact(result, ball_radius: float = BALL_RADIUS, window: float = WINDOW) -> ImpactReport:
    """Detect impact on a SwingResult and compute the report."""
    r, v = result.face_center
    t = result.t
    j0 = downswing_start(result)
    g = r[:, 0] + ball_radius
    near = (np.abs(r[:, 1]) < window) & (np.abs(r[:, 2]) < window)
    for n in range(j0, len(t) - 1):
        if g[n] < 0.0 <= g[n + 1] and (near[n] or near[n + 1]) and (v[n, 0] > 0 or v[n + 1, 0] > 0):
            def fx(tt):
                return result.at(tt)["face_center"][0] + ball_radius
            a, b = t[n], t[n + 1]
            fa, fb = fx(a), fx(b)
            if fa > 0 or fb < 0:  # interpolation disagrees with the nodes' bracket: widen by one step
                a, b = t[max(n - 1, 0)], t[min(n + 2, len(t) - 1)]
                fa, fb = fx(a), fx(b)
            if fa > 0 or fb < 0:
                continue
            t_star = brentq(fx, a, b, xtol=1e-12, rtol=1e-14, maxiter=100)
            s = result.at(t_star)
            if abs(s["face_center"][1]) >= window or abs(s["face_center"][2]) >= window or s["face_velocity"][0] <= 0:
                continue
            return ImpactReport(True, impact_metrics(result, s, ball_radius, t_top=t[j0]))
    # no impact: say why and where the head passed closest
    dist = np.linalg.norm(r, axis=1)
    k = int(np.argmin(dist))
    crossed = np.any((g[j0:-1] < 0) & (g[j0 + 1:] >= 0))
    reason = ("the face centre crossed the plane x = -R_b only outside the 0.1 m window around the ball"
              if crossed else "the face centre never reached the ball's plane x = -R_b moving toward the target")
    return ImpactReport(False, reason=reason, closest_approach={
        "time_s": float(t[k]), "distance_to_ball_center_m": float(dist[k]),
        "face_center_x_m": float(r[k, 0]), "face_center_y_m": float(r[k, 1]), "face_center_z_m": float(r[k, 2]),
        "club_speed_mps": float(np.linalg.norm(v[k]))})


def impact_metrics(result, s: dict, ball_radius: float = BALL_RADIUS, t_top: float | None = None) -> dict:
    """All impact metrics from the state dict ``result.at(t)`` at the impact time."""
    n = s["face_normal"] / np.linalg.norm(s["face_normal"])
    v = s["face_velocity"]
    vc = s["cg_velocity"]
    phi = s["tip_rotation"]
    speed = float(np.linalg.norm(v))
    loft = np.degrees(np.arctan2(n[2], np.hypot(n[0], n[1])))
    face = np.degrees(np.arctan2(-n[1], n[0]))
    attack = np.degrees(np.arctan2(v[2], np.hypot(v[0], v[1])))
    path = np.degrees(np.arctan2(-v[1], v[0]))
    spin_loft = np.degrees(np.arccos(np.clip(np.dot(n, v) / speed, -1.0, 1.0)))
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
        "club_speed_mps": speed,
        "cg_speed_mps": float(np.linalg.norm(vc)),
        "dynamic_loft_deg": float(loft),
        "face_angle_deg": float(face),
        "attack_angle_deg": float(attack),
        "club_path_deg": float(path),
        "face_to_path_deg": float(face - path),
        "spin_loft_deg": float(spin_loft),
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
