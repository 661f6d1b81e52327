"""Wall time of one default swing (default club, default downswing) after warm-up, on one core.

    python benchmarks/bench_single_swing.py [--repeats 200]

Prints the median and 10th/90th percentiles of: the whole ``simulate`` call (motion sampling at
every RK4 stage + integration), the RK4 kernel alone, and ``simulate`` + impact detection.
"""

import argparse
import time

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ClubStepper
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing
from golf_env.simulate import DEFAULT_DT, _drive_grid, simulate


def timeit(fn, repeats):
    fn()  # warm-up (numba compilation, caches)
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return np.percentile(np.array(out) * 1e3, [50, 10, 90])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=200)
    args = ap.parse_args()
    model = ClubModel.build(get_club())
    motion = DefaultSwing(model.club)
    N, _, drive = _drive_grid(motion, DEFAULT_DT, model.options.gravity)
    stepper = ClubStepper(model, DEFAULT_DT)
    y0 = stepper.initial_state(drive[0])
    rows = [
        ("simulate() (motion sampling + RK4)", lambda: simulate(model=model, motion=motion)),
        ("RK4 kernel only", lambda: stepper.advance(y0, drive[None], parallel=False)),
        ("simulate() + find_impact()", lambda: find_impact(simulate(model=model, motion=motion))),
    ]
    print(f"default club {model.club.name}, {model.n_modes} modes, dt = {DEFAULT_DT * 1e3:g} ms, {N} steps "
          f"({motion.duration * 1e3:.0f} ms of swing), {args.repeats} repeats after warm-up")
    for name, fn in rows:
        med, lo, hi = timeit(fn, args.repeats)
        print(f"  {name:<38} median {med:6.3f} ms   (p10 {lo:6.3f}, p90 {hi:6.3f})")


if __name__ == "__main__":
    main()
