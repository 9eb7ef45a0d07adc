"""The planner over slot length and street width, per preset: feasibility, outcome, limits.

For every preset, slot lengths from 1.1 to 2.5 vehicle lengths and street widths given by the
gap between the ego on its driving line and the far side of the street (× W; every other
parameter at the contract's default), :func:`sweep_point` plans one shot (fuzzy selector) with
both β-spline constructions, ``clothoid`` (the planner's default) and ``arcs`` (the seed's
vertices on the arcs), and records:

* the outcome (infeasible, discontinuous, reduced speed, continuous; labelled by the exact
  steering-rate bound), the planned speed, the largest needed steering-rate ratio, and the
  seed's section 3.8 label (``seed_outcome``);
* the designs the seed's closed forms accept (R1 on the planner's ladder, Lp from the selector)
  whose two-arc path the exact footprint check rejects;
* the splines the planner rejected (``Plan.exact_rejections``), by cause;
* a selector-free grid, R1 ∈ [Rmin, 2.5 Rmin] × Lp (R2 ∈ [Rmin, 10 Rmin]), of two-arc
  manoeuvres, each judged by the closed forms and by the exact check
  ``scene.path_collides(TwoArc(...).parking_path().poses)`` (:func:`grid_verdicts`).

From these :func:`limits_for` derives the one-shot limits (shortest slot parked in one shot: any
outcome, a β-spline at any speed, a β-spline at v_ini; refined by bisection to 1 mm inside the
sweep's bracket) next to the geometric minimum of eq. 7 (the shortest slot with R1max ≥ Rmin),
the shortest slot any grid two-arc passes the exact check in and the shortest slot with a
collision-free clothoid (CC) path. :func:`gap_study` varies the kerb and rear gaps the closed
forms do not model. Deterministic; the tables are :mod:`park_env.analysis.planner_sweep_report`'s,
the figure :func:`park_env.viz.plotting.save_sweep_figure`, the command
``scripts/planner_sweep.py``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from park_env.core.cc_design import cc_manoeuvre
from park_env.core.clothoid import sampled
from park_env.core.path import MAX_SAMPLE_SPACING
from park_env.core.planner import (
    R1_LADDER,
    Plan,
    PlannerConfig,
    design_candidates,
    infeasibility_reason,
    plan_parking,
)
from park_env.core.scene import Scene, SceneParams, build_scene, default_scene_params
from park_env.core.two_arc import TwoArc, closed_forms, lp_from_radius, r1_max, radius_from_lp
from park_env.core.vehicle import VehicleParams

PRESETS = ("romeo-3r", "romeo-4r", "car")
# × W, between the ego's street side and the far side: 0.2 W makes the far-side bound R2min bind
# for every preset; from about 0.75 W on it no longer binds and the outcomes equal those at 1 W.
STREET_GAPS = (0.2, 0.5, 1.0)
# Planner configurations compared (one shot: the multi-move planner has its own benchmark).
CONFIGS = {
    "clothoid": PlannerConfig(spline="clothoid", multi_move=False),
    "arcs": PlannerConfig(spline="arcs", multi_move=False),
}
SELECTORS = tuple(CONFIGS)  # the sweep's configuration axis (column ``planner``)
SLOT_RANGE = (1.1, 2.5)  # × L
GRID_R1 = np.linspace(1.0, 2.5, 13)  # × Rmin
GRID_R2_MAX = 10.0  # × Rmin: the Lp grid spans R2 ∈ [Rmin, GRID_R2_MAX · Rmin]
GRID_LP = 20
BISECTION_TOLERANCE = 1e-3  # m
# Side study: the closed forms model neither the kerb nor the car behind; vary both gaps.
GAP_STUDY_KERB = (0.01, 0.03, 0.05, 0.1)  # × W (0.1: the default)
# × L (0.1: the default for slots ≥ 1.2 L); not 0: the goal pose would touch the car behind,
# and touching counts as a collision (build_scene refuses it).
GAP_STUDY_REAR = (0.01, 0.02, 0.05, 0.1)
GAP_STUDY_SLOTS = tuple(round(1.5 + 0.1 * k, 2) for k in range(11))  # × L


def sweep_scene(vehicle: VehicleParams, street_gap: float, slot_length: float) -> Scene:
    """The contract's default scene with the given slot length and street gap (× W)."""
    lateral_offset = default_scene_params(vehicle)["lateral_offset"]
    street_width = lateral_offset + vehicle.width / 2 + street_gap * vehicle.width
    return build_scene(vehicle, SceneParams(slot_length=slot_length, street_width=street_width))


