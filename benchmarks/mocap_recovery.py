"""How well the mocap pipeline recovers a known grip motion from synthetic captures (a study, not a test).

    python benchmarks/mocap_recovery.py [--seeds 10] [--noise-mm 0.5] [--bound-mm 1.0] [--f-hi 20]
                                        [--start address|inflection]

For each seed: a synthetic capture of a known robot swing (0.1 m grip triad, head markers, swap,
gaps, noise) and a static calibration trial go through ``recover_swing``; the recovered grip
motion is compared with the known one (butt RMS, orientation RMS, grip speeds at impact), and the
flexible club simulated on the recovered motion is compared at impact with the same club simulated
on the known motion over the same time span. Prints each seed and the RMS / max over seeds.
"""

import argparse

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.impact import find_impact
from golf_env.mocap.pipeline import recover_swing
from golf_env.mocap.synthetic import GRIP, HEAD, synthetic_calibration_trial, synthetic_capture
from golf_env.simulate import simulate

KEYS = ["club_speed_mps", "dynamic_loft_deg", "face_angle_deg", "club_path_deg", "attack_angle_deg"]
SHORT = ["speed m/s", "loft deg", "face deg", "path deg", "attack deg", "grip w %", "grip v %", "butt mm",
         "orient deg"]


def recovery_errors(club, seed, noise_mm, bound_mm, f_hi, start):
    """Errors of one recovered swing: impact metrics (recovered - known), grip angular and linear
    speed at impact (%), butt RMS (mm), orientation RMS (deg)."""
    cap = synthetic_capture(club, noise_mm=noise_mm, noise_bound_mm=bound_mm, seed=seed)
    trial = synthetic_calibration_trial(club, noise_mm=noise_mm, noise_bound_mm=bound_mm)
    rec = recover_swing(cap.captured, club, GRIP, HEAD, calibration=trial, f_hi=f_hi, start=start)
    t0 = cap.motion.t_start  # capture time 0 is the known motion's start
    known = cap.known_over(rec.grip)
    ref = find_impact(simulate(club, known))
    got = find_impact(simulate(club, rec.grip))
    ti = np.array([ref["time_s"]])
    k0, k1 = known.kinematics(ti), rec.grip.kinematics(ti - t0)
    butt_rms, ang_rms = cap.pose_errors(rec.grip)
    pct = lambda a, b: 100 * (np.linalg.norm(a) / np.linalg.norm(b) - 1)  # noqa: E731
    return np.array([got[k] - ref[k] for k in KEYS] + [pct(k1.omega, k0.omega), pct(k1.velocity, k0.velocity),
                                                      1e3 * butt_rms, ang_rms])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--noise-mm", type=float, default=0.5, help="marker noise RMS (mm)")
    ap.add_argument("--bound-mm", type=float, default=1.0, help="noise bound (mm)")
    ap.add_argument("--f-hi", type=float, default=20.0, help="grip filter's top cut-off (Hz)")
    ap.add_argument("--start", default="address", choices=["address", "inflection"])
    args = ap.parse_args()
    club = get_club()
    print(f"noise {args.noise_mm} mm RMS bounded at {args.bound_mm} mm, grip f_hi {args.f_hi} Hz, start at "
          f"{args.start}; recovered - known:")
    print("seed  " + "".join(f"{s:>11}" for s in SHORT))
    free = recovery_errors(club, 0, 0.0, 1.0, args.f_hi, args.start)
    print("free  " + "".join(f"{x:11.3f}" for x in free))
    D = []
    for s in range(args.seeds):
        D.append(recovery_errors(club, s, args.noise_mm, args.bound_mm, args.f_hi, args.start))
        print(f"{s:<6}" + "".join(f"{x:11.3f}" for x in D[-1]), flush=True)
    D = np.array(D)
    print("rms   " + "".join(f"{x:11.3f}" for x in np.sqrt(np.mean(D**2, axis=0))))
    print("max   " + "".join(f"{x:11.3f}" for x in np.abs(D).max(axis=0)))


if __name__ == "__main__":
    main()
