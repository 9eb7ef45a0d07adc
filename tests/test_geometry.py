"""Exact footprint geometry against an independent brute-force reference."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.geometry import boxes_overlap, footprint_clearance, footprint_corners
from park_env.core.scene import SceneParams, build_scene
from park_env.core.vehicle import CAR, ROMEO_4R, VehicleParams

L, W, RO = 4.0, 1.8, 0.8


def _segments_intersect(p1, p2, q1, q2) -> bool:
    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    d1, d2 = orient(q1, q2, p1), orient(q1, q2, p2)
    d3, d4 = orient(p1, p2, q1), orient(p1, p2, q2)
    return d1 * d2 < 0 and d3 * d4 < 0


def _inside(poly, pt) -> bool:
    """Strictly inside a counter-clockwise convex polygon."""
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if (b[0] - a[0]) * (pt[1] - a[1]) - (b[1] - a[1]) * (pt[0] - a[0]) <= 0:
            return False
    return True


def _brute_overlap(rect, box_poly) -> bool:
    if any(_inside(box_poly, p) for p in rect) or any(_inside(rect, p) for p in box_poly):
        return True
    return any(
        _segments_intersect(rect[i], rect[(i + 1) % 4], box_poly[j], box_poly[(j + 1) % 4])
        for i in range(4)
        for j in range(4)
    )


coords = st.floats(-6, 6, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(
    coords,
    coords,
    st.floats(-math.pi, math.pi),
    coords,
    coords,
    st.floats(0.2, 5),
    st.floats(0.2, 3),
)
def test_sat_matches_brute_force(x, y, th, bx, by, bw, bh):
    box = np.array([bx, bx + bw, by, by + bh])
    rect = footprint_corners(np.array([x, y, th]), L, W, RO)
    box_poly = np.array([[bx, by], [bx + bw, by], [bx + bw, by + bh], [bx, by + bh]])
    expected = _brute_overlap(rect, box_poly)
    got = bool(boxes_overlap(np.array([x, y, th]), box[None], L, W, RO)[0])
    assert got == expected


def test_corners_of_goal_pose():
    c = footprint_corners(np.zeros(3), L, W, RO)
    np.testing.assert_allclose(c, [[-RO, -W / 2], [L - RO, -W / 2], [L - RO, W / 2], [-RO, W / 2]])


@settings(max_examples=150, deadline=None)
@given(coords, coords, st.floats(-math.pi, math.pi))
def test_clearance_matches_sampled_boundary_distance(x, y, th):
    box = np.array([[1.0, 3.0, -1.0, 0.5]])
    pose = np.array([x, y, th])
    got = float(footprint_clearance(pose, box, -50.0, 50.0, L, W, RO))
    if boxes_overlap(pose, box, L, W, RO)[0]:
        assert got == 0.0
        return
    rect = footprint_corners(pose, L, W, RO)
    t = np.linspace(0, 1, 400)[:, None]
    edge_pts = np.vstack([rect[i] + t * (rect[(i + 1) % 4] - rect[i]) for i in range(4)])
    bp = np.array([[1.0, -1.0], [3.0, -1.0], [3.0, 0.5], [1.0, 0.5]])
    box_pts = np.vstack([bp[i] + t * (bp[(i + 1) % 4] - bp[i]) for i in range(4)])
    brute = np.min(np.hypot(*(edge_pts[:, None, :] - box_pts[None, :, :]).transpose(2, 0, 1)))
    assert got <= brute + 1e-9
    assert got >= brute - 0.02  # sampling resolution of the reference


def test_batch_of_scenes_broadcasts():
    scenes = [build_scene(CAR), build_scene(CAR, SceneParams(slot_length=8.0))]
    boxes = np.stack([s.boxes for s in scenes])
    poses = np.array([[0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    got = boxes_overlap(poses, boxes, CAR.length, CAR.width, CAR.rear_overhang)
    assert got.shape == (2, 2)
    for i, s in enumerate(scenes):
        one = boxes_overlap(poses[i], s.boxes, CAR.length, CAR.width, CAR.rear_overhang)
        np.testing.assert_array_equal(got[i], one)
    assert not got[0].any() and got[1, 0]  # the second pose reaches into the car behind


def test_vehicle_rejects_bad_values():
    with pytest.raises(ValueError, match="wheelbase"):
        ROMEO_4R.with_changes(wheelbase=-1.0)
    with pytest.raises(ValueError, match="length"):
        ROMEO_4R.with_changes(length=float("nan"))
    with pytest.raises(ValueError, match="rear_overhang"):
        VehicleParams("x", 2.0, 1.0, 1.5, 0.6, 0.5, 0.3, 0.3, 0.1)


# -- touching counts as a collision (docs/metrics.md) ---------------------------------------------
def test_touching_a_box_or_a_line_is_a_collision():
    from park_env.core.geometry import pose_collides

    length, width, rear = 4.0, 2.0, 1.0
    box = np.array([[3.0, 5.0, -1.0, 1.0]])  # the front face of the footprint at x = 3
    far = 100.0

    def hits(x: float, kerb: float = -50.0) -> bool:
        return bool(pose_collides(x, 0.0, 0.0, box, kerb, far, length, width, rear))

    assert hits(0.0)  # front bumper exactly on the box's face: touching
    assert not hits(-1e-9)  # a gap, however small, is clear
    assert hits(1e-9)  # overlap
    assert bool(pose_collides(-20.0, 0.0, 0.0, box, -1.0, far, length, width, rear))  # on the kerb
    assert not bool(pose_collides(-20.0, 0.0, 0.0, box, -1.0 - 1e-9, far, length, width, rear))


def test_a_goal_touching_the_car_behind_is_not_a_valid_scene():
    car = CAR
    with pytest.raises(ValueError, match=r"must be > 0, got 0\.0: .* touching counts"):
        build_scene(car, SceneParams(slot_length=1.5 * car.length, goal_rear_gap=0.0))
    scene = build_scene(car, SceneParams(slot_length=1.5 * car.length, goal_rear_gap=1e-6))
    assert not scene.collides(np.array(scene.goal_pose))
