"""The collision-free two-arc parallel-parking manoeuvre (seed section 2.2, eq. 3–8).

The manoeuvre is designed for a virtual vehicle *leaving* the slot forwards from the goal pose
P0 = (0, 0, 0): arc L1 of radius R1 turning towards the street up to heading θ1 at P1, then arc
L2 of radius R2 turning back to heading 0 at P2 = (Lp, Δy) on the driving line:

    Δy = (R1 + R2)(1 − cos θ1),   Lp = (R1 + R2) sin θ1                         (3)

Parking drives the same path in reverse: P2 → L2 → P1 → L1 → P0.

Closed-form collision conditions (4–5), written for our reference point, the rear-axle midpoint
on the vehicle's centre line (the seed puts it on the kerb-side edge; its formulas are the same
conditions with R and Cy measured from that edge: ``tests/test_two_arc.py`` checks the two agree).
With l = front reach, W = width, C = (Cx, Cy) the street-side rear corner of the car ahead and
H the far side of the street:

* frontal (L1, the front kerb-side corner must pass C):
  ``R1 ≤ R1max = (Cx² + Cy² − l² − W²/4) / (2 Cy + W)``
* far side (L2, the front street-side corner must stay below H):
  ``R2 ≥ R2min = (l² + W²/4 − (H − Δy)²) / (2 (H − Δy) − W)``, and no bound where the
  numerator is negative (the seed's absolute value would invent one)
* lateral (L2, C must stay inside the inner edge of the turn, |C − O2| ≤ R2 − W/2 with
  O2 = (Lp, Δy − R2)): ``R2 ≤ R2T``, the larger root of a quadratic (:func:`r2_tangent`);
  θT is θ1 at R2 = R2T, so R2T = Δy / (1 − cos θT) − R1.

With (6) R1, R2 ≥ Rmin, the admissible forward displacements for a given R1 are
[Lp_min, Lp_max] (7–8, which take R1 = Rmin). These are sufficient-looking conditions from a
simplified model; every manoeuvre the planner returns is verified by the exact footprint check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from park_env.core.geometry import FloatArray
from park_env.core.path import PathSamples, arc, concatenate
from park_env.core.scene import Scene


@dataclass(frozen=True)
class TwoArc:
    """One two-arc manoeuvre: radii (m, positive), heading change θ1 (rad) and Lp (m)."""

    r1: float
    r2: float
    delta_y: float

    @property
    def radius_sum(self) -> float:
        return self.r1 + self.r2

    @property
    def theta1(self) -> float:
        return math.acos(1.0 - self.delta_y / self.radius_sum)

    @property
    def lp(self) -> float:
        return lp_from_radius(self.delta_y, self.radius_sum)

    @property
    def p1(self) -> tuple[float, float]:
        t = self.theta1
        return self.r1 * math.sin(t), self.r1 * (1 - math.cos(t))

    @property
    def centre2(self) -> tuple[float, float]:
        """O2, the centre of arc L2."""
        return self.lp, self.delta_y - self.r2

    def parking_path(self) -> PathSamples:
        """The reverse manoeuvre P2 → P1 → P0 with its piecewise-constant curvature."""
        t = self.theta1
        along_l2 = arc(self.lp, self.delta_y, 0.0, -1.0 / self.r2, self.r2 * t, direction=-1)
        x1, y1 = float(along_l2.x[-1]), float(along_l2.y[-1])
        along_l1 = arc(x1, y1, float(along_l2.heading[-1]), 1.0 / self.r1, self.r1 * t, -1)
        return concatenate(along_l2, along_l1)


def lp_from_radius(delta_y: float, radius_sum: float) -> float:
    """Forward displacement of a two-arc manoeuvre with R1 + R2 = ``radius_sum`` (eq. 7–8)."""
    return math.sqrt(max(2.0 * delta_y * radius_sum - delta_y**2, 0.0))


def radius_from_lp(delta_y: float, lp: float) -> float:
    """R1 + R2 for a forward displacement ``lp`` (inverse of :func:`lp_from_radius`)."""
    return (lp**2 + delta_y**2) / (2.0 * delta_y)


def r1_max(scene: Scene) -> float:
    """Largest R1 whose front kerb-side corner clears C on L1 (eq. 5, centre-line form)."""
    v = scene.vehicle
    cx, cy = scene.corner
    return (cx**2 + cy**2 - v.front_reach**2 - v.width**2 / 4) / (2 * cy + v.width)


def r2_min(scene: Scene) -> float:
    """Smallest R2 whose front street-side corner stays off the far side (eq. 5); 0: no bound."""
    v = scene.vehicle
    room = scene.street_width - scene.lateral_offset
    denom = 2 * room - v.width
    if denom <= 0:
        return math.inf  # the vehicle does not fit beside the far side at all
    return max(0.0, (v.front_reach**2 + v.width**2 / 4 - room**2) / denom)


def lateral_margin(scene: Scene, r1: float, r2: FloatArray | float) -> FloatArray:
    """(R2 − W/2) − |C − O2|: positive while C stays inside the inner edge of the L2 turn.

    Vectorised over ``r2``; O2 = (Lp, Δy − R2) with Lp from eq. 3.
    """
    cx, cy = scene.corner
    dy = scene.lateral_offset
    r2 = np.asarray(r2, dtype=float)
    ox = np.sqrt(np.maximum(2.0 * dy * (r1 + r2) - dy**2, 0.0))
    oy = dy - r2
    return np.asarray((r2 - scene.vehicle.width / 2) - np.hypot(cx - ox, cy - oy))


def r2_tangent(scene: Scene, r1: float) -> float:
    """R2T: the largest R2 at which C touches the inner edge of L2, or NaN if it never does.

    With O2 = (Lp, Δy − R2), the margin's sign is that of 2 Cx Lp − (A + B R2), where
    A = Cx² + 2Δy R1 − Δy² + (Cy − Δy)² − W²/4 and B = 2 Cy + W; squaring 2 Cx Lp = A + B R2
    with Lp² = 2Δy (R1 + R2) − Δy² gives a quadratic in R2 whose larger root is R2T. The margin
    is non-negative between the two roots.
    """
    cx, cy = scene.corner
    dy, w = scene.lateral_offset, scene.vehicle.width
    a = cx**2 + 2 * dy * r1 - dy**2 + (cy - dy) ** 2 - w**2 / 4
    b = 2 * cy + w
    qa = b**2
    qb = 2 * a * b - 8 * cx**2 * dy
    qc = a**2 - 4 * cx**2 * (2 * dy * r1 - dy**2)
    disc = qb**2 - 4 * qa * qc
    if disc < 0 or cx <= 0:
        return math.nan
    root = (-qb + math.sqrt(disc)) / (2 * qa)
    return root if a + b * root >= 0 else math.nan


@dataclass(frozen=True)
class ClosedForms:
    """Eq. 5–8 for one scene and one R1 (lengths in m, angles in rad)."""

    r_min: float
    r1: float
    r1_max: float
    r2_min: float
    r2_low: float  # max(Rmin, R2min): the smallest admissible R2
    r2_t: float
    theta_t: float
    lp_min: float
    lp_max: float

    @property
    def admissible(self) -> bool:
        """Whether eq. 4 and 6 leave a non-empty set of manoeuvres for this R1."""
        return (
            self.r_min <= self.r1 <= self.r1_max
            and math.isfinite(self.r2_t)
            and self.r2_low <= self.r2_t
        )


def closed_forms(scene: Scene, r1: float) -> ClosedForms:
    """The seed's closed-form bounds for arc L1 of radius ``r1``."""
    r_min = scene.vehicle.min_radius
    dy = scene.lateral_offset
    rmax1 = r1_max(scene)
    rmin2 = r2_min(scene)
    low = max(r_min, rmin2)
    if not math.isfinite(low):
        return ClosedForms(r_min, r1, rmax1, rmin2, low, math.nan, math.nan, math.nan, math.nan)
    rt = r2_tangent(scene, r1)
    theta_t = math.acos(1 - dy / (r1 + rt)) if math.isfinite(rt) else math.nan
    lp_lo = lp_from_radius(dy, r1 + low)
    lp_hi = lp_from_radius(dy, r1 + rt) if math.isfinite(rt) else math.nan
    return ClosedForms(r_min, r1, rmax1, rmin2, low, rt, theta_t, lp_lo, lp_hi)


def manoeuvre_for_lp(scene: Scene, r1: float, lp: float) -> TwoArc:
    """The two-arc manoeuvre with L1 radius ``r1`` and forward displacement ``lp``."""
    r2 = radius_from_lp(scene.lateral_offset, lp) - r1
    if r2 <= 0:
        raise ValueError(f"Lp={lp!r} is too short for R1={r1!r}")
    return TwoArc(r1, r2, scene.lateral_offset)
