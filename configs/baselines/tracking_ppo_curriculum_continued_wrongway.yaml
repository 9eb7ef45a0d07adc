# Tracking RL from scratch, second stage, variant with the wrong-way reward (an experiment in
# progress): tracking_ppo_curriculum_continued.yaml (the recipe) plus reward.wrong_way 5 (per
# metre driven against the current reference piece's direction or on past its stop) and the
# track-error cut on the lateral error alone (track_error_along: false), so that an episode that
# reverses along the forward straight goes on and pays for it, instead of being cut after
# 0.25 m: starts on the straight were a few per cent of the recipe's rollouts, and its seeds
# that failed never turned their speed there to forward. Probes (results/baselines/README.md):
# with these settings seeds 0 and 2 did turn to forward there, but had not yet learned the gear
# change at the reversing point by 6-9.6 M steps.
#   park-bench train --config configs/baselines/tracking_ppo_curriculum_continued_wrongway.yaml --seed 0
name: tracking_ppo_curriculum_continued_wrongway
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  track_error_along: false
  reward:
    wrong_way: 5.0
    excess_curvature_rate: 1.0
    curvature_rate_limit: 0.8
n_envs: 128
vectorised: batched
total_timesteps: 12000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -1.5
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
init_policy: runs/sweep_tracking_ppo_curriculum/tracking_ppo_curriculum_seed{seed}/final_model.zip
init_log_std: [0.0, -2.0]
curriculum:
  start_share: [0.0, 0.97]
  step: 0.05
  advance_at: 0.85
  min_episodes: 512
