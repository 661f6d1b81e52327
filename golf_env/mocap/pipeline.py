"""The whole recorded-swing pipeline: cleaned markers -> club frame -> world frame -> GripMotion, plus
the measured head for comparison with the simulation (the paper's Fig. 2 and Table 2).

A capture as labs share it may be trimmed to the swing (no still address), lose its markers after
impact and carry no ball marker; the pipeline needs none of these:

- the **analysis window** ends :data:`WINDOW_AFTER_STRIKE` after the ball strike, found on the head
  markers (``find_strike``: the head's sudden deceleration, its contact instant read to a fraction
  of a frame; without one, the head's top speed); what follows is trimmed and reported;
- the **start**: the still address, or without one the first frames (the simulation then starts in
  quasi-static equilibrium on the moving club; ``comparison.json`` says so and what it costs);
- the **calibration**: a trial, calibration markers, a marker-set file, the address with a BALL marker,
  or from the capture alone (``calibration_from_capture``), each with its assumptions;
- the **measured head at impact** is read from pre-impact samples only, at the contact instant.

Lab -> world (DESIGN section 3): Z is the lab vertical; the origin is the ``BALL`` marker at address,
or without it the ball where the face centre meets it at the strike (R_b in front of the face centre
at the contact instant; without a strike, in front of the face centre at address); X is the
horizontal direction from ``BALL`` to a ``TARGET`` marker (an alignment stick), or without it the
horizontal face normal at address (a square set-up).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from golf_env.constants import BALL_RADIUS, IMPACT_WINDOW
from golf_env.errors import ConfigError
from golf_env.impact import MAX_SPEED, face_metrics, find_impact
from golf_env.mocap import cleaning
from golf_env.mocap.club_frame import (CAL_MARKERS, CAPTURE_ASSUMPTIONS, calibrate_club_markers,
                                       calibration_from_address,
                                       calibration_from_capture, calibration_from_marker_set, club_frames,
                                       face_track, kabsch)
from golf_env.mocap.markers import MarkerSet, bridged, nanmean, nanmedian
from golf_env.motion.base import TranslatedGripMotion
from golf_env.motion.sampled import SampledGripMotion
from golf_env.simulate import simulate


@dataclass
class RecoveredSwing:
    """A recorded swing in the world frame: the grip motion and the measured head. ``contact_time``:
    the strike's contact instant (s, capture time) where the head's deceleration showed it."""

    grip: SampledGripMotion
    t: np.ndarray
    face_center: np.ndarray
    face_normal: np.ndarray
    strike_frame: int | None
    R_LW: np.ndarray
    origin: np.ndarray
    log: dict = field(default_factory=dict)
    contact_time: float | None = None
    #: the head cluster before the filter (swaps fixed, gaps patched), which the impact read fits itself
    #: (the filter's end at the strike would bias it): centroid (n, 3) and rotation (n, 3, 3) in W, the
    #: face centre and normal (3,) in the cluster's frame
    head_pose: tuple | None = None

    def measured_impact(self, ball_radius: float = BALL_RADIUS) -> dict:
        """The measured head at impact: at the strike's contact instant, read from pre-impact samples
        of the unfiltered head cluster only (``pre_impact_read``); or, where the markers show no strike
        (nothing to smear), at the face centre's crossing of x = -R_b toward the target near the ball,
        from the filtered track's last 14 ms (``pre_impact_fit``). The velocity and face normal there."""
        x = self.face_center
        if self.contact_time is not None:
            t_star = self.contact_time
            v, n = pre_impact_read(self.t, *self.head_pose, t_star)
        else:  # no strike in the markers to smear: the filtered track at the crossing
            g = x[:, 0] + ball_radius
            near = np.all(np.abs(x[:, 1:]) < IMPACT_WINDOW, axis=1)
            idx = np.nonzero((g[:-1] < 0) & (g[1:] >= 0) & near[:-1])[0]
            if not idx.size:
                raise ConfigError("the measured face centre never passes the ball toward the target: is the capture "
                                  "cut before impact?", self.grip.source, "head markers")
            i = int(idx[-1])
            u = -g[i] / (g[i + 1] - g[i])
            t_star = self.t[i] + u * (self.t[i + 1] - self.t[i])
            _, v = pre_impact_fit(self.t, x, t_star)
            n = self.face_normal[i] + u * (self.face_normal[i + 1] - self.face_normal[i])
            n = n / np.linalg.norm(n)
        out = {"time_s": float(t_star), **face_metrics(n, v)}
        speed = out["club_speed_mps"]
        if not MIN_STRIKE_SPEED <= speed <= MAX_SPEED:
            raise ConfigError(f"the measured head passes the ball at {speed:.3g} m/s, outside the {MIN_STRIKE_SPEED:g}-"
                              f"{MAX_SPEED:g} m/s of a ball strike: is the capture cut before impact, or are its units "
                              "wrong?", self.grip.source, "head markers")
        return out


