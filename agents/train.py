"""Train a stable-baselines3 agent on a golf_env environment (rl-zoo style: the hyper-parameters come
from agents/hyperparams/ALGO.yml, keyed by the env id).

    python agents/train.py --algo ppo --env golf_env/RobotSwing-v4 --steps 200000 --out runs/ppo

Writes into --out (atomically, like every golf-env result): model.zip, monitor.csv (one row per
episode: return, length, wall time), learning_curve.png, and hyperparams.json (what was used). The
environments are stepped as one batch (gym.make_vec -> golf_env.envs.sb3.Sb3VecEnv). Needs
pip install 'golf_env[rl]'.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ALGOS = ("ppo", "sac", "td3")


def hyperparams(algo: str, env_id: str, path: Path | None = None) -> dict:
    from golf_env.errors import ConfigError
    from golf_env.files import read_yaml

    path = path or HERE / "hyperparams" / f"{algo}.yml"
    table = read_yaml(path, "hyper-parameters")
    if env_id not in table:
        raise ConfigError(f"has no entry for {env_id!r} (entries: {', '.join(table)})", str(path), env_id)
    return dict(table[env_id])


def build(algo: str, env_id: str, hp: dict, seed: int, out: Path, env_kwargs: dict):
    import gymnasium as gym
    import torch.nn as nn
    from stable_baselines3 import PPO, SAC, TD3
    from stable_baselines3.common.vec_env import VecMonitor

    import golf_env  # noqa: F401  (registers the environments)
    from golf_env.envs.sb3 import Sb3VecEnv

    hp = dict(hp)
    n_envs = int(hp.pop("n_envs", 8))
    hp.pop("n_timesteps", None)
    policy = hp.pop("policy", "MlpPolicy")
    if isinstance(hp.get("policy_kwargs"), str):  # the zoo's convention: a Python expression
        hp["policy_kwargs"] = eval(hp["policy_kwargs"], {"__builtins__": {}}, {"dict": dict, "nn": nn})  # noqa: S307
    vec = gym.make_vec(env_id, num_envs=n_envs, autoreset_mode=gym.vector.AutoresetMode.SAME_STEP, **env_kwargs)
    venv = VecMonitor(Sb3VecEnv(vec), str(out / "monitor.csv"))
    venv.seed(seed)
    cls = {"ppo": PPO, "sac": SAC, "td3": TD3}[algo]
    return cls(policy, venv, seed=seed, verbose=0, device="cpu", **hp), n_envs


def progress_callback(total: int):
    from stable_baselines3.common.callbacks import BaseCallback

    class Bar(BaseCallback):
        def __init__(self):
            super().__init__()
            self.t0 = time.perf_counter()
            self.last = -1.0

        def _on_step(self) -> bool:
            now = time.perf_counter()
            if now - self.last >= 1.0 or self.num_timesteps >= total:
                self.last = now
                f = min(1.0, self.num_timesteps / total)
                ep = [e["r"] for e in self.model.ep_info_buffer]
                ret = f"  mean return {np.mean(ep):7.3f}" if ep else ""
                sys.stderr.write(f"\r[{'#' * int(30 * f):<30}] {self.num_timesteps}/{total} steps "
                                 f"{now - self.t0:6.0f} s{ret}")
                sys.stderr.flush()
            return True

        def _on_training_end(self) -> None:
            sys.stderr.write("\n")

    return Bar()


def learning_curve(monitor: Path, png: Path, title: str) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import warnings

    with warnings.catch_warnings():  # a run too short to finish an episode has no rows
        warnings.simplefilter("ignore", UserWarning)
        rows = np.loadtxt(monitor, delimiter=",", skiprows=2, ndmin=2).reshape(-1, 3)
    r, length = rows[:, 0], rows[:, 1]
    steps = np.cumsum(length)
    w = max(1, len(r) // 50)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    ax.plot(steps, r, ".", ms=2, alpha=0.3, label="episodes")
    if len(r):
        ax.plot(steps[w - 1:], np.convolve(r, np.ones(w) / w, mode="valid"), lw=2, label=f"mean of {w}")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("episode return")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(png, dpi=110)
    plt.close(fig)
    final = float(np.mean(r[-max(1, len(r) // 10):])) if len(r) else None
    return {"episodes": int(len(r)), "final_mean_return": final}


def main(argv=None) -> int:
    from golf_env.envs.rollout import env_settings
    from golf_env.files import ResultFolder

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--algo", choices=ALGOS, default="ppo")
    ap.add_argument("--env", default="golf_env/RobotSwing-v4")
    ap.add_argument("--steps", type=int, default=None, help="environment steps (default: the file's n_timesteps)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--hyperparams", type=Path, default=None, help="a zoo-format YAML (default agents/hyperparams/ALGO.yml)")
    ap.add_argument("--env-kwargs", default="{}", help="JSON keyword arguments of the environment")
    ap.add_argument("--init", default=None, metavar="MODEL.zip",
                    help="start from this model's weights (read as data: golf_env.envs.rollout.load_policy), "
                         "trained on the same environment (its own keywords, recorded beside it, are checked; "
                         "--env-kwargs may change the reward's); the optimiser starts afresh")
    ap.add_argument("--out", default="runs/train")
    ap.add_argument("--overwrite", action="store_true")
    args = ap.parse_args(argv)
    hp = hyperparams(args.algo, args.env, args.hyperparams)
    steps = int(args.steps if args.steps is not None else float(hp.get("n_timesteps", 1e5)))
    env_kwargs = json.loads(args.env_kwargs)
    start, init = {}, None
    if args.init:  # the same environment; its reward's keywords may differ (fine-tuning a reward)
        from golf_env.envs.rollout import load_policy, policy_config
        from golf_env.files import read_json

        cfg = policy_config(args.init)
        rec = read_json(cfg, "a policy's config (agents/train.py's hyperparams.json)") if cfg else {}
        trained = rec.get("env_kwargs", {}) if isinstance(rec, dict) else {}
        init = load_policy(args.init, args.env, env_kwargs=trained)  # checked before any work
        start = {"init": str(args.init), "init_env_kwargs": trained}
    with ResultFolder(args.out, args.overwrite) as out:
        model, n_envs = build(args.algo, args.env, hp, args.seed, out, env_kwargs)
        if init is not None:
            model.policy.load_state_dict(init.state_dict())
        t0 = time.perf_counter()
        model.learn(total_timesteps=steps, callback=progress_callback(steps))
        wall = time.perf_counter() - t0
        model.save(out / "model.zip")
        model.get_env().close()
        curve = learning_curve(out / "monitor.csv", out / "learning_curve.png", f"{args.algo.upper()} on {args.env}")
        (out / "hyperparams.json").write_text(json.dumps({"algo": args.algo, "env": args.env, "steps": steps,
                                                          "seed": args.seed, "env_kwargs": env_kwargs,
                                                          "env_settings": env_settings(args.env, env_kwargs),
                                                          "hyperparams": hp, "wall_s": wall, **start, **curve},
                                                         indent=2) + "\n")
    print(f"{args.algo} on {args.env}: {steps} steps ({n_envs} envs) in {wall:.0f} s, {curve['episodes']} episodes, "
          "final mean return " + (f"{curve['final_mean_return']:.3f}" if curve["episodes"] else "n/a (none finished)"))
    print(f"wrote {args.out}/model.zip, monitor.csv, learning_curve.png, hyperparams.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
