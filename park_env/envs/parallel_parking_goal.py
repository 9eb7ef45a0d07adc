"""Goal-conditioned parallel parking, for SB3's HER: ``park_env/ParallelParkingGoal-v0`` and
``park_env/ParallelParkingTrackGoal-v0``.

Description
-----------
The free and the tracking tasks with a ``Dict`` observation in gymnasium-robotics style:
``observation`` (the underlying env's vector), ``achieved_goal`` (the ego pose as
``x/L, y/L, cos θ, sin θ``) and ``desired_goal`` (the goal pose in the same form, always
``(0, 0, 1, 0)`` in the scene frame; HER relabels it with poses reached later). Both goals
share one box: the position unbounded, cos θ and sin θ in [−1, 1].

``gym.make`` returns these ids without wrappers (registered with ``order_enforce=False`` and
``disable_env_checker=True``): gymnasium 1.x wrappers do not forward ``compute_reward``, which
SB3's ``check_env`` calls on the env it is given. The env enforces reset-before-step itself.

Observation space
-----------------
``Dict``:

=================  =====================================================  ===============
key                observation                                            bounds
=================  =====================================================  ===============
``observation``    the underlying env's vector (its table)                (its bounds)
``achieved_goal``  ``x/L, y/L, cos θ, sin θ`` of the ego pose             (−∞, ∞)², [−1, 1]²
``desired_goal``   the goal pose in the same form: ``(0, 0, 1, 0)``       (−∞, ∞)², [−1, 1]²
=================  =====================================================  ===============

Starting state
--------------
As the underlying env (``park_env/ParallelParking-v0`` or ``park_env/ParallelParkingTrack-v0``).

Rewards
-------
``compute_reward(achieved_goal, desired_goal, info)`` works on single goals and on batches
``(B, 4)`` and is the step reward:

    − progress × d(achieved, desired) − collision_penalty × collided + goal_bonus × reached

with d the pose distance ``|Δx| + |Δy| + L/2 · |Δθ|`` (m) and *reached* the contract's
position and heading tolerance in the desired pose's frame. Speed is not part of a goal, so by
default *reached* does not require the vehicle to be stopped (``info["is_success"]`` does);
with ``config["goal_needs_stop"]`` it does: *reached* also needs ``info["stopped"]`` (|v| below
the tolerance's ``stopped_speed``, read from the observation's speed entry; a property of the
state, so HER's relabelled goals keep it), and the bonus is paid once, at the success that ends
the episode, instead of in every step that passes through the goal box.
``collided`` comes from ``info["collided"]`` (absent: False), ``stopped`` from
``info["stopped"]`` (absent: False).

With ``config["goal_reward"] = "progress"`` the distance term is potential-based instead:
``+ progress × (d(previous, desired) − d(achieved, desired))`` with ``previous`` the achieved goal
before the step, ``info["previous_achieved_goal"]`` (required then: an info without it is an
error naming the key). Over an episode it sums to the distance closed, so a collision that ends
an episode early no longer saves the per-step distance cost that ``"distance"`` charges.

Episode end and info
--------------------
As in the underlying env; every step's info also has ``stopped`` and
``previous_achieved_goal``.

Version history
---------------
* v0: initial version.
* v0, later: the observation space declares finite bounds where they are known
  (:meth:`park_env.envs.batch.ParkingBatch.observation_bounds`); the observations are unchanged,
  so the id keeps its version (docs/reliability.md#observation-bounds).
* v0, later: ``info["stopped"]`` and the opt-in ``goal_needs_stop`` (off by default: the
  default reward is unchanged).
* v0, later: ``info["previous_achieved_goal"]`` and the opt-in ``goal_reward: "progress"``
  (the default reward is unchanged).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from park_env.core.geometry import broadcast_rows, wrapped
from park_env.core.jit import kernel
from park_env.envs.batch import TaskParams
from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.envs.parallel_parking_track import ParallelParkingTrackEnv
from park_env.task.metrics import within_pose_tolerance

GOAL_SIZE = 4
SPEED_ENTRY = 4  # v / v_max in the base observation (park_env.envs.batch)


class GoalConditionedMixin:
    """Turns a parking env into a goal-conditioned one (see the module docstring)."""

    observation_space: spaces.Space[Any]
    task: Any
    state: Any

    def __init__(self, config: dict[str, Any] | None = None, render_mode: str | None = None):
        super().__init__(config, render_mode)  # type: ignore[call-arg]
        self.observation_space = goal_observation_space(self.observation_space)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> Any:
        obs, info = super().reset(seed=seed, options=options)  # type: ignore[misc]
        goal_obs = goal_observation(obs)
        self.__dict__["_achieved"] = goal_obs["achieved_goal"]
        return goal_obs, info

    def step(self, action: Any) -> Any:
        obs, _, terminated, truncated, info = super().step(action)  # type: ignore[misc]
        goal_obs = goal_observation(obs)
        info["stopped"] = bool(stopped(obs, self.task))
        info["previous_achieved_goal"] = self.__dict__["_achieved"]
        self.__dict__["_achieved"] = goal_obs["achieved_goal"]
        reward = self.compute_reward(goal_obs["achieved_goal"], goal_obs["desired_goal"], info)
        return goal_obs, float(reward), terminated, truncated, info

    def compute_reward(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        a = np.asarray(achieved_goal, dtype=float)
        lead = a.shape[:-1]
        params = self._reward_params()
        previous = _info_goals(info, lead) if params[PROGRESS_ENTRY] > 0 else a
        return goal_reward(
            a,
            desired_goal,
            _info_flags(info, "collided", lead),
            _info_flags(info, "stopped", lead),
            params,
            previous,
        )

    def _reward_params(self) -> np.ndarray:
        params = self.__dict__.get("_goal_reward_params")
        if params is None:
            params = goal_reward_params(self.task)
            self.__dict__["_goal_reward_params"] = params
        return params


def goal_reward_params(task: TaskParams) -> np.ndarray:
    """The task's numbers that :func:`goal_reward` needs, in the kernel's order."""
    w, tol = task.reward, task.success
    return np.array(
        [
            task.vehicle.length,
            w.progress,
            w.collision_penalty,
            w.goal_bonus,
            tol.longitudinal,
            tol.lateral,
            tol.heading,
            1.0 if task.goal_needs_stop else 0.0,
            1.0 if task.goal_reward == "progress" else 0.0,
        ]
    )


PROGRESS_ENTRY = 8  # of goal_reward_params: 1 for the potential-based distance term


def stopped(obs: np.ndarray, task: TaskParams) -> np.ndarray:
    """Per observation row: the vehicle at rest, |v| < the tolerance's ``stopped_speed``."""
    speed = np.abs(np.asarray(obs, dtype=float)[..., SPEED_ENTRY]) * task.max_speed
    return speed < task.success.stopped_speed


