# Tracking RL from scratch in one stage, with the curvature-rate steps term from the first
# update: tracking_ppo_uniform.yaml plus reward.curvature_rate_steps 0.2 per moving step above
# 0.7 m^-2 (as max_curv_rate counts them). As a second stage at weight 1 the term brought one
# seed's max_curv_rate below the expert's but cost success in every seed
# (tracking_ppo_smooth_steps.yaml); here it is part of the task from the start, at a fifth of
# that weight. Result, seeds 0 and 2 (15 M steps, 35-36 min each): validation 0 throughout, the
# policies learnt to stand still (every move of an untrained policy pays the charge), so a
# negative result: the term needs a policy that already parks. results/baselines/README.md.
#   park-bench sweep --config configs/baselines/tracking_ppo_uniform_steps.yaml --seeds 0-2
name: tracking_ppo_uniform_steps
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  start_share: [0.0, 0.97]
  reward:
    collision_penalty: 3.0
    piece_bonus: 5.0
    curvature_rate_steps: 0.2
    curvature_rate_limit: 0.7
n_envs: 128
vectorised: batched
total_timesteps: 15000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -0.5
hyperparams:
  learning_rate: 3.0e-4
  learning_rate_schedule: linear
  n_steps: 128
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
eval_freq: 500000
eval_episodes: 64
eval_envs: 64
select_by: success
