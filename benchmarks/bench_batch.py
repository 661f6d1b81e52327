"""Batch throughput: 1,000 jittered swings of the default club with their impact reports.

    python benchmarks/bench_batch.py [--n 1000] [--repeats 5] [--inertia exact]

The batch is the default downswing with robot-like jitter (speed +-1 %, timing +-2 ms, set-up
+-3 mm) as one ``MotionBatch``, simulated with ``keep="report"`` (each member stops after its
strike and keeps only what its report needs) and reported by ``impact_table`` (compiled, no Python
loop over members). Prints swings/s on one thread and on every numba thread, and the parts, for
each head treatment (the exact head and the first-order one, its anchor, in the same run) and their
ratio; ``--inertia`` times one only.
"""

import argparse
import time

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ModelOptions
from golf_env.dynamics.model import DEFAULT_HEAD, HEAD_MODELS
from golf_env.impact import impact_table
from golf_env.motion import DefaultSwing, MotionBatch
from golf_env.simulate import DEFAULT_DT, DEFAULT_INTEGRATOR, simulate_batch


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--inertia", choices=list(HEAD_MODELS), default=None,
                    help="time only this head (golf-env simulate --inertia); default both")
    args = ap.parse_args()
    import numba

    heads = [args.inertia] if args.inertia else [DEFAULT_HEAD] + [h for h in HEAD_MODELS if h != DEFAULT_HEAD]
    all_threads = numba.config.NUMBA_NUM_THREADS
    rate = {}
    for head in heads:
        model = ClubModel.build(get_club(), ModelOptions(**HEAD_MODELS[head]))
        rng = np.random.default_rng(0)
        n = args.n
        batch = MotionBatch(DefaultSwing(model.club), speed_scale=1 + 0.01 * rng.standard_normal(n),
                            time_shift=0.002 * rng.standard_normal(n), offset=0.003 * rng.standard_normal((n, 3)))
        impact_table(simulate_batch(model=model, motions=batch.subset(np.arange(min(80, n))), keep="report"))  # warm-up
        print(f"{n} jittered default swings, driver-S, {head} head, {model.n_modes} modes, dt = {DEFAULT_DT * 1e3:g} ms ({DEFAULT_INTEGRATOR}), "
              f"median of {args.repeats}")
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
            rate[head, threads] = n / (sim + rep)
            print(f"  {threads} thread{'s' if threads > 1 else ' '}: {rate[head, threads]:7.0f} swings/s with "
                  f"reports   (simulate {sim * 1e3:6.1f} ms, reports {rep * 1e3:5.1f} ms)")
        speed = table.metrics["club_speed_mps"][table.impact]
        print(f"  club speed {speed.mean():.2f} +- {speed.std():.2f} m/s over {speed.size} impacts")
    if len(heads) > 1:
        for threads in (1, all_threads):
            print(f"exact / first-order on {threads} thread{'s' if threads > 1 else ''}: "
                  f"{rate[heads[0], threads] / rate[heads[1], threads]:.2f}x the rate")


if __name__ == "__main__":
    main()
