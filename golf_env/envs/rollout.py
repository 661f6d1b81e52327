"""A trained policy as a swing source: its episodes on a club, closed loop, measured as every swing is.

    policy = load_policy("runs/ppo/model.zip", "golf_env/RobotSwing-v4")  # a stable-baselines3 model, as data
    table = policy_strikes(policy, "golf_env/RobotSwing-v4", club, seeds=[1, 2, 3])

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

from golf_env.envs.registration import RK4_1MS
from golf_env.errors import ConfigError
from golf_env.files import read_json
from golf_env.impact import METRICS, ImpactReport, ImpactTable

#: the environments whose episodes are swings of a club (a policy for ClubFitting chooses clubs)
SWING_ENVS = ("golf_env/RobotSwing-v4", "golf_env/RobotSwing-v3", "golf_env/RobotSwing-v2", "golf_env/RobotSwing-v1",
              "golf_env/RobotSwing-v0", "golf_env/SwingTuning-v2", "golf_env/SwingTuning-v1")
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


#: the policy class each algorithm saves (stable-baselines3's MlpPolicy of it)
_POLICY_CLASSES = {"PPO": ("stable_baselines3.common.policies", "ActorCriticPolicy"),
                   "A2C": ("stable_baselines3.common.policies", "ActorCriticPolicy"),
                   "SAC": ("stable_baselines3.sac.policies", "SACPolicy"),
                   "TD3": ("stable_baselines3.td3.policies", "TD3Policy"),
                   "DDPG": ("stable_baselines3.td3.policies", "TD3Policy")}
#: the saved model's settings the policy is rebuilt from, when plain JSON in its ``data``
_POLICY_SETTINGS = ("use_sde",)


#: keywords a saved policy's environment may differ in: the club it swings (the robot test's point) and
#: how frames are drawn
_FREE_KEYWORDS = ("club", "render_mode", "width", "height", "camera", "render_exaggerate")


def env_settings(env_id: str, env_kwargs: dict | None = None) -> dict:
    """What a saved policy records of its environment: the id and every keyword it is made with (the
    registration's, ``env_kwargs``, and the entry point's defaults for the rest), as JSON data."""
    import inspect
    import json

    import golf_env  # noqa: F401  (registers the ids)

    spec = gym.spec(env_id)
    creator = gym.envs.registration.load_env_creator(spec.entry_point)
    sig = inspect.signature(creator)
    kw = {k: p.default for k, p in sig.parameters.items()
          if p.default is not inspect.Parameter.empty and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
    kw.update(spec.kwargs)
    kw.update(env_kwargs or {})
    return {"id": env_id, "kwargs": json.loads(json.dumps(kw, default=str))}


def policy_config(path) -> Path | None:
    """The JSON that ``agents/train.py`` wrote beside a model: ``hyperparams.json`` beside ``model.zip``,
    or ``NAME.json`` beside ``NAME.zip`` (the shipped layout); None when there is none."""
    path = Path(path)
    for cand in ((path.parent / "hyperparams.json") if path.name == "model.zip" else None, path.with_suffix(".json")):
        if cand is not None and cand.is_file():
            return cand
    return None


def check_policy_env(path, env_id: str, env_kwargs: dict | None = None) -> None:
    """Refuse a policy whose recorded environment is not ``env_id`` made with ``env_kwargs`` (its config
    beside it, ``policy_config``): another id (another version: other dynamics), or a keyword of other
    value than it was trained with (the club and the drawing excepted). A model without a config is
    taken as it is."""
    cfg = policy_config(path)
    if cfg is None:
        return
    rec = read_json(cfg, "a policy's config (agents/train.py's hyperparams.json)")
    saved = rec.get("env") if isinstance(rec, dict) else None
    if saved is not None and saved != env_id:
        raise ConfigError(f"the policy beside it was trained on {saved}, not {env_id} (another version has other "
                          f"dynamics): give --env {saved}, or retrain", str(cfg), "env")
    settings = rec.get("env_settings") if isinstance(rec, dict) else None
    if isinstance(settings, dict) and isinstance(settings.get("kwargs"), dict):
        now = env_settings(env_id, env_kwargs)["kwargs"]
        for k, v in settings["kwargs"].items():
            if k not in _FREE_KEYWORDS and now.get(k, v) != v:
                raise ConfigError(f"the policy was trained with {k}={v!r}; {env_id} here has {k}={now[k]!r}",
                                  str(cfg), f"env_settings.kwargs.{k}")
        extra = sorted(k for k in set(now) - set(settings["kwargs"]) - set(_FREE_KEYWORDS)
                       if not (k in RK4_1MS and now[k] == RK4_1MS[k]))
        if extra:
            raise ConfigError(f"{env_id} has keywords the policy's environment did not record ({', '.join(extra)}): "
                              "it was trained on an older version", str(cfg), "env_settings.kwargs")


def load_policy(path, env_id: str, algorithm: str | None = None, env_kwargs: dict | None = None):
    """The policy network of a saved stable-baselines3 model (``model.save``'s zip) for the environment
    ``env_id``, its algorithm read from the file unless given, **loaded as data only**: the weights with
    ``torch.load(weights_only=True)`` (tensors, nothing else), the architecture from the plain-JSON
    entries of the zip's ``data`` (``policy_kwargs``), the spaces from the environment. Nothing in the
    file is unpickled: stable-baselines3's own ``load`` would run the serialized (cloudpickle) objects
    its ``data`` holds, so a shared model file could run code. A config beside the model
    (``policy_config``) must name ``env_id`` and the keywords it would be made with (``env_kwargs``;
    ``check_policy_env``). Returns the policy (``predict`` as a model's); errors name the file."""
    import io
    import json

    path = Path(path)
    if not path.is_file():
        raise ConfigError("no such file: expected a stable-baselines3 model zip (agents/train.py writes "
                          "model.zip)", str(path), "--policy")
    check_policy_env(path, env_id, env_kwargs)
    algorithm = (algorithm or _algorithm_of(path)).upper()
    if algorithm not in _POLICY_CLASSES:
        raise ConfigError(f"algorithm {algorithm!r}: expected one of {', '.join(_POLICY_CLASSES)}", str(path), "--policy")
    try:
        import torch
        import stable_baselines3  # noqa: F401
    except ImportError as exc:
        raise ImportError(f"a trained policy needs stable-baselines3: pip install 'golf_env[rl]' ({exc})") from None
    src = str(path)
    try:
        with zipfile.ZipFile(path) as z:
            data = json.loads(z.read("data").decode("utf-8"))
            weights = z.read("policy.pth")
    except (OSError, KeyError, UnicodeDecodeError, ValueError, zipfile.BadZipFile) as exc:
        raise ConfigError(f"is not a stable-baselines3 model (a .zip with 'data' and 'policy.pth'): {exc}", src,
                          "--policy") from None
    kwargs = data.get("policy_kwargs") or {}
    if not isinstance(kwargs, dict) or ":serialized:" in kwargs or not _plain(kwargs):
        raise ConfigError("its policy_kwargs hold Python objects (an activation class?); rebuilding them would mean "
                          "unpickling the file, which golf_env never does: train with JSON-able policy_kwargs",
                          src, "policy_kwargs")
    settings = {k: data[k] for k in _POLICY_SETTINGS if k in data and _plain(data[k])}
    try:
        state = torch.load(io.BytesIO(weights), map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - torch raises UnpicklingError and others on anything but tensors
        raise ConfigError(f"its policy.pth is not plain tensors (refused, nothing of it run: "
                          f"{type(exc).__name__})", src, "policy.pth") from None
    import importlib
    import inspect

    import golf_env  # noqa: F401  (registers the ids)

    env = gym.make(env_id)
    obs_space, act_space = env.observation_space, env.action_space
    env.close()
    for name, space in (("observation_space", obs_space), ("action_space", act_space)):
        saved = data.get(name, {}).get("_shape") if isinstance(data.get(name), dict) else None
        if saved is not None and str(list(space.shape)) != str(saved).replace(" ", ""):
            raise ConfigError(f"was trained with a {name} of shape {saved}; {env_id}'s is {list(space.shape)}", src, name)
    module, cls_name = _POLICY_CLASSES[algorithm]
    cls = getattr(importlib.import_module(module), cls_name)
    accepted = inspect.signature(cls.__init__).parameters
    settings = {k: v for k, v in settings.items() if k in accepted}  # TD3's policy takes no use_sde
    try:
        policy = cls(obs_space, act_space, lambda _: 0.0, **kwargs, **settings)
        policy.load_state_dict(state)
    except (TypeError, ValueError, RuntimeError, KeyError) as exc:
        raise ConfigError(f"cannot be loaded as a {algorithm} policy for {env_id}: {' '.join(str(exc).split())[:300]}",
                          src, "--policy") from None
    policy.set_training_mode(False)
    return policy


def _plain(x) -> bool:
    """JSON data only (dicts, lists, numbers, strings, bools, None), no serialized object inside."""
    if isinstance(x, dict):
        return ":serialized:" not in x and all(isinstance(k, str) and _plain(v) for k, v in x.items())
    if isinstance(x, list):
        return all(_plain(v) for v in x)
    return x is None or isinstance(x, (bool, int, float, str))


def check_swing_env(env_id: str) -> None:
    if env_id not in SWING_ENVS:
        raise ConfigError(f"expected a swing environment ({', '.join(SWING_ENVS)}), got {env_id!r}",
                          "command line", "--env")


def env_profile(env_id: str) -> str:
    """The robot profile a swing environment drives by default (its ``profile`` keyword's default)."""
    import inspect

    import golf_env  # noqa: F401  (registers the ids)

    check_swing_env(env_id)
    creator = gym.envs.registration.load_env_creator(gym.spec(env_id).entry_point)
    params = inspect.signature(creator).parameters
    if "profile" in params:
        return str(params["profile"].default)
    env = gym.make(env_id)  # a factory (SwingTuning-v2's make): the env it builds by default names it
    try:
        return env.unwrapped.profile
    finally:
        env.close()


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
