"""The plan file (``park-bench plan --json``) of a multi-move plan.

The same keys as :func:`park_env.core.plan_file.plan_to_dict`, with ``outcome`` ``"multi_move"``,
``continuous`` true (every move has continuous curvature and zero curvature at its ends),
the one-shot design's numbers (``R1``, ``R2``, ``Lp``, ``theta1``, ``delta``, ``delta_bounds``,
``closed_forms``, ``selector``) null, and ``moves`` and ``max_rate_ratio`` added.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from park_env.core.multi_move import MultiMovePlan
from park_env.core.plan_file import VEHICLE_FIELDS

MULTI_MOVE_OUTCOME = "multi_move"


def multi_move_to_dict(plan: MultiMovePlan) -> dict[str, Any]:
    v = plan.scene.vehicle
    return {
        "scene": plan.scene.to_dict(),
        "vehicle": {k: getattr(v, k) for k in VEHICLE_FIELDS},
        "feasible": plan.feasible,
        "reason": plan.reason,
        "continuous": plan.feasible,
        "outcome": MULTI_MOVE_OUTCOME if plan.feasible else None,
        "selector": None,
        "R1": None,
        "R2": None,
        "Lp": None,
        "theta1": None,
        "delta": None,
        "speed": plan.speed,
        "delta_bounds": None,
        "closed_forms": None,
        "exact_rejections": [],
        "moves": plan.moves,
        "max_rate_ratio": plan.max_rate_ratio,
        "stops": [{"x": x, "y": y} for x, y in plan.stop_points],
        "path": plan.path.to_records() if plan.path is not None else [],
    }


def write_multi_move_plan(plan: MultiMovePlan, path: str | Path) -> None:
    Path(path).write_text(json.dumps(multi_move_to_dict(plan), indent=1) + "\n")
