# The 12-round tracking run of results/learned/results.md: the then shipped tracking config
# with bc.dagger_rounds 12 (was 8) and bc.prefer smoothest; 0.5 M PPO steps after the warm start.
# Tracking: follow the expert's β-spline reference in the tracking env (standard suite).
# Behaviour cloning from the expert tracker with DAgger rounds (the cloned policy drives more
# and more of each round while the expert labels every state; the round that parks best on
# the validation scenes is kept; the expert's stops weigh 100 in the fit, so the clone stands
# still where the expert does), a value net fitted to the collected returns, then PPO
# fine-tuning with a small learning rate and exploration std (the validation picks the
# checkpoint, the warm start included).
name: tracking_ppo_bc
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
n_envs: 64
vectorised: batched
total_timesteps: 500000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -3.0
  zero_init_action: false
hyperparams:
  learning_rate: 3.0e-5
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
eval_freq: 125000
eval_episodes: 128
eval_envs: 32
bc:
  n_envs: 64
  episodes: 128
  dagger_rounds: 12
  expert_share_decay: 0.5
  epochs: 30
  batch_size: 512
  learning_rate: 1.0e-3
  stop_weight: 100.0
  value_epochs: 5
  validation_episodes: 64
  prefer: smoothest
