# Residual with a privileged teacher: the policy learns, by DAgger, the steering correction that
# turns the expert's command into the one the same tracker would give if it knew the plant's
# wheelbase (agents.bc.PlantWheelbaseTeacher; the disturbed suite's wheelbase is 0.92-1.08 x the
# model's). The policy does not see the plant's wheelbase; it sees the odometry's estimate of the
# curvature gain (env_config.observe_curvature_gain, park_env.sim.odometry). Round 0: the expert
# with the teacher's residual drives; in round k the policy drives with probability 1 - 0.5^k
# per step; every state is labelled by the teacher. The round that parks best on the 64
# validation scenes is kept. The output layer starts at zero (the expert) and the speed
# residual is frozen at 0 (the expert keeps the speed). A 256-256 ReLU net: a 64-64 tanh net
# had the same validation and evaluation on disturbed, but its imperfect zero at gain 1 left
# the final lateral error on standard 0.7 mm above the expert's (beyond the interval). No RL
# steps; the PPO hyperparameters apply to --total-steps N.
name: residual_ppo_bc
algo: ppo
env_id: park_env/ParallelParkingResidual-v0
env_config:
  suite: disturbed
  observe_curvature_gain: true
n_envs: 64
vectorised: batched
total_timesteps: 0
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -2.5
  zero_init_action: true
  frozen_actions: [0]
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
bc:
  n_envs: 64
  episodes: 128
  dagger_rounds: 4
  expert_share_decay: 0.5
  epochs: 30
  batch_size: 512
  learning_rate: 1.0e-3
  value_epochs: 0
  validation_episodes: 64
