# Tracking RL from scratch, third stage: the second stage's policy
# (tracking_ppo_curriculum_continued.yaml, seed {seed}'s shipped file) trained on with a stronger
# excess-curvature-rate term, so that it steers no more sharply per metre than the expert's
# plans: the second stage's policies park 97-99 % of the held-out scenes but with a
# `max_curv_rate` of 1.15-1.21 m^-2 against the expert's 0.81. The term there (weight 1 beyond
# 0.8 m^-2) costs about 0.01 a step at 1.2 m^-2, a third of a step's progress at cruise speed, so
# it barely counts; here weight 10 beyond 0.7 m^-2. Starts along the whole path (as stage 2),
# the policy's own exploration noise, a small learning rate falling to 0.
#   park-bench train --config configs/baselines/tracking_ppo_smooth.yaml --seed 0
name: tracking_ppo_smooth
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  reward:
    excess_curvature_rate: 10.0
    curvature_rate_limit: 0.7
n_envs: 128
vectorised: batched
total_timesteps: 3000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -1.5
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
init_policy: results/policies/tracking_ppo_curriculum_continued_seed{seed}.zip
curriculum:
  start_share: [0.0, 0.97]
  step: 0.05
  advance_at: 0.85
  min_episodes: 512
