"""Metrics: hand-computed cases, and the accumulator against recomputation from a log."""

from __future__ import annotations

import math

import numpy as np
import pytest

from park_env.core.scene import build_scene
from park_env.core.vehicle import vehicle_preset
from park_env.task.metrics import (
    METRIC_NAMES,
    MetricsAccumulator,
    at_steer_rate_limit,
    distance_to_path,
    goal_reached,
    metrics_from_log,
    step_collisions,
)
from park_env.task.success import SuccessTolerance

VEHICLE = vehicle_preset("romeo-4r")
SCENE = build_scene(VEHICLE)
DT = 0.1


def make_log(x, y, heading, speed, steer, steer_rate=None, dt=DT):
    """A log from per-sample columns (row 0 = initial state)."""
    n = len(x)
    if steer_rate is None:
        steer_rate = np.concatenate([[0.0], np.diff(steer) / dt])
    return {
        "t": np.arange(n) * dt,
        "x": np.asarray(x, float),
        "y": np.asarray(y, float),
        "heading": np.asarray(heading, float),
        "speed": np.asarray(speed, float),
        "steer": np.asarray(steer, float),
        "steer_rate": np.asarray(steer_rate, float),
    }


def drive(pose, steer, speeds, steer_rates, dt=DT, substeps=20, wheelbase=VEHICLE.wheelbase):
    """Integrate the kinematic model: speed ramps linearly over each step to ``speeds[k]``.

    Returns the per-sample columns and, per step, the substep poses (for a fine collision check).
    """
    x, y, h = pose
    v = 0.0
    names = ("x", "y", "heading", "speed", "steer")
    cols = {k: [val] for k, val in zip(names, (x, y, h, v, steer), strict=True)}
    cols["steer_rate"] = [0.0]
    fine = []
    for v_end, rate in zip(speeds, steer_rates, strict=True):
        hsub = dt / substeps
        sub = []
        for j in range(substeps):
            v_mid = v + (v_end - v) * (j + 0.5) / substeps
            steer_next = float(np.clip(steer + rate * hsub, -VEHICLE.max_steer, VEHICLE.max_steer))
            kappa = math.tan(0.5 * (steer + steer_next)) / wheelbase
            ds = v_mid * hsub
            x += ds * math.cos(h + 0.5 * kappa * ds)
            y += ds * math.sin(h + 0.5 * kappa * ds)
            h += kappa * ds
            steer = steer_next
            sub.append((x, y, h))
        applied = (steer - cols["steer"][-1]) / dt
        v = v_end
        for k, val in zip(names, (x, y, h, v, steer), strict=True):
            cols[k].append(val)
        cols["steer_rate"].append(applied)
        fine.append(np.array(sub))
    n = len(cols["x"])
    log = {k: np.array(val) for k, val in cols.items()}
    log["t"] = np.arange(n) * dt
    return log, fine


def accumulate(log, fine, scene=SCENE, track=None):
    """Feed a trajectory to the accumulator as an env would (collisions on substep poses)."""
    acc = MetricsAccumulator(1, VEHICLE.wheelbase, VEHICLE.max_steer_rate)
    pose = np.stack([log["x"], log["y"], log["heading"]], axis=-1)
    acc.reset(0, pose[0], log["speed"][0], log["steer"][0])
    for k in range(1, len(pose)):
        collided = bool(np.any(scene.collides(fine[k - 1])))
        acc.update(
            pose[k][None],
            log["speed"][k],
            log["steer"][k],
            log["steer_rate"][k],
            at_steer_rate_limit(log["steer_rate"][k], VEHICLE.max_steer_rate),
            collided,
            DT,
            None if track is None else track[k],
        )
    return acc.episode_metrics(0)


def assert_same(a, b):
    assert set(a) == set(b) == set(METRIC_NAMES)
    for name in METRIC_NAMES:
        np.testing.assert_allclose(a[name], b[name], rtol=1e-12, atol=1e-12, err_msg=name)


def manoeuvre(reverse_steps: int):
    """Forward, stop, steer at rest, then reverse while steering at the rate limit."""
    r = VEHICLE.max_steer_rate
    speeds = [0.1, 0.2, 0.3] + [0.3] * 20 + [0.2, 0.1, 0.0] + [0.0] * 12
    rates = [0.0] * 12 + [r * 0.5] * 8 + [0.0] * 6 + [-r] * 12
    speeds += [-0.1, -0.2] + [-0.3] * reverse_steps
    rates += [-r] * 2 + [-r] * 10 + [0.0] * (reverse_steps - 10)
    return drive(SCENE.start_pose, 0.0, speeds, rates)


