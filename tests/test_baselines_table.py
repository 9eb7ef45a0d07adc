"""The RL baseline table's rows (agents.baselines_table) on synthetic episode ends and a short
expert run (the whole table is ``scripts/baselines_table.py``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from agents import baselines_table as bt


def ends(successes: list[bool]) -> list[dict[str, Any]]:
    return [
        {"success": s, "collision": 0.0, "time": 2.0 + i, "max_curv_rate": 0.5, "dry_steer": 0.0}
        for i, s in enumerate(successes)
    ]


def test_budget_reads_the_run_records(tmp_path: Path) -> None:
    records = []
    for k, (steps, seconds) in enumerate([(1_500_000, 600.0), (2_000_000, 90.0)]):
        path = tmp_path / f"run{k}.json"
        path.write_text(json.dumps({"env_steps": steps, "wall_time_s": {"total": seconds}}))
        records.append(str(path))
    assert bt.budget({"records": records}) == ("1.50 M/2.00 M", "10.0/1.5")
    assert bt.budget({}) == ("—", "—")


def test_an_entry_pools_the_seeds_and_lists_each() -> None:
    row = {"algorithm": "PPO", "task": "tracking", "level": "start"}
    csv_row, line = bt.entry(row, [ends([True, False]), ends([True, True])])
    assert csv_row["episodes"] == 4 and csv_row["success"] == 0.75
    assert csv_row["success_by_seed"] == "0.500 / 1.000"
    assert csv_row["env_steps"] == csv_row["train_min"] == "—"
    assert set(csv_row) >= {f"{m}_{end}" for m in bt.METRICS for end in ("low", "high")}
    assert line.startswith("| PPO | tracking | `start` | 4 | ")
    assert line.endswith(" | 0.500 / 1.000 | — | — |")
    assert line.count(" | ") == len(bt.HEADER) - 1


def test_the_table_file_has_the_title_and_header() -> None:
    lines = bt.header_lines()
    assert lines[0] == "| " + " | ".join(bt.HEADER) + " |"
    text = bt.markdown_file([*lines, "| a |"])
    assert text == bt.TITLE + "\n\n" + "\n".join([*lines, "| a |"]) + "\n"


def test_an_expert_row_is_scored_over_its_own_episodes() -> None:
    row = {"algorithm": "expert", "task": "tracking", "level": "near_goal", "driver": "expert"}
    csv_row, _ = bt.table_entry({**row, "episodes": 2}, 5)
    assert csv_row["episodes"] == 2 and csv_row["success"] == 1.0
