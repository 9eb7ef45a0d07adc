"""Multi-move plans below the one-shot limit and re-plans from off-line starts, per preset.

For every preset, slot lengths from 1.15 L to its two-arc one-shot limit (step 0.05 L) on streets
Δy + 1.7 W, 2.2 W and 3.0 W wide (every other parameter at the contract's default), the script
runs :func:`park_env.core.multi_move.plan_multi_move` ``--repeats`` times and records: feasible
or not, the moves, the path length, the largest needed steering-rate ratio and the time per plan
(median of the repeats). It finds the smallest slot with a plan on the narrowest street by
bisection to 0.005 L, re-plans a slot of 1.4 L from starts off the driving line (displaced
and rotated as after a poor first move), and draws in the style of the seed's Fig. 13 each
preset's plan of the target slot, 1.15 L (its smallest slot's where 1.15 L has none), and one
re-plan.

Writes ``multi_move.md``, ``multi_move.csv`` and ``multi_move_<preset>.png``,
``multi_move_replan.png`` to ``--out``. Run from the repository root:
``python scripts/bench_multi_move.py``.
"""

from __future__ import annotations

import argparse
import csv
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from park_env.core.multi_move import SEARCH_STAGES, MultiMovePlan, SearchStage, plan_multi_move
from park_env.core.scene import Scene, SceneParams, build_scene, default_scene_params
from park_env.core.vehicle import VehicleParams, vehicle_preset
from park_env.viz.plotting import save_multi_move_figure

PRESETS = ("romeo-3r", "romeo-4r", "car")
ONE_SHOT_LIMITS = {"romeo-3r": 1.37, "romeo-4r": 1.67, "car": 1.45}  # × L, two-arc (issue 12)
STREETS = (1.7, 2.2, 3.0)  # street_width − Δy, × W
TARGET_SLOT = 1.15  # × L
# Starts off the driving line for the re-plans: (Δx × L from the default start, Δy × W from the
# driving line, heading rad).
OFF_LINE_STARTS = (
    (0.3, -0.4, 0.35),
    (0.6, -0.5, 0.5),
    (-0.3, 0.3, -0.25),
    (1.0, 0.2, 0.15),
)
REPLAN_SLOT = 1.4  # × L


def scene(v: VehicleParams, slot_l: float, street_w: float, start: Any = None) -> Scene:
    dy = default_scene_params(v)["lateral_offset"]
    params: dict[str, float] = {
        "slot_length": slot_l * v.length,
        "street_width": dy + street_w * v.width,
    }
    if start is not None:
        base = build_scene(v, SceneParams(**params))  # type: ignore[arg-type]
        params |= {
            "start_x": base.start_x + start[0] * v.length,
            "start_y": dy + start[1] * v.width,
            "start_heading": start[2],
        }
    return build_scene(v, SceneParams(**params))  # type: ignore[arg-type]


def timed_plan(s: Scene, repeats: int) -> tuple[MultiMovePlan, float]:
    times, plan = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        plan = plan_multi_move(s)
        times.append(time.perf_counter() - t)
    assert plan is not None
    return plan, float(np.median(times))


def row(name: str, slot_l: float, street_w: float, start: Any, plan: MultiMovePlan, t: float):
    return {
        "vehicle": name,
        "slot_L": round(slot_l, 4),
        "street_gap_W": street_w,
        "start": "driving line" if start is None else str(start),
        "feasible": plan.feasible,
        "moves": plan.moves if plan.feasible else "",
        "stop_steers": plan.stop_steers if plan.feasible else "",
        "path_m": round(plan.path.length, 2) if plan.path is not None else "",
        "max_rate_ratio": round(plan.max_rate_ratio, 3) if plan.max_rate_ratio else "",
        "speed": plan.speed or "",
        "time_ms": round(1e3 * t, 1),
        "reason": "" if plan.feasible else plan.reason,
    }


