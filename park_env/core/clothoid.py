"""Paths whose curvature is piecewise linear in arc length: clothoids, arcs and straights.

A :class:`CurvaturePiece` is ``length`` metres along which the steering curvature goes linearly
from ``kappa0`` to ``kappa0 + sharpness · length`` (sharpness 0: an arc, or a straight when
``kappa0`` is 0 too). A list of pieces driven in one direction from a start pose is a
continuous-curvature path wherever consecutive pieces meet at the same curvature.

The heading along a piece is exact, θ(s) = θ0 + d (κ0 s + σ s²/2) for direction d; the position
is its integral by Gauss–Legendre quadrature in one numba kernel (:func:`sample_rows`), exact to
round-off (tested against the arcs' closed form and the Fresnel integrals). Every path of this
kind in the planner (the one-shot clothoid targets, the multi-move CC turns) is sampled by it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from park_env.core.geometry import FloatArray
from park_env.core.jit import kernel
from park_env.core.path import SAMPLE_SPACING, PathSamples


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


def profile_samples(pieces: Sequence[CurvaturePiece], spacing: float) -> FloatArray:
    """Arc lengths along the whole profile at ≤ ``spacing``, with every piece's ends (a junction
    appears once)."""
    return _grid(profile_rows(pieces), spacing)


def _grid(rows: FloatArray, spacing: float) -> FloatArray:
    return grid_rows(rows, spacing)


@kernel
def grid_rows(pieces: FloatArray, spacing: float) -> FloatArray:
    """Row kernel of :func:`profile_samples` (pieces as rows κ0, σ, length). Piece i of length
    L gets the points of ``linspace(0, L, n + 1)[:-1]``, n = ⌈L / spacing⌉, computed as numpy
    does (k · L/n), then the profile's end."""
    size = 1
    for j in range(pieces.shape[0]):
        if pieces[j, 2] != 0.0:
            size += max(1, math.ceil(pieces[j, 2] / spacing))
    out = np.empty(size)
    count = 0
    offset = 0.0
    for j in range(pieces.shape[0]):
        length = pieces[j, 2]
        if length == 0.0:
            continue
        n = max(1, math.ceil(length / spacing))
        step = length / n
        for k in range(n):
            out[count] = offset + (k * step + 0.0)
            count += 1
        offset += length
    out[count] = offset
    return out


# 4-point Gauss–Legendre nodes and weights on [0, 1].
_GL_NODES = np.array(
    [0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263]
)
_GL_WEIGHTS = np.array(
    [0.1739274225851528, 0.3260725774148472, 0.3260725774148472, 0.1739274225851528]
)
QUADRATURE_STEP = 0.05  # m: Gauss–Legendre panels at most this long (θ is a quadratic)


@kernel
def advance(pose: FloatArray, theta0: float, k0: float, sig: float, u0: float, u1: float) -> None:
    """Move ``pose`` (x, y) along a piece from local arc length u0 to u1, where the heading is
    θ(u) = θ0 + κ0 u + σu²/2, by Gauss–Legendre quadrature; sets pose[2] = θ(u1)."""
    if u1 > u0:
        panels = max(1, math.ceil((u1 - u0) / QUADRATURE_STEP))
        h = (u1 - u0) / panels
        for p in range(panels):
            for q in range(4):
                u = u0 + (p + _GL_NODES[q]) * h
                theta = theta0 + k0 * u + 0.5 * sig * u * u
                pose[0] += _GL_WEIGHTS[q] * h * math.cos(theta)
                pose[1] += _GL_WEIGHTS[q] * h * math.sin(theta)
    pose[2] = theta0 + k0 * u1 + 0.5 * sig * u1 * u1


@kernel
def sample_rows(pieces: FloatArray, s: FloatArray, out: FloatArray) -> None:
    """Rows (x, y, heading, κ) of the profile ``pieces`` (rows κ0, σ, length) driven forward
    from the origin, at the sorted arc lengths ``s``; a junction belongs to the later piece."""
    pose = np.zeros(3)
    j = 0  # current piece
    start = 0.0  # arc length where piece j starts
    u = 0.0  # local arc length reached in piece j
    theta0 = 0.0  # heading at the start of piece j
    last = pieces.shape[0] - 1
    for i in range(s.shape[0]):
        while j < last and s[i] >= start + pieces[j, 2]:
            advance(pose, theta0, pieces[j, 0], pieces[j, 1], u, pieces[j, 2])
            start += pieces[j, 2]
            theta0 = pose[2]
            j += 1
            u = 0.0
        target = min(s[i] - start, pieces[j, 2]) if j == last else s[i] - start
        advance(pose, theta0, pieces[j, 0], pieces[j, 1], u, target)
        u = target
        out[i, 0], out[i, 1], out[i, 2] = pose[0], pose[1], pose[2]
        out[i, 3] = pieces[j, 0] + pieces[j, 1] * target


def profile_rows(pieces: Sequence[CurvaturePiece]) -> FloatArray:
    """The profile as rows (κ0, σ, length) for the kernels."""
    return np.array([(p.kappa0, p.sharpness, p.length) for p in pieces], dtype=float).reshape(-1, 3)


def integrate(
    pose: tuple[float, float, float],
    pieces: Sequence[CurvaturePiece],
    direction: int,
    s: FloatArray,
) -> PathSamples:
    """The path of ``pieces`` driven in ``direction`` (+1 / −1) from ``pose``, at the sorted arc
    lengths ``s`` (within the profile's length; at a junction, the later piece). Reversing
    mirrors the forward path in the start frame's x axis."""
    s = np.ascontiguousarray(s, dtype=float)
    if np.any(np.diff(s) < 0):
        raise ValueError("arc lengths s must be sorted")
    return _placed(pose, _rows_of(pieces), direction, s)


def _rows_of(pieces: Sequence[CurvaturePiece]) -> FloatArray:
    """:func:`profile_rows`, with the start pose alone (one empty piece) for no pieces."""
    return profile_rows(pieces) if pieces else np.zeros((1, 3))


def _placed(
    pose: tuple[float, float, float], profile: FloatArray, direction: int, s: FloatArray
) -> PathSamples:
    """The path of the profile rows at arc lengths ``s`` known to be sorted."""
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1, got {direction!r}")
    rows = np.empty((len(s), 4))
    sample_rows(profile, s, rows)
    x0, y0, h0 = pose
    placed = np.empty((5, len(s)))
    place_rows(rows, x0, y0, h0, math.cos(h0), math.sin(h0), float(direction), placed)
    return PathSamples(placed[0], placed[1], placed[2], placed[3], s.copy(), placed[4])


@kernel
def place_rows(
    rows: FloatArray,
    x0: float,
    y0: float,
    h0: float,
    c0: float,
    s0: float,
    direction: float,
    out: FloatArray,
) -> None:
    """Forward rows (x, y, heading, κ) from the origin placed at the pose (x0, y0, h0) (c0, s0 its
    cosine and sine), driven in ``direction``: out rows x, y, heading, κ, direction. In the start
    frame a reverse drive with steering κ is the forward one mirrored in x."""
    for i in range(rows.shape[0]):
        fx = direction * rows[i, 0]
        y = rows[i, 1]
        out[0, i] = x0 + c0 * fx - s0 * y
        out[1, i] = y0 + s0 * fx + c0 * y
        out[2, i] = h0 + direction * rows[i, 2]
        out[3, i] = rows[i, 3]
        out[4, i] = direction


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
    profile = _rows_of(pieces)
    return _placed(pose, profile, direction, _grid(profile, spacing))