@pytest.mark.parametrize("reverse_steps", [12, 80])
def test_accumulator_and_log_agree(reverse_steps):
    log, fine = manoeuvre(reverse_steps)
    ref = np.stack([log["x"], log["y"] + 0.03 * np.sin(np.arange(len(log["x"])))], axis=-1)
    track = distance_to_path(np.stack([log["x"], log["y"]], axis=-1), ref)
    online = accumulate(log, fine, track=track)
    offline = metrics_from_log(log, SCENE, reference_xy=ref)
    assert_same(online, offline)
    assert online["stops"] == 1
    assert online["dry_steer"] > 0
    assert 0 < online["steer_rate_sat"] < 1
    # The long reverse run swings the car into the parked car behind: both checks see it.
    assert online["collision"] == (reverse_steps == 80)


def test_batched_accumulator_matches_single_episodes():
    runs = [manoeuvre(12), manoeuvre(30), manoeuvre(80)]
    steps = [len(log["x"]) - 1 for log, _ in runs]
    horizon = max(steps)
    acc = MetricsAccumulator(2, VEHICLE.wheelbase, VEHICLE.max_steer_rate)
    # Env 0 runs episode 0 then episode 2; env 1 runs episode 1 (a shorter one ends, a new begins).
    schedule = {0: [0, 2], 1: [1]}
    cursor = {0: 0, 1: 0}
    step_in = {0: 0, 1: 0}
    done: dict[int, dict] = {}

    def start(i):
        log = runs[schedule[i][cursor[i]]][0]
        acc.reset(i, [log["x"][0], log["y"][0], log["heading"][0]], 0.0, log["steer"][0])
        step_in[i] = 0

    start(0)
    start(1)
    for _ in range(horizon * 2):
        pose, speed, steer, rate, coll = [], [], [], [], []
        for i in (0, 1):
            ep = schedule[i][min(cursor[i], len(schedule[i]) - 1)]
            log, fine = runs[ep]
            k = min(step_in[i] + 1, len(log["x"]) - 1)
            pose.append([log["x"][k], log["y"][k], log["heading"][k]])
            speed.append(log["speed"][k])
            steer.append(log["steer"][k])
            rate.append(log["steer_rate"][k])
            coll.append(bool(np.any(SCENE.collides(fine[k - 1]))))
        acc.update(np.array(pose), speed, steer, rate, None, coll, DT)
        for i in (0, 1):
            if cursor[i] >= len(schedule[i]):
                continue
            step_in[i] += 1
            ep = schedule[i][cursor[i]]
            if step_in[i] == steps[ep]:
                done[ep] = acc.episode_metrics(i)
                cursor[i] += 1
                if cursor[i] < len(schedule[i]):
                    start(i)
    assert sorted(done) == [0, 1, 2]
    for ep, (log, _) in enumerate(runs):
        assert_same(done[ep], metrics_from_log(log, SCENE))


def test_stop_and_steer_dry_steer_is_the_steering_turned_at_rest():
    # Forward 3 steps, stop, steer 0 → 0.3 → 0.5 → 0.2 at rest, then reverse.
    speed = [0.0, 0.2, 0.2, 0.2, 0.0, 0.0, 0.0, 0.0, -0.2, -0.2]
    steer = [0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 0.5, 0.2, 0.2, 0.2]
    x = SCENE.start_x + np.array([0, 0.01, 0.03, 0.05, 0.06, 0.06, 0.06, 0.06, 0.05, 0.03])
    y = np.full(10, SCENE.lateral_offset)
    m = metrics_from_log(make_log(x, y, np.zeros(10), speed, steer), SCENE)
    assert m["dry_steer"] == pytest.approx(0.3 + 0.2 + 0.3)
    assert m["stops"] == 1  # the rest before reversing; the start from rest is no stop
    assert m["path_length"] == pytest.approx(0.06 + 0.03)
    assert m["collision"] is False
    assert m["success"] is False
    assert m["time"] == pytest.approx(0.9)  # no success: the episode's duration


