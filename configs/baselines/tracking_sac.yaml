# Tracking from scratch with SAC on 32 batched scenes (8 gradient steps per batched step), at a
# rung of the difficulty ladder: episodes start stopped at the reversing point (the final
# reverse manoeuvre, no gear change left).
name: tracking_sac
algo: sac
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
level: reversing
n_envs: 32
vectorised: batched
total_timesteps: 400000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
hyperparams:
  learning_rate: 3.0e-4
  buffer_size: 400000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 8
  ent_coef: auto
eval_freq: 50000
eval_episodes: 64
eval_envs: 64
select_by: success
