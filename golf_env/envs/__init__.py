"""Gymnasium environments on the flexible club (``golf_env.envs.robot_swing``), registered on
``import golf_env`` (``golf_env.envs.registration``; Gymnasium 1.x has no plugin entry points):
``gym.make("golf_env/RobotSwing-v4")``, or without the import ``gym.make("golf_env:golf_env/RobotSwing-v4")``;
``gym.make_vec("golf_env/RobotSwing-v4", num_envs=N)`` steps N robots as one batch."""
