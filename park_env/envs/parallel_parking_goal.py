"""Goal-conditioned parallel parking, for SB3's HER: ``park_env/ParallelParkingGoal-v0`` and
``park_env/ParallelParkingTrackGoal-v0``.

Description
-----------
The free and the tracking tasks with a ``Dict`` observation in gymnasium-robotics style:
``observation`` (the underlying env's vector), ``achieved_goal`` (the ego pose as
``x/L, y/L, cos θ, sin θ``) and ``desired_goal`` (the goal pose in the same form, always
``(0, 0, 1, 0)`` in the scene frame; HER relabels it with poses reached later).

Rewards
-------
``compute_reward(achieved_goal, desired_goal, info)`` works on single goals and on batches
``(B, 4)`` and is the step reward:

    − progress × d(achieved, desired) − collision_penalty × collided + goal_bonus × reached

with d the pose distance ``|Δx| + |Δy| + L/2 · |Δθ|`` (m) and *reached* the contract's
position and heading tolerance in the desired pose's frame (speed is not part of a goal, so
*reached* does not require the vehicle to be stopped; ``info["is_success"]`` does).
``collided`` comes from ``info["collided"]`` (absent: False).

Episode end and info
--------------------
As in the underlying env.

Version history
---------------
* v0: initial version.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.envs.parallel_parking_track import ParallelParkingTrackEnv

GOAL_SIZE = 4


class GoalConditionedMixin:
    """Turns a parking env into a goal-conditioned one (see the module docstring)."""

    observation_space: spaces.Space[Any]
    task: Any
    state: Any

    def __init__(self, config: dict[str, Any] | None = None, render_mode: str | None = None):
        super().__init__(config, render_mode)  # type: ignore[call-arg]
        inner = self.observation_space
        goal = spaces.Box(-np.inf, np.inf, (GOAL_SIZE,), dtype=np.float32)
        self.observation_space = spaces.Dict(
            {"observation": inner, "achieved_goal": goal, "desired_goal": goal}
        )

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> Any:
        obs, info = super().reset(seed=seed, options=options)  # type: ignore[misc]
        return self._wrap(obs, self.state.poses[0]), info

    def step(self, action: Any) -> Any:
        obs, _, terminated, truncated, info = super().step(action)  # type: ignore[misc]
        goal_obs = self._wrap(obs, self.state.poses[0])
        reward = self.compute_reward(goal_obs["achieved_goal"], goal_obs["desired_goal"], info)
        return goal_obs, float(reward), terminated, truncated, info

    def _pose_goal(self, pose: np.ndarray) -> np.ndarray:
        length = self.task.vehicle.length
        x, y, th = pose[..., 0], pose[..., 1], pose[..., 2]
        return np.stack([x / length, y / length, np.cos(th), np.sin(th)], axis=-1).astype(
            np.float32
        )

    def _wrap(self, obs: np.ndarray, pose: np.ndarray) -> dict[str, np.ndarray]:
        return {
            "observation": obs,
            "achieved_goal": self._pose_goal(pose),
            "desired_goal": self._pose_goal(np.zeros(3)),
        }

    def compute_reward(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        a = np.asarray(achieved_goal, dtype=float)
        d = np.asarray(desired_goal, dtype=float)
        length = self.task.vehicle.length
        w = self.task.reward
        tol = self.task.success
        dx, dy = (a[..., 0] - d[..., 0]) * length, (a[..., 1] - d[..., 1]) * length
        goal_heading = np.arctan2(d[..., 3], d[..., 2])
        dtheta = np.arctan2(a[..., 3], a[..., 2]) - goal_heading
        dtheta = (dtheta + np.pi) % (2 * np.pi) - np.pi
        c, s = np.cos(goal_heading), np.sin(goal_heading)
        along, across = dx * c + dy * s, -dx * s + dy * c
        distance = np.abs(dx) + np.abs(dy) + 0.5 * length * np.abs(dtheta)
        reached = (
            (np.abs(along) <= tol.longitudinal)
            & (np.abs(across) <= tol.lateral)
            & (np.abs(dtheta) <= tol.heading)
        )
        collided = _collided(info, a.shape[:-1])
        reward = -w.progress * distance - w.collision_penalty * collided + w.goal_bonus * reached
        return reward if reward.ndim else float(reward)


def _collided(info: Any, shape: tuple[int, ...]) -> np.ndarray:
    if info is None:
        return np.zeros(shape, dtype=bool)
    if isinstance(info, dict):
        return np.broadcast_to(np.asarray(bool(info.get("collided", False))), shape)
    flags = [bool(i.get("collided", False)) for i in np.asarray(info, dtype=object).ravel()]
    return np.asarray(flags, dtype=bool).reshape(shape)


class ParallelParkingGoalEnv(GoalConditionedMixin, ParallelParkingEnv):
    """Goal-conditioned free parallel parking."""


class ParallelParkingTrackGoalEnv(GoalConditionedMixin, ParallelParkingTrackEnv):
    """Goal-conditioned parallel parking with the expert's reference in the observation."""
