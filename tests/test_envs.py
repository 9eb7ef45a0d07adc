"""The gymnasium environments as users meet them: checkers, determinism, pickling, vector envs,
config, episode length, the expert parking through the env, info metrics against the log,
collisions, goal-conditioned rewards with HER, and rendering."""

from __future__ import annotations

import copy
import itertools
import math
import pickle
import warnings
from collections.abc import Iterator
from functools import cache
from typing import Any, cast

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from gymnasium.vector import SyncVectorEnv
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import park_env
from park_env.core.planner import Plan
from park_env.core.vehicle import vehicle_preset
from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.sim.kinematics import HEADING, SPEED, STEER, ActuatorParams, X, Y
from park_env.task.metrics import metrics_from_log
from park_env.task.suites import eval_seed, get_suite
from park_env.task.tracking import ReferenceBatch, TrackerParams, TrackerState, track
from park_env.viz.render import EGO, GOAL, PARKED, REFERENCE

ENV_IDS = sorted(park_env.ENV_IDS)
GOAL_IDS = [i for i in ENV_IDS if i.endswith("Goal-v0")]
FREE = "park_env/ParallelParking-v0"
RESIDUAL = "park_env/ParallelParkingResidual-v0"
VEHICLES = ("romeo-3r", "romeo-4r", "car")
CONTRACT_METRICS = (
    "success",
    "collision",
    "time",
    "stops",
    "dry_steer",
    "max_curv_rate",
    "steer_rate_sat",
    "track_err",
    "final_err",
    "path_length",
)


def make(env_id: str, render_mode: str | None = None, **config: Any) -> gym.Env:
    return gym.make(env_id, config=config, render_mode=render_mode)


def random_actions(count: int, seed: int = 7) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1.0, 1.0, (count, 2)).astype(np.float32)


def assert_same(a: Any, b: Any, where: str = "") -> None:
    """Exact equality of nested observations and infos (NaN equals NaN); an expert plan by its
    path (its timings are wall-clock times)."""
    if isinstance(a, Plan):
        assert isinstance(b, Plan), where
        for name in ("x", "y", "heading", "curvature", "s", "direction"):
            np.testing.assert_array_equal(getattr(a.path, name), getattr(b.path, name), where)
    elif isinstance(a, (tuple, list)):
        assert isinstance(b, type(a)) and len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{k}]")
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for key in a:
            assert_same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, (np.ndarray, float, np.floating)):
        np.testing.assert_array_equal(a, b, err_msg=where)
    else:
        assert a == b, where


def rollout(env: gym.Env, actions: np.ndarray) -> list[tuple[Any, ...]]:
    """(obs, reward, terminated, truncated, info) per step, resetting (unseeded) at episode ends."""
    out: list[tuple[Any, ...]] = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            out.append(env.reset())
    return out


def expert_actions(env: gym.Env, plan: Any) -> Iterator[np.ndarray]:
    """The path tracker of park_env.task.tracking driving ``env`` from outside, as env actions."""
    u = cast(ParallelParkingEnv, env.unwrapped)
    v = u.task.vehicle
    ref = ReferenceBatch.from_paths([plan.path], [plan.speed])
    tracker = TrackerState.start(1)
    accel = ActuatorParams.from_vehicle(v).max_accel
    params = TrackerParams()
    while True:
        speed, rate, tracker, _ = track(
            u.state.kin, ref, tracker, v.wheelbase, v.max_steer, v.max_steer_rate, accel, params
        )
        action = np.array([speed[0] / u.task.max_speed, rate[0] / v.max_steer_rate])
        assert np.all(np.abs(action) <= 1.0), action  # the expert stays inside the action box
        yield action


