"""Online estimate of the plant's curvature gain from odometry, as batched array code.

The controller's model drives curvature ``tan φ / l`` for a steering angle φ; a plant whose
wheelbase differs (or that slips) drives ``g · tan φ / l``. Odometry (heading from a yaw-rate
sensor, travelled distance from the wheels, φ from the steering encoder) measures each step's
heading change Δθ and the heading change the model predicts,
``Δθ_model = Δs · tan φ̄ / l`` (Δs the signed distance along the mean heading, φ̄ the mean
steering angle over the step). The estimate is the least-squares gain with a prior of 1,

    ĝ = (Σ Δθ_model · Δθ + λ) / (Σ Δθ_model² + λ),    λ = PRIOR_WEIGHT rad²,

so it starts at 1, stays there while the vehicle drives straight or stands still, and
converges within a few steps of turning (without slip it is ``l / l_plant``; φ is the
actual steering angle, so a steering lag does not bias it).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from park_env.core.geometry import FloatArray
from park_env.core.jit import kernel
from park_env.sim.kinematics import HEADING, STEER, X, Y

PRIOR_WEIGHT = 1e-6  # rad²: the prior of ĝ = 1 weighs as one step turning 0.001 rad


class CurvatureGainEstimate:
    """Running least-squares sums of ``N`` vehicles' curvature gains."""

    def __init__(self, n: int, wheelbase: float) -> None:
        if not (np.isfinite(wheelbase) and wheelbase > 0):
            raise ValueError(f"wheelbase must be a finite number > 0 m, got {wheelbase!r}")
        self.wheelbase = float(wheelbase)  # m, the model's wheelbase
        self.cross = np.zeros(n)  # Σ Δθ_model · Δθ, rad²
        self.model_square = np.zeros(n)  # Σ Δθ_model², rad²

    def restart(self, index: NDArray[np.int64]) -> None:
        """New episodes in the vehicles ``index``: back to the prior."""
        self.cross[index] = 0.0
        self.model_square[index] = 0.0

    def update(self, before: FloatArray, after: FloatArray) -> None:
        """Add one step of every vehicle, from its states ``(N, 5)`` before and after it."""
        add_steps(before, after, self.wheelbase, self.cross, self.model_square)

    @property
    def gain(self) -> FloatArray:
        """ĝ of every vehicle (1 before any turning)."""
        return (self.cross + PRIOR_WEIGHT) / (self.model_square + PRIOR_WEIGHT)


@kernel
def add_steps(
    before: FloatArray,
    after: FloatArray,
    wheelbase: float,
    cross: FloatArray,
    model_square: FloatArray,
) -> None:
    """Add each row's step to the sums ``cross`` and ``model_square`` (in place)."""
    for i in range(before.shape[0]):
        heading_change = after[i, HEADING] - before[i, HEADING]  # the state's θ is continuous
        mean_heading = 0.5 * (before[i, HEADING] + after[i, HEADING])
        travel = (after[i, X] - before[i, X]) * math.cos(mean_heading) + (
            after[i, Y] - before[i, Y]
        ) * math.sin(mean_heading)
        model_change = travel * math.tan(0.5 * (before[i, STEER] + after[i, STEER])) / wheelbase
        cross[i] += model_change * heading_change
        model_square[i] += model_change * model_change
