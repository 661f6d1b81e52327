"""Synthetic motion captures from a known grip motion (labelled synthetic everywhere).

``synthetic_capture`` swings a club with a robot's full swing (address with a waggle and a pause,
backswing, downswing, follow-through), simulates the flexible club, and places three grip markers
(a scalene clamp triad on the shaft just below the hands, rigid with the club frame) and three head
markers (on the crown, riding on the flexible head). It then adds what the paper describes of a
Vicon capture: bounded position noise with 5-250 Hz content (0.5 mm RMS, bounded at 1 mm: the paper's
"less than 1 mm"), a few
dropouts of up to 25 ms and one label swap inside the grip triad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, sosfiltfilt

from golf_env.club.catalog import get_club
from golf_env.club.head import address_rotation
from golf_env.dynamics.outputs import shaft_centreline
from golf_env.impact import find_impact
from golf_env.mocap.markers import MarkerSet, write_c3d
from golf_env.motion.base import GripMotion, HeldGripMotion, TranslatedGripMotion
from golf_env.motion.robot import PendulumDrive, SwingRobot
from golf_env.simulate import simulate

GRIP = ["GRIP1", "GRIP2", "GRIP3"]
HEAD = ["HEAD1", "HEAD2", "HEAD3"]
#: grip triad as in the paper's Fig. 1: a pipe clamp at s = 0.25 m (below the hands) with three
#: 3.5 in bolts, the markers 0.1 m from the shaft axis; the bolts' uneven spacing makes the
#: triangle scalene (sides 159, 173, 185 mm) so that a label swap shows in the distances (m, rad)
TRIAD_S = 0.25
TRIAD_BOLTS = [(0.100, 0.0), (0.100, np.radians(105.0)), (0.100, np.radians(225.0))]
#: head markers on the crown, in the head frame H (m from the shaft tip point)
HEAD_MARKERS_H = np.array([[-0.015, -0.020, 0.030], [-0.075, -0.050, 0.028], [-0.030, -0.095, 0.026]])


#: body markers of a full-body set (Plug-in Gait names): a lab's capture carries them beside the club's
BODY_MARKERS = ("LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "LSHO", "RSHO", "LELB", "RELB",
                "LWRA", "LWRB", "RWRA", "RWRB", "LFIN", "RFIN", "LASI", "RASI", "LPSI", "RPSI", "LTHI", "RTHI",
                "LKNE", "RKNE", "LTIB", "RTIB", "LANK", "RANK", "LHEE", "RHEE", "LTOE", "RTOE")


#: the body markers' heights above the ground (m), by the end of their names
_HEIGHTS = (("HD", 1.70), ("C7", 1.45), ("T10", 1.25), ("CLAV", 1.42), ("STRN", 1.30), ("SHO", 1.45),
            ("ELB", 1.15), ("ASI", 0.95), ("PSI", 0.97), ("THI", 0.65), ("KNE", 0.50), ("TIB", 0.30),
            ("ANK", 0.08), ("HEE", 0.05), ("TOE", 0.03))


def triad_in_C(s: float = TRIAD_S) -> np.ndarray:
    """The grip triad's markers in C (m): the clamp at arclength s from the butt, the bolts around it."""
    return np.array([[s, r * np.cos(a), r * np.sin(a)] for r, a in TRIAD_BOLTS])


def offset_triad(s: float = 0.335, offset: float = 0.020, sides=(0.040, 0.048, 0.056),
                 azimuth_deg: float = 60.0) -> np.ndarray:
    """A small grip cluster as commercial systems clip it to the shaft (m, in C): a scalene triangle
    of the given ``sides`` whose centroid sits at arclength ``s`` and ``offset`` off the shaft axis
    (toward the azimuth ``azimuth_deg`` from y_C toward z_C), its plane holding the shaft's direction
    (the markers spread along the shaft and across it, all about ``offset`` from the axis)."""
    a, b, c = sides  # the triangle's sides: P0P1 = a, P0P2 = b, P1P2 = c
    x2 = (a * a + b * b - c * c) / (2 * a)
    tri = np.array([[0.0, 0.0], [a, 0.0], [x2, np.sqrt(max(b * b - x2 * x2, 0.0))]])
    tri -= tri.mean(axis=0)
    tri = tri @ np.array([[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]]).T  # not square to the shaft
    phi = np.radians(azimuth_deg)
    u = np.array([0.0, np.cos(phi), np.sin(phi)])  # from the axis to the cluster
    w = np.array([0.0, -np.sin(phi), np.cos(phi)])  # across the shaft, in the cluster's plane
    return np.array([[s + p[0], 0.0, 0.0] + offset * u + p[1] * w for p in tri])


