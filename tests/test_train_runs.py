"""Runs that survive interruption: a fresh run folder, checkpoints, SIGTERM, ``--resume``."""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from stable_baselines3 import PPO

from agents.checkpoint import MODEL, checkpoint_dir, read_state
from agents.policy_file import read_weights
from agents.train import _interrupt, add_train_arguments, run_train, train
from agents.train_config import load_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
TINY = (
    "env_config.vehicle=car",
    "n_envs=4",
    "hyperparams.n_steps=32",
    "hyperparams.batch_size=64",
    "hyperparams.n_epochs=1",
)


def _config(*extra: str):
    return load_config(CONFIGS / "residual_ppo.yaml", [*TINY, *extra])


def _terminate_once(ready: Path, stop: threading.Event) -> threading.Thread:
    """SIGTERM this process once ``ready`` exists (RL has begun, whatever the machine's load)."""

    def run() -> None:
        while not stop.is_set() and not ready.exists():
            time.sleep(0.02)
        if not stop.is_set():
            os.kill(os.getpid(), signal.SIGTERM)

    thread = threading.Thread(target=run)
    thread.start()
    return thread


def test_an_interrupted_run_ships_no_model_and_resume_finishes_it(tmp_path):
    config = _config("total_timesteps=10000000", "eval_freq=256", "eval_episodes=2", "eval_envs=2")
    stop = threading.Event()
    thread = _terminate_once(checkpoint_dir(tmp_path / "residual_ppo_seed0") / MODEL, stop)
    try:
        result = train(config, tmp_path, command=["test"], progress=False, checkpoint_every=512)
    finally:
        stop.set()
        thread.join()
    assert signal.getsignal(signal.SIGTERM) is not _interrupt  # the handler was put back
    run = json.loads(result.record.read_text())
    assert run["status"] == "interrupted" and run["interrupted"] is True
    assert run["interrupted_during"] == "rl"
    assert result.policy is None and run["policy"] is None and run["selected"] is None
    assert not (tmp_path / "residual_ppo_seed0.zip").exists()  # nothing shipped
    assert result.sidecar.is_file() and (result.run_dir / "final_model.zip").is_file()
    steps = run["env_steps"]
    assert 0 < steps < config.total_timesteps
    state = read_state(result.run_dir)
    assert state["env_steps"] == steps and run["checkpoints"][-1] == steps
    saved = read_weights((checkpoint_dir(result.run_dir) / MODEL).read_bytes(), "ckpt")
    final = PPO.load(result.run_dir / "final_model.zip", device="cpu").policy.state_dict()
    assert all(np.array_equal(saved[k].numpy(), final[k].numpy()) for k in final)

    # The same run again without --resume is refused; with it, it goes on and ships.
    with pytest.raises(ValueError, match=r"already has files.*--resume"):
        train(config, tmp_path, command=["test"], progress=False)
    with pytest.raises(ValueError, match=r"entries differ: \['n_envs'\]"):
        train(replace(config, n_envs=2), tmp_path, progress=False, resume=True)
    more = replace(config, total_timesteps=steps + 256)
    resumed = train(more, tmp_path, command=["test"], progress=False, resume=True)
    run = resumed.run
    assert run["status"] == "completed" and run["resumed_from"] == steps
    assert run["env_steps"] >= steps + 256 and resumed.policy is not None
    assert resumed.policy.is_file()
    assert run["evaluations"][0]["timesteps"] == 0  # the history goes on
    assert len(run["evaluations"]) > 1
    with pytest.raises(ValueError, match="nothing to resume"):
        train(more, tmp_path, progress=False, resume=True)


def test_a_stale_best_model_is_never_shipped(tmp_path):
    """A best_model.zip left by an earlier run is refused, or removed with --overwrite."""
    config = _config("total_timesteps=64", "eval_freq=0")
    run_dir = tmp_path / "residual_ppo_seed0"
    run_dir.mkdir()
    stale = PPO("MlpPolicy", "Pendulum-v1", device="cpu")  # any other model
    stale.save(run_dir / "best_model.zip")
    with pytest.raises(ValueError, match=r"already has files.*residual_ppo_seed0"):
        train(config, tmp_path, command=["test"], progress=False)
    assert (run_dir / "best_model.zip").is_file()  # refused: nothing touched
    result = train(config, tmp_path, command=["test"], progress=False, overwrite=True)
    assert result.run["selected"] == "final" and not (run_dir / "best_model.zip").exists()
    shipped = read_weights(result.policy.read_bytes(), "shipped")
    final = read_weights((run_dir / "final_model.zip").read_bytes(), "final")
    assert all(np.array_equal(shipped[k].numpy(), final[k].numpy()) for k in final)


def test_an_interruption_before_rl_leaves_a_record_and_no_checkpoint(tmp_path, monkeypatch):
    import agents.train as train_module

    config = _config("total_timesteps=64", "eval_freq=0")
    original = train_module.build_model

    def build_then_interrupt(*args, **kwargs):  # Ctrl-C as the model is set up
        original(*args, **kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(train_module, "build_model", build_then_interrupt)
    result = train(config, tmp_path, command=["test"], progress=False)
    monkeypatch.undo()
    assert result.run["status"] == "interrupted" and result.run["interrupted_during"] == "setup"
    assert result.policy is None and not checkpoint_dir(result.run_dir).exists()
    with pytest.raises(ValueError, match="no checkpoint to resume"):
        train(config, tmp_path, progress=False, resume=True)


def test_cli_names_a_bad_override_and_writes_nothing(tmp_path, capsys):
    import argparse

    parser = argparse.ArgumentParser()
    add_train_arguments(parser)
    config = str(CONFIGS / "residual_ppo.yaml")
    for value in ("n_envs=many", "hyperparams.gamma=[1", "policy.net_arch=7", "nothing"):
        args = parser.parse_args(["--config", config, "--out", str(tmp_path), "--set", value])
        assert run_train(args) == 2
        err = capsys.readouterr().err
        assert err.startswith("park-bench: error:") and "Traceback" not in err, err
    args = parser.parse_args(
        ["--config", config, "--out", str(tmp_path), "--checkpoint-every", "-1"]
    )
    assert run_train(args) == 2
    assert "checkpoint_every" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
