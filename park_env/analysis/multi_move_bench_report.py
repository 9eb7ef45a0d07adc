"""The table of :mod:`park_env.analysis.multi_move_bench`: ``multi_move.md``."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from park_env.analysis.multi_move_bench import (
    ONE_SHOT_LIMITS,
    REPLAN_SLOT,
    STREETS,
    TARGET_SLOT,
)
from park_env.analysis.text import processor_name
from park_env.core.multi_move import MultiMovePlan


def markdown(
    rows: list[dict[str, Any]],
    replans: list[dict[str, Any]],
    limits: dict[str, tuple[float, float, MultiMovePlan]],
    loads: tuple[tuple[float, ...], tuple[float, ...]],
    repeats: int,
    figure_slots: dict[str, float],
) -> str:
    """``multi_move.md``. ``limits``: per preset the smallest slot, the smallest with CC moves
    alone (search stage 1) and the plan at the smallest slot; ``loads``: the load averages at
    the start and the end; ``figure_slots``: the slot of each preset's figure."""
    lines = [
        "# Multi-move plans below the one-shot limit",
        "",
        "Regenerate: `python scripts/bench_multi_move.py` (from the repository root).",
        f"Machine: {processor_name()}, {os.cpu_count()} cores, shared "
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
    return "\n".join(lines) + "\n"
