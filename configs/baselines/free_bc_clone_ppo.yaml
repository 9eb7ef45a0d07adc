# Free parking (ParallelParking-v0: no planner, no reference, no privileged information at run
# time) with the expert's demonstrations inside RL: behaviour cloning with DAgger rounds from
# the expert tracker, then PPO fine-tuning held near the clone (clone_regulariser: after every
# PPO update a proximal step on the squared distance to the frozen clone's action) with the
# excess-curvature-rate reward term on (steering while creeping costs, steering at rest does
# not). The checkpoint shipped is the validation's best success rate minus collision rate.
name: free_bc_clone_ppo
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  reward:
    excess_curvature_rate: 1.0
n_envs: 64
vectorised: batched
total_timesteps: 1000000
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
eval_episodes: 64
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
  stop_weight: 100.0
  value_epochs: 5
  validation_episodes: 64
  prefer: smoothest
clone_regulariser:
  weight: 1.0
  epochs: 1
