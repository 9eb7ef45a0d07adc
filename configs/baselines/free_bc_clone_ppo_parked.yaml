# Free parking (ParallelParking-v0: no planner, no reference, no privileged information at run
# time) with the expert's demonstrations inside RL, in one run: behaviour cloning with DAgger
# rounds from the expert tracker, then PPO held near the clone (clone_regulariser) from the
# start pose. Two changes from free_bc_clone_ppo.yaml make the clone park: the observation adds
# the parked cars' size (observe_parked_size; the expert's reversing point depends on it, and
# from the scene entries alone a network predicts that point only to 0.13 L, median:
# results/baselines/reversing_point.md), and the stop samples weigh 1, not 100 (at the
# reversing point the expert's "stand" tick and its "set off in reverse" tick share one
# observation; weighted 100 to 1 the clone learns to stand there for good).
#   park-bench sweep --config configs/baselines/free_bc_clone_ppo_parked.yaml --seeds 0-2
name: free_bc_clone_ppo_parked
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
  stop_weight: 1.0
  value_epochs: 5
  validation_episodes: 64
  prefer: smoothest
clone_regulariser:
  weight: 1.0
  epochs: 1
