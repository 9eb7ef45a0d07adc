"""The evaluation end to end: files, determinism over workers, logs that re-score, bad input."""

from __future__ import annotations

import argparse
import json
import math

import gymnasium as gym
import numpy as np
import pytest
from scipy import stats

from agents.base import Agent
from agents.evaluate import (
    BUILTIN_AGENTS,
    CSV_COLUMNS,
    add_evaluate_arguments,
    console_summary,
    default_agent_specs,
    evaluate,
    log_path,
    read_csv,
    run_evaluate,
)
from agents.logs import read_log
from agents.manifest import write_manifest
from agents.report import t_interval, wilson_interval
from park_env.core.path import PATH_FIELDS, PathSamples
from park_env.core.plan_file import scene_of_plan_file
from park_env.task.metrics import LOG_COLUMNS, METRIC_NAMES, metrics_from_log
from park_env.task.success import SuccessTolerance

VEHICLE = "car"  # the shortest episodes in steps: the test stays quick
AGENTS = ("expert", "discontinuous")
EPISODES = 3


class ReverseIntoKerbAgent(Agent):
    """Reverses at full speed with the steering turning towards the kerb: hits the car behind
    (reversing straight only drives down the empty driving line)."""

    name = "reverse"

    def reset(self, observation, info):
        pass

    def act(self, observation):
        return np.array([-1.0, -1.0])


@pytest.fixture(scope="module")
def evaluation(tmp_path_factory):
    out = tmp_path_factory.mktemp("evaluation")
    result = evaluate(
        list(AGENTS), "standard", EPISODES, 0, out, VEHICLE, workers=1, progress=False
    )
    return result


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or np.isclose(a, b, rtol=1e-12, atol=1e-12)


