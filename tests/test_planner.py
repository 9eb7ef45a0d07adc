"""Properties of every plan: verified, admissible, exact at the ends, outcome as bounds imply."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from park_env.core.delta import Outcome, choose_delta_and_speed, max_speed_for_delta
from park_env.core.path import MAX_SAMPLE_SPACING
from park_env.core.planner import PlannerConfig, plan_parking
from park_env.core.scene import SceneParams, build_scene
from park_env.core.vehicle import PRESETS


@st.composite
def scenes(draw):
    v = PRESETS[draw(st.sampled_from(sorted(PRESETS)))]
    lane_gap = draw(st.floats(0.2, 1.0)) * v.width
    lateral_offset = v.width + lane_gap
    street_gap = draw(st.floats(0.5, 2.0)) * v.width
    params = SceneParams(
        slot_length=draw(st.floats(1.1, 2.6)) * v.length,
        lateral_offset=lateral_offset,
        street_width=lateral_offset + v.width / 2 + street_gap,
        start_x=draw(st.floats(-0.5, 2.5)) * v.length,
    )
    try:
        return build_scene(v, params)
    except ValueError:
        assume(False)


def check_plan(plan):
    scene, v = plan.scene, plan.scene.vehicle
    if not plan.feasible:
        assert plan.path is None and plan.reason
        return
    p = plan.path
    assert not scene.path_collides(p.poses)
    assert np.max(np.abs(p.curvature)) <= v.max_curvature + 1e-9
    assert np.max(np.diff(p.s)) <= MAX_SAMPLE_SPACING + 1e-12
    assert (p.x[0], p.y[0], p.heading[0]) == pytest.approx(scene.start_pose, abs=1e-9)
    assert math.hypot(p.x[-1], p.y[-1]) <= 0.01
    assert abs(p.heading[-1]) <= math.radians(0.5)
    # Heading and curvature agree: dθ/ds = direction · ρ.
    ds = np.diff(p.s)
    moving = ds > 0
    dtheta = np.diff(p.heading)[moving]
    predicted = (p.direction[1:] * 0.5 * (p.curvature[1:] + p.curvature[:-1]) * ds)[moving]
    assert np.max(np.abs(dtheta - predicted)) <= 1e-4 + 0.02 * np.max(np.abs(dtheta))
    stops = np.flatnonzero(~moving)
    if plan.continuous:
        # Continuous along each constant-direction piece: no jump at one place, and a bounded
        # slope (|dκ/ds| of a spline is of order κ over its vertex spacing, seed eq. 20).
        same_dir = p.direction[1:] == p.direction[:-1]
        jumps = np.abs(np.diff(p.curvature))[same_dir]
        edges = np.hypot(*np.diff(plan.vertices, axis=0).T)
        slope_bound = 10 * v.max_curvature / np.min(edges)
        assert np.all(jumps <= 1e-9 + slope_bound * ds[same_dir])
        for i in stops:  # the only stop is the gear change, at zero curvature
            assert p.curvature[i] == pytest.approx(0, abs=1e-9)
            assert p.curvature[i + 1] == pytest.approx(0, abs=1e-9)
            assert p.direction[i] != p.direction[i + 1]
    choice = choose_delta_and_speed(scene, plan.manoeuvre)
    b = plan.bounds
    if plan.outcome is Outcome.CONTINUOUS:
        assert choice.outcome is Outcome.CONTINUOUS
        assert b.delta_vel <= plan.delta <= b.delta_col and plan.speed == v.cruise_speed
    elif plan.outcome is Outcome.REDUCED_SPEED:
        assert choice.outcome is Outcome.REDUCED_SPEED
        assert plan.delta == b.delta_col < b.delta_vel
        vmax = max_speed_for_delta(plan.manoeuvre, b.delta_col, v.wheelbase, v.max_steer_rate)
        assert plan.speed == pytest.approx(vmax) and v.min_speed < plan.speed < v.cruise_speed
    else:
        assert plan.delta is None
        fell_back = any("spline" in r for r in plan.exact_rejections)
        assert choice.outcome is Outcome.DISCONTINUOUS or fell_back


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(scenes(), st.sampled_from(["fuzzy", "clearance"]))
def test_every_plan_is_verified_and_admissible(scene, selector):
    check_plan(plan_parking(scene, PlannerConfig(selector=selector)))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_default_scene_parks_continuously_and_deterministically(name):
    scene = build_scene(PRESETS[name])
    plan = plan_parking(scene)
    assert plan.feasible and plan.continuous
    check_plan(plan)
    again = plan_parking(scene)
    np.testing.assert_array_equal(plan.path.poses, again.path.poses)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_too_short_a_slot_is_infeasible_with_a_reason(name):
    v = PRESETS[name]
    plan = plan_parking(build_scene(v, SceneParams(slot_length=0.9 * v.length)))
    assert not plan.feasible and "slot_length" in plan.reason
    plan = plan_parking(build_scene(v, SceneParams(slot_length=1.1 * v.length)))
    assert not plan.feasible and plan.path is None


def test_narrow_street_is_infeasible_not_colliding():
    v = PRESETS["car"]
    scene = build_scene(v, SceneParams(lateral_offset=2.7, street_width=2.7 + v.width / 2 + 0.05))
    plan = plan_parking(scene)
    assert not plan.feasible and plan.reason


def test_discontinuous_plan_stops_where_curvature_jumps():
    v = PRESETS["romeo-4r"]
    plan = plan_parking(build_scene(v, SceneParams(slot_length=1.8 * v.length)))
    assert plan.outcome is Outcome.DISCONTINUOUS
    check_plan(plan)
    assert len(plan.stop_points) == 2  # gear change at P2, stop-and-steer at P1


def test_bad_planner_options():
    with pytest.raises(ValueError, match="nope"):
        PlannerConfig(selector="nope")
    with pytest.raises(ValueError, match="r1_ladder"):
        PlannerConfig(r1_ladder=(0.5,))
