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
- algorithm: PPO from scratch, reverse curriculum, stage 1 (final policy, stalled at 40 %)
  task: tracking
  level: start
  policies: [results/baselines/runs/tracking_ppo_curriculum_seed0.final.zip]
  records: [results/baselines/runs/tracking_ppo_curriculum_seed0.run.json]
- algorithm: PPO from scratch, stage 2 (whole-path starts, speed noise reset; constant LR, no curvature-rate term), earlier recipe
  task: tracking
  level: start
  policies: [results/baselines/runs/tracking_ppo_curriculum_continued_constlr_seed0.zip]
  records: [results/baselines/runs/tracking_ppo_curriculum_continued_constlr_seed0.run.json]
- algorithm: the same earlier stage 2, seed 1 (from the same stage 1)
  task: tracking
  level: start
  policies: [results/baselines/runs/tracking_ppo_curriculum_continued_seed1.zip]
  records: [results/baselines/runs/tracking_ppo_curriculum_continued_seed1.run.json]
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
- algorithm: BC + DAgger, then PPO held near the clone (demonstrations)
  task: free
  level: start
  policies: [results/baselines/runs/free_bc_clone_ppo_seed0.zip]
  records: [results/baselines/runs/free_bc_clone_ppo_seed0.run.json]
- algorithm: the same, RL continued to 4 M steps in all (demonstrations)
  task: free
  level: start
  policies: [results/baselines/runs/free_bc_clone_ppo_continued_seed0.zip]
  records: [results/baselines/runs/free_bc_clone_ppo_continued_seed0.run.json]
- algorithm: the same, 3 M more steps from demonstration states (backplay), shipped
  task: free
  level: start
  policies: [results/baselines/runs/free_bc_clone_ppo_backplay_seed0.zip]
  records: [results/baselines/runs/free_bc_clone_ppo_backplay_seed0.run.json]
- algorithm: PPO from scratch, two stages, 3 seeds (stage 1 with collision penalty 10, log-std -1.5, 8 M; stage 2 with decaying LR and the excess curvature-rate term, 15 M)
  task: tracking
  level: start
  policies: [results/baselines/sweeps/tracking_ppo_curriculum_continued_cp10/tracking_ppo_curriculum_continued_seed0.zip, results/baselines/sweeps/tracking_ppo_curriculum_continued_cp10/tracking_ppo_curriculum_continued_seed1.zip, results/baselines/sweeps/tracking_ppo_curriculum_continued_cp10/tracking_ppo_curriculum_continued_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_curriculum_continued_cp10/tracking_ppo_curriculum_continued_seed0.run.json, results/baselines/sweeps/tracking_ppo_curriculum_continued_cp10/tracking_ppo_curriculum_continued_seed1.run.json, results/baselines/sweeps/tracking_ppo_curriculum_continued_cp10/tracking_ppo_curriculum_continued_seed2.run.json]
- algorithm: the same stage 2 from the earlier 17.7 M stage-1 run (seed 0)
  task: tracking
  level: start
  policies: [results/baselines/runs/tracking_ppo_curriculum_continued_oldstage1_seed0.zip]
  records: [results/baselines/runs/tracking_ppo_curriculum_continued_oldstage1_seed0.run.json]
# TQC rows: their policies (3.5 MB each) are not committed; `park-bench sweep --config
# configs/baselines/goal_her_tqc.yaml configs/baselines/goal_her_tqc_stop.yaml --seeds 0-2`
# remakes them in runs/ (records, sidecars and sweep tables: results/baselines/sweeps/).
- algorithm: TQC + HER, default goal reward (3 seeds)
  task: goal
  level: near_goal_loose
  policies: [runs/sweep_goal_her_tqc/goal_her_tqc_seed0.zip, runs/sweep_goal_her_tqc/goal_her_tqc_seed1.zip, runs/sweep_goal_her_tqc/goal_her_tqc_seed2.zip]
  records: [results/baselines/sweeps/goal_her_tqc/goal_her_tqc_seed0.run.json, results/baselines/sweeps/goal_her_tqc/goal_her_tqc_seed1.run.json, results/baselines/sweeps/goal_her_tqc/goal_her_tqc_seed2.run.json]
