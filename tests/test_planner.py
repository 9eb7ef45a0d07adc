"""Properties of every plan: verified, admissible, exact at the ends, outcome as bounds imply."""

import math
from dataclasses import fields, replace

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from park_env.core.delta import Outcome, choose_delta_and_speed
from park_env.core.path import MAX_SAMPLE_SPACING
from park_env.core.planner import SPLINE_CLEARANCE, PlannerConfig, plan_parking
from park_env.core.scene import SceneParams, build_scene
from park_env.core.vehicle import PRESETS
from park_env.task.suites import BELOW_LIMIT_MARGIN, SUITES, SceneDistribution, one_shot_limit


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
        kerb_gap=draw(st.floats(0.02, 0.3)) * v.width,
        goal_rear_gap=draw(st.one_of(st.none(), st.floats(0.0, 0.15, exclude_min=True))),
        parked_width=draw(st.floats(0.5, 1.2)) * v.width,
        parked_length=draw(st.floats(0.6, 1.3)) * v.length,
    )
    try:
        return build_scene(v, params)
    except ValueError:
        assume(False)


@st.composite
def off_line_scenes(draw):
    """Scenes whose start is off the driving line: displaced and turned, collision-free."""
    scene = draw(scenes())
    v = scene.vehicle
    params = SceneParams(
        **{
            **scene.to_dict(),
            "start_y": scene.lateral_offset + draw(st.floats(-0.3, 0.3)) * v.width,
            "start_heading": draw(st.floats(-0.4, 0.4)),
        }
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
        if plan.vertices is not None:
            edges = np.hypot(*np.diff(plan.vertices, axis=0).T)
            slope_bound = 10 * v.max_curvature / np.min(edges)
        else:  # CC moves: the clothoids' sharpness, within the rate bound at v_thr
            slope_bound = 1.01 * v.max_steer_rate / (v.wheelbase * v.min_speed)
        assert np.all(jumps <= 1e-9 + slope_bound * ds[same_dir])
        for i in stops:  # the only stop is the gear change, at zero curvature
            assert p.curvature[i] == pytest.approx(0, abs=1e-9)
            assert p.curvature[i + 1] == pytest.approx(0, abs=1e-9)
            assert p.direction[i] != p.direction[i + 1]
    check_speed_and_labels(plan)


def needed_rate_ratio(plan):
    """max φ̇ / φ̇max the sampled path needs at the planned speed, by finite differences over
    moving samples: the mean |dκ/ds| over each ≤ 2 cm step with the larger |κ| of its ends in
    the denominator, so at most the planner's exact value where κ is monotone in the step (the
    ends' mean |κ| overshot it by 0.1 % in a found example)."""
    p, v = plan.path, plan.scene.vehicle
    ds = np.diff(p.s)
    moving = (ds > 0) & (p.direction[1:] == p.direction[:-1])
    slope = np.abs(np.diff(p.curvature))[moving] / ds[moving]
    kappa = np.maximum(np.abs(p.curvature[1:]), np.abs(p.curvature[:-1]))[moving]
    need = plan.speed * v.wheelbase * slope / (1 + (v.wheelbase * kappa) ** 2)
    return float(np.max(need, initial=0.0)) / v.max_steer_rate


def check_speed_and_labels(plan):
    """The outcome follows the exact steering-rate bound; the seed's section 3.8 is reported."""
    scene, v, p = plan.scene, plan.scene.vehicle, plan.path
    assert plan.moves == 1 + len(plan.path.direction_changes())
    seed = choose_delta_and_speed(scene, plan.manoeuvre) if plan.manoeuvre else None
    if plan.outcome is Outcome.MULTI_MOVE:
        assert plan.max_rate_ratio <= 1.0 + 1e-9 and plan.delta is None
        assert needed_rate_ratio(plan) <= 1.0 + 1e-6
        assert v.min_speed <= plan.speed <= v.cruise_speed
        return
    assert plan.seed_outcome is not None and plan.bounds is not None
    if plan.continuous:
        assert plan.max_rate_ratio <= 1.0 + 1e-9
        assert needed_rate_ratio(plan) <= plan.max_rate_ratio * (1 + 1e-3) + 1e-9
        assert plan.delta is not None and plan.delta > 0
    if plan.outcome is Outcome.CONTINUOUS:
        assert plan.speed == v.cruise_speed
    elif plan.outcome is Outcome.REDUCED_SPEED:
        assert v.min_speed < plan.speed < v.cruise_speed
        # Not feasible at v_ini: the ratio scales with the speed.
        assert plan.max_rate_ratio * v.cruise_speed / plan.speed > 1.0
    else:
        assert plan.delta is None and plan.max_rate_ratio == 0.0
        assert plan.speed == v.cruise_speed and seed is not None
    if plan.vertices is not None:  # a β-spline keeps its clearance
        reverse = p.direction < 0
        assert np.min(scene.clearance(p.poses[reverse])) >= SPLINE_CLEARANCE - 1e-9
    if plan.manoeuvre is not None:  # the stop-and-steer manoeuvre is verified too
        assert not scene.path_collides(plan.two_arc_path.poses)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(scenes(), st.sampled_from(["fuzzy", "clearance"]), st.sampled_from(["clothoid", "arcs"]))
def test_every_plan_is_verified_and_admissible(scene, selector, spline):
    check_plan(plan_parking(scene, PlannerConfig(selector=selector, spline=spline)))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(off_line_scenes())
def test_plans_from_any_start_pose(scene):
    plan = plan_parking(scene)
    check_plan(plan)
    if plan.feasible and not scene.starts_on_driving_line:
        assert plan.outcome is Outcome.MULTI_MOVE


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(scenes(), st.floats(1.05, 2.5))
def test_plans_hold_for_any_cruise_speed(scene, speed_factor):
    v = scene.vehicle
    vehicle = v.with_changes(cruise_speed=v.min_speed * speed_factor)
    check_plan(plan_parking(build_scene(vehicle, SceneParams(**scene.to_dict()))))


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
    plan = plan_parking(build_scene(v, SceneParams(slot_length=1.69 * v.length)))
    assert plan.outcome is Outcome.DISCONTINUOUS
    check_plan(plan)
    assert len(plan.stop_points) == 2  # gear change at P2, stop-and-steer at P1


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_seed_spline_is_labelled_by_the_exact_bound(name):
    """The seed's construction on the default scene: section 3.8 calls it continuous at v_ini,
    the exact bound cuts the speed."""
    scene = build_scene(PRESETS[name])
    plan = plan_parking(scene, PlannerConfig(spline="arcs"))
    check_plan(plan)
    assert plan.seed_outcome is Outcome.CONTINUOUS
    assert plan.outcome is Outcome.REDUCED_SPEED


def test_a_delta_too_long_for_the_manoeuvre_is_a_rejection_not_an_error():
    v = PRESETS["romeo-4r"]
    scene = build_scene(
        v,
        SceneParams(slot_length=3, goal_rear_gap=0.09, parked_width=0.24, lateral_offset=0.36),
    )
    for spline in ("clothoid", "arcs"):
        plan = plan_parking(scene, PlannerConfig(spline=spline))
        check_plan(plan)


def test_bad_planner_options():
    with pytest.raises(ValueError, match="nope"):
        PlannerConfig(selector="nope")
    with pytest.raises(ValueError, match="r1_ladder"):
        PlannerConfig(r1_ladder=(0.5,))
    with pytest.raises(ValueError, match="'bezier'"):
        PlannerConfig(spline="bezier")


# -- every scene parameter of every suite --------------------------------------------------------
SUITE_RANGES = tuple(f.name for f in fields(SceneDistribution) if f.name != "slot_base")


@st.composite
def suite_scenes(draw):
    """A scene of any suite for any preset: each of the suite's scene parameters drawn from its
    range (ends included) and built by the suite's own sampler."""
    suite = SUITES[draw(st.sampled_from(sorted(SUITES)))]
    v = PRESETS[draw(st.sampled_from(sorted(PRESETS)))]
    points = {}
    for name in SUITE_RANGES:
        low, high = getattr(suite.scene, name)
        if name == "slot_length" and suite.scene.slot_base == "below_one_shot_limit":
            # the range's top is capped by the preset's one-shot limit (SceneDistribution.sample)
            high = min(high, (one_shot_limit(v) - BELOW_LIMIT_MARGIN * v.length) / v.length)
        x = draw(st.floats(low, high))
        points[name] = (x, x)
    params = replace(suite.scene, **points).sample(np.random.default_rng(0), v)
    return build_scene(v, params)  # a ValueError here: the suite draws an invalid scene


def check_suite_plan(scene, selector, spline, multi_move):
    """Feasible: collision-free, within the curvature and steering-rate bounds (check_plan);
    infeasible: a reason."""
    check_plan(plan_parking(scene, PlannerConfig(selector, spline=spline, multi_move=multi_move)))


PLANNER_OPTIONS = (
    st.sampled_from(["fuzzy", "clearance"]),
    st.sampled_from(["clothoid", "arcs"]),
    st.booleans(),
)


@settings(max_examples=40, deadline=None)
@given(suite_scenes(), *PLANNER_OPTIONS)
def test_plans_over_every_suite_parameter(scene, selector, spline, multi_move):
    check_suite_plan(scene, selector, spline, multi_move)


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(suite_scenes(), *PLANNER_OPTIONS)
def test_plans_over_every_suite_parameter_at_length(scene, selector, spline, multi_move):
    check_suite_plan(scene, selector, spline, multi_move)
