"""Learning curves of the RL baselines: validation success against env steps and against wall
time, one figure per task, every run record given (one line per run; with --chain each run
continues the previous one and is drawn after it).

    python scripts/baselines_curves.py --task tracking RECORD.run.json ... \
        [--out results/baselines/curves_tracking.png]

Also writes the points as CSV beside the figure.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib.pyplot as plt

from agents.baselines import curve_points


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--task", required=True)
    parser.add_argument("records", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument(
        "--chain",
        action="store_true",
        help="each record continues the previous one (init_policy): offset its steps and time",
    )
    args = parser.parse_args()
    out = args.out or Path(f"results/baselines/curves_{args.task}.png")
    fig, (by_steps, by_time) = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    rows = []
    step_offset = time_offset = 0.0
    for record in args.records:
        points = [p for p in curve_points(record) if p["success_rate"] is not None]
        label = record.name.removesuffix(".run.json")
        steps = [(step_offset + p["env_steps"]) / 1e6 for p in points]
        minutes = [(time_offset + (p["wall_time_s"] or 0)) / 60 for p in points]
        if args.chain:
            step_offset += points[-1]["env_steps"]
            time_offset += json.loads(record.read_text())["wall_time_s"]["total"]
        success = [p["success_rate"] for p in points]
        by_steps.plot(steps, success, marker=".", label=label)
        by_time.plot(minutes, success, marker=".", label=label)
        rows += [{"run": label, **p} for p in points]
    by_steps.set_xlabel("env steps (M)")
    by_time.set_xlabel("wall time (min, 2-core machine shared with other jobs)")
    by_steps.set_ylabel("validation success rate")
    for ax in (by_steps, by_time):
        ax.grid(alpha=0.3)
        ax.set_ylim(-0.02, 1.02)
    by_steps.legend(fontsize=7)
    fig.suptitle(f"{args.task}: validation success (64 validation scenes, deterministic policy)")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
