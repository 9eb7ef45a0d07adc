"""The round-robin timing of vector envs that scripts/bench_make_vec.py reports."""

from __future__ import annotations

import gymnasium as gym
import pytest

import park_env  # noqa: F401  (registers the env ids)
from park_env.envs.vector_timing import step_rate, time_round_robin

FREE = "park_env/ParallelParking-v0"


def test_round_robin_times_every_env_every_round():
    makers = {
        "batched": lambda: gym.make_vec(FREE, num_envs=4, config={"max_episode_steps": 5}),
        "sync": lambda: gym.make_vec(FREE, num_envs=2, vectorization_mode="sync"),
    }
    timings = time_round_robin(makers, calls=12, repeats=3, seed=0)
    assert [(t.name, t.num_envs, len(t.rates)) for t in timings] == [
        ("batched", 4, 3),
        ("sync", 2, 3),
    ]
    assert all(rate > 0 for t in timings for rate in t.rates)
    assert timings[0].best == max(timings[0].rates)


@pytest.mark.parametrize("calls", [0, 2.5, True])
def test_bad_call_count_raises_naming_it(calls):
    venv = gym.make_vec(FREE, num_envs=2)
    with pytest.raises(ValueError, match="calls"):
        step_rate(venv, calls, seed=0)


def test_bad_repeats_raise_naming_them():
    with pytest.raises(ValueError, match="repeats"):
        time_round_robin({}, calls=1, repeats=0, seed=0)