def smallest_slot(
    v: VehicleParams,
    street_w: float,
    lo: float,
    hi: float,
    stages: tuple[SearchStage, ...] = SEARCH_STAGES,
) -> float:
    """Smallest slot (× L) with a plan, by bisection between ``lo`` (none) and ``hi`` (one)."""
    while hi - lo > 0.005:
        mid = 0.5 * (lo + hi)
        if plan_multi_move(scene(v, mid, street_w), stages=stages).feasible:
            hi = mid
        else:
            lo = mid
    return hi


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/planner", type=Path)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    load0 = os.getloadavg()
    plan_multi_move(scene(vehicle_preset("car"), 1.3, 1.7))  # load the compiled kernels
    rows, limits, cc_limits, replans = [], {}, {}, []
    best_plans: dict[str, MultiMovePlan] = {}
    figure_slots: dict[str, float] = {}
    for name in PRESETS:
        v = vehicle_preset(name)
        slots = np.arange(TARGET_SLOT, ONE_SHOT_LIMITS[name] + 1e-9, 0.05)
        for street_w in STREETS:
            for slot_l in slots:
                plan, t = timed_plan(scene(v, float(slot_l), street_w), args.repeats)
                rows.append(row(name, float(slot_l), street_w, None, plan, t))
        narrow = [r for r in rows if r["vehicle"] == name and r["street_gap_W"] == STREETS[0]]
        feasible = [r["slot_L"] for r in narrow if r["feasible"]]
        if feasible and min(feasible) > TARGET_SLOT:
            below = max(r["slot_L"] for r in narrow if r["slot_L"] < min(feasible))
            limits[name] = smallest_slot(v, STREETS[0], below, min(feasible))
        else:
            limits[name] = min(feasible) if feasible else float("nan")
        cc_limits[name] = smallest_slot(v, STREETS[0], 1.15, 1.4, SEARCH_STAGES[:1])
        best = plan_multi_move(scene(v, limits[name], STREETS[0]))
        best_plans[name] = best
        # The figure: the target slot's plan where there is one, else the smallest slot's.
        target = plan_multi_move(scene(v, TARGET_SLOT, STREETS[0]))
        figure_slots[name] = TARGET_SLOT if target.feasible else limits[name]
        save_multi_move_figure(
            target if target.feasible else best,
            args.out / f"multi_move_{name.replace('-', '')}.png",
        )
        for start in OFF_LINE_STARTS:
            try:
                s = scene(v, REPLAN_SLOT, STREETS[0], start)
            except ValueError as e:  # the displaced start overlaps an obstacle
                replans.append({"vehicle": name, "start": str(start), "error": str(e)})
                continue
            plan, t = timed_plan(s, args.repeats)
            replans.append(row(name, REPLAN_SLOT, STREETS[0], start, plan, t))
            if name == "romeo-4r" and start == OFF_LINE_STARTS[1]:
                save_multi_move_figure(plan, args.out / "multi_move_replan.png")
    load1 = os.getloadavg()
    with open(args.out / "multi_move.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows + [r for r in replans if "error" not in r])
    limit_rows = {name: (limits[name], cc_limits[name], best_plans[name]) for name in limits}
    write_table(
        args.out / "multi_move.md",
        rows,
        replans,
        limit_rows,
        (load0, load1),
        args.repeats,
        figure_slots,
    )


def write_table(
    path: Path,
    rows: list[dict[str, Any]],
    replans: list[dict[str, Any]],
    limits: dict[str, tuple[float, float, MultiMovePlan]],
    loads: tuple[tuple[float, ...], tuple[float, ...]],
    repeats: int,
    figure_slots: dict[str, float],
) -> None:
    """``limits``: per preset the smallest slot, the smallest with CC moves alone (search
    stage 1) and the plan at the smallest slot; ``figure_slots``: the slot of each preset's
    figure."""
    lines = [
        "# Multi-move plans below the one-shot limit",
        "",
        "Regenerate: `python scripts/bench_multi_move.py` (from the repository root).",
        f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, shared "
        f"with other jobs (1-min load average {loads[0][0]:.1f} at the start, "
        f"{loads[1][0]:.1f} at the end). Time per plan: median of {repeats} runs of "
        "`plan_multi_move` per scene, wall clock. Planned speed: v_thr (the default).",
        "",
        "## Smallest slot with a multi-move plan (street Δy + 1.7 W)",
        "",
        "Below the reach of CC moves the shuffles steer at a standstill at their stops "
        "(docs/planner.md, search stages); *stops steered*: stops with a curvature jump in the "
        "smallest slot's plan. Machine load: see above; timings are wall clock on a shared "
        "machine.",
        "",
        "| preset | smallest slot (× L) | moves / stops steered there | CC moves alone (× L) "
        "| target | two-arc one-shot limit (× L) |",
        "|---|---|---|---|---|---|",
    ]
    for name, (lim, cc, plan) in limits.items():
        lines.append(
            f"| {name} | {lim:.3f} | {plan.moves} / {plan.stop_steers} | {cc:.3f} | "
            f"{TARGET_SLOT} | {ONE_SHOT_LIMITS[name]} |"
        )
    lines += [
        "",
        "Figures `multi_move_<preset>.png` (seed Fig. 13 style): "
        + ", ".join(
            f"{name} at {slot:.3f} L"
            + (" (the target slot)" if slot == TARGET_SLOT else " (its smallest slot)")
            for name, slot in figure_slots.items()
        )
        + ".",
    ]
    lines += ["", "## Time per plan (ms, over the sweep's scenes)", ""]
    lines += [
        "| preset | scenes | feasible | median | p90 | median (feasible) |",
        "|---|---|---|---|---|---|",
    ]
    for name in limits:
        sel = [r for r in rows if r["vehicle"] == name]
        t = np.array([r["time_ms"] for r in sel])
        tf = np.array([r["time_ms"] for r in sel if r["feasible"]])
        med_f = f"{np.median(tf):.0f}" if tf.size else "-"
        lines.append(
            f"| {name} | {len(sel)} | {len(tf)} | {np.median(t):.0f} | "
            f"{np.percentile(t, 90):.0f} | {med_f} |"
        )
    lines += ["", "## Sweep: moves / stops steered per slot and street (– : no plan)", ""]
    for name in limits:
        sel = [r for r in rows if r["vehicle"] == name]
        slots = sorted({r["slot_L"] for r in sel})
        lines += [
            f"**{name}**",
            "",
            "| street − Δy | " + " | ".join(f"{s:.2f} L" for s in slots) + " |",
        ]
        lines.append("|---" * (len(slots) + 1) + "|")
        for street_w in STREETS:
            cells = []
            for s in slots:
                r = next(r for r in sel if r["slot_L"] == s and r["street_gap_W"] == street_w)
                cells.append(
                    f"{r['moves']} / {r['stop_steers']} ({r['time_ms']:.0f} ms)"
                    if r["feasible"]
                    else "–"
                )
            lines.append(f"| {street_w} W | " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        f"## Re-plans from off-line starts (slot {REPLAN_SLOT} L, street Δy + 1.7 W)",
        "",
        "Start: (Δx × L from the default start, Δy × W from the driving line, heading rad).",
        "",
        "| preset | start | feasible | moves | path (m) | time (ms) | note |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in replans:
        if "error" in r:
            lines.append(f"| {r['vehicle']} | {r['start']} | – | – | – | – | not a valid start |")
        else:
            lines.append(
                f"| {r['vehicle']} | {r['start']} | {r['feasible']} | {r['moves']} | "
                f"{r['path_m']} | {r['time_ms']:.0f} | {r['reason'][:80]} |"
            )
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