# -- closed forms against the exact check on a grid of two-arc manoeuvres ----------------------
@dataclass(frozen=True)
class GridVerdicts:
    """Counts over the R1 × Lp grid of one scene."""

    total: int
    exact_ok: int
    closed_ok: int
    closed_ok_exact_fails: int  # the closed forms accept, the exact check rejects
    closed_fails_exact_ok: int  # the closed forms reject, the exact check accepts


def grid_verdicts(scene: Scene) -> GridVerdicts:
    r_min = scene.vehicle.min_radius
    dy = scene.lateral_offset
    paths, closed = [], []
    for factor in GRID_R1:
        r1 = r_min * float(factor)
        forms = closed_forms(scene, r1)
        lp_lo = lp_from_radius(dy, r1 + r_min)
        lp_hi = lp_from_radius(dy, r1 + GRID_R2_MAX * r_min)
        for lp in np.linspace(lp_lo, lp_hi, GRID_LP):
            r2 = radius_from_lp(dy, float(lp)) - r1
            paths.append(TwoArc(r1, max(r2, r_min), dy).parking_path())
            closed.append(
                forms.admissible and forms.r2_low <= r2 <= forms.r2_t  # eq. 4-6 for this R2
            )
    # One exact check over every pose of every path, split back per path.
    poses = np.concatenate([p.poses for p in paths])
    starts = np.cumsum([0] + [len(p) for p in paths[:-1]])
    hits = np.logical_or.reduceat(np.asarray(scene.collides(poses)), starts)
    exact = ~hits
    closed_arr = np.array(closed)
    return GridVerdicts(
        total=len(paths),
        exact_ok=int(exact.sum()),
        closed_ok=int(closed_arr.sum()),
        closed_ok_exact_fails=int((closed_arr & ~exact).sum()),
        closed_fails_exact_ok=int((~closed_arr & exact).sum()),
    )


# -- one sweep point -----------------------------------------------------------------------------
def outcome_name(plan: Plan) -> str:
    return plan.outcome.value if plan.feasible and plan.outcome else "infeasible"


def closed_forms_reject_all(scene: Scene) -> bool:
    """No R1 on the planner's ladder meets eq. 4-6 (and the slot is not trivially too short)."""
    if infeasibility_reason(scene) is not None:
        return False
    r_min = scene.vehicle.min_radius
    return not any(closed_forms(scene, r_min * f).admissible for f in R1_LADDER)


def sweep_point(
    vehicle: VehicleParams, street_gap: float, slot_factor: float
) -> list[dict[str, Any]]:
    scene = sweep_scene(vehicle, street_gap, slot_factor * vehicle.length)
    grid = grid_verdicts(scene)
    reject_all = closed_forms_reject_all(scene)
    rows = []
    for selector, config in CONFIGS.items():
        plan = plan_parking(scene, config)
        designs = design_candidates(scene, config)
        design_fails = sum(scene.path_collides(c.manoeuvre.parking_path().poses) for c in designs)
        spline_rejections = [r for r in plan.exact_rejections if " spline " in r]
        m = plan.manoeuvre  # the verified two-arc manoeuvre
        rows.append(
            {
                "vehicle": vehicle.name,
                "street_gap_W": street_gap,
                "street_width": round(scene.street_width, 6),
                "slot_L": round(slot_factor, 4),
                "slot_length": round(scene.slot_length, 6),
                "planner": selector,
                "feasible": plan.feasible,
                "outcome": outcome_name(plan),
                "speed": round(plan.speed, 6) if plan.feasible and plan.speed else "",
                "seed_outcome": plan.seed_outcome.value if plan.seed_outcome else "",
                "max_rate_ratio": (
                    round(plan.max_rate_ratio, 6) if plan.max_rate_ratio is not None else ""
                ),
                "speed_ratio": (
                    plan.speed / vehicle.cruise_speed
                    if plan.continuous and plan.speed is not None
                    else 0.0
                ),
                "R1": round(m.r1, 6) if m else "",
                "R2": round(m.r2, 6) if m else "",
                "Lp": round(m.lp, 6) if m else "",
                "delta": round(plan.delta, 6) if plan.delta is not None else "",
                "R1max": round(r1_max(scene), 6),
                "closed_form_designs": len(designs),
                "designs_exact_rejects": design_fails,
                "spline_rejections": len(spline_rejections),
                "spline_rejections_curvature": sum("curvature" in r for r in spline_rejections),
                "spline_rejections_collision": sum("collides" in r for r in spline_rejections),
                "closed_forms_reject_all": reject_all,
                "grid_total": grid.total,
                "grid_exact_ok": grid.exact_ok,
                "grid_closed_ok": grid.closed_ok,
                "grid_closed_ok_exact_fails": grid.closed_ok_exact_fails,
                "grid_closed_fails_exact_ok": grid.closed_fails_exact_ok,
                "reason": plan.reason,
            }
        )
    return rows


