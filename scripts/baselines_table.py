"""The RL baseline table: every row of a YAML spec scored on held-out scenes of its level.

    python scripts/baselines_table.py [--spec results/baselines/table.yaml] [--episodes 200]
        [--out results/baselines]

The spec (read with yaml.safe_load) is a list of rows::

    - {algorithm: PPO + curriculum, task: tracking, level: start,
       policies: [results/policies/tracking_ppo_curriculum_seed0.zip], records: [...]}
    - {algorithm: expert, task: tracking, level: start, driver: expert}

Each policy (an SB3 model file with its sidecar) or the expert drives one episode in each of
the held-out scenes eval_seed(0 … episodes − 1) of the row's level; several policies of one row
(seeds) are pooled, and each seed's success is listed beside; a row's own ``episodes`` entry
overrides --episodes. Writes table.md and table.csv (``--append``: adds the rows to them):
success and collisions (Wilson), time, max_curv_rate and dry_steer (Student-t), 95 %
intervals, and the training budget from the run records (env steps, wall time).
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.baselines import METRICS, expert_driver, level_ends, policy_driver, table_row


def row_ends(row: dict[str, Any], episodes: int) -> list[list[dict[str, Any]]]:
    """The episode ends of each of the row's drivers (one per seed's policy, or the expert)."""
    if row.get("driver") == "expert":
        env_id, env_config, act = expert_driver()
        env_config = {**env_config, **row.get("env_config", {})}
        return [level_ends(env_id, row["level"], env_config, act, episodes)]
    by_policy = []
    for policy in row["policies"]:
        env_id, env_config, act = policy_driver(policy)
        by_policy.append(level_ends(env_id, row["level"], env_config, act, episodes))
    return by_policy


def by_seed(groups: list[list[dict[str, Any]]]) -> str:
    """Each seed's success rate, "—" for a single driver."""
    if len(groups) < 2:
        return "—"
    return " / ".join(f"{np.mean([float(e['success']) > 0.5 for e in g]):.3f}" for g in groups)


def budget(row: dict[str, Any]) -> tuple[str, str]:
    steps, minutes = [], []
    for record in row.get("records", []):
        run = json.loads(Path(record).read_text())
        steps.append(run["env_steps"])
        minutes.append(run["wall_time_s"]["total"] / 60)
    if not steps:
        return "—", "—"
    s = "/".join(f"{x / 1e6:.2f} M" for x in steps)
    m = "/".join(f"{x:.1f}" for x in minutes)
    return s, m


def cell(value: tuple[float, float, float], digits: int = 3) -> str:
    mean, low, high = value
    if mean != mean:
        return "—"
    if low != low:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spec", type=Path, default=Path("results/baselines/table.yaml"))
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--out", type=Path, default=Path("results/baselines"))
    parser.add_argument(
        "--append", action="store_true", help="add the rows to an existing table.md/table.csv"
    )
    args = parser.parse_args()
    rows = yaml.safe_load(args.spec.read_text())
    header = [
        "algorithm",
        "task",
        "level",
        "episodes",
        *METRICS,
        "success by seed",
        "env_steps",
        "train_min",
    ]
    md = [
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
    ]
    out_rows = []
    for row in rows:
        groups = row_ends(row, int(row.get("episodes", args.episodes)))
        result = table_row([e for g in groups for e in g])
        seeds = by_seed(groups)
        steps, minutes = budget(row)
        out_rows.append(
            {
                "algorithm": row["algorithm"],
                "task": row["task"],
                "level": row["level"],
                "episodes": result["episodes"],
                **{m: result[m][0] for m in METRICS},
                **{f"{m}_low": result[m][1] for m in METRICS},
                **{f"{m}_high": result[m][2] for m in METRICS},
                "success_by_seed": seeds,
                "env_steps": steps,
                "train_min": minutes,
            }
        )
        cells = [cell(result[m], 3 if m in ("success", "collision") else 2) for m in METRICS]
        md.append(
            f"| {row['algorithm']} | {row['task']} | `{row['level']}` | {result['episodes']} | "
            + " | ".join(cells)
            + f" | {seeds} | {steps} | {minutes} |"
        )
        print(md[-1], flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    md_file, csv_file = args.out / "table.md", args.out / "table.csv"
    if args.append:
        md_file.write_text(md_file.read_text() + "\n".join(md[2:]) + "\n")
    else:
        md_file.write_text(
            "# RL baselines (generated by scripts/baselines_table.py; see README.md)\n\n"
            + "\n".join(md)
            + "\n"
        )
    with open(csv_file, "a" if args.append else "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(out_rows[0]))
        if not args.append:
            writer.writeheader()
        writer.writerows(out_rows)


if __name__ == "__main__":
    main()
