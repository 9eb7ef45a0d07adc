# Free task with demonstrations, a fourth stage that lets go of the clone: from the shipped
# backplay policy (free_bc_clone_ppo_backplay.yaml), training episodes started along the
# expert's whole path (demonstration states) as in backplay, with the tracking recipe's
# training aids (the progress reward along the expert's path, the piece bonus at the gear
# change, episodes ended 0.25 m off the path, collision penalty 3) and PPO's ordinary step
# sizes instead of the fine-tuning stages' (no clone regulariser, no KL stop, learning rate
# 1e-4 falling to 0, clip 0.2), exploration noise reset to log-std -1.5. Validation and the
# sidecar: the free task from the start pose, no reference at run time.
#   park-bench train --config configs/baselines/free_bc_clone_ppo_release.yaml
name: free_bc_clone_ppo_release
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  reward:
    excess_curvature_rate: 1.0
train_env_config:
  progress_along_reference: true
  track_error_limit: 0.25
  start_share: [0.0, 0.97]
  reward:
    excess_curvature_rate: 1.0
    reference_shaping: 1.0
    collision_penalty: 3.0
    piece_bonus: 5.0
n_envs: 128
vectorised: batched
total_timesteps: 8000000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -3.0
hyperparams:
  learning_rate: 1.0e-4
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
init_policy: results/baselines/runs/free_bc_clone_ppo_backplay_seed0.zip
init_log_std: [-1.5, -1.5]
