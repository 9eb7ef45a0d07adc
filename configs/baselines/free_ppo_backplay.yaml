# Free parking (ParallelParking-v0: no planner, no reference, no privileged information at run
# time) learnt by PPO from scratch with the expert's demonstrations as starts ("backplay", a
# reverse curriculum over demonstration states): training episodes start stopped on the
# expert's path, first near its end, then further back as the policy parks from there, with a
# horizon that grows with the distance left; validation always from the scene's start pose.
name: free_ppo_backplay
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
n_envs: 128
vectorised: batched
total_timesteps: 20000000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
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
curriculum:
  start_share: [0.9, 0.97]
  step: 0.05
  advance_at: 0.5
  min_episodes: 128
  horizon: [200, 902]
