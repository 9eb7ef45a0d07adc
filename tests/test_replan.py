"""The closed-loop expert (agents.replan): re-planning from the current pose, its lag estimates,
the direct correction plans, and the logs of re-planned episodes."""

from __future__ import annotations

import math
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

from agents.evaluate import env_overrides, make_agent, run_episode
from agents.expert import ExpertAgent
from agents.logs import agent_plan_problems, read_log, write_log
from agents.replan import LagEstimate, ReplanAgent, ReplanRules, coast_distance, plan_from_pose
from park_env.core.correction import plan_direct
from park_env.core.multi_move import path_problem
from park_env.core.scene import SceneParams, build_scene
from park_env.core.vehicle import vehicle_preset
from park_env.task.suites import sample_episode, started_along_plan, train_seed


def drive(agent, spec, suite="standard"):
    env = gym.make(agent.env_id, config=env_overrides(agent, suite))
    log = run_episode(agent, env, spec, suite, 0, 0)
    env.close()
    return log


def perturbed_episode(preset: str, share: float, offset: tuple[float, float, float]):
    """A standard training episode started stopped on its plan at ``share`` of the path,
    displaced by ``offset`` (m across the path, m along it, rad) from the plan."""
    spec = sample_episode(np.random.default_rng(train_seed(3)), preset, "standard")
    on_path = started_along_plan(spec, share)
    x, y, h = on_path.start_pose
    across, along, turn = offset
    pose = (
        x + along * math.cos(h) - across * math.sin(h),
        y + along * math.sin(h) + across * math.cos(h),
        h + turn,
    )
    assert not spec.scene.collides(np.array(pose))
    return replace(on_path, start_pose=pose)


def test_it_is_a_builtin_agent_with_the_gain_entry():
    agent = make_agent("replan", "car")
    assert isinstance(agent, ReplanAgent) and agent.vehicle == "car"
    assert agent.env_config == {"observe_curvature_gain": True}


def test_bad_rules_are_named():
    with pytest.raises(ValueError, match=r"ReplanRules\.lateral_error"):
        ReplanRules(lateral_error=-1.0)
    with pytest.raises(ValueError, match=r"ReplanRules\.max_replans"):
        ReplanRules(max_replans=True)


@pytest.mark.parametrize(
    ("preset", "share", "across", "turn"),
    [("romeo-3r", 0.85, 0.5, 10.0), ("romeo-4r", 0.75, 0.5, 10.0), ("car", 0.6, -0.3, -6.0)],
)
def test_it_recovers_from_a_start_perturbed_off_its_plan(preset, share, across, turn, tmp_path):
    # Inside the reverse manoeuvre, ``across`` W to the side and ``turn`` degrees off the plan:
    # the plan the open-loop expert keeps tracking no longer parks (it misses or collides); the
    # closed loop stops and re-plans.
    width = vehicle_preset(preset).width
    spec = perturbed_episode(preset, share, (across * width, 0.0, math.radians(turn)))
    expert = drive(ExpertAgent(preset), spec).meta["outcome"]
    agent = ReplanAgent(preset)
    log = drive(agent, spec)
    outcome = log.meta["outcome"]
    assert outcome["success"] and not outcome["collision"]
    assert not expert["success"]
    assert len(agent.plans) >= 2 and agent.plans[0].trigger == "initial"
    # The log holds every plan driven; each re-checks on the rebuilt scene, and the metrics
    # recomputed from the log agree with the env's, as for every other log.
    write_log(tmp_path / "episode.npz", log)
    again = read_log(tmp_path / "episode.npz")
    records = [r for r, _ in again.agent_plan_paths()]
    assert [r["trigger"] for r in records] == [p.trigger for p in agent.plans]
    assert [r["step"] for r in records] == [p.step for p in agent.plans]
    assert agent_plan_problems(again) == [None] * len(records)
    metrics = again.metrics()
    assert bool(metrics["success"]) and not bool(metrics["collision"])


def test_on_the_standard_suite_it_drives_the_experts_episode():
    spec = sample_episode(np.random.default_rng(train_seed(5)), "romeo-4r", "standard")
    expert, agent = drive(ExpertAgent(), spec), ReplanAgent()
    replanned = drive(agent, spec)
    assert [p.trigger for p in agent.plans] == ["initial"]
    # The same path and time; the tracker's wheelbase is the odometry's l / ĝ (ĝ = 1 up to
    # the estimate's round-off here) instead of the model's l.
    assert len(expert) == len(replanned)
    for column in ("x", "y", "heading"):
        assert np.allclose(expert.columns[column], replanned.columns[column], atol=1e-4)
    assert agent.lag_estimates() == (0.0, 0.0)


