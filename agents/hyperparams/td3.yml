# rl-baselines3-zoo format (see ppo.yml); TD3's deterministic policy explores through the zoo's action noise
golf_env/RobotSwing-v4:
  n_envs: 8
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  buffer_size: 300000
  batch_size: 256
  gamma: 0.999
  tau: 0.005
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(net_arch=[256, 256])"
# the residual on a robot profile's own law, per control step like RobotSwing
golf_env/SwingTuning-v2:
  n_envs: 8
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  buffer_size: 300000
  batch_size: 256
  gamma: 0.999
  tau: 0.005
  learning_starts: 5000
  train_freq: 8
  gradient_steps: 8
  policy_kwargs: "dict(net_arch=[256, 256])"
# one step (one whole swing) per episode: a contextual bandit
golf_env/ClubFitting-v2:
  n_envs: 2
  n_timesteps: !!float 2e3
  policy: 'MlpPolicy'
  learning_rate: !!float 1e-3
  buffer_size: 10000
  batch_size: 64
  gamma: 0.0
  tau: 0.005
  learning_starts: 64
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: "dict(net_arch=[64, 64])"
