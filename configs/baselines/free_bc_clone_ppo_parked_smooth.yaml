# Free parking with demonstrations, second stage with an action-smoothness term: the second
# stage of free_bc_clone_ppo_parked_continued.yaml (seed k from free_bc_clone_ppo_parked.yaml's
# seed k) with the deterministic actions of consecutive steps held close (action_smoothness,
# CAPS' temporal term), aimed at the period-2 speed cycle in which a third of the free
# policies' validation failures end (results/baselines/README.md), validation on 256 scenes.
name: free_bc_clone_ppo_parked_smooth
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
  learning_rate: 1.0e-4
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
init_policy: results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed{seed}.zip
clone_regulariser:
  weight: 1.0
  epochs: 1
action_smoothness:
  weight: 5.0
  epochs: 1
train_env_config:
  reward:
    collision_penalty: 30.0
