"""How long the vehicle has been slow, in the observation (``observe_slow_time``), on the real
envs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import park_env  # noqa: F401  (registers the ids)
from park_env.envs.batch import SLOW_SPEED_SHARE, SLOW_TIME_SCALE
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import eval_seed

FREE, TRACK, RESIDUAL, GOAL = (
    "park_env/ParallelParking-v0",
    "park_env/ParallelParkingTrack-v0",
    "park_env/ParallelParkingResidual-v0",
    "park_env/ParallelParkingGoal-v0",
)
SLOW = {"observe_slow_time": True, "observe_parked_size": True}
STAND, DRIVE = np.zeros(2, np.float32), np.array([0.6, 0.0], np.float32)


def flat(obs):
    """The goal envs' ``observation`` entry (space or value), or the observation itself."""
    is_dict = isinstance(obs, (dict, gym.spaces.Dict))
    return obs["observation"] if is_dict else obs


@pytest.mark.parametrize(
    ("env_id", "column"), [(FREE, 24), (TRACK, 48), (GOAL, 24), (RESIDUAL, 48)]
)
def test_one_entry_after_the_parked_size_counting_the_slow_seconds(env_id, column):
    plain = gym.make(env_id, config={"suite": "standard", "observe_parked_size": True})
    timed = gym.make(env_id, config={"suite": "standard", **SLOW})
    size = flat(plain.observation_space).shape[0]
    space = flat(timed.observation_space)
    assert space.shape == (size + 1,)
    assert (space.low[column], space.high[column]) == (0.0, 1.0)
    a, _ = plain.reset(seed=eval_seed(2))
    b, _ = timed.reset(seed=eval_seed(2))
    dt = timed.unwrapped.task.dt
    # The residual env's expert drives off at once; the others stand under a zero action.
    standing = env_id != RESIDUAL
    expected = 0.0
    for _ in range(130):  # 13 s: past the entry's 10 s
        np.testing.assert_array_equal(np.delete(flat(b), column), flat(a))
        assert flat(b)[column] == pytest.approx(min(expected / SLOW_TIME_SCALE, 1.0), abs=1e-6)
        a, *_ = plain.step(STAND)
        b, *_ = timed.step(STAND)
        speed = abs(timed.unwrapped.state.kin[0, 3])
        slow = speed < SLOW_SPEED_SHARE * timed.unwrapped.task.max_speed
        expected = expected + dt if slow else 0.0
    assert flat(b)[column] == (1.0 if standing else pytest.approx(expected / SLOW_TIME_SCALE))


def test_driving_clears_it_and_a_new_episode_starts_at_zero():
    env = ParkingVecEnv(FREE, 2, {"suite": "standard", **SLOW})
    env.seed(eval_seed(0))
    obs = env.reset()
    for _ in range(30):
        obs, *_ = env.step(np.stack([STAND, STAND]))
    assert obs[:, 24] == pytest.approx(3.0 / SLOW_TIME_SCALE)
    for _ in range(10):  # scene 0 drives off, scene 1 keeps standing
        obs, *_ = env.step(np.stack([DRIVE, STAND]))
    assert obs[0, 24] == 0.0 and obs[1, 24] == pytest.approx(4.0 / SLOW_TIME_SCALE)
    env.scenes._start(np.array([1]))  # a new episode in scene 1 alone
    assert env.scenes.batch.observe()[1, 24] == 0.0
    env.close()
