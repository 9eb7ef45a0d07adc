"""Digests of the multi-move planner's plans, to show which plans a change of the planner keeps.

Scenes: the multi-move bench's sweep (:mod:`park_env.analysis.multi_move_bench`: slot 1.15 L to
the one-shot limit, step 0.05 L, three streets) and its re-plans from off-line starts, both
through :func:`park_env.core.multi_move.plan_multi_move` (:func:`bench_digests`); and every
scene drawn for the first held-out episodes of the ``narrow`` suite per preset (episode i:
``default_rng(eval_seed(i))``, drawn as :func:`park_env.task.suites.sample_episode` draws them,
each draw planned by :func:`park_env.core.planner.plan_parking`; :func:`narrow_digests`). A
digest is the SHA-256 of the plan's path arrays, moves and speed ("-" for no plan).
:func:`comparison_lines` reports what changed between two records; the command is
``scripts/multi_move_digests.py``.
"""

from __future__ import annotations

import hashlib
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
    """16 hex digits of the SHA-256 of the path's arrays, ``moves`` and ``speed``; "-" for
    no path."""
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
                outcome = plan.outcome.value if plan.outcome is not None else None
                ok = plan.feasible and outcome is not None and outcome == suite.plan_outcome
                d = digest(plan.path, plan.moves, plan.speed) if ok else "-"
                draws.append([round(scene.slot_length / v.length, 6), d])
                if ok:
                    break
            out[f"{name} {i}"] = draws
    return out


def record(episodes: int) -> dict[str, Any]:
    """The digests of the bench scenes and of the first ``episodes`` narrow episodes."""
    if episodes < 1:
        raise ValueError(f"episodes must be at least 1, got {episodes}")
    return {"bench": bench_digests(), "narrow": narrow_digests(episodes)}


def comparison_lines(before: dict[str, Any], now: dict[str, Any]) -> list[str]:
    """What differs from ``before`` in ``now`` (records of :func:`record`): bench scenes
    whose plan changed or that gained one, and per preset the narrow episodes unchanged,
    with the same scene but a different plan, or with a different scene accepted."""
    lines: list[str] = []
    changed = [k for k, d in before["bench"].items() if d != "-" and now["bench"].get(k) != d]
    gained = [k for k, d in before["bench"].items() if d == "-" and now["bench"].get(k) != "-"]
    lines.append(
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
        lines.append(
            f"narrow {name}: {len(keys)} episodes; unchanged {same_plan}, same scene with a "
            f"different plan {changed_plan}, a different scene accepted {changed_scene}"
        )
    return lines
