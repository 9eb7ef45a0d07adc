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

import numpy as np
from numpy.typing import NDArray

from park_env.core.geometry import FloatArray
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
        heading_change = after[:, HEADING] - before[:, HEADING]  # the state's θ is continuous
        mean_heading = 0.5 * (before[:, HEADING] + after[:, HEADING])
        travel = (after[:, X] - before[:, X]) * np.cos(mean_heading) + (
            after[:, Y] - before[:, Y]
        ) * np.sin(mean_heading)
        mean_steer = 0.5 * (before[:, STEER] + after[:, STEER])
        model_change = travel * np.tan(mean_steer) / self.wheelbase
        self.cross += model_change * heading_change
        self.model_square += model_change**2

    @property
    def gain(self) -> FloatArray:
        """ĝ of every vehicle (1 before any turning)."""
        return (self.cross + PRIOR_WEIGHT) / (self.model_square + PRIOR_WEIGHT)