def _body_markers(kin, rng, rate: float) -> tuple[np.ndarray, list]:
    """Body markers (n, 34, 3) of a golfer holding the club (W): the hand and wrist markers ride the
    grip (offsets in C), the rest stand about the golfer's centre and turn with the club's azimuth;
    each marker loses one to three stretches of 40-150 ms (occlusions), longer than can be patched."""
    n = len(kin.t)
    hands = {"LWRA": (0.02, 0.04, 0.03), "LWRB": (0.03, -0.04, 0.03), "RWRA": (0.11, 0.04, -0.03),
             "RWRB": (0.12, -0.04, -0.03), "LFIN": (0.06, 0.0, 0.05), "RFIN": (0.14, 0.0, -0.05)}
    centre = np.array([0.0, 0.95, 0.0])  # the golfer stands ~0.95 m from the ball (toward +Y)
    # the club's azimuth about the golfer's vertical, for the torso's turn (half the club's)
    d = kin.position[:, :2] - centre[:2]
    az = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    turn = 0.5 * (az - az[0])
    out = np.empty((n, len(BODY_MARKERS), 3))
    # skin and clothing move under each marker: a few mm of slow wobble, its own phase per marker
    wobble = 0.004 * np.sin(2 * np.pi * rng.uniform(0.8, 2.5, (len(BODY_MARKERS), 1, 3)) * kin.t[None, :, None]
                            + rng.uniform(0, 2 * np.pi, (len(BODY_MARKERS), 1, 3)))
    for j, name in enumerate(BODY_MARKERS):
        if name in hands:
            out[:, j] = kin.position + np.einsum("nij,j->ni", kin.R, hands[name]) + wobble[j]
            continue
        h = next(v for k, v in _HEIGHTS if name.endswith(k))
        side = 0.15 if name.startswith("L") else -0.15 if name.startswith("R") else 0.0
        base = np.array([side, 0.05 * (j % 3), h])  # around the golfer's vertical axis
        if name.endswith(("TOE", "HEE")):  # the feet square to the target line, shoulder-width apart
            base[:2] = 1.5 * side, (-0.09 if name.endswith("TOE") else 0.09)
        c, s_ = np.cos(turn), np.sin(turn)
        out[:, j, 0] = centre[0] + c * base[0] - s_ * base[1]
        out[:, j, 1] = centre[1] + s_ * base[0] + c * base[1]
        out[:, j, 2] = base[2] - 0.04 + 0.01 * np.sin(2 * np.pi * 0.7 * kin.t + j)
        out[:, j] += wobble[j]
    for j in range(len(BODY_MARKERS)):
        for _ in range(int(rng.integers(1, 4))):
            length = int(rate * rng.uniform(0.04, 0.15))
            a = int(rng.integers(0, n - length))
            out[a: a + length, j] = np.nan
    return out, list(BODY_MARKERS)


class Waggle(GripMotion):
    """A base motion with a waggle at address: the club slides back and forth along the target line
    (``cycles`` of amplitude ``amplitude`` m over ``duration`` s starting at ``t0``), then keeps still."""

    def __init__(self, base: GripMotion, t0: float, duration: float = 0.7, amplitude: float = 0.02,
                 cycles: int = 1):
        self.base, self.t0, self.T, self.a, self.c = base, t0, duration, amplitude, cycles
        self.t_start, self.t_end, self.t_impact_hint = base.t_start, base.t_end, base.t_impact_hint
        self.name = f"waggle+{base.name}"
        self.handedness = base.handedness

    def kinematics(self, t):
        k = self.base.kinematics(t)
        u = np.clip((k.t - self.t0) / self.T, 0.0, 1.0)
        inside = (u > 0) & (u < 1)
        w = 2 * np.pi * self.c / self.T
        env = np.sin(np.pi * u) ** 2  # smooth start and stop
        d_env = np.pi / self.T * np.sin(2 * np.pi * u)
        dd_env = 2 * (np.pi / self.T) ** 2 * np.cos(2 * np.pi * u)
        ph = w * (k.t - self.t0)
        x = self.a * env * np.sin(ph)
        dx = self.a * (d_env * np.sin(ph) + env * w * np.cos(ph))
        ddx = self.a * (dd_env * np.sin(ph) + 2 * d_env * w * np.cos(ph) - env * w * w * np.sin(ph))
        k.position[:, 0] += np.where(inside, x, 0.0)
        k.velocity[:, 0] += np.where(inside, dx, 0.0)
        k.acceleration[:, 0] += np.where(inside, ddx, 0.0)
        return k


