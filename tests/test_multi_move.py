"""Multi-move plans: every feasible plan meets the contract, re-checked from the path alone."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from park_env.core import multi_move
from park_env.core.multi_move import (
    MAX_PATH_SAMPLES,
    SEARCH_STAGES,
    MultiMovePlan,
    plan_multi_move,
)
from park_env.core.path import MAX_SAMPLE_SPACING
from park_env.core.scene import Scene, SceneParams, build_scene, default_scene_params
from park_env.core.vehicle import PRESETS, VehicleParams


def scene_for(
    vehicle: VehicleParams, slot_l: float, street_w: float = 1.7, **extra: float
) -> Scene:
    """Slot ``slot_l`` × L on a street Δy + ``street_w`` × W wide."""
    dy = default_scene_params(vehicle)["lateral_offset"]
    return build_scene(
        vehicle,
        SceneParams(
            slot_length=slot_l * vehicle.length,
            street_width=dy + street_w * vehicle.width,
            **extra,
        ),
    )


def assert_meets_contract(plan: MultiMovePlan) -> None:
    """The checks of the plan-file contract, computed here from the samples alone."""
    scene, path, v = plan.scene, plan.path, plan.scene.vehicle
    assert path is not None and plan.speed is not None and plan.max_rate_ratio is not None
    assert not np.any(scene.collides(path.poses))
    ds = np.diff(path.s)
    assert np.all(ds >= 0) and ds.max() <= MAX_SAMPLE_SPACING
    assert np.all(np.isin(path.direction, (-1.0, 1.0)))
    assert np.max(np.abs(path.curvature)) <= v.max_curvature + 1e-9
    turns = np.flatnonzero(np.diff(path.direction) != 0)
    assert np.all(ds[turns] == 0)  # two samples at one place at each stop
    assert np.all(np.abs(path.curvature[turns]) <= 1e-9)
    assert np.all(np.abs(path.curvature[turns + 1]) <= 1e-9)
    # Within a move the curvature is continuous: its jumps are bounded by σ · spacing.
    moving = ds > 0
    slope = np.abs(np.diff(path.curvature))[moving] / ds[moving]
    k = np.minimum(np.abs(path.curvature[:-1]), np.abs(path.curvature[1:]))[moving]
    rate = plan.speed * v.wheelbase * slope / (1 + (v.wheelbase * k) ** 2)
    assert rate.max() / v.max_steer_rate <= 1.0 + 1e-9
    assert rate.max() / v.max_steer_rate == pytest.approx(plan.max_rate_ratio, rel=1e-9)
    assert plan.moves == len(turns) + 1
    start = (path.x[0], path.y[0], path.heading[0])
    end = (path.x[-1], path.y[-1], path.heading[-1])
    assert start == pytest.approx(scene.start_pose, abs=1e-9)
    assert end == pytest.approx(scene.goal_pose, abs=1e-6)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_parks_below_the_one_shot_limit_in_several_moves(name: str) -> None:
    plan = plan_multi_move(scene_for(PRESETS[name], 1.35))
    assert plan.feasible, plan.reason
    assert plan.moves > 2  # a one-shot plan is two moves: approach and reverse
    assert plan.speed == PRESETS[name].min_speed
    assert_meets_contract(plan)


@pytest.mark.parametrize(("name", "slot_l"), [("romeo-3r", 1.18), ("car", 1.18), ("romeo-4r", 1.2)])
def test_short_slots_are_parked_with_shuffles_steered_at_their_stops(name: str, slot_l: float):
    # Below the reach of CC moves (about 1.25 L) the shuffles steer at a standstill at their
    # stops; the curvature is still zero at every direction change.
    plan = plan_multi_move(scene_for(PRESETS[name], slot_l))
    assert plan.feasible, plan.reason
    assert plan.stop_steers > 0 and not plan.continuous
    assert_meets_contract(plan)
    cc_only = plan_multi_move(scene_for(PRESETS[name], slot_l), stages=SEARCH_STAGES[:1])
    assert not cc_only.feasible


def test_cc_moves_come_first_where_they_park():
    plan = plan_multi_move(scene_for(PRESETS["car"], 1.35))
    assert plan.feasible and plan.continuous and plan.stop_steers == 0


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_replans_from_a_pose_after_a_poor_first_move(name: str) -> None:
    v = PRESETS[name]
    dy = default_scene_params(v)["lateral_offset"]
    # Rear already over the slot's line, nose towards the street, below the driving line.
    scene = scene_for(v, 1.6, start_x=0.3 * v.length, start_y=0.6 * dy, start_heading=0.35)
    plan = plan_multi_move(scene)
    assert plan.feasible, plan.reason
    assert_meets_contract(plan)


@settings(
    max_examples=20,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    name=st.sampled_from(sorted(PRESETS)),
    slot_l=st.floats(1.15, 2.2),
    street_w=st.floats(1.7, 3.0),
    rear_share=st.floats(0.0, 1.0),
    start=st.tuples(st.floats(-1.0, 1.5), st.floats(-0.6, 0.6), st.floats(-0.5, 0.5)),
    speed_share=st.floats(0.0, 1.0),
)
def test_every_feasible_plan_meets_the_contract(
    name: str,
    slot_l: float,
    street_w: float,
    rear_share: float,
    start: tuple[float, float, float],
    speed_share: float,
) -> None:
    v = PRESETS[name]
    dy = default_scene_params(v)["lateral_offset"]
    free = (slot_l - 1) * v.length
    try:
        scene = scene_for(
            v,
            slot_l,
            street_w,
            goal_rear_gap=rear_share * free,
            start_x=start[0] * v.length,
            start_y=dy + start[1] * v.width,
            start_heading=start[2],
        )
    except ValueError:
        return  # the start pose overlaps an obstacle: not a valid scene
    speed = v.min_speed + speed_share * (v.cruise_speed - v.min_speed)
    plan = plan_multi_move(scene, speed)
    if plan.feasible:
        assert_meets_contract(plan)
        assert plan.speed == speed
    else:
        assert plan.reason and plan.path is None


def test_a_start_far_away_is_refused_without_a_huge_path() -> None:
    v = PRESETS["romeo-4r"]
    plan = plan_multi_move(build_scene(v, SceneParams(start_x=1e6)))
    assert not plan.feasible and "MAX_PATH_SAMPLES" in plan.reason
    assert MAX_PATH_SAMPLES * 0.019 < 1e6


def test_extreme_but_valid_scenes_get_an_answer() -> None:
    v = PRESETS["romeo-4r"]
    flat = plan_multi_move(build_scene(v, SceneParams(parked_width=1e-4)))
    assert flat.feasible
    assert_meets_contract(flat)
    wide = plan_multi_move(build_scene(v, SceneParams(street_width=1e6, start_y=5e5)))
    assert not wide.feasible and wide.reason
    short = plan_multi_move(build_scene(v, SceneParams(slot_length=2.0)))
    assert not short.feasible and "slot_length" in short.reason


def test_a_bad_speed_is_named() -> None:
    scene = build_scene(PRESETS["car"])
    for bad in (0.0, math.nan, 0.1):
        with pytest.raises(ValueError, match="speed"):
            plan_multi_move(scene, bad)


@pytest.mark.slow
def test_the_car_parks_a_slot_of_1_15_lengths_by_climbing_out():
    # Street Δy + 1.7 W: the shuffles of stages 1–3 stall wedged between the kerb and the car
    # ahead; the climbing stage also lowers the heading to gain lateral room.
    scene = scene_for(PRESETS["car"], 1.15)
    assert not plan_multi_move(scene, stages=SEARCH_STAGES[:3]).feasible
    plan = plan_multi_move(scene)
    assert plan.feasible, plan.reason
    assert plan.moves > 2 and plan.stop_steers > 0
    assert_meets_contract(plan)
    assert multi_move.path_problem(scene, plan.path, plan.speed) is None


@pytest.mark.slow
@pytest.mark.parametrize("name", ["romeo-3r", "romeo-4r"])
def test_a_slot_of_1_15_lengths_gets_a_verified_plan_or_a_reason(name: str) -> None:
    # ROMEO-3R and ROMEO-4R are not parked at 1.15 L yet (docs/planner.md, multi-move limits):
    # the answer is a plan that meets the contract or feasible = False with a reason.
    plan = plan_multi_move(scene_for(PRESETS[name], 1.15))
    if plan.feasible:
        assert_meets_contract(plan)
    else:
        assert "leaves the slot" in plan.reason


def test_stages_before_the_climb_decide_where_they_find_a_plan(monkeypatch) -> None:
    # The climbing stage is only tried where stages 1–3 have no plan: a scene they park is
    # planned without it, byte for byte.
    def fail(*args: object, **kwargs: object) -> None:
        raise AssertionError("climb tried")

    monkeypatch.setattr(multi_move, "climb", fail)
    scene = scene_for(PRESETS["romeo-4r"], 1.3)
    without_climb = plan_multi_move(scene, stages=SEARCH_STAGES[:3])
    plan = plan_multi_move(scene)
    assert plan.feasible and without_climb.path is not None and plan.path is not None
    for f in ("x", "y", "heading", "curvature", "s", "direction"):
        assert np.array_equal(getattr(plan.path, f), getattr(without_climb.path, f))
