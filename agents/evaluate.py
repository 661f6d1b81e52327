"""Run a saved policy on its environment and set its strikes beside the scripted robot profile's swing
of the same club (the profile the environment's robot comes from).

    python agents/evaluate.py runs/ppo [--episodes 20]

Reads MODEL_DIR/model.zip and MODEL_DIR/hyperparams.json (written by agents/train.py: algorithm, env
id, env kwargs); prints the policy's impact metrics (mean +- sd over the episodes that struck, and
how many failed, by reason) next to the profile's, and the club speed as a share of the profile's.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

KEYS = ("club_speed_mps", "face_angle_deg", "club_path_deg", "attack_angle_deg", "dynamic_loft_deg",
        "impact_toe_offset_m", "impact_high_offset_m", "hand_speed_mps", "downswing_time_s")


def load(model_dir: Path):
    from golf_env.envs.rollout import load_policy

    meta = json.loads((model_dir / "hyperparams.json").read_text())
    return load_policy(model_dir / "model.zip", meta["env"], meta["algo"]), meta


def run_policy(model, env_id: str, env_kwargs: dict, episodes: int, seed: int = 1000):
    """The policy's episodes (seeds seed, seed + 1, ...) measured by golf_env.envs.rollout, the robot
    test's policy source: (the environment, the strikes' metrics, failures counted by reason)."""
    import gymnasium as gym

    from golf_env.envs.rollout import policy_strikes
    from golf_env.impact import METRICS

    kwargs = dict(env_kwargs)
    club = kwargs.pop("club", "driver-S")
    tab = policy_strikes(model, env_id, club, seeds=range(seed, seed + episodes), env_kwargs=kwargs)
    strikes = [{k: float(tab.metrics[k][i]) for k in METRICS} for i in np.nonzero(tab.impact)[0]]
    failures = {}
    for miss in tab.misses.values():
        failures[miss.reason] = failures.get(miss.reason, 0) + 1
    return gym.make(env_id, club=club, **kwargs), strikes, failures


def scripted(env):
    """The impact report of the environment's robot profile swinging the same club (golf_env.simulate)."""
    from golf_env.impact import find_impact
    from golf_env.simulate import simulate

    u = env.unwrapped
    return find_impact(simulate(u.club, u.robot))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model_dir", type=Path)
    ap.add_argument("--episodes", type=int, default=20)
    args = ap.parse_args(argv)
    model, meta = load(args.model_dir)
    env, strikes, failures = run_policy(model, meta["env"], meta.get("env_kwargs", {}), args.episodes)
    ref = scripted(env)
    prof = env.unwrapped.robot.name
    print(f"{meta['algo']} policy on {meta['env']}: {len(strikes)} of {args.episodes} episodes struck the ball"
          + (f"; failures {failures}" if failures else ""))
    print(f"{'at impact':<24} {'policy':>18} {'scripted ' + prof:>20}")
    for k in KEYS:
        v = np.array([s[k] for s in strikes])
        pol = f"{v.mean():9.3f} +- {v.std():6.3f}" if v.size else "n/a"
        print(f"{k:<24} {pol:>18} {ref[k]:20.3f}")
    if strikes:
        share = np.mean([s["club_speed_mps"] for s in strikes]) / ref["club_speed_mps"]
        print(f"club speed: {100 * share:.1f} % of the scripted profile's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
