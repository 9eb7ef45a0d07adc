# Tracking RL from scratch at the ladder's `reversing` rung: PPO on 128 batched scenes of the
# tracking env, every episode on the final reverse manoeuvre (no gear change), with a reverse
# curriculum along that piece (start_share measured from the reversing point: from 90-97 %
# of it back to the reversing point itself, where validation starts).
name: tracking_ppo_reversing
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
level: reversing
n_envs: 128
vectorised: batched
total_timesteps: 10000000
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
eval_freq: 250000
eval_episodes: 64
eval_envs: 64
select_by: success
curriculum:
  start_share: [0.9, 0.97]
  step: 0.05
  advance_at: 0.3
  min_episodes: 64
