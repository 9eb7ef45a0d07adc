"""Episode starts along the expert's path (a curriculum's ``start_share``): the start pose is
the path's, the progress along the reference starts there, the expert parks from it, and the
benchmark's episodes are unchanged when it is off."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import park_env  # noqa: F401  (registers the env ids)
from park_env.envs.config import EnvConfig
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import sample_episode, started_along_plan

EPISODE = sample_episode(np.random.default_rng(7), "romeo-4r", "standard")


@settings(max_examples=40, deadline=None)
@given(share=st.floats(0.0, 0.999))
def test_start_lies_on_the_path_collision_free_and_steered_to_its_curvature(share):
    episode = started_along_plan(EPISODE, share)
    path, v = EPISODE.plan.path, EPISODE.scene.vehicle
    k = int(np.searchsorted(path.s, episode.start_progress))
    assert episode.start_progress >= share * path.s[-1]
    assert k == 0 or path.s[k - 1] < share * path.s[-1]  # the first sample at or beyond it
    np.testing.assert_allclose(episode.start_pose, path.poses[k])
    assert not EPISODE.scene.collides(np.array(episode.start_pose))
    assert abs(episode.start_steer) <= v.max_steer
    if abs(np.arctan(path.curvature[k] * v.wheelbase)) < v.max_steer:
        assert np.tan(episode.start_steer) / v.wheelbase == pytest.approx(path.curvature[k])


def test_zero_share_is_the_episode_itself_and_bad_shares_are_named():
    assert started_along_plan(EPISODE, 0.0) is EPISODE
    assert "start_progress" not in EPISODE.to_dict()  # the trajectory log's episode, unchanged
    assert started_along_plan(EPISODE, 0.5).to_dict()["start_progress"] > 0
    for bad in (-0.1, 1.0, 1.5):
        with pytest.raises(ValueError, match=f"start share must be in \\[0, 1\\), got {bad}"):
            started_along_plan(EPISODE, bad)


@pytest.mark.parametrize(
    "bad, named",
    [
        ((0.5, 0.2), r"\(0.5, 0.2\)"),
        ((0.0, 1.0), r"\(0.0, 1.0\)"),
        ([0.1], r"\[0.1\]"),
        ("x", "'x'"),
        ((True, 0.5), "True"),
    ],
)
def test_bad_start_share_is_named(bad, named):
    with pytest.raises(ValueError, match=f"start_share.*{named}"):
        EnvConfig.from_overrides(None, {"start_share": bad})


def test_yaml_list_becomes_a_pair():
    assert EnvConfig.from_overrides(None, {"start_share": [0.25, 0.5]}).start_share == (0.25, 0.5)


def _drive_expert(env: gym.Env, seed: int) -> tuple[dict, dict]:
    _, reset_info = env.reset(seed=seed)
    done, info = False, {}
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(2))  # zero residual: the expert
        done = terminated or truncated
    return reset_info, info


@pytest.mark.parametrize("share", [(0.3, 0.3), (0.6, 0.9)])
def test_expert_parks_from_starts_along_its_path(share):
    env = gym.make("park_env/ParallelParkingResidual-v0", config={"start_share": share})
    full = gym.make("park_env/ParallelParkingResidual-v0")
    for seed in range(4):
        reset_info, info = _drive_expert(env, seed)
        _, full_info = _drive_expert(full, seed)
        episode = env.unwrapped.episode
        total = episode.plan.path.s[-1]
        assert share[0] * total <= episode.start_progress <= share[1] * total + 0.05
        assert reset_info["episode_spec"]["start_progress"] == episode.start_progress
        assert info["success"] and not info["collision"]
        # it drives only the rest of the path (the sample spacing is a few centimetres)
        assert info["path_length"] == pytest.approx(total - episode.start_progress, abs=0.15)
        assert info["path_length"] < full_info["path_length"]


def test_tracking_observation_starts_at_the_start_progress():
    """The tracker's progress starts at the start: remaining length of the piece and the
    driven part add up to the piece, with the driven part what precedes the start on it."""
    env = gym.make("park_env/ParallelParkingTrack-v0", config={"start_share": (0.5, 0.5)})
    env.reset(seed=3)
    state = env.unwrapped.state
    ref = state.reference
    index, piece = int(state.tracker.index[0]), int(state.tracker.piece[0])
    assert ref.s[0, index] == pytest.approx(env.unwrapped.episode.start_progress)
    assert ref.piece_start[0, piece] <= index <= ref.piece_end[0, piece]
    assert state.progress[0] == pytest.approx(env.unwrapped.episode.start_progress)
    assert state.errors.lateral[0] == pytest.approx(0.0, abs=1e-9)


def test_default_episodes_do_not_change():
    a = gym.make("park_env/ParallelParking-v0")
    b = gym.make("park_env/ParallelParking-v0", config={"start_share": (0.0, 0.0)})
    obs_a, _ = a.reset(seed=11)
    obs_b, _ = b.reset(seed=11)
    assert np.array_equal(obs_a, obs_b)
    assert a.unwrapped.episode.start_progress == 0.0


def test_vector_env_takes_a_new_start_share_for_the_next_episodes():
    env = ParkingVecEnv("park_env/ParallelParking-v0", 3, {"vehicle": "car"})
    env.seed(5)
    env.reset()
    assert all(ep.start_progress == 0.0 for ep in env.scenes.episodes)
    env.set_start_share(0.7, 0.8)
    assert env.scenes.config.start_share == (0.7, 0.8)
    env.reset()
    for ep in env.scenes.episodes:
        assert ep.start_progress >= 0.7 * ep.plan.path.s[-1]
    with pytest.raises(ValueError, match="start_share"):
        env.set_start_share(0.9, 0.1)
