"""The difficulty ladder (``park_env.task.ladder``): every level makes every env, passes both env
checkers, starts where it says and scores with the tolerance it says; the reversing-point start
and the excess-curvature-rate reward term leave the default envs unchanged."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import park_env  # noqa: F401  (registers the env ids)
from park_env.envs.config import EnvConfig
from park_env.task.ladder import LEVELS, LOOSE_SUCCESS, get_level, level_overrides
from park_env.task.suites import eval_seed, sample_episode, started_along_plan

ENV_IDS = (
    "park_env/ParallelParking-v0",
    "park_env/ParallelParkingTrack-v0",
    "park_env/ParallelParkingResidual-v0",
    "park_env/ParallelParkingGoal-v0",
)
EPISODE = sample_episode(np.random.default_rng(7), "romeo-4r", "standard")


@pytest.mark.parametrize("level", list(LEVELS))
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_every_level_passes_both_checkers(level, env_id):
    config = level_overrides(level)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gym_check_env(gym.make(env_id, config=config).unwrapped)
        sb3_check_env(gym.make(env_id, config=config).unwrapped, warn=True)
    unexpected = [str(w.message) for w in caught if "infinity" not in str(w.message)]
    assert unexpected == []


def _start(level: str, seed: int = 3) -> tuple[dict, object]:
    env = gym.make("park_env/ParallelParkingTrack-v0", config=level_overrides(level))
    _, info = env.reset(seed=seed)
    return info, env.unwrapped


def test_reversing_level_starts_stopped_at_the_last_gear_change():
    _, env = _start("reversing")
    episode = env.episode  # type: ignore[attr-defined]
    path = episode.plan.path
    change = int(np.flatnonzero(np.diff(path.direction) != 0)[-1])
    np.testing.assert_allclose(episode.start_pose, path.poses[change + 1])
    assert episode.start_progress == path.s[change + 1]
    assert env.state.kin[0, 3] == 0.0  # type: ignore[attr-defined]
    # nothing but the final reverse is left
    assert np.all(path.direction[change + 1 :] == path.direction[-1])


def test_reversing_share_is_of_the_final_piece_and_a_path_without_gear_change_is_named():
    path = EPISODE.plan.path
    first = int(np.flatnonzero(np.diff(path.direction) != 0)[-1]) + 1
    half = started_along_plan(EPISODE, 0.5, from_reversing_point=True)
    midway = path.s[first] + 0.5 * (path.s[-1] - path.s[first])
    assert half.start_progress >= midway
    assert path.s[int(np.searchsorted(path.s, half.start_progress)) - 1] < midway
    forward = replace(path, direction=np.ones_like(path.direction))
    plan = replace(EPISODE.plan, path=forward)
    with pytest.raises(ValueError, match="no gear change"):
        started_along_plan(replace(EPISODE, plan=plan), 0.0, from_reversing_point=True)


def test_near_goal_starts_late_on_the_path_and_start_is_the_benchmark():
    _, env = _start("near_goal")
    episode = env.episode  # type: ignore[attr-defined]
    s_end = episode.plan.path.s[-1]
    assert 0.9 * s_end <= episode.start_progress <= 0.975 * s_end
    assert level_overrides("start") == {}
    default = gym.make("park_env/ParallelParkingTrack-v0")
    start = gym.make("park_env/ParallelParkingTrack-v0", config=level_overrides("start"))
    a, _ = default.reset(seed=eval_seed(0))
    b, _ = start.reset(seed=eval_seed(0))
    np.testing.assert_array_equal(a, b)


def test_loose_levels_use_the_loose_tolerance_and_others_the_contract():
    for name in LEVELS:
        tol = EnvConfig.from_overrides(None, level_overrides(name)).resolved().success
        assert tol is not None
        if name.endswith("_loose"):
            assert tol.longitudinal == LOOSE_SUCCESS["longitudinal"]
            assert tol.heading == pytest.approx(math.radians(10))
        else:
            assert (tol.longitudinal, tol.lateral) == (0.10, 0.05)
            assert tol.heading == pytest.approx(math.radians(2))
        assert tol.stopped_speed == 0.01


def test_extra_overrides_merge_into_the_level_and_bad_names_are_named():
    merged = level_overrides("start_loose", {"success": {"heading": 0.1}, "vehicle": "car"})
    assert merged["success"] == {**LOOSE_SUCCESS, "heading": 0.1}
    assert merged["vehicle"] == "car"
    assert get_level("reversing").overrides == {"start_from": "reversing_point"}
    with pytest.raises(ValueError, match="unknown level 'hard'"):
        get_level("hard")
    with pytest.raises(ValueError, match="start_from"):
        EnvConfig.from_overrides(None, {"start_from": "goal"})


@pytest.mark.parametrize("level", ["near_goal", "reversing", "reversing_loose"])
def test_expert_parks_from_the_level_starts(level):
    """The residual env with a zero residual is the expert, tracking from the level's start."""
    env = gym.make("park_env/ParallelParkingResidual-v0", config=level_overrides(level))
    ends = []
    for i in range(3):
        env.reset(seed=eval_seed(i))
        done = False
        while not done:
            _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
            done = terminated or truncated
        ends.append(bool(info["success"]))
    assert all(ends), ends


