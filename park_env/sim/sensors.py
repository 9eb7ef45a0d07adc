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

from park_env.core.geometry import FloatArray, broadcast_rows
from park_env.core.jit import kernel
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
    flat = p.reshape(-1, 3)
    origins = np.empty((len(flat), layout.size, 2))
    directions = np.empty((len(flat), layout.size, 2))
    rays_rows(flat, layout.mount_array(), layout.direction_array(), origins, directions)
    shape = (*p.shape[:-1], layout.size, 2)
    return origins.reshape(shape), directions.reshape(shape)


def ranges(
    poses: ArrayLike,
    layout: SensorLayout,
    boxes: ArrayLike,
    kerb_y: ArrayLike,
    far_y: ArrayLike,
) -> FloatArray:
    """Sensor readings, shape ``(..., S)``: distance along each ray to the nearest obstacle,
    capped at ``layout.max_range``."""
    p = np.asarray(poses, dtype=float)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"poses must have shape (..., 3), got {p.shape}")
    b = np.asarray(boxes, dtype=float)
    if b.ndim < 2 or b.shape[-1] != 4:
        raise ValueError(f"boxes must have shape (..., K, 4), got {b.shape}")
    kerb, far = np.asarray(kerb_y, dtype=float), np.asarray(far_y, dtype=float)
    lead = np.broadcast_shapes(p.shape[:-1], b.shape[:-2], kerb.shape, far.shape)
    out = np.empty((math.prod(lead), layout.size))
    range_rows(
        broadcast_rows(p, lead, 1),
        layout.mount_array(),
        layout.direction_array(),
        broadcast_rows(b, lead, 2),
        broadcast_rows(kerb, lead, 0),
        broadcast_rows(far, lead, 0),
        layout.max_range,
        out,
    )
    return out.reshape(*lead, layout.size)


@kernel
def _slab(origin: float, direction: float, low: float, high: float) -> tuple[float, float]:
    """Parameter interval of the ray inside ``low ≤ coordinate ≤ high`` (one axis)."""
    if direction == 0.0:  # common: sensors along the axes at heading 0
        if low <= origin and origin <= high:
            return -np.inf, np.inf
        return np.inf, -np.inf
    # A near-parallel ray overflows to ±inf, the right answer.
    inverse = 1.0 / direction
    t1, t2 = (low - origin) * inverse, (high - origin) * inverse
    return min(t1, t2), max(t1, t2)


@kernel
def _half_plane_hit(origin: float, direction: float, line: float, below: bool) -> float:
    """Distance along the ray to the half-plane ``y ≤ line`` (below) or ``y ≥ line``."""
    if origin <= line if below else origin >= line:
        return 0.0
    if direction < 0 if below else direction > 0:
        return (line - origin) / direction  # may overflow to inf for a grazing ray
    return np.inf


@kernel
def ray_of(
    x: float, y: float, heading: float, mount_x: float, mount_y: float, direction: float
) -> tuple[float, float, float, float]:
    """World origin ``(ox, oy)`` and unit direction ``(dx, dy)`` of one sensor's ray at a pose."""
    c, s = np.cos(heading), np.sin(heading)
    angle = heading + direction
    return (
        x + mount_x * c - mount_y * s,
        y + mount_x * s + mount_y * c,
        np.cos(angle),
        np.sin(angle),
    )


@kernel
def rays_rows(
    poses: FloatArray,
    mounts: FloatArray,
    directions: FloatArray,
    origins: FloatArray,
    unit: FloatArray,
) -> None:
    """:func:`ray_of` of every sensor at every pose ``(N, 3)`` into ``(N, S, 2)`` arrays."""
    for j in range(poses.shape[0]):
        for i in range(mounts.shape[0]):
            ox, oy, dx, dy = ray_of(
                poses[j, 0], poses[j, 1], poses[j, 2], mounts[i, 0], mounts[i, 1], directions[i]
            )
            origins[j, i, 0], origins[j, i, 1] = ox, oy
            unit[j, i, 0], unit[j, i, 1] = dx, dy


@kernel
def range_row(
    x: float,
    y: float,
    heading: float,
    mounts: FloatArray,
    directions: FloatArray,
    boxes: FloatArray,
    kerb_y: float,
    far_y: float,
    max_range: float,
    out: FloatArray,
) -> None:
    """The readings ``(S,)`` at one pose against boxes ``(K, 4)`` and the two lines (exact:
    slabs for the boxes, a line crossing for the kerb and far lines)."""
    for i in range(mounts.shape[0]):
        ox, oy, dx, dy = ray_of(x, y, heading, mounts[i, 0], mounts[i, 1], directions[i])
        nearest = np.inf
        for k in range(boxes.shape[0]):
            enter_x, leave_x = _slab(ox, dx, boxes[k, 0], boxes[k, 1])
            enter_y, leave_y = _slab(oy, dy, boxes[k, 2], boxes[k, 3])
            enter, leave = max(enter_x, enter_y), min(leave_x, leave_y)
            if enter <= leave and leave >= 0.0:
                nearest = min(nearest, max(enter, 0.0))
        nearest = min(nearest, _half_plane_hit(oy, dy, kerb_y, True))
        nearest = min(nearest, _half_plane_hit(oy, dy, far_y, False))
        out[i] = min(nearest, max_range)


@kernel
def range_rows(
    poses: FloatArray,
    mounts: FloatArray,
    directions: FloatArray,
    boxes: FloatArray,
    kerb_y: FloatArray,
    far_y: FloatArray,
    max_range: float,
    out: FloatArray,
) -> None:
    """``out[j]``: :func:`range_row` at pose ``j`` against boxes and lines of row ``j % rows``."""
    nb, nk, nf = boxes.shape[0], kerb_y.shape[0], far_y.shape[0]
    for j in range(poses.shape[0]):
        range_row(
            poses[j, 0],
            poses[j, 1],
            poses[j, 2],
            mounts,
            directions,
            boxes[j % nb],
            kerb_y[j % nk],
            far_y[j % nf],
            max_range,
            out[j],
        )


__all__ = ["SensorLayout", "default_layout", "ranges", "sensor_rays"]
