"""The task layer: what parallel parking *is* for every env, agent and report.

Between the simulation (:mod:`park_env.sim`) and the environments (:mod:`park_env.envs`):

* :mod:`~park_env.task.success`: the success tolerance (when the goal counts as reached);
* :mod:`~park_env.task.suites`: the evaluation suites (seeded scene and disturbance
  distributions, held-out evaluation seeds);
* :mod:`~park_env.task.metrics`: the benchmark's metrics and goal tests, on arrays and as
  kernels the batched step calls;
* :mod:`~park_env.task.tracking`, :mod:`~park_env.task.tracking_kernels`: the path tracker
  (reference batches, nearest-ahead search, tracking errors and progress);
* :mod:`~park_env.task.named_scenes`: scenes that reproduce each outcome of the planner;
* :mod:`~park_env.task.ladder`: the difficulty ladder of env-config overrides.

Modules here import :mod:`park_env.core` and :mod:`park_env.sim` only (no gymnasium, pygame
or matplotlib); ``docs/architecture.md`` lists what each layer may import.
"""
