"""How a policy's episodes end, by the kind of plan the expert has for the scene.

The benchmark's metrics say whether an episode parked; this says how the others ended, so that
a method's failures can be told apart (and a change aimed at one kind checked against it):

=============  ===============================================================================
ending         the episode ...
=============  ===============================================================================
parked         met the success tolerance (``success``)
collision      touched an obstacle
near_goal      ran out of time within :data:`NEAR_GOAL` × L of the goal pose (outside the
               tolerance, or inside it but never stopped)
speed_cycle    ran out of time farther away, its speed changing sign every step for the last
               :data:`TAIL` steps (a deterministic policy whose speed command mirrors the
               measured speed near rest: it stays on the spot)
halt           ran out of time farther away, at rest for the last :data:`TAIL` steps
moving         ran out of time farther away, still driving
=============  ===============================================================================

Each episode is also labelled with the outcome of its expert plan (``continuous``,
``reduced_speed``, ``discontinuous``: :class:`park_env.core.planner.PlanOutcome`), since the
plans that stop to steer at rest or slow down are where the free task's policies fail.
Episodes are those of the evaluation (``sample_episode(default_rng(seed(i)))``) with the
validation seeds by default: failure analysis is model selection's business, and the held-out
scenes stay for the reported results.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import park_env  # noqa: F401  (registers the ids)
from agents.base import Agent
from park_env.task.suites import sample_episode, validation_seed

ENDINGS = ("parked", "collision", "near_goal", "speed_cycle", "halt", "moving")
NEAR_GOAL = 0.15  # × L: within this of the goal an episode that ran out of time "nearly" parked
TAIL = 20  # steps: how long the end of an episode is looked at
REST_SPEED = 0.01  # m/s: at rest below this (the success tolerance's stopped speed)


@dataclass(frozen=True)
class EpisodeEnding:
    """One episode: its index, its expert plan's outcome, how it ended, and the distance (m)
    from the final pose to the goal pose."""

    episode: int
    plan_outcome: str
    ending: str
    goal_distance: float


def classify(
    success: bool, collision: bool, goal_distance: float, length: float, speeds: np.ndarray
) -> str:
    """The ending (:data:`ENDINGS`) of an episode from its outcome flags, the final distance to
    the goal (m), the vehicle length (m) and the speeds (m/s) of its steps, the last last."""
    if success:
        return "parked"
    if collision:
        return "collision"
    if goal_distance <= NEAR_GOAL * length:
        return "near_goal"
    tail = np.asarray(speeds, dtype=float)[-TAIL:]
    if len(tail) == TAIL:
        moving = np.abs(tail) >= REST_SPEED
        if np.all(moving) and np.all(np.sign(tail[1:]) != np.sign(tail[:-1])):
            return "speed_cycle"
        if not np.any(moving):
            return "halt"
    return "moving"


def episode_endings(
    agent: Agent,
    episodes: int,
    suite: str = "standard",
    seed: Callable[[int], int] = validation_seed,
) -> list[EpisodeEnding]:
    """``agent`` driving ``episodes`` episodes of ``suite`` (episode i from ``seed(i)``)."""
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise ValueError(f"episodes must be an integer >= 1, got {episodes!r}")
    agent.check()
    config = {"vehicle": agent.vehicle, "suite": suite, **agent.env_config}
    env = gym.make(agent.env_id, config=config)
    base = env.unwrapped
    length = base.task.vehicle.length  # type: ignore[attr-defined]
    out = []
    try:
        for i in range(episodes):
            spec = sample_episode(np.random.default_rng(seed(i)), agent.vehicle, suite)
            obs, info = env.reset(options={"episode": spec})
            agent.reset(obs, info)
            speeds: list[float] = []
            done = False
            while not done:
                obs, _, terminated, truncated, info = env.step(agent.act(obs))
                done = terminated or truncated
                speeds.append(float(base.state.kin[0, 3]))  # type: ignore[attr-defined]
            x, y = base.state.kin[0, :2]  # type: ignore[attr-defined]
            distance = float(np.hypot(x, y))
            ending = classify(
                bool(info["success"]), bool(info["collision"]), distance, length, np.array(speeds)
            )
            outcome = spec.plan.outcome.value if spec.plan.outcome else "none"
            out.append(EpisodeEnding(i, outcome, ending, distance))
    finally:
        env.close()
    return out


def endings_table(named: Sequence[tuple[str, list[EpisodeEnding]]]) -> str:
    """A markdown table: per policy and plan outcome, the episodes and how many ended each way."""
    lines = [
        "| policy | plan outcome | episodes | " + " | ".join(ENDINGS) + " |",
        "|---|---|---|" + "---|" * len(ENDINGS),
    ]
    for name, endings in named:
        outcomes = [*sorted({e.plan_outcome for e in endings}), "all"]
        for outcome in outcomes:
            chosen = [e for e in endings if outcome in ("all", e.plan_outcome)]
            counts = Counter(e.ending for e in chosen)
            cells = " | ".join(str(counts.get(k, 0)) for k in ENDINGS)
            lines.append(f"| `{name}` | {outcome} | {len(chosen)} | {cells} |")
    return "\n".join(lines) + "\n"
