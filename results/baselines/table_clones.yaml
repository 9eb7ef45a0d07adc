# Rows appended to the table after the runs that produce them (scripts/baselines_table.py
# --append): the RL residual's own starting clone, and the free-env demonstration run.
- algorithm: BC + DAgger residual clone (the RL run's start, 0 RL steps)
  task: residual
  level: start_disturbed
  policies: [results/baselines/runs/residual_bc_clone_seed0.zip]
  records: [results/baselines/runs/residual_bc_clone_seed0.run.json]
- algorithm: BC + DAgger, then PPO held near the clone (demonstrations)
  task: free
  level: start
  policies: [results/policies/free_bc_clone_ppo_seed0.zip]
  records: [results/policies/free_bc_clone_ppo_seed0.run.json]
- algorithm: the same, RL continued to 4 M steps in all (demonstrations)
  task: free
  level: start
  policies: [results/policies/free_bc_clone_ppo_continued_seed0.zip]
  records: [results/policies/free_bc_clone_ppo_continued_seed0.run.json]
