"""Learning curves of free parking with and without expert reference shaping, from run records.

:func:`read_runs` reads the run records ``<run>.run.json`` that ``park-bench train`` wrote for
the configs ``shaping_on_ppo`` (``reward.reference_shaping`` = 1) and ``shaping_off_ppo`` (= 0,
the free env's default), and their reverse-curriculum variants ``shaping_{on,off}_curriculum_ppo``,
one per seed; :func:`save_figure` draws against env steps the validation success rate (episodes
from the scene's start pose), the curriculum's hardest training start (``lo``, the share of the
expert's path already driven; 0 is the benchmark's start) and the validation mean return: the
mean over seeds with the range (min–max) shaded; :func:`csv_rows` is every evaluation.
The command is ``scripts/learning_curves.py``.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

SETTINGS = {  # name: (label, colour, line style: dashed on top, so equal curves both show)
    "shaping_off_ppo": ("no shaping (default)", "#1f77b4", "-"),
    "shaping_on_ppo": ("reference shaping 1.0", "#d62728", "--"),
    "shaping_off_curriculum_ppo": ("no shaping, curriculum", "#2ca02c", "-"),
    "shaping_on_curriculum_ppo": ("reference shaping 1.0, curriculum", "#ff7f0e", "--"),
}
CSV_COLUMNS = (
    "setting",
    "seed",
    "timesteps",
    "success_rate",
    "collision_rate",
    "mean_reward",
    "mean_time",
    "wall_time_s",
    "curriculum_low",
)


def read_runs(runs: Path) -> dict[str, dict[int, list[dict[str, Any]]]]:
    """``{config name: {seed: evaluations}}`` of the shaping runs under ``runs``."""
    out: dict[str, dict[int, list[dict[str, Any]]]] = defaultdict(dict)
    for path in sorted(runs.glob("*.run.json")):
        record = json.loads(path.read_text())
        name = record["config"]["name"]
        if name in SETTINGS:
            changes = record.get("curriculum") or []
            out[name][int(record["seed"])] = [
                {**e, "curriculum_low": curriculum_low(changes, e["timesteps"])}
                for e in record["evaluations"]
            ]
    if not out:
        raise ValueError(f"no run records of {sorted(SETTINGS)} under {str(runs)!r}")
    return dict(out)


def curriculum_low(changes: list[dict[str, Any]], timesteps: int) -> float:
    """The curriculum's ``lo`` in force at ``timesteps`` (0 without a curriculum)."""
    low = 0.0
    for change in changes:
        if change["timesteps"] <= timesteps:
            low = float(change["start_share"][0])
    return low


def curve(evaluations: dict[int, list[dict[str, Any]]], key: str) -> tuple[np.ndarray, ...]:
    """Steps and the mean, min and max over seeds of ``key`` at the evaluations all share."""
    steps = sorted(set.intersection(*({e["timesteps"] for e in ev} for ev in evaluations.values())))
    table = np.array(
        [
            [next(e[key] for e in ev if e["timesteps"] == t) for t in steps]
            for ev in evaluations.values()
        ],
        dtype=float,
    )
    return np.array(steps), table.mean(axis=0), table.min(axis=0), table.max(axis=0)


def save_figure(runs: dict[str, dict[int, list[dict[str, Any]]]], path: Path) -> None:
    fig = Figure(figsize=(15, 4.2), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 3)
    for name, (label, colour, style) in SETTINGS.items():
        if name not in runs:
            continue
        seeds = len(runs[name])
        for ax, key in zip(axes, ("success_rate", "curriculum_low", "mean_reward"), strict=True):
            if key == "curriculum_low" and "curriculum" not in name:
                continue
            steps, mean, low, high = curve(runs[name], key)
            seed_text = f"{seeds} seed" + ("s" if seeds != 1 else "")
            ax.plot(steps, mean, style, color=colour, label=f"{label} ({seed_text})")
            ax.fill_between(steps, low, high, color=colour, alpha=0.2, linewidth=0)
    axes[0].set_ylabel("validation success rate (from the start pose)")
    axes[0].set_ylim(-0.02, 1.02)
    axes[1].set_ylabel("curriculum lo: hardest start, share of path driven")
    axes[1].set_ylim(-0.02, 1.0)
    axes[2].set_ylabel("validation mean return (each setting's own reward)")
    for ax in axes:
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left")
    axes[1].legend(fontsize=8, loc="upper right")
    fig.suptitle(
        "Free parking (ParallelParking-v0, PPO): mean over seeds, min–max shaded; "
        "deterministic policy on the validation scenes",
        fontsize=9,
    )
    fig.savefig(path, dpi=110)


def csv_rows(runs: dict[str, dict[int, list[dict[str, Any]]]]) -> list[dict[str, Any]]:
    """One row (:data:`CSV_COLUMNS`) per evaluation of every setting and seed."""
    return [
        {"setting": name, "seed": seed, **{k: e[k] for k in CSV_COLUMNS[2:]}}
        for name, by_seed in runs.items()
        for seed, evaluations in sorted(by_seed.items())
        for e in evaluations
    ]