- algorithm: TQC + HER, goal bonus only when stopped (goal_needs_stop, 3 seeds)
  task: goal
  level: near_goal
  policies: [runs/sweep_goal_her_tqc_stop/goal_her_tqc_stop_seed0.zip, runs/sweep_goal_her_tqc_stop/goal_her_tqc_stop_seed1.zip, runs/sweep_goal_her_tqc_stop/goal_her_tqc_stop_seed2.zip]
  records: [results/baselines/sweeps/goal_her_tqc_stop/goal_her_tqc_stop_seed0.run.json, results/baselines/sweeps/goal_her_tqc_stop/goal_her_tqc_stop_seed1.run.json, results/baselines/sweeps/goal_her_tqc_stop/goal_her_tqc_stop_seed2.run.json]
- algorithm: PPO from scratch, two stages, 3 seeds (stage 1 with training collision penalty 3, log-std -0.5, 6 M; stage 2 as above, 12 M)
  task: tracking
  level: start
  policies: [results/baselines/sweeps/tracking_ppo_curriculum_continued/tracking_ppo_curriculum_continued_seed0.zip, results/baselines/sweeps/tracking_ppo_curriculum_continued/tracking_ppo_curriculum_continued_seed1.zip, results/baselines/sweeps/tracking_ppo_curriculum_continued/tracking_ppo_curriculum_continued_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_curriculum_continued/tracking_ppo_curriculum_continued_seed0.run.json, results/baselines/sweeps/tracking_ppo_curriculum_continued/tracking_ppo_curriculum_continued_seed1.run.json, results/baselines/sweeps/tracking_ppo_curriculum_continued/tracking_ppo_curriculum_continued_seed2.run.json]
# SAC and the TQC progress rows: policies (3.5 MB each) not committed; remade in runs/ by
#   park-bench sweep --config configs/baselines/tracking_sac.yaml --seeds 0-2
#   park-bench sweep --config configs/baselines/goal_her_tqc_progress.yaml --seeds 0-2
- algorithm: SAC from scratch (3 seeds)
  task: tracking
  level: near_goal
  policies: [runs/sweep_tracking_sac/tracking_sac_seed0.zip, runs/sweep_tracking_sac/tracking_sac_seed1.zip, runs/sweep_tracking_sac/tracking_sac_seed2.zip]
  records: [results/baselines/sweeps/tracking_sac/tracking_sac_seed0.run.json, results/baselines/sweeps/tracking_sac/tracking_sac_seed1.run.json, results/baselines/sweeps/tracking_sac/tracking_sac_seed2.run.json]
- algorithm: TQC + HER, potential-based goal reward and the stopped bonus, HER with the step infos (3 seeds)
  task: goal
  level: near_goal
  policies: [runs/sweep_goal_her_tqc_progress/goal_her_tqc_progress_seed0.zip, runs/sweep_goal_her_tqc_progress/goal_her_tqc_progress_seed1.zip, runs/sweep_goal_her_tqc_progress/goal_her_tqc_progress_seed2.zip]
  records: [results/baselines/sweeps/goal_her_tqc_progress/goal_her_tqc_progress_seed0.run.json, results/baselines/sweeps/goal_her_tqc_progress/goal_her_tqc_progress_seed1.run.json, results/baselines/sweeps/goal_her_tqc_progress/goal_her_tqc_progress_seed2.run.json]
