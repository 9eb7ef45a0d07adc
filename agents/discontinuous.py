"""The discontinuous baseline: the two-arc manoeuvre driven with stops, as in the seed.

The path is the straight along the driving line from the scene's start pose to the reversing
point P2 = (Lp, Δy), then the plan's two-arc manoeuvre P2 → P1 → P0 (arcs of constant curvature,
``plan.two_arc_path``), followed at the vehicle's cruise speed by the same tracker as the
expert. The tracker stops wherever the curvature jumps (at P2, where the gear changes too, and
at P1), steers at rest to the next arc's curvature and drives on: the seed's stop-and-steer
manoeuvre (its Fig. 19(b)). Where the planner itself fell back to the two-arc manoeuvre, this
agent and the expert drive the same path. Below the one-shot limit (the ``narrow`` suite) there
is no two-arc manoeuvre; there it drives the plan's multi-move path, as the expert does.
"""

from __future__ import annotations

from agents.expert import TrackingAgent
from park_env.core.delta import Outcome
from park_env.core.path import PathSamples, concatenate
from park_env.core.planner import Plan, approach_path


def two_arc_reference(plan: Plan) -> PathSamples:
    """Approach straight then the plan's two-arc manoeuvre, as one path from the start pose."""
    if plan.manoeuvre is None or plan.two_arc_path is None:
        raise ValueError(f"the plan has no two-arc manoeuvre: {plan.reason}")
    return concatenate(approach_path(plan.scene, plan.manoeuvre.lp), plan.two_arc_path)


class DiscontinuousAgent(TrackingAgent):
    """The plan's two-arc manoeuvre with stop-and-steer at every curvature jump."""

    name = "discontinuous"

    def reference(self, plan: Plan) -> tuple[PathSamples, float]:
        if plan.outcome is Outcome.MULTI_MOVE:  # no two-arc manoeuvre: the expert's path
            return super().reference(plan)
        return two_arc_reference(plan), plan.scene.vehicle.cruise_speed
