"""The planner sweep (park_env.analysis.planner_sweep) and its tables, on a few slots of one
preset (the full sweep is ``scripts/planner_sweep.py``)."""

from __future__ import annotations

import math
import re
from typing import Any

import pytest

from park_env.analysis import planner_sweep as ps
from park_env.analysis.planner_sweep_report import (
    attainable_shares,
    csv_rows,
    markdown_files,
    outcome_runs,
)
from park_env.core.vehicle import vehicle_preset

SLOTS = [1.9, 2.0, 2.1]  # × L: the car's one-shot limits lie below, so every slot parks


@pytest.fixture(scope="module")
def car_sweep() -> tuple[list[dict[str, Any]], dict[str, Any]]:
    vehicle = vehicle_preset("car")
    rows = ps.sweep_street(vehicle, 1.0, SLOTS)
    return rows, ps.limits_for(vehicle, 1.0, rows)


def test_slot_factors_span_the_range() -> None:
    factors = ps.slot_factors(0.02)
    assert factors[0] == ps.SLOT_RANGE[0] and factors[-1] == ps.SLOT_RANGE[1]
    assert len(factors) == 71
    assert ps.slot_factors(0.7) == [1.1, 1.8, 2.5]


@pytest.mark.parametrize("step", [0.0, -0.1, math.nan, math.inf])
def test_a_bad_slot_step_is_an_error_naming_it(step: float) -> None:
    with pytest.raises(ValueError, match=re.escape(f"got {step!r}")):
        ps.slot_factors(step)


def test_a_bad_street_gap_is_an_error_naming_it() -> None:
    with pytest.raises(ValueError, match=re.escape("got -0.5")):
        ps.sweep_street(vehicle_preset("car"), -0.5, SLOTS)


def test_bisection_stops_within_the_tolerance_on_the_holding_side() -> None:
    found = ps.bisect_slot(lambda slot: slot >= 7.25, 5.0, 9.0)
    assert 7.25 <= found <= 7.25 + ps.BISECTION_TOLERANCE


def test_first_slot_counts_the_holes_above_the_limit() -> None:
    ok = [False, True, False, True]
    rows = [{"slot_L": 1.0 + 0.1 * k, "slot_length": 4.0 + k, "ok": o} for k, o in enumerate(ok)]
    slot, holes = ps.first_slot(rows, lambda r: r["ok"], lambda slot: slot >= 4.5)
    assert 4.5 <= slot <= 4.5 + ps.BISECTION_TOLERANCE
    assert holes == 1
    assert ps.first_slot(rows, lambda r: False, lambda slot: False) == (None, 0)


def test_a_sweep_row_per_slot_and_selector(car_sweep) -> None:
    rows, _ = car_sweep
    assert [(r["slot_L"], r["planner"]) for r in rows] == [
        (s, p) for s in SLOTS for p in ps.SELECTORS
    ]
    for r in rows:
        assert r["feasible"] and r["outcome"] != "infeasible"
        assert r["grid_total"] == len(ps.GRID_R1) * ps.GRID_LP
        # The grid's two verdicts differ exactly by the two disagreement counts.
        exact_from_closed = (
            r["grid_closed_ok"] - r["grid_closed_ok_exact_fails"] + r["grid_closed_fails_exact_ok"]
        )
        assert exact_from_closed == r["grid_exact_ok"]
        assert r["designs_exact_rejects"] <= r["closed_form_designs"]


def test_the_limits_are_ordered(car_sweep) -> None:
    _, limits = car_sweep
    geometric = limits["geometric_min_L"]
    assert geometric == pytest.approx(limits["geometric_min_m"] / vehicle_preset("car").length)
    # No design below the eq. 7 minimum; the sweep starts above the car's limits.
    assert geometric <= limits["closed_form_min_L"] == pytest.approx(SLOTS[0])
    assert limits["cc_path_v_thr_L"] <= limits["cc_path_v_ini_L"]
    for s in ps.SELECTORS:
        assert limits[f"{s}_any_L"] == pytest.approx(SLOTS[0])


def gap_rows() -> list[dict[str, Any]]:
    """Gap-study rows of every preset (made up: the tables only format them)."""
    return [
        {
            "vehicle": name,
            "kerb_gap_W": kerb,
            "goal_rear_gap_L": rear,
            "scenes": len(ps.GAP_STUDY_SLOTS),
            "closed_form_designs": 10,
            "designs_exact_rejects": 3,
            "feasible": 11,
            "continuous": 9,
        }
        for name in ps.PRESETS
        for kerb in ps.GAP_STUDY_KERB
        for rear in ps.GAP_STUDY_REAR
    ]


def test_the_reports_hold_every_table(car_sweep) -> None:
    rows, limits = car_sweep
    files = markdown_files(rows, [limits], gap_rows(), "python scripts/planner_sweep.py")
    assert set(files) == {"sweep.md", "findings.md"}
    sweep, findings = files["sweep.md"], files["findings.md"]
    for heading in (
        "## Outcomes by the exact steering-rate bound",
        "## One-shot limits (shortest slot, × L)",
        "## Closed forms against the exact check",
        "## Kerb and rear gaps: what the closed forms do not model",
    ):
        assert heading in sweep and heading in findings
    assert "## Outcomes along the slot axis (× L)" in sweep
    assert "Slot lengths 1.9–2.1 L in steps of 0.1 L" in sweep
    assert "| car | 0.01 W | 3/10; 11 (9) |" in sweep
    assert "![sweep](sweep.png)" in sweep and "sweep.png" not in findings


def test_an_empty_sweep_is_an_error() -> None:
    with pytest.raises(ValueError, match="no rows"):
        markdown_files([], [], [], "python scripts/planner_sweep.py")


def test_the_csv_rows_leave_out_the_speed_ratio(car_sweep) -> None:
    rows, _ = car_sweep
    assert all("speed_ratio" not in r and r.keys() < rows[0].keys() for r in csv_rows(rows))


def test_outcome_runs_along_the_slot_axis() -> None:
    outcomes = ["infeasible", "discontinuous", "continuous", "continuous", "reduced_speed"]
    rows = [{"slot_L": 1.2 + 0.1 * k, "outcome": o} for k, o in enumerate(outcomes)]
    assert outcome_runs(rows) == "none 1.20, disc 1.30, cont 1.40–1.50, reduced 1.60"


def test_the_shares_the_cc_limits_allow_count_slots_from_each_limit() -> None:
    # Four feasible car slots on one street; CC limits 1.5 L at v_thr, 1.7 L at v_ini.
    rows = [
        {
            "vehicle": "car",
            "planner": "clothoid",
            "feasible": True,
            "street_gap_W": 1.0,
            "slot_L": x,
        }
        for x in (1.4, 1.6, 1.7, 2.0)
    ] + [
        {
            "vehicle": "car",
            "planner": "clothoid",
            "feasible": False,
            "street_gap_W": 1.0,
            "slot_L": 1.2,
        }
    ]
    limits = [
        {"vehicle": "car", "street_gap_W": 1.0, "cc_path_v_thr_L": 1.5, "cc_path_v_ini_L": 1.7}
    ]
    car = next(s for s in attainable_shares(rows, limits, "clothoid") if s["vehicle"] == "car")
    assert car == {"vehicle": "car", "feasible": 4, "continuous": 0.5, "discontinuous": 0.25}
