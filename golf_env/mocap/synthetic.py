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
from golf_env.mocap.markers import MarkerSet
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


def triad_in_C() -> np.ndarray:
    return np.array([[TRIAD_S, r * np.cos(a), r * np.sin(a)] for r, a in TRIAD_BOLTS])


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


@dataclass
class SyntheticCapture:
    """A synthetic capture: the markers as captured, the noiseless truth, and what was done to them."""

    captured: MarkerSet
    truth: MarkerSet
    motion: GripMotion
    result: object  # SwingResult of the flexible club on ``motion``
    gaps: list  # (marker, first frame, last frame)
    swap: tuple  # (marker a, marker b, first frame, last frame)

    def known_over(self, grip: GripMotion) -> GripMotion:
        """The known motion over the span of ``grip``, a motion recovered from this capture (which
        runs on capture time: capture time 0 is the known motion's ``t_start``), on its own clock."""
        w = TranslatedGripMotion(self.motion)
        w.t_start, w.t_end = float(grip.t_start + self.motion.t_start), float(grip.t_end + self.motion.t_start)
        return w

    def pose_errors(self, grip) -> tuple[float, float]:
        """(butt position RMS (m), orientation RMS (deg)) of a recovered ``SampledGripMotion`` against
        the known motion, over the recovered motion's samples."""
        t = grip.times
        known, got = self.motion.kinematics(t + self.motion.t_start), grip.kinematics(t)
        e = np.linalg.norm(got.position - known.position, axis=1)
        dR = np.einsum("nji,njk->nik", known.R, got.R)
        ang = np.degrees(np.arccos(np.clip((np.trace(dR, axis1=1, axis2=2) - 1) / 2, -1, 1)))
        return float(np.sqrt(np.mean(e**2))), float(np.sqrt(np.mean(ang**2)))


def lab_frame(yaw_deg: float = 0.0, offset=(0.0, 0.0, 0.0)):
    """A lab frame turned ``yaw_deg`` about the vertical and shifted: returns f(p_W) -> p_lab."""
    c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    off = np.asarray(offset, dtype=float)
    return lambda p: p @ R.T + off


def synthetic_capture(club=None, rate: float = 500.0, noise_mm: float = 0.5, seed: int = 0,
                      address_time: float = 1.4, gaps=None, swap=None, ball_markers: bool = True,
                      lab=None, strike: float = 0.0, noise_bound_mm: float = 1.0) -> SyntheticCapture:
    """Make a synthetic capture of a full robot swing (see the module docstring).

    ``ball_markers`` adds a static BALL marker (the ball's centre) and a TARGET marker 1.5 m down the
    target line; ``lab`` (from ``lab_frame``) expresses the captured markers in a lab frame;
    ``strike`` (e.g. 0.3) makes the head markers lose that fraction of their speed at impact, as a
    struck ball takes it (positions stay continuous; the grip and the simulated club do not see it).
    """
    club = club or get_club()
    robot = SwingRobot(club, PendulumDrive(), full_swing=True, address_time=address_time, follow_through=0.15,
                       name="synthetic")
    motion = Waggle(robot, t0=robot.t_start + 0.1)  # a slow waggle (~1.4 Hz), then a 0.6 s pause
    result = simulate(club, motion, dt=1e-3, full_history=True)
    t = robot.t_start + np.arange(int(np.floor((robot.t_end - robot.t_start) * rate)) + 1) / rate
    kin = motion.kinematics(t)
    grip = kin.position[:, None, :] + np.einsum("nij,kj->nki", kin.R, triad_in_C())
    head = np.stack([_head_marker(result, t, p) for p in HEAD_MARKERS_H], axis=1)
    if strike:
        t_imp = find_impact(result)["time_s"]
        i = int(np.searchsorted(t, t_imp))
        head[i:] = head[i - 1] + (1.0 - strike) * (head[i:] - head[i - 1])
    truth = MarkerSet(t - t[0], np.concatenate([grip, head], axis=1), GRIP + HEAD, "<synthetic truth>")
    rng = np.random.default_rng(seed)
    n, k = truth.xyz.shape[:2]
    sos = butter(4, [5.0, min(250.0, 0.45 * rate)], btype="band", fs=rate, output="sos")
    noise = sosfiltfilt(sos, rng.standard_normal((n, k, 3)), axis=0)
    noise *= 1e-3 * noise_mm / noise.std()
    noise = np.clip(noise, -1e-3 * noise_bound_mm, 1e-3 * noise_bound_mm)
    xyz = truth.xyz + noise
    t_top = int(round((0.0 - robot.t_start) * rate))
    gaps = gaps if gaps is not None else [("GRIP2", t_top - 120, 10), ("HEAD3", t_top + 40, 12), ("HEAD1", 300, 8)]
    gap_frames = []
    for name, first, length in gaps:
        j = truth.labels.index(name)
        xyz[first: first + length, j] = np.nan
        gap_frames.append((name, first, first + length - 1))
    swap = swap if swap is not None else ("GRIP1", "GRIP3", t_top - 300, 20)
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
    if lab is not None:
        xyz = lab(xyz)
    captured = MarkerSet(truth.t.copy(), xyz, labels, "<synthetic capture>")
    return SyntheticCapture(captured, truth, motion, result, gap_frames, (swap[0], swap[1], s0, s1 - 1))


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
