"""Learning-curve figures from run records: validation success against env steps and against
wall time, one line per run (:func:`agents.baselines.curve_points`), and the points as CSV."""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agents.baselines import curve_points

TIME_LABEL = "wall time (min, 2-core machine shared with other jobs)"


def save_curves(
    records: Sequence[Path], out: Path, title: str, chain: bool = False
) -> list[dict[str, Any]]:
    """Draw the runs of ``records`` into ``out`` (and their points into ``out`` as ``.csv``);
    ``chain``: each record continues the previous one, drawn after it. Returns the points."""
    import matplotlib.pyplot as plt

    fig, (by_steps, by_time) = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    rows = []
    step_offset = time_offset = 0.0
    for record in records:
        points = [p for p in curve_points(record) if p["success_rate"] is not None]
        label = record.name.removesuffix(".run.json")
        steps = [(step_offset + p["env_steps"]) / 1e6 for p in points]
        minutes = [(time_offset + (p["wall_time_s"] or 0)) / 60 for p in points]
        if chain:
            step_offset += points[-1]["env_steps"]
            time_offset += json.loads(record.read_text())["wall_time_s"]["total"]
        success = [p["success_rate"] for p in points]
        by_steps.plot(steps, success, marker=".", label=label)
        by_time.plot(minutes, success, marker=".", label=label)
        rows += [{"run": label, **p} for p in points]
    by_steps.set_xlabel("env steps (M)")
    by_time.set_xlabel(TIME_LABEL)
    by_steps.set_ylabel("validation success rate")
    for ax in (by_steps, by_time):
        ax.grid(alpha=0.3)
        ax.set_ylim(-0.02, 1.02)
    by_steps.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    if rows:
        with open(out.with_suffix(".csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    return rows