class FollowThrough(GripMotion):
    """A base motion until ``t1``, then a follow-through that brakes it: the club frame's angular and
    linear velocity at t1 fall as ``f(d) = (1 + d / tau) exp(-d / tau)`` (d = t - t1, time constant
    ``tau`` s) about a fixed axis until ``t_end``: position and velocity continuous at t1, the braking
    growing from zero (f'(0) = 0) to its peak at d = tau. The robot's own torque law, left on past impact,
    would whip the club round ever faster; a golfer's follow-through slows it. (A braking that starts at
    full strength, exp(-d / tau) with tau = 0.08 s, is a 60 g step on the head that bends a driver's shaft
    to 75 deg of tip slope, far beyond anything a swing does.)"""

    def __init__(self, base: GripMotion, t1: float, t_end: float, tau: float = 0.15):
        self.base, self.t1, self.tau = base, float(t1), float(tau)
        self.t_start, self.t_end, self.t_impact_hint = base.t_start, float(t_end), base.t_impact_hint
        self.name, self.handedness = base.name, base.handedness
        self.k1 = base.kinematics(np.array([self.t1]))

    def kinematics(self, t):
        from scipy.spatial.transform import Rotation

        t = np.atleast_1d(np.asarray(t, dtype=float))
        k = self.base.kinematics(np.minimum(t, self.t1))
        late = t > self.t1
        if np.any(late):
            x = (t[late] - self.t1) / self.tau
            e = np.exp(-x)
            f = (1.0 + x) * e  # the velocity's fraction
            travel = self.tau * (2.0 - (2.0 + x) * e)  # its integral (s)
            df = -x * e / self.tau  # its rate (1/s)
            k1 = self.k1
            k.position[late] = k1.position + np.outer(travel, k1.velocity[0])
            k.velocity[late] = np.outer(f, k1.velocity[0])
            k.acceleration[late] = np.outer(df, k1.velocity[0])
            k.R[late] = Rotation.from_rotvec(np.outer(travel, k1.omega[0])).as_matrix() @ k1.R[0]
            k.omega[late] = np.outer(f, k1.omega[0])
            k.alpha[late] = np.outer(df, k1.omega[0])
            k.t[late] = t[late]
        return k


@dataclass
class SyntheticCapture:
    """A synthetic capture: the markers as captured, the noiseless truth, and what was done to them.
    Capture time 0 is the known motion's time ``t0``; ``t_top`` and ``t_impact`` are the top of the
    backswing and the known club's strike in capture time (s)."""

    captured: MarkerSet
    truth: MarkerSet
    motion: GripMotion
    result: object  # SwingResult of the flexible club on ``motion``
    gaps: list  # (marker, first frame, last frame)
    swap: tuple  # (marker a, marker b, first frame, last frame)
    t0: float = 0.0
    t_top: float = 0.0
    t_impact: float = 0.0

    def known_over(self, grip: GripMotion) -> GripMotion:
        """The known motion over the span of ``grip``, a motion recovered from this capture (which
        runs on capture time), on its own clock."""
        w = TranslatedGripMotion(self.motion)
        w.t_start, w.t_end = float(grip.t_start + self.t0), float(grip.t_end + self.t0)
        return w

    def pose_errors(self, grip, window=None) -> tuple[float, float]:
        """(butt position RMS (m), orientation RMS (deg)) of a recovered ``SampledGripMotion`` against
        the known motion, over the recovered motion's samples (those within ``window`` = (a, b) in
        capture time, e.g. ``(cap.t_top, cap.t_impact)``: the downswing)."""
        t = grip.times
        if window is not None:
            t = t[(t >= window[0]) & (t <= window[1])]
        known, got = self.motion.kinematics(t + self.t0), grip.kinematics(t)
        e = np.linalg.norm(got.position - known.position, axis=1)
        dR = np.einsum("nji,njk->nik", known.R, got.R)
        ang = np.degrees(np.arccos(np.clip((np.trace(dR, axis1=1, axis2=2) - 1) / 2, -1, 1)))
        return float(np.sqrt(np.mean(e**2))), float(np.sqrt(np.mean(ang**2)))

    def grip_speed_errors(self, grip, t: float) -> tuple[float, float]:
        """Relative errors (recovered / known - 1) of the grip's angular speed and the butt's speed at
        capture time ``t``."""
        known, got = self.motion.kinematics(np.array([t + self.t0])), grip.kinematics(np.array([t]))
        return (float(np.linalg.norm(got.omega) / np.linalg.norm(known.omega) - 1),
                float(np.linalg.norm(got.velocity) / np.linalg.norm(known.velocity) - 1))


