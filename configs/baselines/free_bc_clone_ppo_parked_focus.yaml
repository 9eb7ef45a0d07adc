# Free parking with demonstrations, one run, the scenes whose plans stop to steer or slow down
# oversampled: the recipe of free_bc_clone_ppo_parked.yaml with 30 % of the training episodes
# (DAgger's collection and PPO's, not validation's) drawn from the scenes whose expert plan is
# discontinuous (stop-and-steer) or reduced_speed (train_env_config.oversample_outcomes; 23 %
# of standard's scenes, and on the validation scenes nearly all of the one-run recipe's
# failures: it parks 96-98 % of the continuous ones), and validation on 256 scenes instead of
# 64 (a best of 64 scenes overstated the held-out success by 5-7 points).
#   park-bench sweep --config configs/baselines/free_bc_clone_ppo_parked_focus.yaml --seeds 0-2
name: free_bc_clone_ppo_parked_focus
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  observe_parked_size: true
  reward:
    excess_curvature_rate: 1.0
n_envs: 64
vectorised: batched
total_timesteps: 2000000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -3.0
hyperparams:
  learning_rate: 3.0e-5
  n_steps: 256
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.02
eval_freq: 250000
eval_episodes: 256
eval_envs: 64
select_by: success
bc:
  n_envs: 64
  episodes: 128
  dagger_rounds: 6
  expert_share_decay: 0.5
  epochs: 30
  batch_size: 512
  learning_rate: 1.0e-3
  stop_weight: 1.0
  value_epochs: 5
  validation_episodes: 256
  prefer: smoothest
clone_regulariser:
  weight: 1.0
  epochs: 1
train_env_config:
  oversample_outcomes: [discontinuous, reduced_speed]
  oversample_share: 0.3
