# Tracking RL from scratch, second stage: each seed's first-stage final policy
# (tracking_ppo_curriculum.yaml: PPO from scratch, reverse curriculum from 90 % of the path
# back to the reversing piece, where it stalls driving the forward straight in reverse: its
# speed log-std falls to about -3, too little noise to find the other gear;
# results/baselines/README.md) trained on with starts drawn from the whole path (the forward
# straight included), the speed's exploration noise reset to log-std 0 (init_log_std; -1 was
# not enough: runs/..._lownoise_seed0.run.json), a learning rate falling linearly to 0 (with
# a constant one validation swung between 0.8 and 0.98), and in training episodes the excess
# curvature-rate term beyond 0.8 m^-2 (the expert's plans stay below the steering-rate limit;
# a policy that steers faster than them while driving pays for it). Three seeds, after the
# first stage's sweep:
#   park-bench sweep --config configs/baselines/tracking_ppo_curriculum_continued.yaml --seeds 0-2
name: tracking_ppo_curriculum_continued
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  reward:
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