@cache
def expert_episode(vehicle: str, seed: int) -> tuple[dict[str, np.ndarray], dict[str, Any], Any]:
    """ParallelParking-v0 driven by the outside tracker: the state log, the last info, the spec."""
    env = make(FREE, vehicle=vehicle)
    u = cast(ParallelParkingEnv, env.unwrapped)
    _, info = env.reset(seed=seed)
    log: dict[str, list[float]] = {c: [] for c in ("t", "x", "y", "heading", "speed", "steer")}
    log["steer_rate"] = []

    def record(step: int, steer_before: float | None) -> None:
        k = u.state.kin[0]
        for column, index in (("x", X), ("y", Y), ("heading", HEADING), ("speed", SPEED)):
            log[column].append(float(k[index]))
        log["steer"].append(float(k[STEER]))
        log["t"].append(step * u.task.dt)
        rate = 0.0 if steer_before is None else (float(k[STEER]) - steer_before) / u.task.dt
        log["steer_rate"].append(rate)

    record(0, None)
    for step, action in enumerate(expert_actions(env, info["plan"]), start=1):
        steer_before = float(u.state.kin[0, STEER])
        _, _, terminated, truncated, info = env.step(action)
        record(step, steer_before)
        if terminated or truncated:
            break
    episode = u.episode
    env.close()
    return {c: np.array(v) for c, v in log.items()}, info, episode


# -- API checkers ------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_and_sb3_checkers_pass(env_id):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # gymnasium 1.x wrappers do not forward attributes such as compute_reward: check the env.
        gym_check_env(make(env_id, render_mode="rgb_array").unwrapped, skip_render_check=False)
        sb3_check_env(make(env_id).unwrapped, warn=True)
    unexpected = [str(w.message) for w in caught if "infinity" not in str(w.message)]
    assert unexpected == []


def test_module_colon_id_syntax():
    env = gym.make("park_env:park_env/ParallelParking-v0")
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert isinstance(env.unwrapped, ParallelParkingEnv)


# -- determinism, seeds, pickling ----------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_rollout_even_after_another_episode(env_id):
    actions = random_actions(120)
    fresh = make(env_id, max_episode_steps=50)
    used = make(env_id, max_episode_steps=50)
    used.reset(seed=99)
    rollout(used, random_actions(30, seed=3))  # state left over from another episode
    obs_a, info_a = fresh.reset(seed=5)
    obs_b, info_b = used.reset(seed=5)
    assert_same(obs_a, obs_b)
    assert info_a["episode_spec"] == info_b["episode_spec"]
    np.testing.assert_array_equal(info_a["plan"].path.x, info_b["plan"].path.x)
    for k, (step_a, step_b) in enumerate(
        zip(rollout(fresh, actions), rollout(used, actions), strict=True)
    ):
        assert_same(step_a, step_b, f"step {k}")


def test_different_seeds_give_different_scenes():
    env = make(FREE)
    scenes = [env.reset(seed=s)[1]["episode_spec"]["scene"] for s in (0, 1, eval_seed(0))]
    assert scenes[0] != scenes[1] != scenes[2] != scenes[0]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_pickle_and_deepcopy_mid_episode_continue_identically(env_id):
    env = make(env_id)
    env.reset(seed=11)
    rollout(env, random_actions(40, seed=1))
    clones = [pickle.loads(pickle.dumps(env)), copy.deepcopy(env)]
    actions = random_actions(60, seed=2)
    expected = rollout(env, actions)
    for clone in clones:
        for k, (a, b) in enumerate(zip(expected, rollout(clone, actions), strict=True)):
            assert_same(a, b, f"step {k}")
    # The generator was copied too: the next unseeded reset draws the same scene.
    episode = env.reset()[1]["episode_spec"]
    assert all(clone.reset()[1]["episode_spec"] == episode for clone in clones)


# -- vector envs ---------------------------------------------------------------------------------
def _env_fns(env_id: str, n: int = 2) -> list[Any]:
    return [lambda: make(env_id, max_episode_steps=60) for _ in range(n)]


@pytest.mark.parametrize("env_id", [FREE, "park_env/ParallelParkingTrackGoal-v0"])
def test_gymnasium_sync_vector_env(env_id):
    venv = SyncVectorEnv(_env_fns(env_id))
    venv.reset(seed=[1, 2])
    venv.action_space.seed(0)
    ends = 0
    for _ in range(300):
        obs, reward, terminated, truncated, _ = venv.step(venv.action_space.sample())
        assert venv.observation_space.contains(obs)
        assert np.all(np.isfinite(reward))
        ends += int(np.sum(terminated | truncated))
    venv.close()
    assert ends >= 8  # every episode ends by step 60, so autoreset ran


