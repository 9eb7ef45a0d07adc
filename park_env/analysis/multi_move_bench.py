"""The multi-move planner below the one-shot limit and its re-plans from off-line starts.

For every preset, slot lengths from 1.15 L to its two-arc one-shot limit (step 0.05 L) on streets
Δy + 1.7 W, 2.2 W and 3.0 W wide (every other parameter at the contract's default),
:func:`run_bench` runs :func:`park_env.core.multi_move.plan_multi_move` ``repeats`` times per
scene and records (:func:`row`): feasible or not, the moves, the path length, the largest needed
steering-rate ratio and the time per plan (median of the repeats). It finds the smallest slot
with a plan on the narrowest street by bisection to 0.005 L (:func:`smallest_slot`), re-plans a
slot of 1.4 L from starts off the driving line (displaced and rotated as after a poor first
move) and keeps the plans the figures draw. The table is
:mod:`park_env.analysis.multi_move_bench_report`'s, the figures
:func:`park_env.viz.plotting.save_multi_move_figure`'s, the command
``scripts/bench_multi_move.py``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from park_env.core.multi_move import SEARCH_STAGES, MultiMovePlan, SearchStage, plan_multi_move
from park_env.core.scene import Scene, SceneParams, build_scene, default_scene_params
from park_env.core.vehicle import VehicleParams, vehicle_preset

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
# The re-plan drawn in ``multi_move_replan.png``: this preset from this start.
REPLAN_FIGURE = ("romeo-4r", OFF_LINE_STARTS[1])


def scene(v: VehicleParams, slot_l: float, street_w: float, start: Any = None) -> Scene:
    """The default scene with a slot of ``slot_l`` × L on a street Δy + ``street_w`` × W wide,
    from ``start`` (one of :data:`OFF_LINE_STARTS`; None: the default start)."""
    dy = default_scene_params(v)["lateral_offset"]
    params: dict[str, float] = {
        "slot_length": slot_l * v.length,
        "street_width": dy + street_w * v.width,
    }
    if start is not None:
        base = build_scene(v, SceneParams(**params))
        params |= {
            "start_x": base.start_x + start[0] * v.length,
            "start_y": dy + start[1] * v.width,
            "start_heading": start[2],
        }
    return build_scene(v, SceneParams(**params))


def timed_plan(s: Scene, repeats: int) -> tuple[MultiMovePlan, float]:
    """The plan of ``s`` and the median wall time of ``repeats`` plannings."""
    times, plan = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        plan = plan_multi_move(s)
        times.append(time.perf_counter() - t)
    assert plan is not None
    return plan, float(np.median(times))


def row(
    name: str, slot_l: float, street_w: float, start: Any, plan: MultiMovePlan, t: float
) -> dict[str, Any]:
    """One CSV row: the scene, the plan's outcome and the time per plan ``t`` (s)."""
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


def sweep_slots(name: str) -> np.ndarray:
    """The sweep's slot lengths (× L) for preset ``name``: 1.15 L to its one-shot limit."""
    return np.arange(TARGET_SLOT, ONE_SHOT_LIMITS[name] + 1e-9, 0.05)


@dataclass
class MultiMoveBench:
    """What :func:`run_bench` measured.

    ``rows``: the sweep's rows; ``replans``: the re-plans' rows (``{"vehicle", "start",
    "error"}`` where the displaced start overlaps an obstacle); ``limits``: per preset the
    smallest slot, the smallest with CC moves alone (search stage 1) and the plan at the
    smallest slot; ``figure_slots`` and ``figure_plans``: the slot and plan of each preset's
    figure; ``replan_figure``: the re-plan of :data:`REPLAN_FIGURE`."""

    rows: list[dict[str, Any]] = field(default_factory=list)
    replans: list[dict[str, Any]] = field(default_factory=list)
    limits: dict[str, tuple[float, float, MultiMovePlan]] = field(default_factory=dict)
    figure_slots: dict[str, float] = field(default_factory=dict)
    figure_plans: dict[str, MultiMovePlan] = field(default_factory=dict)
    replan_figure: MultiMovePlan | None = None

    def csv_rows(self) -> list[dict[str, Any]]:
        """The rows of ``multi_move.csv``: the sweep's, then the valid re-plans'."""
        return self.rows + [r for r in self.replans if "error" not in r]


def warm_up() -> None:
    """Load the compiled kernels (one plan)."""
    plan_multi_move(scene(vehicle_preset("car"), 1.3, 1.7))


def bench_preset(out: MultiMoveBench, name: str, repeats: int) -> None:
    """Add preset ``name``'s sweep, limits, figure plans and re-plans to ``out``."""
    v = vehicle_preset(name)
    for street_w in STREETS:
        for slot_l in sweep_slots(name):
            plan, t = timed_plan(scene(v, float(slot_l), street_w), repeats)
            out.rows.append(row(name, float(slot_l), street_w, None, plan, t))
    narrow = [r for r in out.rows if r["vehicle"] == name and r["street_gap_W"] == STREETS[0]]
    feasible = [r["slot_L"] for r in narrow if r["feasible"]]
    if feasible and min(feasible) > TARGET_SLOT:
        below = max(r["slot_L"] for r in narrow if r["slot_L"] < min(feasible))
        limit = smallest_slot(v, STREETS[0], below, min(feasible))
    else:
        limit = min(feasible) if feasible else float("nan")
    cc_limit = smallest_slot(v, STREETS[0], 1.15, 1.4, SEARCH_STAGES[:1])
    best = plan_multi_move(scene(v, limit, STREETS[0]))
    out.limits[name] = (limit, cc_limit, best)
    # The figure: the target slot's plan where there is one, else the smallest slot's.
    target = plan_multi_move(scene(v, TARGET_SLOT, STREETS[0]))
    out.figure_slots[name] = TARGET_SLOT if target.feasible else limit
    out.figure_plans[name] = target if target.feasible else best
    for start in OFF_LINE_STARTS:
        try:
            s = scene(v, REPLAN_SLOT, STREETS[0], start)
        except ValueError as e:  # the displaced start overlaps an obstacle
            out.replans.append({"vehicle": name, "start": str(start), "error": str(e)})
            continue
        plan, t = timed_plan(s, repeats)
        out.replans.append(row(name, REPLAN_SLOT, STREETS[0], start, plan, t))
        if (name, start) == REPLAN_FIGURE:
            out.replan_figure = plan


def run_bench(repeats: int, presets: tuple[str, ...] = PRESETS) -> MultiMoveBench:
    """The whole benchmark over ``presets`` (after :func:`warm_up`)."""
    warm_up()
    out = MultiMoveBench()
    for name in presets:
        bench_preset(out, name, repeats)
    return out