#: the pre-impact position fit's span (s; at least PRE_IMPACT_FRAMES frames)
PRE_IMPACT_SPAN = 0.014
PRE_IMPACT_FRAMES = 6
#: the pre-impact velocity and face-normal read's span (s; 12 chords at 360 Hz)
PRE_IMPACT_READ = 0.033


def pre_impact_fit(t: np.ndarray, x: np.ndarray, t_star: float, degree: int = 3):
    """(value, rate) of x (n, d) at ``t_star`` from a polynomial of ``degree`` fitted to the samples at
    or before ``t_star`` only (the last :data:`PRE_IMPACT_SPAN` s, at least :data:`PRE_IMPACT_FRAMES`
    frames): nothing after the strike leaks in. Good for positions; for the head's velocity and face
    normal, whose directions turn ~2 deg per ms at impact, see ``pre_impact_read``."""
    last = int(np.searchsorted(t, t_star, side="right"))  # samples [0, last) are at or before t_star
    span = max(PRE_IMPACT_FRAMES, int(np.ceil(PRE_IMPACT_SPAN / float(t[1] - t[0]))) + 1)
    lo = max(0, last - span)
    if last - lo < degree + 2:
        raise ValueError(f"need at least {degree + 2} samples before t = {t_star:.4f} s, got {last - lo}")
    P = np.polynomial.polynomial
    coef = P.polyfit(t[lo:last] - t_star, x[lo:last], degree)
    return coef[0], coef[1]


def pre_impact_read(t: np.ndarray, centroid: np.ndarray, R: np.ndarray, face_center, face_normal, t_star: float,
                    span: float = PRE_IMPACT_READ):
    """(face-centre velocity, unit face normal) of the head at ``t_star`` from the head cluster's poses
    (centroid (n, 3), rotation (n, 3, 3); the face centre and normal in its frame) at or before it only,
    the way a launch monitor reads the head before the strike.

    At impact the head's path turns at ~40 rad/s (5 deg a frame at 360 Hz): polynomials through the
    positions need a high order and amplify the markers' noise. So the face centre's velocity is read
    as the cluster centroid's (the least noisy head point) plus the head's rotation about it:

    - the centroid's chord velocities (c[j+1] - c[j]) / dt, each its velocity at the chord's midpoint
      to (w dt)^2 / 24 ~ 0.06 %, taken into a frame turning at the path's own rate (from the last
      chords), where they change slowly, and fitted there with a cubic over ``span`` s;
    - the head's angular velocity from its frame-to-frame rotations, in the same turning frame, linear;
    - the face normal likewise, quadratic.

    Each is read at ``t_star``; errors in the turning rate cancel to first order (the frame is undone
    exactly). On synthetic captures (``benchmarks/mocap_head_read.py``, 8 seeds) this reads the face
    centre's speed 2x closer to the truth than a cubic through the face centre (0.5 mm noise at
    360 Hz: 0.58 % RMS, 1.0 % at most, against 1.2 % and 2.3 %; 0.25 mm: 0.24 % and 0.41 %)."""
    from scipy.spatial.transform import Rotation

    last = int(np.searchsorted(t, t_star, side="right"))
    n_chords = max(6, int(round(span / float(t[1] - t[0]))))
    lo = last - n_chords - 1
    if lo < 0:
        raise ValueError(f"need {n_chords + 1} samples before t = {t_star:.4f} s, got {last}")
    P = np.polynomial.polynomial
    tt = t[lo:last]
    h = np.diff(tt)[:, None]
    c = np.diff(centroid[lo:last], axis=0) / h
    tau = 0.5 * (tt[1:] + tt[:-1]) - t_star
    turn = np.cross(c[:-1], c[1:]) / (np.einsum("ij,ij->i", c[:-1], c[1:])[:, None] * h[1:])
    omega = turn[-3:].mean(axis=0)  # the path's turning rate (rad/s) over its last chords

    def read(samples, times, degree):
        Rt = Rotation.from_rotvec(np.outer(times, omega)).as_matrix()
        return P.polyfit(times, np.einsum("nji,nj->ni", Rt, samples), degree)[0]

    v_c = read(c, tau, 3)
    step = np.einsum("nij,nkj->nik", R[lo + 1:last], R[lo:last - 1])  # R[j+1] R[j]^T
    w = read(Rotation.from_matrix(step).as_rotvec() / h, tau, 1)
    R_star = Rotation.from_rotvec(w * (t_star - t[last - 1])).as_matrix() @ R[last - 1]
    n = read(np.einsum("nij,j->ni", R[lo + 1:last], face_normal), tt[1:] - t_star, 2)
    return v_c + np.cross(w, R_star @ np.asarray(face_center)), n / np.linalg.norm(n)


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
        d = float(nanmedian(np.concatenate([np.linalg.norm(x[:, a] - x[:, b], axis=1)
                                               for a, b in ((0, 1), (0, 2), (1, 2))])))
        lo, hi = CLUSTER_SPACING
        if not lo <= d <= hi:
            raise ConfigError(f"the {name} markers {', '.join(cluster)} are {d:.3g} m apart; a rigid cluster's are "
                              f"{lo * 1e3:g} mm to {hi:g} m apart: are the file's units right{_units_hint(d, 0.1)}?",
                              src, "units")
        centre[name] = nanmean(x, axis=1)
    span = float(nanmedian(np.linalg.norm(centre["grip"] - centre["head"], axis=1)))
    L = club.shaft.length
    lo, hi = CLUB_SPAN
    if not lo * L <= span <= hi * L:
        raise ConfigError(f"the grip and head clusters are {span:.3g} m apart, where the {L:.3g} m club puts them "
                          f"{lo * L:.2g}-{hi * L:.2g} m apart: are the file's units right{_units_hint(span, 0.8 * L)}?",
                          src, "units")