- algorithm: PPO from scratch, two stages, 3 seeds, stage 2 with the action mean bounded at ±2 and training collision penalty 3 (a negative result)
  task: tracking
  level: start
  policies: [results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/tracking_ppo_curriculum_continued_seed0.zip, results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/tracking_ppo_curriculum_continued_seed1.zip, results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/tracking_ppo_curriculum_continued_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/tracking_ppo_curriculum_continued_seed0.run.json, results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/tracking_ppo_curriculum_continued_seed1.run.json, results/baselines/sweeps/tracking_ppo_curriculum_continued_bound/tracking_ppo_curriculum_continued_seed2.run.json]
- algorithm: PPO from scratch, one stage, starts uniform along the whole path, piece bonus (3 seeds)
  task: tracking
  level: start
  policies: [results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed0.zip, results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed1.zip, results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed0.run.json, results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed1.run.json, results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed2.run.json]
- algorithm: the same, then 3 M steps with the excess curvature-rate term at weight 10 (3 seeds; seeds 1 and 2 kept their first-stage policy by validation)
  task: tracking
  level: start
  policies: [results/baselines/sweeps/tracking_ppo_smooth/tracking_ppo_smooth_seed0.zip, results/baselines/sweeps/tracking_ppo_smooth/tracking_ppo_smooth_seed1.zip, results/baselines/sweeps/tracking_ppo_smooth/tracking_ppo_smooth_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_smooth/tracking_ppo_smooth_seed0.run.json, results/baselines/sweeps/tracking_ppo_smooth/tracking_ppo_smooth_seed1.run.json, results/baselines/sweeps/tracking_ppo_smooth/tracking_ppo_smooth_seed2.run.json]
- algorithm: the one-stage policy of seed 2, then 3 M steps with the curvature-rate steps term (its final checkpoint, not the one validation selected)
  task: tracking
  level: start
  policies: [results/baselines/runs/tracking_ppo_smooth_steps_seed2.final.zip]
  records: [results/baselines/sweeps/tracking_ppo_smooth_steps/tracking_ppo_smooth_steps_seed2.run.json]
- algorithm: PPO from scratch, one stage, uniform starts, piece bonus, curvature-rate terms ramped in once it parks, checkpoint within 0.8 m⁻² (3 seeds; seed 2 shipped)
  task: tracking
  level: start
  policies: [results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed0.zip, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed1.zip, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed0.run.json, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed1.run.json, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed2.run.json]
- algorithm: the same recipe with the reward curriculum (3 seeds), from the reversing point
  task: tracking
  level: reversing
  policies: [results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed0.zip, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed1.zip, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed0.run.json, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed1.run.json, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed2.run.json]
- algorithm: the same recipe with the reward curriculum (3 seeds), near the goal
  task: tracking
  level: near_goal
  policies: [results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed0.zip, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed1.zip, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed2.zip]
  records: [results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed0.run.json, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed1.run.json, results/baselines/sweeps/tracking_ppo_uniform_smooth/tracking_ppo_uniform_smooth_seed2.run.json]
- algorithm: the one-stage recipe without the reward curriculum (3 seeds), near the goal
  task: tracking
  level: near_goal
  policies:
  - results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed0.zip
  - results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed1.zip
  - results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed2.zip
  records:
  - results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed0.run.json
  - results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed1.run.json
  - results/baselines/sweeps/tracking_ppo_uniform/tracking_ppo_uniform_seed2.run.json

