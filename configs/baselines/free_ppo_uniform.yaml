# Free parking by RL from scratch, no demonstrations, no planner at run time: the one-stage
# recipe of tracking_ppo_uniform.yaml on the free env, whose observation has no reference. Its
# training episodes pay the tracking env's reward (progress_along_reference: metres gained
# along the expert's path, the piece bonus at the gear change, the reference shaping): the
# plan is known when training, never observed. Starts uniform along the expert's whole path;
# validation from the start pose with the free env's default reward.
# A probe so far: seed 0 stopped at 4 M steps with validation 0 throughout and a flat return
# (the tracking env's run of the same recipe had begun to park by then); results/baselines.
#   park-bench sweep --config configs/baselines/free_ppo_uniform.yaml --seeds 0-2
name: free_ppo_uniform
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
train_env_config:
  progress_along_reference: true
  track_error_limit: 0.25
  start_share: [0.0, 0.97]
  reward:
    collision_penalty: 3.0
    piece_bonus: 5.0
    reference_shaping: 1.0
n_envs: 128
vectorised: batched
total_timesteps: 15000000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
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
