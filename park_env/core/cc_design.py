"""The continuous-curvature target of the one-shot manoeuvre and its β-spline control vertices.

The two-arc manoeuvre (:mod:`park_env.core.two_arc`) jumps from curvature 0 to 1/R1, from 1/R1
to −1/R2 and back to 0. Its **CC target** replaces every jump by a clothoid of sharpness σ, so
that a vehicle at speed v needs the steering rate v·l·σ/(1 + (lκ)²) ≤ v·l·σ there. Written, like
the two-arc manoeuvre, for a vehicle *leaving* the slot forwards from the goal pose P0:

    clothoid 0 → κ1,  arc κ1 (length a1),  clothoid κ1 → −κ2,  arc −κ2 (a2),  clothoid −κ2 → 0

The heading returns to 0 when κ1 a1 − κ2 a2 + (κ1² − κ2²)/σ = 0, which fixes a2 from a1; a1 is
solved so that the path ends on the driving line y = Δy, at P2 = (Lp, Δy). Parking drives it
backwards from P2.

**Vertices.** A uniform cubic B-spline through vertices V_i = T(s_i) reproduces
T + (d²/6) T″ up to O(d⁴) (its knot points are (V_{i−1} + 4V_i + V_{i+1})/6), so the vertices
are placed at V_i = T(s_i) − (d²/6) κ(s_i) N(s_i), N the left normal, at an even spacing
d ≈ :data:`VERTEX_SPACING_RADII` · Rmin along the target; on the arcs they sit on circles of
radius R + d²/6R. Each end keeps the exact collinear triple (P − d t, P, P + d t) of
:func:`park_env.core.bspline.end_vertices`: the spline starts and ends on the poses with zero
curvature, and the curvature rises along the clothoids instead of overshooting 1/R1 as a spline
with vertices on the arcs must.

The spline is not the target: the planner checks the sampled spline (footprint, |κ| ≤ 1/Rmin,
the exact steering-rate bound) and uses the target only to place vertices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from park_env.core.bspline import end_vertices
from park_env.core.clothoid import (
    CurvaturePiece,
    arc_end,
    clothoid_to,
    compose,
    integrate,
    piece_ends,
)
from park_env.core.geometry import FloatArray

VERTEX_SPACING_RADII = 0.1  # d ≈ 0.1 Rmin: close enough that the spline follows the target
RATE_MARGIN = 0.9  # σ = RATE_MARGIN · φ̇max / (l v): the clothoids' steering rate at speed v
MAX_TURN = 0.5 * math.pi  # rad: a parking manoeuvre turns less than a quarter circle


def sharpness_for_speed(speed: float, wheelbase: float, max_steer_rate: float) -> float:
    """σ at which the clothoids need ``RATE_MARGIN`` of the steering rate at ``speed``."""
    return RATE_MARGIN * max_steer_rate / (wheelbase * speed)


@dataclass(frozen=True)
class CCManoeuvre:
    """A CC target of the one-shot manoeuvre (curvatures m⁻¹, lengths m)."""

    kappa1: float
    kappa2: float
    sharpness: float
    arc1: float
    arc2: float
    delta_y: float
    lp: float  # x of P2, where the manoeuvre meets the driving line

    @property
    def pieces(self) -> list[CurvaturePiece]:
        """The curvature profile of the leaving manoeuvre, from P0."""
        k1, k2, sig = self.kappa1, self.kappa2, self.sharpness
        return [
            clothoid_to(0.0, k1, sig),
            CurvaturePiece(k1, 0.0, self.arc1),
            clothoid_to(k1, -k2, sig),
            CurvaturePiece(-k2, 0.0, self.arc2),
            clothoid_to(-k2, 0.0, sig),
        ]

    @property
    def length(self) -> float:
        return sum(p.length for p in self.pieces)


def cc_manoeuvre(
    delta_y: float, kappa1: float, kappa2: float, sharpness: float
) -> CCManoeuvre | None:
    """The CC target with these curvatures that ends on the driving line, or None if none does
    (the clothoids alone move the vehicle further than Δy, or it would turn past 90°)."""
    if not (kappa1 > 0 and kappa2 > 0 and sharpness > 0 and delta_y > 0):
        raise ValueError(
            f"kappa1, kappa2, sharpness and delta_y must be > 0, got {kappa1!r}, {kappa2!r}, "
            f"{sharpness!r}, {delta_y!r}"
        )
    moves = piece_ends(
        [
            clothoid_to(0.0, kappa1, sharpness),
            clothoid_to(kappa1, -kappa2, sharpness),
            clothoid_to(-kappa2, 0.0, sharpness),
        ]
    )
    closure = (kappa1**2 - kappa2**2) / sharpness  # κ1 a1 − κ2 a2 + closure = 0

    def arc2_for(a1: float) -> float:
        return max(0.0, (kappa1 * a1 + closure) / kappa2)  # ≥ 0 up to round-off at a1_lo

    def end_of(a1: float) -> tuple[float, float, float]:
        pose = moves[0]
        for step in (
            arc_end(kappa1, a1),
            moves[1],
            arc_end(-kappa2, arc2_for(a1)),
            moves[2],
        ):
            pose = compose(pose, step)
        return pose

    a1_lo = max(0.0, -closure / kappa1)  # a2 ≥ 0
    # The heading at the end of arc 1 must stay below MAX_TURN.
    peak_at_lo = kappa1**2 / (2 * sharpness) + kappa1 * a1_lo
    a1_hi = (MAX_TURN - kappa1**2 / (2 * sharpness)) / kappa1
    if a1_hi <= a1_lo or peak_at_lo >= MAX_TURN:
        return None
    f_lo = end_of(a1_lo)[1] - delta_y
    f_hi = end_of(a1_hi)[1] - delta_y
    if f_lo > 0 or f_hi < 0:
        return None
    a1 = a1_lo if f_lo == 0 else float(brentq(lambda a: end_of(a)[1] - delta_y, a1_lo, a1_hi))
    lp = end_of(a1)[0]
    return CCManoeuvre(kappa1, kappa2, sharpness, a1, arc2_for(a1), delta_y, lp)


def cc_vertices(target: CCManoeuvre, spacing: float) -> FloatArray:
    """Control vertices of the reverse β-spline P2 → P0 for ``target`` at spacing ≈ ``spacing``.

    Interior vertices are the target's samples moved by −(d²/6) κ N (module docstring); the
    two end triples are exact.
    """
    if not (spacing > 0 and math.isfinite(spacing)):
        raise ValueError(f"spacing must be a finite number > 0, got {spacing!r}")
    total = target.length
    n = max(4, math.ceil(total / spacing))
    d = total / n
    s = np.linspace(0.0, total, n + 1)
    t = integrate((0.0, 0.0, 0.0), target.pieces, 1, s)
    normal = np.stack([-np.sin(t.heading), np.cos(t.heading)], axis=-1)
    inner = np.stack([t.x, t.y], axis=-1) - (d**2 / 6.0) * t.curvature[:, None] * normal
    travel = np.array([1.0, 0.0])  # leaving order: both ends point along +x
    goal = end_vertices(np.zeros(2), travel, d)
    start = end_vertices(np.array([target.lp, target.delta_y]), travel, d)
    leaving = np.vstack([goal, inner[2:-2], start])
    return leaving[::-1].copy()  # parking order, P2 → P0
