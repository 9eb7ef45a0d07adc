# Tracking RL from scratch in one stage: PPO on 128 batched scenes of the tracking env with
# training starts drawn uniformly along the expert's whole path (the forward straight, the gear
# change and the reverse into the slot, all from the first update), instead of the two-stage
# recipe's reverse curriculum (tracking_ppo_curriculum*.yaml), which learns the reverse part
# first and must then unlearn reversing along the forward straight and learn its steering law
# there. The piece bonus (reward.piece_bonus, paid when the progress point moves on to the
# next piece: the gear change) marks the reversing point; training episodes end 0.25 m off the
# path (lateral and along: driving the wrong way ends them); the training collision penalty 3
# and log-std -0.5 of the first stage. Validation from the start pose, default reward.
#   park-bench sweep --config configs/baselines/tracking_ppo_uniform.yaml --seeds 0-2
name: tracking_ppo_uniform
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
n_envs: 128
vectorised: batched
total_timesteps: 15000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -0.5
hyperparams:
  learning_rate: 3.0e-4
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
