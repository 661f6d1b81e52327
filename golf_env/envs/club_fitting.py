"""``golf_env/ClubFitting-v2``: one step of club fitting. Given a swing, choose the shaft's stiffness
and the head's CG depth and loft; the ball's carry and line are the reward.

The swing is a robot profile set up on the base club (calibrated to its target speed on it); the
fitted club is swung with the robot exactly as set (as a fitter swaps shafts and heads on one
machine setting), so a softer shaft or a heavier-feeling head changes the club speed too.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from golf_env.ball.flight import Air, fly
from golf_env.ball.launch import strike_launch
from golf_env.club.catalog import load_club
from golf_env.dynamics.physics import DEFAULT_INTEGRATOR
from golf_env.envs.checks import check_integrator
from golf_env.envs.physics import STRIKE_SIM_DT
from golf_env.envs.one_swing import OneSwingEnv
from golf_env.errors import GolfEnvError
from golf_env.impact import METRICS, impact_table
from golf_env.robots import load_profile
from golf_env.simulate import simulate

#: the observation: the base club and swing, each over its scale
OBSERVATION = (("base_loft_deg", 10.0), ("base_ei_mid_Nm2", 50.0), ("target_speed_mps", 50.0),
               ("base_dynamic_loft_deg", 10.0), ("base_attack_deg", 5.0), ("base_carry_yd", 250.0))


class ClubFittingEnv(OneSwingEnv, EzPickle):
    """Fit a driver to a swing in one step.

    ## Description
    The swing is the robot of `profile` set up on the base `club`. The action picks a club variant
    (`ClubSpec.variant`): the shaft's bending stiffness scaled, the head's CG moved back or forward,
    its loft set. The robot swings it as set up, the strike is measured (`golf_env.impact`), the ball
    launched and flown (`golf_env.ball`), and the episode ends.

    ## Action Space
    `Box(-1, 1, (3,), float32)`: stiffness scale (log-uniform over `ei_scale_range`), CG depth (mm
    behind the base head's, over `cg_depth_range_mm`), loft (deg, over `loft_range_deg`); `parameters`
    maps an action to them, `action_for` back.

    ## Observation Space
    `Box(-10, 10, (6,), float32)`, constant per environment (the task is given, not observed over
    time): base loft / 10, base mid-shaft EI / 50 N m^2, target speed / 50 m/s, the base club's
    dynamic loft / 10 and attack / 5 deg, its carry / 250 yd.

    ## Rewards
    `carry_weight * carry / base_carry - offline_weight * |offline| (m)` for a strike; `-miss_penalty`
    for none. `info` holds the chosen parameters, every impact metric, the launch and the flight.

    ## Starting State
    Deterministic: the same swing every episode (the profile's nominal swing).

    ## Episode End
    ### Termination
    After the one step.

    ## Arguments
    | Parameter | Type | Default | Description |
    |---|---|---|---|
    | `club` | str | `"driver-S"` | the base club: catalogue name or YAML |
    | `profile` | str | `"iron-byron"` | the swing: a robot profile, calibrated on the base club |
    | `ei_scale_range` | tuple | `(0.7, 1.4)` | shaft stiffness factors at action -1 and +1 |
    | `cg_depth_range_mm` | tuple | `(-8.0, 8.0)` | CG moved behind the base head's (mm) |
    | `loft_range_deg` | tuple | `(7.0, 14.0)` | head loft (deg) |
    | `carry_weight`, `offline_weight` | float | `1.0, 0.02` | reward per carry over the base club's, per m offline |
    | `miss_penalty` | float | `1.0` | reward of a swing that misses the ball |
    | `temperature_c`, `altitude_m` | float | `15.0, 0.0` | the air |
    | `humidity_pct`, `wind_mps`, `wind_from_deg` | float | `0, 0, 0` | humidity (%), wind at 10 m and where it blows from (0 = head wind, 90 = from the right) |
    | `render_mode` | str | `None` | `"rgb_array"` or `"human"`: the last swing's club at the strike |
    | `width`, `height`, `camera` | int, int, str | `480, 360, "face-on"` | `rgb_array` frames |
    | `sim_dt`, `integrator` | float, str | `2e-3, "etdrk4"` | the club's step (s) and integrator (`golf_env.dynamics.ClubPhysics`) |

    ## Version History
    * v2: the club integrated by exponential RK4 at 2 ms (`integrator`, `sim_dt`; v1: classic RK4 at 1 ms).
    * v1: the exact head (the club model's default); its one step terminates without a TimeLimit
      truncation (v0 returned both).
    * v0: initial version (the first-order head); gone: `gym.make` names v1.
    """

    def __init__(self, club: str = "driver-S", profile: str = "iron-byron", ei_scale_range=(0.7, 1.4),
                 cg_depth_range_mm=(-8.0, 8.0), loft_range_deg=(7.0, 14.0), carry_weight: float = 1.0,
                 offline_weight: float = 0.02, miss_penalty: float = 1.0, temperature_c: float = 15.0,
                 altitude_m: float = 0.0, render_mode: str | None = None, width: int = 480, height: int = 360,
                 camera: str = "face-on", humidity_pct: float = 0.0, wind_mps: float = 0.0,
                 wind_from_deg: float = 0.0, sim_dt: float = STRIKE_SIM_DT, integrator: str = DEFAULT_INTEGRATOR):
        EzPickle.__init__(self, club, profile, ei_scale_range, cg_depth_range_mm, loft_range_deg, carry_weight,
                          offline_weight, miss_penalty, temperature_c, altitude_m, render_mode, width, height, camera,
                          humidity_pct, wind_mps, wind_from_deg, sim_dt, integrator)
        self._sim = {"dt": float(sim_dt), "integrator": check_integrator(integrator)}
        self._init_rendering(render_mode, width, height, camera)
        self._shown = None  # the swing render() draws: the base club's until a step fits one
        self.profile = load_profile(profile)
        self.base = self.profile.mounted(load_club(club))
        self.cal = self.profile.calibrate(self.base, **self._sim)
        self.ranges = (tuple(map(float, ei_scale_range)), tuple(map(float, cg_depth_range_mm)),
                       tuple(map(float, loft_range_deg)))
        if not 0 < self.ranges[0][0] < self.ranges[0][1]:
            raise gym.error.Error(f"ei_scale_range must be increasing and positive, got {ei_scale_range}")
        self.carry_weight, self.offline_weight = float(carry_weight), float(offline_weight)
        self.miss_penalty = float(miss_penalty)
        self.air = Air(temperature_c=temperature_c, altitude_m=altitude_m, humidity_pct=humidity_pct,
                       wind_mps=wind_mps, wind_from_deg=wind_from_deg)
        self.base_result = self._swing(self.base)
        self._base_swing = self._shown
        if self.base_result is None:
            raise gym.error.Error(f"the base club {self.base.name} misses the ball on {self.profile.name}")
        b = self.base_result
        s_mid = 0.5 * (self.base.shaft.clamp + self.base.shaft.length)
        raw = np.array([self.base.head.loft_deg, float(self.base.shaft.EI_y(s_mid)), self.profile.target_speed,
                        b["dynamic_loft_deg"], b["attack_angle_deg"], b["carry_yd"]])
        self._obs = np.clip(raw / np.array([s for _, s in OBSERVATION]), -10, 10).astype(np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        self.observation_space = spaces.Box(-10.0, 10.0, (len(OBSERVATION),), np.float32)

    def parameters(self, action) -> dict:
        """The club variant's parameters of an action (clipped to [-1, 1]; non-finite counts as 0)."""
        a = np.clip(np.nan_to_num(np.asarray(action, dtype=float).reshape(3), nan=0.0, posinf=1.0, neginf=-1.0), -1, 1)
        u = 0.5 * (a + 1.0)
        (e0, e1), (c0, c1), (l0, l1) = self.ranges
        return {"ei_scale": float(np.exp(np.log(e0) + u[0] * (np.log(e1) - np.log(e0)))),
                "cg_depth_mm": float(c0 + u[1] * (c1 - c0)), "loft_deg": float(l0 + u[2] * (l1 - l0))}

    def action_for(self, ei_scale: float, cg_depth_mm: float, loft_deg: float) -> np.ndarray:
        (e0, e1), (c0, c1), (l0, l1) = self.ranges
        u = np.array([(np.log(ei_scale) - np.log(e0)) / (np.log(e1) - np.log(e0)), (cg_depth_mm - c0) / (c1 - c0),
                      (loft_deg - l0) / (l1 - l0)])
        return (2.0 * u - 1.0).astype(np.float32)

    def _swing(self, club) -> dict | None:
        """Impact, launch and flight of the profile's robot, as set up on the base club, swinging ``club``."""
        cal = self.cal
        robot = self.profile.robot(club, cal.scale, cal.placement, cal.attack_input_deg)
        result = simulate(club, robot, **self._sim)
        self._shown = result
        table = impact_table(result)
        if not table.impact[0]:
            return None
        m = {k: float(table.metrics[k][0]) for k in METRICS}
        L = strike_launch(table, club.head)
        f = fly(L.velocity, L.spin, air=self.air)
        return {**m, **L.row(0), **f.row(0)}

    def step(self, action):
        p = self.parameters(self._action(action, 3))
        info = dict(p)
        try:
            club = self.base.variant(**p)
            r = self._swing(club)
        except GolfEnvError as exc:  # a variant outside the ranges of golf clubs, or a diverged swing
            r, info["failure"] = None, str(exc)
        if r is None:
            info.setdefault("failure", "missed")
            self._rendered()
            return self._obs.copy(), -self.miss_penalty, True, False, info
        info.update(r)
        self._rendered()
        reward = self.carry_weight * r["carry_yd"] / self.base_result["carry_yd"] - self.offline_weight * abs(r["offline_m"])
        if not np.isfinite(reward):
            info["failure"] = "non-finite result"
            return self._obs.copy(), -self.miss_penalty, True, False, info
        return self._obs.copy(), float(reward), True, False, info

