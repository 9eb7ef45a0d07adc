"""The ladder's levels measured (agents.ladder_difficulty) on one or two levels and episodes
(the whole report is ``scripts/ladder_difficulty.py``)."""

from __future__ import annotations

import math

import pytest

from agents import ladder_difficulty as ld


def test_the_expert_has_no_gear_change_left_near_the_goal_and_one_from_the_start() -> None:
    assert ld.gear_changes_left("near_goal", 2) == 0.0
    assert ld.gear_changes_left("start", 2) == 1.0


def test_a_level_line_has_the_expert_and_the_random_policy() -> None:
    (line,) = ld.level_lines(1, ("near_goal",))
    cells = line.strip("|").split(" | ")
    assert cells[0].strip() == "`near_goal`" and cells[2] == "200" and cells[3] == "0.00"
    assert cells[-2] == "1.00"  # the expert parks
    assert line.count(" | ") == ld.header_lines(1)[-2].count(" | ")


def test_the_header_names_the_episodes() -> None:
    assert "`python scripts/ladder_difficulty.py --episodes 3`" in ld.header_lines(3)[2]
    assert "`eval_seed(0…2)`" in ld.header_lines(3)[2]


def test_the_stop_chance_is_a_gaussian_probability() -> None:
    assert ld.stop_chance(0.1, math.log(0.1)) == pytest.approx(0.6827, abs=1e-4)
    assert ld.stop_chance(0.05, -3.0) > ld.stop_chance(0.05, -0.5)


def test_the_tolerance_section_has_a_line_per_policy() -> None:
    lines = ld.tolerance_lines()
    assert lines[1] == "## The tolerance and the steering-rate action"
    assert sum(line.startswith("  * a Gaussian policy") for line in lines) == len(ld.LOG_STDS)
    assert lines[-1] == ""
