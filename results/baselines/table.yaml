# Rows of the RL baseline table (scripts/baselines_table.py). Each policy is an SB3 model file
# with its sidecar; "driver: expert" is the planner's plan tracked from the level's start.
- {algorithm: expert (reference), task: tracking, level: near_goal, driver: expert}
- {algorithm: expert (reference), task: tracking, level: reversing, driver: expert}
- {algorithm: expert (reference), task: tracking, level: start, driver: expert}
- {algorithm: expert (reference), task: residual, level: start_disturbed, driver: expert}
- algorithm: BC + DAgger clone (reference, 0 RL steps)
  task: tracking
  level: start
  policies: [results/policies/tracking_ppo_bc_seed0.zip]
  records: [results/policies/tracking_ppo_bc_seed0.run.json]
- algorithm: BC + DAgger residual clone (reference, 0 RL steps)
  task: residual
  level: start_disturbed
  policies: [results/policies/residual_ppo_bc_seed0.zip]
  records: [results/policies/residual_ppo_bc_seed0.run.json]
- algorithm: PPO + reverse curriculum (from scratch)
  task: tracking
  level: near_goal
  policies: [results/policies/tracking_ppo_curriculum_seed0.zip]
- algorithm: PPO + reverse curriculum (from scratch)
  task: tracking
  level: reversing
  policies: [results/policies/tracking_ppo_curriculum_seed0.zip]
- algorithm: PPO + reverse curriculum (from scratch)
  task: tracking
  level: start
  policies: [results/policies/tracking_ppo_curriculum_seed0.zip]
  records: [results/policies/tracking_ppo_curriculum_seed0.run.json]
