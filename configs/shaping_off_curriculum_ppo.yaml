# Free parking (park_env/ParallelParking-v0) with expert reference shaping off (reward.reference_shaping = 0.0)
# and a reverse curriculum: training episodes start on the expert's path near the goal, and
# further back each time a rollout's training episodes park at least 40 % of the time (the
# validation episodes start at the scene's start pose, the benchmark's task).
# One of the pair behind results/learned/shaping_curves.png (3 seeds each).
name: shaping_off_curriculum_ppo
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  reward:
    reference_shaping: 0.0
n_envs: 64
vectorised: batched
total_timesteps: 20000000
seed: 0
torch_threads: 1
policy:
  net_arch: [64, 64]
  activation: tanh
  log_std_init: -0.5
hyperparams:
  learning_rate: 3.0e-4
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
eval_freq: 250000
eval_episodes: 32
eval_envs: 32
curriculum:
  start_share: [0.9, 0.97]
  step: 0.05
  advance_at: 0.4
  min_episodes: 32
