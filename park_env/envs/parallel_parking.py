"""``park_env/ParallelParking-v0``: park a car-like vehicle in a parallel slot.

Description
-----------
The ego vehicle starts stopped on the driving line beside a row of parked cars and must reach
the goal pose in the slot between two of them: rear-axle midpoint at the origin, heading 0,
stopped. The vehicle follows the rear-axle kinematics of the seed paper on highway-env's vehicle
model (:class:`park_env.sim.hw_vehicle.ParkingVehicle` shares the same step), with a steering
angle limit, a steering-rate limit and, in the ``disturbed`` suite, actuator lags and a
wheelbase that differs from the planner's model. Scenes come from a seeded suite
(:mod:`park_env.suites`); every scene has a feasible expert plan (the β-spline planner).

Action space
------------
``Box(-1, 1, (2,), float32)``: ``a[0] · v_max`` is the target speed (m/s; negative: reverse;
``v_max`` = config ``max_speed``, default the preset's cruise speed), ``a[1] · φ̇max`` the
steering-rate command (rad/s). The actuator saturates at its physical limits (recorded in the
``steer_rate_sat`` metric). An action outside [−1, 1] or not finite raises ``ValueError``.

Observation space
-----------------
``Box(-inf, inf, (12 + S,), float32)``: ego pose relative to the goal, speed, steering angle,
six scene features and S range-sensor readings (layout in :mod:`park_env.sim.sensors`); the
exact list is in :mod:`park_env.envs.batch`.

Rewards
-------
Per step: ``progress × (decrease of the goal distance, m)`` where the goal distance is
``|(x, y)| + L/2 · |θ|``; ``− time_penalty × dt``; ``− curvature_change × |Δκ|`` (m⁻¹);
``+ goal_bonus`` on success; ``− collision_penalty`` on a collision; with
``reward.reference_shaping`` > 0 (default 0 here), ``− reference_shaping × e_y × dt`` for the
lateral distance e_y (m) to the expert's reference path. Weights: :class:`RewardWeights`.

Episode end
-----------
Terminated on success (the contract's tolerance: 0.10 m longitudinal, 0.05 m lateral, 2°,
stopped, no collision) or on a collision (``terminate_on_collision``). Truncated after
``max_episode_steps`` policy steps (default from the suite's time limit:
``ceil(time_limit × policy_frequency)``; 10 Hz policy).

Info
----
``is_success`` and ``collided`` (during this step) every step; at the episode end every
metric of the contract (``success``, ``collision``, ``time``, ``path_length``, ``stops``,
``dry_steer``, ``max_curv_rate``, ``steer_rate_sat``, ``track_err`` {max, rms}, ``final_err``
{long, lat, heading}; definitions in ``docs/metrics.md``). ``reset`` returns the episode
spec and the expert plan in its info.

Arguments
---------
``gym.make("park_env/ParallelParking-v0", config={...}, render_mode=None|"rgb_array"|"human")``;
``config`` keys are those of :class:`park_env.envs.config.EnvConfig`, nested dicts for
``reward`` and ``success``. ``reset(options={"episode": EpisodeSpec})`` replays a given episode.

Version history
---------------
* v0: initial version.
"""

from __future__ import annotations

from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from park_env.envs.batch import (
    BatchState,
    StepResult,
    TaskParams,
    advance,
    observe,
    reset_scenes,
)
from park_env.envs.config import EnvConfig
from park_env.render import RENDER_MODES, ParkingRenderer
from park_env.sim.kinematics import HEADING, STEER, X, Y
from park_env.suites import EpisodeSpec, sample_episode

ObsType = np.ndarray


