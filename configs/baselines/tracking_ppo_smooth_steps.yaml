# Tracking RL from scratch, second stage of tracking_ppo_uniform.yaml, aimed at the metric:
# each seed's selected policy trained on with reward.curvature_rate_steps (1 per moving step
# whose curvature rate |dk|/ds exceeds 0.7 m^-2, below the expert's 0.81). The first stage's
# `max_curv_rate` is set by one or two steps an episode, where the policy steers while pulling
# away from a stop (9 mm driven in the step: 1.2-1.4 m^-2, every other step below 0.81 for the
# smoothed seed 0 on training scenes); the excess term of tracking_ppo_smooth.yaml charges such
# a step about 0.06 at weight 10, this one charges it 1. Otherwise as tracking_ppo_smooth.yaml.
#   park-bench sweep --config configs/baselines/tracking_ppo_smooth_steps.yaml --seeds 0-2
name: tracking_ppo_smooth_steps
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
    curvature_rate_steps: 1.0
    curvature_rate_limit: 0.7
n_envs: 128
vectorised: batched
total_timesteps: 3000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -0.5
hyperparams:
  learning_rate: 1.0e-4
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
init_policy: results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed{seed}.zip
