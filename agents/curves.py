"""Learning-curve figures from run records: validation success against env steps and against
wall time, one line per run (:func:`agents.baselines.curve_points`), and the points as CSV."""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from agents.baselines import curve_points

TIME_LABEL = "wall time (min, 2-core machine shared with other jobs)"


def check_chain_length(records: int, chain_length: int) -> None:
    """``ValueError`` unless ``chain_length`` is 0 (no chains) or divides ``records``."""
    if chain_length < 0 or (chain_length and records % chain_length):
        raise ValueError(f"chain_length must divide the {records} records, got {chain_length}")


def chain_offsets(records: Sequence[Path], chain_length: int) -> list[tuple[float, float]]:
    """Per record, the env steps and wall time (s) it is drawn after: 0 for the first of each
    chain of ``chain_length`` consecutive records (0: no chains), the sum of the earlier
    records' last validation step and total wall time for the others."""
    check_chain_length(len(records), chain_length)
    offsets = []
    steps = seconds = 0.0
    for i, record in enumerate(records):
        if not chain_length or i % chain_length == 0:
            steps = seconds = 0.0  # a new chain starts at the origin
        offsets.append((steps, seconds))
        points = [p for p in curve_points(record) if p["success_rate"] is not None]
        steps += points[-1]["env_steps"]
        seconds += json.loads(record.read_text())["wall_time_s"]["total"]
    return offsets


def save_curves(
    records: Sequence[Path], out: Path, title: str, chain: bool = False, chain_length: int = 0
) -> list[dict[str, Any]]:
    """Draw the runs of ``records`` into ``out`` (and their points into ``out`` as ``.csv``);
    ``chain``: each record continues the previous one, drawn after it; ``chain_length`` k > 0:
    so within each run of k consecutive records (e.g. two stages of each of three seeds).
    Returns the points."""
    import matplotlib.pyplot as plt

    offsets = chain_offsets(records, len(records) if chain else chain_length)
    fig, (by_steps, by_time) = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    rows = []
    for record, (step_offset, time_offset) in zip(records, offsets, strict=True):
        points = [p for p in curve_points(record) if p["success_rate"] is not None]
        label = record.name.removesuffix(".run.json")
        steps = [(step_offset + p["env_steps"]) / 1e6 for p in points]
        minutes = [(time_offset + (p["wall_time_s"] or 0)) / 60 for p in points]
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


def mean_curves(records: Sequence[Path]) -> list[dict[str, Any]]:
    """Validation success over runs at each env-step count their validations share: mean and
    95 % Student-t interval (:func:`agents.report.t_interval`) and the number of runs."""
    from agents.report import t_interval

    by_step: dict[int, list[float]] = {}
    for record in records:
        for p in curve_points(record):
            if p["success_rate"] is not None:
                by_step.setdefault(p["env_steps"], []).append(float(p["success_rate"]))
    rows = []
    for steps in sorted(by_step):
        est = t_interval(by_step[steps])
        rows.append({"env_steps": steps, "mean": est.mean, "low": est.low, "high": est.high})
        rows[-1]["runs"] = est.n
    return rows


def save_mean_curves(groups: Mapping[str, Sequence[Path]], out: Path, title: str) -> None:
    """One line per group of runs (e.g. a sweep's grid point over its seeds): the mean
    validation success against env steps with its 95 % interval shaded."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4))
    for label, records in groups.items():
        rows = mean_curves(records)
        steps = [r["env_steps"] / 1e6 for r in rows]
        ax.plot(steps, [r["mean"] for r in rows], marker=".", label=label)
        ax.fill_between(steps, [r["low"] for r in rows], [r["high"] for r in rows], alpha=0.2)
    ax.set_xlabel("env steps (M)")
    ax.set_ylabel("validation success rate (mean over seeds, 95 % CI)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
