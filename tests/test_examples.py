"""The framework examples under examples/ run: a CleanRL-style PPO on ``gym.make_vec`` and an
RLlib PPO (skipped where ray[rllib] is not importable), each for a few hundred steps."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest
from conftest import load_module

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def load(name: str) -> ModuleType:
    return load_module(EXAMPLES / f"{name}.py")


def test_cleanrl_ppo_trains_repeats_itself_and_logs(tmp_path):
    cleanrl = load("cleanrl_ppo")
    argv = [
        "--total-timesteps", "512", "--num-envs", "8", "--num-steps", "32",
        "--update-epochs", "2", "--max-episode-steps", "20", "--seed", "3",
    ]  # fmt: skip
    first = cleanrl.main([*argv, "--run-dir", str(tmp_path / "a"), "--save-model",
                          str(tmp_path / "agent.pt")])  # fmt: skip
    again = cleanrl.main([*argv, "--run-dir", str(tmp_path / "b")])
    assert first["global_step"] == 512
    assert first["episodes"] >= 8 * 2  # 20-step episodes in 64 steps per scene, restarts apart
    assert first == again  # explicit seeding: the same run twice
    assert (tmp_path / "agent.pt").stat().st_size > 0
    other = cleanrl.main([*argv[:-1], "4", "--run-dir", str(tmp_path / "c")])
    assert other != first
    try:
        import tensorboard  # noqa: F401
    except ImportError:
        return
    assert len(list((tmp_path / "a").glob("*/events.out.tfevents.*"))) == 1


def test_cleanrl_ppo_rejects_bad_arguments_naming_them():
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / "cleanrl_ppo.py"), "--num-envs", "0"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 2 and "--num-envs must be >= 1, got 0" in result.stderr


def test_rllib_ppo_trains_on_the_batched_vector_env():
    pytest.importorskip(
        "ray.rllib", reason="ray[rllib] is not installed (it pins gymnasium 1.2.x; see README)"
    )
    rllib = load("rllib_ppo")
    argv = [
        "--iterations", "2", "--num-envs-per-env-runner", "8", "--train-batch-size", "256",
        "--minibatch-size", "64", "--num-epochs", "1", "--max-episode-steps", "20",
    ]  # fmt: skip
    summary = rllib.main(argv)
    assert summary["iteration"] == 2
    assert summary["env_steps"] >= 512
    assert summary["episodes"] >= 8  # 20-step episodes ended and were counted
    assert summary["env_class"] == "ParkingVectorEnv"  # RLlib stepped the batched env
