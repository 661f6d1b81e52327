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
from golf_env.impact import MAX_SPEED, face_metrics, find_impact
from golf_env.mocap import cleaning
from golf_env.mocap.club_frame import (CAL_MARKERS, calibrate_club_markers, calibration_from_address,
                                       calibration_from_marker_set, club_frames, face_track)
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
        if self.strike_frame is not None:
            idx = idx[idx <= self.strike_frame]
        if not idx.size:
            raise ConfigError("the measured face centre never passes the ball toward the target: is the capture cut "
                              "before impact?", self.grip.source, "head markers")
        i = int(idx[-1])
        u = -g[i] / (g[i + 1] - g[i])
        t_star = self.t[i] + u * (self.t[i + 1] - self.t[i])
        lo = max(0, i - max(5, int(round(0.014 / (self.t[1] - self.t[0])))))
        tt = self.t[lo: i + 1] - t_star
        v = np.array([np.polynomial.polynomial.polyder(np.polynomial.polynomial.polyfit(tt, x[lo: i + 1, k], 3))[0]
                      for k in range(3)])
        n = self.face_normal[i] + u * (self.face_normal[i + 1] - self.face_normal[i])
        out = {"time_s": float(t_star), **face_metrics(n, v)}
        speed = out["club_speed_mps"]
        if not MIN_STRIKE_SPEED <= speed <= MAX_SPEED:
            raise ConfigError(f"the measured head passes the ball at {speed:.3g} m/s, outside the {MIN_STRIKE_SPEED:g}-"
                              f"{MAX_SPEED:g} m/s of a ball strike: is the capture cut before impact, or are its units "
                              "wrong?", self.grip.source, "head markers")
        return out


#: the slowest head pass of the ball plane taken as a strike (m/s; the simulator's streaming detector's too)
MIN_STRIKE_SPEED = 5.0
#: a rigid marker cluster's mean marker spacing (m) ...
CLUSTER_SPACING = (0.005, 0.5)
#: ... and the grip-to-head cluster distance, as a fraction of the club's length
CLUB_SPAN = (0.4, 1.3)
#: the least rise of the line from the head cluster to the grip cluster at address (deg)
MIN_ADDRESS_RISE_DEG = 40.0


def _units_hint(value: float, typical: float) -> str:
    """' (the data look K times too large/small)' for the power of ten K nearest value / typical."""
    k = 10.0 ** round(float(np.log10(value / typical)))
    if k == 1.0:
        return ""
    return f" (the data look {k:g} times too large)" if k > 1 else f" (the data look {1 / k:g} times too small)"


def check_units(ms: MarkerSet, grip_markers, head_markers, club) -> None:
    """Plausibility of a capture's units over all its frames (ConfigError naming the file and the
    likely factor): each rigid cluster's markers :data:`CLUSTER_SPACING` apart and the grip and head
    clusters :data:`CLUB_SPAN` club lengths apart (medians over the frames)."""
    src = ms.source
    centre = {}
    for name, cluster in (("grip", grip_markers), ("head", head_markers)):
        x = ms.get(cluster)
        d = float(np.nanmedian(np.concatenate([np.linalg.norm(x[:, a] - x[:, b], axis=1)
                                               for a, b in ((0, 1), (0, 2), (1, 2))])))
        lo, hi = CLUSTER_SPACING
        if not lo <= d <= hi:
            raise ConfigError(f"the {name} markers {', '.join(cluster)} are {d:.3g} m apart; a rigid cluster's are "
                              f"{lo * 1e3:g} mm to {hi:g} m apart: are the file's units right{_units_hint(d, 0.1)}?",
                              src, "units")
        centre[name] = np.nanmean(x, axis=1)
    span = float(np.nanmedian(np.linalg.norm(centre["grip"] - centre["head"], axis=1)))
    L = club.shaft.length
    lo, hi = CLUB_SPAN
    if not lo * L <= span <= hi * L:
        raise ConfigError(f"the grip and head clusters are {span:.3g} m apart, where the {L:.3g} m club puts them "
                          f"{lo * L:.2g}-{hi * L:.2g} m apart: are the file's units right{_units_hint(span, 0.8 * L)}?",
                          src, "units")