def goal_reward(
    achieved: Any,
    desired: Any,
    collided: Any,
    at_rest: Any,
    params: np.ndarray,
    previous: Any = None,
) -> Any:
    """The goal reward (module docstring) of goals broadcast together: rows ``(..., 4)`` and
    collision and stopped flags of their leading shape; a float for single goals.
    ``previous``: the achieved goals before the step (the potential-based term; None: the
    achieved goals, which that term needs only where it is on)."""
    a = np.asarray(achieved, dtype=float)
    d = np.asarray(desired, dtype=float)
    p = a if previous is None else np.asarray(previous, dtype=float)
    hit = np.asarray(collided, dtype=bool)
    rest = np.asarray(at_rest, dtype=bool)
    lead = np.broadcast_shapes(a.shape[:-1], d.shape[:-1], p.shape[:-1], hit.shape, rest.shape)
    out = np.empty(math.prod(lead))
    _goal_reward_rows(
        broadcast_rows(a, lead, 1),
        broadcast_rows(d, lead, 1),
        broadcast_rows(p, lead, 1),
        broadcast_rows(hit, lead, 0),
        broadcast_rows(rest, lead, 0),
        params,
        out,
    )
    reward = out.reshape(lead)
    return reward if reward.ndim else float(reward)


def goal_observation_space(inner: spaces.Space[Any]) -> spaces.Dict:
    """The ``Dict`` space over the observation space ``inner``; both goals share one box
    (HER puts achieved goals in ``desired_goal``): position unbounded, cos θ and sin θ in
    [−1, 1]."""
    goal = spaces.Box(
        np.array([-np.inf, -np.inf, -1, -1], np.float32),
        np.array([np.inf, np.inf, 1, 1], np.float32),
        dtype=np.float32,
    )
    return spaces.Dict({"observation": inner, "achieved_goal": goal, "desired_goal": goal})