@pytest.mark.parametrize("vec_cls", [DummyVecEnv, SubprocVecEnv])
def test_sb3_vector_envs(vec_cls):
    kwargs = {"start_method": "fork"} if vec_cls is SubprocVecEnv else {}
    venv = vec_cls(_env_fns(FREE), **kwargs)
    venv.seed(3)
    obs = venv.reset()
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(300):
        obs, reward, done, infos = venv.step(rng.uniform(-1, 1, (2, 2)).astype(np.float32))
        assert obs.shape == (2, *venv.observation_space.shape) and np.all(np.isfinite(obs))
        assert np.all(np.isfinite(reward))
        for d, info in zip(done, infos, strict=True):
            if d:
                ends += 1
                assert "terminal_observation" in info and "success" in info
    venv.close()
    assert ends >= 8


# -- config --------------------------------------------------------------------------------------
def test_config_overrides_take_effect_and_do_not_leak():
    env = make(FREE, vehicle="car", reward={"goal_bonus": 5})
    u = cast(ParallelParkingEnv, env.unwrapped)
    assert u.task.vehicle == vehicle_preset("car")
    assert u.task.reward.goal_bonus == 5.0
    assert u.task.reward.reference_shaping == 0.0  # the free env's own default survives merging
    assert env.reset(seed=0)[1]["episode_spec"]["vehicle"] == "car"
    assert make(FREE).unwrapped.task.reward.goal_bonus == 10.0


def test_goal_bonus_override_changes_the_success_reward():
    finals = []
    for bonus in (10.0, 5.0):
        env = make(RESIDUAL, vehicle="car", suite="nominal", reward={"goal_bonus": bonus})
        env.reset(seed=0)
        while True:
            _, reward, terminated, truncated, info = env.step(np.zeros(2))
            if terminated or truncated:
                break
        assert info["success"]
        finals.append(reward)
    assert finals[0] - finals[1] == pytest.approx(5.0)


@pytest.mark.parametrize(
    ("config", "named"),
    [
        ({"vehicel": "car"}, "vehicel"),
        ({"reward": {"goal_bonuss": 1.0}}, "goal_bonuss"),
        ({"success": {"lateral_tol": 0.1}}, "lateral_tol"),
        ({"policy_frequency": -10.0}, "policy_frequency"),
        ({"suite": "hardest"}, "hardest"),
        ({"vehicle": "truck"}, "truck"),
        ({"reward": {"collision_penalty": -1.0}}, "collision_penalty"),
    ],
)
def test_bad_config_raises_naming_it(config, named):
    with pytest.raises(ValueError, match=named):
        gym.make(FREE, config=config)


@pytest.mark.parametrize("env_id", [FREE, RESIDUAL, "park_env/ParallelParkingGoal-v0"])
@pytest.mark.parametrize(
    ("action", "named"),
    [
        (np.array([np.nan, 0.0]), "finite"),
        (np.array([0.0, np.inf]), "finite"),
        (np.array([1.5, 0.0]), r"\[-1, 1\]"),
        (np.array([0.0, -1.01]), r"\[-1, 1\]"),
        (np.zeros(3), r"shape \(2,\)"),
        (np.zeros((1, 2)), r"shape \(2,\)"),
    ],
)
def test_bad_action_raises_naming_it(env_id, action, named):
    env = make(env_id)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=named):
        env.step(action)


# -- episode length ------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_max_episode_steps_counts_policy_steps(env_id):
    env = make(env_id, max_episode_steps=7, substeps=9)
    env.reset(seed=0)
    for step in range(1, 8):
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        assert not terminated
        assert truncated == (step == 7), step
    assert info["time"] == pytest.approx(0.7)


