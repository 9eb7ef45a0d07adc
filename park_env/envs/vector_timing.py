"""Steps per second of gymnasium vector envs, measured round-robin so that load from other jobs
on a shared machine falls on every env alike (compare them as ratios within one run)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np


@dataclass
class VectorTiming:
    """One env's rounds: env steps per second (scenes × calls / s) of each round."""

    name: str
    num_envs: int
    rates: list[float] = field(default_factory=list)

    @property
    def best(self) -> float:
        return max(self.rates)


def step_rate(venv: gym.vector.VectorEnv, calls: int, seed: int) -> float:
    """Env steps per second of ``calls`` step calls with seeded uniform actions in [-1, 1]
    (autoresets included); the reset before them is not timed."""
    if isinstance(calls, bool) or not isinstance(calls, int) or calls < 1:
        raise ValueError(f"calls must be an integer >= 1, got {calls!r}")
    rng = np.random.default_rng(seed)
    shape = venv.action_space.shape or ()
    actions = rng.uniform(-1.0, 1.0, (calls, *shape)).astype(np.float32)
    venv.reset(seed=seed)
    start = time.perf_counter()
    for a in actions:
        venv.step(a)
    return venv.num_envs * calls / (time.perf_counter() - start)


def time_round_robin(
    makers: dict[str, Callable[[], gym.vector.VectorEnv]], calls: int, repeats: int, seed: int
) -> list[VectorTiming]:
    """Build each env once, then ``repeats`` rounds that time every env in turn."""
    if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
        raise ValueError(f"repeats must be an integer >= 1, got {repeats!r}")
    envs = {name: make() for name, make in makers.items()}
    timings = {name: VectorTiming(name, venv.num_envs) for name, venv in envs.items()}
    for r in range(repeats):
        for name, venv in envs.items():
            timings[name].rates.append(step_rate(venv, calls, seed + r))
    for venv in envs.values():
        venv.close()
    return list(timings.values())
