"""Fuzz RobotSwing's action space: random and adversarial episodes through the native vector env, counting
how each ended (issue 25, point 4: no "diverged" episode inside the action space).

    python benchmarks/fuzz_robot_swing.py [--episodes 10000] [--envs 1024] [--id golf_env/RobotSwing-v4]
        [--kwargs '{"sim_dt": 1e-3}']

Policies, in turn per batch: uniform random actions each step; a random constant action per episode
(the corners of the action cube among them); bang-bang (a random corner held 5-50 steps at a time).
Prints the count of each ending, and the largest bending strain reached by members that diverged.
"""

import argparse
import time
from collections import Counter

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--episodes", type=int, default=10000)
    ap.add_argument("--envs", type=int, default=1024)
    ap.add_argument("--id", default="golf_env/RobotSwing-v4")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--kwargs", default="{}", help="the environment's keyword arguments, as JSON")
    args = ap.parse_args()
    import json

    import gymnasium as gym

    import golf_env  # noqa: F401  (registers the environments)

    env = gym.make_vec(args.id, num_envs=args.envs, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP,
                       **json.loads(args.kwargs))
    n = args.envs
    rng = np.random.default_rng(args.seed)
    ends = Counter()
    kinds = ("random", "constant", "bang-bang")
    episodes, batch = 0, 0
    t0 = time.perf_counter()
    env.reset(seed=args.seed)
    kind = np.array([kinds[(i + batch) % 3] for i in range(n)])
    const = rng.choice([-1.0, 1.0], (n, 3)) * np.where(rng.random((n, 1)) < 0.5, 1.0, rng.random((n, 3)))
    hold = rng.integers(5, 50, n)
    corner = rng.choice([-1.0, 1.0], (n, 3))
    steps = 0
    while episodes < args.episodes:
        a = rng.uniform(-1, 1, (n, 3))
        a = np.where((kind == "constant")[:, None], const, a)
        switch = (steps % hold) == 0
        corner = np.where(switch[:, None], rng.choice([-1.0, 1.0], (n, 3)), corner)
        a = np.where((kind == "bang-bang")[:, None], corner, a)
        _, _, term, trunc, info = env.step(a.astype(np.float32))
        steps += 1
        done = term | trunc
        if np.any(done):
            fin = info["final_info"]
            for i in np.nonzero(done)[0]:
                why = fin["failure"][i] if fin.get("_failure", np.zeros(n, bool))[i] else (
                    "strike" if fin.get("_impact", np.zeros(n, bool))[i] else ("truncated" if trunc[i] else "?"))
                ends[(str(kind[i]), str(why))] += 1
                episodes += 1
                # the member's next episode: a new policy draw
                kind[i] = kinds[rng.integers(3)]
                const[i] = rng.choice([-1.0, 1.0], 3) * (1.0 if rng.random() < 0.5 else rng.random(3))
                hold[i] = rng.integers(5, 50)
    dt = time.perf_counter() - t0
    print(f"{args.id} {args.kwargs}: {episodes} episodes ({n} members, {steps} vector steps, {dt:.0f} s)")
    for k in kinds:
        row = {why: c for (kk, why), c in sorted(ends.items()) if kk == k}
        print(f"  {k:<10} " + ", ".join(f"{why} {c}" for why, c in row.items()))
    total = Counter()
    for (_, why), c in ends.items():
        total[why] += c
    print("  all        " + ", ".join(f"{why} {c}" for why, c in sorted(total.items())))
    print(f"  diverged: {total['diverged']} of {episodes}")
    env.close()


if __name__ == "__main__":
    main()
