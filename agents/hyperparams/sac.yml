# rl-baselines3-zoo format (see ppo.yml)
golf_env/RobotSwing-v4:
  n_envs: 8
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  learning_rate: !!float 3e-4
  buffer_size: 300000
  batch_size: 256
  gamma: 0.999
  tau: 0.005
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(log_std_init=-2.0, net_arch=[256, 256])"
# the first-order head's version, on which the shipped policy was trained: the same settings
golf_env/RobotSwing-v0:
  n_envs: 8
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  learning_rate: !!float 3e-4
  buffer_size: 300000
  batch_size: 256
  gamma: 0.999
  tau: 0.005
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(log_std_init=-2.0, net_arch=[256, 256])"
# the residual on a robot profile's own law, per control step like RobotSwing
golf_env/SwingTuning-v2:
  n_envs: 8
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  learning_rate: !!float 3e-4
  buffer_size: 300000
  batch_size: 256
  gamma: 0.999
  tau: 0.005
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(log_std_init=-2.0, net_arch=[256, 256])"
# one step (one whole swing) per episode: a contextual bandit
golf_env/ClubFitting-v2:
  n_envs: 2
  n_timesteps: !!float 2e3
  policy: 'MlpPolicy'
  learning_rate: !!float 3e-4
  buffer_size: 10000
  batch_size: 64
  gamma: 0.0
  tau: 0.005
  learning_starts: 64
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: "dict(log_std_init=-2.0, net_arch=[64, 64])"
