"""Figures of an evaluation (matplotlib on an Agg canvas; no pyplot state).

* :func:`save_paths_figure`: executed paths over the scene, one row per episode and one column
  per agent, with the expert plan's path dashed and vehicle outlines along the way.
* :func:`save_profiles_figure`: steering curvature κ = tan φ / l and steering angle φ against
  arc length (the seed's Fig. 13(b) and 17) and against time (its Fig. 19), agents overlaid.
* :func:`save_outcome_figure`: success and collision shares per agent with Wilson intervals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from agents.logs import TrajectoryLog
from agents.report import wilson_interval
from park_env.core.geometry import footprint_corners
from park_env.viz.plotting import draw_scene

AGENT_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
OUTLINES_ALONG_PATH = 6


def _figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def colour(i: int) -> str:
    return AGENT_COLOURS[i % len(AGENT_COLOURS)]


def arc_length(log: TrajectoryLog) -> np.ndarray:
    """m, distance driven up to each row (sum of chords between the rear-axle points)."""
    x, y = log.columns["x"], log.columns["y"]
    return np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])


def _episode_title(log: TrajectoryLog) -> str:
    s = log.meta["scene"]
    v = log.meta["vehicle"]
    outcome = log.meta["plan"].get("outcome")
    return (
        f"episode {log.meta['episode']}: slot {s['slot_length']:.2f} m "
        f"({s['slot_length'] / v['length']:.2f} L), plan {outcome}"
    )


def _outcome_label(log: TrajectoryLog) -> str:
    o = log.meta["outcome"]
    if o["success"]:
        return f"parked in {o['time']:.1f} s"
    return "collision" if o["collision"] else "not parked"


def draw_executed_path(ax: Axes, log: TrajectoryLog, agent_index: int) -> None:
    """The scene, the reference dashed, the executed path and vehicle outlines along it."""
    scene = log.scene()
    x, y, heading = (log.columns[c] for c in ("x", "y", "heading"))
    v = scene.vehicle
    ref = log.reference
    reach = max(float(np.max(x)), float(np.max(ref.x))) + v.length
    x_range = (min(float(np.min(x)), float(np.min(ref.x))) - v.length, reach)
    draw_scene(ax, scene, x_range)
    ax.plot(ref.x, ref.y, "k--", lw=0.8, label="expert plan")
    c = colour(agent_index)
    ax.plot(x, y, color=c, lw=1.6, label=str(log.meta["agent"]))
    s = arc_length(log)
    at = np.linspace(0.0, s[-1], OUTLINES_ALONG_PATH)
    for k in np.unique(np.minimum(np.searchsorted(s, at), len(s) - 1)):
        corners = footprint_corners(
            np.array([x[k], y[k], heading[k]]), v.length, v.width, v.rear_overhang
        )
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=c, lw=0.6, alpha=0.7))
    ax.set_xlim(*x_range)
    ax.set_ylim(scene.kerb_y - 0.3 * v.width, scene.far_y + 0.3 * v.width)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{log.meta['agent']}: {_outcome_label(log)}", fontsize=9)


def save_paths_figure(episodes: Sequence[Sequence[TrajectoryLog]], path: str | Path) -> None:
    """One row per episode, one column per agent (each row: the same episode's logs)."""
    rows, cols = len(episodes), max(len(e) for e in episodes)
    fig = _figure(4.6 * cols, 2.3 * rows)
    subfigs = fig.subfigures(rows, 1, squeeze=False)[:, 0]
    for r, logs in enumerate(episodes):
        subfigs[r].suptitle(_episode_title(logs[0]), fontsize=9, fontweight="bold")
        axes = subfigs[r].subplots(1, cols, squeeze=False)[0]
        for c, log in enumerate(logs):
            draw_executed_path(axes[c], log, c)
        if r == 0:
            axes[0].legend(fontsize=7, loc="upper left")
    fig.savefig(path, dpi=110)


def _profiles(log: TrajectoryLog) -> dict[str, np.ndarray]:
    wheelbase = float(log.meta["vehicle"]["wheelbase"])
    steer = log.columns["steer"]
    return {
        "s": arc_length(log),
        "t": log.columns["t"],
        "steer": steer,
        "curvature": np.tan(steer) / wheelbase,
    }


def save_profiles_figure(episodes: Sequence[Sequence[TrajectoryLog]], path: str | Path) -> None:
    """Per episode (row): κ and φ against arc length, then against time, agents overlaid."""
    fig = _figure(15.0, 2.6 * len(episodes) + 0.4)
    grid = fig.subplots(len(episodes), 4, squeeze=False)
    panels = (
        ("s", "curvature", "arc length (m)", "κ (1/m)"),
        ("s", "steer", "arc length (m)", "φ (rad)"),
        ("t", "curvature", "time (s)", "κ (1/m)"),
        ("t", "steer", "time (s)", "φ (rad)"),
    )
    for r, logs in enumerate(episodes):
        profiles = [_profiles(log) for log in logs]
        for c, (xkey, ykey, xlabel, ylabel) in enumerate(panels):
            ax = grid[r][c]
            if (xkey, ykey) == ("s", "curvature"):
                ref = logs[0].reference
                ax.plot(ref.s, ref.curvature, "k--", lw=0.8, label="expert plan")
            for i, (log, p) in enumerate(zip(logs, profiles, strict=True)):
                ax.plot(p[xkey], p[ykey], color=colour(i), lw=1.2, label=str(log.meta["agent"]))
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(True, lw=0.3)
        grid[r][0].set_title(_episode_title(logs[0]), fontsize=9, loc="left")
        grid[r][0].legend(fontsize=7)
    fig.savefig(path, dpi=110)


def save_outcome_figure(rows: Sequence[Mapping[str, Any]], path: str | Path) -> None:
    """Success and collision shares per agent, with 95 % Wilson intervals."""
    agents = list(dict.fromkeys(str(r["agent"]) for r in rows))
    fig = _figure(1.6 + 1.4 * len(agents), 3.2)
    ax = fig.subplots()
    width = 0.38
    for j, (metric, hatch) in enumerate((("success", ""), ("collision", "//"))):
        for i, a in enumerate(agents):
            values = [bool(r[metric]) for r in rows if r["agent"] == a]
            e = wilson_interval(sum(values), len(values))
            xpos = i + (j - 0.5) * width
            ax.bar(
                xpos,
                e.mean,
                width,
                color=colour(i),
                hatch=hatch,
                edgecolor="black",
                alpha=1.0 if j == 0 else 0.5,
            )
            ax.errorbar(
                xpos, e.mean, yerr=[[e.mean - e.low], [e.high - e.mean]], color="k", capsize=3
            )
            ax.annotate(f"{e.mean:.2f}", (xpos, e.high), ha="center", va="bottom", fontsize=7)
    ax.set_xticks(range(len(agents)), agents)
    ax.set_ylim(0, 1.12)
    ax.set_ylabel("share of episodes")
    ax.set_title("success (solid) and collision (hatched), 95 % Wilson CI", fontsize=9)
    fig.savefig(path, dpi=110)