def lab_frame(yaw_deg: float = 0.0, offset=(0.0, 0.0, 0.0)):
    """A lab frame turned ``yaw_deg`` about the vertical and shifted: returns f(p_W) -> p_lab."""
    c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    off = np.asarray(offset, dtype=float)
    return lambda p: p @ R.T + off


def synthetic_capture(club=None, rate: float = 500.0, noise_mm: float = 0.5, seed: int = 0,
                      address_time: float = 1.4, gaps=None, swap=None, ball_markers: bool = True,
                      lab=None, strike: float = 0.0, noise_bound_mm: float = 1.0, triad_s: float = TRIAD_S,
                      follow_through: float = 0.15, body_markers: bool = False, late_gap=None,
                      lie_error_deg: float = 0.0, triad=None, lead_in: float | None = None) -> SyntheticCapture:
    """Make a synthetic capture of a full robot swing (see the module docstring).

    ``ball_markers`` adds a static BALL marker (the ball's centre) and a TARGET marker 1.5 m down the
    target line; ``lab`` (from ``lab_frame``) expresses the captured markers in a lab frame;
    ``strike`` (e.g. 0.3) makes the head markers lose that fraction of their speed at the instant of
    impact, as a struck ball takes it (positions stay continuous; the grip and the simulated club do
    not see it).

    As a lab shares a capture: ``triad_s`` places the grip triad that far below the butt (m);
    ``follow_through`` (s) runs the swing on past impact; ``body_markers`` adds the 34 markers of a
    full-body set (``BODY_MARKERS``, with their own long gaps); ``late_gap`` = (marker, seconds after
    impact, length in s), or a list of them, removes markers then; ``lie_error_deg`` tilts the whole
    swing about the target line through the ball, so that the club at address stands that much more
    upright than its spec lie (the truth is the tilted swing); ``triad`` (3, 3) places the grip
    markers in C (m; default ``triad_in_C(triad_s)``, see ``offset_triad``); ``lead_in`` (s) starts the
    capture that long before the takeaway (a capture trimmed to the swing: no still address; None
    keeps the whole address with its waggle and pause). Times run from the capture's first frame.
    """
    club = club or get_club()
    robot = SwingRobot(club, PendulumDrive(), full_swing=True, address_time=address_time,
                       follow_through=min(follow_through, 0.15), name="synthetic")
    motion = Waggle(robot, t0=robot.t_start + 0.1)  # a slow waggle (~1.4 Hz), then a 0.6 s pause
    if follow_through > 0.15:  # past the robot's first 0.15 s after impact, a braking follow-through
        motion = FollowThrough(motion, t1=robot.t_end - 0.05, t_end=robot.t_end + follow_through - 0.15)
    if lie_error_deg:
        a = np.radians(lie_error_deg)
        tilt = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(a), -np.sin(a)], [0.0, np.sin(a), np.cos(a)]])
        motion = TranslatedGripMotion(motion, rotation=tilt)  # about X_W through the ball: lie + a at address
    result = simulate(club, motion, dt=1e-3, full_history=True)
    t0 = robot.t_start if lead_in is None else robot.t_start + address_time - lead_in
    if not robot.t_start <= t0 < robot.t_start + address_time:
        raise ValueError(f"lead_in must be within the {address_time:g} s address, got {lead_in!r}")
    t = t0 + np.arange(int(np.floor((motion.t_end - t0) * rate)) + 1) / rate
    kin = motion.kinematics(t)
    grip = kin.position[:, None, :] + np.einsum("nij,kj->nki", kin.R, triad_in_C(triad_s) if triad is None
                                                else np.asarray(triad, dtype=float))
    head = np.stack([_head_marker(result, t, p) for p in HEAD_MARKERS_H], axis=1)
    t_imp = find_impact(result)["time_s"]
    if strike:  # the markers' speed falls at the instant of impact, their positions continuous
        at = np.stack([_head_marker(result, np.array([t_imp]), p)[0] for p in HEAD_MARKERS_H])
        late = t > t_imp
        head[late] = at + (1.0 - strike) * (head[late] - at)
    truth = MarkerSet(t - t[0], np.concatenate([grip, head], axis=1), GRIP + HEAD, "<synthetic truth>")
    rng = np.random.default_rng(seed)
    n, k = truth.xyz.shape[:2]
    sos = butter(4, [5.0, min(250.0, 0.45 * rate)], btype="band", fs=rate, output="sos")
    noise = sosfiltfilt(sos, rng.standard_normal((n, k, 3)), axis=0)
    noise *= 1e-3 * noise_mm / noise.std()
    noise = np.clip(noise, -1e-3 * noise_bound_mm, 1e-3 * noise_bound_mm)
    xyz = truth.xyz + noise
    t_top = int(round((0.0 - t0) * rate))
    f = lambda sec: int(round(sec * rate))  # noqa: E731  (frames in s)
    gaps = gaps if gaps is not None else [("GRIP2", t_top - f(0.24), f(0.02)), ("HEAD3", t_top + f(0.08), f(0.024)),
                                          ("HEAD1", 300 if lead_in is None else t_top - f(0.2), f(0.016))]
    gap_frames = []
    for name, first, length in gaps:
        j = truth.labels.index(name)
        xyz[first: first + length, j] = np.nan
        gap_frames.append((name, first, first + length - 1))
    late_gaps = [] if late_gap is None else [late_gap] if isinstance(late_gap[0], str) else list(late_gap)
    for name, after, length in late_gaps:
        j = truth.labels.index(name)
        first = int(np.searchsorted(t, t_imp + after))
        last = min(n, first + int(round(length * rate))) - 1
        xyz[first: last + 1, j] = np.nan
        gap_frames.append((name, first, last))
    swap = swap if swap is not None else ("GRIP1", "GRIP3", t_top - (300 if lead_in is None else f(0.4)), f(0.04))
    a, b = truth.labels.index(swap[0]), truth.labels.index(swap[1])
    s0, s1 = swap[2], swap[2] + swap[3]
    xyz[s0:s1, [a, b]] = xyz[s0:s1, [b, a]]
    labels = list(truth.labels)
    if ball_markers:
        static = np.array([[0.0, 0.0, 0.0], [1.5, 0.0, -0.02]])
        bound = 1e-3 * noise_bound_mm
        extra = static[None] + np.clip(1e-3 * noise_mm * rng.standard_normal((n, 2, 3)), -bound, bound)
        xyz = np.concatenate([xyz, extra], axis=1)
        labels += ["BALL", "TARGET"]
    if body_markers:
        body, names = _body_markers(kin, rng, rate)
        xyz = np.concatenate([xyz, body + np.clip(1e-3 * noise_mm * rng.standard_normal(body.shape),
                                                  -1e-3 * noise_bound_mm, 1e-3 * noise_bound_mm)], axis=1)
        labels += names
    if lab is not None:
        xyz = lab(xyz)
    captured = MarkerSet(truth.t.copy(), xyz, labels, "<synthetic capture>")
    return SyntheticCapture(captured, truth, motion, result, gap_frames, (swap[0], swap[1], s0, s1 - 1), float(t0),
                            float(0.0 - t0), float(t_imp - t0))


