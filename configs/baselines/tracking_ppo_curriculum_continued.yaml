# Tracking RL from scratch, second stage: each seed's first-stage final policy
# (tracking_ppo_curriculum.yaml: PPO from scratch, reverse curriculum from 90 % of the path
# back to the reversing piece, where it stalls driving the forward straight in reverse: its
# speed log-std falls to about -3, too little noise to find the other gear;
# results/baselines/README.md) trained on with starts drawn from the whole path (the forward
# straight included), the speed's exploration noise reset to log-std 0 (init_log_std; -1 was
# not enough: runs/..._lownoise_seed0.run.json), a learning rate falling linearly to 0 (with
# a constant one validation swung between 0.8 and 0.98), and in training episodes the excess
# curvature-rate term beyond 0.8 m^-2 (the expert's plans stay below the steering-rate limit;
# a policy that steers faster than them while driving pays for it), and the action mean held
# within +-2 (action_bound): stage 1 leaves the speed mean at -2.3 to -2.6, outside the action
# box [-1, 1], where clipping makes almost every sample the same full-speed reverse: no
# gradient towards the other gear, and without the bound two of three seeds drifted further
# out (-3.4, -3.9) and never learned the gear change in 12 M steps. At +-2 with the noise
# reset a sixth of the samples fall inside the box. A bound at +-1 cost the training success
# of the first million steps (0.4 -> 0.1, probes at log-std 0, -1 and -1.5); at +-1 with
# weight 0.01 and at +-2 the 5 M-step probes reached 0.56-0.63 (results/baselines/README.md).
# With the mean back in reach of 0, standing still became the safe bet as in stage 1 (a full
# sweep at the default collision penalty 10: seed 0's episodes ran to the limit at -4.5 from
# 4 M steps on, success 0.01): the training collision penalty is 3, as in stage 1.
# Three seeds, after the first stage's sweep:
#   park-bench sweep --config configs/baselines/tracking_ppo_curriculum_continued.yaml --seeds 0-2
name: tracking_ppo_curriculum_continued
algo: ppo
env_id: park_env/ParallelParkingTrack-v0
env_config:
  suite: standard
train_env_config:
  track_error_limit: 0.25
  reward:
    collision_penalty: 3.0
    excess_curvature_rate: 1.0
    curvature_rate_limit: 0.8
n_envs: 128
vectorised: batched
total_timesteps: 12000000
seed: 0
torch_threads: 1
policy:
  net_arch: [128, 128]
  activation: tanh
  log_std_init: -1.5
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
init_policy: runs/sweep_tracking_ppo_curriculum/tracking_ppo_curriculum_seed{seed}/final_model.zip
init_log_std: [0.0, -2.0]
action_bound:
  weight: 1.0
  limit: 2.0
  epochs: 1
curriculum:
  start_share: [0.0, 0.97]
  step: 0.05
  advance_at: 0.85
  min_episodes: 512
