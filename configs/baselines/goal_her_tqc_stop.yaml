# TQC + HER (as goal_her_tqc.yaml) at near_goal, the contract's tolerance, with the goal
# reward's bonus paid only when the vehicle is stopped in the goal (goal_needs_stop, training
# episodes only): under the default goal reward the bonus comes in every step inside the goal
# box, and TQC learned to drive through it and end the episode in a collision (4 of 64
# parked). Three seeds:
#   park-bench sweep --config configs/baselines/goal_her_tqc_stop.yaml --seeds 0-2
name: goal_her_tqc_stop
algo: tqc
env_id: park_env/ParallelParkingGoal-v0
env_config:
  suite: standard
level: near_goal
train_env_config:
  goal_needs_stop: true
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