def _head_marker(result, t, offset_H):
    """A head point's W trajectory at times t, interpolated from the simulated flexible head."""
    r, _ = result.head_point(offset_H)
    return np.stack([np.interp(t, result.t, r[:, i]) for i in range(3)], axis=1)


def face_marker_offsets(club) -> np.ndarray:
    """FACE_C, FACE_HEEL, FACE_TOP offsets in H: the face centre and two points on the face plane."""
    head = club.head
    n = head.face_normal
    heel = np.array([0.0, 1.0, 0.0]) - n[1] * n
    heel /= np.linalg.norm(heel)
    up = np.cross(n, heel)  # toward the crown for a right-handed head
    f = head.face_center
    return np.array([f, f + 0.04 * heel, f + 0.022 * up])


def shaft_point_W(result, s: float) -> np.ndarray:
    """W trajectory (N+1, 3) of the shaft axis point at arclength s (m) of the simulated flexible club."""
    return shaft_centreline(result.model, result.kin, result.q, [s])[:, 0]


def synthetic_calibration_trial(club=None, rate: float = 500.0, duration: float = 0.5, noise_mm: float = 0.5,
                                seed: int = 1, lab=None, noise_bound_mm: float = 1.0) -> MarkerSet:
    """A static calibration trial: the club held at square address (sagging under gravity) with the
    grip triad, head markers, BUTT, TIP and the three FACE markers."""
    club = club or get_club()
    R = address_rotation(club.head.lie)
    res = simulate(club, HeldGripMotion(R, position=(-0.3, 0.9, 0.95), duration=duration), dt=1e-3,
                   full_history=True)
    t = np.arange(int(duration * rate)) / rate  # the club is held still: the last (settled) state
    grip = res.kin.position[-1:, None, :] + np.einsum("nij,kj->nki", res.kin.R[-1:], triad_in_C())
    cols = [np.repeat(grip, t.size, axis=0)]
    for off in list(HEAD_MARKERS_H) + list(face_marker_offsets(club)):
        r, _ = res.head_point(off)
        cols.append(np.repeat(r[-1:, None], t.size, axis=0))
    butt = np.repeat(res.kin.position[-1:, None], t.size, axis=0)
    tip = np.repeat(shaft_point_W(res, club.shaft.length - 0.06)[-1:, None], t.size, axis=0)
    xyz = np.concatenate([cols[0], np.concatenate(cols[1:4], axis=1), butt, tip, np.concatenate(cols[4:], axis=1)],
                         axis=1)
    rng = np.random.default_rng(seed)
    bound = 1e-3 * noise_bound_mm
    xyz = xyz + np.clip(1e-3 * noise_mm * rng.standard_normal(xyz.shape), -bound, bound)
    labels = GRIP + HEAD + ["BUTT", "TIP", "FACE_C", "FACE_HEEL", "FACE_TOP"]
    return MarkerSet(t, xyz if lab is None else lab(xyz), labels, "<synthetic calibration trial>")


