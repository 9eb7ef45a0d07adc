"""Oversampled plan outcomes (``oversample_outcomes`` / ``oversample_share``, a training aid):
that share of the episodes comes from the suite's scenes of that outcome, the others are the
suite's own draws, the benchmark's episodes are unchanged when it is off, bad values are named,
and a training config routes it to the training episodes only."""

from __future__ import annotations

from collections import Counter

import gymnasium as gym
import numpy as np
import pytest

import park_env  # noqa: F401  (registers the env ids)
from agents.train_config import load_config
from park_env.envs.config import EnvConfig
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import sample_episode

FOCUS = {"oversample_outcomes": ["discontinuous"], "oversample_share": 0.5}


def outcomes(config: dict, n: int = 48, seed: int = 3) -> Counter:
    env = ParkingVecEnv("park_env/ParallelParking-v0", n, config)
    env.seed(seed)
    env.reset()
    return Counter(info["plan"].outcome.value for info in env.reset_infos)


def test_the_outcome_is_drawn_as_often_as_asked():
    plain, focused = outcomes({"suite": "standard"}), outcomes({"suite": "standard", **FOCUS})
    # standard has about 9 % stop-and-steer plans; half the focused draws are of them
    assert plain["discontinuous"] <= 10
    assert 18 <= focused["discontinuous"] <= 36
    assert focused["continuous"] > 0  # the other half: the suite as it is


def test_an_oversampled_episode_has_the_outcome_and_a_feasible_plan():
    rng = np.random.default_rng(11)
    for _ in range(3):
        episode = sample_episode(rng, "romeo-4r", "standard", ("discontinuous",))
        assert episode.plan.feasible and episode.plan.outcome.value == "discontinuous"
    drawn = {
        sample_episode(
            rng, "romeo-4r", "standard", ("discontinuous", "reduced_speed")
        ).plan.outcome.value
        for _ in range(12)
    }
    assert drawn == {"discontinuous", "reduced_speed"}


def test_off_by_default_the_episodes_are_the_suites_own():
    for seed in range(3):
        plain = gym.make("park_env/ParallelParking-v0")
        zero = gym.make(
            "park_env/ParallelParking-v0",
            config={"oversample_outcomes": ["discontinuous"], "oversample_share": 0.0},
        )
        a, _ = plain.reset(seed=seed)
        b, _ = zero.reset(seed=seed)
        np.testing.assert_array_equal(a, b)


def test_reset_is_reproducible_from_its_seed():
    env = gym.make("park_env/ParallelParking-v0", config=FOCUS)
    first = [env.reset(seed=s)[0] for s in range(4)]
    again = [env.reset(seed=s)[0] for s in range(4)]
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(
    "bad, named",
    [
        ({"oversample_share": 0.3}, r"oversample_outcomes must be given, got \(\)"),
        ({"oversample_outcomes": ["nope"], "oversample_share": 0.3}, r"outcomes.*\('nope',\)"),
        ({"oversample_outcomes": "discontinuous"}, "oversample_outcomes.*'discontinuous'"),
        ({"oversample_outcomes": ["continuous", "continuous"]}, "distinct"),
        ({"oversample_outcomes": ["discontinuous"], "oversample_share": 1.0}, "share.*1.0"),
        ({"oversample_outcomes": ["discontinuous"], "oversample_share": -0.1}, "share.*-0.1"),
    ],
)
def test_bad_values_are_named(bad, named):
    with pytest.raises(ValueError, match=named):
        EnvConfig.from_overrides(None, bad)


def test_an_outcome_a_suite_cannot_hold_is_named():
    with pytest.raises(ValueError, match=r"holds only multi_move plans, none of \('continuous',\)"):
        sample_episode(np.random.default_rng(0), "car", "narrow", ("continuous",))


def test_a_training_config_oversamples_the_training_episodes_only(tmp_path):
    config = load_config(
        "configs/baselines/free_bc_clone_ppo_parked_focus.yaml",
        ["total_timesteps=1000"],
    )
    assert "oversample_share" not in config.task_env_config()  # validation: the task's
    train = config.training_env_config()
    assert train["oversample_share"] == 0.3
    assert train["oversample_outcomes"] == ["discontinuous", "reduced_speed"]
    with pytest.raises(ValueError, match=r"plan bank.*oversample_share 0\.3"):
        load_config(
            "configs/baselines/free_bc_clone_ppo_parked_focus.yaml",
            ["plan_bank_episodes=2"],
        )


def test_nested_training_overrides_keep_the_tasks_other_weights():
    config = load_config("configs/baselines/free_bc_clone_ppo_parked_continued.yaml")
    reward = config.training_env_config()["reward"]
    assert reward == {"excess_curvature_rate": 1.0, "collision_penalty": 30.0}
    assert config.task_env_config()["reward"] == {"excess_curvature_rate": 1.0}
