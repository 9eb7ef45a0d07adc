# Goal-conditioned free parking with TQC (sb3-contrib) and hindsight experience replay, the
# family that solves highway-env's parking-v0 (about 90 % training success in 20 k steps
# there; the same 20 k env steps here). Four single envs in one process. Run at a rung of the
# difficulty ladder (park_env.task.ladder): `level` sets the training and validation episodes'
# start and tolerance: near_goal_loose, the loose tolerance (at near_goal, the contract's, it
# parked 4 of 64 and learned to farm the goal bonus: goal_her_tqc_stop.yaml). Three seeds:
#   park-bench sweep --config configs/baselines/goal_her_tqc.yaml --seeds 0-2
name: goal_her_tqc
algo: tqc
env_id: park_env/ParallelParkingGoal-v0
env_config:
  suite: standard
level: near_goal_loose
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
