# Residual by PPO: bounded corrections on top of the expert, trained on the disturbed suite.
# Not shipped (results/learned/residual_ppo/: 3 collisions against the expert's 4 of 200); the
# shipped residual is residual_ppo_bc.yaml, cloned from a teacher that knows the wheelbase.
# The speed residual is frozen at 0 (PolicyConfig.frozen_actions: the expert's tracker stalls
# at a stop under any small speed bias); the steering-rate residual's output layer starts at
# zero and its std at e^-2.5 ≈ 0.08 of the residual range (itself 0.25 of the action range),
# so the initial policy is the expert.
name: residual_ppo
algo: ppo
env_id: park_env/ParallelParkingResidual-v0
env_config:
  suite: disturbed
n_envs: 64
vectorised: batched
total_timesteps: 3000000
seed: 0
torch_threads: 1
policy:
  net_arch: [64, 64]
  activation: tanh
  log_std_init: -2.5
  zero_init_action: true
  frozen_actions: [0]  # steering-rate residual only; the expert keeps the speed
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
eval_freq: 300000
eval_episodes: 64
eval_envs: 32
