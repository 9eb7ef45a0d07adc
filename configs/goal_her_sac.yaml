# Goal-conditioned free parking with SAC and hindsight experience replay (HER relabels the
# desired goal with poses reached later in the episode). Single envs in one process (the goal
# envs have no batched version). Smoke-tested, not a shipped policy.
name: goal_her_sac
algo: sac
env_id: park_env/ParallelParkingGoal-v0
env_config:
  suite: standard
n_envs: 4
vectorised: dummy
total_timesteps: 200000
seed: 0
torch_threads: 1
policy:
  net_arch: [64, 64]
  activation: relu
hyperparams:
  learning_rate: 3.0e-4
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 256
  tau: 0.005
  gamma: 0.98
  train_freq: 1
  gradient_steps: 2
  ent_coef: auto
her:
  n_sampled_goal: 4
  goal_selection_strategy: future
eval_freq: 20000
eval_episodes: 8
eval_envs: 4
