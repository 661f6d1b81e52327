"""Robot profiles: time to calibrate a profile for a club, and to generate and simulate 1,000 noisy repeats.

    python benchmarks/bench_robot.py [--n 1000]
"""

import argparse
import time

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.robots.profile import calibrate, list_profiles, load_profile
from golf_env.simulate import simulate_batch


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1000)
    args = ap.parse_args()
    club = get_club()
    calibrate(load_profile("iron-byron"), get_club("driver-L"), use_cache=False)  # warm-up (numba)
    print(f"calibration for {club.name} (fresh, no cache):")
    for name in list_profiles():
        prof = load_profile(name)
        t0 = time.perf_counter()
        cal = calibrate(prof, club, use_cache=False)
        dt = time.perf_counter() - t0
        print(f"  {name:<15} {dt:6.2f} s  ({cal.iterations} rounds)  {cal.club_speed_mps:.3f} / {cal.target_speed_mps:.3f}"
              f" m/s, strike {cal.strike_offset_m * 1e3:.2f} mm off centre")
    prof = load_profile("tour-average")
    prof.calibrate(club)
    t0 = time.perf_counter()
    batch = prof.sample(args.n, seed=0, club=club)
    t_gen = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = simulate_batch(club, batch)
    t_sim = time.perf_counter() - t0
    t0 = time.perf_counter()
    reps = res.impacts()
    t_imp = time.perf_counter() - t0
    speed = np.array([r["club_speed_mps"] for r in reps if r.impact])
    print(f"{args.n} noisy repeats of tour-average: generate {t_gen * 1e3:.1f} ms, simulate {t_sim:.2f} s "
          f"({args.n / t_sim:.0f} swings/s), impact reports {t_imp:.2f} s")
    print(f"  club speed {speed.mean():.3f} +- {speed.std(ddof=1):.3f} m/s "
          f"({100 * speed.std(ddof=1) / speed.mean():.2f} % vs the profile's {prof.repeatability.speed_sd_pct} %)")


if __name__ == "__main__":
    main()
