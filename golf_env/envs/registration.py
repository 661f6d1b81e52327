"""Registration of the environments with Gymnasium, without importing Gymnasium on ``import golf_env``.

``install()`` (called by ``golf_env/__init__.py``) registers at once when Gymnasium is already
imported; otherwise it leaves a one-shot import hook that registers right after Gymnasium's own
module has run, so ``import golf_env; import gymnasium as gym; gym.make("golf_env/RobotSwing-v0")``
works and ``import golf_env`` stays light (a test checks that it loads no gymnasium). The entry
points are strings: nothing of the environments loads until one is made.
"""

from __future__ import annotations

import importlib.abc
import importlib.util
import sys

ROBOT_SWING = "golf_env/RobotSwing-v4"
#: the club in two exponential RK4 steps of 1 ms per control step, kept as it was
ROBOT_SWING_V3 = "golf_env/RobotSwing-v3"
#: the shaft's break strain on classic RK4 at 1 ms, kept as it was
ROBOT_SWING_V2 = "golf_env/RobotSwing-v2"
#: the exact head without the shaft's break strain (a violent swing could diverge instead), kept as it was
ROBOT_SWING_V1 = "golf_env/RobotSwing-v1"
CLUB_FITTING = "golf_env/ClubFitting-v2"
SWING_TUNING = "golf_env/SwingTuning-v2"
#: the versions before the exponential integrator, kept as they were (classic RK4 at 1 ms)
CLUB_FITTING_V1 = "golf_env/ClubFitting-v1"
SWING_TUNING_V1 = "golf_env/SwingTuning-v1"
#: the club's integration of every version before v3 (RobotSwing) and v2 (the others); a saved policy whose
#: config did not record these keywords was trained with these values (``rollout.check_policy_env``)
RK4_1MS = {"sim_dt": 1e-3, "integrator": "rk4"}
#: RobotSwing-v3's club step (s), two per 2 ms control step; SwingTuning-v2's on a robot profile too
ENV_SIM_DT_V3 = 1e-3
#: the first-order head's RobotSwing, kept as it was for the policies trained on it (the shipped PPO)
ROBOT_SWING_V0 = "golf_env/RobotSwing-v0"
#: control steps of an episode before truncation: a safety net beyond the task's own time limit
#: (0.6 s = 300 steps at the default 2 ms control interval, which terminates the episode as a failure)
ROBOT_SWING_STEPS = 400
#: what each version changed (the environments' ``Version History``)
VERSIONS = {
    ROBOT_SWING_V0: "the first-order head (head_model='first-order'), same-step autoreset in the vector env",
    ROBOT_SWING_V1: "the exact head (the club model's default since it became one), Gymnasium's vector info "
                    "(impact metrics nested, NEXT_STEP autoreset by default)",
    ROBOT_SWING_V2: "the shaft breaks: a bending strain past BREAK_STRAIN (0.8 %) ends the episode as a failure, "
                    "'overload', with the whole miss penalty (v1 went on until the model diverged)",
    ROBOT_SWING_V3: "the club integrated by exponential RK4 (integrator='etdrk4') at 1 ms, two steps per control step "
                    "as before (v2 and older: classic RK4), and the robot calibrated with it",
    ROBOT_SWING: "the club in one exponential RK4 step of 2 ms per control step (sim_dt=2e-3; v3: two of 1 ms), the "
                 "robot calibrated with it; the exact head's kept-inverse solves refined twice",
    SWING_TUNING_V1: "the exact head; v0 (the first-order head) is gone: Gymnasium names v1 when v0 is asked for",
    CLUB_FITTING_V1: "the exact head, terminated without a TimeLimit truncation on its one step; v0 is gone",
    SWING_TUNING: "the club integrated by exponential RK4, at 1 ms on a robot profile (as RobotSwing-v3), at 2 ms on "
                  "a recorded base (v1: classic RK4 at 1 ms)",
    CLUB_FITTING: "the club integrated by exponential RK4 at 2 ms (v1: classic RK4 at 1 ms)",
}


def register_envs() -> None:
    """Register every environment id (idempotent). SwingTuning-v0 and ClubFitting-v0 are not registered:
    Gymnasium's own DeprecatedEnv error then names their newest version."""
    import gymnasium as gym

    if ROBOT_SWING not in gym.registry:
        gym.register(id=ROBOT_SWING, entry_point="golf_env.envs.robot_swing:RobotSwingEnv",
                     vector_entry_point="golf_env.envs.robot_swing:RobotSwingVectorEnv",
                     max_episode_steps=ROBOT_SWING_STEPS)
    if ROBOT_SWING_V3 not in gym.registry:
        gym.register(id=ROBOT_SWING_V3, entry_point="golf_env.envs.robot_swing:RobotSwingEnv",
                     vector_entry_point="golf_env.envs.robot_swing:RobotSwingVectorEnv",
                     max_episode_steps=ROBOT_SWING_STEPS, kwargs={"sim_dt": ENV_SIM_DT_V3})
    if ROBOT_SWING_V2 not in gym.registry:
        gym.register(id=ROBOT_SWING_V2, entry_point="golf_env.envs.robot_swing:RobotSwingEnv",
                     vector_entry_point="golf_env.envs.robot_swing:RobotSwingVectorEnv",
                     max_episode_steps=ROBOT_SWING_STEPS, kwargs=dict(RK4_1MS))
    if ROBOT_SWING_V1 not in gym.registry:
        gym.register(id=ROBOT_SWING_V1, entry_point="golf_env.envs.robot_swing:RobotSwingEnv",
                     vector_entry_point="golf_env.envs.robot_swing:RobotSwingVectorEnv",
                     max_episode_steps=ROBOT_SWING_STEPS, kwargs={"break_strain": None, **RK4_1MS})
    if ROBOT_SWING_V0 not in gym.registry:
        gym.register(id=ROBOT_SWING_V0, entry_point="golf_env.envs.robot_swing:RobotSwingEnv",
                     vector_entry_point="golf_env.envs.robot_swing:vector_v0",
                     max_episode_steps=ROBOT_SWING_STEPS,
                     kwargs={"head_model": "first-order", "break_strain": None, **RK4_1MS})
    for sid, kw in ((SWING_TUNING, {}), (SWING_TUNING_V1, RK4_1MS)):
        if sid not in gym.registry:
            gym.register(id=sid, entry_point="golf_env.envs.swing_tuning:make",
                         vector_entry_point="golf_env.envs.vector:swing_tuning", max_episode_steps=ROBOT_SWING_STEPS,
                         kwargs=dict(kw))
    for cid, kw in ((CLUB_FITTING, {}), (CLUB_FITTING_V1, RK4_1MS)):
        if cid not in gym.registry:
            gym.register(id=cid, entry_point="golf_env.envs.club_fitting:ClubFittingEnv",
                         vector_entry_point="golf_env.envs.vector:club_fitting", kwargs=dict(kw))


class _AfterGymnasium(importlib.abc.MetaPathFinder):
    """Finds nothing itself: when ``gymnasium`` is first imported it lets the real finders find it and
    wraps the loader so the environments are registered once the module has run."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        run = spec.loader.exec_module

        def exec_module(module):
            run(module)
            register_envs()

        spec.loader.exec_module = exec_module
        return spec


def install() -> None:
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(f, _AfterGymnasium) for f in sys.meta_path):
        sys.meta_path.insert(0, _AfterGymnasium())
