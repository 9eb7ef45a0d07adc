"""Range sensors (ultrasonic-like rays) as batched array code.

A :class:`SensorLayout` places S sensors on the body. Mount points are in the rear-axle frame
(``forward`` along the heading from the rear-axle midpoint, ``left`` to the left of it, metres)
and each sensor looks along one direction, an angle counter-clockwise from the heading. A
sensor reads the distance along its ray to the nearest obstacle of the scene — an axis-aligned
box ``(xmin, xmax, ymin, ymax)``, the half-plane below the kerb line ``y = kerb_y`` or the one
above the far line ``y = far_y`` — capped at ``max_range``. A sensor whose mount lies inside or
on an obstacle reads 0.

The intersections are exact: slabs for the boxes, a line crossing for the kerb and far lines.
:func:`ranges` broadcasts like :mod:`park_env.core.geometry`: poses ``(..., 3)`` against boxes
``(..., K, 4)`` and lines ``(...)``, so one call reads every pose of a path in one scene or one
pose in each of a batch of scenes.

In the scene frame the kerb is on the vehicle's right when it heads along +x, so the default
layout calls the right side "kerb side" and the left side "street side".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from park_env.core.geometry import FloatArray
from park_env.core.vehicle import VehicleParams, require_finite, require_positive

DEFAULT_RANGE_LENGTHS = 1.5  # default max range, × vehicle length


@dataclass(frozen=True)
class SensorLayout:
    """Names, mount points ``(forward, left)`` in m, directions in rad and the max range in m."""

    names: tuple[str, ...]
    mounts: tuple[tuple[float, float], ...]
    directions: tuple[float, ...]
    max_range: float

    def __post_init__(self) -> None:
        names = tuple(self.names)
        mounts = tuple(tuple(float(c) for c in m) for m in self.mounts)
        directions = tuple(float(d) for d in self.directions)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "mounts", mounts)
        object.__setattr__(self, "directions", directions)
        if not names:
            raise ValueError("a sensor layout needs at least one sensor, got none")
        if not all(isinstance(n, str) and n for n in names):
            raise ValueError(f"sensor names must be non-empty strings, got {names!r}")
        if len(set(names)) != len(names):
            raise ValueError(f"sensor names must be unique, got {names!r}")
        if len(mounts) != len(names) or len(directions) != len(names):
            raise ValueError(
                f"{len(names)} names need as many mounts and directions, got "
                f"{len(mounts)} mounts and {len(directions)} directions"
            )
        for name, mount, direction in zip(names, mounts, directions, strict=True):
            if len(mount) != 2:
                raise ValueError(f"mount of sensor {name!r} must be (forward, left), got {mount!r}")
            require_finite(f"mount of sensor {name!r} (forward)", mount[0])
            require_finite(f"mount of sensor {name!r} (left)", mount[1])
            require_finite(f"direction of sensor {name!r}", direction)
        require_positive("max_range", self.max_range)

    @property
    def size(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        """Column of the sensor called ``name`` in the output of :func:`ranges`."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ValueError(f"no sensor {name!r}; the layout has {list(self.names)}") from None

    def mount_array(self) -> FloatArray:
        """Mount points, shape ``(S, 2)`` (read-only, shared)."""
        return _frozen_array(self.mounts)

    def direction_array(self) -> FloatArray:
        """Directions relative to the heading, shape ``(S,)`` (read-only, shared)."""
        return _frozen_array(self.directions)


@lru_cache(maxsize=32)
def _frozen_array(values: tuple[Any, ...]) -> FloatArray:
    """A read-only array of ``values``, built once per layout (the rays are cast every step)."""
    arr = np.array(values, dtype=float)
    arr.flags.writeable = False
    return arr


def default_layout(vehicle: VehicleParams, max_range: float | None = None) -> SensorLayout:
    """Ten sensors: front and rear centre, the four corners (diagonal), and kerb side and street
    side at the front and rear axles. ``max_range`` defaults to 1.5 × the vehicle length."""
    front, rear = vehicle.front_reach, -vehicle.rear_overhang
    half = vehicle.width / 2
    axle_front = vehicle.wheelbase
    quarter = math.pi / 4
    sensors: list[tuple[str, tuple[float, float], float]] = [
        ("front", (front, 0.0), 0.0),
        ("front_street_corner", (front, half), quarter),
        ("front_kerb_corner", (front, -half), -quarter),
        ("rear", (rear, 0.0), math.pi),
        ("rear_street_corner", (rear, half), 3 * quarter),
        ("rear_kerb_corner", (rear, -half), -3 * quarter),
        ("front_street_side", (axle_front, half), math.pi / 2),
        ("front_kerb_side", (axle_front, -half), -math.pi / 2),
        ("rear_street_side", (0.0, half), math.pi / 2),
        ("rear_kerb_side", (0.0, -half), -math.pi / 2),
    ]
    return SensorLayout(
        names=tuple(s[0] for s in sensors),
        mounts=tuple(s[1] for s in sensors),
        directions=tuple(s[2] for s in sensors),
        max_range=DEFAULT_RANGE_LENGTHS * vehicle.length if max_range is None else max_range,
    )