def _rewards_and_states(
    weights: dict, actions: np.ndarray, env_id: str = "park_env/ParallelParking-v0"
) -> tuple[np.ndarray, np.ndarray]:
    env = gym.make(env_id, config={"reward": weights})
    env.reset(seed=eval_seed(1))
    base = env.unwrapped
    states = [base.state.kin[0].copy()]  # type: ignore[attr-defined]
    rewards = []
    for a in actions:
        _, r, terminated, truncated, _ = env.step(a.astype(np.float32))
        rewards.append(r)
        states.append(base.state.kin[0].copy())  # type: ignore[attr-defined]
        assert not (terminated or truncated)
    return np.array(rewards), np.array(states)


def test_excess_curvature_rate_term_charges_steering_while_creeping_not_at_rest():
    # steer at rest, then creep at 0.05 × cruise while steering, then drive steering gently
    actions = np.array([[0.0, 1.0]] * 5 + [[0.05, -1.0]] * 10 + [[1.0, 0.05]] * 10)
    plain, states = _rewards_and_states({}, actions)
    charged, states_too = _rewards_and_states({"excess_curvature_rate": 2.0}, actions)
    np.testing.assert_array_equal(states, states_too)  # the reward does not change the driving
    wheelbase, rest = 1.64, 0.01
    kappa = np.tan(states[:, 4]) / wheelbase
    driven = np.hypot(np.diff(states[:, 0]), np.diff(states[:, 1]))
    at_rest = (np.abs(states[:-1, 3]) < rest) & (np.abs(states[1:, 3]) < rest)
    excess = np.maximum(0.0, np.abs(np.diff(kappa)) - 1.0 * driven)
    expected = np.where(at_rest, 0.0, 2.0 * excess)
    np.testing.assert_allclose(plain - charged, expected, atol=1e-6)
    assert np.all(expected[:5] == 0)  # steering at a standstill: free
    assert expected[6:15].min() > 0.5 * 2.0 * np.abs(np.diff(kappa))[6:15].min()  # creeping
    assert np.all(expected[16:] == 0)  # driving with a gentle steering rate: free


def test_curvature_rate_steps_term_charges_each_moving_step_above_the_limit():
    # pull away while steering (the steps max_curv_rate's maximum comes from), cruise steering
    # gently, stop, then reverse while steering hard
    actions = np.array(
        [[0.4, 1.0]] * 4 + [[1.0, 0.05]] * 10 + [[0.0, 0.0]] * 8 + [[-0.3, -1.0]] * 6
    )
    plain, states = _rewards_and_states({}, actions)
    charged, states_too = _rewards_and_states({"curvature_rate_steps": 0.5}, actions)
    np.testing.assert_array_equal(states, states_too)
    wheelbase, rest, limit = 1.64, 0.01, 1.0
    kappa = np.tan(states[:, 4]) / wheelbase
    driven = np.hypot(np.diff(states[:, 0]), np.diff(states[:, 1]))
    v0, v1 = states[:-1, 3], states[1:, 3]
    moving = (np.abs(v0) >= rest) & (np.abs(v1) >= rest) & (np.sign(v0) == np.sign(v1))
    above = moving & (driven > 0) & (np.abs(np.diff(kappa)) > limit * driven)
    np.testing.assert_allclose(plain - charged, np.where(above, 0.5, 0.0), atol=1e-9)
    assert above[:4].any() and above[22:].any() and not above[5:14].any()


def test_wrong_way_term_charges_the_metres_driven_against_the_reference_piece():
    # From the start pose the first piece is the forward straight: reverse along it, then drive
    # forward along it.
    actions = np.array([[-0.5, 0.0]] * 12 + [[0.0, 0.0]] * 12 + [[0.5, 0.0]] * 12)
    track = "park_env/ParallelParkingTrack-v0"
    plain, states = _rewards_and_states({}, actions, track)
    charged, states_too = _rewards_and_states({"wrong_way": 3.0}, actions, track)
    np.testing.assert_array_equal(states, states_too)
    driven = np.hypot(np.diff(states[:, 0]), np.diff(states[:, 1]))
    backwards = states[1:, 3] <= -0.01  # reversing after the step, on the forward piece
    np.testing.assert_allclose(plain - charged, np.where(backwards, 3.0 * driven, 0.0), atol=1e-9)
    assert backwards[:12].sum() >= 8 and not backwards[24:].any()
    assert (plain - charged)[:12].sum() > 3.0 * 0.1  # more than 10 cm reversed, charged
    # The free env has no reference progress: the weight changes nothing there.
    free, _ = _rewards_and_states({}, actions)
    free_charged, _ = _rewards_and_states({"wrong_way": 3.0}, actions)
    np.testing.assert_array_equal(free, free_charged)


