"""Soak: a random policy through every env id, suite and vehicle preset, at least 100 000 steps.

No step may raise, and observations, rewards and infos must stay finite; the only NaNs allowed
are the metrics documented as undefined without a moving step (``max_curv_rate``,
``steer_rate_sat``), and only in episodes in which the vehicle did not move.
"""

from __future__ import annotations

import itertools
import math
import time
from typing import Any

import gymnasium as gym
import pytest

import park_env
from park_env.envs.soak import numbers
from park_env.task.suites import SUITES, train_seed

VEHICLES = ("romeo-3r", "romeo-4r", "car")
TOTAL_STEPS = 100_000
MAY_BE_UNDEFINED = {"max_curv_rate", "steer_rate_sat"}


def check_finite(what: str, value: Any, undefined_allowed: bool = False) -> None:
    for path, number in numbers(value):
        if math.isnan(number) and undefined_allowed and path.split(".")[-1] in MAY_BE_UNDEFINED:
            continue
        assert math.isfinite(number), f"{what}: {path} = {number}"


@pytest.mark.slow
def test_random_policy_soak_over_every_id_suite_and_vehicle():
    combos = list(itertools.product(sorted(park_env.ENV_IDS), sorted(SUITES), VEHICLES))
    per_combo = math.ceil(TOTAL_STEPS / len(combos))
    steps = episodes = collisions = successes = 0
    seeds = itertools.count()
    start = time.perf_counter()
    for k, (env_id, suite, vehicle) in enumerate(combos):
        env = gym.make(env_id, config={"suite": suite, "vehicle": vehicle})
        env.action_space.seed(k)
        obs, info = env.reset(seed=train_seed(next(seeds)))
        check_finite("reset observation", obs)
        check_finite("reset info", info["episode_spec"])
        for _ in range(per_combo):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            steps += 1
            where = f"{env_id} {suite} {vehicle} step {steps}"
            assert env.observation_space.contains(obs), where
            check_finite(where, obs)
            check_finite(where, reward)
            ended = terminated or truncated
            if ended and not info["path_length"] > 0:
                check_finite(where, info, undefined_allowed=True)
            else:
                check_finite(where, info)
            if ended:
                episodes += 1
                collisions += info["collision"]
                successes += info["success"]
                obs, info = env.reset(seed=train_seed(next(seeds)))
                check_finite("reset observation", obs)
        env.close()
    elapsed = time.perf_counter() - start
    assert steps >= TOTAL_STEPS
    print(
        f"\nsoak: {steps} steps, {episodes} episodes ({collisions} collisions, {successes} "
        f"successes) over {len(combos)} id/suite/vehicle combinations in {elapsed:.1f} s: "
        f"{steps / elapsed:.0f} steps/s including resets"
    )