#: a capture as labs share one (``synthetic_capture(**LAB_STYLE)``): the grip triad 0.32 m below the
#: butt, 34 body markers with their own gaps, a long braking follow-through with a 35 ms gap in a head
#: marker 0.45 s after impact; no calibration markers (and no trial); written Y-up in mm
LAB_STYLE = dict(triad_s=0.32, follow_through=0.6, body_markers=True, late_gap=("HEAD2", 0.45, 0.035))


#: a capture as a public data set shares a tour player's drive (issue 22): 360 Hz, the small grip cluster
#: of ``offset_triad`` (sides 40-56 mm, 20 mm off the shaft, 0.31-0.36 m down it), trimmed to the swing
#: (28 ms before the takeaway: no still address), the head markers lost 117 ms after impact for 92 ms
#: and the grip's 190 ms after for 31 ms, no BALL or TARGET marker, 34 body markers, the strike's
#: deceleration in the head markers; no calibration markers, trial or marker set. Written Y-up in mm.
AS_IT_COMES = dict(rate=360.0, strike=0.3, triad=offset_triad(), lead_in=0.028, ball_markers=False,
                   follow_through=0.6, body_markers=True,
                   late_gap=[(m, 0.117, 0.092) for m in HEAD] + [(m, 0.190, 0.031) for m in GRIP])


def capture_file(path, club=None, units: str = "mm", vertical: str = "y", **kw) -> SyntheticCapture:
    """``synthetic_capture(club, **kw)`` written to the C3D ``path`` as labs write theirs (``units``,
    the ``vertical`` axis); returns the capture with its truth."""
    cap = synthetic_capture(club, **kw)
    write_c3d(path, cap.captured, units=units, vertical=vertical)
    return cap


def marker_set_text(triad_s: float = TRIAD_S, units: str = "mm", triad=None) -> str:
    """The marker-set file (``golf-env mocap --marker-set``) of the synthetic club's markers: the grip
    triad in the club frame C (``triad``, or the clamp at ``triad_s``), the head markers in the head
    frame H."""
    k = {"mm": 1e3, "cm": 1e2, "m": 1.0}[units]
    lines = [f"# marker positions of the synthetic club (labelled synthetic), {units}",
             "# grip: club frame C (x along the shaft from the butt, y toward the heel, z lead)",
             "# head: head frame H (origin the shaft's tip point, axes parallel to W at square address)",
             f"units: {units}", "grip:"]
    grip = triad_in_C(triad_s) if triad is None else np.asarray(triad, dtype=float)
    lines += [f"  {n}: [{', '.join(f'{k * v:.3f}' for v in p)}]" for n, p in zip(GRIP, grip)]
    lines += ["head:"] + [f"  {n}: [{', '.join(f'{k * v:.3f}' for v in p)}]" for n, p in zip(HEAD, HEAD_MARKERS_H)]
    return "\n".join(lines) + "\n"