def test_default_episode_limit_is_the_suite_time_limit_in_policy_steps():
    limit = get_suite("standard").time_limit(vehicle_preset("romeo-4r"))
    assert math.ceil(limit * 10.0) == 902  # romeo-4r, standard suite, 10 Hz policy
    env = make(FREE)
    assert env.unwrapped.task.max_episode_steps == 902
    env.reset(seed=0)
    steps = 0
    while True:
        _, _, terminated, truncated, _ = env.step(np.zeros(2))
        steps += 1
        if terminated or truncated:
            break
    assert (steps, terminated, truncated) == (902, False, True)
    slow = make(FREE, policy_frequency=4.0, vehicle="car")
    car_limit = get_suite("standard").time_limit(vehicle_preset("car"))
    assert slow.unwrapped.task.max_episode_steps == math.ceil(car_limit * 4.0)


# -- the expert parks through the env ------------------------------------------------------------
EXPERT_CASES = [("standard", v, i) for v in VEHICLES for i in (0, 1)] + [
    ("nominal", v, 0) for v in VEHICLES
]


@pytest.mark.parametrize(("suite", "vehicle", "i"), EXPERT_CASES)
def test_residual_env_with_zero_residual_parks(suite, vehicle, i):
    env = make(RESIDUAL, suite=suite, vehicle=vehicle)
    env.reset(seed=eval_seed(i))
    successes = []
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        successes.append(info["is_success"])
        assert not info["residual_clipped"]
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["success"] and not info["collision"]
    assert successes[-1] and not any(successes[:-1])
    assert info["track_err"]["max"] < 0.05 * vehicle_preset(vehicle).length


def test_piece_features_count_down_each_piece_and_announce_the_next_gear():
    env = make(RESIDUAL, suite="standard")
    u = cast(ParallelParkingEnv, env.unwrapped)
    obs, info = env.reset(seed=eval_seed(0))
    path, length = info["plan"].path, u.task.vehicle.length
    start = u.task.base_size + 5  # remaining r / L, κ_next · Rmin, next direction
    first_stop = int(np.flatnonzero(np.diff(path.direction) != 0)[0])
    assert obs[start] == pytest.approx(path.s[first_stop] / length, abs=1e-6)
    assert obs[start + 2] == -1.0  # the forward straight ends in a gear change into reverse
    assert abs(obs[start - 1]) < 1e-6  # nothing of it driven yet
    pieces, last, previous = [], 0, float(obs[start])
    while True:
        obs, _, terminated, truncated, info = env.step(np.zeros(2))
        piece = int(u.state.tracker.piece[0])
        if piece == last:  # within a piece the remaining length only shrinks (it may overshoot)
            assert obs[start] <= previous + 1e-6
        piece_length = (
            path.s[u.state.reference.piece_end[0, piece]]
            - path.s[u.state.reference.piece_start[0, piece]]
        )
        assert (obs[start - 1] + obs[start]) * length == pytest.approx(piece_length, abs=1e-5)
        index = int(u.state.tracker.index[0])  # the first preview point is the progress itself
        kappa_now = path.curvature[index] * u.task.vehicle.min_radius
        assert obs[start + 3] == pytest.approx(kappa_now, abs=1e-6)
        pieces.append(piece)
        last, previous = piece, obs[start]
        if terminated or truncated:
            break
    assert info["success"]
    assert obs[start + 2] == 0.0  # on the last piece: no next gear
    assert abs(obs[start]) * length < 0.05  # stopped at its end
    assert pieces == sorted(pieces) and pieces[-1] == int(u.state.reference.piece_count[0]) - 1


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_outside_tracker_parks_the_free_env(vehicle):
    _, info, _ = expert_episode(vehicle, eval_seed(0))
    assert info["success"] and not info["collision"]
    assert info["stops"] >= 1  # at least the gear change at the reversing point


