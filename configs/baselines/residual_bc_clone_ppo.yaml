# Residual RL fine-tuning on the disturbed suite: the shipped residual's behaviour-cloned start
# (configs/residual_ppo_bc.yaml: BC + 4 DAgger rounds from the privileged wheelbase teacher,
# the odometry's curvature-gain entry observed), then PPO held near the clone
# (clone_regulariser) for 1 M env steps, the speed residual frozen at 0 as in the clone. The
# checkpoint shipped is the validation's best success rate minus collision rate (the clone,
# validated before RL, is a candidate).
name: residual_bc_clone_ppo
algo: ppo
env_id: park_env/ParallelParkingResidual-v0
env_config:
  suite: disturbed
  observe_curvature_gain: true
n_envs: 64
vectorised: batched
total_timesteps: 1000000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -2.5
  zero_init_action: true
  frozen_actions: [0]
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
eval_freq: 250000
eval_episodes: 64
eval_envs: 32
select_by: success
bc:
  n_envs: 64
  episodes: 128
  dagger_rounds: 4
  expert_share_decay: 0.5
  epochs: 30
  batch_size: 512
  learning_rate: 1.0e-3
  value_epochs: 5
  validation_episodes: 64
clone_regulariser:
  weight: 1.0
  epochs: 1
