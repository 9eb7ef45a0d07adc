"""The adaptive expert (agents.adaptive): a plan with a wheelbase margin, tracked with the
odometry's wheelbase estimate, driven through the evaluation's own episode runner."""

from __future__ import annotations

import gymnasium as gym
import pytest

from agents.adaptive import AdaptiveExpertAgent
from agents.evaluate import env_overrides, episode_spec, make_agent, run_episode
from agents.expert import ExpertAgent


def outcome(agent, suite: str, episode: int) -> dict:
    seed, spec = episode_spec(0, episode, agent.vehicle, suite)
    env = gym.make(agent.env_id, config=env_overrides(agent, suite))
    log = run_episode(agent, env, spec, suite, episode, seed)
    env.close()
    return log.meta["outcome"]


def test_it_is_a_builtin_agent_with_the_gain_entry():
    agent = make_agent("adaptive")
    assert isinstance(agent, AdaptiveExpertAgent)
    assert agent.env_config == {"observe_curvature_gain": True}


@pytest.mark.parametrize("bad", [0.9, float("nan"), "1.1"])
def test_bad_margin_is_named(bad):
    with pytest.raises(ValueError, match="margin must be a finite number >= 1"):
        AdaptiveExpertAgent(margin=bad)


def test_without_margin_and_mismatch_it_drives_the_experts_episode():
    # standard: plant = model, so the estimate stays 1 and, with no margin, the plan is the same
    expert = outcome(ExpertAgent(), "standard", 0)
    adaptive_agent = AdaptiveExpertAgent(margin=1.0)
    adaptive = outcome(adaptive_agent, "standard", 0)
    assert not adaptive_agent.replanned
    assert adaptive["success"] and adaptive["steps"] == expert["steps"]


@pytest.mark.parametrize("episode", [50, 73, 75])  # disturbed scenes the expert misses
def test_it_parks_disturbed_scenes_the_expert_misses(episode):
    assert not outcome(ExpertAgent(), "disturbed", episode)["success"]
    agent = AdaptiveExpertAgent()
    result = outcome(agent, "disturbed", episode)
    assert result["success"] and not result["collision"]
    assert agent.replanned