def test_bad_curvature_rate_limit_is_named():
    with pytest.raises(ValueError, match="curvature_rate_limit must be > 0"):
        EnvConfig.from_overrides(None, {"reward": {"curvature_rate_limit": 0.0}})


def test_wrong_way_term_charges_driving_on_past_the_reversing_point():
    """Full speed forward along the straight and on past its stop (the reversing point)."""
    track = "park_env/ParallelParkingTrack-v0"
    runs = []
    for weights in ({}, {"wrong_way": 3.0}):
        env = gym.make(track, config={"reward": weights})
        obs, _ = env.reset(seed=eval_seed(1))
        base = env.unwrapped
        remaining, rewards = [], []
        states = [base.state.kin[0].copy()]  # type: ignore[attr-defined]
        for _ in range(400):
            obs, r, terminated, truncated, _ = env.step(np.array([1.0, 0.0], dtype=np.float32))
            rewards.append(r)
            remaining.append(obs[17 + base.batch.task.sensors.size])  # type: ignore[attr-defined]
            states.append(base.state.kin[0].copy())  # type: ignore[attr-defined]
            if terminated or truncated:
                break
        runs.append((np.array(rewards), np.array(remaining), np.array(states)))
    (plain, remaining, states), (charged, _, states_too) = runs
    np.testing.assert_array_equal(states, states_too)
    driven = np.hypot(np.diff(states[:, 0]), np.diff(states[:, 1]))
    past = remaining < 0  # the observation's "remaining to the stop", negative past it
    assert past.any() and not past[:10].any()
    np.testing.assert_allclose(plain - charged, np.where(past, 3.0 * driven, 0.0), atol=1e-6)


def test_piece_bonus_is_paid_once_per_piece_the_progress_point_moves_on_to():
    """The expert (the residual env with a zero residual) from the start pose: forward, the gear
    change at the reversing point, then reverse into the slot."""
    residual = "park_env/ParallelParkingResidual-v0"
    runs = []
    for weights in ({}, {"piece_bonus": 4.0}):
        env = gym.make(residual, config={"reward": weights})
        env.reset(seed=eval_seed(1))
        base = env.unwrapped
        pieces = [int(base.state.tracker.piece[0])]  # type: ignore[attr-defined]
        rewards = []
        done = False
        while not done:
            _, r, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
            rewards.append(r)
            pieces.append(int(base.state.tracker.piece[0]))  # type: ignore[attr-defined]
            done = terminated or truncated
        runs.append((np.array(rewards), np.array(pieces)))
    (plain, pieces), (paid, pieces_too) = runs
    np.testing.assert_array_equal(pieces, pieces_too)
    moved_on = np.diff(pieces)
    assert moved_on.min() == 0 and moved_on.sum() >= 1  # at least the gear change
    np.testing.assert_allclose(paid - plain, 4.0 * moved_on, atol=1e-9)


def test_free_env_progress_along_reference_pays_the_tracking_env_reward():
    """With the option (and the tracking env's reference shaping) the free env's reward is the
    tracking env's, step for step, for the same driving: forward, stop, reverse."""
    actions = np.array([[1.0, 0.0]] * 30 + [[0.0, 0.3]] * 10 + [[-0.6, -0.2]] * 30)
    weights = {"reference_shaping": 1.0, "wrong_way": 2.0, "piece_bonus": 3.0}
    track, states = _rewards_and_states(weights, actions, "park_env/ParallelParkingTrack-v0")
    free, states_too = _rewards_and_states(weights, actions)
    along = _rewards_and_states_with({"progress_along_reference": True, "reward": weights}, actions)
    np.testing.assert_array_equal(states, states_too)
    np.testing.assert_allclose(along, track, atol=1e-12)
    assert np.abs(free - track).max() > 0.01  # the default free reward is another one


def _rewards_and_states_with(config: dict, actions: np.ndarray) -> np.ndarray:
    env = gym.make("park_env/ParallelParking-v0", config=config)
    env.reset(seed=eval_seed(1))
    return np.array([env.step(a.astype(np.float32))[1] for a in actions])
