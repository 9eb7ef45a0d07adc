"""The behaviour-cloning teachers of :mod:`agents.teachers` on the real batched envs."""

from __future__ import annotations

import numpy as np
import pytest

from agents.bc import collect
from agents.teachers import ExpertLabeller, ReplanLabeller, labeller_for
from agents.train_config import BCConfig, config_from_dict
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import eval_seed

FREE, TRACK, RESIDUAL = (
    "park_env/ParallelParking-v0",
    "park_env/ParallelParkingTrack-v0",
    "park_env/ParallelParkingResidual-v0",
)
CONFIG = {"suite": "standard", "observe_parked_size": True}


def test_on_the_plan_the_replanning_teacher_is_the_tracker():
    """Driving its own labels, the expert keeps to its plan: no take-over, the tracker's labels
    and its episodes (every one parked)."""
    tracked = collect(_env(8), 8, 0.99)
    replanned = collect(_env(8), 8, 0.99, teacher="replan")
    np.testing.assert_array_equal(replanned.expert_actions, tracked.expert_actions)
    np.testing.assert_array_equal(replanned.observations, tracked.observations)
    assert replanned.teacher_replans == 0 and replanned.success_rate == 1.0


def test_beside_the_goal_it_corrects_and_parks():
    """A vehicle at rest 8 cm across the goal (outside the 5 cm tolerance): the tracker's label
    drives back toward its plan's start; the re-planning teacher plans a correction from there,
    and driving its labels parks the vehicle."""
    env = _env(1)
    env.reset()
    state = env.scenes.batch.state
    state.kin[0] = [0.0, 0.08, 0.0, 0.0, 0.0]  # x, y (goal frame), heading, speed, steering
    teacher = ReplanLabeller(env)
    tracker = ExpertLabeller(env)
    assert not np.allclose(teacher.actions(), tracker.actions())
    agent = teacher.agents[0]
    assert agent is not None and [p.trigger for p in agent.plans] == ["initial", "correction"]
    for _ in range(env.scenes.batch.task.max_episode_steps):
        _, _, dones, infos = env.step(teacher.actions())
        if dones[0]:
            break
    assert dones[0] and infos[0]["success"] and not infos[0]["collision"]
    teacher.restart(np.array([0]))
    assert teacher.replans == 1 and teacher.agents[0] is None
    env.close()


def test_teacher_names_and_tasks_are_checked():
    env = _env(1)
    with pytest.raises(ValueError, match="unknown teacher 'oracle'"):
        labeller_for(env, "oracle")
    for env_id in (TRACK, RESIDUAL):
        other = ParkingVecEnv(env_id, 1, {"suite": "standard"})
        with pytest.raises(ValueError, match="labels the free task only"):
            labeller_for(other, "replan")
        other.close()
    with pytest.raises(ValueError, match=r"bc\.teacher"):
        BCConfig(teacher="oracle")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="replan labels the free env only"):
        config_from_dict(
            {"name": "t", "algo": "ppo", "env_id": TRACK, "bc": {"teacher": "replan"}}, "config"
        )
    env.close()


def _env(n: int) -> ParkingVecEnv:
    env = ParkingVecEnv(FREE, n, CONFIG)
    env.seed(eval_seed(0))
    return env
