"""Environment throughput: golf_env/RobotSwing-v4 steps per second, one env and vectorised (one batch
of N robots and clubs), and the share of a PPO training run spent in the environment.

    python benchmarks/bench_env.py [--steps 2000] [--ppo-steps 32768] [--head-model exact first-order]

Anchors measured in the same run: Gymnasium's Pendulum-v1 through gym.make, and 256 of them in a
SyncVectorEnv; each line prints its ratio to them (the issue's targets: a single env at least
Pendulum's rate, 1,024 vectorised members at least 300k steps/s).

Each env step is one 2 ms control interval: the robot's joints (RK4 at the club's half step), the rig's
forward kinematics at the club's 3 stage times, one exponential-RK4 step of the flexible club (v4), the observation, the
reward; episodes end at the strike and are reset (the vector env's NEXT_STEP autoreset; SAME_STEP for PPO).
"""

import argparse
import time

import gymnasium as gym
import numpy as np

import golf_env  # noqa: F401
from golf_env.dynamics.model import DEFAULT_HEAD, HEAD_MODELS

ID = "golf_env/RobotSwing-v4"
ACTION = np.array([0.2, 0.3, 0.0], dtype=np.float32)  # a swing that strikes the ball


#: timed blocks per measure; each line prints their median (this VM's rates drift by tens of per cent from one
#: second to the next, so a single block misleads)
BLOCKS = 5


def _median_rate(block, per_block: int) -> float:
    """Median over ``BLOCKS`` calls of ``block()`` (each doing ``per_block`` steps) of the steps/s."""
    rates = []
    for _ in range(BLOCKS):
        t0 = time.perf_counter()
        block()
        rates.append(per_block / (time.perf_counter() - t0))
    return float(np.median(rates))


def _stepped(env, action, steps: int, warm: int = 0) -> float:
    """Steps/s of ``env`` stepped with ``action`` (reset when an episode ends), after ``warm`` steps."""
    env.reset(seed=0)
    for _ in range(warm):
        env.step(action)
    env.reset(seed=0)

    def block():
        for _ in range(steps):
            _, _, term, trunc, _ = env.step(action)
            if term or trunc:
                env.reset()

    return _median_rate(block, steps)


def single(steps: int, head: str, made: bool = False) -> float:
    """Steps/s of one env (``made``: through gym.make's wrappers, as a user steps it)."""
    env = gym.make(ID, head_model=head)
    return _stepped(env if made else env.unwrapped, ACTION, steps, warm=50)


def pendulum(steps: int) -> float:
    """The anchor: Gymnasium's Pendulum-v1 through gym.make, steps/s (a fixed action, reset when done)."""
    return _stepped(gym.make("Pendulum-v1"), np.array([0.5], dtype=np.float32), steps)


def _vector_rate(env, a, n: int, steps: int) -> float:
    def block():
        for _ in range(steps):
            env.step(a)

    return _median_rate(block, n * steps)


def pendulum_sync(n: int, steps: int) -> float:
    """The vector anchor: n Pendulum-v1 in a SyncVectorEnv, member steps/s."""
    env = gym.vector.SyncVectorEnv([lambda: gym.make("Pendulum-v1") for _ in range(n)])
    env.reset(seed=0)
    return _vector_rate(env, np.full((n, 1), 0.5, dtype=np.float32), n, steps)


def vector(n: int, steps: int, head: str) -> float:
    """Member steps/s of the native vector env of n members (NEXT_STEP autoreset, every member striking and
    resetting in turn)."""
    env = gym.make_vec(ID, num_envs=n, head_model=head)
    env.reset(seed=0)
    a = np.tile(ACTION, (n, 1))
    for _ in range(5):
        env.step(a)
    return _vector_rate(env, a, n, steps)


def ppo_share(total: int, head: str) -> tuple:
    from stable_baselines3 import PPO

    from golf_env.envs.sb3 import Sb3VecEnv

    class Timed(Sb3VecEnv):
        spent = 0.0

        def step_wait(self):
            t0 = time.perf_counter()
            out = super().step_wait()
            Timed.spent += time.perf_counter() - t0
            return out

    venv = Timed(gym.make_vec(ID, num_envs=32, head_model=head, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP))
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=1024, n_epochs=10, seed=0, verbose=0, device="cpu")
    t0 = time.perf_counter()
    model.learn(total_timesteps=total)
    wall = time.perf_counter() - t0
    return wall, Timed.spent / wall, total / wall


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--ppo-steps", type=int, default=32768, help="0 skips the PPO run")
    ap.add_argument("--head-model", nargs="+", default=[DEFAULT_HEAD], choices=list(HEAD_MODELS),
                    help="the club model's head (the env's head_model); several are measured interleaved")
    args = ap.parse_args()
    import numba

    print(f"{ID}: 2 ms control steps, driver-S on iron-byron's robot, numba threads {numba.get_num_threads()}")
    pend = pendulum(4 * args.steps)
    pend_vec = pendulum_sync(256, max(20, args.steps // 64))  # (each line: the median of BLOCKS timed blocks)
    print(f"  anchors: Pendulum-v1 through gym.make {pend:9.0f} steps/s; 256 of them in a SyncVectorEnv "
          f"{pend_vec:9.0f} steps/s")
    for label, fn, ref, name in [("single env, unwrapped:     ", lambda h: single(args.steps, h), pend, "Pendulum"),
                                 ("single env, via gym.make:  ", lambda h: single(args.steps, h, made=True), pend,
                                  "Pendulum")] + [
            (f"vector, {n:5d} envs:         ", lambda h, n=n: vector(n, max(50, args.steps * 16 // n), h), pend_vec,
             "256 Pendulums") for n in (64, 256, 1024)]:
        rates = {h: fn(h) for h in args.head_model}
        print(f"  {label} " + "   ".join(f"{r:9.0f} steps/s ({h}, {r / ref:5.2f}x {name})" for h, r in rates.items()))
    for h in args.head_model if args.ppo_steps else ():
        wall, share, rate = ppo_share(args.ppo_steps, h)
        print(f"  PPO (32 envs, n_steps 128, 10 epochs, {h}): {args.ppo_steps} steps in {wall:.1f} s ({rate:.0f} steps/s), "
              f"{100 * share:.0f} % of it in the environment")


if __name__ == "__main__":
    main()