# The desired goal: the goal pose (0, 0, 0) as x/L, y/L, cos θ, sin θ.
_GOAL = np.array([0.0, 0.0, 1.0, 0.0], dtype=np.float32)


def goal_observation(obs: np.ndarray) -> dict[str, np.ndarray]:
    """The goal observation of one observation or a batch ``(N, D)``; the achieved goal is the
    ego pose that leads the observation."""
    return {
        "observation": obs,
        "achieved_goal": obs[..., :GOAL_SIZE].copy(),
        "desired_goal": np.broadcast_to(_GOAL, (*obs.shape[:-1], GOAL_SIZE)).copy(),
    }


@kernel
def _pose_distance(a: np.ndarray, d: np.ndarray, length: float) -> float:
    """|Δx| + |Δy| + L/2 · |Δθ| between goal rows ``a`` and ``d`` (x/L, y/L, cos θ, sin θ)."""
    dtheta = wrapped(np.arctan2(a[3], a[2]) - np.arctan2(d[3], d[2]))
    return (abs(a[0] - d[0]) + abs(a[1] - d[1]) + 0.5 * abs(dtheta)) * length


@kernel
def _goal_reward_rows(
    achieved: np.ndarray,
    desired: np.ndarray,
    previous: np.ndarray,
    collided: np.ndarray,
    at_rest: np.ndarray,
    params: np.ndarray,
    out: np.ndarray,
) -> None:
    """:meth:`GoalConditionedMixin.compute_reward` of every row (rows ``j % rows``)."""
    length, progress, collision_penalty, goal_bonus = params[0], params[1], params[2], params[3]
    tolerance, needs_stop = params[4:7], params[7]  # longitudinal, lateral, heading
    potential = params[PROGRESS_ENTRY] > 0
    na, nd, nc, nr = achieved.shape[0], desired.shape[0], collided.shape[0], at_rest.shape[0]
    npv = previous.shape[0]
    for j in range(out.shape[0]):
        a, d = achieved[j % na], desired[j % nd]
        dx, dy = (a[0] - d[0]) * length, (a[1] - d[1]) * length
        goal_heading = np.arctan2(d[3], d[2])
        dtheta = wrapped(np.arctan2(a[3], a[2]) - goal_heading)
        c, s = np.cos(goal_heading), np.sin(goal_heading)
        along, across = dx * c + dy * s, -dx * s + dy * c
        distance = _pose_distance(a, d, length)
        if potential:
            term = progress * (_pose_distance(previous[j % npv], d, length) - distance)
        else:
            term = -progress * distance
        reached = within_pose_tolerance(along, across, dtheta, tolerance)
        if needs_stop > 0 and not at_rest[j % nr]:
            reached = False
        hit = 1.0 if collided[j % nc] else 0.0
        bonus = 1.0 if reached else 0.0
        out[j] = term - collision_penalty * hit + goal_bonus * bonus


def _info_flags(info: Any, key: str, shape: tuple[int, ...]) -> np.ndarray:
    """``info[key]`` of one info or of an array of them (absent: False)."""
    if info is None:
        return np.array(False)
    if isinstance(info, dict):
        return np.array(bool(info.get(key, False)))
    flags = [bool(i.get(key, False)) for i in np.asarray(info, dtype=object).ravel()]
    return np.asarray(flags, dtype=bool).reshape(shape)


def _info_goals(info: Any, shape: tuple[int, ...]) -> np.ndarray:
    """``info["previous_achieved_goal"]`` of one info or of an array of them, ``shape + (4,)``;
    ``ValueError`` naming the key where an info lacks it."""
    key = "previous_achieved_goal"
    infos = [info] if isinstance(info, dict) else list(np.asarray(info, dtype=object).ravel())
    rows = []
    for i in infos:
        if not isinstance(i, dict) or key not in i:
            got = sorted(i) if isinstance(i, dict) else repr(i)
            raise ValueError(
                f"goal_reward='progress' needs info[{key!r}] (the achieved goal before the "
                f"step), which the goal envs' step infos carry; got an info with keys {got}"
            )
        rows.append(np.asarray(i[key], dtype=float))
    return np.stack(rows).reshape(*shape, GOAL_SIZE)


class ParallelParkingGoalEnv(GoalConditionedMixin, ParallelParkingEnv):
    """Goal-conditioned free parallel parking."""


class ParallelParkingTrackGoalEnv(GoalConditionedMixin, ParallelParkingTrackEnv):
    """Goal-conditioned parallel parking with the expert's reference in the observation."""
