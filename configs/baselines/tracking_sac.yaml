# Tracking from scratch with SAC on 32 batched scenes (8 gradient steps per batched step), at
# the first rung of the difficulty ladder: episodes start on the expert's path 90-97 % along it
# (the last 0.4-1.3 m of the final reverse, a 200-step horizon). At `reversing` (902-step
# episodes) 400 k steps are ~14 episodes a scene slot and two seeds parked nothing by 57 k.
# Training episodes end where the vehicle leaves the path sideways by 0.25 m (as PPO stage 1).
#   park-bench sweep --config configs/baselines/tracking_sac.yaml --seeds 0-2 --evaluate 200
name: tracking_sac
algo: sac
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
level: near_goal
train_env_config:
  track_error_limit: 0.25
  track_error_along: false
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