def check_vertical(ms: MarkerSet, grip_markers, head_markers, still: slice) -> None:
    """The club at the still address (or the first frames) hangs from grip to head along the capture's
    (declared or inferred) vertical: from the head cluster to the grip cluster, the vertical is the largest
    component and rises at least :data:`MIN_ADDRESS_RISE_DEG` (a club at address is inclined by about
    its lie, 55-65 deg; along a horizontal axis it would rise at most ~35 deg). A ConfigError names
    the file, where the vertical came from, and the axis the data suggest."""
    d = nanmean(ms.get(grip_markers)[still], axis=(0, 1)) - nanmean(ms.get(head_markers)[still], axis=(0, 1))
    span = float(np.linalg.norm(d))
    rise = float(np.degrees(np.arcsin(np.clip(d[2] / span, -1.0, 1.0))))
    if rise < MIN_ADDRESS_RISE_DEG or abs(d[2]) < max(abs(d[0]), abs(d[1])):
        raise ConfigError(f"with {ms.vertical_from or 'this vertical'}, the club at address rises {rise:+.0f} deg from head "
                          f"to grip; a club at address hangs from grip to head at about its lie (55-65 deg), so the "
                          "lab's vertical axis is another one (name it with --vertical x|y|z)", ms.source, "vertical")


@dataclass(frozen=True)
class Strike:
    """The ball strike on the head markers: ``frame`` the last frame at or before contact, ``time_s``
    the contact instant (capture time), ``how`` "deceleration" (the head's sudden loss of speed, the
    instant read to a fraction of a frame) or "top speed" (no deceleration seen: the frame of the
    head's top speed, which only bounds the analysis window)."""

    frame: int
    time_s: float
    how: str

    @property
    def seen(self) -> bool:
        return self.how == "deceleration"


def _head_path(ms: MarkerSet, head_markers) -> np.ndarray:
    """The head cluster's centroid (n, 3) with each marker's gaps bridged (for detection only)."""
    x = bridged(ms.get(head_markers), ms.t)
    c = nanmean(x, axis=1)
    if np.isnan(c).any():
        raise ConfigError(f"the head markers {', '.join(head_markers)} are almost never seen", ms.source,
                          "head_markers")
    return c


def detect_strike(ms: MarkerSet, head_markers, drop: float = 0.15) -> int | None:
    """Frame near which the head's speed falls by more than ``drop`` from one frame to the next while
    the head moves fast (above half its top speed) and all its markers are seen: a ball strike. None
    when there is none."""
    x = _head_path(ms, head_markers)
    seen = np.all(np.isfinite(ms.get(head_markers)), axis=(1, 2))
    v = np.linalg.norm(np.diff(x, axis=0), axis=1) * ms.rate
    fast = (v[:-1] > 0.5 * np.max(v)) & seen[:-2] & seen[1:-1] & seen[2:]  # bridged gaps are not strikes
    rel = np.where(fast, (v[:-1] - v[1:]) / np.maximum(v[:-1], 1e-9), 0.0)
    i = int(np.argmax(rel))
    return i + 1 if rel[i] > drop else None


