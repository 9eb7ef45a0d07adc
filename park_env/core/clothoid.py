"""Paths whose curvature is piecewise linear in arc length: clothoids, arcs and straights.

A :class:`CurvaturePiece` is ``length`` metres along which the steering curvature goes linearly
from ``kappa0`` to ``kappa0 + sharpness · length`` (sharpness 0: an arc, or a straight when
``kappa0`` is 0 too). A list of pieces driven in one direction from a start pose is a
continuous-curvature path wherever consecutive pieces meet at the same curvature.

The heading along a piece is exact, θ(s) = θ0 + d (κ0 s + σ s²/2) for direction d; the position
is its integral by Gauss–Legendre quadrature in a numba kernel, exact to round-off (tested
against the arcs' closed form and the Fresnel integrals).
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
    out = []
    offset = 0.0
    for p in pieces:
        if p.length == 0:
            continue
        n = max(1, math.ceil(p.length / spacing))
        out.append(offset + np.linspace(0.0, p.length, n + 1)[:-1])
        offset += p.length
    out.append(np.array([offset]))
    return np.concatenate(out)


# 4-point Gauss–Legendre nodes and weights on [0, 1].
_GL_NODES = np.array(
    [0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263]
)
_GL_WEIGHTS = np.array(
    [0.1739274225851528, 0.3260725774148472, 0.3260725774148472, 0.1739274225851528]
)
QUADRATURE_STEP = 0.05  # m: Gauss–Legendre panels at most this long (error far below 1e-12 m)


@kernel
def _local_poses_rows(
    kappa0: FloatArray,
    sharpness: FloatArray,
    s: FloatArray,
    nodes: FloatArray,
    weights: FloatArray,
    step: float,
    out: FloatArray,
) -> None:
    """Row kernel of :func:`local_poses`: ``out[i] = (x, y, heading)`` of row i."""
    for i in range(s.shape[0]):
        k0, sig, length = kappa0[i], sharpness[i], s[i]
        x = 0.0
        y = 0.0
        if length > 0.0:
            panels = max(1, math.ceil(length / step))
            h = length / panels
            for p in range(panels):
                for q in range(nodes.shape[0]):
                    u = (p + nodes[q]) * h
                    theta = k0 * u + 0.5 * sig * u * u
                    x += weights[q] * h * math.cos(theta)
                    y += weights[q] * h * math.sin(theta)
        out[i, 0] = x
        out[i, 1] = y
        out[i, 2] = k0 * length + 0.5 * sig * length * length


def local_poses(
    kappa0: FloatArray, sharpness: FloatArray, s: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Poses ``(x, y, heading)`` after ``s`` metres of pieces with these ``kappa0`` and
    ``sharpness`` (1-D arrays of one length), each driven forward from the origin: the heading
    θ(s) = κ0 s + σ s²/2 exactly, the position ∫(cos θ, sin θ) by Gauss–Legendre quadrature on
    panels of at most :data:`QUADRATURE_STEP` (θ is a quadratic, so the error is below 1e-12 m
    per metre)."""
    k0, sig, s = (np.ascontiguousarray(a, dtype=float) for a in (kappa0, sharpness, s))
    out = np.empty((len(s), 3))
    _local_poses_rows(k0, sig, s, _GL_NODES, _GL_WEIGHTS, QUADRATURE_STEP, out)
    return out[:, 0], out[:, 1], out[:, 2]


def arc_end(kappa: float, length: float) -> tuple[float, float, float]:
    """End pose of an arc (or straight) of curvature ``kappa`` driven forward from the origin."""
    t = kappa * length
    if abs(t) < 1e-9:
        return length * (1 - t * t / 6), length * t / 2 * (1 - t * t / 12), t
    return math.sin(t) / kappa, (1.0 - math.cos(t)) / kappa, t


def piece_ends(pieces: Sequence[CurvaturePiece]) -> list[tuple[float, float, float]]:
    """End pose of each piece driven forward from the origin (one vectorised evaluation)."""
    k0 = np.array([p.kappa0 for p in pieces], dtype=float)
    sig = np.array([p.sharpness for p in pieces], dtype=float)
    length = np.array([p.length for p in pieces], dtype=float)
    x, y, h = local_poses(k0, sig, length)
    return [(float(a), float(b), float(c)) for a, b, c in zip(x, y, h, strict=True)]


def piece_end(piece: CurvaturePiece) -> tuple[float, float, float]:
    """End pose of ``piece`` driven forward from the origin."""
    if piece.sharpness == 0.0:
        return arc_end(piece.kappa0, piece.length)
    return piece_ends([piece])[0]


def compose(
    a: tuple[float, float, float], b: tuple[float, float, float]
) -> tuple[float, float, float]:
    """Pose ``b``, given in the frame of pose ``a``, in the frame ``a`` is given in."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]


def integrate(
    pose: tuple[float, float, float],
    pieces: Sequence[CurvaturePiece],
    direction: int,
    s: FloatArray,
) -> PathSamples:
    """The path of ``pieces`` driven in ``direction`` (+1 / −1) from ``pose``, at arc lengths
    ``s`` (within the profile's length; at a junction, the later piece). Reversing mirrors the
    forward path in the start frame's x axis."""
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1, got {direction!r}")
    if not pieces:
        raise ValueError("a path needs at least one piece")
    s = np.asarray(s, dtype=float)
    lengths = np.array([p.length for p in pieces], dtype=float)
    starts_s = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    # Each sample's piece: the last one that starts at or before it (zero-length pieces never
    # hold a sample but the final one).
    j = np.clip(np.searchsorted(starts_s, s, side="right") - 1, 0, len(pieces) - 1)
    while True:
        empty = (lengths[j] == 0) & (j > 0)
        if not np.any(empty):
            break
        j = np.where(empty, j - 1, j)
    starts = [(0.0, 0.0, 0.0)]
    for end in piece_ends(pieces)[:-1]:
        starts.append(compose(starts[-1], end))
    sx, sy, sh = (np.array(c)[j] for c in zip(*starts, strict=True))
    k0 = np.array([p.kappa0 for p in pieces])[j]
    sig = np.array([p.sharpness for p in pieces])[j]
    local = s - starts_s[j]
    lx, ly, lh = local_poses(k0, sig, local)
    c, sn = np.cos(sh), np.sin(sh)
    x, y, h = sx + c * lx - sn * ly, sy + sn * lx + c * ly, sh + lh
    # In the start frame: a reverse drive with steering κ is the forward one mirrored in x.
    x0, y0, h0 = pose
    fx, fh = direction * x, direction * h
    c0, s0 = math.cos(h0), math.sin(h0)
    return PathSamples(
        x0 + c0 * fx - s0 * y,
        y0 + s0 * fx + c0 * y,
        h0 + fh,
        k0 + sig * local,
        s.copy(),
        np.full_like(s, float(direction)),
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
    return integrate(pose, pieces, direction, profile_samples(pieces, spacing))
