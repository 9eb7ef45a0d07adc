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

from park_env.core.bspline import end_vertices
from park_env.core.clothoid import CurvaturePiece, advance, clothoid_to, sample_rows
from park_env.core.geometry import FloatArray
from park_env.core.jit import kernel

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


ROOT_ITERATIONS = 60  # bisection steps for a1 (the bracket shrinks by 2⁻⁶⁰)


@kernel
def _profile(k1: float, k2: float, sig: float, a1: float, a2: float, out: FloatArray) -> None:
    """The five pieces as rows (κ0, σ, length) of ``out`` (5, 3)."""
    out[0, 0], out[0, 1], out[0, 2] = 0.0, sig, k1 / sig
    out[1, 0], out[1, 1], out[1, 2] = k1, 0.0, a1
    out[2, 0], out[2, 1], out[2, 2] = k1, -sig, (k1 + k2) / sig
    out[3, 0], out[3, 1], out[3, 2] = -k2, 0.0, a2
    out[4, 0], out[4, 1], out[4, 2] = -k2, sig, k2 / sig


@kernel
def _then(pose: FloatArray, x: float, y: float, h: float) -> None:
    """Compose in place: ``pose`` followed by the move (x, y, h) given in its frame."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    pose[0], pose[1], pose[2] = pose[0] + c * x - s * y, pose[1] + s * x + c * y, pose[2] + h


@kernel
def _then_arc(pose: FloatArray, kappa: float, length: float) -> None:
    """Compose in place: ``pose`` followed by an arc, in closed form."""
    t = kappa * length
    if abs(t) < 1e-9:
        _then(pose, length * (1 - t * t / 6), length * t / 2 * (1 - t * t / 12), t)
    else:
        _then(pose, math.sin(t) / kappa, (1.0 - math.cos(t)) / kappa, t)


@kernel
def _solve(
    delta_y: float, k1: float, k2: float, sig: float, max_turn: float, out: FloatArray
) -> None:
    """a1, a2, Lp of the CC target ending on the driving line into ``out[:3]``; out[3] = 1 if
    one exists, else 0 (the bracket of a1 holds no sign change). The clothoids' end poses are
    integrated once; the arcs are composed in closed form while a1 is bisected."""
    closure = (k1 * k1 - k2 * k2) / sig
    a1_lo = max(0.0, -closure / k1)
    a1_hi = (max_turn - k1 * k1 / (2 * sig)) / k1
    out[3] = 0.0
    if a1_hi <= a1_lo or k1 * k1 / (2 * sig) + k1 * a1_lo >= max_turn:
        return
    ends = np.zeros((3, 3))
    advance(ends[0], 0.0, 0.0, sig, 0.0, k1 / sig)
    advance(ends[1], 0.0, k1, -sig, 0.0, (k1 + k2) / sig)
    advance(ends[2], 0.0, -k2, sig, 0.0, k2 / sig)
    pose = np.empty(3)

    def y_end(a1: float) -> float:
        pose[0], pose[1], pose[2] = ends[0, 0], ends[0, 1], ends[0, 2]
        _then_arc(pose, k1, a1)
        _then(pose, ends[1, 0], ends[1, 1], ends[1, 2])
        _then_arc(pose, -k2, max(0.0, (k1 * a1 + closure) / k2))
        _then(pose, ends[2, 0], ends[2, 1], ends[2, 2])
        return pose[1] - delta_y

    f_lo = y_end(a1_lo)
    f_hi = y_end(a1_hi)
    if f_lo > 0.0 or f_hi < 0.0:
        return
    lo, hi = a1_lo, a1_hi
    for _ in range(ROOT_ITERATIONS):
        mid = 0.5 * (lo + hi)
        if y_end(mid) < 0.0:
            lo = mid
        else:
            hi = mid
    a1 = hi if f_lo < 0.0 else a1_lo
    y_end(a1)
    out[0], out[1], out[2], out[3] = a1, max(0.0, (k1 * a1 + closure) / k2), pose[0], 1.0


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
    out = np.empty(4)
    _solve(float(delta_y), float(kappa1), float(kappa2), float(sharpness), MAX_TURN, out)
    if out[3] == 0.0:
        return None
    return CCManoeuvre(
        kappa1, kappa2, sharpness, float(out[0]), float(out[1]), delta_y, float(out[2])
    )


def target_poses(target: CCManoeuvre, s: FloatArray) -> FloatArray:
    """Rows (x, y, heading, κ) of the leaving target at the sorted arc lengths ``s`` (from P0)."""
    pieces = np.empty((5, 3))
    _profile(target.kappa1, target.kappa2, target.sharpness, target.arc1, target.arc2, pieces)
    s = np.ascontiguousarray(s, dtype=float)
    out = np.empty((len(s), 4))
    sample_rows(pieces, s, out)
    return out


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
    t = target_poses(target, s)
    normal = np.stack([-np.sin(t[:, 2]), np.cos(t[:, 2])], axis=-1)
    inner = t[:, :2] - (d**2 / 6.0) * t[:, 3, None] * normal
    travel = np.array([1.0, 0.0])  # leaving order: both ends point along +x
    goal = end_vertices(np.zeros(2), travel, d)
    start = end_vertices(np.array([target.lp, target.delta_y]), travel, d)
    leaving = np.vstack([goal, inner[2:-2], start])
    return leaving[::-1].copy()  # parking order, P2 → P0
