"""Minari datasets of the expert: loadable with ``minari.load_dataset``, and the recovered env
replays each episode's actions to the same observations, rewards and ends."""

from __future__ import annotations

import numpy as np
import pytest

minari = pytest.importorskip("minari")

from agents.dataset import DatasetSpec, write_dataset  # noqa: E402  (Minari is optional)
from agents.expert import ExpertAgent  # noqa: E402
from park_env.task.suites import train_seed  # noqa: E402


@pytest.mark.parametrize("noise, task", [(0.0, "free"), (0.3, "free"), (0.0, "tracking")])
def test_dataset_round_trips_through_the_recovered_env(tmp_path, monkeypatch, noise, task):
    spec = DatasetSpec(episodes=2, seed=5, noise=noise, vehicle="car", task=task)
    _, facts = write_dataset(spec, tmp_path)
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    dataset = minari.load_dataset(spec.dataset_id)
    assert dataset.total_episodes == facts["episodes"] == 2
    if noise == 0:
        assert facts["success_share"] == 1.0  # the expert parks these training scenes
    env = dataset.recover_environment()
    assert env.spec is not None and env.spec.id == facts["env_id"] == spec.env_id
    assert env.unwrapped.config.vehicle == "car" and env.unwrapped.config.suite == "standard"
    metadata = list(dataset.storage.get_episode_metadata(range(2)))
    expert = ExpertAgent("car")
    for i, (episode, meta) in enumerate(zip(dataset.iterate_episodes(), metadata, strict=True)):
        assert meta["seed"] == train_seed(5 + i)
        obs, info = env.reset(seed=meta["seed"])
        assert np.array_equal(obs, episode.observations[0])
        expert.reset(obs, info)  # the expert's own first action: stored as it is without noise
        first = expert.act(obs).astype(np.float32)
        assert np.array_equal(episode.actions[0], first) == (noise == 0)
        for k, action in enumerate(episode.actions):
            assert env.action_space.contains(action)
            obs, reward, terminated, truncated, _ = env.step(action)
            assert np.array_equal(obs, episode.observations[k + 1])
            assert reward == episode.rewards[k]
            assert (terminated, truncated) == (
                episode.terminations[k],
                episode.truncations[k],
            )
        assert terminated or truncated  # the episode is complete


def test_an_existing_dataset_and_bad_noise_are_refused_naming_them(tmp_path):
    with pytest.raises(ValueError, match=r"noise must be a number in \[0, 2.0\], got -0.1"):
        DatasetSpec(noise=-0.1)
    with pytest.raises(ValueError, match="agent must be one of"):
        DatasetSpec(agent="policy.zip")
    with pytest.raises(ValueError, match=r"task must be one of .*'residual'"):
        DatasetSpec(task="residual")
    assert DatasetSpec(task="tracking", noise=0.1).dataset_id == (
        "park_env/standard/tracking-noisy-expert-0p1-v0"
    )
    spec = DatasetSpec(episodes=1, vehicle="car")
    write_dataset(spec, tmp_path)
    with pytest.raises(ValueError, match="expert-v0' exists"):
        write_dataset(spec, tmp_path)


def test_the_command_exits_2_naming_bad_noise(tmp_path, capsys):
    from park_env.cli import main

    assert main(["dataset", "--out", str(tmp_path), "--noise", "5"]) == 2
    assert "noise must be a number in [0, 2.0], got 5.0" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # nothing written
