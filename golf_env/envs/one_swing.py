"""The common frame of the one-step environments (``ClubFitting-v2``, ``SwingTuning-v2`` on a recorded
base): each step is one whole simulated swing; the observation is the same every episode; the
render modes draw the last swing's club at its strike (the base swing's before any step)."""

from __future__ import annotations

import gymnasium as gym

from golf_env.envs.checks import check_options, check_running, checked_action
from golf_env.envs.rendering import RENDER_MODES, EnvRenderer
from golf_env.simulate import STOP_AFTER


class OneSwingEnv(gym.Env):
    """Subclasses set ``_obs`` (the observation), ``_base_swing`` (the ``SwingResult`` drawn before a
    step) and ``_shown`` (the last swing's), and call ``_init_rendering`` and ``_rendered`` (after a step)."""

    metadata = {"render_modes": RENDER_MODES, "render_fps": 1}

    def _init_rendering(self, render_mode, width: int, height: int, camera: str) -> None:
        self.render_mode = render_mode
        self._renderer = EnvRenderer(render_mode, width, height, camera)
        self._ended = True  # reset() first

    def _rendered(self) -> None:
        if self.render_mode == "human":
            self.render()

    def reset(self, *, seed=None, options=None):
        check_options(options, (), type(self).__name__)
        super().reset(seed=seed)
        self._shown = self._base_swing
        self._rendered()
        self._ended = False
        return self._obs.copy(), {}

    def _action(self, action, n: int):
        """The step's action, checked (``checks``): the episode still open, a finite (n,) array; marks
        the one-step episode ended."""
        check_running(self._ended, type(self).__name__)
        a = checked_action(action, (n,), type(self).__name__)
        self._ended = True
        return a

    def render(self):
        """The last swing's club at the strike (the base swing's before a step): ``rgb_array`` a frame,
        ``human`` the meshcat view."""
        return self._renderer.render_swing(self._shown, -1 - STOP_AFTER)

    def close(self):
        self._renderer.close()