def test_final_rest_and_initial_rest_are_not_stops():
    speed = [0.0, 0.0, 0.1, 0.1, 0.0, 0.0]
    x = SCENE.start_x + np.array([0.0, 0.0, 0.005, 0.015, 0.02, 0.02])
    m = metrics_from_log(
        make_log(x, np.full(6, SCENE.lateral_offset), np.zeros(6), speed, np.zeros(6)), SCENE
    )
    assert m["stops"] == 0
    assert m["dry_steer"] == 0.0


def test_gear_change_between_moving_samples_is_a_stop():
    speed = [0.0, 0.1, 0.1, -0.1, -0.1]
    x = SCENE.start_x + np.array([0.0, 0.005, 0.015, 0.015, 0.005])
    m = metrics_from_log(
        make_log(x, np.full(5, SCENE.lateral_offset), np.zeros(5), speed, np.zeros(5)), SCENE
    )
    assert m["stops"] == 1


def test_max_curv_rate_and_steer_rate_saturation_by_hand():
    r = VEHICLE.max_steer_rate
    speed = [0.0, 0.3, 0.3, 0.3, 0.3, 0.3]
    steer = np.array([0.0, 0.0, r * DT, 2 * r * DT, 2 * r * DT + 0.01, 2 * r * DT + 0.01])
    x = SCENE.start_x + np.array([0.0, 0.015, 0.045, 0.075, 0.105, 0.135])
    m = metrics_from_log(
        make_log(x, np.full(6, SCENE.lateral_offset), np.zeros(6), speed, steer), SCENE
    )
    kappa = np.tan(steer) / VEHICLE.wheelbase
    # Moving steps are 1→2 … 4→5 (step 0→1 starts from rest); each is 0.03 m long.
    assert m["max_curv_rate"] == pytest.approx(np.max(np.abs(np.diff(kappa[1:]))) / 0.03)
    # Of the four moving steps two run at the rate limit.
    assert m["steer_rate_sat"] == pytest.approx(0.5)


def test_no_motion_leaves_moving_metrics_undefined():
    n = 4
    log = make_log(
        np.full(n, SCENE.start_x),
        np.full(n, SCENE.lateral_offset),
        np.zeros(n),
        np.zeros(n),
        [0.0, 0.1, 0.2, 0.3],
    )
    m = metrics_from_log(log, SCENE)
    assert math.isnan(m["max_curv_rate"]) and math.isnan(m["steer_rate_sat"])
    assert math.isnan(m["track_err_max"]) and math.isnan(m["track_err_rms"])
    assert m["dry_steer"] == pytest.approx(0.3)
    assert m["path_length"] == 0.0


def test_track_err_max_and_rms():
    n = 3
    y = np.array([0.0, 0.1, 0.2]) + SCENE.lateral_offset
    x = SCENE.start_x + np.array([0.0, 0.01, 0.02])
    ref = np.array([[SCENE.start_x - 1, SCENE.lateral_offset], [5.0, SCENE.lateral_offset]])
    m = metrics_from_log(
        make_log(x, y, np.zeros(n), [0.0, 0.1, 0.1], np.zeros(n)), SCENE, reference_xy=ref
    )
    assert m["track_err_max"] == pytest.approx(0.2)
    assert m["track_err_rms"] == pytest.approx(math.sqrt((0.1**2 + 0.2**2) / 2))


def test_success_time_and_final_errors():
    # Reverse into the goal region and stop there; heading logged unwrapped (2π + 0.01).
    x = [0.5, 0.3, 0.1, 0.05, 0.05]
    y = [0.0, 0.0, 0.0, 0.02, 0.02]
    heading = np.array([0.0, 0.0, 0.0, 0.01, 0.01]) + 2 * np.pi
    speed = [0.0, -0.2, -0.2, 0.0, 0.0]
    m = metrics_from_log(make_log(x, y, heading, speed, np.zeros(5)), SCENE)
    assert m["success"] is True
    assert m["time"] == pytest.approx(0.3)  # the first sample of the final stay in the goal
    assert m["final_err_long"] == pytest.approx(0.05)
    assert m["final_err_lat"] == pytest.approx(0.02)
    assert m["final_err_heading"] == pytest.approx(0.01)
    tight = SuccessTolerance(longitudinal=0.04)
    strict = metrics_from_log(make_log(x, y, heading, speed, np.zeros(5)), SCENE, tolerance=tight)
    assert strict["success"] is False


