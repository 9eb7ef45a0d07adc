"""The parked cars' size in the observation (``observe_parked_size``), on the real envs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import park_env  # noqa: F401  (registers the ids)
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import eval_seed

FREE, TRACK, RESIDUAL, GOAL = (
    "park_env/ParallelParking-v0",
    "park_env/ParallelParkingTrack-v0",
    "park_env/ParallelParkingResidual-v0",
    "park_env/ParallelParkingGoal-v0",
)
PARKED = {"observe_parked_size": True}


def flat(obs):
    """The goal envs' ``observation`` entry (space or value), or the observation itself."""
    is_dict = isinstance(obs, (dict, gym.spaces.Dict))
    return obs["observation"] if is_dict else obs


@pytest.mark.parametrize(
    ("env_id", "size", "column"),
    [(FREE, 22, 22), (TRACK, 46, 46), (RESIDUAL, 48, 46), (GOAL, 22, 22)],
)
def test_two_entries_inserted_only_when_asked(env_id, size, column):
    plain = gym.make(env_id, config={"suite": "standard"})
    with_size = gym.make(env_id, config={"suite": "standard", **PARKED})
    assert flat(plain.observation_space).shape == (size,)
    assert flat(with_size.observation_space).shape == (size + 2,)
    a, _ = plain.reset(seed=eval_seed(5))
    b, _ = with_size.reset(seed=eval_seed(5))
    scene = with_size.unwrapped.state.episodes[0].scene
    v = scene.vehicle
    a, b = flat(a), flat(b)
    expected = [scene.parked_width / v.width, scene.parked_length / v.length]
    np.testing.assert_allclose(b[column : column + 2], expected, rtol=1e-6)
    np.testing.assert_array_equal(np.delete(b, [column, column + 1]), a)
    action = np.array([0.5, 0.2], np.float32)
    for _ in range(5):  # the entries stay with the scene; the rest is the plain observation
        a, *_ = plain.step(action)
        b, *_ = with_size.step(action)
    a, b = flat(a), flat(b)
    np.testing.assert_allclose(b[column : column + 2], expected, rtol=1e-6)
    np.testing.assert_array_equal(np.delete(b, [column, column + 1]), a)


def test_every_scene_of_a_batch_sees_its_own_cars():
    env = ParkingVecEnv(FREE, 8, {"suite": "standard", **PARKED})
    env.seed(eval_seed(0))
    obs = env.reset()
    scenes = [env.scenes.batch.state.episodes[i].scene for i in range(8)]
    widths = [s.parked_width / s.vehicle.width for s in scenes]
    lengths = [s.parked_length / s.vehicle.length for s in scenes]
    np.testing.assert_allclose(obs[:, 22], widths, rtol=1e-6)
    np.testing.assert_allclose(obs[:, 23], lengths, rtol=1e-6)
    assert len(set(widths)) == 8  # the suite draws them per scene
    low, high = env.observation_space.low, env.observation_space.high
    assert (low[22:24] == 0).all() and np.isinf(high[22:24]).all()
    env.close()
