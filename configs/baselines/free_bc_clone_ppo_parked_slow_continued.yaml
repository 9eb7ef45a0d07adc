# Free parking with demonstrations, second stage after free_bc_clone_ppo_parked_slow.yaml (seed k
# from that config's seed k): the shipped second stage (free_bc_clone_ppo_parked_continued.yaml:
# PPO from the start pose at learning rate 1e-4, a training collision penalty of 30, held near
# the policy it starts from) with the slow-time entry in the observation. Unlike the shipped
# stage it keeps the task's excess-curvature-rate term (train_env_config's reward now merges
# with the task's) and validates on 256 scenes (with 64 the first stage's 0.94-0.98 was never
# beaten, and every seed kept the policy it started from).
#   park-bench sweep --config configs/baselines/free_bc_clone_ppo_parked_slow_continued.yaml --seeds 0-2
name: free_bc_clone_ppo_parked_slow_continued
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  observe_parked_size: true
  observe_slow_time: true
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
init_policy: results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed{seed}.zip
clone_regulariser:
  weight: 1.0
  epochs: 1
train_env_config:
  reward:
    collision_penalty: 30.0
