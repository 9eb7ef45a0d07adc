"""Paths whose curvature is piecewise linear in arc length: clothoids, arcs and straights.

A :class:`CurvaturePiece` is ``length`` metres along which the steering curvature goes linearly
from ``kappa0`` to ``kappa0 + sharpness · length`` (sharpness 0: an arc, or a straight when
``kappa0`` is 0 too). A list of pieces driven in one direction from a start pose is a
continuous-curvature path wherever consecutive pieces meet at the same curvature.

The heading along a piece is exact, θ(s) = θ0 + d (κ0 s + σ s²/2) for direction d; the position
is its integral, computed by the composite Simpson rule on a fine grid (:data:`INTEGRATION_STEP`):
the error per metre is below 1e-9 m for the curvatures and sharpnesses of the presets.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from park_env.core.geometry import FloatArray
from park_env.core.path import SAMPLE_SPACING, PathSamples

INTEGRATION_STEP = 0.004  # m, the Simpson step of the position integral


@dataclass(frozen=True)
class CurvaturePiece:
    """Curvature κ(s) = kappa0 + sharpness · s for s in [0, length] (m⁻¹, m⁻², m)."""

    kappa0: float
    sharpness: float
    length: float

    def __post_init__(self) -> None:
        for name in ("kappa0", "sharpness", "length"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite, got {getattr(self, name)!r}")
        if self.length < 0:
            raise ValueError(f"length must be >= 0, got {self.length!r}")

    @property
    def kappa1(self) -> float:
        """Curvature at the end of the piece."""
        return self.kappa0 + self.sharpness * self.length

    @property
    def turn(self) -> float:
        """Heading change along the piece driven forward (rad)."""
        return self.kappa0 * self.length + 0.5 * self.sharpness * self.length**2


def clothoid_to(kappa0: float, kappa1: float, sharpness: float) -> CurvaturePiece:
    """The clothoid from ``kappa0`` to ``kappa1`` at |dκ/ds| = ``sharpness`` (> 0)."""
    if not (sharpness > 0 and math.isfinite(sharpness)):
        raise ValueError(f"sharpness must be a finite number > 0, got {sharpness!r}")
    length = abs(kappa1 - kappa0) / sharpness
    return CurvaturePiece(kappa0, math.copysign(sharpness, kappa1 - kappa0), length)


def profile_samples(pieces: Sequence[CurvaturePiece], spacing: float) -> tuple[FloatArray, ...]:
    """Arc length and curvature of the whole profile at ≤ ``spacing``, with every piece's ends.

    Returns ``(s, kappa, piece_index)``; a junction appears once, as the start of the later piece.
    """
    s_out, k_out, i_out = [], [], []
    offset = 0.0
    for i, p in enumerate(pieces):
        if p.length == 0:
            continue
        n = max(1, math.ceil(p.length / spacing))
        local = np.linspace(0.0, p.length, n + 1)[:-1]
        s_out.append(offset + local)
        k_out.append(p.kappa0 + p.sharpness * local)
        i_out.append(np.full(len(local), i))
        offset += p.length
    last = next((p for p in reversed(pieces) if p.length > 0), None)
    s_out.append(np.array([offset]))
    k_out.append(np.array([last.kappa1 if last else 0.0]))
    i_out.append(np.array([len(pieces) - 1]))
    return np.concatenate(s_out), np.concatenate(k_out), np.concatenate(i_out)


def _heading_at(pieces: Sequence[CurvaturePiece], s: FloatArray) -> FloatArray:
    """Forward heading change θ(s) − θ(0) of the profile at arc lengths ``s`` (sorted)."""
    out = np.empty_like(s)
    start, turned = 0.0, 0.0
    for j, p in enumerate(pieces):
        end = start + p.length
        mask = (s >= start) & ((s < end) | (j == len(pieces) - 1))
        local = s[mask] - start
        out[mask] = turned + p.kappa0 * local + 0.5 * p.sharpness * local**2
        start, turned = end, turned + p.turn
    return out


def integrate(
    pose: tuple[float, float, float],
    pieces: Sequence[CurvaturePiece],
    direction: int,
    s: FloatArray,
) -> PathSamples:
    """The path of ``pieces`` driven in ``direction`` (+1 / −1) from ``pose``, at arc lengths
    ``s`` (sorted, within the profile's length)."""
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1, got {direction!r}")
    total = sum(p.length for p in pieces)
    s = np.asarray(s, dtype=float)
    # Simpson on an even grid that contains 0 and total; positions at s by interpolating the
    # cumulative integral with its local derivative (Hermite), exact to the grid's order.
    n = max(2, 2 * math.ceil(total / (2 * INTEGRATION_STEP)))
    grid = np.linspace(0.0, total, n + 1)
    x0, y0, h0 = pose
    theta = h0 + direction * _heading_at(pieces, grid)
    # Travel direction: the nose heading, flipped when reversing.
    ux, uy = direction * np.cos(theta), direction * np.sin(theta)
    h = total / n
    cx = _cumulative_simpson(ux, h)
    cy = _cumulative_simpson(uy, h)
    heading = h0 + direction * _heading_at(pieces, s)
    x = x0 + _hermite(grid, cx, ux, s)
    y = y0 + _hermite(grid, cy, uy, s)
    kappa = _curvature_at(pieces, s)
    return PathSamples(x, y, heading, kappa, s.copy(), np.full_like(s, float(direction)))


def _curvature_at(pieces: Sequence[CurvaturePiece], s: FloatArray) -> FloatArray:
    out = np.empty_like(s)
    start = 0.0
    for j, p in enumerate(pieces):
        end = start + p.length
        mask = (s >= start) & ((s < end) | (j == len(pieces) - 1))
        out[mask] = p.kappa0 + p.sharpness * (s[mask] - start)
        start = end
    return out


def _cumulative_simpson(f: FloatArray, h: float) -> FloatArray:
    """∫ f from the first grid point to every grid point (Simpson on pairs of intervals, the
    odd points by the trapezoid-corrected half-step rule)."""
    out = np.zeros_like(f)
    pair = h / 3.0 * (f[:-2:2] + 4.0 * f[1:-1:2] + f[2::2])
    out[2::2] = np.cumsum(pair)
    # Odd points: integral over the first half of each pair, (h/12)(5 f0 + 8 f1 − f2).
    out[1::2] = out[:-2:2] + h / 12.0 * (5.0 * f[:-2:2] + 8.0 * f[1:-1:2] - f[2::2])
    return out


def _hermite(grid: FloatArray, value: FloatArray, slope: FloatArray, s: FloatArray) -> FloatArray:
    """Cubic Hermite interpolation of ``value`` (with derivative ``slope``) at ``s``."""
    i = np.clip(np.searchsorted(grid, s, side="right") - 1, 0, len(grid) - 2)
    h = grid[i + 1] - grid[i]
    t = (s - grid[i]) / h
    h00 = 2 * t**3 - 3 * t**2 + 1
    h10 = t**3 - 2 * t**2 + t
    h01 = -2 * t**3 + 3 * t**2
    h11 = t**3 - t**2
    return np.asarray(
        h00 * value[i] + h10 * h * slope[i] + h01 * value[i + 1] + h11 * h * slope[i + 1]
    )


def end_pose(
    pose: tuple[float, float, float], pieces: Sequence[CurvaturePiece], direction: int
) -> tuple[float, float, float]:
    """The pose at the end of ``pieces`` driven in ``direction`` from ``pose``."""
    total = sum(p.length for p in pieces)
    end = integrate(pose, pieces, direction, np.array([total]))
    return float(end.x[0]), float(end.y[0]), float(end.heading[0])


def sampled(
    pose: tuple[float, float, float],
    pieces: Sequence[CurvaturePiece],
    direction: int,
    spacing: float = SAMPLE_SPACING,
) -> PathSamples:
    """The path of ``pieces`` sampled at ≤ ``spacing``, every piece junction a sample."""
    s, _, _ = profile_samples(pieces, spacing)
    return integrate(pose, pieces, direction, s)
