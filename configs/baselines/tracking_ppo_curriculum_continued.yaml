# Tracking RL from scratch, second stage: the first stage's final policy (PPO from scratch,
# reverse curriculum from 90 % of the path back to 40 % in 3.8 M steps, stopped at 17.7 M; it stalled there, driving
# the forward straight in reverse: its speed log-std had fallen to -3.1, too little noise to
# find the other gear; results/baselines/README.md) trained on with starts drawn from the
# whole path (the forward straight included), the speed's exploration noise reset to
# log-std 0 (init_log_std; -1 was not enough: runs/..._lownoise_seed0.run.json), and
# track_error_limit measured along the path as well (driving the wrong way ends the episode).
name: tracking_ppo_curriculum_continued
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
n_envs: 128
vectorised: batched
total_timesteps: 15000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -1.5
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
select_by: success
init_policy: results/baselines/runs/tracking_ppo_curriculum_seed0.final.zip
init_log_std: [0.0, -2.0]
curriculum:
  start_share: [0.0, 0.97]
  step: 0.05
  advance_at: 0.85
  min_episodes: 512