def check_vertical(ms: MarkerSet, grip_markers, head_markers, still: slice) -> None:
    """The club at the still address hangs from grip to head along the capture's (declared or
    inferred) vertical: from the head cluster to the grip cluster, the vertical is the largest
    component and rises at least :data:`MIN_ADDRESS_RISE_DEG` (a club at address is inclined by about
    its lie, 55-65 deg; along a horizontal axis it would rise at most ~35 deg). A ConfigError names
    the file, where the vertical came from, and the axis the data suggest."""
    d = np.nanmean(ms.get(grip_markers)[still], axis=(0, 1)) - np.nanmean(ms.get(head_markers)[still], axis=(0, 1))
    span = float(np.linalg.norm(d))
    rise = float(np.degrees(np.arcsin(np.clip(d[2] / span, -1.0, 1.0))))
    if rise < MIN_ADDRESS_RISE_DEG or abs(d[2]) < max(abs(d[0]), abs(d[1])):
        raise ConfigError(f"with {ms.vertical_from or 'this vertical'}, the club at address rises {rise:+.0f} deg from head "
                          f"to grip; a club at address hangs from grip to head at about its lie (55-65 deg), so the "
                          "lab's vertical axis is another one (name it with --vertical x|y|z)", ms.source, "vertical")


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


#: the analysis window ends this long (s) after the grip's speed peak: the trimmed swing's 0.15 s
#: follow-through plus the filters' margin; gaps, swaps and lost markers after it do not matter
WINDOW_AFTER_PEAK = 0.25
#: calibration routes, in the order they are taken when several are possible
CALIBRATIONS = ("trial", "markers", "marker-set", "address")


@dataclass
class Prepared:
    """A capture cleaned for the pipeline: ``sub`` the named clusters (swaps fixed, gaps patched,
    filtered), ``full`` with BALL / TARGET beside them, the still address frames, the strike frame."""

    sub: MarkerSet
    full: MarkerSet
    still: slice
    strike: int | None
    log: dict


def analysis_window(ms: MarkerSet, grip_markers, after: float = WINDOW_AFTER_PEAK) -> int:
    """The last frame the pipeline needs: ``after`` seconds past the grip cluster's speed peak (the
    downswing; found on the markers as captured, gaps bridged linearly)."""
    c = np.nanmean(ms.get(grip_markers), axis=1)  # the cluster's centroid where any of its markers is seen
    seen = np.all(np.isfinite(c), axis=1)
    if seen.sum() < 2:
        raise ConfigError("the grip markers are almost never seen", ms.source, "grip_markers")
    c = np.stack([np.interp(ms.t, ms.t[seen], c[seen, k]) for k in range(3)], axis=1)
    from golf_env.mocap.cleaning import butterworth

    speed = np.linalg.norm(np.gradient(butterworth(c, 5.0, ms.rate), ms.t, axis=0), axis=1)
    return min(len(ms.t) - 1, int(np.argmax(speed)) + int(round(after * ms.rate)))


def prepare(capture: MarkerSet, club, grip_markers, head_markers, max_gap: float = 0.025, f_hi: float = 20.0,
            f_hi_head: float = 60.0) -> Prepared:
    """Checks, the analysis window, swaps, gaps and the velocity-dependent filter (``cleaning``)."""
    for name, cluster in (("grip_markers", grip_markers), ("head_markers", head_markers)):
        if len(cluster) != 3 or len(set(cluster)) != 3:
            raise ConfigError(f"a rigid cluster needs exactly three distinct markers, got {list(cluster)}",
                              capture.source, name)
    if set(grip_markers) & set(head_markers):
        raise ConfigError(f"marker(s) {sorted(set(grip_markers) & set(head_markers))} are named in both clusters",
                          capture.source, "head_markers")
    check_units(capture, grip_markers, head_markers, club)
    log = {}
    used = list(grip_markers) + list(head_markers)
    end = analysis_window(capture, grip_markers)
    if end < len(capture.t) - 1:
        late = capture.xyz[end + 1:, [capture.index(m) for m in used]]
        lost = [m for m, k in zip(used, range(len(used))) if not np.all(np.isfinite(late[:, k]))]
        log["trimmed_after"] = {"frame": int(end), "time_s": float(capture.t[end]),
                                "markers_with_gaps_after": lost}
        capture = capture.copy(xyz=capture.xyz[: end + 1], t=capture.t[: end + 1])
    ms = capture
    for cluster in (grip_markers, head_markers):
        ms, n = cleaning.fix_swaps(ms, list(cluster))
        log[f"swapped_frames_{cluster[0]}"] = n
    sub = ms.copy(xyz=ms.xyz[:, [ms.index(m) for m in used]])
    sub.labels = used
    sub, log["gaps_patched"] = cleaning.patch_gaps(sub, max_gap)
    strike = detect_strike(sub, head_markers)
    log["strike_frame"] = strike
    sub = cleaning.velocity_filter(sub, list(grip_markers), f_hi=f_hi, cluster=True)
    sub = cleaning.velocity_filter(sub, list(head_markers), f_hi=f_hi_head, split_frame=strike, cluster=True)
    still, _, _ = cleaning.static_phase(sub, list(grip_markers))
    check_vertical(sub, grip_markers, head_markers, still)
    full = sub.copy()
    for extra in ("BALL", "TARGET"):
        if extra in capture.labels:
            full.labels.append(extra)
            full.xyz = np.concatenate([full.xyz, capture.get([extra])], axis=1)
    return Prepared(sub, full, still, strike, log)


