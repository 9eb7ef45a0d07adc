# Free parking with the expert's demonstrations inside RL, third stage: the shipped
# clone-regularised PPO policy (free_bc_clone_ppo_continued) trained on with its episodes
# started from demonstration states ("backplay": stopped on the expert's path, a share drawn
# uniformly from [0, 0.97] of it already driven), so that the last metres of the manoeuvre,
# where its failures end, are practised as often as the first; validation and the table from
# the scene's start pose, as always. Still held near the clone it started from.
name: free_bc_clone_ppo_backplay
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  reward:
    excess_curvature_rate: 1.0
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
init_policy: results/baselines/runs/free_bc_clone_ppo_continued_seed0.zip
clone_regulariser:
  weight: 1.0
  epochs: 1
curriculum:
  start_share: [0.0, 0.97]
