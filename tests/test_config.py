"""Env configuration: validation, overrides as gym.make passes them, derived values."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from park_env.envs.config import (
    EnvConfig,
    ResolvedEnvConfig,
    RewardWeights,
    SuccessTolerance,
    highway_env_config,
)
from park_env.task.suites import get_suite


def test_defaults_are_the_contract_tolerances():
    tol = SuccessTolerance()
    assert (tol.longitudinal, tol.lateral) == (0.10, 0.05)
    assert tol.heading == pytest.approx(math.radians(2.0))
    assert tol.stopped_speed == 0.01
    assert get_suite("standard").success == tol


def test_overrides_flat_and_nested():
    c = EnvConfig.from_overrides(
        None,
        {
            "vehicle": "car",
            "policy_frequency": 5,  # an int for a float field is fine
            "reward": {"goal_bonus": 20},
            "success": {"lateral": 0.03},
        },
    )
    assert c.vehicle == "car"
    assert c.policy_frequency == 5.0 and isinstance(c.policy_frequency, float)
    assert c.reward == RewardWeights(goal_bonus=20.0)
    assert c.success == SuccessTolerance(lateral=0.03)
    # Overrides merge into the base, not into the defaults.
    d = EnvConfig.from_overrides(c, {"reward": {"progress": 2.0}})
    assert d.reward.goal_bonus == 20.0 and d.reward.progress == 2.0 and d.vehicle == "car"
    # Instances are accepted as well as dicts.
    e = EnvConfig.from_overrides(None, {"reward": RewardWeights(time_penalty=0.0)})
    assert e.reward.time_penalty == 0.0


def test_to_dict_round_trips():
    c = EnvConfig.from_overrides(None, {"suite": "tight", "success": {"heading": 0.01}})
    assert EnvConfig.from_overrides(None, c.to_dict()) == c
    r = c.resolved()
    assert EnvConfig.from_overrides(None, r.to_dict()).resolved() == r


@pytest.mark.parametrize(
    ("overrides", "names"),
    [
        ({"polcy_frequency": 5}, "polcy_frequency"),
        ({"policy_frequency": "10"}, "policy_frequency"),
        ({"policy_frequency": 0}, "policy_frequency"),
        ({"policy_frequency": math.inf}, "policy_frequency"),
        ({"substeps": 2.5}, "substeps"),
        ({"substeps": True}, "substeps"),
        ({"max_episode_steps": -1}, "max_episode_steps"),
        ({"terminate_on_collision": 1}, "terminate_on_collision"),
        ({"track_error_limit": 0.0}, "track_error_limit"),
        ({"vehicle": "truck"}, "truck"),
        ({"suite": "easy"}, "easy"),
        ({"longitudinal": "acceleration"}, "longitudinal"),
        ({"residual_bound": 3.0}, "residual_bound"),
        ({"reward": {"goal_bonus": -1}}, "goal_bonus"),
        ({"reward": {"bonus": 1}}, "bonus"),
        ({"reward": [1, 2]}, "reward"),
        ({"success": {"heading": 4.0}}, "heading"),
        ({"success": {"stopped_speed": 0}}, "stopped_speed"),
        ({"render_width": 600.0}, "render_width"),
        ({"sensor_range": None, "preview_points": None}, "preview_points"),
    ],
)
def test_bad_overrides_raise_naming_the_key(overrides, names):
    with pytest.raises(ValueError, match=names):
        EnvConfig.from_overrides(None, overrides)


def test_direct_construction_is_validated_and_frozen():
    with pytest.raises(ValueError, match="policy_frequency"):
        EnvConfig(policy_frequency="fast")
    with pytest.raises(ValueError, match="overrides must be a dict"):
        EnvConfig.from_overrides(None, [("vehicle", "car")])
    c = EnvConfig()
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.vehicle = "car"


def test_resolved_fills_vehicle_and_suite_defaults():
    c = EnvConfig(vehicle="romeo-3r", suite="standard", policy_frequency=10.0)
    r = c.resolved()
    v = c.vehicle_params
    assert r.max_speed == v.cruise_speed
    assert r.sensor_range == pytest.approx(2 * v.length)
    assert r.preview_spacing == pytest.approx(0.1 * v.length)
    assert r.success == get_suite("standard").success
    assert r.max_episode_steps == math.ceil(get_suite("standard").time_limit(v) * 10.0)
    explicit = EnvConfig(max_episode_steps=50, max_speed=0.5).resolved()
    assert explicit.max_episode_steps == 50 and explicit.max_speed == 0.5
    assert c.dt == pytest.approx(0.1) and c.sim_dt == pytest.approx(0.1 / c.substeps)


def test_a_resolved_config_has_every_derived_field():
    r = EnvConfig(vehicle="car").resolved()
    assert isinstance(r, ResolvedEnvConfig) and r.resolved() is r
    assert r.to_dict() == EnvConfig.from_overrides(None, r.to_dict()).to_dict()
    no_speed = r"ResolvedEnvConfig\.max_speed must be a number, got None"
    with pytest.raises(ValueError, match=no_speed):
        dataclasses.replace(r, max_speed=None)
    with pytest.raises(TypeError, match="max_episode_steps"):
        ResolvedEnvConfig(max_speed=1.0, sensor_range=1.0, preview_spacing=0.1)  # type: ignore[call-arg]


def test_action_mapping():
    c = EnvConfig(vehicle="car")
    v = c.vehicle_params
    speed, rate = c.command_from_action(np.array([[1.0, -1.0], [-0.5, 0.25]]))
    np.testing.assert_allclose(speed, [v.cruise_speed, -0.5 * v.cruise_speed])
    np.testing.assert_allclose(rate, [-v.max_steer_rate, 0.25 * v.max_steer_rate])
    speed, _ = EnvConfig(vehicle="car", max_speed=2.0).command_from_action([0.5, 0.0])
    assert speed == pytest.approx(1.0)
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        c.command_from_action([1.1, 0.0])
    with pytest.raises(ValueError, match="shape"):
        c.command_from_action([0.1, 0.2, 0.3])


def test_highway_env_config_is_accepted_by_highway_env():
    from highway_env.envs.parking_env import ParkingEnv

    c = EnvConfig(policy_frequency=10.0, substeps=5, render_width=320, render_height=160)
    hw = highway_env_config(c)
    env = ParkingEnv(config=hw)
    try:
        assert env.config["simulation_frequency"] == 50.0
        assert env.config["policy_frequency"] == 10.0
        assert env.config["screen_width"] == 320
        assert env.config["duration"] == pytest.approx(c.resolved().max_episode_steps * c.dt)
    finally:
        env.close()