def calibration_route(capture: MarkerSet, calibration: MarkerSet | None, marker_set, address: bool = False) -> str:
    """Which calibration a capture gets: a trial, the capture's own calibration markers, a marker-set
    file, or its address (the default when none of the others is at hand; ``address`` asks for it)."""
    if address:
        return "address"
    if calibration is not None:
        return "trial"
    if marker_set is not None:
        return "marker-set"
    if all(m in capture.labels for m in CAL_MARKERS):
        return "markers"
    return "address"


def address_world(prep: Prepared, club, grip_markers, head_markers):
    """(R_LW, origin, how) of the world frame for the address calibration: the origin at the BALL
    marker; X along the horizontal BALL -> TARGET direction, or without a TARGET marker square to the
    line from the head cluster to the grip cluster (the shaft's azimuth, off by the clusters' offsets
    from the shaft axis)."""
    full, still = prep.full, prep.still
    if "BALL" not in full.labels:
        raise ConfigError("the address calibration needs the ball's position (a BALL marker at the ball's centre); "
                          "without it give a marker-set file (--marker-set) or a calibration trial (--calibration)",
                          full.source, "BALL")
    origin = np.nanmean(full.get(["BALL"])[still, 0], axis=0)
    if "TARGET" in full.labels:
        d = np.nanmean(full.get(["TARGET"])[still, 0], axis=0) - origin
        how = "X from the BALL and TARGET markers"
    else:
        up = np.nanmean(full.get(grip_markers)[still], axis=(0, 1)) - np.nanmean(full.get(head_markers)[still],
                                                                                    axis=(0, 1))
        y = np.array([up[0], up[1], 0.0]) * (1.0 if club.head.handedness == "right" else -1.0)
        d = np.cross(y, [0.0, 0.0, 1.0])
        how = "X square to the head-to-grip cluster line (no TARGET marker)"
    d = np.array([d[0], d[1], 0.0])
    if np.linalg.norm(d) < 1e-6:
        raise ConfigError("cannot find the target direction", full.source, "TARGET")
    X = d / np.linalg.norm(d)
    Z = np.array([0.0, 0.0, 1.0])
    return np.vstack([X, np.cross(Z, X), Z]), origin, how


def calibrate(prep: Prepared, capture: MarkerSet, club, grip_markers, head_markers, route: str,
              calibration: MarkerSet | None = None, marker_set=None, address_errors=(0.0, 0.0)):
    """(ClubMarkerCalibration, description) by ``route`` (``calibration_route``); the description
    (for comparison.json) states the route and its assumptions."""
    still_ms = prep.sub.copy(xyz=prep.sub.xyz[prep.still], t=prep.sub.t[prep.still])
    if route == "trial":
        cal = calibrate_club_markers(calibration, club, list(grip_markers), list(head_markers))
        info = {"method": "trial", "assumptions": ["a static calibration trial with BUTT, TIP and FACE markers"]}
    elif route == "markers":
        trial = capture.copy(xyz=capture.xyz[prep.still], t=capture.t[prep.still])
        cal = calibrate_club_markers(trial, club, list(grip_markers), list(head_markers))
        info = {"method": "markers", "assumptions": ["the capture's own BUTT, TIP and FACE markers over the still "
                                                     "address frames"]}
    elif route == "marker-set":
        missing = [m for m in list(marker_set.grip) + list(marker_set.head) if m not in prep.sub.labels]
        if missing or list(marker_set.grip) != list(grip_markers) or list(marker_set.head) != list(head_markers):
            raise ConfigError(f"names the clusters {list(marker_set.grip)} and {list(marker_set.head)}; the capture's "
                              f"are {list(grip_markers)} and {list(head_markers)}", marker_set.source, "grip")
        cal = calibration_from_marker_set(marker_set, club, still_ms)
        info = {"method": "marker-set", "file": marker_set.source,
                "assumptions": ["each marker's position on the club as the marker-set file gives it"]}
    elif route == "address":
        R_LW, origin, how = address_world(prep, club, grip_markers, head_markers)
        cal = calibration_from_address(still_ms, club, grip_markers, head_markers, R_LW, origin, *address_errors)
        info = {"method": "address", "assumptions": [
            f"over the still address frames the head is soled at the spec lie ({club.head.lie_deg:g} deg) with no "
            "forward shaft lean", "the face is square to the target line", "the face centre touches the back of "
            "the ball (BALL marker at the ball's centre)", how,
            "soled, the shaft is straight: the ground carries the head"]}
        if any(address_errors):
            info["assumed_errors_deg"] = {"lie": address_errors[0], "face": address_errors[1]}
    else:
        raise ValueError(f"unknown calibration route {route!r}")
    info["residuals"] = cal.residuals
    return cal, info


