"""The adaptive expert: a plan with a wheelbase margin, tracked with the odometry's estimate.

Not the seed's method but a hand-made baseline for plants whose wheelbase differs from the
planner's model (the ``disturbed`` suite: 0.92–1.08 ×). Two changes to the expert, neither of
which needs to know the episode's plant:

* At reset it plans the scene again for a vehicle with ``margin`` × the model's wheelbase
  (default 1.08, the ``disturbed`` suite's longest), whose smallest turning radius is that much
  larger, so that the plan's curvature stays within the reach of every plant up to that
  wheelbase. Where the planner finds no such plan, it keeps the episode's own.
* Every step it tracks that plan with the wheelbase the odometry estimates, ``l / ĝ`` (the
  env's ``observe_curvature_gain`` entry, the observation's last; :mod:`park_env.sim.odometry`),
  instead of the model's ``l``. Otherwise it is the expert's tracker.

``scripts/residual_teacher.py`` measures the same two ideas, one at a time and together, as
residuals in the residual env.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from agents.base import DEFAULT_VEHICLE
from agents.expert import TrackingAgent
from park_env.core.path import PathSamples
from park_env.core.planner import Plan, PlannerConfig, plan_parking
from park_env.core.scene import Scene, SceneParams, build_scene
from park_env.envs.batch import CURVATURE_GAIN_SCALE
from park_env.envs.config import EnvConfig
from park_env.task.tracking import TrackerParams

DEFAULT_MARGIN = 1.08  # the disturbed suite's longest plant wheelbase, × the model's


def plan_for_wheelbase(scene: Scene, wheelbase: float) -> Plan:
    """The planner's one-shot plan of ``scene``'s geometry (slot, gaps, street, start) for its
    vehicle with another wheelbase (m): a plan within that vehicle's turning radius. One shot
    only: where the longer vehicle needs several moves, the model's own plan is the better bet
    (a multi-move plan takes longer than the episode's time limit allows)."""
    vehicle = scene.vehicle.with_changes(wheelbase=wheelbase)
    one_shot = PlannerConfig(multi_move=False)
    return plan_parking(build_scene(vehicle, SceneParams.from_dict(scene.to_dict())), one_shot)


class AdaptiveExpertAgent(TrackingAgent):
    """The planner with a wheelbase margin and the tracker with the estimated wheelbase."""

    name = "adaptive"

    def __init__(
        self,
        vehicle: str = DEFAULT_VEHICLE,
        margin: float = DEFAULT_MARGIN,
        tracker: TrackerParams | None = None,
    ) -> None:
        super().__init__(vehicle, tracker)
        if not (isinstance(margin, (int, float)) and math.isfinite(margin) and margin >= 1):
            raise ValueError(f"margin must be a finite number >= 1, got {margin!r}")
        self.margin = float(margin)
        self.replanned = False  # whether the current episode drives the margin's plan

    @property
    def env_config(self) -> dict[str, Any]:
        return {"observe_curvature_gain": True}

    def reference(self, plan: Plan) -> tuple[PathSamples, float]:
        self.replanned = False
        if self.margin > 1:
            margin_plan = plan_for_wheelbase(plan.scene, plan.scene.vehicle.wheelbase * self.margin)
            if margin_plan.feasible:
                plan, self.replanned = margin_plan, True
        return super().reference(plan)

    def wheelbase(self, observation: Any, config: EnvConfig) -> float:
        return odometry_wheelbase(observation, config)


def odometry_wheelbase(observation: Any, config: EnvConfig) -> float:
    """m, the wheelbase the odometry estimates, ``l / ĝ``, from the observation's last entry
    (the ``observe_curvature_gain`` entry, ``10 (ĝ − 1)``)."""
    gain = 1.0 + float(np.asarray(observation, dtype=float)[-1]) / CURVATURE_GAIN_SCALE
    return config.vehicle_params.wheelbase / gain
