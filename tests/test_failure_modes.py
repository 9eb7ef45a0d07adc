"""How episodes end (:mod:`agents.failure_modes`): the rules, and real episodes of agents."""

from __future__ import annotations

import numpy as np
import pytest

from agents.base import Agent
from agents.expert import ExpertAgent
from agents.failure_modes import TAIL, classify, endings_table, episode_endings

L = 2.0


def test_rules_in_order():
    still, cycle = np.zeros(TAIL), 0.02 * (-1.0) ** np.arange(TAIL)
    assert classify(True, True, 5.0, L, still) == "parked"
    assert classify(False, True, 0.1, L, still) == "collision"
    assert classify(False, False, 0.1, L, cycle) == "near_goal"
    assert classify(False, False, 3.0, L, cycle) == "speed_cycle"
    assert classify(False, False, 3.0, L, still) == "halt"
    assert classify(False, False, 3.0, L, np.full(TAIL, -0.1)) == "moving"
    assert classify(False, False, 3.0, L, still[:5]) == "moving"  # too short to tell


class Standing(Agent):
    name = "standing"

    def reset(self, observation, info):
        pass

    def act(self, observation):
        return np.zeros(2)


class Shaking(Standing):
    """Mirrors its measured speed: the period-2 cycle of the free clones."""

    name = "shaking"

    def reset(self, observation, info):
        self.steps = 0

    def act(self, observation):
        self.steps += 1
        return np.array([0.07 if self.steps == 1 else -float(observation[4]), 0.0])


def test_real_episodes_end_as_their_drivers_drive():
    expert = episode_endings(ExpertAgent(), 2)
    assert [e.ending for e in expert] == ["parked", "parked"]
    assert all(e.goal_distance < 0.01 for e in expert)
    assert [e.ending for e in episode_endings(Standing(), 1)] == ["halt"]
    assert [e.ending for e in episode_endings(Shaking(), 1)] == ["speed_cycle"]
    table = endings_table([("expert", expert)])
    assert "| `expert` | all | 2 | 2 | 0 |" in table
    with pytest.raises(ValueError, match="episodes must be"):
        episode_endings(ExpertAgent(), 0)
