"""Success and collisions of an evaluation's agents by the plant's wheelbase mismatch.

From an evaluation of ``park-bench evaluate`` (its ``metrics.csv`` rows and ``run.json``),
:func:`episode_plants` redraws each episode's spec from its seed (``sample_episode(
default_rng(seed), vehicle, suite)``, as the evaluation did) for the plant's ``wheelbase_scale``
(plant / planner wheelbase); :func:`wheelbase_edges` splits the suite's range of it into equal
bins, :func:`outcomes_by_bin` gives per agent and bin the success rate with its 95 % Wilson
interval and the collision count, :func:`markdown` the table and :func:`save_figure` the
figure. The table also counts the episodes whose expert plan asks for more curvature than the
plant can steer (``max |κ|`` of the planned path above ``tan φmax / l_plant``; the planner plans
for the model's wheelbase ``l``), in each bin and among each agent's failures. The command is
``scripts/outcomes_by_wheelbase.py``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from agents.report import Estimate, wilson_interval
from park_env.task.suites import get_suite, sample_episode


def wheelbase_edges(suite: str, bins: int) -> np.ndarray:
    """The edges of ``bins`` equal bins of the suite's wheelbase-scale range; ``ValueError``
    for fewer than one bin or a suite without a wheelbase mismatch."""
    if bins < 1:
        raise ValueError(f"bins must be at least 1, got {bins!r}")
    low, high = get_suite(suite).disturbance.wheelbase_scale
    if low == high:
        raise ValueError(f"suite {suite!r} has no wheelbase mismatch to split")
    return np.linspace(low, high, bins + 1)


def episode_plants(run: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """Of every episode of the evaluation ``run`` (its run.json): the plant's wheelbase scale,
    and whether its plan's largest curvature is beyond what the plant can steer."""
    scales, beyond = [], []
    for seed in run["episode_seeds"]:
        spec = sample_episode(np.random.default_rng(seed), run["vehicle"], run["suite"])
        plant = spec.plant_vehicle
        assert spec.plan.path is not None  # every sampled episode has a feasible plan
        reach = math.tan(plant.max_steer) / plant.wheelbase
        scales.append(spec.disturbance.wheelbase_scale)
        beyond.append(float(np.max(np.abs(spec.plan.path.curvature))) > reach)
    return np.array(scales), np.array(beyond)


def bin_of(scales: Sequence[float], edges: np.ndarray) -> np.ndarray:
    """The bin ``k`` of each scale, ``edges[k] <= scale < edges[k + 1]`` (the last bin closed)."""
    return np.clip(np.searchsorted(edges, scales, side="right") - 1, 0, len(edges) - 2)


def outcomes_by_bin(
    rows: Sequence[dict[str, Any]], bins: np.ndarray, count: int
) -> dict[str, list[tuple[Estimate, int]]]:
    """Per agent, per bin ``0 … count − 1`` of the episodes: the success estimate and
    collisions."""
    out: dict[str, list[tuple[Estimate, int]]] = {}
    for agent in dict.fromkeys(r["agent"] for r in rows):
        mine = [r for r in rows if r["agent"] == agent]
        cells = []
        for k in range(count):
            in_bin = [r for r in mine if bins[r["episode"]] == k]
            parked = sum(r["success"] for r in in_bin)
            cells.append(
                (wilson_interval(parked, len(in_bin)), sum(r["collision"] for r in in_bin))
            )
        out[agent] = cells
    return out


def markdown(
    table: dict[str, list[tuple[Estimate, int]]],
    edges: np.ndarray,
    source: Path,
    rows: Sequence[dict[str, Any]],
    bins: np.ndarray,
    beyond: np.ndarray,
) -> str:
    labels = [f"{a:.2f}–{b:.2f}" for a, b in itertools.pairwise(edges)]
    lines = [
        f"# Outcomes by the plant's wheelbase scale (`{source}`)",
        "",
        "`python scripts/outcomes_by_wheelbase.py`: each cell is the success rate [95 % Wilson"
        " interval] (parked / episodes) and the collisions, over the episodes whose plant"
        " wheelbase is that multiple of the planner's.",
        "",
        "| agent | " + " | ".join(f"× {label}" for label in labels) + " |",
        "|---|" + "---|" * len(labels),
    ]
    for agent, cells in table.items():
        text = [f"{e.cell(2)} ({round(e.mean * e.n)}/{e.n}), {hits} coll." for e, hits in cells]
        lines.append(f"| {agent} | " + " | ".join(text) + " |")
    counts = [
        f"{int(beyond[bins == k].sum())}/{int((bins == k).sum())}" for k in range(len(labels))
    ]
    lines += [
        "| episodes whose plan is beyond the plant's curvature | " + " | ".join(counts) + " |",
        "",
        "Failures (not parked) whose plan asks for more curvature than the plant can steer:",
        "",
    ]
    for agent in table:
        failed = [r["episode"] for r in rows if r["agent"] == agent and not r["success"]]
        lines.append(f"* {agent}: {int(beyond[failed].sum())} of {len(failed)}")
    return "\n".join(lines) + "\n"


def save_figure(
    table: dict[str, list[tuple[Estimate, int]]], edges: np.ndarray, path: Path
) -> None:
    fig = Figure(figsize=(7.5, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    centres = 0.5 * (edges[:-1] + edges[1:])
    width = (edges[1] - edges[0]) / (len(table) + 1)
    for j, (agent, cells) in enumerate(table.items()):
        x = centres + (j - (len(table) - 1) / 2) * width
        mean = np.array([e.mean for e, _ in cells])
        err = np.array([[e.mean - e.low for e, _ in cells], [e.high - e.mean for e, _ in cells]])
        ax.bar(x, mean, width * 0.9, yerr=err, capsize=3, label=agent)
        for xi, (_, hits) in zip(x, cells, strict=True):
            if hits:
                ax.text(xi, 0.03, f"{hits}\ncoll.", ha="center", fontsize=8, color="white")
    ax.set_xticks(edges)
    ax.set_xticklabels([f"{e:.2f}" for e in edges])
    ax.set_xlabel("plant wheelbase / planner wheelbase")
    ax.set_ylabel("success rate (95 % Wilson interval)")
    ax.set_ylim(0, 1.2)
    ax.set_title("Outcomes by wheelbase mismatch (collisions written on the bars)")
    ax.legend(loc="upper center", ncol=len(table))
    fig.savefig(path, dpi=120)