# -- info and metrics ----------------------------------------------------------------------------
def _numbers(info: dict[str, Any]) -> dict[str, float]:
    return {
        **{k: info[k] for k in ("time", "path_length", "stops", "dry_steer")},
        **{k: info[k] for k in ("max_curv_rate", "steer_rate_sat")},
        **{f"track_err.{k}": v for k, v in info["track_err"].items()},
        **{f"final_err.{k}": v for k, v in info["final_err"].items()},
    }


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_info_has_is_success_every_step_and_metrics_at_the_end(env_id):
    env = make(env_id, max_episode_steps=80)
    _, info = env.reset(seed=0)
    assert info["is_success"] is False
    for action in random_actions(80, seed=4):
        _, _, terminated, truncated, info = env.step(action)
        assert isinstance(info["is_success"], bool) and isinstance(info["collided"], bool)
        if terminated or truncated:
            break
        assert not set(CONTRACT_METRICS) & set(info)
    assert set(CONTRACT_METRICS) <= set(info)
    assert isinstance(info["success"], bool) and isinstance(info["collision"], bool)
    assert isinstance(info["stops"], int)
    assert info["path_length"] > 0  # random actions move the vehicle, so every value is defined
    for name, value in _numbers(info).items():
        assert math.isfinite(value), name
    assert info["track_err"]["max"] == info["metrics"]["track_err_max"]
    assert info["final_err"]["lat"] == info["metrics"]["final_err_lat"]


LOG_METRICS_EXCEPT_TRACKING = (
    "success",
    "collision",
    "time",
    "path_length",
    "stops",
    "dry_steer",
    "max_curv_rate",
    "steer_rate_sat",
    "final_err_long",
    "final_err_lat",
    "final_err_heading",
)


def _from_log(vehicle: str) -> tuple[dict[str, float], dict[str, float]]:
    log, info, episode = expert_episode(vehicle, eval_seed(0))
    recomputed = metrics_from_log(
        log,
        episode.scene,
        tolerance=get_suite("standard").success,
        reference=episode.plan.path,
    )
    return info["metrics"], recomputed


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_metrics_from_the_logged_states_equal_the_info(vehicle):
    reported, recomputed = _from_log(vehicle)
    assert reported["stops"] >= 1 and reported["max_curv_rate"] > 0
    for name in LOG_METRICS_EXCEPT_TRACKING:
        assert recomputed[name] == pytest.approx(reported[name], rel=1e-9, abs=1e-12), name


def test_tracking_error_from_the_log_equals_the_info():
    reported, recomputed = _from_log("romeo-4r")
    for name in ("track_err_max", "track_err_rms"):
        assert recomputed[name] == pytest.approx(reported[name], rel=1e-9, abs=1e-12), name


def test_collision_terminates_with_the_penalty():
    # The street is open behind the start, so reversing straight hits nothing: reverse at full
    # speed on full lock towards the kerb instead, into the parked car behind.
    runs = []
    for penalty in (10.0, 3.0):
        env = make(FREE, reward={"collision_penalty": penalty})
        env.reset(seed=eval_seed(2))
        rewards, infos = [], []
        while True:
            _, reward, terminated, truncated, info = env.step(np.array([-1.0, -1.0]))
            rewards.append(reward)
            infos.append(info)
            if terminated or truncated:
                break
        runs.append((rewards, terminated, truncated, infos))
    (r10, terminated, truncated, infos), (r3, *_) = runs
    last = infos[-1]
    assert terminated and not truncated
    assert last["collision"] and last["collided"] and not last["success"]
    assert not any(i["collided"] for i in infos[:-1])
    assert r10[:-1] == r3[:-1]
    assert r10[-1] - r3[-1] == pytest.approx(-7.0)
    assert r10[-1] < -10.0


# -- goal-conditioned envs -----------------------------------------------------------------------
def _goal_transitions(env_id: str, **config: Any) -> list[tuple[Any, ...]]:
    """(achieved, desired, info, reward) per step: an expert episode that parks, then one that
    crashes."""
    env = make(env_id, **config)
    out: list[tuple[Any, ...]] = []
    obs, info = env.reset(seed=eval_seed(0))
    drivers = [expert_actions(env, info["plan"]), itertools.repeat(np.array([-1.0, -1.0]))]
    for driver in drivers:
        for action in driver:
            obs, reward, terminated, truncated, info = env.step(action)
            out.append((obs["achieved_goal"], obs["desired_goal"], info, reward))
            if terminated or truncated:
                break
        obs, info = env.reset(seed=eval_seed(0))
    return out


