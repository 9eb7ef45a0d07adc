# TQC + HER (as goal_her_tqc_stop.yaml: near_goal, the contract's tolerance, the bonus only
# when stopped in the goal) with the potential-based distance term (goal_reward: progress,
# training episodes only): the default term charges the pose distance in every step, so a
# collision that ends an episode early costs less than a careful approach (with
# goal_needs_stop 0.13 / 0 / 0 parked); the progress term pays the distance closed instead,
# whatever the episode's length. Three seeds:
#   park-bench sweep --config configs/baselines/goal_her_tqc_progress.yaml --seeds 0-2
name: goal_her_tqc_progress
algo: tqc
env_id: park_env/ParallelParkingGoal-v0
env_config:
  suite: standard
level: near_goal
train_env_config:
  goal_needs_stop: true
  goal_reward: progress
n_envs: 4
vectorised: dummy
total_timesteps: 20000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
hyperparams:
  learning_rate: 1.0e-3
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 512
  tau: 0.05
  gamma: 0.95
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  top_quantiles_to_drop_per_net: 2
her:
  n_sampled_goal: 4
  goal_selection_strategy: future
eval_freq: 5000
eval_episodes: 32
eval_envs: 8
select_by: success
