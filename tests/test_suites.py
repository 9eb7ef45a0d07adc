"""Suites: seeded scene distributions, the one-shot limit, disjoint seed ranges."""

from __future__ import annotations

import math
import random
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.delta import Outcome
from park_env.core.multi_move import path_problem as multi_move_path_problem
from park_env.core.planner import PlannerConfig, plan_parking
from park_env.core.scene import SceneParams, build_scene
from park_env.core.vehicle import PRESETS, vehicle_preset
from park_env.task.suites import (
    BELOW_LIMIT_MARGIN,
    EVAL_SEEDS,
    NARROW_SLOT_LOW,
    ONE_SHOT_TOLERANCE,
    SUITES,
    TRAIN_SEEDS,
    VALIDATION_SEEDS,
    Disturbance,
    DisturbanceDistribution,
    SceneDistribution,
    Suite,
    eval_seed,
    get_suite,
    one_shot_limit,
    sample_episode,
    train_seed,
    validation_seed,
)

PRESET_NAMES = sorted(PRESETS)
SEEDS = st.integers(min_value=0, max_value=2**32 - 1)


def within(value, interval, scale=1.0, base=0.0):
    low, high = interval
    return base + low * scale - 1e-9 <= value <= base + high * scale + 1e-9


# -- seeds -------------------------------------------------------------------------------------
def test_seed_ranges_are_disjoint():
    ranges = [TRAIN_SEEDS, VALIDATION_SEEDS, EVAL_SEEDS]
    for i, a in enumerate(ranges):
        for b in ranges[i + 1 :]:
            assert a.stop <= b.start or b.stop <= a.start
    assert all(r.step == 1 and r.start >= 0 and r.stop <= 2**32 for r in ranges)


@given(st.integers(0, len(TRAIN_SEEDS) - 1), st.integers(0, len(EVAL_SEEDS) - 1))
def test_train_and_eval_seeds_never_meet(i, j):
    assert train_seed(i) != eval_seed(j)
    assert train_seed(i) not in EVAL_SEEDS and train_seed(i) not in VALIDATION_SEEDS
    assert eval_seed(j) not in TRAIN_SEEDS and validation_seed(j) not in EVAL_SEEDS


def test_seed_helpers_reject_bad_indices():
    assert eval_seed(0) == EVAL_SEEDS.start and train_seed(3) == TRAIN_SEEDS.start + 3
    for bad in (-1, len(EVAL_SEEDS), 1.5, True):
        with pytest.raises(ValueError, match="eval seed"):
            eval_seed(bad)


# -- sampling ----------------------------------------------------------------------------------
@pytest.mark.parametrize("suite", sorted(SUITES))
@pytest.mark.parametrize("preset", PRESET_NAMES)
@settings(max_examples=15, deadline=None)
@given(seed=SEEDS)
def test_sampled_episodes_are_valid(suite, preset, seed):
    vehicle = vehicle_preset(preset)
    spec = sample_episode(np.random.default_rng(seed), vehicle, suite)
    scene = spec.scene
    # The scene rebuilds from its parameters alone (build_scene validates and does not raise).
    assert build_scene(vehicle, SceneParams(**scene.to_dict())) == scene
    assert spec.plan.feasible and spec.plan.scene == scene
    assert not scene.collides(np.array(spec.start_pose))
    d = get_suite(suite).scene
    L, W = vehicle.length, vehicle.width
    base = one_shot_limit(vehicle) if d.slot_base == "one_shot_limit" else 0.0
    assert within(scene.slot_length, d.slot_length, L, base)
    assert within(scene.lateral_offset - scene.parked_width, d.lane_gap, W)
    assert within(scene.street_width - scene.lateral_offset - W / 2, d.street_gap, W)
    assert within(scene.start_x + scene.goal_rear_gap, d.start_shift, L)
    assert within(scene.kerb_gap, d.kerb_gap, W)


