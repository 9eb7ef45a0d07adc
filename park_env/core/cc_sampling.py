"""Fast sampling of piecewise-linear-curvature profiles (the multi-move search's inner loop).

The same path as :func:`park_env.core.clothoid.sampled` (samples at ≤ ``spacing``, every piece
junction a sample, heading exact), with the position integrated by Simpson's rule on each sample
interval (its midpoint the extra node) in one compiled loop: the error is below 1e-9 m per metre
for the presets' curvatures and sharpnesses, and a sampled move costs microseconds instead of
the tenths of a millisecond of the general numpy code.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from park_env.core.clothoid import CurvaturePiece
from park_env.core.geometry import FloatArray
from park_env.core.jit import kernel
from park_env.core.path import SAMPLE_SPACING, PathSamples


@kernel
def _fill(
    x0: float,
    y0: float,
    h0: float,
    profile: FloatArray,
    direction: float,
    spacing: float,
    out: FloatArray,
) -> int:
    """Write samples ``(x, y, heading, curvature, s)`` into ``out`` (rows); return the count.

    ``profile`` rows are ``(kappa0, sharpness, length)``; zero-length pieces are skipped."""
    x, y, h, s = x0, y0, h0, 0.0
    out[0, 0], out[0, 1], out[0, 2], out[0, 4] = x, y, h, 0.0
    out[0, 3] = 0.0
    first = True
    row = 0
    for i in range(profile.shape[0]):
        k0, sharp, length = profile[i, 0], profile[i, 1], profile[i, 2]
        if length <= 0.0:
            continue
        if first:
            out[0, 3] = k0
            first = False
        n = max(1, math.ceil(length / spacing))
        step = length / n
        for j in range(n):
            a = j * step
            b = a + step
            m = 0.5 * (a + b)
            ha = h0 + direction * (k0 * a + 0.5 * sharp * a * a)
            hm = h0 + direction * (k0 * m + 0.5 * sharp * m * m)
            hb = h0 + direction * (k0 * b + 0.5 * sharp * b * b)
            w = direction * step / 6.0
            x += w * (math.cos(ha) + 4.0 * math.cos(hm) + math.cos(hb))
            y += w * (math.sin(ha) + 4.0 * math.sin(hm) + math.sin(hb))
            row += 1
            out[row, 0], out[row, 1], out[row, 2] = x, y, hb
            out[row, 3] = k0 + sharp * b
            out[row, 4] = s + b
        h0 = h0 + direction * (k0 * length + 0.5 * sharp * length * length)
        s += length
    return row + 1


def sample_profile(
    pose: tuple[float, float, float],
    pieces: Sequence[CurvaturePiece],
    direction: int,
    spacing: float = SAMPLE_SPACING,
) -> PathSamples:
    """``pieces`` driven in ``direction`` (±1) from ``pose``, sampled at ≤ ``spacing``."""
    profile = np.array([(p.kappa0, p.sharpness, p.length) for p in pieces], dtype=float)
    profile = profile.reshape(-1, 3)
    rows = 1 + int(sum(max(1, math.ceil(p.length / spacing)) for p in pieces if p.length > 0))
    out = np.empty((rows, 5))
    n = _fill(pose[0], pose[1], pose[2], profile, float(direction), spacing, out)
    out = out[:n]
    return PathSamples(
        out[:, 0].copy(),
        out[:, 1].copy(),
        out[:, 2].copy(),
        out[:, 3].copy(),
        out[:, 4].copy(),
        np.full(n, float(direction)),
    )
