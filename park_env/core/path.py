"""Sampled paths: the planner's output and the expert's reference.

A path is a sequence of samples ``(x, y, heading, curvature, s, direction)``:

* ``heading``: vehicle heading in rad (the nose direction, also when reversing);
* ``curvature``: signed steering curvature ρ = tan φ / l in m⁻¹ (positive: steering left),
  so that dθ/ds = direction · ρ; a path driven backwards with the same steering retraces itself;
* ``s``: arc length travelled from the start in m (increasing, also when reversing);
* ``direction``: +1 forward, −1 reverse.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from park_env.core.geometry import FloatArray

MAX_SAMPLE_SPACING = 0.02  # m, the contract's bound on the spacing of path samples
SAMPLE_SPACING = 0.019  # m, the spacing straights and arcs are sampled at (below the bound)
CURVATURE_JUMP = 1e-6  # m⁻¹: a larger curvature step between two samples at one place is a jump


@dataclass(frozen=True)
class PathSamples:
    """A sampled path; all arrays have the same length."""

    x: FloatArray
    y: FloatArray
    heading: FloatArray
    curvature: FloatArray
    s: FloatArray
    direction: FloatArray

    def __post_init__(self) -> None:
        n = len(self.x)
        for name in ("y", "heading", "curvature", "s", "direction"):
            if len(getattr(self, name)) != n:
                raise ValueError(
                    f"path array {name} has length {len(getattr(self, name))}, not {n}"
                )

    def __len__(self) -> int:
        return len(self.x)

    @property
    def poses(self) -> FloatArray:
        """``(M, 3)`` array of ``(x, y, heading)``."""
        return np.stack([self.x, self.y, self.heading], axis=-1)

    @property
    def length(self) -> float:
        return float(self.s[-1] - self.s[0]) if len(self) else 0.0

    def direction_changes(self) -> np.ndarray:
        """Indices ``i`` where the direction differs between samples ``i`` and ``i + 1``."""
        return np.flatnonzero(np.diff(self.direction) != 0)

    def curvature_jumps(self) -> np.ndarray:
        """Indices ``i`` where samples ``i`` and ``i + 1`` are at one place, in one direction,
        with different curvatures: the vehicle steers there at a standstill."""
        jump = np.abs(np.diff(self.curvature)) > CURVATURE_JUMP
        same = (np.diff(self.direction) == 0) & (np.diff(self.s) <= 0)
        return np.flatnonzero(jump & same)

    def shifted(self, ds: float) -> PathSamples:
        return PathSamples(
            self.x, self.y, self.heading, self.curvature, self.s + ds, self.direction
        )

    def to_records(self) -> list[dict[str, Any]]:
        """The plan file's ``path`` list."""
        return [
            {
                "x": float(x),
                "y": float(y),
                "heading": float(h),
                "curvature": float(k),
                "s": float(s),
                "direction": int(d),
            }
            for x, y, h, k, s, d in zip(
                self.x, self.y, self.heading, self.curvature, self.s, self.direction, strict=True
            )
        ]

    @staticmethod
    def from_records(records: list[dict[str, Any]]) -> PathSamples:
        cols = {k: np.array([r[k] for r in records], dtype=float) for k in PATH_FIELDS}
        return PathSamples(**cols)


PATH_FIELDS = ("x", "y", "heading", "curvature", "s", "direction")
CURVATURE_MATCH = 1e-12  # m⁻¹: parts meeting at curvatures this close join without a stop


def concatenate(*parts: PathSamples) -> PathSamples:
    """Join paths end to start; each part's ``s`` is shifted to continue the previous one.

    The first sample of each later part duplicates the last of the one before (same point); it
    is kept only where the direction or the curvature changes there, so a stop or a curvature
    jump shows as two samples at one place.
    """
    pieces: list[PathSamples] = []
    offset = 0.0
    for part in parts:
        if len(part) == 0:
            continue
        shifted = part.shifted(offset - float(part.s[0]))
        if (
            pieces
            and shifted.direction[0] == pieces[-1].direction[-1]
            and abs(shifted.curvature[0] - pieces[-1].curvature[-1]) <= CURVATURE_MATCH
        ):
            shifted = _drop_first(shifted)
        pieces.append(shifted)
        offset = float(shifted.s[-1]) if len(shifted) else offset
    return PathSamples(*(np.concatenate([getattr(p, f) for p in pieces]) for f in PATH_FIELDS))


def _drop_first(p: PathSamples) -> PathSamples:
    return PathSamples(*(getattr(p, f)[1:] for f in PATH_FIELDS))


def straight(x0: float, y0: float, heading: float, distance: float, direction: int) -> PathSamples:
    """A straight segment of ``distance`` metres driven in ``direction`` from ``(x0, y0)``."""
    n = max(1, int(np.ceil(distance / SAMPLE_SPACING)))
    s = np.linspace(0.0, distance, n + 1)
    dx, dy = np.cos(heading) * direction, np.sin(heading) * direction
    return PathSamples(
        x=x0 + dx * s,
        y=y0 + dy * s,
        heading=np.full_like(s, heading),
        curvature=np.zeros_like(s),
        s=s,
        direction=np.full_like(s, float(direction)),
    )


def arc(
    x0: float, y0: float, heading0: float, curvature: float, length: float, direction: int
) -> PathSamples:
    """An arc of constant steering curvature driven ``length`` metres in ``direction``."""
    n = max(1, int(np.ceil(length / SAMPLE_SPACING)))
    s = np.linspace(0.0, length, n + 1)
    dtheta = direction * curvature * s
    heading = heading0 + dtheta
    # Exact arc: displacement = (sin, 1 - cos) / curvature, rotated into the start heading.
    along = np.sin(dtheta) / curvature
    side = (1 - np.cos(dtheta)) / curvature
    c, sn = np.cos(heading0), np.sin(heading0)
    return PathSamples(
        x=x0 + along * c - side * sn,
        y=y0 + along * sn + side * c,
        heading=heading,
        curvature=np.full_like(s, curvature),
        s=s,
        direction=np.full_like(s, float(direction)),
    )
