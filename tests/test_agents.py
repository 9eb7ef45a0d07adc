"""Agents: the expert and the discontinuous baseline park on fixed scenes; SB3 policies load."""

from __future__ import annotations

import json
import pickle

import gymnasium as gym
import numpy as np
import pytest

from agents.base import Agent, state_from_observation
from agents.discontinuous import DiscontinuousAgent, two_arc_reference
from agents.evaluate import env_overrides, make_agent, run_episode
from agents.expert import ExpertAgent
from agents.learned import LearnedAgent, detect_algorithm, sidecar_path
from park_env.core.delta import Outcome
from park_env.core.path import MAX_SAMPLE_SPACING, PATH_FIELDS
from park_env.core.planner import plan_parking
from park_env.task.named_scenes import named_scene
from park_env.task.suites import Disturbance, EpisodeSpec
from park_env.task.tracking import path_pieces

BETA_SPLINE_SCENES = ("romeo4r_continuous", "romeo3r_reduced_speed")


def episode_of(name: str) -> EpisodeSpec:
    scene = named_scene(name).scene()
    plan = plan_parking(scene)
    assert plan.feasible
    return EpisodeSpec(scene, Disturbance(), scene.start_pose, plan)


def drive(agent: Agent, spec: EpisodeSpec):
    env = gym.make(agent.env_id, config=env_overrides(agent, "nominal"))
    try:
        log = run_episode(agent, env, spec, "nominal", 0, 0)
    finally:
        env.close()
    return log, log.metrics()


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name in BETA_SPLINE_SCENES:
        spec = episode_of(name)
        vehicle = spec.scene.vehicle.name
        out[name] = {
            a.name: drive(a, spec) for a in (ExpertAgent(vehicle), DiscontinuousAgent(vehicle))
        }
    return out


@pytest.mark.parametrize("scene", BETA_SPLINE_SCENES)
@pytest.mark.parametrize("agent", ["expert", "discontinuous"])
def test_agents_park_on_fixed_scenes(runs, scene, agent):
    log, metrics = runs[scene][agent]
    assert metrics["success"] and not metrics["collision"], (scene, agent, metrics)
    assert log.meta["outcome"]["terminated"] and not log.meta["outcome"]["truncated"]


@pytest.mark.parametrize("scene", BETA_SPLINE_SCENES)
def test_expert_beats_discontinuous_on_dry_steer(runs, scene):
    expert, discontinuous = runs[scene]["expert"][1], runs[scene]["discontinuous"][1]
    # The β-spline starts and ends each piece at zero curvature: nothing to steer at rest.
    assert expert["dry_steer"] < 0.01
    assert discontinuous["dry_steer"] > 0.1
    # One stop for the gear change, against one more at the curvature jump P1.
    assert expert["stops"] == 1 and discontinuous["stops"] == 2


def test_both_agents_drive_the_same_path_where_the_planner_fell_back():
    spec = episode_of("romeo4r_discontinuous")
    plan = spec.plan
    assert plan.outcome is Outcome.DISCONTINUOUS
    reference = two_arc_reference(plan)
    assert plan.path is not None
    for f in PATH_FIELDS:
        np.testing.assert_array_equal(getattr(reference, f), getattr(plan.path, f))
    _, expert = drive(ExpertAgent("romeo-4r"), spec)
    _, baseline = drive(DiscontinuousAgent("romeo-4r"), spec)
    assert expert["success"] and expert == baseline
    assert expert["stops"] == 2 and expert["dry_steer"] > 0.1


def test_two_arc_reference_runs_from_the_start_to_the_goal_with_stops():
    plan = episode_of("romeo4r_continuous").plan
    path = two_arc_reference(plan)
    scene = plan.scene
    assert (path.x[0], path.y[0], path.heading[0]) == scene.start_pose
    assert np.allclose([path.x[-1], path.y[-1], path.heading[-1]], 0.0, atol=1e-9)
    assert np.max(np.diff(path.s)) <= MAX_SAMPLE_SPACING
    # Approach, arc L2, arc L1: two stops, at P2 (gear change) and P1 (curvature jump).
    assert len(path_pieces(path)) == 3
    assert not scene.path_collides(path.poses)


def test_the_expert_reads_its_state_from_the_observation():
    agent = ExpertAgent("romeo-4r")
    spec = episode_of("romeo4r_continuous")
    for env_id in ("park_env/ParallelParking-v0", "park_env/ParallelParkingGoal-v0"):
        env = gym.make(env_id, config={"vehicle": "romeo-4r"})
        obs, info = env.reset(options={"episode": spec})
        agent.reset(obs, info)
        for _ in range(40):
            obs, *_ = env.step(agent.act(obs))
        state = state_from_observation(obs, agent.config())
        truth = env.unwrapped.state.kin[0]
        np.testing.assert_allclose(state, truth, atol=2e-6)
        env.close()


