"""Batch throughput: 1,000 swings of the default club integrated together.

    python benchmarks/bench_batch.py [--n 1000] [--repeats 3]

The batch is the default downswing with robot-like jitter (speed +-1 %, timing +-2 ms, set-up
+-3 mm), evaluated as one ``MotionBatch``; the RK4 kernel runs over the batch with numba threads.
Prints swings/s for the simulation (motion sampling + integration) and the time to detect impact
and compute the reports of every member.
"""

import argparse
import time

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel
from golf_env.motion import DefaultSwing, MotionBatch
from golf_env.simulate import simulate_batch


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    import numba

    model = ClubModel.build(get_club())
    rng = np.random.default_rng(0)
    n = args.n
    batch = MotionBatch(DefaultSwing(model.club), speed_scale=1 + 0.01 * rng.standard_normal(n),
                        time_shift=0.002 * rng.standard_normal(n), offset=0.003 * rng.standard_normal((n, 3)))
    simulate_batch(model=model, motions=MotionBatch(batch.base, n=4))  # warm-up
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        res = simulate_batch(model=model, motions=batch)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    reports = res.impacts()
    t_imp = time.perf_counter() - t0
    best, med = min(times), float(np.median(times))
    speed = np.array([r["club_speed_mps"] for r in reports if r.impact])
    print(f"{n} swings, {model.n_modes} modes, {res.Y.shape[1] - 1} steps each, numba threads = {numba.get_num_threads()}")
    print(f"  simulate_batch: median {med:.3f} s -> {n / med:7.0f} swings/s   (best {best:.3f} s -> {n / best:7.0f} swings/s)")
    print(f"  impacts (all members): {t_imp:.3f} s -> {n / t_imp:7.0f} reports/s")
    print(f"  club speed {speed.mean():.2f} +- {speed.std():.2f} m/s over {speed.size} impacts")


if __name__ == "__main__":
    main()
