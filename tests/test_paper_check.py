"""The paper check (agents.paper_check, its report and figure) on a small search grid around the
scene the full search finds for Fig. 17(b) (the full run is ``scripts/paper_check.py``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents import paper_check as pc
from agents.paper_check_figure import save_figure
from agents.paper_check_report import report, run_rows
from park_env.core.planner import plan_parking
from park_env.core.scene import DEFAULT_LANE_GAP, DEFAULT_STREET_GAP
from park_env.core.vehicle import vehicle_preset
from park_env.task.named_scenes import NAMED_SCENES

FIG17B = pc.CASES[0]


@pytest.fixture(scope="module")
def fig17b() -> pc.CaseCheck:
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(pc, "SLOTS", np.array([1.52, 1.54]))
        mp.setattr(pc, "LANE_GAPS", np.array([0.45]))
        mp.setattr(pc, "STREET_GAPS", np.array([1.0]))
        mp.setattr(pc, "FINE_HALF_WIDTH", 1)
        return pc.check_case(FIG17B)


def test_the_scene_parameters_of_the_suites() -> None:
    v = vehicle_preset("romeo-3r")
    params = pc.scene_params(v, 1.5, 0.5, 1.0)
    assert params.slot_length == pytest.approx(1.5 * v.length)
    assert params.lateral_offset == pytest.approx(1.5 * v.width)
    assert params.street_width == pytest.approx(1.5 * v.width + v.width / 2 + v.width)


def test_the_default_scene_is_at_distance_zero() -> None:
    assert pc.distance_to_default((2.0, DEFAULT_LANE_GAP, DEFAULT_STREET_GAP)) == 0.0
    assert pc.distance_to_default((2.3, DEFAULT_LANE_GAP, DEFAULT_STREET_GAP)) == pytest.approx(0.3)


def test_another_outcome_is_no_match() -> None:
    plan = plan_parking(NAMED_SCENES["romeo4r_discontinuous"].scene(), pc.SEED_CONFIG)
    assert plan.seed_choice is not None and plan.seed_choice.outcome is not FIG17B.outcome
    assert pc.mismatch(FIG17B, plan) == math.inf


def test_the_search_matches_the_reported_numbers(fig17b: pc.CaseCheck) -> None:
    found = fig17b.found
    assert found.error <= pc.MATCH_TOLERANCE and found.within_tolerance >= 1
    seed = found.plan.seed_choice
    assert seed is not None and seed.outcome is FIG17B.outcome
    assert seed.delta == pytest.approx(FIG17B.delta, rel=pc.MATCH_TOLERANCE)
    assert seed.speed == pytest.approx(FIG17B.speed, rel=pc.MATCH_TOLERANCE)
    # The nearest of the matches to the default scene, among every searched point.
    assert found.searched >= found.with_outcome >= found.within_tolerance


def test_the_expert_and_the_baseline_are_driven(fig17b: pc.CaseCheck) -> None:
    labels = [r.label for r in fig17b.runs]
    assert labels[0].startswith("expert at the plan's")
    assert "expert at the uncut 0.200 m/s" in labels
    assert labels[-1] == "discontinuous baseline"
    assert all(r.log.metrics() == r.metrics for r in fig17b.runs)


def test_the_curvature_demand_is_proportional_to_the_speed() -> None:
    plan = plan_parking(NAMED_SCENES["romeo3r_reduced_speed"].scene())
    demand = pc.curvature_demand(plan, 0.1)
    assert demand > 0
    assert pc.curvature_demand(plan, 0.2) == pytest.approx(2 * demand)


def test_the_report_and_the_figure(fig17b: pc.CaseCheck, tmp_path) -> None:
    text = report([fig17b])
    assert "## Fig. 17(b): romeo-3r" in text
    assert "## Why the numbers differ from the seed's" in text
    assert "| searched match | slot " in text
    assert all(line in text for line in run_rows(fig17b.runs))
    save_figure([fig17b], tmp_path / "paper_check.png")
    assert (tmp_path / "paper_check.png").stat().st_size > 10_000