def finish(prep: Prepared, cal, capture: MarkerSet, start: str = "address", address_lead: float = 0.1,
           log_extra: dict | None = None) -> RecoveredSwing:
    """The club frame through the swing, lab -> world, the grip motion and the measured head."""
    sub, log = prep.sub, dict(prep.log)
    log.update(log_extra or {})
    log["calibration"] = cal.residuals
    R_LW, origin = lab_to_world(prep.full, cal, prep.still)
    trimmed, a, b = cleaning.trim_waggle(sub, list(cal.grip_markers), start=start, address_lead=address_lead)
    log["trim_frames"] = (a, b)
    butt, R, rms = club_frames(trimmed, cal)
    log["grip_fit_rms_m"] = float(np.mean(rms))
    butt_W = (butt - origin) @ R_LW.T
    R_W = np.einsum("ij,njk->nik", R_LW, R)
    grip = SampledGripMotion(trimmed.t, butt_W, R_W, source=capture.source, name="recorded")
    fc, n = face_track(sub, cal)
    return RecoveredSwing(grip=grip, t=sub.t, face_center=(fc - origin) @ R_LW.T, face_normal=n @ R_LW.T,
                          strike_frame=prep.strike, R_LW=R_LW, origin=origin, log=log)


def recover_swing(capture: MarkerSet, club, grip_markers, head_markers, calibration: MarkerSet | None = None,
                  max_gap: float = 0.025, f_hi: float = 20.0, f_hi_head: float = 60.0,
                  start: str = "address", address_lead: float = 0.1, marker_set=None, address: bool = False,
                  address_errors=(0.0, 0.0)) -> RecoveredSwing:
    """Run the pipeline (see the module docstring and ``cleaning``): ``prepare``, ``calibrate`` by the
    route ``calibration_route`` picks (a trial, the capture's calibration markers, a marker-set file
    ``marker_set``, or the address: ``address`` asks for it), ``finish``.

    ``f_hi``: the grip triad's top cut-off (Hz; the filter rises to it from 5 Hz with marker speed).
    20 Hz by default, below the paper's 30 Hz: on the synthetic capture (0.5 mm noise, 0.1 m triad)
    30 Hz lets through enough orientation noise to move the simulated face at impact by up to
    0.6 deg, while 20 Hz costs the noise-free motion 0.1 m/s and 0.2 % of grip angular speed
    (``benchmarks/mocap_recovery.py``). ``f_hi_head``: the head markers' (measured head only).
    ``start``/``address_lead``: where the grip motion starts (``cleaning.trim_waggle``).
    """
    prep = prepare(capture, club, grip_markers, head_markers, max_gap, f_hi, f_hi_head)
    route = calibration_route(capture, calibration, marker_set, address)
    cal, info = calibrate(prep, capture, club, grip_markers, head_markers, route, calibration, marker_set,
                          address_errors)
    return finish(prep, cal, capture, start, address_lead, {"calibration_route": info})


def compare(rec: RecoveredSwing, club, dt: float = 1e-3) -> dict:
    """Measured vs simulated head at impact (like the paper's Table 2) and the RMS difference of the
    face-centre trajectories over the 50 ms before impact."""
    meas = rec.measured_impact()
    res = simulate(club, rec.grip, dt=dt)
    sim = find_impact(res)
    if not sim.impact:
        raise ConfigError(f"the simulated club {club.name} does not strike the ball on the recovered grip motion "
                          f"({sim.reason}); no comparison", rec.grip.source, "club")
    sim.check_physical(f"{rec.grip.source}: club {club.name} on the recovered grip motion")
    out = {"measured": meas, "simulated": sim.to_dict()}
    t0 = sim["time_s"]
    sel = (rec.t > t0 - 0.05) & (rec.t <= t0)
    sim_fc = np.stack([np.interp(rec.t[sel], res.t, res.face_center[0][:, k]) for k in range(3)], axis=1)
    out["rms_head_trajectory_last_50ms_m"] = float(np.sqrt(np.mean(np.sum((sim_fc - rec.face_center[sel]) ** 2,
                                                                       axis=1))))
    out["difference"] = {k: sim[k] - meas[k] for k in ("club_speed_mps", "face_angle_deg", "club_path_deg",
                                                       "attack_angle_deg", "dynamic_loft_deg")}
    return out


