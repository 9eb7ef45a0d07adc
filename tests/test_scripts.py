"""The scripts are drivers over library modules (tested with those): here only that each one
starts, parses its arguments and turns bad input into exit status 2 with a message naming it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run_script(name: str, *args: str) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, str(ROOT / "scripts" / f"{name}.py"), *args]
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize(
    "name", ["paper_check", "planner_sweep", "bench_vector", "bench_multi_move"]
)
def test_a_script_starts(name: str) -> None:
    done = run_script(name, "--help")
    assert done.returncode == 0 and "usage:" in done.stdout


@pytest.mark.parametrize(
    ("name", "args", "named"),
    [
        ("planner_sweep", ["--step", "0"], "--step"),
        ("bench_vector", ["--seconds", "0"], "--seconds"),
        ("episode_gif", ["--every", "0"], "--every"),
        ("episode_gif", ["--agent", "expert,"], "--agent"),
        ("residual_teacher", ["--episodes", "0"], "--episodes"),
        ("outcomes_by_wheelbase", ["missing"], "missing"),
        ("learning_curves", ["--runs", "missing"], "missing"),
        ("success_by_start", ["policy.zip", "--episodes", "0"], "--episodes"),
        ("leaderboard", ["--reuse", "--suites", "standard", "--out", "missing"], "missing"),
        ("bench_multi_move", ["--repeats", "0"], "--repeats"),
        ("planner_outcomes", ["--unknown"], "--unknown"),
        ("baselines_table", ["--episodes", "0"], "--episodes"),
        ("bench_env", ["--seconds", "0"], "--seconds"),
        ("bench_env", ["--rounds", "0"], "--rounds"),
        ("reward_stop_steer", ["--bogus"], "--bogus"),
        ("ladder_difficulty", ["--episodes", "0"], "--episodes"),
        ("reversing_point_fit", ["--scenes", "3"], "--scenes"),
        ("multi_move_digests", ["--write", "x.json", "--episodes", "0"], "--episodes"),
        ("multi_move_digests", ["--compare", "missing.json"], "missing.json"),
        ("bench_make_vec", ["--calls", "0"], "--calls"),
        ("bench_planner", ["--repeats", "0"], "--repeats"),
        ("bench_ray_scaling", ["--episodes", "5"], "--episodes"),
        ("bench_make_vec", ["--sizes", "8", "0"], "--sizes"),
        ("baselines_table", ["--spec", "missing.yaml"], "missing.yaml"),
    ],
)
def test_bad_input_is_exit_status_2_naming_it(name: str, args: list[str], named: str) -> None:
    done = run_script(name, *args)
    assert done.returncode == 2 and named in done.stderr
