"""Vector entry points of the environments without a batched physics (``ClubFitting-v2``,
``SwingTuning-v2``): Gymnasium's ``SyncVectorEnv`` of single environments, so ``gym.make_vec(id,
num_envs=N, autoreset_mode=...)`` and the SB3 adapter (``golf_env.envs.sb3.Sb3VecEnv``, SAME_STEP)
train them as they train ``RobotSwing``, whose vector env steps its members as one batch instead.
Each member is the registered environment (its ``max_episode_steps`` as a ``TimeLimit``)."""

from __future__ import annotations

import gymnasium as gym


def _sync(creator, num_envs: int, autoreset_mode, max_episode_steps, kwargs) -> gym.vector.SyncVectorEnv:
    def one():
        env = creator(**kwargs)
        return gym.wrappers.TimeLimit(env, max_episode_steps) if max_episode_steps else env

    return gym.vector.SyncVectorEnv([one for _ in range(int(num_envs))],
                                    autoreset_mode=gym.vector.AutoresetMode(autoreset_mode))


def club_fitting(num_envs: int = 1, autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP,
                 max_episode_steps: int | None = None, **kwargs) -> gym.vector.SyncVectorEnv:
    """``golf_env/ClubFitting-v2``'s vector entry point: ``num_envs`` ClubFitting envs (keyword
    arguments theirs), Gymnasium's autoreset (``autoreset_mode``)."""
    from golf_env.envs.club_fitting import ClubFittingEnv

    return _sync(ClubFittingEnv, num_envs, autoreset_mode, max_episode_steps, kwargs)


def swing_tuning(num_envs: int = 1, autoreset_mode=gym.vector.AutoresetMode.NEXT_STEP,
                 max_episode_steps: int | None = None, **kwargs) -> gym.vector.SyncVectorEnv:
    """``golf_env/SwingTuning-v2``'s vector entry point: ``num_envs`` SwingTuning envs (``base=`` and the
    other keyword arguments theirs), Gymnasium's autoreset (``autoreset_mode``)."""
    from golf_env.envs.swing_tuning import make

    return _sync(make, num_envs, autoreset_mode, max_episode_steps, kwargs)
