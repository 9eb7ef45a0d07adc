"""Digests of the multi-move planner's plans, to show which plans a change of the planner keeps.

Scenes: the ``bench_multi_move.py`` sweep of :mod:`park_env.analysis.multi_move_bench` (slot
1.15 L to the one-shot limit, step 0.05 L, three streets) and its re-plans from off-line starts,
both through :func:`park_env.core.multi_move.plan_multi_move`; and every scene drawn for the first
``--episodes`` held-out episodes of the ``narrow`` suite per preset (episode i:
``default_rng(eval_seed(i))``, drawn as :func:`park_env.task.suites.sample_episode` draws them,
each draw planned by :func:`park_env.core.planner.plan_parking`). A digest is the SHA-256 of the
plan's path arrays, moves and speed ("-" for no plan).

``python scripts/multi_move_digests.py --write before.json`` records them;
``python scripts/multi_move_digests.py --compare before.json`` reports every scene whose plan
differs and every narrow episode whose accepted scene differs.
"""

from __future__ import annotations

import argparse
import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

import park_env.analysis.multi_move_bench as bench
from park_env.core.multi_move import plan_multi_move
from park_env.core.path import PATH_FIELDS, PathSamples
from park_env.core.planner import plan_parking
from park_env.core.scene import build_scene
from park_env.core.vehicle import vehicle_preset
from park_env.task.suites import MAX_SCENE_DRAWS, eval_seed, get_suite


def digest(path: PathSamples | None, moves: int, speed: float | None) -> str:
    if path is None:
        return "-"
    h = hashlib.sha256()
    for f in PATH_FIELDS:
        h.update(np.ascontiguousarray(getattr(path, f), dtype=np.float64).tobytes())
    h.update(f"{moves} {speed!r}".encode())
    return h.hexdigest()[:16]


def bench_digests() -> dict[str, str]:
    out = {}
    for name in bench.PRESETS:
        v = vehicle_preset(name)
        for street_w in bench.STREETS:
            for slot_l in np.arange(bench.TARGET_SLOT, bench.ONE_SHOT_LIMITS[name] + 1e-9, 0.05):
                p = plan_multi_move(bench.scene(v, float(slot_l), street_w))
                out[f"{name} {slot_l:.2f} L {street_w} W"] = digest(p.path, p.moves, p.speed)
        for start in bench.OFF_LINE_STARTS:
            try:
                s = bench.scene(v, bench.REPLAN_SLOT, bench.STREETS[0], start)
            except ValueError:
                continue
            p = plan_multi_move(s)
            out[f"{name} replan {start}"] = digest(p.path, p.moves, p.speed)
    return out


def narrow_digests(episodes: int) -> dict[str, list[list[Any]]]:
    """Per preset and episode: the draws up to the accepted one, as [scene params, digest]."""
    suite = get_suite("narrow")
    out: dict[str, list[list[Any]]] = {}
    for name in bench.PRESETS:
        v = vehicle_preset(name)
        for i in range(episodes):
            rng = np.random.default_rng(eval_seed(i))
            draws = []
            for _ in range(MAX_SCENE_DRAWS):
                scene = build_scene(v, suite.scene.sample(rng, v))
                plan = plan_parking(scene)
                ok = plan.feasible and plan.outcome is not None
                ok = ok and plan.outcome.value == suite.plan_outcome
                d = digest(plan.path, plan.moves, plan.speed) if ok else "-"
                draws.append([round(scene.slot_length / v.length, 6), d])
                if ok:
                    break
            out[f"{name} {i}"] = draws
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=200)
    group = ap.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=Path)
    group.add_argument("--compare", type=Path)
    args = ap.parse_args()
    now = {"bench": bench_digests(), "narrow": narrow_digests(args.episodes)}
    if args.write:
        args.write.write_text(json.dumps(now, indent=1) + "\n")
        return
    before = json.loads(args.compare.read_text())
    changed = [k for k, d in before["bench"].items() if d != "-" and now["bench"].get(k) != d]
    gained = [k for k, d in before["bench"].items() if d == "-" and now["bench"].get(k) != "-"]
    print(
        f"bench scenes: {len(before['bench'])}, with a plan before: "
        f"{sum(d != '-' for d in before['bench'].values())}; plans changed: {len(changed)} "
        f"{changed}; new plans: {len(gained)} {gained}"
    )
    for name in bench.PRESETS:
        keys = [k for k in before["narrow"] if k.startswith(name + " ")]
        same_plan = changed_plan = changed_scene = 0
        for k in keys:
            old, new = before["narrow"][k], now["narrow"].get(k)
            if old == new:
                same_plan += 1
            elif new is not None and old[-1][0] == new[-1][0]:
                changed_plan += 1
            else:
                changed_scene += 1
        print(
            f"narrow {name}: {len(keys)} episodes; unchanged {same_plan}, same scene with a "
            f"different plan {changed_plan}, a different scene accepted {changed_scene}"
        )


if __name__ == "__main__":
    main()