@pytest.mark.parametrize("env_id", GOAL_IDS)
def test_compute_reward_batched_per_sample_and_step(env_id):
    env = make(env_id).unwrapped
    steps = _goal_transitions(env_id)
    achieved = np.stack([s[0] for s in steps])
    desired = np.stack([s[1] for s in steps])
    infos = [s[2] for s in steps]
    rewards = np.array([s[3] for s in steps])
    assert any(i["success"] for i in infos if "success" in i)
    assert any(i["collided"] for i in infos)
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, infos), rewards)
    # Relabelled goals, as HER does: achieved poses of other steps (non-zero goal headings).
    relabelled = achieved[np.random.default_rng(0).permutation(len(achieved))]
    relabelled[-5:] = achieved[-5:]  # some relabelled goals are reached exactly
    batched = env.compute_reward(achieved, relabelled, np.array(infos, dtype=object))
    single = [
        env.compute_reward(a, d, i) for a, d, i in zip(achieved, relabelled, infos, strict=True)
    ]
    assert batched.shape == (len(steps),)
    np.testing.assert_array_equal(batched, single)
    w = env.task.reward
    collided = np.array([i["collided"] for i in infos[-5:]])
    np.testing.assert_allclose(batched[-5:], w.goal_bonus - w.collision_penalty * collided)


def test_goal_needs_stop_pays_the_bonus_once_at_the_success():
    """By default the bonus is paid in every step inside the goal box (the expert's episode
    earns it on several steps before it stops); with goal_needs_stop only where the vehicle
    is also stopped: once, at the success, and never to the crash's moving steps, relabelled or
    not."""
    env_id = "park_env/ParallelParkingGoal-v0"  # the tracking goal env shares the mixin
    default = _goal_transitions(env_id)
    steps = _goal_transitions(env_id, goal_needs_stop=True)
    assert len(steps) == len(default)
    env = make(env_id, goal_needs_stop=True).unwrapped
    w = env.task.reward
    extra = np.array([d[3] - s[3] for d, s in zip(default, steps, strict=True)])
    assert set(np.round(extra, 9)) <= {0.0, w.goal_bonus}  # only the bonus differs
    assert np.sum(extra > 0) >= 2
    parked = next(i for i, s in enumerate(steps) if s[2].get("success")) + 1
    paid = [i for i, s in enumerate(steps[:parked]) if d_bonus(env, s) > 0.5 * w.goal_bonus]
    assert paid == [parked - 1] and steps[parked - 1][2]["stopped"]
    achieved = np.stack([s[0] for s in steps])
    infos = np.array([s[2] for s in steps], dtype=object)
    relabelled = env.compute_reward(achieved, achieved, infos)  # every goal reached exactly
    moving = np.array([not i["stopped"] for i in infos])
    collided = np.array([i["collided"] for i in infos])
    np.testing.assert_allclose(relabelled, w.goal_bonus * ~moving - w.collision_penalty * collided)
    assert moving[-5:].all()  # the crash drives at full speed into the car behind