def slot_factors(step: float) -> list[float]:
    """The sweep's slot lengths (× L): SLOT_RANGE in steps of ``step`` vehicle lengths."""
    if not (step > 0 and math.isfinite(step)):
        raise ValueError(f"the slot step must be a positive number, got {step!r}")
    n = round((SLOT_RANGE[1] - SLOT_RANGE[0]) / step)
    return [round(SLOT_RANGE[0] + k * step, 6) for k in range(n + 1)]


def sweep_street(
    vehicle: VehicleParams, street_gap: float, factors: list[float]
) -> list[dict[str, Any]]:
    """The rows of :func:`sweep_point` for one preset and street gap over the slots ``factors``
    (× L), both selectors each."""
    if not (street_gap > 0 and math.isfinite(street_gap)):
        raise ValueError(f"the street gap must be a positive number, got {street_gap!r}")
    return [r for f in factors for r in sweep_point(vehicle, street_gap, f)]


# -- limits --------------------------------------------------------------------------------------
def bisect_slot(predicate: Callable[[float], bool], low: float, high: float) -> float:
    """Shortest slot in [low, high] meeting ``predicate``, given it fails at low and holds at
    high (assumed monotone inside the bracket); returns the holding end."""
    while high - low > BISECTION_TOLERANCE:
        mid = 0.5 * (low + high)
        if predicate(mid):
            high = mid
        else:
            low = mid
    return high


def first_slot(
    rows: list[dict[str, Any]],
    ok: Callable[[dict[str, Any]], bool],
    predicate: Callable[[float], bool],
) -> tuple[float | None, int]:
    """Refined shortest slot (m) where ``ok`` holds in the sweep, and how many longer sweep
    slots fail it again (holes: the limit is not a clean threshold)."""
    rows = sorted(rows, key=lambda r: r["slot_L"])
    hit = next((i for i, r in enumerate(rows) if ok(r)), None)
    if hit is None:
        return None, 0
    holes = sum(not ok(r) for r in rows[hit:])
    if hit == 0:
        return rows[0]["slot_length"], holes
    return bisect_slot(predicate, rows[hit - 1]["slot_length"], rows[hit]["slot_length"]), holes


def geometric_minimum(vehicle: VehicleParams, street_gap: float) -> float:
    """Shortest slot (m) with R1max ≥ Rmin (eq. 5 and 7), by bisection on slot_length."""

    def ok(slot: float) -> bool:
        return r1_max(sweep_scene(vehicle, street_gap, slot)) >= vehicle.min_radius

    low, high = 0.5 * vehicle.length, 4.0 * vehicle.length
    assert not ok(low) and ok(high)
    return bisect_slot(ok, low, high)


def limits_for(
    vehicle: VehicleParams, street_gap: float, rows: list[dict[str, Any]]
) -> dict[str, Any]:
    """The one-shot limits of one (preset, street gap) for each selector, and the minima."""
    L = vehicle.length

    def planned(selector: str, test: Callable[[Plan], bool]) -> Callable[[float], bool]:
        config = CONFIGS[selector]
        return lambda slot: test(plan_parking(sweep_scene(vehicle, street_gap, slot), config))

    out: dict[str, Any] = {"vehicle": vehicle.name, "street_gap_W": street_gap}
    out.update(cc_path_limits(vehicle, street_gap))
    geo = geometric_minimum(vehicle, street_gap)
    out["geometric_min_m"], out["geometric_min_L"] = geo, geo / L
    one = [r for r in rows if r["planner"] == SELECTORS[0]]
    grid_min, _ = first_slot(
        one,
        lambda r: r["grid_exact_ok"] > 0,
        lambda slot: grid_verdicts(sweep_scene(vehicle, street_gap, slot)).exact_ok > 0,
    )
    out["grid_two_arc_min_L"] = grid_min / L if grid_min is not None else None
    closed_min, _ = first_slot(
        one,
        lambda r: r["closed_form_designs"] > 0,
        lambda slot: bool(
            design_candidates(sweep_scene(vehicle, street_gap, slot), PlannerConfig())
        ),
    )
    out["closed_form_min_L"] = closed_min / L if closed_min is not None else None
    tests: dict[str, Callable[[Plan], bool]] = {
        "any": lambda p: p.feasible,
        "continuous": lambda p: p.feasible and p.continuous,
        "v_ini": lambda p: p.feasible and p.outcome is not None and p.outcome.value == "continuous",
    }
    row_tests: dict[str, Callable[[dict[str, Any]], bool]] = {
        "any": lambda r: r["feasible"],
        "continuous": lambda r: r["outcome"] in ("continuous", "reduced_speed"),
        "v_ini": lambda r: r["outcome"] == "continuous",
    }
    for selector in SELECTORS:
        mine = [r for r in rows if r["planner"] == selector]
        for kind, test in tests.items():
            slot, holes = first_slot(mine, row_tests[kind], planned(selector, test))
            out[f"{selector}_{kind}_L"] = slot / L if slot is not None else None
            out[f"{selector}_{kind}_holes"] = holes
    return out