def process_capture(capture_path, club, grip_markers, head_markers, calibration_path=None, vertical=None,
                    max_gap: float = 0.025, f_hi: float = 20.0, start: str = "address", marker_set_path=None,
                    address: bool = False):
    """Read a capture (C3D or marker CSV) and its optional calibration trial or marker-set file, run
    the pipeline and compare the measured head with the simulated club: (RecoveredSwing, comparison
    dict with the pipeline's log and a ``calibration`` block: the route, its assumptions and
    residuals, and for the address route the sensitivity of every metric to a degree of error in
    the assumed lie and face angle at address). ``grip_markers`` / ``head_markers`` may be None when
    the marker-set file names them."""
    from golf_env.mocap.club_frame import load_marker_set
    from golf_env.mocap.markers import read_markers

    marker_set = load_marker_set(marker_set_path) if marker_set_path else None
    if marker_set is not None:
        grip_markers = list(grip_markers or marker_set.grip)
        head_markers = list(head_markers or marker_set.head)
    if not grip_markers or not head_markers:
        raise ConfigError("name the grip and head clusters (--grip-markers, --head-markers) or give a marker-set "
                          "file that names them", str(capture_path), "grip_markers")
    capture = read_markers(capture_path, vertical=vertical, upper=grip_markers, lower=head_markers)
    trial = (read_markers(calibration_path, vertical=vertical, upper=grip_markers, lower=head_markers)
             if calibration_path else None)
    prep = prepare(capture, club, grip_markers, head_markers, max_gap, f_hi)
    route = calibration_route(capture, trial, marker_set, address)
    cal, info = calibrate(prep, capture, club, grip_markers, head_markers, route, trial, marker_set)
    rec = finish(prep, cal, capture, start, log_extra={"calibration_route": info})
    cmp = compare(rec, club)
    if route == "address":
        info["sensitivity_per_deg"] = address_sensitivity(prep, capture, club, grip_markers, head_markers, start)
    cmp["calibration"] = info
    cmp["pipeline"] = {k: (v if not isinstance(v, tuple) else list(v)) for k, v in rec.log.items()
                       if k != "calibration_route"}
    return rec, cmp


#: the metrics whose sensitivity to the address assumptions is reported
SENSITIVE = ("club_speed_mps", "face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg")


def address_sensitivity(prep: Prepared, capture: MarkerSet, club, grip_markers, head_markers, start: str,
                        step_deg: float = 1.0) -> dict:
    """How much the simulated and the measured impact metrics move per degree of error in the address
    calibration's assumed lie and face angle (central differences of +-``step_deg``)."""
    out = {}
    for k, name in enumerate(("lie", "face")):
        runs = []
        for sign in (1.0, -1.0):
            err = [0.0, 0.0]
            err[k] = sign * step_deg
            cal, _ = calibrate(prep, capture, club, grip_markers, head_markers, "address", address_errors=tuple(err))
            runs.append(compare(finish(prep, cal, capture, start), club))
        out[name] = {f"{side}.{m}": (runs[0][side][m] - runs[1][side][m]) / (2 * step_deg)
                     for side in ("simulated", "measured") for m in SENSITIVE}
    return out


#: the files of a recorded swing's folder (``golf-env mocap --out DIR``)
RECORDING_FILES = ("grip.csv", "measured_head.csv", "comparison.json")


def write_recording(folder, rec: RecoveredSwing, cmp: dict) -> None:
    """The recorded swing's folder: grip.csv (the recovered grip motion), measured_head.csv (face centre
    and normal) and comparison.json (measured vs simulated at impact)."""
    import json
    from pathlib import Path

    from golf_env.motion.sampled import write_grip_csv

    folder = Path(folder)
    write_grip_csv(folder / "grip.csv", rec.grip.kinematics(rec.grip.times))
    np.savetxt(folder / "measured_head.csv", np.column_stack([rec.t, rec.face_center, rec.face_normal]),
               delimiter=",", header="t,face_x,face_y,face_z,normal_x,normal_y,normal_z", comments="", fmt="%.8g")
    (folder / "comparison.json").write_text(json.dumps(cmp, indent=2, default=float) + "\n")