def check_action(action: Any, size: int = 2) -> np.ndarray:
    """The action as a float array, or ``ValueError`` naming what is wrong with it."""
    a = np.asarray(action, dtype=float)
    if a.shape != (size,):
        raise ValueError(f"action must have shape ({size},), got {a.shape}: {action!r}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"action must be finite, got {action!r}")
    if np.any(np.abs(a) > 1.0):
        raise ValueError(f"action must lie in [-1, 1], got {action!r}")
    return a


def episode_info(result: StepResult, metrics: dict[str, float]) -> dict[str, Any]:
    """The contract's metrics as they appear in ``info`` at the end of an episode."""
    return {
        "success": bool(metrics["success"]),
        "collision": bool(metrics["collision"]),
        "time": metrics["time"],
        "path_length": metrics["path_length"],
        "stops": int(metrics["stops"]),
        "dry_steer": metrics["dry_steer"],
        "max_curv_rate": metrics["max_curv_rate"],
        "steer_rate_sat": metrics["steer_rate_sat"],
        "track_err": {"max": metrics["track_err_max"], "rms": metrics["track_err_rms"]},
        "final_err": {
            "long": metrics["final_err_long"],
            "lat": metrics["final_err_lat"],
            "heading": metrics["final_err_heading"],
        },
        "metrics": metrics,
    }


class ParallelParkingEnv(gym.Env[np.ndarray, np.ndarray]):
    """Free parallel parking (see the module docstring)."""

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10}  # noqa: RUF012
    # What distinguishes the variants (overridden by the subclasses).
    default_overrides: ClassVar[dict[str, Any]] = {"reward": {"reference_shaping": 0.0}}
    with_reference_observation: ClassVar[bool] = False
    progress_along_reference: ClassVar[bool] = False

    def __init__(self, config: dict[str, Any] | None = None, render_mode: str | None = None):
        base = EnvConfig.from_overrides(None, self.default_overrides)
        self.config = EnvConfig.from_overrides(base, config or {})
        self.task = TaskParams.from_config(self.config)
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode must be one of {RENDER_MODES} or None, got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": round(self.config.policy_frequency)}
        self.action_space = spaces.Box(-1.0, 1.0, (self.action_size,), dtype=np.float32)
        size = self.task.base_size + (
            self.task.reference_size if self.with_reference_observation else 0
        )
        self.observation_space = spaces.Box(-np.inf, np.inf, (size,), dtype=np.float32)
        self.state = BatchState(1, self.task)
        self.episode: EpisodeSpec | None = None
        self._trace: list[tuple[float, float]] = []
        self._renderer: ParkingRenderer | None = None

    # -- hooks for the variants ----------------------------------------------------------------
    action_size: ClassVar[int] = 2

    def _commands(self, action: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
        """(speed m/s, steering rate rad/s) arrays of shape (1,), and extra info."""
        speed, rate = self.config.command_from_action(action[None, :])
        return speed, rate, {}

    @property
    def expert_drives(self) -> bool:
        return False

    # -- gymnasium API -----------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = options or {}
        unknown = sorted(set(options) - {"episode"})
        if unknown:
            raise ValueError(f"unknown reset option(s) {unknown}; known: ['episode']")
        episode = options.get("episode")
        if episode is None:
            episode = sample_episode(self.np_random, self.config.vehicle, self.config.suite)
        elif not isinstance(episode, EpisodeSpec):
            raise ValueError(f"options['episode'] must be an EpisodeSpec, got {episode!r}")
        self.episode = episode
        reset_scenes(self.state, self.task, np.array([0]), [episode])
        self._trace = [(episode.start_pose[0], episode.start_pose[1])]
        info = {"is_success": False, "episode": episode.to_dict(), "plan": episode.plan}
        return self._observation(), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.episode is None:
            raise RuntimeError("call reset() before step()")
        a = check_action(action, self.action_size)
        speed, rate, extra = self._commands(a)
        result = advance(
            self.state,
            speed,
            rate,
            self.task,
            progress_along_reference=self.progress_along_reference,
            reference_shaping=self.config.reward.reference_shaping > 0,
            expert_drives=self.expert_drives,
        )
        k = self.state.kin[0]
        self._trace.append((float(k[X]), float(k[Y])))
        terminated, truncated = bool(result.terminated[0]), bool(result.truncated[0])
        info: dict[str, Any] = {
            "is_success": bool(result.success[0]),
            "collided": bool(result.collision[0]),
            **extra,
        }
        if terminated or truncated:
            info.update(episode_info(result, self.state.metrics.episode_metrics(0)))
        if self.render_mode == "human":
            self.render()
        return self._observation(), float(result.reward[0]), terminated, truncated, info

    def _observation(self) -> np.ndarray:
        return observe(self.state, self.task, self.with_reference_observation)[0]

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to make()")
            return None
        if self.episode is None:
            raise RuntimeError("call reset() before render()")
        if self._renderer is None:
            self._renderer = ParkingRenderer(
                self.render_mode, self.config.render_width, self.config.render_height
            )
        k = self.state.kin[0]
        plan_path = self.episode.plan.path
        reference = None if plan_path is None else np.stack([plan_path.x, plan_path.y], axis=1)
        return self._renderer.render(
            self.episode.scene,
            np.array([k[X], k[Y], k[HEADING]]),
            float(k[STEER]),
            reference_xy=reference,
            trace_xy=np.array(self._trace),
            vehicle=self.episode.plant_vehicle,
        )

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
