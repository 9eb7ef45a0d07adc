"""What ``gym.make`` and ``gym.make_vec`` give: the goal ids pass SB3's ``check_env`` as made,
``spec.max_episode_steps`` is the limit the env truncates at, and the observation space has
finite bounds where they are known, which the observations never leave."""

from __future__ import annotations

import itertools
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.wrappers import TimeLimit
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import park_env
from park_env.core.vehicle import vehicle_preset
from park_env.envs.batch import expert_commands
from park_env.task.suites import get_suite, train_seed

ENV_IDS = sorted(park_env.ENV_IDS)
GOAL_IDS = list(park_env.GOAL_IDS)
RESIDUAL = "park_env/ParallelParkingResidual-v0"
VEHICLE_LIMITS = {"romeo-3r": 904, "romeo-4r": 902, "car": 588}


# -- goal envs and SB3's check_env ---------------------------------------------------------------
@pytest.mark.parametrize("env_id", GOAL_IDS)
def test_the_goal_envs_pass_sb3_check_env_as_gym_make_gives_them(env_id):
    env = gym.make(env_id, config={"vehicle": "car"})
    sb3_check_env(env, warn=True)  # calls env.compute_reward on the env it is given
    assert env is env.unwrapped  # gym.make adds no wrapper to a goal id


