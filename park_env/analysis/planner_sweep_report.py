"""The planner sweep's tables: markdown of :mod:`park_env.analysis.planner_sweep`'s rows.

:func:`markdown_files` gives the text of ``sweep.md`` (every table) and ``findings.md`` (the
limits, the exact bound's outcome shares and the closed forms against the exact check); the
tables are built from the rows, limits and gap-study rows alone, so a report can be rebuilt
from ``sweep.csv`` without planning again.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from park_env.analysis.planner_sweep import (
    GAP_STUDY_KERB,
    GAP_STUDY_REAR,
    GAP_STUDY_SLOTS,
    GRID_LP,
    GRID_R1,
    GRID_R2_MAX,
    PRESETS,
    SELECTORS,
)
from park_env.analysis.text import fmt


def outcome_shares(rows: list[dict[str, Any]], planner: str) -> list[dict[str, Any]]:
    """Per preset, over the one-shot-feasible sweep scenes of ``planner``: outcome shares and
    the largest steering-rate ratio of a β-spline plan."""
    out = []
    for name in PRESETS:
        mine = [r for r in rows if r["vehicle"] == name and r["planner"] == planner]
        feasible = [r for r in mine if r["feasible"]]
        spline = [r for r in feasible if r["outcome"] in ("continuous", "reduced_speed")]
        count = Counter(r["outcome"] for r in feasible)
        out.append(
            {
                "vehicle": name,
                "feasible": len(feasible),
                "continuous": count["continuous"] / max(1, len(feasible)),
                "reduced_speed": count["reduced_speed"] / max(1, len(feasible)),
                "discontinuous": count["discontinuous"] / max(1, len(feasible)),
                "rate_feasible": sum(r["max_rate_ratio"] <= 1 + 1e-9 for r in spline)
                / max(1, len(spline)),
                "max_rate_ratio": max((r["max_rate_ratio"] for r in spline), default=None),
            }
        )
    return out


def attainable_shares(
    rows: list[dict[str, Any]], limits: list[dict[str, Any]], planner: str
) -> list[dict[str, Any]]:
    """Per preset, over the one-shot-feasible sweep scenes of ``planner``: the continuous share
    and the stop-and-steer share that a planner as good as the clothoid (CC) path would reach
    — continuous at v_ini wherever the slot is at least the CC path's limit at v_ini, and a
    β-spline wherever it is at least the limit at v_thr — against the targets' 80 % and 10 %."""
    out = []
    for name in PRESETS:
        feasible = [r for r in rows if r["vehicle"] == name and r["planner"] == planner]
        feasible = [r for r in feasible if r["feasible"]]
        by_gap = {lim["street_gap_W"]: lim for lim in limits if lim["vehicle"] == name}
        continuous = stop_and_steer = 0
        for r in feasible:
            lim = by_gap[r["street_gap_W"]]
            at_v_ini, at_v_thr = lim["cc_path_v_ini_L"], lim["cc_path_v_thr_L"]
            continuous += at_v_ini is not None and r["slot_L"] >= at_v_ini
            stop_and_steer += at_v_thr is None or r["slot_L"] < at_v_thr
        n = max(1, len(feasible))
        out.append(
            {
                "vehicle": name,
                "feasible": len(feasible),
                "continuous": continuous / n,
                "discontinuous": stop_and_steer / n,
            }
        )
    return out


def seed_against_exact(rows: list[dict[str, Any]], planner: str) -> Counter[tuple[str, str]]:
    """(section 3.8's label, the exact bound's label) over the feasible scenes of ``planner``."""
    return Counter(
        (r["seed_outcome"], r["outcome"]) for r in rows if r["planner"] == planner and r["feasible"]
    )


