"""Wall time of one swing with its impact report after warm-up, on one core (DESIGN section 8).

    python benchmarks/bench_single_swing.py [--repeats 300]

Prints the median and 10th/90th percentiles of: the default club on the default downswing
(``simulate`` + ``find_impact``, and each part), the same swing read from a 281-row grip CSV
(poses only, 1 ms rows, quintic and rotation splines), and one ``ClubPhysics`` step (B = 1) of one RK4
step and of a 10 ms control interval, each with a face-centre read, from the packed club frames an
environment produces (and, for comparison, from a FrameKinematics, which the step packs); then the
first-order head's swing beside the exact one's, the anchor (their ratio).
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from golf_env.club.catalog import get_club
from golf_env.dynamics import ClubModel, ClubPhysics, ModelOptions, n_steps, stage_times
from golf_env.dynamics.drive import pack_frames
from golf_env.dynamics.model import HEAD_MODELS
from golf_env.impact import find_impact
from golf_env.motion import DefaultSwing, SampledGripMotion, write_grip_csv
from golf_env.simulate import DEFAULT_DT, simulate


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
    ap.add_argument("--repeats", type=int, default=300)
    args = ap.parse_args()
    import numba

    numba.set_num_threads(1)
    model = ClubModel.build(get_club())
    motion = DefaultSwing(model.club)
    result = simulate(model=model, motion=motion)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "grip.csv"
        write_grip_csv(path, motion.sample(0.001), derivatives=False)
        rows = sum(1 for _ in open(path)) - 1
        csv_motion = SampledGripMotion.from_csv(path)
    N = n_steps(motion.duration, DEFAULT_DT, motion.name)
    kin = motion.kinematics(stage_times(motion.t_start, N, DEFAULT_DT)).map(lambda a: a[None])
    phys = ClubPhysics(model, 1, DEFAULT_DT)
    phys.reset(kin)

    frames = pack_frames(kin)

    def physics_step(k, packed):
        def run():
            if phys.node[0] + k > N:
                phys.reset(kin)
            s = 2 * int(phys.node[0])
            part = frames[s: s + 2 * k + 1] if packed else kin.select((slice(None), slice(s, s + 2 * k + 1)))
            phys.step(part)
            return phys.face_center()
        return run

    rows_out = [
        ("simulate() + find_impact()", lambda: find_impact(simulate(model=model, motion=motion)), "ms"),
        ("  simulate() (motion sampling + RK4)", lambda: simulate(model=model, motion=motion), "ms"),
        ("  find_impact() on its result", lambda: find_impact(result), "ms"),
        (f"grip CSV ({rows} rows) + find_impact()", lambda: find_impact(simulate(model=model, motion=csv_motion)), "ms"),
        ("ClubPhysics.step, 1 step + face read", physics_step(1, True), "us"),
        ("ClubPhysics.step, 10 steps + face read", physics_step(10, True), "us"),
        ("  the same from FrameKinematics (packs)", physics_step(10, False), "us"),
    ]
    print(f"default club {model.club.name}, {model.n_modes} modes, dt = {DEFAULT_DT * 1e3:g} ms, {N} steps "
          f"({motion.duration * 1e3:.0f} ms of swing; simulate stops {len(result.t) - 1} steps in, after the strike), "
          f"{args.repeats} repeats after warm-up, one thread")
    first = ClubModel.build(model.club, ModelOptions(**HEAD_MODELS["first-order"]))
    rows_out.append(("first-order head: simulate + find_impact",
                     lambda: find_impact(simulate(model=first, motion=motion)), "ms"))
    medians = {}
    for name, fn, unit in rows_out:
        med, lo, hi = timeit(fn, args.repeats) * (1e3 if unit == "us" else 1.0)
        medians[name] = med
        print(f"  {name:<42} median {med:7.3f} {unit}   (p10 {lo:7.3f}, p90 {hi:7.3f})")
    print(f"exact / first-order head, one swing with its report: "
          f"{medians[rows_out[0][0]] / medians[rows_out[-1][0]]:.2f}x the time")


if __name__ == "__main__":
    main()
