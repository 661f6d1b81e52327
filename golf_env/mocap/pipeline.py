"""The whole recorded-swing pipeline: cleaned markers -> club frame -> world frame -> GripMotion, plus
the measured head for comparison with the simulation (the paper's Fig. 2 and Table 2).

Lab -> world (DESIGN section 3): Z is the lab vertical; the origin is the ``BALL`` marker at address
(or, without it, the point R_b in front of the face centre); X is the horizontal direction from
``BALL`` to a ``TARGET`` marker (an alignment stick), or without it the horizontal face normal at
address (a square set-up).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from golf_env.constants import BALL_RADIUS, IMPACT_WINDOW
from golf_env.errors import ConfigError
from golf_env.impact import face_metrics, find_impact
from golf_env.mocap import cleaning
from golf_env.mocap.club_frame import CAL_MARKERS, calibrate_club_markers, club_frames, face_track
from golf_env.mocap.markers import MarkerSet
from golf_env.motion.sampled import SampledGripMotion
from golf_env.simulate import simulate


@dataclass
class RecoveredSwing:
    """A recorded swing in the world frame: the grip motion and the measured head."""

    grip: SampledGripMotion
    t: np.ndarray
    face_center: np.ndarray
    face_normal: np.ndarray
    strike_frame: int | None
    R_LW: np.ndarray
    origin: np.ndarray
    log: dict = field(default_factory=dict)

    def measured_impact(self, ball_radius: float = BALL_RADIUS) -> dict:
        """Face-centre crossing of x = -R_b toward the target near the ball, with the pre-impact
        velocity (a cubic fitted to the 14 ms, at least 6 frames, up to the crossing: longer windows
        bias the speed of a head accelerating at ~2000 m/s^2) and the face normal there."""
        x = self.face_center
        g = x[:, 0] + ball_radius
        near = np.all(np.abs(x[:, 1:]) < IMPACT_WINDOW, axis=1)
        idx = np.nonzero((g[:-1] < 0) & (g[1:] >= 0) & near[:-1])[0]
        if not idx.size:
            raise ConfigError("the measured face centre never reaches the ball", "mocap", "head markers")
        i = int(idx[-1]) if self.strike_frame is None else int(idx[idx <= self.strike_frame][-1])
        u = -g[i] / (g[i + 1] - g[i])
        t_star = self.t[i] + u * (self.t[i + 1] - self.t[i])
        lo = max(0, i - max(5, int(round(0.014 / (self.t[1] - self.t[0])))))
        tt = self.t[lo: i + 1] - t_star
        v = np.array([np.polynomial.polynomial.polyder(np.polynomial.polynomial.polyfit(tt, x[lo: i + 1, k], 3))[0]
                      for k in range(3)])
        n = self.face_normal[i] + u * (self.face_normal[i + 1] - self.face_normal[i])
        return {"time_s": float(t_star), **face_metrics(n, v)}


def detect_strike(ms: MarkerSet, head_markers, drop: float = 0.15) -> int | None:
    """Frame at which the head's speed falls by more than ``drop`` from one frame to the next while
    the head moves fast (above half its top speed): a ball strike. None when there is none."""
    x = ms.get(head_markers).mean(axis=1)
    v = np.linalg.norm(np.diff(x, axis=0), axis=1) * ms.rate
    fast = v[:-1] > 0.5 * np.nanmax(v)
    rel = np.where(fast, (v[:-1] - v[1:]) / np.maximum(v[:-1], 1e-9), 0.0)
    i = int(np.argmax(rel))
    return i + 1 if rel[i] > drop else None


def lab_to_world(ms: MarkerSet, cal, still: slice, ball_radius: float = BALL_RADIUS):
    """(R_LW, origin): world coordinates p_W = R_LW (p_lab - origin), from the address pose."""
    fc, n = face_track(ms.copy(xyz=ms.xyz[still], t=ms.t[still]), cal)
    fc, n = fc.mean(axis=0), n.mean(axis=0)
    if "TARGET" in ms.labels and "BALL" in ms.labels:
        d = np.nanmean(ms.get(["TARGET"])[still, 0] - ms.get(["BALL"])[still, 0], axis=0)
    else:
        d = n
    d = np.array([d[0], d[1], 0.0])
    if np.linalg.norm(d) < 1e-6:
        raise ConfigError("cannot find the target direction (face normal vertical?)", ms.source, "TARGET")
    X = d / np.linalg.norm(d)
    Z = np.array([0.0, 0.0, 1.0])
    R_LW = np.vstack([X, np.cross(Z, X), Z])
    origin = (np.nanmean(ms.get(["BALL"])[still, 0], axis=0) if "BALL" in ms.labels
              else fc + ball_radius * X)
    return R_LW, origin


def recover_swing(capture: MarkerSet, club, grip_markers, head_markers, calibration: MarkerSet | None = None,
                  max_gap: float = 0.025, f_hi: float = 20.0, f_hi_head: float = 60.0,
                  start: str = "address", address_lead: float = 0.1) -> RecoveredSwing:
    """Run the pipeline (see the module docstring and ``cleaning``).

    ``f_hi``: the grip triad's top cut-off (Hz; the filter rises to it from 5 Hz with marker speed).
    20 Hz by default, below the paper's 30 Hz: on the synthetic capture (0.5 mm noise, 0.1 m triad)
    30 Hz lets through enough orientation noise to move the simulated face at impact by up to
    0.6 deg, while 20 Hz costs the noise-free motion 0.1 m/s and 0.2 % of grip angular speed
    (``benchmarks/mocap_recovery.py``). ``f_hi_head``: the head markers' (measured head only).
    ``start``/``address_lead``: where the grip motion starts (``cleaning.trim_waggle``).
    """
    log = {}
    ms = capture
    for cluster in (grip_markers, head_markers):
        ms, n = cleaning.fix_swaps(ms, list(cluster))
        log[f"swapped_frames_{cluster[0]}"] = n
    used = list(grip_markers) + list(head_markers)
    sub = ms.copy(xyz=ms.xyz[:, [ms.index(m) for m in used]])
    sub.labels = used
    sub, log["gaps_patched"] = cleaning.patch_gaps(sub, max_gap)
    strike = detect_strike(sub, head_markers)
    log["strike_frame"] = strike
    sub = cleaning.velocity_filter(sub, list(grip_markers), f_hi=f_hi, cluster=True)
    sub = cleaning.velocity_filter(sub, list(head_markers), f_hi=f_hi_head, split_frame=strike, cluster=True)
    still, _, _ = cleaning.static_phase(sub, list(grip_markers))
    if calibration is None:
        missing = [m for m in CAL_MARKERS if m not in capture.labels]
        if missing:
            raise ConfigError(f"no calibration trial and the capture lacks the calibration markers {missing}",
                              capture.source, "markers")
        calibration = capture.copy(xyz=capture.xyz[still], t=capture.t[still])
    cal = calibrate_club_markers(calibration, club, list(grip_markers), list(head_markers))
    log["calibration"] = cal.residuals
    full = sub.copy()
    for extra in ("BALL", "TARGET"):
        if extra in capture.labels:
            full.labels.append(extra)
            full.xyz = np.concatenate([full.xyz, capture.get([extra])], axis=1)
    R_LW, origin = lab_to_world(full, cal, still)
    trimmed, a, b = cleaning.trim_waggle(sub, list(grip_markers), start=start, address_lead=address_lead)
    log["trim_frames"] = (a, b)
    butt, R, rms = club_frames(trimmed, cal)
    log["grip_fit_rms_m"] = float(np.mean(rms))
    butt_W = (butt - origin) @ R_LW.T
    R_W = np.einsum("ij,njk->nik", R_LW, R)
    t = trimmed.t
    grip = SampledGripMotion(t, butt_W, R_W, source=capture.source, name="recorded")
    fc, n = face_track(sub, cal)
    return RecoveredSwing(grip=grip, t=sub.t, face_center=(fc - origin) @ R_LW.T, face_normal=n @ R_LW.T,
                          strike_frame=strike, R_LW=R_LW, origin=origin, log=log)


def compare(rec: RecoveredSwing, club, dt: float = 1e-3) -> dict:
    """Measured vs simulated head at impact (like the paper's Table 2) and the RMS difference of the
    face-centre trajectories over the 50 ms before impact."""
    meas = rec.measured_impact()
    res = simulate(club, rec.grip, dt=dt)
    sim = find_impact(res)
    out = {"measured": meas, "simulated": sim.to_dict()}
    if sim.impact:
        t0 = sim["time_s"]
        sel = (rec.t > t0 - 0.05) & (rec.t <= t0)
        sim_fc = np.stack([np.interp(rec.t[sel], res.t, res.face_center[0][:, k]) for k in range(3)], axis=1)
        out["rms_head_trajectory_last_50ms_m"] = float(np.sqrt(np.mean(np.sum((sim_fc - rec.face_center[sel]) ** 2,
                                                                           axis=1))))
        out["difference"] = {k: sim[k] - meas[k] for k in ("club_speed_mps", "face_angle_deg", "club_path_deg",
                                                           "attack_angle_deg", "dynamic_loft_deg")}
    return out