def find_strike(ms: MarkerSet, head_markers, drop: float = 0.15, n_fit: int = 10) -> Strike:
    """The ball strike (``Strike``). The deceleration ``detect_strike`` finds puts the contact within a
    frame of its frame k, between frames k - 1 and k + 1. The contact instant tc is read to a fraction
    of a frame from the distance the head has travelled along its path (the sum of its chords), which,
    unlike the turning path itself, is smooth in time: cubics through it before (``n_fit`` frames up
    to k - 1) and after (from k + 1) the strike meet at tc (the head centroid's path: the least noisy
    head point)."""
    x = _head_path(ms, head_markers)
    k = detect_strike(ms, head_markers, drop)
    t = ms.t
    if k is None or k - 1 - n_fit < 0 or k + 1 + 5 >= len(t):
        v = np.linalg.norm(np.gradient(x, t, axis=0), axis=1)
        top = int(np.argmax(v))
        return Strike(top, float(t[top]), "top speed")
    P = np.polynomial.polynomial
    travel = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    tk = t - t[k]
    pre = slice(k - n_fit, k)
    post = slice(k + 1, min(len(t), k + 1 + n_fit))
    cp = P.polyfit(tk[pre], travel[pre], 3)
    cq = P.polyfit(tk[post], travel[post], min(3, post.stop - post.start - 2))
    tc = np.linspace(tk[k - 1], tk[k + 1], 401)
    gap = P.polyval(tc, cp) - P.polyval(tc, cq)  # < 0 before the contact, > 0 after
    j = int(np.argmax(gap > 0)) if gap[-1] > 0 else len(tc)
    if 0 < j < len(tc):
        tc_k = tc[j - 1] + (tc[j] - tc[j - 1]) * (-gap[j - 1]) / (gap[j] - gap[j - 1])
    else:
        tc_k = tc[0] if j == 0 else tc[-1]
    tc = float(t[k] + tc_k)
    return Strike(int(np.searchsorted(t, tc, side="right")) - 1, tc, "deceleration")


def lab_to_world(ms: MarkerSet, cal, still: slice, ball_radius: float = BALL_RADIUS, ball_at=None):
    """(R_LW, origin, how): world coordinates p_W = R_LW (p_lab - origin), from the address pose;
    ``ball_at``: the lab point where the face centre met the ball (the origin then sits R_b in front
    of it, along X) when there is no BALL marker; ``how`` describes the origin and X."""
    fc, n = face_track(ms.copy(xyz=ms.xyz[still], t=ms.t[still]), cal)
    fc, n = fc.mean(axis=0), n.mean(axis=0)
    if "TARGET" in ms.labels and "BALL" in ms.labels:
        d = nanmean(ms.get(["TARGET"])[still, 0] - ms.get(["BALL"])[still, 0], axis=0)
        how = {"x": "from the BALL marker to the TARGET marker"}
    else:
        d = n
        how = {"x": "the face normal at address, horizontal (a square set-up)"}
    d = np.array([d[0], d[1], 0.0])
    if np.linalg.norm(d) < 1e-6:
        raise ConfigError("cannot find the target direction (face normal vertical?)", ms.source, "TARGET")
    X = d / np.linalg.norm(d)
    Z = np.array([0.0, 0.0, 1.0])
    R_LW = np.vstack([X, np.cross(Z, X), Z])
    if "BALL" in ms.labels:
        origin = nanmean(ms.get(["BALL"])[still, 0], axis=0)
        how["origin"] = "the BALL marker at address"
    elif ball_at is not None:
        origin = np.asarray(ball_at) + ball_radius * X
        how["origin"] = "the ball where the face centre met it at the strike (a centred strike)"
    else:
        origin = fc + ball_radius * X
        how["origin"] = "the ball in front of the face centre at address (no strike seen)"
    return R_LW, origin, how


#: the analysis window ends this long (s) after the strike: the filters' margin and the simulated
#: club's own strike; gaps, swaps and lost markers after it do not matter
WINDOW_AFTER_STRIKE = 0.1
#: ... or earlier, where a marker is lost after the strike, as long as this much (s) is left
MIN_AFTER_STRIKE = 0.02
#: calibration routes, in the order they are taken when several are possible
CALIBRATIONS = ("trial", "markers", "marker-set", "address", "capture")
#: with no still address, the calibration and the start use this many first frames (s)
FIRST_FRAMES = 0.03


@dataclass
class Prepared:
    """A capture cleaned for the pipeline: ``sub`` the named clusters (swaps fixed, gaps patched,
    filtered), ``full`` with BALL / TARGET beside them, the reference frames ``still`` (the still
    address, or the first frames: ``start``), the strike."""

    sub: MarkerSet
    full: MarkerSet
    still: slice
    strike: Strike
    log: dict
    raw: MarkerSet  # ``sub`` before the filter (swaps fixed, gaps patched)
    start: str = "still address"

    @property
    def split(self) -> int | None:
        """The last frame before the strike's contact (the filters split there), or None."""
        return self.strike.frame if self.strike.seen else None


