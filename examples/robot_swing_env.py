"""The Gymnasium environment golf_env/RobotSwing-v4: the swing robot's own torque law, fed through the
actions as a policy would, strikes the ball like the scripted profile; then 64 robots stepped as one
batch with random actions.

    python examples/robot_swing_env.py
"""

import time

import gymnasium as gym
import numpy as np

import golf_env  # noqa: F401  (registers golf_env/...)
from golf_env.envs.robot_swing import joint_actions, joint_commands
from golf_env.motion.robot import law_torques

env = gym.make("golf_env/RobotSwing-v4", reset_noise_scale=0.0)
u = env.unwrapped
params = u.robot.drive.params(u.club, u.robot.rig.plane, u.robot.rig.arm_length)
obs, info = env.reset(seed=0)
while True:
    hub, wrist = law_torques(params, u.physics.time[0] + 0.5 * u.dt, u.physics.joints.state[0])
    action = joint_actions(hub, wrist, 0.0, u._scales).astype(np.float32)
    assert np.allclose(joint_commands(action, u._scales)[0, :2], [hub, wrist])
    obs, reward, terminated, truncated, info = env.step(action)
    if terminated or truncated:
        break
imp = info["impact"]
print(f"the scripted law through the env: strike at {imp['time_s']:.3f} s, club speed {imp['club_speed_mps']:.2f} m/s, "
      f"face {imp['face_angle_deg']:+.2f} deg, path {imp['club_path_deg']:+.2f} deg, reward {reward:.3f}")

vec = gym.make_vec("golf_env/RobotSwing-v4", num_envs=64)
vec.reset(seed=1)
rng = np.random.default_rng(0)
t0, steps = time.perf_counter(), 200
for _ in range(steps):
    obs, reward, terminated, truncated, info = vec.step(rng.uniform(-1, 1, (64, 3)).astype(np.float32))
print(f"64 robots, {steps} random steps as one batch: {64 * steps / (time.perf_counter() - t0):.0f} steps/s, "
      f"observations finite: {bool(np.all(np.isfinite(obs)))}")
