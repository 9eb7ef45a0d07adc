"""Exact footprint geometry as array code: collision and clearance for batches of poses.

A pose is ``(x, y, heading)`` of the rear-axle midpoint. The footprint is the rectangle that
reaches ``rear_overhang`` behind the rear axle, ``length − rear_overhang`` ahead of it and
``width / 2`` to each side. Obstacles are axis-aligned boxes ``(xmin, xmax, ymin, ymax)`` and two
half-planes: below the kerb line ``y = kerb_y`` and above the far line ``y = far_y``.

Every function takes poses of shape ``(..., 3)`` and broadcasts the obstacle arrays against the
leading dimensions, so one call checks a sampled path of one scene, or one pose in each of a
batch of scenes (boxes of shape ``(N, K, 4)``, lines of shape ``(N,)``).

The rectangle-against-box test is the separating-axis theorem on the four candidate axes, so it
is exact. **Touching counts as a collision** (the contract's safe reading, ``docs/metrics.md``):
the footprint is clear of a box only when a separating axis leaves a positive gap, and clear of
a line only when it lies strictly on the free side.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from park_env.core.jit import kernel

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


# -- angles: the one definition of wrapping that metrics, tracker, envs and agents share -------
def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Angle wrapped to [−π, π)."""
    a = np.asarray(angle, dtype=float)
    return np.asarray((a + np.pi) % (2 * np.pi) - np.pi)


@kernel
def wrapped(angle: float) -> float:
    """One angle wrapped to [−π, π), as :func:`wrap_angle` (callable from the kernels)."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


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


def boxes_overlap(
    poses: ArrayLike,
    boxes: ArrayLike,
    length: float,
    width: float,
    rear_overhang: float,
) -> BoolArray:
    """Whether each footprint overlaps each box: shape ``(..., K)`` for boxes ``(..., K, 4)``."""
    p, b = _poses(poses), _boxes(boxes)
    lead = np.broadcast_shapes(p.shape[:-1], b.shape[:-2])
    out = np.empty((math.prod(lead), b.shape[-2]), dtype=bool)
    overlap_rows(
        broadcast_rows(p, lead, 1), broadcast_rows(b, lead, 2), length, width, rear_overhang, out
    )
    return out.reshape(*lead, b.shape[-2])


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
    p, b = _poses(poses), _boxes(boxes)
    kerb, far = np.asarray(kerb_y, dtype=float), np.asarray(far_y, dtype=float)
    lead = np.broadcast_shapes(p.shape[:-1], b.shape[:-2], kerb.shape, far.shape)
    out = np.empty(math.prod(lead), dtype=bool)
    collides_rows(
        broadcast_rows(p, lead, 1),
        broadcast_rows(b, lead, 2),
        broadcast_rows(kerb, lead, 0),
        broadcast_rows(far, lead, 0),
        length,
        width,
        rear_overhang,
        out,
    )
    return out.reshape(lead)


def _poses(poses: ArrayLike) -> FloatArray:
    p = np.asarray(poses, dtype=float)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"poses must have shape (..., 3), got {p.shape}")
    return p


def _boxes(boxes: ArrayLike) -> FloatArray:
    b = np.asarray(boxes, dtype=float)
    if b.ndim < 2 or b.shape[-1] != 4:
        raise ValueError(f"boxes must have shape (..., K, 4), got {b.shape}")
    return b


def broadcast_rows(a: FloatArray, lead: tuple[int, ...], tail: int) -> FloatArray:
    """``a`` (leading shape broadcasting to ``lead``, ``tail`` trailing axes) as rows for a
    kernel that reads row ``j % len(rows)`` for flat index j over ``lead``.

    A leading shape that is a suffix of ``lead`` (one scene's obstacles against a path, one per
    scene against a batch) needs no copy; any other broadcast is materialised.
    """
    own = a.shape[: a.ndim - tail]
    tail_shape = a.shape[a.ndim - tail :]
    if own != lead[len(lead) - len(own) :]:
        a = np.broadcast_to(a, lead + tail_shape)
    rows = math.prod(a.shape[: a.ndim - tail])
    return np.ascontiguousarray(a).reshape(rows, *tail_shape)


# -- kernels (one row per pose) -------------------------------------------------------------------
@kernel
def box_overlap(
    fx: float,
    fy: float,
    c: float,
    s: float,
    hl: float,
    hw: float,
    box: FloatArray,
) -> bool:
    """SAT test of the footprint (centre, heading cos/sin, half length/width) against a box."""
    bx = (box[0] + box[1]) / 2
    by = (box[2] + box[3]) / 2
    bhx = (box[1] - box[0]) / 2
    bhy = (box[3] - box[2]) / 2
    ac, as_ = abs(c), abs(s)
    dx, dy = bx - fx, by - fy
    # Separating axes: world x, world y, footprint long axis u, footprint lateral axis n.
    # A gap of exactly 0 (touching) separates nothing: touching is a collision.
    if abs(dx) > bhx + hl * ac + hw * as_:
        return False
    if abs(dy) > bhy + hl * as_ + hw * ac:
        return False
    if abs(dx * c + dy * s) > hl + bhx * ac + bhy * as_:
        return False
    return not abs(-dx * s + dy * c) > hw + bhx * as_ + bhy * ac


@kernel
def pose_collides(
    x: float,
    y: float,
    heading: float,
    boxes: FloatArray,
    kerb_y: float,
    far_y: float,
    length: float,
    width: float,
    rear_overhang: float,
) -> bool:
    """Whether the footprint at one pose overlaps a box ``(K, 4)`` or crosses a line."""
    c, s = np.cos(heading), np.sin(heading)
    mid = (length - 2 * rear_overhang) / 2  # rear axle to footprint centre
    fx, fy = x + mid * c, y + mid * s
    hl, hw = length / 2, width / 2
    half_height = length / 2 * abs(s) + width / 2 * abs(c)  # half extent along y
    if fy - half_height <= kerb_y or fy + half_height >= far_y:  # on a line: touching
        return True
    for k in range(boxes.shape[0]):
        if box_overlap(fx, fy, c, s, hl, hw, boxes[k]):
            return True
    return False


@kernel
def collides_rows(
    poses: FloatArray,
    boxes: FloatArray,
    kerb_y: FloatArray,
    far_y: FloatArray,
    length: float,
    width: float,
    rear_overhang: float,
    out: BoolArray,
) -> None:
    """``out[j]``: pose ``j`` against boxes, kerb and far line rows ``j % rows``."""
    nb, nk, nf = boxes.shape[0], kerb_y.shape[0], far_y.shape[0]
    for j in range(poses.shape[0]):
        out[j] = pose_collides(
            poses[j, 0],
            poses[j, 1],
            poses[j, 2],
            boxes[j % nb],
            kerb_y[j % nk],
            far_y[j % nf],
            length,
            width,
            rear_overhang,
        )


@kernel
def overlap_rows(
    poses: FloatArray,
    boxes: FloatArray,
    length: float,
    width: float,
    rear_overhang: float,
    out: BoolArray,
) -> None:
    """``out[j, k]``: pose ``j`` overlaps box ``k`` of boxes row ``j % rows``."""
    nb = boxes.shape[0]
    mid = (length - 2 * rear_overhang) / 2
    hl, hw = length / 2, width / 2
    for j in range(poses.shape[0]):
        c, s = np.cos(poses[j, 2]), np.sin(poses[j, 2])
        fx, fy = poses[j, 0] + mid * c, poses[j, 1] + mid * s
        row = boxes[j % nb]
        for k in range(row.shape[0]):
            out[j, k] = box_overlap(fx, fy, c, s, hl, hw, row[k])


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