def test_colliding_pose_is_a_collision_and_no_success():
    # Stop in the goal after passing through the parked car behind: a collision.
    behind = SCENE.boxes[0]
    cx = 0.5 * (behind[0] + behind[1])
    x = [cx + VEHICLE.rear_overhang, 0.0, 0.0]
    log = make_log(x, [0.0, 0.0, 0.0], np.zeros(3), [0.0, 0.1, 0.0], np.zeros(3))
    assert bool(SCENE.collides(np.array([x[0], 0.0, 0.0])))
    m = metrics_from_log(log, SCENE)
    assert m["collision"] is True
    assert m["success"] is False


def test_collision_between_samples_is_found():
    # Two samples on either side of the car ahead, far apart: only the dense re-check sees it.
    ahead = SCENE.boxes[1]
    poses = np.array([[ahead[0] - VEHICLE.length, 0.0, 0.0], [ahead[1] + 1.0, 0.0, 0.0]])
    assert not np.any(SCENE.collides(poses))
    assert step_collisions(SCENE, poses).tolist() == [False, True]


def test_goal_reached_needs_rest():
    tol = SuccessTolerance()
    assert goal_reached(np.zeros(3), 0.0, tol)
    assert not goal_reached(np.zeros(3), 0.02, tol)
    assert not goal_reached(np.array([0.0, 0.06, 0.0]), 0.0, tol)
    assert not goal_reached(np.array([0.0, 0.0, math.radians(2.1)]), 0.0, tol)


def test_distance_to_path_batched():
    ref = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    pts = np.array([[0.5, -0.2], [2.0, 0.5], [-1.0, 0.0]])
    np.testing.assert_allclose(distance_to_path(pts, ref), [0.2, 1.0, 1.0])
    refs = np.stack([ref + np.array([0.0, 0.2]), ref, ref])
    np.testing.assert_allclose(distance_to_path(pts, refs), [0.4, 1.0, 1.0])


def test_bad_logs_raise_naming_the_problem():
    log = make_log([0.0, 0.01], [1.8, 1.8], [0.0, 0.0], [0.0, 0.1], [0.0, 0.0])
    with pytest.raises(ValueError, match="steer_rate"):
        metrics_from_log({k: v for k, v in log.items() if k != "steer_rate"}, SCENE)
    with pytest.raises(ValueError, match="increasing"):
        metrics_from_log({**log, "t": np.array([0.0, 0.0])}, SCENE)
    with pytest.raises(ValueError, match="non-finite"):
        metrics_from_log({**log, "x": np.array([0.0, np.nan])}, SCENE)


def test_accumulator_rejects_bad_input():
    with pytest.raises(ValueError, match="num_envs"):
        MetricsAccumulator(0, 1.0, 1.0)
    with pytest.raises(ValueError, match="wheelbase"):
        MetricsAccumulator(2, [1.0, -1.0], 1.0)
    acc = MetricsAccumulator(2, 1.0, 1.0)
    acc.reset(np.array([True, True]), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="pose"):
        acc.update(np.zeros((3, 3)), 0.0, 0.0, 0.0, None, False, DT)
    with pytest.raises(ValueError, match="dt"):
        acc.update(np.zeros((2, 3)), 0.0, 0.0, 0.0, None, False, 0.0)


def replay_plan(plan):
    """The expert's path as a log: plan speed on the pieces, at rest at the start, the end, at
    each direction change, and while the steering turns between coincident samples."""
    path, v = plan.path, plan.speed
    wheelbase, rate_max = VEHICLE.wheelbase, VEHICLE.max_steer_rate
    steer = np.arctan(path.curvature * wheelbase)
    ds = np.diff(path.s)
    dsteer = np.diff(steer)
    at_rest = np.zeros(len(path.s), dtype=bool)
    at_rest[[0, -1]] = True
    coincident = np.flatnonzero(ds == 0)
    at_rest[coincident] = at_rest[coincident + 1] = True
    dt = np.where(ds > 0, ds / v, np.maximum(np.abs(dsteer) / rate_max, 0.1))
    speed = np.where(at_rest, 0.0, v * path.direction)
    return (
        {
            "t": np.concatenate([[0.0], np.cumsum(dt)]),
            "x": path.x,
            "y": path.y,
            "heading": path.heading,
            "speed": speed,
            "steer": steer,
            "steer_rate": np.concatenate([[0.0], dsteer / dt]),
        },
        coincident,
        steer,
    )