def reference_frames(ms: MarkerSet, grip_markers) -> tuple[slice, str]:
    """(frames, which) the calibration and the start use: the last still phase before the swing
    (``cleaning.static_phase``), or in a capture trimmed to the swing the first :data:`FIRST_FRAMES`
    seconds (at least 10 frames)."""
    try:
        still, _, _ = cleaning.static_phase(ms, list(grip_markers))
        return still, "still address"
    except ConfigError:
        return slice(0, max(10, int(round(FIRST_FRAMES * ms.rate)))), "first frames"


def prepare(capture: MarkerSet, club, grip_markers, head_markers, max_gap: float = 0.025, f_hi: float = 20.0,
            f_hi_head: float = 60.0) -> Prepared:
    """Checks, the analysis window (up to the strike plus :data:`WINDOW_AFTER_STRIKE`; frames before
    every named marker is first seen are dropped), swaps, gaps and the velocity-dependent filter
    (``cleaning``)."""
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
    strike = find_strike(capture, head_markers)
    end = min(len(capture.t) - 1, strike.frame + int(round(WINDOW_AFTER_STRIKE * capture.rate)))
    seen = np.all(np.isfinite(capture.get(used)), axis=2)
    lost = np.nonzero(~seen[strike.frame + 1: end + 1].all(axis=1))[0]
    if lost.size and lost[0] >= int(round(MIN_AFTER_STRIKE * capture.rate)):
        end = strike.frame + int(lost[0])  # a marker lost soon after the strike ends the window early
    first = int(np.argmax(np.all(seen, axis=1)))
    if not seen[first].all() or first >= strike.frame:
        raise ConfigError(f"the markers {', '.join(used)} are never all seen before the strike", capture.source,
                          "markers")
    if end < len(capture.t) - 1:
        lost = [m for k, m in enumerate(used) if not seen[end + 1:, k].all()]
        log["trimmed_after"] = {"frame": int(end), "time_s": float(capture.t[end]),
                                "markers_with_gaps_after": lost}
    if first > 0:
        log["trimmed_before"] = {"frame": first, "time_s": float(capture.t[first])}
    log["strike"] = {"how": strike.how, "frame": strike.frame, "time_s": strike.time_s}
    capture = capture.copy(xyz=capture.xyz[first: end + 1], t=capture.t[first: end + 1])
    strike = Strike(strike.frame - first, strike.time_s, strike.how)
    ms = capture
    for cluster in (grip_markers, head_markers):
        ms, n = cleaning.fix_swaps(ms, list(cluster))
        log[f"swapped_frames_{cluster[0]}"] = n
    sub = ms.copy(xyz=ms.xyz[:, [ms.index(m) for m in used]])
    sub.labels = used
    sub, log["gaps_patched"] = cleaning.patch_gaps(sub, max_gap, frame0=first)
    raw = sub.copy()
    split = strike.frame if strike.seen else None
    log["strike_frame"] = None if split is None else split + first
    sub = cleaning.velocity_filter(sub, list(grip_markers), f_hi=f_hi, cluster=True)
    sub = cleaning.velocity_filter(sub, list(head_markers), f_hi=f_hi_head, split_frame=split, cluster=True)
    still, start = reference_frames(sub, grip_markers)
    check_vertical(sub, grip_markers, head_markers, still)
    full = sub.copy()
    for extra in ("BALL", "TARGET") + sum(STANCE_MARKERS, ()):
        if extra in capture.labels:
            full.labels.append(extra)
            full.xyz = np.concatenate([full.xyz, capture.get([extra])], axis=1)
    return Prepared(sub, full, still, strike, log, raw, start)


def calibration_route(capture: MarkerSet, calibration: MarkerSet | None, marker_set, address: bool = False) -> str:
    """Which calibration a capture gets: a trial, the capture's own calibration markers, a marker-set
    file, its address with a BALL marker (``address`` asks for it), or the capture alone (the default
    when none of the others is at hand)."""
    if address:
        return "address"
    if calibration is not None:
        return "trial"
    if marker_set is not None:
        return "marker-set"
    if all(m in capture.labels for m in CAL_MARKERS):
        return "markers"
    return "address" if "BALL" in capture.labels else "capture"


#: the foot markers (Plug-in Gait names) whose line is the stance: (left, right) pairs
STANCE_MARKERS = (("LTOE", "RTOE"), ("LHEE", "RHEE"))


