# Free parking with demonstrations, second stage: the policy of free_bc_clone_ppo_parked.yaml
# (init_policy: seed k trains on from that config's seed k, e.g. --set init_policy=...seed1.zip)
# trained on with its episodes started from demonstration states (backplay: stopped on the
# expert's path, a share drawn from [0, 0.97] of it driven, so that the end of the manoeuvre is
# practised as often as its start) and a collision penalty of 30 in training (10 in the env's
# default reward); validation from the start pose, held near the policy it starts from.
name: free_bc_clone_ppo_parked_backplay
algo: ppo
env_id: park_env/ParallelParking-v0
env_config:
  suite: standard
  observe_parked_size: true
  reward:
    excess_curvature_rate: 1.0
n_envs: 64
vectorised: batched
total_timesteps: 2000000
seed: 0
torch_threads: 1
policy:
  net_arch: [256, 256]
  activation: relu
  log_std_init: -3.0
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
eval_envs: 64
select_by: success
init_policy: results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed0.zip
clone_regulariser:
  weight: 1.0
  epochs: 1
train_env_config:
  start_share: [0.0, 0.97]
  reward:
    collision_penalty: 30.0
