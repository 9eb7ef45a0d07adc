"""The worker-scaling bench (agents.scaling_bench): its arithmetic, its report and a tiny real
evaluation timing on the local backend (the Ray set-ups run in the bench itself)."""

from __future__ import annotations

import csv

import pytest

from agents.scaling_bench import (
    BenchSettings,
    evaluation_rows,
    report,
    time_evaluations,
    write_outputs,
)


def test_rows_give_the_slope_per_episode_and_the_intercept():
    times = {("local", 1, 10): [3.0, 2.0], ("local", 1, 50): [7.0, 6.5, 6.0]}
    (row,) = evaluation_rows(times, (10, 50), [("local", 1)])
    assert row["best_s"] == 6.0 and row["median_s"] == 6.5 and row["runs"] == 3
    assert row["per_item_s"] == pytest.approx(0.1)  # (6 - 2) / 40
    assert row["fixed_s"] == pytest.approx(1.0)  # 2 - 0.1 * 10


def test_a_tiny_local_timing_writes_the_three_outputs(tmp_path):
    loads: list[float] = []
    times = time_evaluations((1, 2), 1, tmp_path / "runs", [("local", 1)], loads)
    assert set(times) == {("local", 1, 1), ("local", 1, 2)} and len(loads) == 2
    rows = evaluation_rows(times, (1, 2), [("local", 1)])
    text = report(rows, BenchSettings(2, 1, 64), loads, startup=1.5)
    assert "--episodes 2 --repeats 1 --sweep-steps 64" in text and "1.5 s" in text
    assert "| evaluate 2 expert episodes | local | 1 |" in text
    out = tmp_path / "scaling"
    write_outputs(out, rows, text, loads)
    assert (out / "scaling.md").read_text() == text and (out / "scaling.png").stat().st_size
    with (out / "scaling.csv").open() as f:
        assert [r["backend"] for r in csv.DictReader(f)] == ["local"]