def test_same_seed_same_episode_and_no_global_randomness():
    # Seed and snapshot the global generators, which sampling must leave untouched.
    np.random.seed(123)  # noqa: NPY002
    random.seed(123)
    np_state, py_state = np.random.get_state(), random.getstate()  # noqa: NPY002
    a = sample_episode(np.random.default_rng(7), "romeo-4r", "disturbed")
    b = sample_episode(np.random.default_rng(7), "romeo-4r", "disturbed")
    c = sample_episode(np.random.default_rng(8), "romeo-4r", "disturbed")
    assert a == b and a.to_dict() == b.to_dict()
    assert a != c
    after = np.random.get_state()  # noqa: NPY002
    assert after[0] == np_state[0] and np.array_equal(after[1], np_state[1])
    assert random.getstate() == py_state


def test_nominal_is_the_contract_default_scene():
    for preset in PRESET_NAMES:
        vehicle = vehicle_preset(preset)
        spec = sample_episode(np.random.default_rng(0), vehicle, "nominal")
        assert spec.scene == build_scene(vehicle)
        assert spec.disturbance == Disturbance() and spec.disturbance.is_nominal
        assert spec.start_pose == spec.scene.start_pose
        assert spec.plant_vehicle is vehicle


def test_disturbed_suite_perturbs_the_plant_and_start():
    vehicle = vehicle_preset("car")
    dist = get_suite("disturbed").disturbance
    rng = np.random.default_rng(1)
    specs = [sample_episode(rng, vehicle, "disturbed") for _ in range(20)]
    for spec in specs:
        d = spec.disturbance
        assert within(d.steer_lag, dist.steer_lag) and within(d.speed_lag, dist.speed_lag)
        assert within(d.wheelbase_scale, dist.wheelbase_scale)
        assert spec.plant_vehicle.wheelbase == pytest.approx(vehicle.wheelbase * d.wheelbase_scale)
        assert spec.plan.scene.vehicle == vehicle  # the planner keeps the preset's model
        assert d.pose_noise_std == pytest.approx(
            (0.02 * vehicle.length, 0.02 * vehicle.width, math.radians(1.0))
        )
    offsets = np.array([np.subtract(s.start_pose, s.scene.start_pose) for s in specs])
    assert np.all(np.std(offsets, axis=0) > 0)
    assert np.all(np.abs(offsets) < 5 * np.array(specs[0].disturbance.pose_noise_std))
    standard = sample_episode(np.random.default_rng(1), vehicle, "standard")
    assert standard.disturbance.is_nominal and standard.start_pose == standard.scene.start_pose


# -- the one-shot limit ------------------------------------------------------------------------
@pytest.mark.parametrize("preset", PRESET_NAMES)
def test_one_shot_limit_brackets_feasibility(preset):
    vehicle = vehicle_preset(preset)
    limit = one_shot_limit(vehicle)
    assert vehicle.length < limit < 4 * vehicle.length
    one_shot = PlannerConfig(multi_move=False)
    at = plan_parking(build_scene(vehicle, SceneParams(slot_length=limit)), one_shot)
    short = build_scene(vehicle, SceneParams(slot_length=limit - ONE_SHOT_TOLERANCE))
    assert at.feasible and not plan_parking(short, one_shot).feasible
    assert plan_parking(short).outcome is Outcome.MULTI_MOVE  # below it: forward and reverse
    assert one_shot_limit(vehicle) == limit  # cached


def test_tight_slots_sit_just_above_the_limit():
    for preset in PRESET_NAMES:
        vehicle = vehicle_preset(preset)
        limit = one_shot_limit(vehicle)
        rng = np.random.default_rng(5)
        for _ in range(10):
            slot = sample_episode(rng, vehicle, "tight").scene.slot_length
            assert limit + 0.01 * vehicle.length <= slot <= limit + 0.05 * vehicle.length


