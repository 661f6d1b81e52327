"""Robot profiles: time to calibrate each profile for a club (fresh, no cache), and to generate,
simulate and report 1,000 noisy repeats of one.

    python benchmarks/bench_robot.py [--n 1000] [--repeats 5]
"""

import argparse
import time

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.impact import impact_table
from golf_env.robots import calibrate, list_profiles, load_profile
from golf_env.simulate import simulate_batch


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    club = get_club()
    calibrate(load_profile("iron-byron"), get_club("driver-L"), use_cache=False)  # warm-up (numba)
    calibrate(load_profile("golflabs-draw"), get_club("driver-L"), use_cache=False)
    print(f"calibration for {club.name} (fresh, no cache; median of {args.repeats}, one core):")
    for name in list_profiles():
        prof = load_profile(name)
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            cal = calibrate(prof, club, use_cache=False)
            times.append(time.perf_counter() - t0)
        print(f"  {name:<15} {np.median(times) * 1e3:6.1f} ms  ({cal.iterations} rounds, {prof.style})  "
              f"{cal.club_speed_mps:.3f} / {cal.target_speed_mps:.3f} m/s, strike {cal.strike_offset_m * 1e3:.2f} mm "
              "off centre")
    prof = load_profile("tour-average")
    prof.sample(8, seed=0, club=club)
    t0 = time.perf_counter()
    batch = prof.sample(args.n, seed=0, club=club)
    t_gen = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = simulate_batch(club, batch, keep="report")
    t_sim = time.perf_counter() - t0
    t0 = time.perf_counter()
    table = impact_table(res)
    t_imp = time.perf_counter() - t0
    speed = table.metrics["club_speed_mps"][table.impact]
    print(f"{args.n} noisy repeats of tour-average: generate {t_gen * 1e3:.1f} ms, simulate {t_sim * 1e3:.0f} ms "
          f"({args.n / t_sim:.0f} swings/s), impact reports {t_imp * 1e3:.0f} ms")
    print(f"  club speed {speed.mean():.3f} +- {speed.std(ddof=1):.3f} m/s "
          f"({100 * speed.std(ddof=1) / speed.mean():.2f} % vs the profile's {prof.repeatability.speed_sd_pct} %)")


if __name__ == "__main__":
    main()
