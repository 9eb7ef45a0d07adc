# Tracking RL from scratch, second stage of tracking_ppo_uniform.yaml: each seed's selected
# policy trained on with a strong excess-curvature-rate term, so that it steers no more sharply
# per metre than the expert's plans (the two-stage recipe's policies parked 97-99 % of the
# held-out scenes with a `max_curv_rate` of 1.15-1.21 m^-2 against the expert's 0.81; its term,
# weight 1 beyond 0.8 m^-2, costs about 0.01 a step at 1.2 m^-2, a third of a step's progress at
# cruise speed, so it barely counted). Here weight 10 beyond 0.7 m^-2; starts along the whole
# path as in the first stage, the policy's own exploration noise, a small learning rate falling
# to 0. After the first stage's sweep:
#   park-bench sweep --config configs/baselines/tracking_ppo_smooth.yaml --seeds 0-2
name: tracking_ppo_smooth
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  start_share: [0.0, 0.97]
  reward:
    collision_penalty: 3.0
    piece_bonus: 5.0
    excess_curvature_rate: 10.0
    curvature_rate_limit: 0.7
n_envs: 128
vectorised: batched
total_timesteps: 3000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -0.5
hyperparams:
  learning_rate: 1.0e-4
  learning_rate_schedule: linear
  n_steps: 128
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
eval_freq: 500000
eval_episodes: 64
eval_envs: 64
select_by: success
init_policy: results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed{seed}.zip
