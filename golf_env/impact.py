"""Impact detection and the impact metrics: every angle is defined here, once (DESIGN section 5).

World frame W: ball centre at the origin, X toward the target, Z up, Y toward a right-handed
golfer. **Impact** is the first time *in the downswing* that the face centre, moving toward the
target (v_x > 0), passes the plane ``x = -R_b`` while within ``window`` (0.1 m) of the ball in y and
z. The downswing starts at the top of the backswing: the last reversal of the head's motion (or
speed minimum below 5 % of the peak) before the head's speed peak. The crossing is bracketed on the
integrator's nodes, located on the cubic Hermite track of the face centre, then polished by Newton
iterations on the continuous solution (Hermite club state, exact grip motion at the root, expanded to
first order for the ~1e-10 s Newton corrections) to |x + R_b| < 1e-10 m. No crossing ->
``ImpactReport(impact=False, reason=..., closest approach)``.

The integrator runs the same rule as a *streaming* detector (``golf_env.dynamics.integrator``) to
stop a swing a few steps after its strike; here the rule is applied to the whole face track that was
integrated, and where the two disagree (a top found only in hindsight) the member's bracketing
states come from its history or a re-integration, so a report never depends on where a swing stopped.

Metrics (signs for a right-handed golfer; ``n`` the face normal, ``v`` the face-centre velocity):

* ``club_speed_mps`` = |v|; ``cg_speed_mps``;
* ``dynamic_loft_deg`` = atan2(n_z, |n_xy|); ``face_angle_deg`` = atan2(-n_y, n_x) (open/right +);
* ``attack_angle_deg`` = atan2(v_z, |v_xy|) (up +); ``club_path_deg`` = atan2(-v_y, v_x) (in-to-out +);
* ``face_to_path_deg`` = face - path; ``spin_loft_deg`` = angle between v and n;
* ``dynamic_lie_deg``: angle of the tip section of the shaft above the ground, in the vertical
  plane across the target line (the face-on view);
* ``impact_toe_offset_m`` / ``impact_high_offset_m``: where the ball touches the face relative to
  the face centre, along the face's toe and up directions (``golf_env.geometry.face_frame``);
* deformation, from the tip-section rotation vector phi (in C) relative to the undeformed club:
  ``loft_change_deg`` = -phi_y, ``droop_deg`` = phi_z (toe-down +), ``closure_deg`` = -phi_x (closing +),
  ``lead_deflection_m`` (along z_C), ``toe_down_deflection_m`` (along y_C);
* ``grip_speed_mps`` (the butt, the club frame's origin), ``hand_speed_mps`` (the hands' centre: the
  middle of the held length, s = clamp / 2, on the rigid grip), ``grip_angular_speed_radps`` of the
  club frame; ``downswing_time_s`` from the top.

A left-handed club's metrics are those of the mirror-image (right-handed) swing, so signs read the
same for both hands.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from golf_env.constants import BALL_RADIUS, IMPACT_WINDOW, MPH
from golf_env.dynamics.drive import drive_of_frame
from golf_env.dynamics.integrator import SLOW_FRACTION, point_W
from golf_env.dynamics.model import ClubModel
from golf_env.errors import ConfigError, SimulationError
from golf_env.files import read_json
from golf_env.motion.splines import cubic_hermite_root, hermite_state
from golf_env.simulate import SwingResult, simulate_batch

WINDOW = IMPACT_WINDOW
#: fastest head, hands or grip speed a report may hold (m/s; the longest drivers swing near 65 m/s)
MAX_SPEED = 90.0
MPS_TO_MPH = 1.0 / MPH

#: the metrics of a report, in order (``ImpactReport.metrics`` keys)
METRICS = ("time_s", "club_speed_mps", "cg_speed_mps", "dynamic_loft_deg", "face_angle_deg", "attack_angle_deg",
           "club_path_deg", "face_to_path_deg", "spin_loft_deg", "dynamic_lie_deg", "impact_toe_offset_m",
           "impact_high_offset_m", "loft_change_deg", "droop_deg", "closure_deg", "lead_deflection_m",
           "toe_down_deflection_m", "grip_speed_mps", "hand_speed_mps", "grip_angular_speed_radps", "downswing_time_s")
FACE_METRICS = ("club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "attack_angle_deg", "club_path_deg",
                "face_to_path_deg", "spin_loft_deg")
_DEG = 180.0 / np.pi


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

    def check_physical(self, source: str) -> "ImpactReport":
        """This report, or a SimulationError naming ``source`` (the club and motion) when a metric is
        not finite or a speed is outside the physical range of golf (at most :data:`MAX_SPEED`): no
        report is written with a NaN or an impossible speed."""
        for k, v in self.metrics.items():
            if isinstance(v, float) and not np.isfinite(v):
                raise SimulationError(f"{source}: the impact report's {k} is not finite; no report written")
            if k.endswith("_mps") and abs(v) > MAX_SPEED:
                raise SimulationError(f"{source}: {k} = {v:.4g} m/s at impact, beyond the {MAX_SPEED:g} m/s of any "
                                      "golf swing; no report written (check the motion's units)")
        return self

    def to_json(self, path=None, **kw) -> str:
        s = json.dumps(self.to_dict(), indent=2, default=float, **kw)
        if path is not None:
            with open(path, "w") as fh:
                fh.write(s + "\n")
        return s

    def __getitem__(self, key):
        return self.metrics[key]

    @classmethod
    def load(cls, path) -> "ImpactReport":
        """The report an ``impact.json`` holds (``to_json``'s layout); errors name the file and field."""
        d = read_json(path, "an impact report", 1 << 20)
        if not isinstance(d, dict) or "impact" not in d:
            raise ConfigError("expected an impact report (a JSON object with 'impact')", str(path), "impact")
        if not d["impact"]:
            return cls(False, reason=str(d.get("reason", "")), closest_approach=d.get("closest_approach") or {})
        metrics = {k: v for k, v in d.items() if k != "impact"}
        bad = [k for k in METRICS if not isinstance(metrics.get(k), (int, float))]
        if bad:
            raise ConfigError(f"expected a number for every impact metric, {bad[0]!r} is "
                              f"{'missing' if bad[0] not in metrics else repr(metrics[bad[0]])}", str(path), bad[0])
        bad = [k for k, v in metrics.items() if isinstance(v, (int, float)) and not np.isfinite(v)]
        if bad:
            raise ConfigError(f"expected finite impact metrics, {bad[0]!r} is {metrics[bad[0]]!r}", str(path), bad[0])
        return cls(True, {k: float(v) for k, v in metrics.items()})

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


# ---- the rule on a face track (compiled) --------------------------------------------------------
def _detect_py(face, n_valid, ball_radius, window, top, cross):
    """The rule of the module docstring on face tracks (B, n, 6) [r, v] over the first n_valid[b]
    nodes: top[b] = node of the top of the backswing, cross[b] = node before the crossing or -1."""
    B = face.shape[0]
    for b in range(B):
        n = n_valid[b]
        vmax = -1.0
        ipk = 0
        for k in range(n):
            s = np.sqrt(face[b, k, 3] ** 2 + face[b, k, 4] ** 2 + face[b, k, 5] ** 2)
            if s > vmax:
                vmax, ipk = s, k
        t_b = 0
        for j in range(1, min(ipk, n - 1)):
            dot = face[b, j, 3] * face[b, j + 1, 3] + face[b, j, 4] * face[b, j + 1, 4] + face[b, j, 5] * face[b, j + 1, 5]
            sj = np.sqrt(face[b, j, 3] ** 2 + face[b, j, 4] ** 2 + face[b, j, 5] ** 2)
            sa = np.sqrt(face[b, j - 1, 3] ** 2 + face[b, j - 1, 4] ** 2 + face[b, j - 1, 5] ** 2)
            sc = np.sqrt(face[b, j + 1, 3] ** 2 + face[b, j + 1, 4] ** 2 + face[b, j + 1, 5] ** 2)
            if dot <= 0.0 or (sj <= sa and sj <= sc and sj < SLOW_FRACTION * vmax):
                t_b = j
        top[b] = t_b
        cross[b] = -1
        for k in range(t_b, n - 1):
            g0 = face[b, k, 0] + ball_radius
            g1 = face[b, k + 1, 0] + ball_radius
            near = ((abs(face[b, k, 1]) < window and abs(face[b, k, 2]) < window)
                    or (abs(face[b, k + 1, 1]) < window and abs(face[b, k + 1, 2]) < window))
            if g0 < 0.0 and g1 >= 0.0 and near and (face[b, k, 3] > 0.0 or face[b, k + 1, 3] > 0.0):
                cross[b] = k
                break


def _roots_py(face, cross, t, ball_radius, t_root):
    """For every member with a crossing (node cross[b]): the time t_root[b] where the cubic Hermite of
    the face centre's x (values and rates at the bracketing nodes) passes -R_b."""
    for b in range(face.shape[0]):
        n = cross[b]
        if n < 0:
            continue
        hb = t[b, n + 1] - t[b, n]
        u = cubic_hermite_root(face[b, n, 0] + ball_radius, face[b, n, 3] * hb, face[b, n + 1, 0] + ball_radius,
                               face[b, n + 1, 3] * hb)
        t_root[b] = t[b, n] + u * hb


def _frame_at(kin, dt, out):
    """The packed club-frame sample kin (24,) moved by dt (s) to first order (the Newton corrections
    are ~1e-10 s): out (1, 24)."""
    for i in range(24):
        out[0, i] = kin[i]
    w0, w1, w2 = kin[18], kin[19], kin[20]
    for a in range(3):
        out[0, a] = kin[a] + dt * kin[12 + a] + 0.5 * dt * dt * kin[15 + a]
        out[0, 12 + a] = kin[12 + a] + dt * kin[15 + a]
        out[0, 18 + a] = kin[18 + a] + dt * kin[21 + a]
    for j in range(3):  # dR/dt = omega~ R, column by column
        c0, c1, c2 = kin[3 + j], kin[6 + j], kin[9 + j]
        out[0, 3 + j] = c0 + dt * (w1 * c2 - w2 * c1)
        out[0, 6 + j] = c1 + dt * (w2 * c0 - w0 * c2)
        out[0, 9 + j] = c2 + dt * (w0 * c1 - w1 * c0)


def _interval(ts, t0, step, n, imax):
    """Which bracket interval (0: nodes n-1..n, 1: n..n+1, 2: n+1..n+2) holds time ts: the node grid's
    interval floor((ts - t0) / step + 1e-9), clipped to the grid, as ``SwingResult.state_at``."""
    i = int(np.floor((ts - t0) / step + 1e-9))
    i = min(max(i, 0), imax)
    return min(max(i - n, -1), 1) + 1


def _polish_py(live, Yc, tb, t0, step, n, imax, t_root, kin0, g, ball_radius, fm, cm, P2, J3, H3, R_CH, n_H, left,
               hand_s, t_top, out, state, head, iterations):
    """Newton polish and metrics of every live member: Yc (B, 4, 3m) the states [q, qd, qdd] at the
    nodes n-1 .. n+2 around the crossing (node n), tb (B, 4) their times, t0, step (B,) the node grid,
    imax (B,) its last interval, t_root (B,) start times, kin0 (B, 24) the exact club frame at t_root;
    fm / cm the face-centre / CG point maps (tuples); P2 (2, m) tip deflection, J3 (3, m) and H3 (3, m, m)
    the tip rotation vector phi = J3 q + 1/2 q^T H3 q.
    out (B, len(METRICS)) metrics; state (B, 12) [face r, face v, cg v, t*, ...] for the window check;
    head (B, HEAD_STATE) the rigid head at impact (``HEAD_STATE_FIELDS``, W, mirrored for a left hand).
    The club frame between t_root and the polished time is kin0 to first order in the difference."""
    B = Yc.shape[0]
    m = J3.shape[1]
    y = np.empty(2 * m)
    d = np.empty(15)
    kk = np.empty((1, 24))
    face = np.empty(9)
    cg = np.empty(9)
    for b in range(B):
        if not live[b]:
            continue
        ts = t_root[b]
        for it in range(iterations + 1):  # Newton on x + R_b = 0 along the continuous solution, then the state
            j = _interval(ts, t0[b], step[b], n[b], imax[b])
            hb = tb[b, j + 1] - tb[b, j]
            yq, yv = hermite_state(Yc[b, j, :m], Yc[b, j, m:2 * m], Yc[b, j, 2 * m:], Yc[b, j + 1, :m],
                                   Yc[b, j + 1, m:2 * m], Yc[b, j + 1, 2 * m:], hb, (ts - tb[b, j]) / hb)
            y[:m] = yq
            y[m:] = yv
            _frame_at(kin0[b], ts - t_root[b], kk)
            drive_of_frame(kk, 0, g, d, 0, 1)
            point_W(y, y[m:], 0, 1, d, kk, 0, fm[0], fm[1], fm[2], fm[3], fm[4], fm[5], fm[6], face)
            if it < iterations:
                ts = ts - (face[0] + ball_radius) / face[3]
        R = kk[0, 3:12].copy().reshape((3, 3))
        point_W(y, y[m:], 0, 1, d, kk, 0, cm[0], cm[1], cm[2], cm[3], cm[4], cm[5], cm[6], cg)
        phi = np.zeros(3)
        tip = np.zeros(2)
        for j in range(m):
            for a in range(3):
                hq = 0.0
                for i in range(m):
                    hq += H3[a, j, i] * y[i]
                phi[a] += (J3[a, j] + 0.5 * hq) * y[j]
            for a in range(2):
                tip[a] += P2[a, j] * y[j]
        # head rotation R_WH = R_WC exp(phi~) R_CH, face normal n = R_WH n_H
        Rphi = _rotvec(phi)
        nrm = R @ (Rphi @ (R_CH @ n_H))
        tangent = R @ np.ascontiguousarray(Rphi[:, 0])
        for a in range(3):
            state[b, a] = face[a]
            state[b, 3 + a] = face[3 + a]
            state[b, 6 + a] = cg[3 + a]
        state[b, 9] = ts
        _head_state(R, Rphi, R_CH, phi, J3, H3, y, face, cg, kk[0, 18:21], left, head[b])
        _metrics_py(ts, face[0:3], face[3:6], cg[3:6], nrm, tangent, phi, tip, kk[0, 12:15], kk[0, 18:21],
                    _hand_velocity(kk[0, 12:15], kk[0, 18:21], R, hand_s), ball_radius, left, t_top[b], out[b])


#: the rigid head at impact, as ``ImpactTable.head`` holds it (W; a left-handed club's mirror image)
HEAD_STATE_FIELDS = ("R_WH", "face_center", "cg", "cg_velocity", "omega")
HEAD_STATE = 21


def _head_state(R, Rphi, R_CH, phi, J3, H3, y, face, cg, omega_C, left, out):
    """The head at impact into out (21,): R_WH row by row (9), face centre (3), CG (3), CG velocity (3)
    and angular velocity (3), in W. The head turns as R_WH = R_WC exp(phi~) R_CH, so its angular
    velocity is omega_C + R_WC J_l(phi) dphi/dt, with dphi/dt = (J3 + H3 q) qd and J_l the left Jacobian
    of the rotation vector. ``left``: the mirror image in the XZ-plane (M = diag(1, -1, 1); vectors
    M v, the rotation M R M, the pseudo-vector omega -M omega), so a left-hander's launch reads as a
    right-hander's, like the metrics."""
    m = J3.shape[1]
    dphi = np.zeros(3)
    for a in range(3):
        for j in range(m):
            hq = 0.0
            for i in range(m):
                hq += H3[a, j, i] * y[i]
            dphi[a] += (J3[a, j] + hq) * y[m + j]
    th2 = phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2
    if th2 < 1e-12:
        c1, c2 = 0.5, 1.0 / 6.0
    else:
        th = np.sqrt(th2)
        c1, c2 = (1.0 - np.cos(th)) / th2, (th - np.sin(th)) / (th2 * th)
    px = np.cross(phi, dphi)
    pxx = np.cross(phi, px)
    w = R @ (dphi + c1 * px + c2 * pxx)
    RH = R @ (Rphi @ R_CH)
    S = -1.0 if left else 1.0
    for i in range(3):
        si = S if i == 1 else 1.0
        for j in range(3):
            sj = S if j == 1 else 1.0
            out[3 * i + j] = si * sj * RH[i, j]
        out[9 + i] = si * face[i]
        out[12 + i] = si * cg[i]
        out[15 + i] = si * cg[3 + i]
        out[18 + i] = -si * (omega_C[i] + w[i]) if left else omega_C[i] + w[i]


def _rotvec(phi):
    """Rotation matrix of a rotation vector (Rodrigues)."""
    th = np.sqrt(phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2)
    K = np.zeros((3, 3))
    K[0, 1], K[0, 2], K[1, 0], K[1, 2], K[2, 0], K[2, 1] = -phi[2], phi[1], phi[2], -phi[0], -phi[1], phi[0]
    if th < 1e-12:
        return np.eye(3) + K + 0.5 * (K @ K)
    return np.eye(3) + (np.sin(th) / th) * K + ((1.0 - np.cos(th)) / (th * th)) * (K @ K)


def _face_metrics_py(n, v, out):
    """The TrackMan-style delivery metrics of a face (FACE_METRICS order) into out (7,)."""
    nn = np.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
    n0, n1, n2 = n[0] / nn, n[1] / nn, n[2] / nn
    speed = np.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
    face = np.arctan2(-n1, n0) * _DEG
    path = np.arctan2(-v[1], v[0]) * _DEG
    out[0] = speed
    out[1] = np.arctan2(n2, np.hypot(n0, n1)) * _DEG
    out[2] = face
    out[3] = np.arctan2(v[2], np.hypot(v[0], v[1])) * _DEG
    out[4] = path
    out[5] = face - path
    c = (n0 * v[0] + n1 * v[1] + n2 * v[2]) / speed
    out[6] = np.arccos(min(1.0, max(-1.0, c))) * _DEG


def _hand_velocity(grip_v, grip_w, R, s):
    """Velocity (W) of the grip point s (m) down the undeformed shaft axis: v + omega x (s x_C)."""
    x0, x1, x2 = s * R[0, 0], s * R[1, 0], s * R[2, 0]
    return np.array([grip_v[0] + grip_w[1] * x2 - grip_w[2] * x1, grip_v[1] + grip_w[2] * x0 - grip_w[0] * x2,
                     grip_v[2] + grip_w[0] * x1 - grip_w[1] * x0])


def _metrics_py(t, fc, fv, cv, n, tangent, phi, tip, grip_v, grip_w, hand_v, ball_radius, left, t_top, out):
    """Every metric (METRICS order) of one head state into out: face centre fc, its velocity fv, the
    CG velocity cv, face normal n, tip-section tangent (all W), tip rotation phi (C), tip deflection
    (toe-down, lead), grip velocity and angular velocity, the hands' velocity (W). ``left``: report
    the mirror image."""
    S = -1.0 if left else 1.0  # the XZ-plane mirror flips y; phi is a pseudo-vector in the mirrored C
    fc1, fv1, cv1, n1, tg1 = S * fc[1], S * fv[1], S * cv[1], S * n[1], S * tangent[1]
    ph0, ph2, td = S * phi[0], S * phi[2], S * tip[0]
    nn = np.sqrt(n[0] ** 2 + n1 ** 2 + n[2] ** 2)
    u0, u1, u2 = n[0] / nn, n1 / nn, n[2] / nn
    fm = np.empty(7)
    _face_metrics_py(np.array([u0, u1, u2]), np.array([fv[0], fv1, fv[2]]), fm)
    lie = np.arctan2(-tangent[2], abs(tg1)) * _DEG
    # where the ball touches the face: the face's up (Z on the face plane) and toe = n x up
    up0, up1, up2 = -u2 * u0, -u2 * u1, 1.0 - u2 * u2
    un = np.sqrt(up0 ** 2 + up1 ** 2 + up2 ** 2)
    up0, up1, up2 = up0 / un, up1 / un, up2 / un
    to0, to1, to2 = u1 * up2 - u2 * up1, u2 * up0 - u0 * up2, u0 * up1 - u1 * up0
    d0, d1, d2 = -ball_radius * u0 - fc[0], -ball_radius * u1 - fc1, -ball_radius * u2 - fc[2]
    out[0] = t
    out[1] = fm[0]
    out[2] = np.sqrt(cv[0] ** 2 + cv1 ** 2 + cv[2] ** 2)
    for i in range(1, 7):
        out[2 + i] = fm[i]
    out[9] = lie
    out[10] = d0 * to0 + d1 * to1 + d2 * to2
    out[11] = d0 * up0 + d1 * up1 + d2 * up2
    out[12] = -phi[1] * _DEG
    out[13] = ph2 * _DEG
    out[14] = -ph0 * _DEG
    out[15] = tip[1]
    out[16] = td
    out[17] = np.sqrt(grip_v[0] ** 2 + grip_v[1] ** 2 + grip_v[2] ** 2)
    out[18] = np.sqrt(hand_v[0] ** 2 + hand_v[1] ** 2 + hand_v[2] ** 2)
    out[19] = np.sqrt(grip_w[0] ** 2 + grip_w[1] ** 2 + grip_w[2] ** 2)
    out[20] = t - t_top


try:
    from golf_env.jit import numba as _nb

    detect = _nb.njit(cache=True)(_detect_py)
    _frame_at = _nb.njit(cache=True)(_frame_at)
    _rotvec = _nb.njit(cache=True)(_rotvec)
    _head_state = _nb.njit(cache=True)(_head_state)
    _face_metrics_py = _nb.njit(cache=True)(_face_metrics_py)
    _hand_velocity = _nb.njit(cache=True)(_hand_velocity)
    _metrics_py = _nb.njit(cache=True)(_metrics_py)
    _roots = _nb.njit(cache=True)(_roots_py)
    _interval = _nb.njit(cache=True)(_interval)
    _polish = _nb.njit(cache=True)(_polish_py)
except ImportError:  # pragma: no cover
    detect, _roots, _polish = _detect_py, _roots_py, _polish_py


# ---- reports -------------------------------------------------------------------------------------
@dataclass
class ImpactTable:
    """Impact metrics of B swings as columns (the robot-test campaign's input).

    ``impact`` (B,) bool; ``metrics``: name -> (B,) array (NaN for a miss); ``reports`` builds the
    per-swing ``ImpactReport`` list (misses with their reason and closest approach).
    """

    impact: np.ndarray
    metrics: dict
    misses: dict  # member -> ImpactReport of the miss
    #: (B, HEAD_STATE) the rigid head at impact (``HEAD_STATE_FIELDS``; NaN for a miss), for the launch
    head: np.ndarray | None = None

    def head_state(self) -> dict:
        """The head at impact as named (B, ...) arrays: R_WH (B, 3, 3), face_center, cg, cg_velocity,
        omega (B, 3), in W (a left-handed club's mirror image)."""
        h = self.head
        return {"R_WH": h[:, :9].reshape(-1, 3, 3), "face_center": h[:, 9:12], "cg": h[:, 12:15],
                "cg_velocity": h[:, 15:18], "omega": h[:, 18:21]}

    def __len__(self) -> int:
        return self.impact.size

    def reports(self) -> list:
        names = list(METRICS)
        rows = np.column_stack([self.metrics[k] for k in names]).tolist()
        return [ImpactReport(True, dict(zip(names, row))) if hit else self.misses[b]
                for b, (hit, row) in enumerate(zip(self.impact.tolist(), rows))]


def _tracks(res):
    """(face (B, n, 6), n_valid (B,), node times (B, n), per-member bracket source) of a result."""
    if isinstance(res, SwingResult):
        if res.face is not None:
            face = res.face[None]
        else:
            r, v = res.face_center
            face = np.concatenate([r, v], axis=1)[None]
        return np.ascontiguousarray(face), np.array([len(res.t)], dtype=np.int64), res.t[None]
    n_valid = np.where(res.diverged, 0, res.n_done).astype(np.int64)
    return res.face, n_valid, res.t


def _brackets(res, cross, n_valid):
    """States [q, qd, qdd] (B, 4, 3m) at the nodes cross - 1 .. cross + 2 of every member with a crossing
    (zeros where a node does not exist)."""
    m = res.model.n_modes
    B = cross.size
    Yc = np.zeros((B, 4, 3 * m))
    live = np.nonzero(cross >= 0)[0]
    if isinstance(res, SwingResult):
        for j in range(4):
            k = cross[0] - 1 + j
            if cross[0] >= 0 and 0 <= k < n_valid[0]:
                Yc[0, j, :m], Yc[0, j, m:2 * m], Yc[0, j, 2 * m:] = res.q[k], res.qd[k], res.qdd[k]
        return Yc
    if res.Y is not None:
        hist = (res.Y, res.Ydd)
    else:
        same = (res.crossing == cross) & (cross >= 0)
        Yc[same] = res.bracket[same]
        redo = np.nonzero((cross >= 0) & ~same)[0]
        if not redo.size:
            return Yc
        # the streaming detector saw another crossing: integrate those members again, whole
        again = simulate_batch(model=res.model, motions=res.motions.subset(redo), dt=res.dt, keep="all",
                               on_divergence="mask")
        Y = np.zeros((B,) + again.Y.shape[1:])
        Ydd = np.zeros((B,) + again.Ydd.shape[1:])
        Y[redo], Ydd[redo] = again.Y, again.Ydd
        hist, live = (Y, Ydd), redo
    Y, Ydd = hist
    for j in range(4):
        k = cross[live] - 1 + j
        ok = (k >= 0) & (k < n_valid[live])
        b, k = live[ok], k[ok]
        Yc[b, j, :2 * m] = Y[b, k]
        Yc[b, j, 2 * m:] = Ydd[b, k]
    return Yc


def _exact_frames(res, t_star, live, t_nodes):
    """The exact club frame (B, 24) packed (``drive.FRAME``) at t_star (live members)."""
    tt = np.where(live, t_star, t_nodes[:, 0])
    if isinstance(res, SwingResult):
        frames = res.motion.packed(tt)
    else:
        frames = res.motions.frames(tt[:, None])[0]
    return np.ascontiguousarray(frames)


def impact_table(res, ball_radius: float = BALL_RADIUS, window: float = WINDOW) -> ImpactTable:
    """Impact metrics of a SwingResult (one row) or a BatchResult (every member), vectorised in compiled
    code over the members (see the module docstring)."""
    face, n_valid, t = _tracks(res)
    B = face.shape[0]
    top = np.zeros(B, dtype=np.int64)
    cross = np.zeros(B, dtype=np.int64)
    detect(face, n_valid, float(ball_radius), float(window), top, cross)
    live = cross >= 0
    rows = np.arange(B)
    t_root = t[rows, np.maximum(cross, 0)].copy()
    _roots(face, cross, t, float(ball_radius), t_root)
    Yc = _brackets(res, cross, n_valid)
    nodes = np.clip(cross[:, None] + np.arange(-1, 3), 0, t.shape[1] - 1)
    tb = np.ascontiguousarray(t[rows[:, None], nodes])
    grid = (tb, np.ascontiguousarray(t[:, 0]), np.ascontiguousarray(t[:, 1] - t[:, 0]), cross, n_valid - 2)
    hit, out, head_out = polish_strikes(res.model, live, Yc, grid, t_root,
                                        lambda ts: _exact_frames(res, ts, live, t), t[rows, top].copy(),
                                        ball_radius, window)
    misses = {int(b): _miss(t[b, :n_valid[b]], face[b, :n_valid[b]], ball_radius, int(top[b]), diverged=n_valid[b] == 0)
              for b in np.nonzero(~hit)[0]}
    return ImpactTable(hit, {k: out[:, i] for i, k in enumerate(METRICS)}, misses, head_out)


def polish_strikes(model: ClubModel, live, Yc, grid, t_root, frames_at, t_top, ball_radius: float = BALL_RADIUS,
                   window: float = WINDOW):
    """The strikes of B members located on their node grids, polished and measured: (hit (B,), metrics
    (B, len(METRICS)), head states (B, HEAD_STATE)), NaN rows where there was none.

    ``live`` (B,) members with a crossing; ``Yc`` (B, 4, 3m) the states [q, qd, qdd] at the nodes
    n-1 .. n+2 around the crossing node n; ``grid`` = (tb (B, 4) those nodes' times, t0 (B,) and
    step (B,) the node grid, n (B,), the last interval index (B,)); ``t_root`` (B,) the crossing's
    first estimate (the face track's Hermite root); ``frames_at(ts)`` the exact club frames (B, 24)
    packed at member times ts (B,); ``t_top`` (B,) the top of the backswing. Newton from the root
    with the exact grip motion there, then again from the first iterate (~1e-9 s away) with the exact
    motion there; the last correction (~1e-17 s) expands it to first order. A strike outside the
    window (0.1 m of the ball) or moving away from the target is no hit."""
    B = len(live)
    head = model.club.head
    fm = model.point_map(head.face_center).arrays()
    cm = model.point_map(head.cg).arrays()
    P2, J3, H3 = model.tip_maps()
    out = np.full((B, len(METRICS)), np.nan)
    state = np.zeros((B, 12))
    head_out = np.full((B, HEAD_STATE), np.nan)
    args = (float(model.options.gravity), float(ball_radius), fm, cm, P2, J3, H3, np.ascontiguousarray(head.R_CH),
            np.ascontiguousarray(head.face_normal), head.handedness == "left", 0.5 * model.club.shaft.clamp,
            np.asarray(t_top, dtype=float), out, state, head_out)
    t_root = np.asarray(t_root, dtype=float).copy()
    _polish(live, Yc, *grid, t_root, np.ascontiguousarray(frames_at(t_root)), *args, 1)
    t_root = np.where(live, state[:, 9], t_root)
    _polish(live, Yc, *grid, t_root, np.ascontiguousarray(frames_at(t_root)), *args, 1)
    inside = (np.abs(state[:, 1]) < window) & (np.abs(state[:, 2]) < window) & (state[:, 3] > 0)
    hit = live & inside
    out[~hit] = np.nan
    head_out[~hit] = np.nan
    return hit, out, head_out


def _miss(t, face, ball_radius, j0, diverged=False) -> ImpactReport:
    if diverged or face.shape[0] == 0:
        return ImpactReport(False, reason="the simulation diverged", closest_approach={})
    r, v = face[:, :3], face[:, 3:]
    g = r[:, 0] + ball_radius
    dist = np.linalg.norm(r, axis=1)
    k = int(np.argmin(dist))
    crossed = np.any((g[j0:-1] < 0) & (g[j0 + 1:] >= 0))
    reason = ("the face centre crossed the plane x = -R_b only outside the 0.1 m window around the ball"
              if crossed else "the face centre never reached the ball's plane x = -R_b moving toward the target")
    return ImpactReport(False, reason=reason, closest_approach={
        "time_s": float(t[k]), "distance_to_ball_center_m": float(dist[k]),
        "face_center_x_m": float(r[k, 0]), "face_center_y_m": float(r[k, 1]), "face_center_z_m": float(r[k, 2]),
        "club_speed_mps": float(np.linalg.norm(v[k]))})


def find_impacts(res, ball_radius: float = BALL_RADIUS, window: float = WINDOW) -> list:
    """ImpactReports for a SwingResult (one) or a BatchResult (every member)."""
    return impact_table(res, ball_radius, window).reports()


def find_impact(result, ball_radius: float = BALL_RADIUS, window: float = WINDOW) -> ImpactReport:
    """Detect impact on one SwingResult and compute its report."""
    return find_impacts(result, ball_radius, window)[0]


def downswing_start(fc_velocity: np.ndarray):
    """Node index of the top of the backswing from face-centre velocities (N+1, 3) or (B, N+1, 3)
    (the rule of the module docstring); 0 when the motion starts at the top."""
    v = np.asarray(fc_velocity, dtype=float)
    one = v.ndim == 2
    v = v[None] if one else v
    face = np.ascontiguousarray(np.concatenate([np.full(v.shape, -1.0), v], axis=2))  # positions never cross
    top = np.zeros(len(v), dtype=np.int64)
    detect(face, np.full(len(v), v.shape[1], dtype=np.int64), 0.0, 0.0, top, np.zeros(len(v), dtype=np.int64))
    return int(top[0]) if one else top


def deformation_series(tip_rotation, tip_deflection, handedness: str = "right") -> dict:
    """The head's deformation metrics over time, defined as at impact (module docstring): from the tip
    rotation vector phi (n, 3) in C and the tip deflection (n, 2) (toe-down, lead), the arrays (n,)
    ``loft_change_deg``, ``droop_deg``, ``closure_deg``, ``lead_deflection_m``, ``toe_down_deflection_m``
    (a left-handed club's read as its mirror image's)."""
    phi = np.atleast_2d(np.asarray(tip_rotation, dtype=float))
    tip = np.atleast_2d(np.asarray(tip_deflection, dtype=float))
    S = -1.0 if handedness == "left" else 1.0
    return {"loft_change_deg": -np.degrees(phi[:, 1]), "droop_deg": S * np.degrees(phi[:, 2]),
            "closure_deg": -S * np.degrees(phi[:, 0]), "lead_deflection_m": tip[:, 1].copy(),
            "toe_down_deflection_m": S * tip[:, 0]}


def face_metrics(face_normal, face_velocity) -> dict:
    """The TrackMan-style delivery metrics of a face (normal n, face-centre velocity v, both in W):
    club speed, dynamic loft, face angle, attack angle, club path, face to path, spin loft."""
    out = np.empty(len(FACE_METRICS))
    _face_metrics_py(np.asarray(face_normal, dtype=float), np.asarray(face_velocity, dtype=float), out)
    return dict(zip(FACE_METRICS, out.tolist()))


def impact_metrics(s: dict, ball_radius: float = BALL_RADIUS, t_top: float | None = None,
                   handedness: str = "right", hand_s: float = 0.09) -> dict:
    """All impact metrics from a head state dict at the impact time (as ``SwingResult.at(t)`` or
    ``golf_env.dynamics.outputs.head_state`` give it); ``hand_s`` (m) the hands' centre down the shaft
    (half the club's clamp length)."""
    R = np.asarray(s["R_WC"], dtype=float)
    Rphi = _rotvec(np.asarray(s["tip_rotation"], dtype=float))
    kin = s["kin"]
    out = np.empty(len(METRICS))
    gv, gw = np.asarray(kin.velocity[0], dtype=float), np.asarray(kin.omega[0], dtype=float)
    _metrics_py(float(s["t"]), *(np.asarray(s[k], dtype=float) for k in ("face_center", "face_velocity",
                                                                          "cg_velocity", "face_normal")),
                R @ Rphi[:, 0], np.asarray(s["tip_rotation"], dtype=float),
                np.asarray(s["tip_deflection"], dtype=float), gv, gw, _hand_velocity(gv, gw, R, float(hand_s)),
                float(ball_radius), handedness == "left",
                float(s["t"]) if t_top is None else float(t_top), out)
    m = dict(zip(METRICS, out.tolist()))
    if t_top is None:
        del m["downswing_time_s"]
    return m
