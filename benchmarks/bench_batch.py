"""Batch throughput: 1,000 jittered swings of the default club with their impact reports.

    python benchmarks/bench_batch.py [--n 1000] [--repeats 5] [--inertia first-order]

The batch is the default downswing with robot-like jitter (speed +-1 %, timing +-2 ms, set-up
+-3 mm) as one ``MotionBatch``, simulated with ``keep="report"`` (each member stops after its
strike and keeps only what its report needs) and reported by ``impact_table`` (compiled, no Python
loop over members). Prints swings/s on one thread and on every numba thread, and the parts.
"""

import argparse
import time

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ModelOptions
from golf_env.dynamics.model import DEFAULT_HEAD, HEAD_MODELS
from golf_env.impact import impact_table
from golf_env.motion import DefaultSwing, MotionBatch
from golf_env.simulate import simulate_batch


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--inertia", choices=list(HEAD_MODELS), default=DEFAULT_HEAD,
                    help="the model's head (golf-env simulate --inertia)")
    args = ap.parse_args()
    import numba

    model = ClubModel.build(get_club(), ModelOptions(**HEAD_MODELS[args.inertia]))
    rng = np.random.default_rng(0)
    n = args.n
    batch = MotionBatch(DefaultSwing(model.club), speed_scale=1 + 0.01 * rng.standard_normal(n),
                        time_shift=0.002 * rng.standard_normal(n), offset=0.003 * rng.standard_normal((n, 3)))
    impact_table(simulate_batch(model=model, motions=batch.subset(np.arange(80)), keep="report"))  # warm-up
    all_threads = numba.config.NUMBA_NUM_THREADS
    print(f"{n} jittered default swings, driver-S, {model.n_modes} modes, dt = 1 ms, median of {args.repeats}")
    for threads in (1, all_threads):
        numba.set_num_threads(threads)
        t_sim, t_rep = [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            res = simulate_batch(model=model, motions=batch, keep="report")
            t1 = time.perf_counter()
            table = impact_table(res)
            t2 = time.perf_counter()
            t_sim.append(t1 - t0)
            t_rep.append(t2 - t1)
        sim, rep = float(np.median(t_sim)), float(np.median(t_rep))
        print(f"  {threads} thread{'s' if threads > 1 else ' '}: {n / (sim + rep):7.0f} swings/s with reports   "
              f"(simulate {sim * 1e3:6.1f} ms, reports {rep * 1e3:5.1f} ms)")
    speed = table.metrics["club_speed_mps"][table.impact]
    print(f"  club speed {speed.mean():.2f} +- {speed.std():.2f} m/s over {speed.size} impacts")


if __name__ == "__main__":
    main()
