# Tracking RL from scratch, second stage, variant with the action mean bounded (a negative
# result, kept so that it can be rerun): tracking_ppo_curriculum_continued.yaml (the recipe)
# plus action_bound at +-2 and the training collision penalty 3.
# Why: stage 1 leaves the speed mean at -2.3 to -2.6 at starts before the reversing point,
# outside the action box [-1, 1], where clipping makes almost every sample the same full-speed
# reverse; without a bound two of three seeds drifted further out in stage 2 (-3.4, -3.9) and
# never learned the gear change. What happened (results/baselines/README.md): at +-1 the
# training success fell from 0.4 to 0.1 within a million steps (probes at log-std 0, -1,
# -1.5); at +-2 the mean came back near 0 and seed 0 learned to stand still (at collision
# penalty 10 and at 3 alike: episodes to the time limit); seed 1 parked 183 of 200, seed 2
# none (its forward-piece speed mean sat at the bound, -1.9). Pooled 0.305, against the
# recipe's 0.325 and 0.542: the bound does not make the gear change seed-robust.
# Its three seeds' records (made under the name tracking_ppo_curriculum_continued, commit
# f7eef6f): results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/. Rerun:
#   park-bench sweep --config configs/baselines/tracking_ppo_curriculum_continued_bound.yaml \
#       --seeds 0-2 --evaluate 200
name: tracking_ppo_curriculum_continued_bound
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  reward:
    collision_penalty: 3.0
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
action_bound:
  weight: 1.0
  limit: 2.0
  epochs: 1
curriculum:
  start_share: [0.0, 0.97]
  step: 0.05
  advance_at: 0.85
  min_episodes: 512
