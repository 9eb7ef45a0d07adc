# Tracking RL from scratch (no behaviour cloning), first stage: PPO on 128 batched scenes of
# the tracking env (standard suite, default reward), with a reverse curriculum of training
# starts along the expert's path (from 90-97 % driven back towards the start pose, advancing
# at 90 % training success), a training horizon that grows with it, and training episodes
# that end where the vehicle leaves the reference path sideways (track_error_limit with the
# lateral error alone, training only).
# Two choices make the first level seed-robust (1.5 M-step probes, results/baselines/README.md):
# the collision penalty of training episodes lowered to 3 (at 10, stopping was the better bet
# from starts inside the slot: the policy of seed 1 stood still for 8 M steps at 18 % training
# success, with log-std -1.5 and -0.5 alike), and the log-std starting at -0.5 (std 0.6).
# Validation always from the scene's start pose, with the default reward. Continued by
# tracking_ppo_curriculum_continued.yaml; results/baselines/README.md. 6 M steps: the
# curriculum reaches the reversing piece in about 4 M and stalls there (a 17.7 M run:
# runs/tracking_ppo_curriculum_seed0.run.json); stage 2 takes it on. Three seeds:
#   park-bench sweep --config configs/baselines/tracking_ppo_curriculum.yaml --seeds 0-2
name: tracking_ppo_curriculum
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  track_error_along: false  # lateral alone: counted along the path, the first starts never passed
  reward:
    collision_penalty: 3.0
n_envs: 128
vectorised: batched
total_timesteps: 6000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -0.5
hyperparams:
  learning_rate: 3.0e-4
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
curriculum:
  start_share: [0.9, 0.97]
  step: 0.05
  advance_at: 0.9
  min_episodes: 512
  horizon: [200, 902]
