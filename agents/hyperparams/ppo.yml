# rl-baselines3-zoo format: keys are env ids; values the algorithm's keyword arguments plus the zoo's
# n_envs / n_timesteps / policy (python -m rl_zoo3.train --algo ppo --env golf_env/RobotSwing-v4
# --gym-packages golf_env --conf-file agents/hyperparams/ppo.yml). agents/train.py reads the same file.
golf_env/RobotSwing-v4:
  n_envs: 32
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 1024
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[128, 128], vf=[128, 128]))"
# the first-order head's version, on which the shipped policy was trained: the same settings
golf_env/RobotSwing-v0:
  n_envs: 32
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 1024
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[128, 128], vf=[128, 128]))"
# the residual on a robot profile's own law, per control step like RobotSwing: the same settings
golf_env/SwingTuning-v2:
  n_envs: 32
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 1024
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[128, 128], vf=[128, 128]))"
# one step (one whole swing) per episode: a contextual bandit, each step a few milliseconds of simulation
golf_env/ClubFitting-v2:
  n_envs: 4
  n_timesteps: !!float 2e3
  policy: 'MlpPolicy'
  n_steps: 16
  batch_size: 32
  n_epochs: 10
  gamma: 0.0
  gae_lambda: 1.0
  learning_rate: !!float 1e-3
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