@pytest.mark.parametrize("seed", [359, 826])
def test_on_disturbed_training_scenes_of_the_car_it_parks_without_touching(seed):
    # Two training scenes where the car's reverse arc passes a centimetre or two from the
    # parked car ahead: with the lags, the front swung into it (826: on the episode's plan,
    # the contact seen too late to brake; 359: after a re-plan driven off with the wheels still
    # turned). The lag-aware clearance trigger stops it earlier, and every re-plan is steered
    # to at rest before the vehicle moves.
    spec = sample_episode(np.random.default_rng(train_seed(seed)), "car", "disturbed")
    agent = ReplanAgent("car")
    log = drive(agent, spec, "disturbed")
    outcome = log.meta["outcome"]
    assert not outcome["collision"] and outcome["success"]
    assert "clearance" in [p.trigger for p in agent.plans]
    speed, steer = log.columns["speed"], log.columns["steer"]
    rest = agent.tracker_params.rest_speed
    for plan in agent.plans[1:]:
        moving = np.flatnonzero(np.abs(speed[plan.step + 1 :]) >= rest)
        first = plan.step + int(moving[0])  # the last logged state at rest
        wheelbase = plan.wheelbase / agent.rules.plan_margin  # the tracker's l / ĝ
        target = math.atan(plan.path.curvature[0] * wheelbase)
        assert abs(steer[first] - target) <= 2 * agent.tracker_params.steer_tolerance


@pytest.mark.parametrize("speed", [0.2, 0.5, 1.0])
def test_coast_distance_is_the_distance_a_lagged_limited_stop_rolls(speed):
    lag, accel, h = 0.2, 2.0, 1e-5
    v, rolled = speed, 0.0
    while v > 1e-7:  # v' = −v / τ, limited to the deceleration ``accel``
        v_next = max(v - h * min(v / lag, accel), 0.0)
        rolled += 0.5 * (v + v_next) * h
        v = v_next
    assert coast_distance(speed, lag, accel) == pytest.approx(rolled, rel=1e-3)


def test_lag_estimate_recovers_a_first_order_time_constant():
    dt, tau = 0.1, 0.25
    estimate = LagEstimate(dt, 1.0)
    assert estimate.time_constant == 0.0  # no signal yet
    y = 0.0
    for command in (1.0, 1.0, 0.5, 0.5, -0.3, -0.3, 0.8):
        after = command + (y - command) * math.exp(-dt / tau)
        estimate.add(command - y, command - after)
        y = after
    assert estimate.time_constant == pytest.approx(tau, rel=1e-9)
    instant = LagEstimate(dt, 1.0)
    instant.add(1.0, 0.0)
    assert instant.time_constant == 0.0


@pytest.mark.parametrize("preset", ["romeo-3r", "romeo-4r", "car"])
@pytest.mark.parametrize(
    "offset",  # (× L, × W, degrees) from the goal pose
    [(0.03, 0.03, 0.0), (-0.02, -0.02, 2.0), (0.05, 0.08, -4.0)],
)
def test_direct_plans_end_at_the_goal_and_pass_the_exact_check(preset, offset):
    vehicle = vehicle_preset(preset)
    pose = (offset[0] * vehicle.length, offset[1] * vehicle.width, math.radians(offset[2]))
    params = SceneParams(
        slot_length=2.2 * vehicle.length, start_x=pose[0], start_y=pose[1], start_heading=pose[2]
    )
    scene = build_scene(vehicle, params)
    plan = plan_direct(scene)
    assert plan.feasible, plan.reason
    assert plan.path is not None and plan.speed == vehicle.min_speed
    assert np.allclose(plan.path.poses[0], pose, atol=1e-9)
    assert path_problem(scene, plan.path, plan.speed) is None  # exact check, start and goal
    assert plan.moves <= 2


def test_a_direct_plan_that_has_no_room_is_infeasible_with_a_reason():
    vehicle = vehicle_preset("car")
    params = SceneParams(
        slot_length=1.8 * vehicle.length,
        start_x=0.1 * vehicle.length,
        start_y=0.3 * vehicle.width,
        start_heading=math.radians(10),
    )
    plan = plan_direct(build_scene(vehicle, params))
    assert not plan.feasible and plan.path is None and "no direct" in plan.reason


def test_from_the_driving_line_a_replan_is_one_shot():
    vehicle = vehicle_preset("romeo-4r")
    scene = build_scene(vehicle)
    found = plan_from_pose(scene, (scene.start_x + 0.5, scene.lateral_offset + 0.01, 0.01), 1.5)
    assert found is not None and found[2] == "one_shot"
    assert found[0].x[0] == pytest.approx(scene.start_x + 0.5)
    assert found[0].y[0] == scene.lateral_offset  # snapped onto the line


def test_a_pose_inside_an_obstacle_has_no_plan():
    scene = build_scene(vehicle_preset("car"))
    assert plan_from_pose(scene, (scene.slot_length, 0.0, 0.0), 2.7) is None
