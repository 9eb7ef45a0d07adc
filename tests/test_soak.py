"""The soak and fuzz harness (park_env.envs.soak): a short run is clean and counts what it
did, and its checks catch each kind of violation."""

from __future__ import annotations

import itertools
import math

import gymnasium as gym
import numpy as np
import pytest

import park_env
from park_env.envs import soak as soak_module
from park_env.envs.config import EnvConfig
from park_env.envs.soak import (
    SoakCounts,
    check_step,
    corrupted,
    corrupted_config,
    fuzzed_config,
    soak,
    try_bad_action,
    try_bad_config,
)


def test_a_short_soak_is_clean_and_counts_what_it_did():
    counts = soak(3000, seed=3, steps_per_run=200)
    assert sum(counts.violations.values()) == 0, counts.details
    assert counts.steps >= 3000 and counts.episodes > 0 and counts.scenes >= counts.configs > 0
    assert set(counts.steps_by_id) == set(park_env.ENV_IDS)
    assert set(counts.steps_by_policy) == set(soak_module.POLICIES)
    assert counts.bad_actions_refused > 0 and counts.bad_configs_refused > 0
    assert "**violations** | **0**" in soak_module.report(counts, "cmd", "machine")


def test_fuzzed_configs_are_valid_and_every_corruption_is_refused_by_name():
    rng = np.random.default_rng(0)
    for _ in range(100):
        EnvConfig.from_overrides(None, fuzzed_config(rng))
    for name, bad in itertools.product(soak_module.CORRUPTIBLE, soak_module.CORRUPTIONS):
        with pytest.raises(ValueError, match=name):
            EnvConfig.from_overrides(None, corrupted(fuzzed_config(rng), name, bad))
    config, name = corrupted_config(rng)
    with pytest.raises(ValueError, match=name):
        EnvConfig.from_overrides(None, config)


def test_the_checks_catch_every_kind_of_violation():
    env = gym.make("park_env/ParallelParking-v0")
    obs, _ = env.reset(seed=0)
    space = env.observation_space
    counts = SoakCounts()
    check_step(counts, "clean", space, obs, 0.0, {"time": 1.0})
    assert not counts.violations
    outside = obs.copy()
    outside[2] = 1.5  # cos θ
    check_step(counts, "outside", space, outside, 0.0, {})
    not_finite = obs.copy()
    not_finite[0] = math.nan
    check_step(counts, "nan", space, not_finite, math.inf, {"final_err": {"lat": math.nan}})
    check_step(counts, "no move", space, obs, 0.0, {"path_length": 0.0, "max_curv_rate": math.nan})
    # Crept below the rest speed only: a path length but no moving step, both metrics NaN.
    crept = {"path_length": 0.004, "max_curv_rate": math.nan, "steer_rate_sat": math.nan}
    check_step(counts, "crept", space, obs, 0.0, crept)
    # A moving step defines both: one NaN beside a number is a violation.
    half = {"path_length": 1.0, "max_curv_rate": 0.5, "steer_rate_sat": math.nan}
    check_step(counts, "half", space, obs, 0.0, half)
    assert dict(counts.violations) == {
        "observation outside the declared space": 1,
        "non-finite observation": 1,
        "non-finite reward": 1,
        "non-finite info": 2,
    }


class AcceptsAnything(gym.Wrapper):
    def step(self, action):
        return self.env.step(np.zeros(2))


def test_an_accepted_bad_action_or_config_is_a_violation(monkeypatch):
    counts = SoakCounts()
    env = AcceptsAnything(gym.make("park_env/ParallelParking-v0"))
    env.reset(seed=0)
    try_bad_action(counts, env, np.array([math.nan, 0.0]), "here")
    assert counts.violations["bad action accepted"] == 1
    monkeypatch.setattr(soak_module, "corrupted_config", lambda rng: ({"suite": "tight"}, "suite"))
    try_bad_config(counts, "park_env/ParallelParking-v0", np.random.default_rng(0))
    assert counts.violations["bad config accepted"] == 1


@pytest.mark.slow
def test_a_long_soak_is_clean():
    counts = soak(60_000, seed=11)
    assert sum(counts.violations.values()) == 0, counts.details
