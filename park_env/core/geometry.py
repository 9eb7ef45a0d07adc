"""Exact footprint geometry as array code: collision and clearance for batches of poses.

A pose is ``(x, y, heading)`` of the rear-axle midpoint. The footprint is the rectangle that
reaches ``rear_overhang`` behind the rear axle, ``length − rear_overhang`` ahead of it and
``width / 2`` to each side. Obstacles are axis-aligned boxes ``(xmin, xmax, ymin, ymax)`` and two
half-planes: below the kerb line ``y = kerb_y`` and above the far line ``y = far_y``.

Every function takes poses of shape ``(..., 3)`` and broadcasts the obstacle arrays against the
leading dimensions, so one call checks a sampled path of one scene, or one pose in each of a
batch of scenes (boxes of shape ``(N, K, 4)``, lines of shape ``(N,)``).

The rectangle-against-box test is the separating-axis theorem on the four candidate axes, so it
is exact: touching is not a collision, any overlap of positive area is.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


def footprint_corners(
    poses: ArrayLike, length: float, width: float, rear_overhang: float
) -> FloatArray:
    """Corners of the footprint, shape ``(..., 4, 2)``: rear-right, front-right, front-left,
    rear-left (counter-clockwise)."""
    p = np.asarray(poses, dtype=float)
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    along = np.array(
        [-rear_overhang, length - rear_overhang, length - rear_overhang, -rear_overhang]
    )
    side = np.array([-width / 2, -width / 2, width / 2, width / 2])
    cx = p[..., 0, None] + along * c[..., None] - side * s[..., None]
    cy = p[..., 1, None] + along * s[..., None] + side * c[..., None]
    return np.stack([cx, cy], axis=-1)


def _footprint_frame(
    poses: ArrayLike, length: float, rear_overhang: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Centre of the footprint, and cos/sin of the heading."""
    p = np.asarray(poses, dtype=float)
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    mid = (length - 2 * rear_overhang) / 2  # rear axle to footprint centre
    return p[..., 0] + mid * c, p[..., 1] + mid * s, c, s


def boxes_overlap(
    poses: ArrayLike,
    boxes: ArrayLike,
    length: float,
    width: float,
    rear_overhang: float,
) -> BoolArray:
    """Whether each footprint overlaps each box: shape ``(..., K)`` for boxes ``(..., K, 4)``."""
    frame = _footprint_frame(poses, length, rear_overhang)
    return _overlap_in_frame(frame, boxes, length, width)


def _overlap_in_frame(
    frame: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    boxes: ArrayLike,
    length: float,
    width: float,
) -> BoolArray:
    fx, fy, c, s = frame
    b = np.asarray(boxes, dtype=float)
    bx = (b[..., 0] + b[..., 1]) / 2
    by = (b[..., 2] + b[..., 3]) / 2
    bhx = (b[..., 1] - b[..., 0]) / 2
    bhy = (b[..., 3] - b[..., 2]) / 2
    fx, fy, c, s = fx[..., None], fy[..., None], c[..., None], s[..., None]
    ac, as_ = np.abs(c), np.abs(s)
    hl, hw = length / 2, width / 2
    dx, dy = bx - fx, by - fy
    # Separating axes: world x, world y, footprint long axis u, footprint lateral axis n.
    sep_x = np.abs(dx) >= bhx + hl * ac + hw * as_
    sep_y = np.abs(dy) >= bhy + hl * as_ + hw * ac
    sep_u = np.abs(dx * c + dy * s) >= hl + bhx * ac + bhy * as_
    sep_n = np.abs(-dx * s + dy * c) >= hw + bhx * as_ + bhy * ac
    return ~(sep_x | sep_y | sep_u | sep_n)


def footprint_collides(
    poses: ArrayLike,
    boxes: ArrayLike,
    kerb_y: ArrayLike,
    far_y: ArrayLike,
    length: float,
    width: float,
    rear_overhang: float,
) -> BoolArray:
    """Whether each footprint overlaps any box, crosses the kerb line or the far line."""
    frame = _footprint_frame(poses, length, rear_overhang)
    hit_box = _overlap_in_frame(frame, boxes, length, width).any(axis=-1)
    _, fy, c, s = frame
    half_height = length / 2 * np.abs(s) + width / 2 * np.abs(c)  # half extent along y
    below_kerb = fy - half_height < np.asarray(kerb_y)
    beyond_far = fy + half_height > np.asarray(far_y)
    return np.asarray(hit_box | below_kerb | beyond_far)


def _point_box_distance(px: FloatArray, py: FloatArray, box: FloatArray) -> FloatArray:
    """Distance from points to axis-aligned boxes (0 inside); box broadcasts as ``(..., 4)``."""
    ddx = np.maximum(np.maximum(box[..., 0] - px, px - box[..., 1]), 0.0)
    ddy = np.maximum(np.maximum(box[..., 2] - py, py - box[..., 3]), 0.0)
    return np.hypot(ddx, ddy)


def footprint_clearance(
    poses: ArrayLike,
    boxes: ArrayLike,
    kerb_y: ArrayLike,
    far_y: ArrayLike,
    length: float,
    width: float,
    rear_overhang: float,
) -> FloatArray:
    """Exact distance from each footprint to the nearest obstacle, 0 where they overlap.

    Two disjoint convex polygons are nearest at a vertex of one of them, so the distance is the
    least of corner-to-box distances and box-corner-to-footprint distances.
    """
    p = np.asarray(poses, dtype=float)
    b = np.asarray(boxes, dtype=float)
    corners = footprint_corners(p, length, width, rear_overhang)  # (..., 4, 2)
    # Footprint corners against every box: (..., K, 4).
    d_a = _point_box_distance(
        corners[..., None, :, 0], corners[..., None, :, 1], b[..., :, None, :]
    )
    # Box corners in the footprint frame, against the footprint box: (..., K, 4).
    bxs = np.stack([b[..., 0], b[..., 1], b[..., 1], b[..., 0]], axis=-1)
    bys = np.stack([b[..., 2], b[..., 2], b[..., 3], b[..., 3]], axis=-1)
    c = np.cos(p[..., 2])[..., None, None]
    s = np.sin(p[..., 2])[..., None, None]
    rx = bxs - p[..., 0, None, None]
    ry = bys - p[..., 1, None, None]
    lx, ly = rx * c + ry * s, -rx * s + ry * c
    own = np.array([-rear_overhang, length - rear_overhang, -width / 2, width / 2])
    d_b = _point_box_distance(lx, ly, own)
    to_boxes = np.minimum(d_a.min(axis=-1), d_b.min(axis=-1)).min(axis=-1)
    overlap = boxes_overlap(p, b, length, width, rear_overhang).any(axis=-1)
    to_boxes = np.where(overlap, 0.0, to_boxes)
    ys = corners[..., 1]
    to_kerb = np.maximum(ys.min(axis=-1) - np.asarray(kerb_y), 0.0)
    to_far = np.maximum(np.asarray(far_y) - ys.max(axis=-1), 0.0)
    return np.asarray(np.minimum(np.minimum(to_boxes, to_kerb), to_far))