def test_every_file_is_written(evaluation):
    out = evaluation.out_dir
    expected = [log_path(out, a, i) for a in AGENTS for i in range(EPISODES)]
    expected += [out / n for n in ("metrics.csv", "summary.md", "run.json")]
    expected += [out / n for n in ("paths.png", "profiles.png", "outcomes.png", "complete.json")]
    assert sorted(evaluation.files) == sorted(expected)
    assert sorted(p.name for p in out.iterdir()) == sorted(
        {p.relative_to(out).parts[0] for p in expected}
    )
    for path in expected:
        assert path.is_file() and path.stat().st_size > 0, path
    for name in ("paths.png", "profiles.png", "outcomes.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    run = json.loads((out / "run.json").read_text())
    assert run["episodes"] == EPISODES and run["vehicle"] == VEHICLE
    assert [a["name"] for a in run["agents"]] == list(AGENTS)


def test_csv_rows_and_columns(evaluation):
    rows = read_csv(evaluation.out_dir / "metrics.csv")
    assert list(rows[0]) == list(CSV_COLUMNS)
    assert [(r["agent"], r["episode"]) for r in rows] == [
        (a, i) for a in AGENTS for i in range(EPISODES)
    ]
    # The same scene for both agents: the same seed per episode, distinct across episodes.
    seeds = {(r["agent"], r["episode"]): r["seed"] for r in rows}
    assert all(seeds[("expert", i)] == seeds[("discontinuous", i)] for i in range(EPISODES))
    assert len({seeds[("expert", i)] for i in range(EPISODES)}) == EPISODES
    assert all(r["success"] == 1 and r["collision"] == 0 for r in rows)


def test_worker_count_does_not_change_the_results(evaluation, tmp_path):
    again = evaluate(
        list(AGENTS), "standard", EPISODES, 0, tmp_path, VEHICLE, workers=2, progress=False
    )
    first = (evaluation.out_dir / "metrics.csv").read_bytes()
    assert (tmp_path / "metrics.csv").read_bytes() == first
    assert again.summary == evaluation.summary
    for a in AGENTS:
        for i in range(EPISODES):
            one = log_path(evaluation.out_dir, a, i).read_bytes()
            assert log_path(tmp_path, a, i).read_bytes() == one, (a, i)


def test_metrics_recomputed_from_the_logs_equal_the_csv(evaluation):
    rows = read_csv(evaluation.out_dir / "metrics.csv")
    for row in rows:
        # Only numpy, the plan-file scene rebuild and metrics_from_log: the format suffices.
        with np.load(log_path(evaluation.out_dir, row["agent"], row["episode"])) as data:
            meta = json.loads(str(data["meta"]))
            arrays = {c: data[c] for c in LOG_COLUMNS}
            reference = PathSamples(**{f: data[f"reference_{f}"] for f in PATH_FIELDS})
        metrics = metrics_from_log(
            arrays,
            scene_of_plan_file(meta),
            tolerance=SuccessTolerance(**meta["success_tolerance"]),
            reference=reference,
        )
        for name in METRIC_NAMES:
            assert same(float(metrics[name]), float(row[name])), (row["agent"], name)
        assert meta["agent"] == row["agent"] and meta["seed"] == row["seed"]
        assert meta["outcome"]["success"] == bool(row["success"])


def test_env_metrics_agree_with_the_logs(evaluation):
    rows = read_csv(evaluation.out_dir / "metrics.csv")
    assert all(r["env_agrees"] == 1 for r in rows)


def test_summary_tables_name_every_metric(evaluation):
    text = evaluation.summary
    assert text == (evaluation.out_dir / "summary.md").read_text()
    for name in METRIC_NAMES:
        assert f"`{name}`" in text
    assert "expert − discontinuous" in text


def test_the_console_summary_is_short_and_names_the_tables(evaluation):
    lines = console_summary(evaluation).splitlines()
    assert len(lines) == len(AGENTS) + 1  # one line per agent and where the tables are
    for agent, line in zip(AGENTS, lines, strict=False):
        successes = sum(r["success"] for r in evaluation.rows if r["agent"] == agent)
        assert line.startswith(agent) and f"success {successes}/{EPISODES}" in line
    assert lines[-1].endswith(str(evaluation.out_dir / "summary.md"))
    assert max(len(line) for line in lines[:-1]) < 80


def test_help_lists_every_builtin_agent():
    parser = argparse.ArgumentParser()
    add_evaluate_arguments(parser)
    agents_help = " ".join(parser.format_help().split()).split("--agents LIST", 1)[1]
    for name in BUILTIN_AGENTS:
        assert f" {name}," in agents_help or f" {name} " in agents_help, name


def test_a_colliding_run_is_scored_as_a_collision(tmp_path):
    agent = ReverseIntoKerbAgent(VEHICLE)
    result = evaluate([agent], "standard", 1, 0, tmp_path, VEHICLE, workers=1, progress=False)
    (row,) = result.rows
    assert row["collision"] == 1 and row["success"] == 0
    log = read_log(log_path(tmp_path, "reverse", 0))
    assert log.meta["outcome"]["collision"] and log.meta["outcome"]["terminated"]
    recomputed = log.metrics()
    assert recomputed["collision"] and not recomputed["success"]
    assert np.all(log.columns["action_speed"][1:] == -1.0)
    assert row["env_agrees"] == 1


def _run(argv):
    parser = argparse.ArgumentParser()
    add_evaluate_arguments(parser)
    return run_evaluate(parser.parse_args(argv))


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["--agents", "expert,robot"], "'robot'"),
        (["--agents", "missing/policy.zip"], "'missing/policy.zip'"),
        (["--agents", "expert,"], "'expert,'"),
        (["--suite", "hardest"], "'hardest'"),
        (["--episodes", "0"], "episodes"),
        (["--episodes", "-4"], "-4"),
        (["--vehicle", "bus"], "'bus'"),
        (["--workers", "0"], "workers"),
        (["--seed", "-1"], "seed"),
    ],
)
def test_bad_input_exits_2_naming_the_value(argv, named, tmp_path, capsys):
    code = _run([*argv, "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("park-bench: error: ") and named in err
    assert not (tmp_path / "out" / "metrics.csv").exists()


def test_default_agents_are_the_builtins_and_the_manifests_policies(tmp_path):
    assert default_agent_specs(tmp_path / "manifest.json") == ["expert", "discontinuous"]
    for name in ("b.zip", "a.zip", "notes.txt"):
        (tmp_path / name).write_bytes(b"")
    assert default_agent_specs(tmp_path / "manifest.json") == ["expert", "discontinuous"]
    write_manifest(tmp_path)
    assert default_agent_specs(tmp_path / "manifest.json") == [
        "expert",
        "discontinuous",
        str(tmp_path / "a.zip"),
        str(tmp_path / "b.zip"),
    ]


def test_t_interval_by_hand():
    e = t_interval([1.0, 2.0, 3.0, float("nan")])
    half = stats.t.ppf(0.975, 2) * 1.0 / math.sqrt(3)  # sd of 1, 2, 3 is 1
    assert e.n == 3 and e.mean == 2.0
    assert math.isclose(e.low, 2.0 - half) and math.isclose(e.high, 2.0 + half)
    assert math.isclose(half, 2.484, abs_tol=1e-3)
    single = t_interval([5.0])
    assert single.mean == 5.0 and math.isnan(single.low) and single.n == 1
    assert t_interval([]).n == 0


def test_wilson_interval_by_hand():
    # Published values: 0 of 10 → [0, 0.2775]; 5 of 10 → [0.2366, 0.7634].
    zero = wilson_interval(0, 10)
    assert zero.mean == 0.0 and zero.low == 0.0 and math.isclose(zero.high, 0.2775, abs_tol=1e-4)
    half = wilson_interval(5, 10)
    assert math.isclose(half.low, 0.2366, abs_tol=1e-4)
    assert math.isclose(half.high, 0.7634, abs_tol=1e-4)
    with pytest.raises(ValueError, match="successes"):
        wilson_interval(11, 10)


# -- learned policies through the command ---------------------------------------------------------
@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    from stable_baselines3 import PPO

    env = gym.make("park_env/ParallelParking-v0", config={"vehicle": VEHICLE})
    model = PPO("MlpPolicy", env, n_steps=16, batch_size=16, n_epochs=1, seed=0, device="cpu")
    model.learn(16)
    path = tmp_path_factory.mktemp("policies") / "tiny_ppo.zip"
    model.save(path)
    return path


def test_a_policy_file_is_an_agent(policy_file, tmp_path):
    out = tmp_path / "out"
    argv = ["--agents", f"expert,{policy_file}", "--episodes", "1", "--vehicle", VEHICLE]
    assert _run([*argv, "--workers", "1", "--out", str(out)]) == 0
    rows = read_csv(out / "metrics.csv")
    assert [r["agent"] for r in rows] == ["expert", "tiny_ppo"]
    assert log_path(out, "tiny_ppo", 0).is_file()


def test_a_policy_for_another_env_exits_2(policy_file, tmp_path, capsys):
    sidecar = policy_file.with_suffix(".json")
    sidecar.write_text(json.dumps({"env_id": "park_env/ParallelParkingTrack-v0"}))
    try:
        argv = ["--agents", str(policy_file), "--vehicle", VEHICLE, "--out", str(tmp_path)]
        assert _run(argv) == 2
    finally:
        sidecar.unlink()
    err = capsys.readouterr().err
    assert "observation space mismatch" in err and str(policy_file) in err


def test_the_leaderboard(tmp_path):
    from agents.leaderboard import leaderboard, leaderboard_agents, reused_rows

    specs = leaderboard_agents("expert,discontinuous")
    assert specs == ["expert", "discontinuous"]
    results = {
        suite: evaluate(specs, suite, 2, 0, tmp_path / suite, "romeo-4r", 1, False).rows
        for suite in ("standard", "tight")
    }
    text = leaderboard(results, specs, 2, "romeo-4r")
    rows = {line.split(" | ")[0][2:]: line for line in text.splitlines() if line.startswith("| ")}
    assert set(rows) >= {"expert", "discontinuous"}
    assert rows["expert"].count("(2/2)") == 2  # the expert parks both scenes of both suites
    assert (tmp_path / "tight" / "summary.md").is_file()
    # The same table from the evaluations on disk, none run again.
    reused = {suite: reused_rows(tmp_path / suite, suite, 2, "romeo-4r") for suite in results}
    assert leaderboard(reused, specs, 2, "romeo-4r") == text
    with pytest.raises(ValueError, match="not \\('standard', 'romeo-4r', 3, 0\\)"):
        reused_rows(tmp_path / "standard", "standard", 3, "romeo-4r")  # recorded with 2
    with pytest.raises(ValueError, match="no evaluation to reuse"):
        reused_rows(tmp_path / "rainy", "rainy", 2, "romeo-4r")
    assert leaderboard_agents(None)[2:4] == ["adaptive", "replan"]