def square_axes(prep: Prepared, club, grip_markers, head_markers) -> tuple[np.ndarray, str]:
    """(R_LW rotation, how): X along the horizontal BALL -> TARGET direction; without them along the
    stance line of the foot markers (:data:`STANCE_MARKERS`, the feet square to the target line);
    without those square to the line from the head cluster to the grip cluster at the reference frames
    (the shaft's azimuth, off by the clusters' offsets from the shaft axis: several degrees for a
    cluster on the crown)."""
    full, still = prep.full, prep.still
    feet = [nanmean(full.get(list(pair))[still], axis=0) for pair in STANCE_MARKERS
            if all(m in full.labels for m in pair)]
    feet = [f for f in feet if np.all(np.isfinite(f))]
    if "TARGET" in full.labels and "BALL" in full.labels:
        d = nanmean(full.get(["TARGET"])[still, 0] - full.get(["BALL"])[still, 0], axis=0)
        how = "X from the BALL and TARGET markers"
    elif feet:  # the lead foot toward the target: the left for a right-handed golfer
        lead, trail = (0, 1) if club.head.handedness == "right" else (1, 0)
        d = np.mean([f[lead] - f[trail] for f in feet], axis=0)
        how = ("X along the stance line from the trail foot to the lead foot (" +
               " and ".join("-".join(p) for p in STANCE_MARKERS if all(m in full.labels for m in p)) +
               " markers): the feet square to the target line")
    else:
        up = nanmean(full.get(grip_markers)[still], axis=(0, 1)) - nanmean(full.get(head_markers)[still], axis=(0, 1))
        y = np.array([up[0], up[1], 0.0]) * (1.0 if club.head.handedness == "right" else -1.0)
        d = np.cross(y, [0.0, 0.0, 1.0])
        how = "X square to the head-to-grip cluster line (no BALL and TARGET markers)"
    d = np.array([d[0], d[1], 0.0])
    if np.linalg.norm(d) < 1e-6:
        raise ConfigError("cannot find the target direction", full.source, "TARGET")
    X = d / np.linalg.norm(d)
    Z = np.array([0.0, 0.0, 1.0])
    return np.vstack([X, np.cross(Z, X), Z]), how


def address_world(prep: Prepared, club, grip_markers, head_markers):
    """(R_LW, origin, how) of the world frame for the address calibration: the origin at the BALL
    marker, the axes by ``square_axes``."""
    full, still = prep.full, prep.still
    if "BALL" not in full.labels:
        raise ConfigError("the address calibration needs the ball's position (a BALL marker at the ball's centre); "
                          "without it give a marker-set file (--marker-set) or a calibration trial (--calibration), "
                          "or leave out --address to calibrate from the capture alone", full.source, "BALL")
    R_LW, how = square_axes(prep, club, grip_markers, head_markers)
    return R_LW, nanmean(full.get(["BALL"])[still, 0], axis=0), how


def _frames_said(prep: Prepared) -> str:
    return "the still address frames" if prep.start == "still address" else \
        f"the first {prep.still.stop - prep.still.start} frames (no still address)"