@pytest.mark.parametrize("env_id", GOAL_IDS)
def test_a_goal_env_enforces_reset_before_step_and_render_itself(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
    with pytest.raises(RuntimeError, match="reset"):
        env.render()
    checked = gym.make(env_id, disable_env_checker=False)  # the passive checker on request
    assert isinstance(checked, gym.wrappers.PassiveEnvChecker)


def test_sb3_check_env_needs_the_unwrapped_env_under_further_wrappers():
    """SB3's limitation (docs/envs.md#goal-envs-and-sb3s-check_env): gymnasium 1.x wrappers do
    not forward ``compute_reward``, which SB3's check_env reads from the env it is given."""
    wrapped = TimeLimit(gym.make(GOAL_IDS[0]), 50)
    with pytest.raises(AttributeError, match="compute_reward"):
        sb3_check_env(wrapped, warn=False)
    sb3_check_env(wrapped.unwrapped, warn=False)
    assert wrapped.get_wrapper_attr("compute_reward") == wrapped.unwrapped.compute_reward


# -- spec.max_episode_steps ------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_spec_max_episode_steps_is_the_configs_limit(env_id):
    assert gym.spec(env_id).max_episode_steps is None  # it depends on the config, not the id
    for vehicle, limit in VEHICLE_LIMITS.items():
        env = gym.make(env_id, config={"vehicle": vehicle})
        assert env.spec is not None and env.spec.max_episode_steps == limit
        assert env.unwrapped.task.max_episode_steps == limit
    limit = math.ceil(get_suite("standard").time_limit(vehicle_preset("romeo-4r")) * 20.0)
    assert gym.make(env_id, config={"policy_frequency": 20.0}).spec.max_episode_steps == limit
    assert gym.make(env_id, config={"max_episode_steps": 50}).spec.max_episode_steps == 50
    assert gym.make(env_id, max_episode_steps=30).spec.max_episode_steps == 30  # a TimeLimit


def run_to_the_end(env: gym.Env) -> tuple[int, bool, dict]:
    env.reset(seed=0)
    steps = 0
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        steps += 1
        if terminated or truncated:
            return steps, truncated, info


def test_the_env_truncates_at_its_spec_limit_and_a_remake_from_the_spec_agrees():
    env = gym.make("park_env/ParallelParking-v0", config={"vehicle": "romeo-3r"})
    steps, truncated, info = run_to_the_end(env)
    assert (steps, truncated) == (904, True)  # past the default's 902: no TimeLimit cut it
    assert "success" in info  # the episode-end metrics of the env's own truncation
    assert env.spec is not None
    remade = gym.make(env.spec)  # a TimeLimit at the env's own limit: the same step
    assert remade.spec is not None and remade.spec.max_episode_steps == 904
    assert run_to_the_end(remade)[:2] == (904, True)


def test_make_vec_spec_follows_the_config_and_the_curriculum_limit():
    venv = gym.make_vec(GOAL_IDS[0], num_envs=2, config={"vehicle": "car"})
    assert venv.spec is not None and venv.spec.max_episode_steps == 588
    again = gym.make_vec(venv.spec)  # make_vec passes the spec's limit to the entry point
    assert again.spec is not None and again.spec.max_episode_steps == 588
    venv.unwrapped.scenes.set_episode_limit(30)
    assert venv.spec.max_episode_steps == 30
    with pytest.raises(ValueError, match="max_episode_steps=40 disagrees"):
        park_env.envs.vector.make_vector_env(
            RESIDUAL, 1, max_episode_steps=40, config={"max_episode_steps": 41}
        )


# -- observation bounds ----------------------------------------------------------------------------
def box_of(space: gym.Space) -> gym.spaces.Box:
    return space["observation"] if isinstance(space, gym.spaces.Dict) else space


def test_the_declared_bounds_are_finite_where_known():
    track = box_of(gym.make("park_env/ParallelParkingTrack-v0").observation_space)
    low, high = track.low, track.high
    assert np.all(np.isinf(high[:2])) and np.all(high[2:6] == 1) and np.all(low[2:6] == -1)
    assert np.all(low[6:12] == 0) and np.all(np.isinf(high[6:12]))  # the scene's lengths
    assert np.all(low[12:22] == 0) and np.all(high[12:22] == 1)  # range readings
    ref = slice(22, 46)
    assert list(np.isinf(high[ref][:8])) == [True, False, False, False, True, True, False, False]
    assert np.all(high[ref][8:] == 1) and np.all(low[ref][8:] == -1)  # preview points
    slow = box_of(gym.make(RESIDUAL, config={"max_speed": 0.15}).observation_space)
    assert slow.high[25] == slow.high[-2] == pytest.approx(2.0)  # romeo-4r cruises at 0.3 m/s
    goal = gym.make(GOAL_IDS[0]).observation_space
    assert goal["achieved_goal"] == goal["desired_goal"]
    assert list(goal["achieved_goal"].high) == [np.inf, np.inf, 1, 1]


def expert_action(env: gym.Env) -> np.ndarray:
    u = env.unwrapped
    if u.spec is not None and u.spec.id == RESIDUAL:
        return np.zeros(2)  # the residual env's expert: no correction
    speed, rate = expert_commands(u.state, u.task)
    return np.clip([speed[0] / u.task.max_speed, rate[0] / u.task.vehicle.max_steer_rate], -1, 1)


CASES = list(itertools.product(ENV_IDS, ("standard", "disturbed"), VEHICLE_LIMITS))


@pytest.mark.parametrize(("env_id", "suite", "vehicle"), CASES)
def test_observations_stay_in_the_declared_box_under_expert_and_random_actions(
    env_id, suite, vehicle
):
    env = gym.make(env_id, config={"suite": suite, "vehicle": vehicle, "max_speed": 0.5})
    rng = np.random.default_rng(len(env_id) + len(suite) + len(vehicle))
    for episode, policy in enumerate(("expert", "random")):
        obs, _ = env.reset(seed=train_seed(episode))
        assert env.observation_space.contains(obs)
        for step in range(250):
            action = expert_action(env) if policy == "expert" else rng.uniform(-1, 1, 2)
            obs, reward, terminated, truncated, _ = env.step(action)
            assert env.observation_space.contains(obs), (policy, step, obs)
            assert math.isfinite(reward)
            if terminated or truncated:
                break


def test_vector_observations_stay_in_the_declared_box():
    venv = gym.make_vec(GOAL_IDS[1], num_envs=4, config={"vehicle": "car"})
    obs, _ = venv.reset(seed=3)
    rng = np.random.default_rng(3)
    for _ in range(200):
        assert venv.observation_space.contains(obs)
        obs, *_ = venv.step(rng.uniform(-1, 1, (4, 2)).astype(np.float32))