- algorithm: BC + DAgger with the parked cars' size observed and stop samples weighted 1, then 2 M steps of PPO held near the clone, in one run (3 seeds; demonstrations)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked/free_bc_clone_ppo_parked_seed2.run.json]
- algorithm: the same, then 2 M steps from demonstration states (backplay) with a training collision penalty of 30 (3 seeds; demonstrations)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_backplay/free_bc_clone_ppo_parked_backplay_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_backplay/free_bc_clone_ppo_parked_backplay_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_backplay/free_bc_clone_ppo_parked_backplay_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_backplay/free_bc_clone_ppo_parked_backplay_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_backplay/free_bc_clone_ppo_parked_backplay_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_backplay/free_bc_clone_ppo_parked_backplay_seed2.run.json]
- algorithm: the one-run free recipe, then 2 M steps from the start pose with learning rate 1e-4 and a training collision penalty of 30 (3 seeds; seed 2 shipped)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_continued/free_bc_clone_ppo_parked_continued_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_continued/free_bc_clone_ppo_parked_continued_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_continued/free_bc_clone_ppo_parked_continued_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_continued/free_bc_clone_ppo_parked_continued_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_continued/free_bc_clone_ppo_parked_continued_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_continued/free_bc_clone_ppo_parked_continued_seed2.run.json]
- algorithm: the one-run free recipe with 30 % of the training episodes from the stop-and-steer and reduced-speed scenes, validated on 256 scenes (3 seeds; demonstrations)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_focus/free_bc_clone_ppo_parked_focus_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_focus/free_bc_clone_ppo_parked_focus_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_focus/free_bc_clone_ppo_parked_focus_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_focus/free_bc_clone_ppo_parked_focus_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_focus/free_bc_clone_ppo_parked_focus_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_focus/free_bc_clone_ppo_parked_focus_seed2.run.json]
- algorithm: the same, then the second stage (2 M steps from the start pose, learning rate 1e-4, training collision penalty 30, the same scenes oversampled; 3 seeds)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_focus_continued/free_bc_clone_ppo_parked_focus_continued_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_focus_continued/free_bc_clone_ppo_parked_focus_continued_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_focus_continued/free_bc_clone_ppo_parked_focus_continued_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_focus_continued/free_bc_clone_ppo_parked_focus_continued_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_focus_continued/free_bc_clone_ppo_parked_focus_continued_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_focus_continued/free_bc_clone_ppo_parked_focus_continued_seed2.run.json]
- algorithm: the one-run free recipe, then its second stage with consecutive actions held close (action_smoothness 5, CAPS' temporal term), validated on 256 scenes (3 seeds)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_smooth/free_bc_clone_ppo_parked_smooth_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_smooth/free_bc_clone_ppo_parked_smooth_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_smooth/free_bc_clone_ppo_parked_smooth_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_smooth/free_bc_clone_ppo_parked_smooth_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_smooth/free_bc_clone_ppo_parked_smooth_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_smooth/free_bc_clone_ppo_parked_smooth_seed2.run.json]
- algorithm: the one-run free recipe with the re-planning teacher (bc.teacher replan; 3 seeds; demonstrations)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_replan/free_bc_clone_ppo_parked_replan_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_replan/free_bc_clone_ppo_parked_replan_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_replan/free_bc_clone_ppo_parked_replan_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_replan/free_bc_clone_ppo_parked_replan_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_replan/free_bc_clone_ppo_parked_replan_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_replan/free_bc_clone_ppo_parked_replan_seed2.run.json]
- algorithm: the one-run free recipe with the slow-time entry observed (observe_slow_time; 3 seeds; demonstrations)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_slow/free_bc_clone_ppo_parked_slow_seed2.run.json]
- algorithm: the same, then the second stage (2 M steps from the start pose, learning rate 1e-4, training collision penalty 30, validated on 256 scenes; 3 seeds)
  task: free
  level: start
  policies: [results/baselines/sweeps/free_bc_clone_ppo_parked_slow_continued/free_bc_clone_ppo_parked_slow_continued_seed0.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_slow_continued/free_bc_clone_ppo_parked_slow_continued_seed1.zip, results/baselines/sweeps/free_bc_clone_ppo_parked_slow_continued/free_bc_clone_ppo_parked_slow_continued_seed2.zip]
  records: [results/baselines/sweeps/free_bc_clone_ppo_parked_slow_continued/free_bc_clone_ppo_parked_slow_continued_seed0.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_slow_continued/free_bc_clone_ppo_parked_slow_continued_seed1.run.json, results/baselines/sweeps/free_bc_clone_ppo_parked_slow_continued/free_bc_clone_ppo_parked_slow_continued_seed2.run.json]