def calibrate(prep: Prepared, capture: MarkerSet, club, grip_markers, head_markers, route: str,
              calibration: MarkerSet | None = None, marker_set=None, errors: dict | None = None):
    """(ClubMarkerCalibration, description) by ``route`` (``calibration_route``); the description
    (for comparison.json) states the route and its assumptions. ``errors`` shift the address and
    capture routes' assumptions (``club_frame.CAPTURE_ASSUMPTIONS``; lie and face only for the address)."""
    still_ms = prep.sub.copy(xyz=prep.sub.xyz[prep.still], t=prep.sub.t[prep.still])
    errors = {k: v for k, v in (errors or {}).items() if v}
    frames = _frames_said(prep)
    if route == "trial":
        cal = calibrate_club_markers(calibration, club, list(grip_markers), list(head_markers))
        info = {"method": "trial", "assumptions": ["a static calibration trial with BUTT, TIP and FACE markers"]}
    elif route == "markers":
        trial = capture.copy(xyz=capture.xyz[prep.still], t=capture.t[prep.still])
        cal = calibrate_club_markers(trial, club, list(grip_markers), list(head_markers))
        info = {"method": "markers", "assumptions": [f"the capture's own BUTT, TIP and FACE markers over {frames}"]}
    elif route == "marker-set":
        missing = [m for m in list(marker_set.grip) + list(marker_set.head) if m not in prep.sub.labels]
        if missing or list(marker_set.grip) != list(grip_markers) or list(marker_set.head) != list(head_markers):
            raise ConfigError(f"names the clusters {list(marker_set.grip)} and {list(marker_set.head)}; the capture's "
                              f"are {list(grip_markers)} and {list(head_markers)}", marker_set.source, "grip")
        cal = calibration_from_marker_set(marker_set, club, still_ms)
        info = {"method": "marker-set", "file": marker_set.source,
                "assumptions": ["each marker's position on the club as the marker-set file gives it"]}
    elif route in ("address", "capture"):
        posture = (f"over {frames} the head is soled at the spec lie ({club.head.lie_deg:g} deg) with no forward "
                   "shaft lean")
        square = "the face is square to the target line"
        straight = "soled, the shaft is straight: the ground carries the head"
        if route == "address":
            R_LW, origin, how = address_world(prep, club, grip_markers, head_markers)
            cal = calibration_from_address(still_ms, club, grip_markers, head_markers, R_LW, origin,
                                           errors.get("lie", 0.0), errors.get("face", 0.0))
            info = {"method": "address", "assumptions": [
                posture, square, "the face centre touches the back of the ball (BALL marker at the ball's centre)",
                how, straight]}
        else:
            R_LW, how = square_axes(prep, club, grip_markers, head_markers)
            cal = calibration_from_capture(still_ms, club, grip_markers, head_markers, R_LW, errors)
            info = {"method": "capture", "assumptions": [
                posture, f"{square} ({how}; an error in that line is a face error)", straight,
                "the shaft axis passes through the grip cluster's centroid (sensitivity per mm of offset toward "
                "y_C, the heel, and z_C, the lead side)",
                "the shaft's tip is level, along the shaft, with the head cluster's centroid (sensitivity per mm "
                "toward the butt)",
                "a centred strike: the ball is where the face centre met it at the strike"]}
        if errors:
            info["assumed_errors"] = errors
    else:
        raise ValueError(f"unknown calibration route {route!r}")
    info["residuals"] = cal.residuals
    return cal, info


def finish(prep: Prepared, cal, capture: MarkerSet, start: str = "address", address_lead: float = 0.1,
           log_extra: dict | None = None) -> RecoveredSwing:
    """The club frame through the swing, lab -> world, the grip motion and the measured head. Without
    a still address the grip motion starts at the first frame, whatever ``start`` asks."""
    sub, log = prep.sub, dict(prep.log)
    log.update(log_extra or {})
    log["calibration"] = cal.residuals
    fc_lab, n_lab = face_track(sub, cal)
    R_h, p_h, _ = kabsch(cal.head_shape, prep.raw.get(cal.head_markers))  # the unfiltered head cluster
    contact = prep.strike.time_s if prep.strike.seen else None
    ball_at = (pre_impact_fit(sub.t, p_h + np.einsum("nij,j->ni", R_h, cal.face_center), contact)[0]
               if contact is not None else None)
    R_LW, origin, log["world"] = lab_to_world(prep.full, cal, prep.still, ball_at=ball_at)
    if prep.start == "still address":
        trimmed, a, b = cleaning.trim_waggle(sub, list(cal.grip_markers), start=start, address_lead=address_lead,
                                             end_frame=len(sub.t) - 1)
    else:
        trimmed, a, b = sub, 0, len(sub.t) - 1
    f0 = prep.log.get("trimmed_before", {}).get("frame", 0)
    log["trim_frames"] = (a + f0, b + f0)
    log["start"] = {"method": prep.start if prep.start == "first frames" else f"{start} ({prep.start})",
                    "frame": a + f0, "time_s": float(sub.t[a])}
    butt, R, rms = club_frames(trimmed, cal)
    log["grip_fit_rms_m"] = float(np.mean(rms))
    butt_W = (butt - origin) @ R_LW.T
    R_W = np.einsum("ij,njk->nik", R_LW, R)
    grip = SampledGripMotion(trimmed.t, butt_W, R_W, source=capture.source, name="recorded")
    return RecoveredSwing(grip=grip, t=sub.t, face_center=(fc_lab - origin) @ R_LW.T, face_normal=n_lab @ R_LW.T,
                          strike_frame=prep.split, R_LW=R_LW, origin=origin, log=log, contact_time=contact,
                          head_pose=((p_h - origin) @ R_LW.T, np.einsum("ij,njk->nik", R_LW, R_h),
                                     cal.face_center, cal.face_normal))


