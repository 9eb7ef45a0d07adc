"""The expert: the planner's path tracked by :func:`park_env.task.tracking.track`.

At reset the agent takes the episode's expert plan (``info["plan"]``, a
:class:`park_env.core.planner.Plan`) and follows its path at the plan's speed. Every step it
reads its pose, speed and steering angle from the observation's first six entries (never from
the env's internals), asks the tracker for a speed (m/s) and steering-rate (rad/s) command —
curvature feed-forward, lateral and heading feedback, the rate limit, stops at gear changes and
curvature jumps — and scales them to the normalised action.

The plan is made once, from the scene's start pose; the agent does not re-plan from the actual
pose during the episode (the tracker's feedback absorbs the deviations).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from agents.base import DEFAULT_VEHICLE, Agent, actuator_of, state_from_observation
from park_env.core.path import PathSamples
from park_env.core.planner import Plan
from park_env.envs.config import EnvConfig, ResolvedEnvConfig
from park_env.task.tracking import ReferenceBatch, TrackerParams, TrackerState, track

SPEED_ROUNDING = 1e-9  # relative: a command this far beyond v_max is rounding, not a request


class TrackingAgent(Agent):
    """Tracks a reference path derived from the episode's plan (see :meth:`reference`)."""

    def __init__(
        self,
        vehicle: str = DEFAULT_VEHICLE,
        tracker: TrackerParams | None = None,
        speed: float | None = None,
    ) -> None:
        super().__init__(vehicle)
        if speed is not None and not (
            isinstance(speed, (int, float)) and np.isfinite(speed) and speed > 0
        ):
            raise ValueError(f"speed must be a finite number > 0 m/s, got {speed!r}")
        self.tracker_params = tracker or TrackerParams()
        self.speed_override = speed
        self._config: ResolvedEnvConfig | None = None
        self._reference: ReferenceBatch | None = None
        self._tracker = TrackerState.start(1)

    def reference(self, plan: Plan) -> tuple[PathSamples, float]:
        """The path to follow and its speed (m/s); the expert follows the plan itself."""
        assert plan.path is not None and plan.speed is not None
        return plan.path, plan.speed

    def wheelbase(self, observation: Any, config: EnvConfig) -> float:
        """m, the wheelbase the tracker assumes: the model's (the config's vehicle)."""
        return config.vehicle_params.wheelbase

    def reset(self, observation: Any, info: dict[str, Any]) -> None:
        plan = info.get("plan")
        if not isinstance(plan, Plan):
            raise ValueError(f"{self.name}: reset info must hold the episode's plan, got {plan!r}")
        if not plan.feasible or plan.path is None or plan.speed is None:
            raise ValueError(f"{self.name}: the episode's plan is infeasible: {plan.reason}")
        config = self.config()  # the suite does not change the observation's scales
        path, speed = self.reference(plan)
        if self.speed_override is not None:
            speed = self.speed_override
        if speed > config.max_speed * (1 + SPEED_ROUNDING):
            raise ValueError(
                f"{self.name}: reference speed {speed!r} m/s exceeds the env's max_speed "
                f"{config.max_speed!r} m/s"
            )
        self._config = config
        self._reference = ReferenceBatch.from_paths([path], [speed])
        self._tracker = TrackerState.start(1)

    def act(self, observation: Any) -> np.ndarray:
        if self._config is None or self._reference is None:
            raise RuntimeError(f"{self.name}: call reset() before act()")
        config = self._config
        v = config.vehicle_params
        state = state_from_observation(observation, config)[None, :]
        speed, rate, self._tracker, _ = track(
            state,
            self._reference,
            self._tracker,
            self.wheelbase(observation, config),
            v.max_steer,
            v.max_steer_rate,
            actuator_of(config).max_accel,
            self.tracker_params,
        )
        action = np.array([speed[0] / config.max_speed, rate[0] / v.max_steer_rate])
        # The tracker keeps within both limits; only rounding can step past ±1.
        return np.clip(action, -1.0, 1.0)


class ExpertAgent(TrackingAgent):
    """The planner's plan (β-spline, or the two-arc fallback) tracked at the plan's speed.

    ``speed`` overrides the plan's speed (m/s), e.g. to drive a reduced-speed plan at the
    cruise speed as the seed's Fig. 17(b) did.
    """

    name = "expert"
