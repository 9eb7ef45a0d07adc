# Free parking with the expert's demonstrations inside RL, fourth stage: the shipped backplay
# policy (free_bc_clone_ppo_backplay) trained on with the tracking env's reward in its training
# episodes (progress_along_reference: metres gained along the expert's path, and a piece bonus
# of 5 at the gear change), the free env's observation (no reference, no planner at run time).
# The free env's default progress term, the decrease of the goal distance, charges the forward
# straight that every manoeuvre starts with and says nothing about where to change gear; the
# reference is known when training, so the reward can say it. Starts along the whole path
# (backplay), held near the policy it starts from; validation and the table from the scene's
# start pose with the default reward, as always.
# Result: validation 0.86-0.92 over its 3 M steps against 0.92 at its start, so select_by
# kept the starting policy: no gain (results/baselines/README.md).
#   park-bench train --config configs/baselines/free_bc_clone_ppo_reference.yaml
name: free_bc_clone_ppo_reference
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  reward:
    excess_curvature_rate: 1.0
train_env_config:
  progress_along_reference: true
  reward:
    excess_curvature_rate: 1.0
    reference_shaping: 1.0
    piece_bonus: 5.0
n_envs: 64
vectorised: batched
total_timesteps: 3000000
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
init_policy: results/baselines/runs/free_bc_clone_ppo_backplay_seed0.zip
clone_regulariser:
  weight: 1.0
  epochs: 1
curriculum:
  start_share: [0.0, 0.97]