def gap_study_lines(rows: list[dict[str, Any]]) -> list[str]:
    lines = [
        "## Kerb and rear gaps: what the closed forms do not model",
        "",
        "The closed forms (eq. 4–5) guard the corner C of the car ahead and the far side of the "
        "street only; the rear of the vehicle swinging towards the kerb and the car behind on the "
        "last arc is left to the exact check. Default street, fuzzy selector, slots "
        f"{GAP_STUDY_SLOTS[0]:g}–{GAP_STUDY_SLOTS[-1]:g} L in 0.1 L steps "
        f"({len(GAP_STUDY_SLOTS)} scenes per cell): closed-form designs rejected by the exact "
        "check / designs, and scenes with a plan (with a β-spline).",
        "",
        "| preset | kerb gap | " + " | ".join(f"rear gap {r:g} L" for r in GAP_STUDY_REAR) + " |",
        "|---|---|" + "---|" * len(GAP_STUDY_REAR),
    ]
    for name in PRESETS:
        for kerb in GAP_STUDY_KERB:
            cells = []
            for rear in GAP_STUDY_REAR:
                r = next(
                    x
                    for x in rows
                    if x["vehicle"] == name
                    and x["kerb_gap_W"] == kerb
                    and x["goal_rear_gap_L"] == rear
                )
                cells.append(
                    f"{r['designs_exact_rejects']}/{r['closed_form_designs']}; "
                    f"{r['feasible']} ({r['continuous']})"
                )
            lines.append(f"| {name} | {kerb:g} W | " + " | ".join(cells) + " |")
    return lines


# -- reports ---------------------------------------------------------------------------------
def outcome_runs(rows: list[dict[str, Any]]) -> str:
    """``outcome lo–hi`` runs along the slot axis."""
    rows = sorted(rows, key=lambda r: r["slot_L"])
    runs: list[list[Any]] = []
    for r in rows:
        if runs and runs[-1][0] == r["outcome"]:
            runs[-1][2] = r["slot_L"]
        else:
            runs.append([r["outcome"], r["slot_L"], r["slot_L"]])
    short = {
        "infeasible": "none",
        "discontinuous": "disc",
        "reduced_speed": "reduced",
        "continuous": "cont",
    }
    return ", ".join(
        f"{short[o]} {a:.2f}" if a == b else f"{short[o]} {a:.2f}–{b:.2f}" for o, a, b in runs
    )


