# Tracking RL from scratch in one run, aimed at the curvature-rate metric as well as success:
# tracking_ppo_uniform.yaml (PPO, starts drawn uniformly along the expert's whole path from the
# first update, piece bonus, 0.25 m track-error cut) with a reward curriculum. The terms that
# shape max_curv_rate are switched on only once the policy parks (the first validation at
# 80 % success) and ramped in over 2 M steps: from the first update, the per-step charge makes
# the policy stand still (tracking_ppo_uniform_steps.yaml); as a separate second stage it costs
# training time and its validation fell (tracking_ppo_smooth_steps.yaml). Terms: 0.5 per
# moving step whose |dk|/ds exceeds 0.7 m^-2 (where the metric's maxima come from: steering
# while pulling away from a stop) and 10 per m^-1 of curvature change beyond that rate. The
# shipped checkpoint is the best validation (success minus collisions) among those whose mean
# max_curv_rate is within 0.8 m^-2 (the expert's 0.81 on held-out scenes), if there is one.
#   park-bench sweep --config configs/baselines/tracking_ppo_uniform_smooth.yaml --seeds 0-2
name: tracking_ppo_uniform_smooth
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
    curvature_rate_limit: 0.7  # the curriculum's terms count rates above it
n_envs: 128
vectorised: batched
total_timesteps: 18000000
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
select_max_curv_rate: 0.8
reward_curriculum:
  weights:
    curvature_rate_steps: 0.5
    excess_curvature_rate: 10.0
  after_success: 0.8
  ramp_steps: 2000000