def recover_swing(capture: MarkerSet, club, grip_markers, head_markers, calibration: MarkerSet | None = None,
                  max_gap: float = 0.025, f_hi: float = 20.0, f_hi_head: float = 60.0,
                  start: str = "address", address_lead: float = 0.1, marker_set=None, address: bool = False,
                  errors: dict | None = None) -> RecoveredSwing:
    """Run the pipeline (see the module docstring and ``cleaning``): ``prepare``, ``calibrate`` by the
    route ``calibration_route`` picks (a trial, the capture's calibration markers, a marker-set file
    ``marker_set``, the address with a BALL marker: ``address`` asks for it, or the capture alone),
    ``finish``.

    ``f_hi``: the grip triad's top cut-off (Hz; the filter rises to it from 5 Hz with marker speed).
    20 Hz by default, below the paper's 30 Hz: on the synthetic capture (0.5 mm noise, 0.1 m triad)
    30 Hz lets through enough orientation noise to move the simulated face at impact by up to
    0.6 deg, while 20 Hz costs the noise-free motion 0.1 m/s and 0.2 % of grip angular speed
    (``benchmarks/mocap_recovery.py``). ``f_hi_head``: the head markers' (measured head only).
    ``start``/``address_lead``: where the grip motion starts (``cleaning.trim_waggle``).
    """
    prep = prepare(capture, club, grip_markers, head_markers, max_gap, f_hi, f_hi_head)
    route = calibration_route(capture, calibration, marker_set, address)
    cal, info = calibrate(prep, capture, club, grip_markers, head_markers, route, calibration, marker_set, errors)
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
    if route in ("address", "capture"):
        info.update(assumption_sensitivity(prep, capture, club, grip_markers, head_markers, start, route))
    cmp["calibration"] = info
    cmp["start"] = start_cost(rec, club, cmp["simulated"], prep.start)
    cmp["pipeline"] = {k: (v if not isinstance(v, tuple) else list(v)) for k, v in rec.log.items()
                       if k != "calibration_route"}
    return rec, cmp


#: the metrics whose sensitivity to the address assumptions is reported
SENSITIVE = ("club_speed_mps", "face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg")
#: each assumption's central-difference step and the unit its sensitivity is given per (deg or mm)
SENSITIVITY_STEPS = {"lie": (1.0, "deg"), "face": (1.0, "deg"), "lean": (1.0, "deg"), "grip_offset_y": (0.005, "mm"),
                     "grip_offset_z": (0.005, "mm"), "tip_along_shaft": (0.01, "mm")}


def assumption_sensitivity(prep: Prepared, capture: MarkerSet, club, grip_markers, head_markers, start: str,
                           route: str = "address") -> dict:
    """How much the simulated and the measured impact metrics move per degree (lie, face) or mm (the
    capture route's cluster placements) of error in the calibration's assumptions (central
    differences of +-``SENSITIVITY_STEPS``): {"sensitivity_per_deg": {...}, "sensitivity_per_mm": {...}}
    (the latter for the capture route)."""
    names = ("lie", "face") if route == "address" else CAPTURE_ASSUMPTIONS
    out = {"sensitivity_per_deg": {}} if route == "address" else {"sensitivity_per_deg": {}, "sensitivity_per_mm": {}}
    for name in names:
        step, unit = SENSITIVITY_STEPS[name]
        runs = []
        for sign in (1.0, -1.0):
            cal, _ = calibrate(prep, capture, club, grip_markers, head_markers, route, errors={name: sign * step})
            runs.append(compare(finish(prep, cal, capture, start), club))
        per = 2 * (step if unit == "deg" else 1e3 * step)
        out[f"sensitivity_per_{unit}"][name] = {f"{side}.{m}": (runs[0][side][m] - runs[1][side][m]) / per
                                                for side in ("simulated", "measured") for m in SENSITIVE}
    return out


#: the later start that measures what the start state costs (s)
START_PROBE = 0.02


def start_cost(rec: RecoveredSwing, club, sim: dict, start: str) -> dict:
    """Where the grip motion starts and what its start state costs: the simulation starts there in
    quasi-static equilibrium under gravity and the frame's acceleration (DESIGN's start on a moving
    club: the shaft's vibration at that instant, unknown, is taken as none). The cost is measured as
    the change in the simulated impact when the start moves :data:`START_PROBE` later."""
    g = rec.grip
    k = g.kinematics(np.array([g.t_start]))
    later = TranslatedGripMotion(g)
    later.t_start, later.t_end = g.t_start + START_PROBE, g.t_end
    moved = find_impact(simulate(club, later))
    return {"method": start, "time_s": float(g.t_start), "butt_speed_mps": float(np.linalg.norm(k.velocity)),
            "grip_angular_speed_radps": float(np.linalg.norm(k.omega)),
            "state": "quasi-static equilibrium under gravity and the club frame's acceleration",
            f"change_if_started_{START_PROBE * 1e3:.0f}ms_later": {m: moved[m] - sim[m] for m in SENSITIVE}}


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