def disagreement_counts(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Sweep-wide counts of the closed forms against the exact check."""
    by_selector: dict[str, dict[str, int]] = {}
    for selector in SELECTORS:
        mine = [r for r in rows if r["planner"] == selector]
        by_selector[selector] = {
            "scenes": len(mine),
            "designs": sum(r["closed_form_designs"] for r in mine),
            "designs_exact_rejects": sum(r["designs_exact_rejects"] for r in mine),
            "scenes_with_design_rejected": sum(r["designs_exact_rejects"] > 0 for r in mine),
            "scenes_all_designs_rejected": sum(
                r["closed_form_designs"] > 0
                and r["designs_exact_rejects"] == r["closed_form_designs"]
                for r in mine
            ),
            "spline_rejections": sum(r["spline_rejections"] for r in mine),
            "spline_rejections_curvature": sum(r["spline_rejections_curvature"] for r in mine),
            "spline_rejections_collision": sum(r["spline_rejections_collision"] for r in mine),
            "scenes_with_spline_rejection": sum(r["spline_rejections"] > 0 for r in mine),
        }
    scenes = [r for r in rows if r["planner"] == SELECTORS[0]]
    grid = {
        "scenes": len(scenes),
        "closed_reject_all": sum(r["closed_forms_reject_all"] for r in scenes),
        "closed_reject_all_but_exact_ok": sum(
            r["closed_forms_reject_all"] and r["grid_exact_ok"] > 0 for r in scenes
        ),
        "grid_total": sum(r["grid_total"] for r in scenes),
        "grid_exact_ok": sum(r["grid_exact_ok"] for r in scenes),
        "grid_closed_ok": sum(r["grid_closed_ok"] for r in scenes),
        "grid_closed_ok_exact_fails": sum(r["grid_closed_ok_exact_fails"] for r in scenes),
        "grid_closed_fails_exact_ok": sum(r["grid_closed_fails_exact_ok"] for r in scenes),
    }
    return {"by_selector": by_selector, "grid": grid}


def limits_table(limits: list[dict[str, Any]]) -> list[str]:
    lines = [
        "| preset | street gap | eq. 7 minimum | closed forms admit | exact two-arc (grid) | "
        "CC path at v_thr / v_ini | "
        + " | ".join(f"{s}: any / β-spline / at v_ini" for s in SELECTORS)
        + " |",
        "|---|---|---|---|---|---|" + "---|" * len(SELECTORS),
    ]
    for lim in limits:
        cells = [
            lim["vehicle"],
            f"{lim['street_gap_W']:g} W",
            fmt(lim["geometric_min_L"]),
            fmt(lim["closed_form_min_L"]),
            fmt(lim["grid_two_arc_min_L"]),
            f"{fmt(lim['cc_path_v_thr_L'])} / {fmt(lim['cc_path_v_ini_L'])}",
        ]
        for s in SELECTORS:
            parts = []
            for kind in ("any", "continuous", "v_ini"):
                v = fmt(lim[f"{s}_{kind}_L"])
                if lim[f"{s}_{kind}_holes"]:
                    v += f" ({lim[f'{s}_{kind}_holes']} holes)"
                parts.append(v)
            cells.append(" / ".join(parts))
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def attainable_lines(rows: list[dict[str, Any]], limits: list[dict[str, Any]]) -> list[str]:
    """The outcome shares of :func:`attainable_shares` beside the planner's own."""
    planner = SELECTORS[0]
    own = {s["vehicle"]: s for s in outcome_shares(rows, planner)}
    lines = [
        "**What the CC path's limits allow.** A planner whose continuous plans reached the "
        "clothoid path's limits in every street (continuous at v_ini from the CC limit at v_ini, "
        "a β-spline from the limit at v_thr) would have these shares of the one-shot-feasible "
        f"sweep scenes, against the {planner} planner's own:",
        "",
        "| preset | continuous at the CC limits | planner | stop-and-steer at the CC limits "
        "| planner |",
        "|---|---|---|---|---|",
    ]
    for s in attainable_shares(rows, limits, planner):
        mine = own[s["vehicle"]]
        lines.append(
            f"| {s['vehicle']} | {s['continuous']:.0%} | {mine['continuous']:.0%} "
            f"| {s['discontinuous']:.0%} | {mine['discontinuous']:.0%} |"
        )
    return lines


def disagreement_lines(counts: dict[str, Any]) -> list[str]:
    g = counts["grid"]
    lines = [
        "| planner | scenes | closed-form designs | two-arc rejected by the exact check "
        "| scenes with one | scenes with all rejected | splines rejected (curvature / collision) "
        "| scenes with one |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for s, c in counts["by_selector"].items():
        lines.append(
            f"| {s} | {c['scenes']} | {c['designs']} | {c['designs_exact_rejects']} "
            f"| {c['scenes_with_design_rejected']} | {c['scenes_all_designs_rejected']} "
            f"| {c['spline_rejections']} ({c['spline_rejections_curvature']} / "
            f"{c['spline_rejections_collision']}) | {c['scenes_with_spline_rejection']} |"
        )
    lines += [
        "",
        f"Reverse disagreement: the closed forms reject every R1 on the ladder in "
        f"{g['closed_reject_all']} of {g['scenes']} scenes; in "
        f"**{g['closed_reject_all_but_exact_ok']}** of them some two-arc manoeuvre on the grid "
        f"passes the exact check.",
        "",
        f"On the grid (R1 ∈ [Rmin, 2.5 Rmin], {len(GRID_R1)} values, × {GRID_LP} Lp values with "
        f"R2 ∈ [Rmin, {GRID_R2_MAX:g} Rmin]; {g['grid_total']} two-arc manoeuvres over all "
        f"scenes): the closed forms accept {g['grid_closed_ok']}, the exact check accepts "
        f"{g['grid_exact_ok']}; accepted by the closed forms but colliding: "
        f"**{g['grid_closed_ok_exact_fails']}**; rejected by the closed forms but collision-free: "
        f"**{g['grid_closed_fails_exact_ok']}**.",
    ]
    return lines


def csv_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The sweep rows as ``sweep.csv`` holds them (the figure's ``speed_ratio`` left out)."""
    return [{k: v for k, v in r.items() if k != "speed_ratio"} for r in rows]


def markdown_files(
    rows: list[dict[str, Any]],
    limits: list[dict[str, Any]],
    gap_rows: list[dict[str, Any]],
    command: str,
) -> dict[str, str]:
    """``{"sweep.md": ..., "findings.md": ...}``: the reports of a sweep made by ``command``."""
    if not rows:
        raise ValueError("the sweep has no rows: nothing to report")
    street_gaps = sorted({r["street_gap_W"] for r in rows})
    slots = sorted({r["slot_L"] for r in rows})
    step = slots[1] - slots[0] if len(slots) > 1 else 0.0
    counts = disagreement_counts(rows)
    n_scenes = len(rows) // len(SELECTORS)
    header = [
        "# Planner sweep: feasibility and outcome over slot length and street width",
        "",
        f"Generated by `{command}`. Slot lengths {slots[0]:g}–{slots[-1]:g} L in steps of "
        f"{step:.3g} L, street gaps {', '.join(f'{g:g}' for g in street_gaps)} W between the ego "
        f"on its driving line and the far side (every other parameter at the contract's "
        f"default), β-splines {' and '.join(SELECTORS)} (fuzzy selector, one shot): "
        f"{n_scenes} scenes, {len(rows)} plans. "
        "Lengths in vehicle lengths L.",
        "",
    ]
    limit_lines = [
        "## One-shot limits (shortest slot, × L)",
        "",
        "Eq. 7 minimum: shortest slot with R1max ≥ Rmin. Closed forms admit: shortest slot where "
        "some R1 on the planner's ladder meets eq. 4–6. Exact two-arc (grid): shortest slot "
        "where some two-arc manoeuvre of the grid passes the exact check. Planner limits: "
        "shortest slot with a feasible plan (any outcome), with a β-spline (continuous or reduced "
        "speed) and with a β-spline at v_ini; refined by bisection to 1 mm inside the sweep's "
        "bracket. *Holes*: longer slots of the sweep where that outcome is missing again.",
        "",
        *limits_table(limits),
        "",
        *attainable_lines(rows, limits),
        "",
    ]
    disagreement = [
        "## Closed forms against the exact check",
        "",
        "Per planner: designs the closed forms accept (R1 on the ladder, Lp from the selector) "
        "whose two-arc path the exact footprint check rejects, and the β-splines the planner "
        "rejected (its curvature check, or a collision).",
        "",
        *disagreement_lines(counts),
        "",
        *gap_study_lines(gap_rows),
        "",
    ]
    runs = ["## Outcomes along the slot axis (× L)", ""]
    runs += ["| preset | street gap | planner | outcomes |", "|---|---|---|---|"]
    for name in PRESETS:
        for gap in street_gaps:
            for s in SELECTORS:
                mine = [
                    r
                    for r in rows
                    if r["vehicle"] == name and r["street_gap_W"] == gap and r["planner"] == s
                ]
                runs.append(f"| {name} | {gap:g} W | {s} | {outcome_runs(mine)} |")
    runs.append("")
    figure = ["![sweep](sweep.png)", ""]
    findings = ["# Planner findings (slot-length sweep)", "", *header[2:], *limit_lines]
    exact = exact_bound_lines(rows)
    return {
        "sweep.md": "\n".join(header + exact + limit_lines + disagreement + runs + figure),
        "findings.md": "\n".join(findings + exact + disagreement),
    }


def exact_bound_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Outcome shares of the one-shot-feasible scenes by the exact bound, and the seed's
    section 3.8 labels against it."""
    lines = [
        "## Outcomes by the exact steering-rate bound",
        "",
        "Shares of the one-shot-feasible sweep scenes (all street gaps). *Continuous*: a β-spline "
        "driven at v_ini within φ̇ = v·l·|dκ/ds| / (1 + (lκ)²) ≤ φ̇max everywhere; *reduced*: "
        "within it only below v_ini (above v_thr); *stop-and-steer*: the two-arc manoeuvre. "
        "*Rate-feasible*: β-spline plans whose largest needed ratio φ̇ / φ̇max at the planned speed "
        "is ≤ 1.",
        "",
        "| planner | preset | one-shot feasible | continuous | reduced | stop-and-steer "
        "| rate-feasible | largest ratio |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for planner in SELECTORS:
        for s in outcome_shares(rows, planner):
            lines.append(
                f"| {planner} | {s['vehicle']} | {s['feasible']} | {s['continuous']:.0%} "
                f"| {s['reduced_speed']:.0%} | {s['discontinuous']:.0%} "
                f"| {s['rate_feasible']:.0%} | {fmt(s['max_rate_ratio'])} |"
            )
    lines += [
        "",
        "**The seed's δ bounds against the exact bound.** Section 3.8's label of the seed's "
        "preferred design (δ5–δ7 with k1 = 6.6, k2 = 3.2, k3 = 6.6; rows) against the outcome "
        "the planner reaches with the exact bound (columns), feasible scenes:",
        "",
    ]
    outcomes = ("continuous", "reduced_speed", "discontinuous")
    for planner in SELECTORS:
        table = seed_against_exact(rows, planner)
        lines += [
            f"| {planner}: seed says ↓ / exact → | " + " | ".join(outcomes) + " |",
            "|---|" + "---|" * len(outcomes),
        ]
        for seed in outcomes:
            cells = " | ".join(str(table[(seed, o)]) for o in outcomes)
            lines.append(f"| {seed} | {cells} |")
        lines.append("")
    return lines
