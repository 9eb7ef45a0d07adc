"""Timing of one plan: median over sampled scenes, split into design, spline and exact check.

Scenes are drawn from the ``standard`` suite's scene distribution (``park_env.task.suites``; its
ranges are written into the report) with a fixed seed, ``--scenes`` per preset. Each scene is
planned ``--repeats`` times per planner configuration (one shot, fuzzy selector, the
``clothoid`` and the seed's ``arcs`` β-spline) and the fastest run is kept (the machine is shared;
the minimum is the least disturbed measurement of the same deterministic work). Reported: the
median, 90th percentile and maximum of the wall time of :func:`plan_parking`, and the medians
of ``Plan.timings`` (design: closed forms, selector and δ/speed choice; spline: control
vertices, curvature screen and sampling; exact check: footprint collision and curvature of the
sampled paths) and of the rest (path assembly, bookkeeping). Written to ``timing.md`` in
``--out``.

Run from the repository root: ``python scripts/bench_planner.py``.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from park_env.core.planner import Plan, PlannerConfig, plan_parking
from park_env.core.scene import Scene, build_scene
from park_env.core.vehicle import vehicle_preset
from park_env.task.suites import get_suite

PRESETS = ("romeo-3r", "romeo-4r", "car")
CONFIGS = {
    "clothoid": PlannerConfig(spline="clothoid", multi_move=False),
    "arcs": PlannerConfig(spline="arcs", multi_move=False),
}
PHASES = ("design", "spline", "exact_check")
SEED = 20080401
TARGET_MS = 5.0  # one-shot target of the planner (median)


def describe_distribution() -> str:
    """The standard suite's scene ranges, as written in the report."""
    d = get_suite("standard").scene
    slot = f"{d.slot_length[0]:g}–{d.slot_length[1]:g} L"
    if d.slot_base == "one_shot_limit":
        slot = f"the one-shot limit + {slot}"
    return (
        f"slot {slot}, lane gap {d.lane_gap[0]:g}–{d.lane_gap[1]:g} W, street gap "
        f"{d.street_gap[0]:g}–{d.street_gap[1]:g} W, start shift {d.start_shift[0]:g}–"
        f"{d.start_shift[1]:g} L, parked cars {d.parked_width[0]:g}–{d.parked_width[1]:g} W × "
        f"{d.parked_length[0]:g}–{d.parked_length[1]:g} L, kerb gap {d.kerb_gap[0]:g}–"
        f"{d.kerb_gap[1]:g} W"
    )


def sample_scenes(name: str, count: int, rng: np.random.Generator) -> tuple[list[Scene], int]:
    """``count`` valid scenes of the standard distribution, and how many draws were invalid."""
    vehicle = vehicle_preset(name)
    distribution = get_suite("standard").scene
    scenes: list[Scene] = []
    invalid = 0
    while len(scenes) < count:
        try:
            scenes.append(build_scene(vehicle, distribution.sample(rng, vehicle)))
        except ValueError:
            invalid += 1
    return scenes, invalid


def timed_plan(scene: Scene, config: PlannerConfig, repeats: int) -> tuple[Plan, float]:
    """The plan and the fastest of ``repeats`` wall times (s)."""
    best, plan = float("inf"), None
    for _ in range(repeats):
        t = time.perf_counter()
        result = plan_parking(scene, config)
        elapsed = time.perf_counter() - t
        if elapsed < best:
            best, plan = elapsed, result
    assert plan is not None
    return plan, best


def measure(scenes: list[Scene], config: PlannerConfig, repeats: int) -> dict[str, Any]:
    for scene in scenes[:5]:  # warm caches and lazy imports
        plan_parking(scene, config)
    totals: list[float] = []
    phases: dict[str, list[float]] = {k: [] for k in PHASES}
    outcomes: Counter[str] = Counter()
    for scene in scenes:
        plan, total = timed_plan(scene, config, repeats)
        totals.append(total)
        for k in PHASES:
            phases[k].append(plan.timings.get(k, 0.0))
        outcomes[plan.outcome.value if plan.feasible and plan.outcome else "infeasible"] += 1
    t = np.array(totals) * 1e3
    parts = {k: np.array(v) * 1e3 for k, v in phases.items()}
    rest = t - sum(parts.values())
    return {
        "median": float(np.median(t)),
        "p90": float(np.percentile(t, 90)),
        "max": float(np.max(t)),
        "under_target": float(np.mean(t < TARGET_MS)),
        **{k: float(np.median(v)) for k, v in parts.items()},
        "rest": float(np.median(rest)),
        "outcomes": outcomes,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/planner"))
    parser.add_argument("--scenes", type=int, default=200, help="scenes per preset")
    parser.add_argument("--repeats", type=int, default=3, help="runs per scene (fastest kept)")
    args = parser.parse_args(argv)
    if args.scenes < 1 or args.repeats < 1:
        parser.error(f"--scenes and --repeats must be >= 1, got {args.scenes}, {args.repeats}")
    args.out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(SEED)
    lines = [
        "# Planner timing",
        "",
        f"Generated by `python scripts/bench_planner.py --scenes {args.scenes} --repeats "
        f"{args.repeats}`: {args.scenes} scenes per preset from the `standard` suite's scene "
        f"distribution ({describe_distribution()}; seed {SEED}), each planned {args.repeats}× "
        f"per planner configuration, fastest run kept. Milliseconds of wall time per plan; "
        f"phase columns are medians of `Plan.timings`, *rest* is the median of the remainder "
        f"(path assembly, bookkeeping). Target: a median under "
        f"{TARGET_MS:g} ms per one-shot plan. Machine: "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, shared: load "
        f"average {os.getloadavg()[0]:.1f} at the start; Python {platform.python_version()}, "
        f"NumPy {np.__version__}. Multi-move plans: `multi_move.md`.",
        "",
        f"| preset | planner | median | p90 | max | < {TARGET_MS:g} ms | design | spline "
        "| exact check | rest "
        "| outcomes |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in PRESETS:
        scenes, invalid = sample_scenes(name, args.scenes, rng)
        for selector, config in CONFIGS.items():
            r = measure(scenes, config, args.repeats)
            tally = ", ".join(f"{k} {v}" for k, v in sorted(r["outcomes"].items()))
            lines.append(
                f"| {name} | {selector} | {r['median']:.2f} | {r['p90']:.2f} | {r['max']:.2f} "
                f"| {100 * r['under_target']:.0f} % | {r['design']:.2f} | {r['spline']:.2f} "
                f"| {r['exact_check']:.2f} | {r['rest']:.2f} | {tally} |"
            )
            print(lines[-1], flush=True)
        if invalid:
            lines.append(f"| {name} | | {invalid} draws rejected (start pose in an obstacle) |")
    lines.append("")
    (args.out / "timing.md").write_text("\n".join(lines))
    print(f"wrote {args.out / 'timing.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
