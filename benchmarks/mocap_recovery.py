"""How well the mocap pipeline recovers a known grip motion from a synthetic capture (a study, not a test).

    python benchmarks/mocap_recovery.py [--noise-mm 0.7] [--f-hi 30] [--seed 0]

Calibrates the club from a synthetic static trial, cleans the synthetic swing capture (swap, gaps,
velocity-dependent filter, waggle trim), rebuilds the club frame, and compares (a) the recovered
grip motion with the known one (butt RMS, orientation RMS) and (b) the simulated impact on the
recovered motion with the simulated impact on the known motion over the same time span.
"""

import argparse

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.impact import find_impact
from golf_env.motion import SampledGripMotion, TranslatedGripMotion
from golf_env.motion.mocap.cleaning import fix_swaps, patch_gaps, trim_waggle, velocity_filter
from golf_env.motion.mocap.club_frame import calibrate_club_markers, club_frames
from golf_env.motion.mocap.synthetic import GRIP, HEAD, synthetic_calibration_trial, synthetic_capture
from golf_env.simulate import simulate

KEYS = ["club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "loft_change_deg", "attack_angle_deg",
        "club_path_deg", "grip_speed_mps", "grip_angular_speed_radps"]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--noise-mm", type=float, default=0.7)
    ap.add_argument("--f-hi", type=float, default=30.0)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    club = get_club()
    cal = calibrate_club_markers(synthetic_calibration_trial(club, noise_mm=args.noise_mm), club, GRIP, HEAD)
    cap = synthetic_capture(club, noise_mm=args.noise_mm, seed=args.seed)
    ms, n_swap = fix_swaps(cap.captured, GRIP)
    ms, gaps = patch_gaps(ms)
    ms = velocity_filter(ms, GRIP, f_hi=args.f_hi)
    ms, a, b = trim_waggle(ms, GRIP)
    butt, R, _ = club_frames(ms, cal)
    t = ms.t + cap.motion.t_start  # capture time 0 is the motion's start
    known = cap.motion.kinematics(t)
    e = np.linalg.norm(butt - known.position, axis=1)
    dR = np.einsum("nji,njk->nik", known.R, R)
    ang = np.degrees(np.arccos(np.clip((np.trace(dR, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    print(f"noise {args.noise_mm} mm, f_hi {args.f_hi} Hz: {n_swap} swapped frames fixed, {len(gaps)} gaps patched, "
          f"trimmed to frames {a}-{b}")
    print(f"grip motion: butt RMS {1e3 * np.sqrt(np.mean(e**2)):.2f} mm (max {1e3 * e.max():.1f}), "
          f"orientation RMS {np.sqrt(np.mean(ang**2)):.3f} deg (max {ang.max():.2f})")
    window = TranslatedGripMotion(cap.motion)
    window.t_start, window.t_end = float(t[0]), float(t[-1])
    ref = find_impact(simulate(club, window))
    rec = find_impact(simulate(club, SampledGripMotion(t, butt, R, source="recovered")))
    for k in KEYS:
        print(f"  {k:<26} known {ref[k]:9.4f}   recovered {rec[k]:9.4f}   diff {rec[k] - ref[k]:+.4f}")


if __name__ == "__main__":
    main()