def sensor_rays(poses: ArrayLike, layout: SensorLayout) -> tuple[FloatArray, FloatArray]:
    """World origins and unit directions of the rays, each of shape ``(..., S, 2)``."""
    p = np.asarray(poses, dtype=float)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"poses must have shape (..., 3), got {p.shape}")
    mounts = layout.mount_array()
    c, s = np.cos(p[..., 2, None]), np.sin(p[..., 2, None])
    ox = p[..., 0, None] + mounts[:, 0] * c - mounts[:, 1] * s
    oy = p[..., 1, None] + mounts[:, 0] * s + mounts[:, 1] * c
    angle = p[..., 2, None] + layout.direction_array()
    return np.stack([ox, oy], axis=-1), np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def _slab(
    origin: FloatArray, direction: FloatArray, low: FloatArray, high: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Parameter interval of the ray inside ``low ≤ coordinate ≤ high`` (one axis)."""
    parallel = direction == 0.0
    # A near-parallel ray overflows to ±inf, the right answer (the caller silences it).
    inverse = 1.0 / np.where(parallel, 1.0, direction)
    t1, t2 = (low - origin) * inverse, (high - origin) * inverse
    enter, leave = np.minimum(t1, t2), np.maximum(t1, t2)
    if np.any(parallel):  # common: sensors along the axes at heading 0
        inside = (low <= origin) & (origin <= high)
        enter = np.where(parallel, np.where(inside, -np.inf, np.inf), enter)
        leave = np.where(parallel, np.where(inside, np.inf, -np.inf), leave)
    return enter, leave


def _half_plane_hit(
    origin: FloatArray, direction: FloatArray, line: FloatArray, below: bool
) -> FloatArray:
    """Distance along the ray to the half-plane ``y ≤ line`` (below) or ``y ≥ line``."""
    inside = origin <= line if below else origin >= line
    towards = direction < 0 if below else direction > 0
    safe = np.where(towards, direction, 1.0)
    t = (line - origin) / safe  # may overflow to inf for a grazing ray (silenced by the caller)
    return np.where(inside, 0.0, np.where(towards, t, np.inf))


def ranges(
    poses: ArrayLike,
    layout: SensorLayout,
    boxes: ArrayLike,
    kerb_y: ArrayLike,
    far_y: ArrayLike,
) -> FloatArray:
    """Sensor readings, shape ``(..., S)``: distance along each ray to the nearest obstacle,
    capped at ``layout.max_range``."""
    origins, directions = sensor_rays(poses, layout)
    b = np.asarray(boxes, dtype=float)
    if b.ndim < 2 or b.shape[-1] != 4:
        raise ValueError(f"boxes must have shape (..., K, 4), got {b.shape}")
    ox, oy = origins[..., 0, None], origins[..., 1, None]  # (..., S, 1) against K boxes
    dx, dy = directions[..., 0, None], directions[..., 1, None]
    box = b[..., None, :, :]  # (..., 1, K, 4)
    kerb = np.asarray(kerb_y, dtype=float)[..., None]
    far = np.asarray(far_y, dtype=float)[..., None]
    with np.errstate(over="ignore"):  # near-parallel rays: ±inf is the right answer
        enter_x, leave_x = _slab(ox, dx, box[..., 0], box[..., 1])
        enter_y, leave_y = _slab(oy, dy, box[..., 2], box[..., 3])
        to_kerb = _half_plane_hit(origins[..., 1], directions[..., 1], kerb, below=True)
        to_far = _half_plane_hit(origins[..., 1], directions[..., 1], far, below=False)
    enter = np.maximum(enter_x, enter_y)
    leave = np.minimum(leave_x, leave_y)
    hit = (enter <= leave) & (leave >= 0.0)
    to_boxes = np.where(hit, np.maximum(enter, 0.0), np.inf).min(axis=-1, initial=np.inf)
    nearest = np.minimum(np.minimum(to_boxes, to_kerb), to_far)
    return np.asarray(np.minimum(nearest, layout.max_range))


__all__ = ["SensorLayout", "default_layout", "ranges", "sensor_rays"]