def test_speed_override_and_bad_agents():
    assert ExpertAgent("romeo-3r", speed=0.15).speed_override == 0.15
    with pytest.raises(ValueError, match="speed"):
        ExpertAgent("romeo-3r", speed=-1.0)
    with pytest.raises(ValueError, match="'bus'"):
        ExpertAgent("bus")
    agent = ExpertAgent("romeo-3r", speed=0.5)  # above the env's max_speed of 0.2 m/s
    spec = episode_of("romeo3r_reduced_speed")
    env = gym.make(agent.env_id, config={"vehicle": "romeo-3r"})
    obs, info = env.reset(options={"episode": spec})
    with pytest.raises(ValueError, match="max_speed"):
        agent.reset(obs, info)
    with pytest.raises(ValueError, match="unknown agent 'robot'"):
        make_agent("robot")


# -- learned policies ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ppo_policy(tmp_path_factory):
    from stable_baselines3 import PPO

    env = gym.make("park_env/ParallelParking-v0", config={"vehicle": "car"})
    model = PPO("MlpPolicy", env, n_steps=16, batch_size=16, n_epochs=1, seed=0, device="cpu")
    model.learn(16)
    path = tmp_path_factory.mktemp("policies") / "ppo_free.zip"
    model.save(path)
    return path


def test_learned_agent_loads_and_acts_deterministically(ppo_policy):
    assert detect_algorithm(ppo_policy) == "ppo"
    agent = LearnedAgent(ppo_policy, "car")
    assert agent.name == "ppo_free" and agent.algo == "ppo"
    env = gym.make(agent.env_id, config={"vehicle": "car"})
    obs, info = env.reset(seed=3)
    agent.reset(obs, info)
    a, b = agent.act(obs), agent.act(obs)
    assert a.shape == (2,) and np.all(np.abs(a) <= 1.0) and np.array_equal(a, b)
    # Pickled to a worker without its model; it reloads and acts the same.
    clone = pickle.loads(pickle.dumps(agent))
    assert clone._model is None
    clone.reset(obs, info)
    assert np.array_equal(clone.act(obs), a)


def test_learned_agent_rejects_a_policy_for_another_env(ppo_policy):
    sidecar = sidecar_path(ppo_policy)
    sidecar.write_text(json.dumps({"algo": "ppo", "env_id": "park_env/ParallelParkingTrack-v0"}))
    try:
        agent = LearnedAgent(ppo_policy, "car")
        assert agent.env_id == "park_env/ParallelParkingTrack-v0"
        with pytest.raises(ValueError, match="observation space mismatch: expected shape"):
            agent.check()
        sidecar.write_text(json.dumps({"algo": "a2c"}))
        with pytest.raises(ValueError, match="'a2c'"):
            LearnedAgent(ppo_policy, "car")
        sidecar.write_text(json.dumps({"env_config": {"vehicle": "romeo-3r"}}))
        with pytest.raises(ValueError, match="trained for vehicle 'romeo-3r'"):
            LearnedAgent(ppo_policy, "car")
        sidecar.write_text(json.dumps({"algo": "ppo", "epochs": 3}))
        with pytest.raises(ValueError, match="unknown key"):
            LearnedAgent(ppo_policy, "car")
    finally:
        sidecar.unlink()


def test_learned_agent_bad_files(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        LearnedAgent(tmp_path / "none.zip")
    junk = tmp_path / "junk.zip"
    junk.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="not a stable-baselines3 model"):
        LearnedAgent(junk)


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_off_policy_algorithms_are_detected(algo, tmp_path):
    import stable_baselines3 as sb3

    env = gym.make("park_env/ParallelParking-v0", config={"vehicle": "car"})
    cls = {"sac": sb3.SAC, "td3": sb3.TD3}[algo]
    model = cls("MlpPolicy", env, learning_starts=10, buffer_size=100, device="cpu", seed=0)
    path = tmp_path / f"{algo}.zip"
    model.save(path)
    assert detect_algorithm(path) == algo
    agent = LearnedAgent(path, "car")
    obs, info = env.reset(seed=0)
    agent.reset(obs, info)
    assert np.all(np.abs(agent.act(obs)) <= 1.0)


def test_below_the_one_shot_limit_the_baseline_drives_the_multi_move_plan():
    from park_env.task.suites import sample_episode, train_seed

    spec = sample_episode(np.random.default_rng(train_seed(0)), "car", "narrow")
    assert spec.plan.outcome is Outcome.MULTI_MOVE
    with pytest.raises(ValueError, match="no two-arc manoeuvre"):
        two_arc_reference(spec.plan)
    path, speed = DiscontinuousAgent("car").reference(spec.plan)
    assert path is spec.plan.path and speed == spec.plan.speed
