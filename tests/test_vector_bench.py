"""The vector bench (agents.vector_bench) on small inputs: its step counts, tables, CSV rows and
the report's assembly (the full bench is ``scripts/bench_vector.py``)."""

from __future__ import annotations

import math

import pytest

from agents.vector_bench import turnover as tb
from agents.vector_bench.env_steps import (
    ENV_STEPS_HEADER,
    EnvBench,
    env_benches,
    env_steps_rows,
    env_table,
    measure_envs,
)
from agents.vector_bench.ppo import PPO_HEADER, PPOBench, ppo_benches, ppo_rows, ppo_table
from agents.vector_bench.report import BenchSettings, report, with_make_vec_section
from agents.vector_bench.targets import BASELINE, FREE, TARGET_N, TARGET_TURNOVER_LIMIT
from park_env.envs.turnover import StepRun, TurnoverCase


@pytest.fixture(scope="module")
def envs() -> list[EnvBench]:
    items = env_benches([2])
    measure_envs(items, 0.02, 2)
    for b in items:
        b.release()
    return items


def test_every_env_is_timed_every_round(envs: list[EnvBench]) -> None:
    assert [b.name for b in envs] == [BASELINE, f"{FREE} (single env)", "ParkingVecEnv N = 2"]
    assert all(len(b.rounds) == 2 and b.best > 0 and b.env is None for b in envs)
    # Charging every scene a reset per episode limit can only slow it down.
    assert all(b.amortised <= b.best for b in envs)
    table = env_table(envs)
    assert table.count("\n") == 1 + len(envs) and "| 1.0× | 1.0× |" not in table.split("\n")[3]
    rows = env_steps_rows(envs)
    assert len(rows) == 2 * len(envs) and all(len(r) == len(ENV_STEPS_HEADER) for r in rows)
    assert [r[5] for r in rows[:2]] == [1, 2]  # the round


def test_turnover_steps_and_seeds() -> None:
    assert tb.turnover_steps(1, None) == (200, 20_000)
    assert tb.turnover_steps(1024, 50) == (50, 100)
    assert tb.turnover_seed(64) == 3_100_000 and tb.turnover_seed(1024) == 2_000_000
    # Enough bank episodes per scene for the longest case, at 3/4 of the limit on average.
    warmup, timed = tb.turnover_steps(1, 50)
    assert tb.episodes_per_scene(1) >= math.ceil((warmup + timed) / 37.5)


def step_run(rate: float, ends: int, resets: int, planned: int) -> StepRun:
    steps = 10_000
    return StepRun(steps / rate, steps, ends, 200 * ends, 0.01, resets, planned, 0.5 * steps / rate)


def turnover_items() -> list[tb.TurnoverBench]:
    """Made-up measurements of every regime at N = TARGET_N, banked and planned."""
    items = []
    for driver, limit in tb.REGIMES:
        for banked in (True, False):
            case = TurnoverCase(FREE, TARGET_N, driver, limit, banked)
            rate = (300_000.0 if driver == "random" else 200_000.0) / (1 if banked else 4)
            items.append(tb.TurnoverBench(case, [step_run(rate, 50, 50, 0 if banked else 50)]))
    return items


def test_the_turnover_table_and_verdicts() -> None:
    items = turnover_items()
    assert len(tb.turnover_pairs(items)) == len(tb.REGIMES)
    table = tb.turnover_table(items)
    assert table.count("\n") == 1 + len(tb.REGIMES)
    assert "| ParallelParking-v0 | 1024 | fixed | 200 | 200 |" in table
    assert "| 4.00× | 67% | 0 |" in table  # banked / planned, banked / random, resets planned
    verdicts = tb.turnover_verdicts(items)
    assert verdicts[0].startswith(f"* `{FREE}` at N = {TARGET_N}, episodes of 200 steps")
    assert (
        f"(limit {TARGET_TURNOVER_LIMIT})" in verdicts[0] and "it misses the target" in verdicts[0]
    )
    assert verdicts[1].startswith("* The free env there: 200,000 steps/s, it meets")
    rows = tb.turnover_rows(items)
    assert len(rows) == len(items) and all(len(r) == len(tb.TURNOVER_HEADER) for r in rows)


def test_a_new_turnover_section_replaces_the_old_one() -> None:
    head = ["# Bench", ""]
    targets = [f"* `{FREE}` at N = {TARGET_N}, episodes of 1 steps", "* The free env there: old"]
    tail = ["", "## Machine", ""]
    old = "\n".join(
        [*head, "## Episode turnover: old", "old table", "", "## Targets", "", *targets, *tail]
    )
    new = tb.replace_turnover(old, ["## Episode turnover: new", "new table", ""], ["* new"])
    assert new == "\n".join(
        [*head, "## Episode turnover: new", "new table", "", "## Targets", "", "* new", *tail]
    )
    with pytest.raises(ValueError, match="no turnover section"):
        tb.replace_turnover("# Bench\n", [], [])
    with pytest.raises(ValueError, match="no turnover target lines"):
        tb.replace_turnover("## Episode turnover\n\n## Targets\n", [], [])


def test_ppo_set_ups_share_the_samples_per_update() -> None:
    items = ppo_benches([2, 8], [64], 2048, [64, 2048])
    assert [(b.setup, b.n_envs, b.n_steps) for b in items[:3]] == [
        ("SubprocVecEnv", 2, 1024),
        ("SubprocVecEnv", 8, 256),
        ("ParkingVecEnv", 64, 32),
    ]
    with pytest.raises(ValueError, match="--samples 100 is not a multiple of n_envs 8"):
        ppo_benches([8], [64], 100, [64])


def test_ppo_on_the_vector_env_counts_its_timesteps() -> None:
    bench = PPOBench("ParkingVecEnv", 4, 16, 32)
    bench.run(64, seed=0)
    seconds, rollout, steps = bench.runs[0]
    assert steps == 64 and 0 < rollout < seconds
    assert ppo_rows([bench])[0][:7] == ["ParkingVecEnv", 4, 16, 32, "default", False, 1]
    assert len(ppo_rows([bench])[0]) == len(PPO_HEADER)


def test_the_report_holds_every_section(envs: list[EnvBench]) -> None:
    ppo = [
        PPOBench("SubprocVecEnv", 2, 64, 64, [(2.0, 1.5, 128)]),
        PPOBench("ParkingVecEnv", 4, 32, 64, [(0.5, 0.1, 128)]),
    ]
    assert "| 4.00× |" in ppo_table(ppo)
    settings = BenchSettings(2, 0.02, 1, 128, 128, 1, 1)
    load = ((1.0, 2.0, 3.0), (1.5, 2.5, 3.5))
    text = report(envs, ppo, turnover_items(), {}, settings, load, "bench", "abc1234")
    for heading in (
        "## Env steps per second",
        "## Episode turnover",
        "## PPO training",
        "## Machine",
    ):
        assert heading in text
    assert "PPO, batch size 64: ParkingVecEnv × 4 trains at 4.00×" in text
    assert "load average (1, 5, 15 min) 1.0, 2.0, 3.0 at the start" in text
    assert "commit abc1234." in text


def test_the_make_vec_section_is_kept() -> None:
    old = "# old report\n<!-- make_vec: begin -->\nmake_vec table\n"
    assert with_make_vec_section("new", old) == "new\n<!-- make_vec: begin -->\nmake_vec table\n"
    assert with_make_vec_section("new", "# old report\n") == "new"
