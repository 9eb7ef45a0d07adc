"""The paper check's report: markdown of :func:`agents.paper_check.check_case`'s results.

Per case the searched scene's plan (section 3.8's label and the exact bound's), the default
planner's and the named scene's plan on one table, the driven agents' metrics on another, and
sentences derived from the numbers (:func:`findings`); then why the numbers differ from the
seed's.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from agents.paper_check import (
    LANE_GAPS,
    MATCH_TOLERANCE,
    SLOTS,
    STREET_GAPS,
    Case,
    CaseCheck,
    Run,
    Search,
    curvature_demand,
    fastest_design_vmax,
    vmax_at_delta_col,
)
from park_env.analysis.text import fmt
from park_env.core.planner import Plan, plan_parking
from park_env.task.named_scenes import NAMED_SCENES


def plan_row(label: str, plan: Plan, point: tuple[float, float, float] | None) -> str:
    s = plan.scene
    v = s.vehicle
    b = plan.bounds
    m = plan.manoeuvre
    seed = plan.seed_choice
    where = (
        f"slot {s.slot_length:.3f} m ({s.slot_length / v.length:.3f} L), "
        f"Δy {s.lateral_offset:.3f} m, H {s.street_width:.3f} m"
    )
    if point is not None:
        where += f" (lane gap {point[1]:.3f} W, street gap {point[2]:.3f} W)"
    return (
        f"| {label} | {where} | {seed.outcome.value if seed else '—'} | "
        f"{plan.outcome.value if plan.outcome else 'infeasible'} ({plan.spline}) | "
        f"{fmt(m.r1 if m else None)} / {fmt(m.r2 if m else None)} / {fmt(m.lp if m else None)} | "
        f"{fmt(b.delta_col if b else None)} | {fmt(b.delta_vel if b else None)} | "
        f"{fmt(seed.delta if seed else None)} | {fmt(fastest_design_vmax(s))} | "
        f"{fmt(seed.speed if seed else None)} | {fmt(plan.speed)} | "
        f"{fmt(plan.max_rate_ratio, 2)} |"
    )


METRIC_COLUMNS = (
    ("success", "success", 0),
    ("collision", "collision", 0),
    ("time", "time (s)", 1),
    ("stops", "stops", 0),
    ("dry_steer", "dry steer (rad)", 3),
    ("steer_rate_sat", "rate-limited share", 3),
    ("track_err_max", "track err max (m)", 4),
    ("track_err_rms", "track err RMS (m)", 4),
    ("final_err_heading", "final heading err (rad)", 4),
)


def run_rows(runs: list[Run]) -> list[str]:
    head = "| agent | " + " | ".join(c[1] for c in METRIC_COLUMNS) + " |"
    lines = [head, "|---|" + "---|" * len(METRIC_COLUMNS)]
    for r in runs:
        cells = []
        for key, _, digits in METRIC_COLUMNS:
            value = r.metrics[key]
            if isinstance(value, bool):
                cells.append("yes" if value else "no")
            elif digits == 0:
                cells.append(str(int(value)))
            else:
                cells.append(fmt(float(value), digits))
        lines.append(f"| {r.label} | " + " | ".join(cells) + " |")
    return lines


def findings(case: Case, found: Search, runs: list[Run]) -> list[str]:
    """Sentences derived from the numbers of this case."""
    plan = found.plan
    seed = plan.seed_choice
    assert seed is not None
    out = []
    got = []
    if case.delta is not None:
        got.append(f"δf = {fmt(seed.delta)} m (seed {case.delta})")
    if case.speed is not None:
        got.append(f"v = {fmt(seed.speed)} m/s (seed {case.speed})")
    if got:
        out.append(
            f"Section 3.8 reaches `{case.outcome.value}` with {', '.join(got)}: largest "
            f"relative difference {100 * found.error:.2f} %; {found.within_tolerance} of the "
            f"{found.with_outcome} searched scenes with this outcome are within "
            f"{100 * MATCH_TOLERANCE:.0f} %. By the exact steering-rate bound the seed's spline "
            f"there is `{plan.outcome.value if plan.outcome else 'infeasible'}`"
            + (
                f", rate-feasible up to {fmt(plan.speed)} m/s "
                f"({fmt(seed.speed / plan.speed, 2)}× below the seed's speed)"
                if plan.continuous and plan.speed
                else ""
            )
            + "."
        )
    else:
        fastest = fastest_design_vmax(plan.scene)
        v_thr = plan.scene.vehicle.min_speed
        tight = plan.manoeuvre.r1 if plan.manoeuvre else None
        out.append(
            f"Section 3.8 falls back to the two-arc manoeuvre for the seed's reason: the "
            f"fastest design reaches vmax(δ_col) = {fmt(fastest)} m/s ≤ v_thr = {v_thr} m/s. "
            f"The fallback drives the tightest design (R1 = {fmt(tight)} m), whose δ_col = "
            f"{fmt(plan.bounds.delta_col if plan.bounds else None)} m gives vmax = "
            f"{fmt(vmax_at_delta_col(plan))} m/s. Of the {found.with_outcome} searched scenes "
            f"with this outcome for this reason, {found.within_tolerance} have a design with "
            "0 < vmax ≤ v_thr (a speed cut too deep, as in the seed); in the others every "
            "design has δ_col = 0."
        )
    expert = runs[0]
    if plan.speed is not None:
        demand = curvature_demand(plan, plan.speed)
        out.append(
            f"At the plan's speed the β-spline asks for up to {demand:.2f}× the curvature rate "
            "the steering-rate limit gives (above 1: the steering cannot follow there)."
            if plan.continuous
            else "The two-arc path has no curvature rate to follow while moving: every change "
            "of curvature is steered at rest."
        )
    if plan.continuous and plan.manoeuvre is not None and plan.path is not None:
        arcs = max(1 / plan.manoeuvre.r1, 1 / plan.manoeuvre.r2)
        at = int(np.argmax(np.abs(plan.path.curvature)))
        peak = float(abs(plan.path.curvature[at]))
        before_goal = float(plan.path.s[-1] - plan.path.s[at])
        out.append(
            f"The β-spline's peak |κ| is {peak:.3f} m⁻¹, {peak / arcs:.2f}× the two-arc "
            f"manoeuvre's largest 1/R = {arcs:.3f} m⁻¹ (1/Rmin = "
            f"{plan.scene.vehicle.max_curvature:.3f} m⁻¹), {before_goal:.2f} m before the goal."
        )
    if case.held_speed is not None and plan.continuous:
        held = runs[1]
        demand_held = curvature_demand(plan, case.held_speed)
        out.append(
            f"At the uncut {case.held_speed} m/s the demand is {demand_held:.2f}×; the expert's "
            f"maximum tracking error grows from {fmt(expert.metrics['track_err_max'], 4)} m to "
            f"{fmt(held.metrics['track_err_max'], 4)} m and its rate-limited share of moving "
            f"time from {fmt(expert.metrics['steer_rate_sat'])} to "
            f"{fmt(held.metrics['steer_rate_sat'])}; it "
            + ("still parks" if held.metrics["success"] else "does not park")
            + (", with a collision" if held.metrics["collision"] else "")
            + f", {held.metrics['time']:.1f} s against {expert.metrics['time']:.1f} s."
        )
    baseline = runs[-1]
    out.append(
        "The discontinuous baseline "
        + ("parks" if baseline.metrics["success"] else "does not park")
        + f" with {int(baseline.metrics['stops'])} stops and "
        f"{baseline.metrics['dry_steer']:.3f} rad of dry steering in "
        f"{baseline.metrics['time']:.1f} s; the expert "
        + ("parks" if expert.metrics["success"] else "does not park")
        + f" with {int(expert.metrics['stops'])} stop(s) and "
        f"{expert.metrics['dry_steer']:.3f} rad in {expert.metrics['time']:.1f} s."
    )
    return out


def report(results: Sequence[CaseCheck]) -> str:
    """The text of ``paper_check.md``."""
    lines = [
        "# The seed's ROMEO cases against our planner and expert",
        "",
        "Generated by `python scripts/paper_check.py`. The seed reports outcomes and a few "
        "numbers but not its scenes, so for each case the scene parameters it leaves open — "
        "slot length, lateral offset Δy of the driving line, street width H (every other "
        "parameter at the contract's default) — were searched on a grid "
        f"(slot {SLOTS[0]}–{SLOTS[-1]} L, lane gap {LANE_GAPS[0]}–{LANE_GAPS[-1]} W, street gap "
        f"{STREET_GAPS[0]}–{STREET_GAPS[-1]} W, refined around the best) for scenes where our "
        "seed's section 3.8 algorithm (as implemented here: fuzzy selector, the seed's "
        "vertices-on-arcs β-spline, `--spline arcs`) reaches the reported outcome with the "
        "reported numbers; among those within "
        f"{100 * MATCH_TOLERANCE:.0f} % the scene nearest the default was taken. The same "
        "spline is then labelled by the exact steering-rate bound (*exact*: the outcome and "
        "the fastest rate-feasible speed; *ratio*: its largest φ̇ / φ̇max at that speed) and "
        "driven. Lengths in m, speeds in m/s; δ bounds at v_ini; *fastest design's vmax* is "
        "eq. 26 at δ_col, the largest over every design the closed forms admit. The named "
        "scene's row is the default planner (clothoid β-spline). `track err` is the lateral "
        "error to the plan's path, so for the discontinuous baseline it measures how far the "
        "two-arc path lies from the β-spline.",
        "",
    ]
    for case, found, runs in results:
        named = NAMED_SCENES[case.named]
        lines += [
            f"## {case.figure}: {case.vehicle}",
            "",
            f"Seed: {case.reported}.",
            "",
            "| scene | parameters | section 3.8 | exact | R1 / R2 / Lp (two-arc) | δ_col | δ_vel "
            "| δf | fastest design's vmax | section 3.8 speed | exact speed | ratio |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|",
            plan_row("searched match", found.plan, found.point),
            plan_row("searched match, default planner", plan_parking(found.scene), found.point),
            plan_row(f"named scene `{named.name}`", plan_parking(named.scene()), None),
            "",
            "Driven on the searched scene (nominal plant, 10 Hz):",
            "",
            *run_rows(runs),
            "",
            *(f"- {s}" for s in findings(case, found, runs)),
            "",
        ]
    lines += [
        "## Why the numbers differ from the seed's",
        "",
        "- **The scenes are ours.** The seed gives no slot, Δy or H, so a match of δf and v "
        "is reached by choosing the scene: many scenes reproduce the numbers (counts above), "
        "and what is checked is that the section 3.8 logic reaches each reported outcome on "
        "plausible scenes and that driving the result behaves as the seed describes.",
        "- **Vehicle model.** ROMEO-3R's curvature limit is tan(0.95)/0.94 = 1.49 m⁻¹ here, "
        "not the stated 1.4 m⁻¹, and both ROMEOs' overhangs are our choice "
        "(`park_env/core/vehicle.py`); the closed forms use the front reach, which sets R1max "
        "and so which R1 the planner can use.",
        "- **The planner is stricter.** R1 comes from a ladder starting at Rmin, Lp from our "
        "fuzzy rules (the seed's are unpublished), δ1 uses the inner edge Rc + W/2, δπ = "
        "(π/6) min(R1, R2) also bounds δ_col, and every path passes the exact footprint check.",
        "- **The seed's speed model is approximate.** Eq. 20–26 model the curvature rate of a "
        "spline with vertex spacing δ as k·ρ/(3δ) with fitted k; on our splines the largest "
        "curvature rate is in the end transitions (a collinear end triple spaced 0.6 δ), and "
        "the exact bound φ̇ = v·l·|dκ/ds| / (1 + (lκ)²) cuts the speed further (the *exact* "
        "columns). The planner's default β-spline follows a clothoid target instead and is "
        "rate-feasible at v_ini on the default scenes (docs/planner.md).",
        "- **Tracking.** The seed's vehicles ran pure-pursuit, predictive or fuzzy trackers on "
        "real actuators; ours is a curvature feed-forward plus lateral/heading feedback "
        "tracker on the ideal kinematic plant with the rate limit, braking to a creep speed "
        "before each stop. Its error against the plan stays within a few centimetres, so the "
        "seed's visible lag at the uncut speed appears here only as a larger tracking error "
        "and more time at the rate limit.",
        "",
        "Figure: `paper_check.png` (executed path, curvature against arc length and time).",
        "",
    ]
    return "\n".join(lines)
