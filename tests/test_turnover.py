"""Turnover drivers and measurements (park_env.envs.turnover)."""

from __future__ import annotations

import numpy as np
import pytest

from park_env.envs.turnover import (
    FixedActionDriver,
    RandomActionDriver,
    TurnoverCase,
    measure,
    run_steps,
)
from park_env.envs.vector import ParkingVecEnv
from park_env.plan_bank import BankSpec, load_or_build

FREE = "park_env/ParallelParking-v0"


def test_fixed_actions_are_held_until_the_episode_ends():
    driver = FixedActionDriver(3, np.random.default_rng(0))
    first = driver.start().copy()
    assert np.all(np.abs(first[:, 0]) >= 0.05) and np.all(np.abs(first) <= 1)
    ended = np.array([False, True, False])
    second = driver.next(ended)
    np.testing.assert_array_equal(second[~ended], first[~ended])
    assert not np.array_equal(second[1], first[1])
    assert RandomActionDriver(3, np.random.default_rng(0)).start().shape == (3, 2)


def test_run_steps_counts_the_ended_episodes_and_their_resets():
    venv = ParkingVecEnv(FREE, 4, {"max_episode_steps": 10})
    venv.seed(5)
    venv.reset()
    standing = FixedActionDriver(4, np.random.default_rng(0), speed=(0.0, 0.0))
    run, _ = run_steps(venv, standing, 30, standing.start())
    assert run.scene_steps == 120 and run.episode_ends == 12 and run.resets == 12
    assert run.planned == 12  # no plan bank: every reset planned
    assert run.mean_episode == 10  # standing still: every episode runs to its limit
    assert 0 < run.reset_seconds < run.seconds and run.rate > 0 and run.reset_cost > 0
    assert run.rate_between_resets > run.rate


def test_a_banked_case_reads_the_bank_and_a_planned_one_plans(tmp_path):
    bank = load_or_build(BankSpec("romeo-4r", "standard", range(9, 11), 4), tmp_path, 1, False)
    banked = measure(TurnoverCase(FREE, 2, "fixed", 8, True), bank, 9, 4, 20)
    assert bank.misses == 0 and bank.hits == 2 + banked.resets and banked.planned == 0
    hits = bank.hits
    planned = measure(TurnoverCase(FREE, 2, "fixed", 8, False), bank, 9, 4, 20)
    assert bank.hits == hits + 2  # the construction's reset only
    assert planned.episode_ends == banked.episode_ends  # the same episodes either way
    assert planned.planned == planned.resets > 0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"driver": "greedy"}, "greedy"), ({"episode_limit": 0}, "episode_limit")],
)
def test_bad_cases_raise_naming_the_value(kwargs, match):
    values = {"env_id": FREE, "n": 2, "driver": "fixed", "episode_limit": 8, "banked": True}
    with pytest.raises(ValueError, match=match):
        TurnoverCase(**{**values, **kwargs})
    with pytest.raises(ValueError, match="speed"):
        FixedActionDriver(2, np.random.default_rng(0), speed=(0.5, 0.2))
