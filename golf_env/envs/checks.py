"""What every environment refuses (issue 26): a non-finite action, an action of the wrong shape, a
step after the episode ended (until ``reset``), reset options it does not know. Each is one clear
exception naming what was expected, never a silent zero, a numpy reshape message or a step that runs
on past the end."""

from __future__ import annotations

import gymnasium as gym
import numpy as np


def checked_action(action, shape: tuple, env_id: str) -> np.ndarray:
    """``action`` as a float array of ``shape``; ValueError naming the expected shape, or the
    non-finite entries, otherwise (the action space's bounds still clip)."""
    a = np.asarray(action, dtype=float)
    if a.shape != tuple(shape):
        raise ValueError(f"{env_id}: expected an action of shape {tuple(shape)}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))
        raise ValueError(f"{env_id}: the action has non-finite entries at {bad.tolist()} "
                         f"({a[~np.isfinite(a)].tolist()}); actions are finite numbers in [-1, 1]")
    return a


def check_options(options, known: tuple, env_id: str) -> dict:
    """``reset(options=...)`` as a dict; ValueError naming the keys the environment does not know."""
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"{env_id}: reset options must be a dict, got {type(options).__name__}")
    unknown = sorted(set(options) - set(known))
    if unknown:
        raise ValueError(f"{env_id}: unknown reset options {unknown}; this environment takes "
                         f"{list(known) if known else 'none'}")
    return options


def check_running(done: bool, env_id: str) -> None:
    """Gymnasium's ResetNeeded when the episode has ended: step again only after ``reset``."""
    if done:
        raise gym.error.ResetNeeded(f"{env_id}: the episode has ended; call reset() before step()")


def check_integrator(integrator) -> str:
    """The club integrator's name (``golf_env.dynamics.integrator.SCHEMES``), or a Gymnasium error."""
    from golf_env.dynamics.integrator import SCHEMES

    if integrator not in SCHEMES:
        raise gym.error.Error(f"integrator must be one of {list(SCHEMES)}, got {integrator!r}")
    return integrator
