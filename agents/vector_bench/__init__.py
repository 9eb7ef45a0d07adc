"""Throughput of the batched vector env, measured for ``scripts/bench_vector.py``.

* :mod:`~agents.vector_bench.env_steps`: env steps per second of highway-env's ``parking-v0``,
  the single env and :class:`park_env.envs.vector.ParkingVecEnv` with N scenes, best of
  round-robin rounds;
* :mod:`~agents.vector_bench.turnover`: the batched envs under episode turnover, resets read
  from a plan bank or planned;
* :mod:`~agents.vector_bench.ppo`: SB3 PPO training steps per second on ``SubprocVecEnv``
  against ``ParkingVecEnv``;
* :mod:`~agents.vector_bench.report`: the report ``bench.md`` and the verdicts against the
  targets of :mod:`~agents.vector_bench.targets`.
"""
