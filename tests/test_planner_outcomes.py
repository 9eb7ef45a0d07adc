"""The planner's outcomes on the named scenes (park_env.analysis.planner_outcomes) and their
table (the figures and the file are ``scripts/planner_outcomes.py``'s)."""

from __future__ import annotations

import dataclasses

from park_env.analysis import planner_outcomes as po
from park_env.core.delta import Outcome
from park_env.task.named_scenes import NAMED_SCENES

ONE = {"romeo4r_discontinuous": NAMED_SCENES["romeo4r_discontinuous"]}


def test_every_scene_is_planned_with_both_constructions() -> None:
    outcomes = po.plan_outcomes(ONE)
    assert [(n.name, s) for n, s, _ in outcomes] == [
        ("romeo4r_discontinuous", "clothoid"),
        ("romeo4r_discontinuous", "arcs"),
    ]
    assert [o[1] for o in po.drawn(outcomes)] == ["clothoid"]
    assert po.mismatches(outcomes) == []


def test_a_scene_off_its_outcome_is_a_mismatch() -> None:
    named = ONE["romeo4r_discontinuous"]
    other = next(o for o in Outcome if o is not named.outcome)
    wrong = dataclasses.replace(named, outcome=other)
    assert po.mismatches(po.plan_outcomes({wrong.name: wrong})) == [
        f"{wrong.name} (clothoid): {named.outcome} ≠ {other}"
    ]


def test_the_table_has_a_line_per_plan_and_lists_the_figures() -> None:
    outcomes = po.plan_outcomes(ONE)
    text = po.markdown(outcomes)
    lines = text.splitlines()
    assert lines[: len(po.HEADER)] == po.HEADER
    rows = [line for line in lines if line.startswith("| `romeo4r_discontinuous`")]
    assert rows == [po.table_row(*o) for o in outcomes]
    assert "| clothoid | discontinuous |" in rows[0]
    assert (
        f"- `outcome_romeo4r_discontinuous.png`: {ONE['romeo4r_discontinuous'].description}" in text
    )
    assert text.endswith("\n")


def test_fmt_marks_a_missing_value() -> None:
    assert po.fmt(None) == "—" and po.fmt(1.23456) == "1.235" and po.fmt(2.0, 1) == "2.0"


def test_the_table_format_marks_missing_values_and_keeps_other_cells():
    import numpy as np

    from park_env.analysis.text import fmt

    assert [fmt(None), fmt(""), fmt(float("nan")), fmt(np.float32(0.5), 2)] == [
        "—",
        "—",
        "—",
        "0.50",
    ]
    assert fmt(3) == "3" and fmt("continuous") == "continuous"
