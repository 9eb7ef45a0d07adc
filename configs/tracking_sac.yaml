# Tracking with SAC on many batched scenes: 32 scenes per env step, 32 gradient steps per
# 32 env steps (one per transition). A smoke-tested alternative to tracking_ppo_bc.yaml, not a
# shipped policy.
name: tracking_sac
algo: sac
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
n_envs: 32
vectorised: batched
total_timesteps: 1000000
seed: 0
torch_threads: 1
policy:
  net_arch: [64, 64]
  activation: relu
hyperparams:
  learning_rate: 3.0e-4
  buffer_size: 300000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 32
  ent_coef: auto
eval_freq: 100000
eval_episodes: 32
eval_envs: 32
