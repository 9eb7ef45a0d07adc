"""The multi-move benchmark (park_env.analysis.multi_move_bench) and its table, on a few scenes
(the whole benchmark is ``scripts/bench_multi_move.py``)."""

from __future__ import annotations

import pytest

from park_env.analysis import multi_move_bench as mm
from park_env.analysis.multi_move_bench_report import markdown
from park_env.core.multi_move import plan_multi_move
from park_env.core.vehicle import vehicle_preset


def test_the_scene_has_the_slot_street_and_start_asked_for() -> None:
    v = vehicle_preset("car")
    s = mm.scene(v, 1.3, 1.7)
    assert s.slot_length == pytest.approx(1.3 * v.length)
    moved = mm.scene(v, 1.4, 1.7, mm.OFF_LINE_STARTS[0])
    assert moved.start_heading == mm.OFF_LINE_STARTS[0][2]
    assert moved.start_x == pytest.approx(
        mm.scene(v, 1.4, 1.7).start_x + mm.OFF_LINE_STARTS[0][0] * v.length
    )


def test_sweep_slots_run_from_the_target_to_the_one_shot_limit() -> None:
    slots = mm.sweep_slots("car")
    assert slots[0] == mm.TARGET_SLOT and slots[-1] == pytest.approx(mm.ONE_SHOT_LIMITS["car"])
    assert len(slots) == 7


def test_a_row_records_the_plan_and_its_time() -> None:
    v = vehicle_preset("car")
    plan, t = mm.timed_plan(mm.scene(v, 1.3, 1.7), 1)
    r = mm.row("car", 1.3, 1.7, None, plan, t)
    assert r["start"] == "driving line" and r["feasible"] == plan.feasible
    assert r["time_ms"] == round(1e3 * t, 1) and t > 0
    assert r["moves"] == (plan.moves if plan.feasible else "")


def test_smallest_slot_bisects_to_a_slot_with_a_plan() -> None:
    v = vehicle_preset("car")
    hi = 1.3
    assert plan_multi_move(mm.scene(v, hi, 1.7)).feasible
    slot = mm.smallest_slot(v, 1.7, hi - 0.02, hi)
    assert hi - 0.02 < slot <= hi
    assert plan_multi_move(mm.scene(v, slot, 1.7)).feasible


@pytest.mark.slow
def test_a_preset_bench_and_its_table() -> None:
    bench = mm.run_bench(1, presets=("romeo-3r",))
    slots = mm.sweep_slots("romeo-3r")
    assert len(bench.rows) == len(slots) * len(mm.STREETS)
    assert len(bench.replans) == len(mm.OFF_LINE_STARTS)
    assert set(bench.limits) == set(bench.figure_slots) == set(bench.figure_plans) == {"romeo-3r"}
    assert bench.replan_figure is None  # drawn for romeo-4r only
    limit, _, plan = bench.limits["romeo-3r"]
    assert plan.feasible and limit <= mm.ONE_SHOT_LIMITS["romeo-3r"]
    text = markdown(
        bench.rows, bench.replans, bench.limits, ((1.0,), (2.0,)), 1, bench.figure_slots
    )
    assert text.startswith("# Multi-move plans below the one-shot limit\n")
    assert "load average 1.0 at the start, 2.0 at the end" in text
    assert f"| romeo-3r | {limit:.3f} | {plan.moves} / {plan.stop_steers} |" in text
    assert text.count("| romeo-3r | (") == len(mm.OFF_LINE_STARTS)
    assert len(bench.csv_rows()) == len(bench.rows) + sum("error" not in r for r in bench.replans)
