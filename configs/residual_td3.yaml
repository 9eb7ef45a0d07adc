# Residual with TD3: the actor's last layer starts at zero (the expert) and the exploration
# noise is small. A smoke-tested alternative to residual_ppo.yaml, not a shipped policy; note
# that TD3 cannot freeze the speed residual (see PolicyConfig.frozen_actions).
name: residual_td3
algo: td3
env_id: park_env/ParallelParkingResidual-v0
env_config:
  suite: disturbed
n_envs: 32
vectorised: batched
total_timesteps: 1000000
seed: 0
torch_threads: 1
policy:
  net_arch: [64, 64]
  activation: relu
  zero_init_action: true
hyperparams:
  learning_rate: 3.0e-4
  buffer_size: 300000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 32
  policy_delay: 2
  target_policy_noise: 0.05
  target_noise_clip: 0.1
  action_noise_std: 0.02
eval_freq: 100000
eval_episodes: 32
eval_envs: 32
