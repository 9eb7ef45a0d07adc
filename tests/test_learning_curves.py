"""The shaping analyses (agents.shaping_curves, agents.success_by_start) on real (tiny) training
runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from agents.shaping_curves import csv_rows, curriculum_low, read_runs, save_figure
from agents.success_by_start import report, success_by_start
from agents.train import train
from agents.train_config import load_config

ROOT = Path(__file__).resolve().parents[1]


TINY = [
    "env_config.vehicle=car",
    "n_envs=2",
    "hyperparams.n_steps=32",
    "hyperparams.batch_size=64",
    "hyperparams.n_epochs=1",
    "total_timesteps=128",
    "eval_freq=64",
    "eval_episodes=2",
    "eval_envs=2",
]


def test_curves_and_csv_from_run_records(tmp_path):
    runs = tmp_path / "runs"
    for name in ("shaping_off_ppo", "shaping_on_curriculum_ppo"):
        extra = ["curriculum.start_share=[0.6, 0.7]"] if "curriculum" in name else []
        train(load_config(ROOT / "configs" / f"{name}.yaml", TINY + extra), runs, progress=False)
    records = read_runs(runs)
    save_figure(records, tmp_path / "curves.png")
    assert (tmp_path / "curves.png").stat().st_size > 10_000
    rows = csv_rows(records)
    assert {r["setting"] for r in rows} == {"shaping_off_ppo", "shaping_on_curriculum_ppo"}
    assert [int(r["timesteps"]) for r in rows if r["setting"] == "shaping_off_ppo"] == [0, 64, 128]
    lows = {float(r["curriculum_low"]) for r in rows if "curriculum" in r["setting"]}
    assert lows == {0.6}  # a random policy parks no training episode: the starts stay
    assert {float(r["curriculum_low"]) for r in rows if r["setting"] == "shaping_off_ppo"} == {0.0}


def test_no_records_is_an_error_naming_the_directory(tmp_path):
    with pytest.raises(ValueError, match="no run records") as error:
        read_runs(tmp_path)
    assert str(tmp_path) in str(error.value)


@pytest.mark.parametrize("timesteps, low", [(0, 0.9), (99, 0.9), (100, 0.85), (10**9, 0.85)])
def test_curriculum_low_in_force_at_a_step(timesteps, low):
    changes = [
        {"timesteps": 0, "start_share": [0.9, 0.97]},
        {"timesteps": 100, "start_share": [0.85, 0.97]},
    ]
    assert curriculum_low(changes, timesteps) == low


def test_success_by_start_of_the_untrained_residual_is_the_experts(tmp_path):
    """The zero-initialised residual policy is the expert, which parks from anywhere."""
    config = load_config(
        ROOT / "configs" / "residual_ppo.yaml",
        [*TINY, "env_config.suite=standard", "total_timesteps=64", "eval_freq=0"],
    )
    result = train(config, tmp_path, progress=False)
    policy = tmp_path / "residual_ppo_seed0" / "final_model.zip"  # the run's sidecar is found
    rows = success_by_start(policy, [0.6, 0.0], 3)
    assert [(r["start_share"], r["success_rate"]) for r in rows] == [(0.6, 1.0), (0.0, 1.0)]
    text = report(rows, [0.6, 0.0], 3)
    assert "residual_ppo_seed0/final_model" in text and "3 validation scenes each" in text
    with pytest.raises(ValueError, match="episodes must be at least 1, got 0"):
        success_by_start(result.policy, [0.0], 0)
