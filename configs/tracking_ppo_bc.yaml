# Tracking: follow the expert's β-spline reference in the tracking env (standard suite).
# Behaviour cloning from the expert tracker with DAgger rounds, a value net fitted to the
# collected returns, then PPO fine-tuning with a small exploration std.
name: tracking_ppo_bc
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
n_envs: 64
vectorised: batched
total_timesteps: 1500000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -2.0
  zero_init_action: false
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
eval_episodes: 64
eval_envs: 32
bc:
  n_envs: 64
  episodes: 128
  dagger_rounds: 3
  expert_share_decay: 0.5
  epochs: 10
  batch_size: 512
  learning_rate: 1.0e-3
  value_epochs: 5