@pytest.mark.parametrize("env_id", GOAL_IDS)
def test_the_progress_goal_reward_sums_to_the_distance_closed(env_id):
    """``goal_reward: progress``: each step pays the decrease of the pose distance (the goal
    and collision terms unchanged), so an episode's distance terms sum to the distance closed;
    relabelled goals are rewarded from the infos' previous poses, batched as one by one."""
    steps = _goal_transitions(env_id, goal_reward="progress")
    env = make(env_id, goal_reward="progress").unwrapped
    w, length = env.task.reward, env.task.vehicle.length

    def distance(a: np.ndarray, d: np.ndarray) -> float:
        dtheta = math.atan2(a[3], a[2]) - math.atan2(d[3], d[2])
        dtheta = (dtheta + math.pi) % (2 * math.pi) - math.pi
        return (abs(a[0] - d[0]) + abs(a[1] - d[1]) + 0.5 * abs(dtheta)) * length

    achieved = np.stack([s[0] for s in steps])
    desired = np.stack([s[1] for s in steps])
    infos = np.array([s[2] for s in steps], dtype=object)
    rewards = np.array([s[3] for s in steps])
    before = np.stack([i["previous_achieved_goal"] for i in infos])
    closed = np.array(
        [distance(b, d) - distance(a, d) for a, b, d in zip(achieved, before, desired, strict=True)]
    )
    collided = np.array([i["collided"] for i in infos])
    bonus = rewards - w.progress * closed + w.collision_penalty * collided
    paid = np.isclose(bonus, w.goal_bonus, atol=1e-5)
    assert np.all(paid | np.isclose(bonus, 0.0, atol=1e-5)) and paid.any()
    first = next(i for i, s in enumerate(steps) if s[2].get("success")) + 1
    np.testing.assert_allclose(
        np.sum(w.progress * closed[:first]),
        w.progress * (distance(before[0], desired[0]) - distance(achieved[first - 1], desired[0])),
        atol=1e-6,
    )
    relabelled = achieved[np.random.default_rng(1).permutation(len(achieved))]
    batched = env.compute_reward(achieved, relabelled, infos)
    single = [
        env.compute_reward(a, d, i) for a, d, i in zip(achieved, relabelled, infos, strict=True)
    ]
    np.testing.assert_allclose(batched, single)
    with pytest.raises(ValueError, match="previous_achieved_goal"):
        env.compute_reward(achieved[0], desired[0], {"collided": False})


def d_bonus(env: Any, step: tuple[Any, ...]) -> float:
    """The goal bonus in one transition's reward (its reward minus the same without bonus)."""
    achieved, desired, info, reward = step
    far = desired + np.array([1e3, 0, 0, 0], dtype=desired.dtype)
    distance_only = env.compute_reward(achieved, far, info) + env.task.reward.progress * 1e3 * (
        env.task.vehicle.length
    )
    return float(reward - distance_only)


def test_sb3_her_with_sac_runs():
    from stable_baselines3 import SAC, HerReplayBuffer

    env = make("park_env/ParallelParkingGoal-v0", max_episode_steps=50)
    model = SAC(
        "MultiInputPolicy",
        env,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": 4, "goal_selection_strategy": "future"},
        learning_starts=100,
        train_freq=4,  # 50 updates: enough to sample relabelled goals, cheap on two cores
        batch_size=32,
        policy_kwargs={"net_arch": [32, 32]},
        seed=0,
        device="cpu",
    )
    model.learn(300)
    assert model.num_timesteps == 300
    assert model.replay_buffer is not None and model.replay_buffer.size() == 300


# -- rendering -----------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", [FREE, "park_env/ParallelParkingTrack-v0"])
def test_rgb_array_frames_show_the_scene_and_the_moving_vehicle(env_id):
    env = make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (300, 600, 3) and first.dtype == np.uint8
    colours = {tuple(int(c) for c in p) for p in first.reshape(-1, 3)}
    assert {EGO, PARKED, GOAL, REFERENCE} <= colours
    ego = np.all(first == EGO, axis=-1)
    assert ego.sum() > 500  # the vehicle's body, not a stray pixel
    for _ in range(30):
        env.step(np.array([1.0, 0.0]))
    moved = np.all(env.render() == EGO, axis=-1)
    assert moved.sum() > 500
    assert np.argwhere(moved)[:, 1].mean() > np.argwhere(ego)[:, 1].mean() + 5  # drove right


def test_human_mode_runs_headless(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = make(FREE, render_mode="human")
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.array([0.5, 0.5]))  # step renders in human mode
    assert env.render() is None
    env.close()


def test_record_video_writes_an_mp4(tmp_path):
    pytest.importorskip("moviepy", reason="moviepy is missing: add it to the dev dependencies")
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(
        make(FREE, render_mode="rgb_array", max_episode_steps=20),
        video_folder=str(tmp_path / "videos"),
        episode_trigger=lambda episode: episode == 0,
        disable_logger=True,
    )
    env.reset(seed=0)
    while True:
        _, _, terminated, truncated, _ = env.step(np.array([1.0, 0.3]))
        if terminated or truncated:
            break
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 1000