# -- clothoid (CC) paths: the limit of any continuous-curvature path of this shape -------------
CC_GRID = np.linspace(0.05, 1.0, 20)  # κ1, κ2 as fractions of 1/Rmin


def cc_path_exists(scene: Scene, speed: float) -> bool:
    """Whether some CC target (clothoid, arc, clothoid, arc, clothoid; κ1, κ2 on CC_GRID, the
    full steering rate: σ = φ̇max / (l v)) is collision-free by the exact check at ≤ 2 cm."""
    v = scene.vehicle
    sigma = v.max_steer_rate / (v.wheelbase * speed)
    for f1 in CC_GRID:
        for f2 in CC_GRID:
            target = cc_manoeuvre(
                scene.lateral_offset, f1 * v.max_curvature, f2 * v.max_curvature, sigma
            )
            if target is None:
                continue
            path = sampled((0.0, 0.0, 0.0), target.pieces, 1, spacing=MAX_SAMPLE_SPACING)
            if not scene.path_collides(path.poses):
                return True
    return False


def cc_path_limits(vehicle: VehicleParams, street_gap: float) -> dict[str, float | None]:
    """Shortest slot (× L) with a collision-free CC path at v_ini and at v_thr, by bisection."""
    out: dict[str, float | None] = {}
    for name, speed in (("v_ini", vehicle.cruise_speed), ("v_thr", vehicle.min_speed)):

        def ok(slot: float, speed: float = speed) -> bool:
            scene = sweep_scene(vehicle, street_gap, slot)
            return infeasibility_reason(scene) is None and cc_path_exists(scene, speed)

        low, high = 1.0 * vehicle.length, 3.0 * vehicle.length
        out[f"cc_path_{name}_L"] = bisect_slot(ok, low, high) / vehicle.length if ok(high) else None
    return out


# -- kerb and rear gaps ------------------------------------------------------------------------
def gap_study(vehicle: VehicleParams) -> list[dict[str, Any]]:
    """Closed-form designs that collide, and the planner's outcomes (fuzzy selector), for small
    kerb and rear gaps, over slots of 1.5–2.5 L at the default street."""
    rows = []
    config = CONFIGS["clothoid"]
    for kerb in GAP_STUDY_KERB:
        for rear in GAP_STUDY_REAR:
            designs = rejected = feasible = continuous = 0
            for factor in GAP_STUDY_SLOTS:
                params = SceneParams(
                    slot_length=factor * vehicle.length,
                    kerb_gap=kerb * vehicle.width,
                    goal_rear_gap=rear * vehicle.length,
                )
                scene = build_scene(vehicle, params)
                found = design_candidates(scene, config)
                designs += len(found)
                rejected += sum(
                    scene.path_collides(c.manoeuvre.parking_path().poses) for c in found
                )
                plan = plan_parking(scene, config)
                feasible += plan.feasible
                continuous += plan.feasible and plan.continuous
            rows.append(
                {
                    "vehicle": vehicle.name,
                    "kerb_gap_W": kerb,
                    "goal_rear_gap_L": rear,
                    "scenes": len(GAP_STUDY_SLOTS),
                    "closed_form_designs": designs,
                    "designs_exact_rejects": rejected,
                    "feasible": feasible,
                    "continuous": continuous,
                }
            )
    return rows
