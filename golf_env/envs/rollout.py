"""A trained policy as a swing source: its episodes on a club, closed loop, measured as every swing is.

    policy = load_policy("runs/ppo/model.zip")                  # a stable-baselines3 model (PPO, SAC, ...)
    table = policy_strikes(policy, "golf_env/RobotSwing-v1", club, seeds=[1, 2, 3])

Each seed is one episode of the environment (``env_kwargs`` plus ``club``): reset with that seed
(the start state's noise is the robot's repeatability), the policy's deterministic action at every
control step, until the episode ends. The strike is the environment physics' own measurement (the
``golf_env.impact`` polish on the continuous solution) with the head's state for the ball launch;
an episode without one is a miss with its reason. The result is an ``ImpactTable``, the form every
other source's swings take in the robot test. ``stable_baselines3`` (and torch) are imported here
only, when a model is loaded.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np

from golf_env.errors import ConfigError
from golf_env.impact import METRICS, ImpactReport, ImpactTable

#: the environments whose episodes are swings of a club (a policy for ClubFitting chooses clubs)
SWING_ENVS = ("golf_env/RobotSwing-v1", "golf_env/RobotSwing-v0", "golf_env/SwingTuning-v1")
#: the stable-baselines3 algorithms a saved model may be
ALGORITHMS = ("PPO", "SAC", "TD3", "A2C", "DDPG")


def _algorithm_of(path: Path) -> str:
    """The algorithm a stable-baselines3 zip was saved by (from its policy class's module)."""
    try:
        with zipfile.ZipFile(path) as z:
            data = z.read("data").decode("utf-8", "replace")
    except (OSError, KeyError, zipfile.BadZipFile) as exc:
        raise ConfigError(f"is not a stable-baselines3 model (a .zip with 'data'): {exc}", str(path),
                          "--policy") from None
    for name in ALGORITHMS:
        if f"stable_baselines3.{name.lower()}." in data:
            return name
    if "stable_baselines3.common.policies" in data:  # ActorCriticPolicy: the on-policy algorithms
        return "PPO"
    raise ConfigError(f"names no policy of {', '.join(ALGORITHMS)}", str(path), "--policy")


def load_policy(path, algorithm: str | None = None):
    """A saved stable-baselines3 model (``model.save``'s zip), its algorithm read from the file unless
    given; errors name the file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError("no such file: expected a stable-baselines3 model zip (agents/train.py writes "
                          "model.zip)", str(path), "--policy")
    algorithm = (algorithm or _algorithm_of(path)).upper()
    try:
        import stable_baselines3 as sb3
    except ImportError as exc:
        raise ImportError(f"a trained policy needs stable-baselines3: pip install 'golf_env[rl]' ({exc})") from None
    cls = getattr(sb3, algorithm)
    try:
        return cls.load(str(path), device="cpu")
    except (ValueError, KeyError, RuntimeError, zipfile.BadZipFile) as exc:
        raise ConfigError(f"cannot be loaded as a {algorithm} model: {exc}", str(path), "--policy") from None


def check_swing_env(env_id: str) -> None:
    if env_id not in SWING_ENVS:
        raise ConfigError(f"expected a swing environment ({', '.join(SWING_ENVS)}), got {env_id!r}",
                          "command line", "--env")


def env_profile(env_id: str) -> str:
    """The robot profile a swing environment drives by default (its ``profile`` keyword's default)."""
    import inspect

    import golf_env  # noqa: F401  (registers the ids)

    check_swing_env(env_id)
    cls = gym.envs.registration.load_env_creator(gym.spec(env_id).entry_point)
    return str(inspect.signature(cls.__init__).parameters["profile"].default)


def policy_strikes(policy, env_id: str, club, seeds, env_kwargs: dict | None = None,
                   max_steps: int = 1000) -> ImpactTable:
    """The strikes of ``policy`` in ``env_id`` swinging ``club`` (a ``ClubSpec`` or name), one episode
    per seed (module docstring), as an ``ImpactTable`` with the heads' states."""
    import golf_env  # noqa: F401  (registers the ids)

    check_swing_env(env_id)
    env = gym.make(env_id, club=club, **(env_kwargs or {})).unwrapped
    want = policy.observation_space.shape
    if env.observation_space.shape != want or env.action_space.shape != policy.action_space.shape:
        raise ConfigError(f"the policy observes {want} and acts {policy.action_space.shape}; {env_id} observes "
                          f"{env.observation_space.shape} and acts {env.action_space.shape}", "command line", "--env")
    n = len(seeds)
    out = np.full((n, len(METRICS)), np.nan)
    head = None
    hit = np.zeros(n, dtype=bool)
    misses = {}
    try:
        for i, seed in enumerate(seeds):
            obs, _ = env.reset(seed=int(seed))
            info, done = {}, False
            for _ in range(max_steps):
                action, _ = policy.predict(obs, deterministic=True)
                obs, _, term, trunc, info = env.step(action)
                if term or trunc:
                    done = True
                    break
            if "impact" in info:
                hit[i] = True
                out[i] = [info["impact"][k] for k in METRICS]
                hs = env.physics.head_state[0]
                head = np.full((n, hs.size), np.nan) if head is None else head
                head[i] = hs
            else:
                reason = info.get("failure", "no strike" if done else f"no end within {max_steps} steps")
                misses[i] = ImpactReport(False, reason=f"the policy's episode ended without a strike: {reason}")
    finally:
        env.close()
    if head is None:
        head = np.full((n, env.physics.head_state.shape[1]), np.nan)
    return ImpactTable(impact=hit, metrics={k: out[:, j] for j, k in enumerate(METRICS)}, misses=misses, head=head)
