# Rows of the RL baseline table (scripts/baselines_table.py). Each policy is an SB3 model file
# with its sidecar; "driver: expert" is the planner's plan tracked from the level's start.
# A row's `episodes` overrides --episodes (held-out scenes eval_seed(0 ... episodes - 1)).
- {algorithm: expert (reference), task: tracking, level: near_goal, driver: expert}
- {algorithm: expert (reference), task: tracking, level: reversing, driver: expert}
- {algorithm: expert (reference), task: tracking, level: start, driver: expert}
- {algorithm: expert (reference), task: residual, level: start_disturbed, driver: expert}
- algorithm: BC + DAgger tracking clone, shipped (reference, 0 RL steps)
  task: tracking
  level: start
  policies: [results/policies/tracking_ppo_bc_seed0.zip]
  records: [results/policies/tracking_ppo_bc_seed0.run.json]
- algorithm: TQC + HER (20 k steps)
  task: goal
  level: near_goal
  policies: [results/baselines/runs/goal_her_tqc_seed0.zip]
  records: [results/baselines/runs/goal_her_tqc_seed0.run.json]
- algorithm: BC + DAgger residual clone, shipped (reference, 0 RL steps)
  task: residual
  level: start_disturbed
  policies: [results/policies/residual_ppo_bc_seed0.zip]
  records: [results/policies/residual_ppo_bc_seed0.run.json]
- algorithm: BC residual, then PPO held near the clone
  task: residual
  level: start_disturbed
  policies: [results/policies/residual_bc_clone_ppo_seed0.zip]
  records: [results/policies/residual_bc_clone_ppo_seed0.run.json]
