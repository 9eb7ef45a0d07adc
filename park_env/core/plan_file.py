"""The plan file of the benchmark contract (``park-bench plan --json``).

A JSON object with ``scene`` (every scene parameter as used), ``vehicle``, ``feasible``,
``reason``, ``continuous``, ``outcome``, ``R1``, ``R2``, ``Lp`` (of the manoeuvre driven),
``delta``, ``speed``, ``moves``, ``max_rate_ratio``, ``delta_bounds`` (``delta1``…``delta7``,
``delta_pi6``, ``delta_col``, ``delta_vel`` of the seed's preferred design at v_ini),
``seed_outcome`` (section 3.8's label for it), ``spline``, ``clothoid`` (the clothoid target),
``two_arc`` (the verified stop-and-steer manoeuvre) with its ``closed_forms`` (R1max, R2min,
R2T, θT, Lp_min, Lp_max), ``selector``, ``stops`` and ``path`` (list of
``{x, y, heading, curvature, s, direction}``). Numbers are SI (m, rad, m/s); a value that does
not apply is ``null``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from park_env.core.planner import Plan
from park_env.core.scene import Scene, scene_from_dict
from park_env.core.vehicle import VehicleParams

VEHICLE_FIELDS = (
    "name",
    "length",
    "width",
    "wheelbase",
    "rear_overhang",
    "max_steer",
    "max_steer_rate",
    "cruise_speed",
    "min_speed",
)


def _number(x: float | None) -> float | None:
    """JSON has no NaN or infinity: a bound that does not exist is written as null."""
    if x is None or not math.isfinite(x):
        return None
    return float(x)


def plan_to_dict(plan: Plan) -> dict[str, Any]:
    v = plan.scene.vehicle
    m, f, cc = plan.manoeuvre, plan.forms, plan.cc
    design = plan.design
    return {
        "scene": plan.scene.to_dict(),
        "vehicle": {k: getattr(v, k) for k in VEHICLE_FIELDS},
        "feasible": plan.feasible,
        "reason": plan.reason,
        "continuous": plan.continuous,
        "outcome": plan.outcome.value if plan.outcome else None,
        "seed_outcome": plan.seed_outcome.value if plan.seed_outcome else None,
        "selector": plan.selector,
        "spline": plan.spline,
        "R1": _number(design[0]) if design else None,
        "R2": _number(design[1]) if design else None,
        "Lp": _number(design[2]) if design else None,
        "delta": _number(plan.delta),
        "speed": _number(plan.speed),
        "moves": plan.moves,
        "max_rate_ratio": _number(plan.max_rate_ratio),
        "delta_bounds": (
            {k: _number(x) for k, x in plan.bounds.to_dict().items()} if plan.bounds else None
        ),
        "clothoid": (
            {
                "kappa1": cc.kappa1,
                "kappa2": cc.kappa2,
                "sharpness": cc.sharpness,
                "arc1": cc.arc1,
                "arc2": cc.arc2,
                "Lp": cc.lp,
            }
            if cc
            else None
        ),
        "two_arc": (
            {"R1": m.r1, "R2": m.r2, "Lp": m.lp, "theta1": _number(m.theta1)} if m else None
        ),
        "theta1": _number(m.theta1) if m else None,
        "closed_forms": (
            {
                "R_min": _number(f.r_min),
                "R1_max": _number(f.r1_max),
                "R2_min": _number(f.r2_min),
                "R2_T": _number(f.r2_t),
                "theta_T": _number(f.theta_t),
                "Lp_min": _number(f.lp_min),
                "Lp_max": _number(f.lp_max),
            }
            if f
            else None
        ),
        "exact_rejections": list(plan.exact_rejections),
        "stops": [{"x": x, "y": y} for x, y in plan.stop_points],
        "path": plan.path.to_records() if plan.path is not None else [],
    }


def write_plan(plan: Plan, path: str | Path) -> None:
    Path(path).write_text(json.dumps(plan_to_dict(plan), indent=1) + "\n")


def vehicle_from_dict(values: dict[str, Any]) -> VehicleParams:
    return VehicleParams(**{k: values[k] for k in VEHICLE_FIELDS})


def scene_of_plan_file(data: dict[str, Any]) -> Scene:
    """Rebuild the scene of a plan file (or a trajectory log with the same two objects)."""
    return scene_from_dict(vehicle_from_dict(data["vehicle"]), data["scene"])
