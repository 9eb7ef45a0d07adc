"""Training sweeps: seeds and grids parsed with clear errors, one run per (grid point, seed)
with its normal files, a table across seeds and curves; the same runs on a local Ray."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from test_train import TINY as TRAIN_TINY
from test_train import TINY_BY_ALGO

from agents.curves import mean_curves
from agents.sweep import parse_grid, parse_seeds, plan_runs, sweep

RESIDUAL = Path(__file__).resolve().parents[1] / "configs" / "residual_ppo.yaml"
TINY = (*TRAIN_TINY, *TINY_BY_ALGO["ppo"], "total_timesteps=128")  # a few seconds per run


def test_mean_curves_average_the_runs_at_each_validation(tmp_path):
    records = []
    for i, rates in enumerate(([0.0, 0.5], [0.2, 1.0])):
        evaluations = [{"timesteps": 100 * k, "success_rate": r} for k, r in enumerate(rates)]
        records.append(tmp_path / f"r{i}.run.json")
        records[-1].write_text(json.dumps({"evaluations": evaluations}))
    rows = mean_curves(records)
    assert [(r["env_steps"], r["mean"], r["runs"]) for r in rows] == [(0, 0.1, 2), (100, 0.75, 2)]
    assert rows[1]["low"] < 0.75 < rows[1]["high"]


def test_seeds_and_grids_parse_or_name_the_bad_text():
    assert parse_seeds("0-2") == [0, 1, 2]
    assert parse_seeds("0,3,5-6") == [0, 3, 5, 6]
    for bad in ("2-0", "a", "0,0", ""):
        with pytest.raises(ValueError, match="--seeds"):
            parse_seeds(bad)
    assert parse_grid(["policy.net_arch=[64,64],[32]", "gamma=0.9,0.99"]) == [
        ("policy.net_arch", [[64, 64], [32]]),
        ("gamma", [0.9, 0.99]),
    ]
    for bad in ("gamma", "=1,2", "gamma="):
        with pytest.raises(ValueError, match="--grid must look like key=v1,v2"):
            parse_grid([bad])


def test_runs_are_the_product_of_points_and_seeds_with_the_points_named():
    runs = plan_runs(RESIDUAL, [0, 1], parse_grid(["hyperparams.gamma=0.9,0.99"]), TINY)
    assert [r.name for r in runs] == [
        "residual_ppo__gamma-0.9_seed0",
        "residual_ppo__gamma-0.9_seed1",
        "residual_ppo__gamma-0.99_seed0",
        "residual_ppo__gamma-0.99_seed1",
    ]
    assert runs[2].config.hyperparams.gamma == 0.99 and runs[2].config.n_envs == 4
    with pytest.raises(ValueError, match="gamma"):  # a bad value is found before any run
        plan_runs(RESIDUAL, [0], parse_grid(["hyperparams.gamma=2.0"]), TINY)


def _check_sweep(out, backend, **kwargs):
    result = sweep(RESIDUAL, [0, 1], (), TINY, out, backend, **kwargs)
    assert not result.failures
    assert [r["run"] for r in result.rows] == ["residual_ppo_seed0", "residual_ppo_seed1"]
    for row in result.rows:
        assert row["status"] == "completed" and row["env_steps"] >= 128
        for suffix in (".zip", ".json", ".run.json"):
            assert (out / f"{row['run']}{suffix}").is_file()
    assert "| `residual_ppo` | 2 |" in (out / "sweep.md").read_text()
    assert (out / "curves.png").stat().st_size > 0 and (out / "curves_mean.png").is_file()
    assert json.loads((out / "sweep.json").read_text())["backend"] == backend
    return result


def test_a_two_run_sweep_runs_one_after_another(tmp_path):
    _check_sweep(tmp_path / "local", "local")
    # Run again into the same folder: each run refuses the earlier one's files, named.
    again = sweep(RESIDUAL, [0, 1], (), TINY, tmp_path / "local")
    assert [name for name, _ in again.failures] == ["residual_ppo_seed0", "residual_ppo_seed1"]
    assert "already has files" in again.failures[0][1] and not again.rows
    assert "| `residual_ppo` | 2 |" in (tmp_path / "local" / "sweep.md").read_text()  # kept
    # With reuse the completed runs are taken as they are and only a new seed trains.
    (tmp_path / "local" / "sweep.md").unlink()
    reused = sweep(RESIDUAL, [0, 1, 2], (), TINY, tmp_path / "local", reuse=True)
    assert not reused.failures and [r["run"] for r in reused.rows][-1] == "residual_ppo_seed2"
    assert "| `residual_ppo` | 3 |" in (tmp_path / "local" / "sweep.md").read_text()
    with pytest.raises(ValueError, match="reuse and overwrite"):
        sweep(RESIDUAL, [0], (), TINY, tmp_path / "local", reuse=True, overwrite=True)


def test_a_two_run_sweep_runs_on_a_local_ray(tmp_path):
    pytest.importorskip("ray")
    result = _check_sweep(tmp_path / "ray", "ray", workers=2)
    records = [
        json.loads((tmp_path / "ray" / f"{r['run']}.run.json").read_text()) for r in result.rows
    ]
    assert [r["seed"] for r in records] == [0, 1]


def test_the_command_exits_2_naming_bad_seeds(capsys):
    from park_env.cli import main

    assert main(["sweep", "--config", str(RESIDUAL), "--seeds", "2-1"]) == 2
    assert "--seeds must look like 0-2 or 0,3,5-6, got '2-1'" in capsys.readouterr().err


def test_two_chained_configs_and_their_held_out_table_come_from_one_command(
    tmp_path, monkeypatch, capsys
):
    """The tracking curriculum's two stages in one sweep: each seed's second stage starts from
    its own first stage (init_policy with {seed}, relative to the working directory), and
    --evaluate scores every run's policy on held-out scenes into sweep.md, evaluation.csv and
    the gathered table.md."""
    from park_env.cli import main

    monkeypatch.chdir(tmp_path)
    configs = Path(__file__).resolve().parents[1] / "configs" / "baselines"
    small = [f"--set={item}" for item in (*TINY, "policy.net_arch=[16, 16]")]
    args = [
        "sweep",
        "--config",
        str(configs / "tracking_ppo_curriculum.yaml"),
        str(configs / "tracking_ppo_curriculum_continued.yaml"),
        "--seeds",
        "1",
        *small,
        "--evaluate",
        "2",
    ]
    assert main(args) == 0, capsys.readouterr().err
    first, second = (
        Path("runs/sweep_tracking_ppo_curriculum"),
        Path("runs/sweep_tracking_ppo_curriculum_continued"),
    )
    for seed in (1,):
        record = json.loads(
            (second / f"tracking_ppo_curriculum_continued_seed{seed}.run.json").read_text()
        )
        assert record["config"]["init_policy"].endswith("_seed{seed}/final_model.zip")
        assert (first / f"tracking_ppo_curriculum_seed{seed}" / "final_model.zip").is_file()
    for out in (first, second):
        assert "## Held-out evaluation" in (out / "sweep.md").read_text()
        lines = (out / "evaluation.csv").read_text().splitlines()
        assert lines[0].startswith("point,level,episodes,success,success_low")
        assert len(lines) == 2 and ",start,2," in lines[1]
    table = Path("runs/table.md").read_text()
    assert "| `tracking_ppo_curriculum` | `start` | 2 |" in table
    assert "| `tracking_ppo_curriculum_continued` | `start` | 2 |" in table
    # A bad config among several is found before anything trains.
    assert main([*args[:3], "missing.yaml", *args[4:]]) == 2
