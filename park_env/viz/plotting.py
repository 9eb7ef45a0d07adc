"""Figures of the planner (matplotlib, Agg canvas): plans in the style of the seed's Fig. 13 and
the slot-length sweep.

Only the command line and the scripts import this module; :mod:`park_env.core` never does.
Figures are drawn on a :class:`matplotlib.figure.Figure` with an Agg canvas, so no interactive
backend and no global pyplot state is involved.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle

from park_env.core.delta import Outcome
from park_env.core.geometry import footprint_corners
from park_env.core.multi_move import MultiMovePlan, rate_ratios
from park_env.core.path import PathSamples
from park_env.core.planner import Plan
from park_env.core.scene import Scene

OUTCOME_COLOURS = {
    "infeasible": "#d9d9d9",
    Outcome.DISCONTINUOUS.value: "#e6550d",
    Outcome.REDUCED_SPEED.value: "#fdae6b",
    Outcome.CONTINUOUS.value: "#31a354",
}
FOOTPRINTS_ALONG_PATH = 7  # vehicle outlines drawn along the manoeuvre


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _footprint_patch(scene: Scene, pose: Sequence[float], **style: Any) -> Polygon:
    v = scene.vehicle
    corners = footprint_corners(np.asarray(pose, dtype=float), v.length, v.width, v.rear_overhang)
    return Polygon(corners, closed=True, **style)


def draw_scene(ax: Axes, scene: Scene, x_range: tuple[float, float]) -> None:
    """Parked cars, kerb, far side of the street, driving line and the corner C."""
    x0, x1 = x_range
    for xmin, xmax, ymin, ymax in scene.boxes:
        ax.add_patch(
            Rectangle(
                (xmin, ymin), xmax - xmin, ymax - ymin, facecolor="#bdbdbd", edgecolor="black"
            )
        )
    band = 0.15 * scene.vehicle.width
    ax.add_patch(
        Rectangle((x0, scene.kerb_y - band), x1 - x0, band, facecolor="#969696", hatch="//")
    )
    ax.add_patch(Rectangle((x0, scene.far_y), x1 - x0, band, facecolor="#969696", hatch="//"))
    ax.axhline(scene.kerb_y, color="black", lw=1.0)
    ax.axhline(scene.far_y, color="black", lw=1.0)
    ax.axhline(scene.lateral_offset, color="grey", lw=0.8, ls=":", label="driving line")
    cx, cy = scene.corner
    ax.plot([cx], [cy], "k^", ms=5)
    ax.annotate("C", (cx, cy), textcoords="offset points", xytext=(3, 3), fontsize=8)


def _draw_frame(
    ax: Axes, scene: Scene, path_xs: list[float], start_colour: str
) -> tuple[float, float]:
    """The scene and the start and goal footprints, over an x range that holds the parked
    cars, the start and ``path_xs`` (with a vehicle length beside each); returns the range."""
    v = scene.vehicle
    xs = [scene.boxes[0, 0], scene.boxes[1, 1], scene.start_x + v.length]
    xs += [x + v.length for x in path_xs] + [x - v.length for x in path_xs if x < xs[0]]
    x_range = (min(xs) - 0.1 * v.length, max(xs) + 0.1 * v.length)
    draw_scene(ax, scene, x_range)
    start = _footprint_patch(scene, scene.start_pose, fill=False, ec=start_colour, lw=1.2)
    start.set_label("start")
    ax.add_patch(start)
    ax.add_patch(
        _footprint_patch(scene, scene.goal_pose, fill=False, ec="tab:green", ls="--", label="goal")
    )
    return x_range


def _finish_layout(ax: Axes, scene: Scene, x_range: tuple[float, float], ncols: int) -> None:
    ax.set_xlim(*x_range)
    pad = 0.25 * scene.vehicle.width
    ax.set_ylim(scene.kerb_y - pad, scene.far_y + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7, ncols=ncols)


def _manoeuvre_start(plan: Plan) -> float:
    """Arc length along ``plan.path`` of the reversing point P2 (end of the approach)."""
    assert plan.manoeuvre is not None
    return abs(plan.manoeuvre.lp - plan.scene.start_x)


def draw_plan_layout(ax: Axes, plan: Plan) -> None:
    """Panel (a): the scene, the two-arc path, the β-spline and its control polygon, and vehicle
    outlines along the path."""
    scene = plan.scene
    path_xs = [float(plan.path.x.max())] if plan.path is not None else []
    x_range = _draw_frame(ax, scene, path_xs, "tab:blue")
    if plan.path is not None and plan.two_arc_path is not None:
        two_arc = plan.two_arc_path
        ax.plot(two_arc.x, two_arc.y, "k--", lw=1.0, label="two-arc path")
        if plan.continuous:
            ax.plot(plan.path.x, plan.path.y, color="tab:red", lw=1.6, label="β-spline path")
        else:
            ax.plot(plan.path.x, plan.path.y, color="tab:red", lw=1.6, label="planned path")
        if plan.vertices is not None:
            vx, vy = plan.vertices[:, 0], plan.vertices[:, 1]
            ax.plot(vx, vy, "o-", color="tab:purple", lw=0.8, ms=3.5, label="control polygon")
        start = _manoeuvre_start(plan)
        path = plan.path
        at = np.searchsorted(path.s, np.linspace(start, path.s[-1], FOOTPRINTS_ALONG_PATH))
        for i in np.clip(at, 0, len(path) - 1):
            pose = (path.x[i], path.y[i], path.heading[i])
            ax.add_patch(_footprint_patch(scene, pose, fill=False, ec="tab:red", lw=0.6, alpha=0.6))
        for k, (sx, sy) in enumerate(plan.stop_points):
            ax.plot([sx], [sy], "kX", ms=7, label="stop" if k == 0 else None)
    _finish_layout(ax, scene, x_range, 4)


def draw_curvature(ax: Axes, plan: Plan) -> None:
    """Panel (b): curvature against arc length for the two-arc and the planned path."""
    r_min = plan.scene.vehicle.min_radius
    if plan.path is None or plan.two_arc_path is None:
        ax.text(0.5, 0.5, "no plan", ha="center", va="center", transform=ax.transAxes)
        return
    start = _manoeuvre_start(plan)
    two_arc: PathSamples = plan.two_arc_path
    ax.plot(two_arc.s + start, two_arc.curvature, "k--", lw=1.0, label="two-arc")
    if plan.design is not None:  # the planned path reverses at its own P2
        start = abs(plan.design[2] - plan.scene.start_x)
    label = "β-spline" if plan.continuous else "planned (stop and steer)"
    ax.plot(plan.path.s, plan.path.curvature, color="tab:red", lw=1.4, label=label)
    for sign in (1, -1):
        ax.axhline(
            sign / r_min, color="grey", ls=":", lw=1.0, label="±1/Rmin" if sign > 0 else None
        )
    ax.axvline(start, color="tab:blue", lw=0.6, ls="-.", label="reversing point P2")
    ax.set_xlabel("arc length s from the start (m)")
    ax.set_ylabel("curvature ρ (1/m)")
    ax.legend(loc="lower left", fontsize=7, ncols=2)
    ax.grid(alpha=0.3)


def plan_title(plan: Plan) -> str:
    v = plan.scene.vehicle
    if not plan.feasible:
        return f"{v.name}, slot {plan.scene.slot_length:.3f} m: infeasible\n{plan.reason[:110]}"
    assert plan.design is not None and plan.outcome is not None and plan.speed is not None
    r1, r2, lp = plan.design
    delta = f", δf={plan.delta:.3f} m" if plan.delta is not None else ""
    return (
        f"{v.name}, slot {plan.scene.slot_length:.3f} m: {plan.outcome.value}, "
        f"v={plan.speed:.3f} m/s{delta}, max φ̇/φ̇max {plan.max_rate_ratio:.2f}\n"
        f"R1={r1:.3f} m, R2={r2:.3f} m, Lp={lp:.3f} m"
    )


def plan_figure(plan: Plan, title: str | None = None) -> Figure:
    """The two-panel figure of one plan: (a) layout, (b) curvature."""
    fig = _new_figure(9.0, 7.0)
    ax_a, ax_b = fig.subplots(2, 1, height_ratios=[1.3, 1.0])
    draw_plan_layout(ax_a, plan)
    panel_a = (
        "(a) β-spline path, its control polygon and vehicle footprints"
        if plan.continuous
        else "(a) path and vehicle footprints (no β-spline)"
    )
    ax_a.set_title(panel_a, fontsize=9)
    draw_curvature(ax_b, plan)
    ax_b.set_title("(b) curvature against arc length", fontsize=9)
    fig.suptitle(title or plan_title(plan), fontsize=10)
    return fig


def save_plan_figure(plan: Plan, path: str | Path, title: str | None = None) -> None:
    plan_figure(plan, title).savefig(path, dpi=120)


DIRECTION_STYLE = {1.0: ("tab:blue", "forward"), -1.0: ("tab:red", "reverse")}


def _moves_of(path: PathSamples) -> list[slice]:
    """Index ranges of the constant-direction pieces of ``path``."""
    cuts = [0, *(path.direction_changes() + 1), len(path)]
    return [slice(a, b) for a, b in itertools.pairwise(cuts)]


def draw_multi_move_layout(ax: Axes, plan: Plan | MultiMovePlan) -> None:
    """Panel (a) of a multi-move plan: the scene, each move coloured by direction, the vehicle
    at the start, at every stop and at the goal."""
    scene = plan.scene
    path_xs = [] if plan.path is None else [float(plan.path.x.min()), float(plan.path.x.max())]
    x_range = _draw_frame(ax, scene, path_xs, "black")
    if plan.path is not None:
        path = plan.path
        labelled: set[float] = set()
        for piece in _moves_of(path):
            d = float(path.direction[piece.start])
            colour, name = DIRECTION_STYLE[d]
            ax.plot(
                path.x[piece],
                path.y[piece],
                color=colour,
                lw=1.5,
                label=None if d in labelled else f"{name} move",
            )
            labelled.add(d)
        for k, i in enumerate(path.direction_changes()):
            pose = (path.x[i], path.y[i], path.heading[i])
            ax.add_patch(_footprint_patch(scene, pose, fill=False, ec="grey", lw=0.6, alpha=0.7))
            ax.plot([path.x[i]], [path.y[i]], "kX", ms=6, label="stop" if k == 0 else None)
    _finish_layout(ax, scene, x_range, 5)


def draw_multi_move_profiles(ax: Axes, plan: Plan | MultiMovePlan) -> None:
    """Panel (b): curvature against arc length, ±1/Rmin, the stops; the needed steering rate
    as a share of φ̇max on a second axis."""
    if plan.path is None or plan.speed is None:
        ax.text(0.5, 0.5, "no plan", ha="center", va="center", transform=ax.transAxes)
        return
    path, v = plan.path, plan.scene.vehicle
    for piece in _moves_of(path):
        colour, _ = DIRECTION_STYLE[float(path.direction[piece.start])]
        ax.plot(path.s[piece], path.curvature[piece], color=colour, lw=1.4)
    for sign in (1, -1):
        ax.axhline(sign / v.min_radius, color="grey", ls=":", lw=1.0)
    for i in path.direction_changes():
        ax.axvline(float(path.s[i]), color="black", lw=0.5, ls="-.")
    ax.set_xlabel("arc length s from the start (m)")
    ax.set_ylabel("curvature ρ (1/m); dotted: ±1/Rmin")
    ax.grid(alpha=0.3)
    rate = ax.twinx()
    moving = np.diff(path.s) > 0
    mid = 0.5 * (path.s[:-1] + path.s[1:])[moving]
    rate.plot(mid, rate_ratios(path, v, plan.speed), color="tab:purple", lw=0.6, alpha=0.7)
    rate.set_ylim(0, 1.5)
    rate.set_ylabel("needed steering rate / φ̇max", color="tab:purple", fontsize=8)


def multi_move_title(plan: Plan | MultiMovePlan) -> str:
    s, v = plan.scene, plan.scene.vehicle
    head = f"{v.name}, slot {s.slot_length:.3f} m ({s.slot_length / v.length:.2f} L)"
    start = f"start ({s.start_x:.2f}, {s.start_y:.2f}, {s.start_heading:.2f} rad)"
    if not plan.feasible:
        return f"{head}, {start}: infeasible\n{plan.reason[:110]}"
    return (
        f"{head}, {start}: {plan.moves} moves at {plan.speed:.3f} m/s, "
        f"max steering rate {plan.max_rate_ratio:.2f} φ̇max"
    )


def multi_move_figure(plan: Plan | MultiMovePlan, title: str | None = None) -> Figure:
    """The two-panel figure of a multi-move plan, in the style of :func:`plan_figure`."""
    fig = _new_figure(9.0, 7.0)
    ax_a, ax_b = fig.subplots(2, 1, height_ratios=[1.3, 1.0])
    draw_multi_move_layout(ax_a, plan)
    ax_a.set_title("(a) moves (blue forward, red reverse) and the vehicle at each stop", fontsize=9)
    draw_multi_move_profiles(ax_b, plan)
    ax_b.set_title("(b) curvature and needed steering rate against arc length", fontsize=9)
    fig.suptitle(title or multi_move_title(plan), fontsize=10)
    return fig


def save_multi_move_figure(
    plan: Plan | MultiMovePlan, path: str | Path, title: str | None = None
) -> None:
    multi_move_figure(plan, title).savefig(path, dpi=120)


def save_sweep_figure(
    rows: Sequence[dict[str, Any]],
    limits: Sequence[dict[str, Any]],
    path: str | Path,
) -> None:
    """Outcome strips over slot length for each preset, street gap and selector, and the planned
    speed as a fraction of v_ini.

    ``rows``: one per (vehicle, street_gap_W, planner, slot_L) with ``outcome`` (or
    ``"infeasible"``) and ``speed_ratio``. ``limits``: one per (vehicle, street_gap_W) with
    ``geometric_min_L`` (the eq. 7 minimum, in vehicle lengths).
    """
    vehicles = list(dict.fromkeys(r["vehicle"] for r in rows))
    gaps = sorted({r["street_gap_W"] for r in rows})
    selectors = list(dict.fromkeys(r["planner"] for r in rows))
    fig = _new_figure(4.2 * len(vehicles), 6.5)
    axes = fig.subplots(2, len(vehicles), squeeze=False, sharex=True)
    for col, name in enumerate(vehicles):
        ax_o, ax_v = axes[0, col], axes[1, col]
        labels = []
        lane = 0
        for gap in gaps:
            for selector in selectors:
                sel = [
                    r
                    for r in rows
                    if r["vehicle"] == name
                    and r["street_gap_W"] == gap
                    and r["planner"] == selector
                ]
                sel.sort(key=lambda r: r["slot_L"])
                xs = np.array([r["slot_L"] for r in sel])
                step = float(np.median(np.diff(xs))) if len(xs) > 1 else 0.02
                for r in sel:
                    ax_o.add_patch(
                        Rectangle(
                            (r["slot_L"] - step / 2, lane - 0.4),
                            step,
                            0.8,
                            color=OUTCOME_COLOURS[r["outcome"]],
                            lw=0,
                        )
                    )
                labels.append(f"{gap:g} W, {selector}")
                if selector == selectors[0]:
                    ratio = np.array([r["speed_ratio"] for r in sel], dtype=float)
                    ax_v.plot(xs, ratio, drawstyle="steps-mid", label=f"street gap {gap:g} W")
                lane += 1
        for lim in limits:
            if lim["vehicle"] == name:
                ax_o.axvline(lim["geometric_min_L"], color="black", ls="--", lw=0.8)
                ax_v.axvline(lim["geometric_min_L"], color="black", ls="--", lw=0.8)
        ax_o.set_yticks(range(len(labels)), labels, fontsize=7)
        ax_o.set_ylim(-0.6, len(labels) - 0.4)
        ax_o.set_title(f"{name}: outcome (dashed: eq. 7 minimum)", fontsize=9)
        ax_v.set_ylim(-0.05, 1.05)
        ax_v.set_xlabel("slot length (vehicle lengths)")
        ax_v.set_ylabel(f"β-spline speed / v_ini ({selectors[0]}; 0: none)")
        ax_v.grid(alpha=0.3)
        ax_v.legend(fontsize=7, loc="lower right")
        ax_o.set_xlim(min(r["slot_L"] for r in rows) - 0.02, max(r["slot_L"] for r in rows) + 0.02)
    handles = [Rectangle((0, 0), 1, 1, color=c) for c in OUTCOME_COLOURS.values()]
    fig.legend(handles, list(OUTCOME_COLOURS), loc="outside upper center", ncols=4, fontsize=8)
    fig.savefig(path, dpi=110)
