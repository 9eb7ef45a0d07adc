"""Uniform cubic B-splines (the seed's β-spline with β1 = β2 = 0, eq. 9–10).

Segment i of the curve, u ∈ [0, 1), is Q_i(u) = Σ_{r=−2..1} b_r(u) V_{i+r} with

    b−2 = (1 − u)³/6,  b−1 = (3u³ − 6u² + 4)/6,  b0 = (−3u³ + 3u² + 3u + 1)/6,  b1 = u³/6.

End conditions (section 3.6). The seed's phantom-vertex formula (19) is garbled in the text we
have, so we use a construction whose properties follow directly from the basis: if three
consecutive vertices are collinear and equally spaced, V_{j−1} = P − δt, V_j = P, V_{j+1} = P + δt,
then at the knot of V_j the curve is at (V_{j−1} + 4V_j + V_{j+1})/6 = P, its derivative is
(V_{j+1} − V_{j−1})/2 = δt (tangent to t) and its second derivative is V_{j−1} − 2V_j + V_{j+1} = 0
(zero curvature). :func:`end_vertices` builds such a triple at each end of the control polygon.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from park_env.core.geometry import FloatArray

# Rows: coefficients of u³, u², u, 1 for the weights of V_{i−2}, V_{i−1}, V_i, V_{i+1}.
BASIS = (
    np.array(
        [
            [-1.0, 3.0, -3.0, 1.0],
            [3.0, -6.0, 0.0, 4.0],
            [-3.0, 3.0, 3.0, 1.0],
            [1.0, 0.0, 0.0, 0.0],
        ]
    ).T
    / 6.0
)


def basis_weights(u: FloatArray, derivative: int = 0) -> FloatArray:
    """Weights of the four vertices of a segment at parameters ``u``: shape ``(len(u), 4)``."""
    u = np.asarray(u, dtype=float)
    if derivative == 0:
        powers = np.stack([u**3, u**2, u, np.ones_like(u)], axis=-1)
    elif derivative == 1:
        powers = np.stack([3 * u**2, 2 * u, np.ones_like(u), np.zeros_like(u)], axis=-1)
    elif derivative == 2:
        powers = np.stack([6 * u, 2 * np.ones_like(u), np.zeros_like(u), np.zeros_like(u)], axis=-1)
    elif derivative == 3:
        zero = np.zeros_like(u)
        powers = np.stack([6 * np.ones_like(u), zero, zero, zero], axis=-1)
    else:
        raise ValueError(f"derivative must be 0, 1, 2 or 3, got {derivative!r}")
    return powers @ BASIS


@lru_cache(maxsize=64)
def _sampled_weights(samples_per_segment: int) -> tuple[FloatArray, ...]:
    """Basis weights at u = k / samples_per_segment and at u = 1, for derivatives 0, 1, 2
    (cached: a planner evaluates many splines at a handful of resolutions)."""
    u = np.arange(samples_per_segment) / samples_per_segment
    weights = tuple(basis_weights(u, d) for d in range(3)) + tuple(
        basis_weights(np.array([1.0]), d) for d in range(3)
    )
    for w in weights:
        w.flags.writeable = False  # shared by every caller
    return weights


def _segment_windows(vertices: FloatArray, samples_per_segment: int) -> FloatArray:
    """The four vertices of each segment, ``(M − 3, 4, 2)``, after validating the arguments."""
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 4:
        raise ValueError(f"vertices must have shape (M >= 4, 2), got {v.shape}")
    if samples_per_segment < 1:
        raise ValueError(f"samples_per_segment must be >= 1, got {samples_per_segment!r}")
    n_seg = len(v) - 3
    return np.stack([v[i : i + n_seg] for i in range(4)], axis=1)


def evaluate(
    vertices: FloatArray, samples_per_segment: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Points, first and second derivatives (w.r.t. u) along the whole curve.

    ``vertices`` is ``(M, 2)`` with M ≥ 4; the curve has M − 3 segments, sampled at
    ``samples_per_segment`` values of u each, plus the curve's end point (u = 1 of the last
    segment). Returns three ``(S, 2)`` arrays.
    """
    windows = _segment_windows(vertices, samples_per_segment)
    weights = _sampled_weights(int(samples_per_segment))
    out = []
    for d in range(3):
        seg = np.einsum("sk,nkc->nsc", weights[d], windows).reshape(-1, 2)
        last = weights[3 + d] @ windows[-1]
        out.append(np.vstack([seg, last]))
    return out[0], out[1], out[2]


def signed_curvature(d1: FloatArray, d2: FloatArray) -> FloatArray:
    """Geometric curvature (x′y″ − y′x″)/|p′|³ of a parametric curve, positive turning left."""
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    speed = np.hypot(d1[:, 0], d1[:, 1])
    return np.asarray(cross / speed**3)


def end_vertices(point: FloatArray, tangent: FloatArray, spacing: float) -> FloatArray:
    """The collinear, equally spaced triple (P − δt, P, P + δt) that pins the curve's end
    at P, tangent to ``tangent``, with zero curvature (see the module docstring)."""
    t = np.asarray(tangent, dtype=float)
    t = t / np.hypot(t[0], t[1])
    p = np.asarray(point, dtype=float)
    return np.stack([p - spacing * t, p, p + spacing * t])


def curvature_slope(
    vertices: FloatArray, samples_per_segment: int
) -> tuple[FloatArray, FloatArray]:
    """Signed curvature κ and its arc-length derivative dκ/ds along the curve, exactly.

    Each segment is sampled at ``samples_per_segment + 1`` parameters from u = 0 to u = 1
    inclusive, so both one-sided values at every knot are included (dκ/ds of a cubic B-spline
    jumps there, with its third derivative). Returns two ``(n_seg · (k + 1),)`` arrays.
    """
    windows = _segment_windows(vertices, samples_per_segment)
    u = np.linspace(0.0, 1.0, int(samples_per_segment) + 1)
    d1, d2, d3 = (
        np.einsum("sk,nkc->nsc", basis_weights(u, d), windows).reshape(-1, 2) for d in (1, 2, 3)
    )
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    cross_rate = d1[:, 0] * d3[:, 1] - d1[:, 1] * d3[:, 0]
    dot = d1[:, 0] * d2[:, 0] + d1[:, 1] * d2[:, 1]
    speed = np.hypot(d1[:, 0], d1[:, 1])
    kappa = cross / speed**3
    # dκ/du = (x′y‴ − y′x‴)/|p′|³ − 3 (x′y″ − y′x″)(p′·p″)/|p′|⁵, and ds/du = |p′|.
    dkappa_du = cross_rate / speed**3 - 3.0 * cross * dot / speed**5
    return np.asarray(kappa), np.asarray(dkappa_du / speed)
