"""Inputs that set work or memory are bounded, and small misuses are named errors."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import park_env  # noqa: F401
from park_env.cli import main
from park_env.envs.config import MAX_SUBSTEPS, EnvConfig


@pytest.mark.parametrize(
    ("overrides", "named"),
    [
        ({"policy_frequency": 1e-6}, "needs 15000000 substeps"),
        ({"max_speed": 1e6}, "max_speed must be <= 20.0"),
        ({"max_speed": 15.0, "policy_frequency": 0.5}, f"at most {MAX_SUBSTEPS}"),
        ({"substeps": 5000}, "substeps must be <= 1000"),
        ({"max_episode_steps": 10**9}, "max_episode_steps must be <= 1000000"),
        ({"preview_points": 10**6}, "preview_points must be <= 256"),
        ({"render_width": 10**5}, "render_width must be <= 4096"),
    ],
)
def test_env_inputs_that_set_work_are_bounded(overrides, named):
    with pytest.raises(ValueError, match=named):
        EnvConfig.from_overrides(None, {"vehicle": "romeo-4r", **overrides})
    with pytest.raises(ValueError, match=named):
        gym.make("park_env/ParallelParking-v0", config={"vehicle": "romeo-4r", **overrides})


def test_the_defaults_and_a_fast_env_are_within_the_bounds():
    EnvConfig.from_overrides(None, {"vehicle": "car", "max_speed": 5.0, "policy_frequency": 1.0})


@pytest.mark.parametrize(
    "env_id",
    [
        "park_env/ParallelParking-v0",
        "park_env/ParallelParkingResidual-v0",
        "park_env/ParallelParkingTrack-v0",
    ],
)
def test_a_step_after_the_episode_ended_is_refused(env_id):
    env = gym.make(env_id, config={"vehicle": "car", "max_episode_steps": 3})
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(np.zeros(2))
        done = terminated or truncated
    with pytest.raises(RuntimeError, match=r"episode ended .* call reset\(\) before step\(\)"):
        env.step(np.zeros(2))
    env.reset(seed=1)
    env.step(np.zeros(2))  # a new episode steps again


@pytest.mark.parametrize(
    ("flags", "named"),
    [
        (["--json", ""], "--json needs a file path"),
        (["--plot", "{tmp}"], "--plot must name an image file, got the folder"),
        (["--plot", "{tmp}/x.txt"], "must end in one of"),
    ],
)
def test_plan_output_paths_are_checked_before_anything_is_written(tmp_path, capsys, flags, named):
    json_path = tmp_path / "plan.json"
    argv = ["plan", "--vehicle", "car", "--json", str(json_path)]
    argv += [f.format(tmp=tmp_path) for f in flags]
    if flags[0] == "--json":
        argv = ["plan", "--vehicle", "car", *flags]
    assert main(argv) == 2
    assert named in capsys.readouterr().err
    assert not json_path.exists() and list(tmp_path.iterdir()) == []