@pytest.mark.parametrize("preset", PRESET_NAMES)
def test_narrow_scenes_are_below_the_one_shot_limit_and_park_in_several_moves(preset):
    vehicle = vehicle_preset(preset)
    L, W = vehicle.length, vehicle.width
    limit = one_shot_limit(vehicle)
    for i in range(6):
        spec = sample_episode(np.random.default_rng(train_seed(i)), vehicle, "narrow")
        scene, plan = spec.scene, spec.plan
        assert NARROW_SLOT_LOW * L <= scene.slot_length <= limit - BELOW_LIMIT_MARGIN * L
        assert scene.street_width >= scene.lateral_offset + 1.7 * W - 1e-9
        assert plan.outcome is Outcome.MULTI_MOVE and plan.moves > 2
        assert not plan_parking(scene, PlannerConfig(multi_move=False)).feasible
        assert plan.path is not None and plan.speed is not None
        assert multi_move_path_problem(scene, plan.path, plan.speed) is None  # exact check
    assert get_suite("narrow").time_limit(vehicle) > get_suite("standard").time_limit(vehicle)


def test_a_slot_range_above_the_limit_is_refused_below_it():
    above = SceneDistribution(slot_length=(2.5, 3.0), slot_base="below_one_shot_limit")
    with pytest.raises(ValueError, match="one-shot limit"):
        above.sample(np.random.default_rng(0), vehicle_preset("car"))
    with pytest.raises(ValueError, match="plan_outcome"):
        Suite("x", "y", plan_outcome="parked")


def test_tight_disturbed_is_tight_with_the_disturbances():
    suite = get_suite("tight_disturbed")
    assert suite.scene == get_suite("tight").scene
    assert suite.disturbance == get_suite("disturbed").disturbance


# -- definitions -------------------------------------------------------------------------------
def test_time_limit_formula():
    v = vehicle_preset("romeo-3r")
    suite = get_suite("standard")
    expected = suite.time_budget * 1.34 / 0.2 + 4 * 0.95 / 0.38
    assert suite.time_limit(v) == pytest.approx(expected)


def test_bad_parameters_raise_naming_them():
    with pytest.raises(ValueError, match="unknown suite"):
        get_suite("hard")
    with pytest.raises(ValueError, match="lane_gap"):
        SceneDistribution(lane_gap=(0.7, 0.3))
    with pytest.raises(ValueError, match="slot_length"):
        SceneDistribution(slot_length=(0.0, 1.5))
    with pytest.raises(ValueError, match="slot_base"):
        SceneDistribution(slot_base="absolute")
    with pytest.raises(ValueError, match="wheelbase_scale"):
        DisturbanceDistribution(wheelbase_scale=(0.0, 1.0))
    with pytest.raises(ValueError, match="pose_noise_std"):
        Disturbance(pose_noise_std=(0.1, -0.1, 0.0))
    with pytest.raises(ValueError, match="steer_lag"):
        Disturbance(steer_lag=-0.1)
    with pytest.raises(ValueError, match="time_budget"):
        Suite("x", "y", time_budget=0)
    with pytest.raises(ValueError, match="rng"):
        sample_episode(0, "car", "standard")


def test_infeasible_suite_reports_it():
    too_short = replace(get_suite("nominal"), scene=SceneDistribution(slot_length=(1.05, 1.05)))
    with pytest.raises(ValueError, match="no scene with a feasible plan"):
        sample_episode(np.random.default_rng(0), "car", too_short)


def test_episode_dicts_hold_the_scenes_and_disturbances_own_dicts():
    rng = np.random.default_rng(12)
    for suite in ("standard", "disturbed"):
        spec = sample_episode(rng, "romeo-4r", suite)
        d = spec.to_dict()
        assert d["scene"] == spec.scene.to_dict()
        assert d["disturbance"] == spec.disturbance.to_dict()
        assert list(d["scene"]) == list(spec.scene.to_dict())  # the same order of keys