@pytest.mark.parametrize("suite", ["nominal", "tight"])
def test_expert_plan_replayed_as_a_log(suite):
    from park_env.task.suites import sample_episode

    spec = sample_episode(np.random.default_rng(0), VEHICLE, suite)
    plan = spec.plan
    log, coincident, steer = replay_plan(plan)
    m = metrics_from_log(log, spec.scene)
    assert m["success"] is True and m["collision"] is False
    assert m["time"] == pytest.approx(log["t"][-1])
    assert m["path_length"] == pytest.approx(plan.path.length, rel=1e-3)
    assert m["final_err_long"] < 1e-9 and m["final_err_heading"] < 1e-9
    # One stop per coincident pair of samples: the reversal at P2, and P1 without continuity.
    assert m["stops"] == len(coincident) == (1 if plan.continuous else 2)
    turned_at_rest = np.sum(np.abs(steer[coincident + 1] - steer[coincident]))
    assert m["dry_steer"] == pytest.approx(turned_at_rest)
    assert (m["dry_steer"] == 0) == plan.continuous
    assert np.isfinite(m["max_curv_rate"]) and 0 <= m["steer_rate_sat"] <= 1
    # The accumulator fed step by step (collisions on the ≤ 2 cm samples) agrees.
    acc = MetricsAccumulator(1, VEHICLE.wheelbase, VEHICLE.max_steer_rate)
    poses = np.stack([log["x"], log["y"], log["heading"]], axis=-1)
    acc.reset(0, poses[0], 0.0, log["steer"][0])
    hits = spec.scene.collides(poses)
    for k in range(1, len(poses)):
        dt = log["t"][k] - log["t"][k - 1]
        acc.update(
            poses[k][None],
            log["speed"][k],
            log["steer"][k],
            log["steer_rate"][k],
            None,
            hits[k],
            dt,
        )
    assert_same(acc.episode_metrics(0), m)


def test_episode_metrics_kernel_gives_the_array_metrics_value_for_value():
    # A batch in every state the definitions tell apart: in the goal or not, collided or not,
    # moving steps or none, tracked or not, headings past ±π.
    rng = np.random.default_rng(5)
    n = 64
    acc = MetricsAccumulator(n, VEHICLE.wheelbase, VEHICLE.max_steer_rate)
    near_goal = rng.uniform(-0.03, 0.03, (n, 3)) * (rng.uniform(size=(n, 1)) < 0.4)
    acc.reset(
        np.arange(n),
        near_goal + rng.uniform(-0.05, 0.05, (n, 3)) * (np.arange(n) % 3 == 0)[:, None],
    )
    for _ in range(6):
        moving = rng.uniform(size=n) < 0.5
        acc.update(
            acc.pose
            + rng.uniform(-0.02, 0.02, (n, 3))
            + [0.0, 0.0, 4.0] * (rng.uniform(size=(n, 1)) < 0.1),
            np.where(moving, rng.uniform(-0.5, 0.5, n), 0.0),
            rng.uniform(-0.5, 0.5, n),
            rng.uniform(-1.0, 1.0, n),
            None,
            rng.uniform(size=n) < 0.1,
            DT,
            np.where(rng.uniform(size=n) < 0.5, rng.uniform(0, 0.3, n), np.nan),
        )
    rows = rng.permutation(n)[:40]
    arrays = acc.metrics(rows)
    expected = [
        {name: values.tolist()[k] for name, values in arrays.items()} for k in range(len(rows))
    ]
    got = acc.episodes_metrics(rows.tolist())
    assert repr(got) == repr(expected)  # same values, digit for digit, and same Python types
    kinds = {name: {type(m[name]) for m in got} for name in METRIC_NAMES}
    assert kinds["success"] == {bool} and kinds["stops"] == {int} and kinds["time"] == {float}
    assert {m["success"] for m in got} == {True, False}
    assert any(math.isnan(m["steer_rate_sat"]) for m in got)
    assert any(not math.isnan(m["track_err_rms"]) for m in got)
    with pytest.raises(IndexError, match="64"):
        acc.episodes_metrics([n])
