"""Range sensors of park_env.sim.sensors: exact ray casts against boxes and lines."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.scene import build_scene
from park_env.core.vehicle import CAR, PRESETS, ROMEO_4R
from park_env.sim.sensors import SensorLayout, default_layout, ranges, sensor_rays

NO_BOXES = np.zeros((0, 4))


def one_sensor(direction: float = 0.0, mount: tuple[float, float] = (0.0, 0.0)) -> SensorLayout:
    return SensorLayout(names=("s",), mounts=(mount,), directions=(direction,), max_range=10.0)


# -- layout ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"names": ()}, "at least one"),
        ({"names": ("a", "a")}, "unique"),
        ({"names": ("a", "")}, "non-empty"),
        ({"directions": (0.0,)}, "as many"),
        ({"mounts": ((0.0, math.nan), (0.0, 0.0))}, "left"),
        ({"mounts": ((0.0,), (0.0, 0.0))}, "forward, left"),
        ({"directions": (0.0, math.inf)}, "direction of sensor 'b'"),
        ({"max_range": 0.0}, "max_range"),
    ],
)
def test_invalid_layouts_raise(kwargs: dict[str, object], match: str) -> None:
    values: dict[str, object] = {
        "names": ("a", "b"),
        "mounts": ((0.0, 0.0), (1.0, 0.0)),
        "directions": (0.0, 1.0),
        "max_range": 5.0,
    }
    values.update(kwargs)
    with pytest.raises(ValueError, match=match):
        SensorLayout(**values)  # type: ignore[arg-type]


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_default_layout_mounts_sit_on_the_footprint_edge(name: str) -> None:
    vehicle = PRESETS[name]
    layout = default_layout(vehicle)
    assert layout.size == 10
    assert layout.max_range == pytest.approx(1.5 * vehicle.length)
    forward, left = layout.mount_array().T
    on_front_or_rear = np.isclose(forward, vehicle.front_reach) | np.isclose(
        forward, -vehicle.rear_overhang
    )
    on_side = np.isclose(np.abs(left), vehicle.width / 2)
    assert np.all(on_front_or_rear | on_side)
    assert np.all((forward >= -vehicle.rear_overhang) & (forward <= vehicle.front_reach))
    assert np.all(np.abs(left) <= vehicle.width / 2)
    # Every ray leaves the body: a point just along it lies outside the footprint.
    d = layout.direction_array()
    ahead_f, ahead_l = forward + 1e-6 * np.cos(d), left + 1e-6 * np.sin(d)
    in_body = (
        (ahead_f > -vehicle.rear_overhang)
        & (ahead_f < vehicle.front_reach)
        & (np.abs(ahead_l) < vehicle.width / 2)
    )
    assert not np.any(in_body)
    assert layout.index("front_kerb_side") == layout.names.index("front_kerb_side")
    with pytest.raises(ValueError, match="no sensor"):
        layout.index("roof")


# -- hand-computed readings ------------------------------------------------------------------
def test_single_ray_against_a_box() -> None:
    layout = one_sensor()
    box = np.array([[5.0, 6.0, -1.0, 1.0]])
    assert ranges([0.0, 0.0, 0.0], layout, box, -100.0, 100.0) == pytest.approx([5.0])
    # Heading towards the box's corner region: enters through the face x = 5 at y = 5 tan 0.1.
    assert ranges([0.0, 0.0, 0.1], layout, box, -100.0, 100.0) == pytest.approx(
        [5.0 / math.cos(0.1)]
    )
    # Pointing away, or passing beside it: nothing within range.
    assert ranges([0.0, 0.0, math.pi], layout, box, -100.0, 100.0) == pytest.approx([10.0])
    assert ranges([0.0, 1.5, 0.0], layout, box, -100.0, 100.0) == pytest.approx([10.0])
    # Grazing along the box's top face counts as touching it.
    assert ranges([0.0, 1.0, 0.0], layout, box, -100.0, 100.0) == pytest.approx([5.0])
    # Mounted inside the box: 0.
    assert ranges([5.5, 0.0, 0.3], layout, box, -100.0, 100.0) == pytest.approx([0.0])
    # Through the bottom face, heading straight up from below.
    assert ranges([5.2, -4.0, math.pi / 2], layout, box, -100.0, 100.0) == pytest.approx([3.0])


def test_single_ray_against_the_kerb_and_far_lines() -> None:
    down, up = one_sensor(-math.pi / 2), one_sensor(math.pi / 4)
    assert ranges([0.0, 1.0, 0.0], down, NO_BOXES, -1.0, 5.0) == pytest.approx([2.0])
    assert ranges([0.0, 1.0, 0.0], up, NO_BOXES, -1.0, 5.0) == pytest.approx([4.0 * math.sqrt(2)])
    assert ranges([0.0, -2.0, 0.0], up, NO_BOXES, -1.0, 5.0) == pytest.approx([0.0])  # in kerb
    assert ranges([0.0, 6.0, 0.0], down, NO_BOXES, -1.0, 5.0) == pytest.approx([0.0])  # beyond
    along = one_sensor(0.0)
    assert ranges([0.0, 1.0, 0.0], along, NO_BOXES, -1.0, 5.0) == pytest.approx([10.0])


def test_mount_offset_and_heading_place_the_ray() -> None:
    layout = one_sensor(direction=-math.pi / 2, mount=(2.0, -0.5))  # right side, 2 m forward
    pose = [1.0, 3.0, math.pi / 2]  # heading +y: the mount is at (1.5, 5.0), the ray points +x
    origins, directions = sensor_rays(pose, layout)
    np.testing.assert_allclose(origins[0], [1.5, 5.0], atol=1e-12)
    np.testing.assert_allclose(directions[0], [1.0, 0.0], atol=1e-12)
    box = np.array([[4.0, 5.0, 4.0, 6.0]])
    assert ranges(pose, layout, box, -10.0, 10.0) == pytest.approx([2.5])


def test_goal_pose_readings_in_the_default_scene() -> None:
    for vehicle in (CAR, ROMEO_4R):
        scene = build_scene(vehicle)
        layout = default_layout(vehicle, max_range=100.0)
        r = dict(
            zip(
                layout.names,
                ranges(scene.goal_pose, layout, scene.boxes, scene.kerb_y, scene.far_y),
                strict=True,
            )
        )
        assert r["front"] == pytest.approx(scene.front_gap)
        assert r["rear"] == pytest.approx(scene.goal_rear_gap)
        for side in ("front_kerb_side", "rear_kerb_side"):
            assert r[side] == pytest.approx(scene.kerb_gap)
        for corner in ("front_kerb_corner", "rear_kerb_corner"):
            assert r[corner] == pytest.approx(scene.kerb_gap * math.sqrt(2))
        to_far = scene.far_y - vehicle.width / 2
        for side in ("front_street_side", "rear_street_side"):
            assert r[side] == pytest.approx(to_far)


def test_readings_are_capped_at_max_range() -> None:
    scene = build_scene(CAR)
    layout = default_layout(CAR, max_range=0.3)
    r = ranges(scene.goal_pose, layout, scene.boxes, scene.kerb_y, scene.far_y)
    assert r.max() == pytest.approx(0.3)
    assert r[layout.index("front_kerb_side")] == pytest.approx(scene.kerb_gap)


# -- batching --------------------------------------------------------------------------------
def test_broadcasting_over_poses_and_scenes() -> None:
    rng = np.random.default_rng(3)
    layout = default_layout(CAR)
    scenes = [build_scene(CAR), build_scene(ROMEO_4R)]
    boxes = np.stack([s.boxes for s in scenes])
    kerb = np.array([s.kerb_y for s in scenes])
    far = np.array([s.far_y for s in scenes])
    poses = np.stack([np.array(s.start_pose) for s in scenes])
    batch = ranges(poses, layout, boxes, kerb, far)
    assert batch.shape == (2, layout.size)
    for i, s in enumerate(scenes):
        single = ranges(s.start_pose, layout, s.boxes, s.kerb_y, s.far_y)
        np.testing.assert_array_equal(batch[i], single)
    # Many poses in one scene: a path of (M, 3) poses against one scene's (K, 4) boxes.
    path = np.column_stack([rng.uniform(-2, 8, 7), rng.uniform(0, 3, 7), rng.uniform(-1, 1, 7)])
    s = scenes[0]
    many = ranges(path, layout, s.boxes, s.kerb_y, s.far_y)
    assert many.shape == (7, layout.size)
    for m in range(7):
        np.testing.assert_array_equal(many[m], ranges(path[m], layout, s.boxes, s.kerb_y, s.far_y))


def test_bad_shapes_raise() -> None:
    layout = default_layout(CAR)
    with pytest.raises(ValueError, match="poses"):
        ranges([0.0, 0.0], layout, NO_BOXES, -1.0, 1.0)
    with pytest.raises(ValueError, match="boxes"):
        ranges([0.0, 0.0, 0.0], layout, np.zeros((2, 3)), -1.0, 1.0)


# -- property: the reading is where the ray first meets an obstacle -------------------------
def _inside_depth(points: np.ndarray, boxes: np.ndarray, kerb: float, far: float) -> np.ndarray:
    """Signed depth of each point inside the nearest-surface obstacle: > 0 strictly inside,
    0 on a boundary, < 0 outside (then minus the distance to the obstacles)."""
    px, py = points[..., 0, None], points[..., 1, None]
    inner_x = np.minimum(px - boxes[:, 0], boxes[:, 1] - px)
    inner = np.minimum(inner_x, np.minimum(py - boxes[:, 2], boxes[:, 3] - py))
    ddx = np.maximum(np.maximum(boxes[:, 0] - px, px - boxes[:, 1]), 0.0)
    ddy = np.maximum(np.maximum(boxes[:, 2] - py, py - boxes[:, 3]), 0.0)
    box_depth = np.where(inner >= 0, inner, -np.hypot(ddx, ddy))
    depth = np.concatenate(
        [box_depth, (kerb - points[..., 1])[..., None], (points[..., 1] - far)[..., None]], axis=-1
    )
    return depth.max(axis=-1)


coord = st.floats(-6, 6)


@st.composite
def scene_and_layout(draw: st.DrawFn) -> tuple[np.ndarray, SensorLayout, np.ndarray, float, float]:
    k = draw(st.integers(0, 3))
    boxes = []
    for _ in range(k):
        x0, y0 = draw(coord), draw(coord)
        boxes.append([x0, x0 + draw(st.floats(0.1, 3)), y0, y0 + draw(st.floats(0.1, 3))])
    kerb = draw(st.floats(-8, -1))
    far = draw(st.floats(1, 8))
    s = draw(st.integers(1, 4))
    layout = SensorLayout(
        names=tuple(f"s{i}" for i in range(s)),
        mounts=tuple((draw(st.floats(-1, 3)), draw(st.floats(-1, 1))) for _ in range(s)),
        directions=tuple(
            draw(
                st.one_of(
                    st.sampled_from([0.0, math.pi / 2, math.pi, -math.pi / 2]),
                    st.floats(-math.pi, math.pi),
                )
            )
            for _ in range(s)
        ),
        max_range=draw(st.floats(0.5, 12)),
    )
    pose = np.array([draw(coord), draw(st.floats(-0.9, 0.9)), draw(st.floats(-math.pi, math.pi))])
    return pose, layout, np.array(boxes).reshape(k, 4), kerb, far


@settings(max_examples=300, deadline=None)
@given(scene_and_layout())
def test_a_reading_stops_at_the_first_obstacle_boundary(
    case: tuple[np.ndarray, SensorLayout, np.ndarray, float, float],
) -> None:
    pose, layout, boxes, kerb, far = case
    r = ranges(pose, layout, boxes, kerb, far)
    assert r.shape == (layout.size,)
    assert np.all((r >= 0) & (r <= layout.max_range))
    origins, directions = sensor_rays(pose, layout)
    tol = 1e-9
    for i in range(layout.size):
        o, d = origins[i], directions[i]
        if r[i] == 0:  # the mount is inside or on an obstacle
            assert _inside_depth(o, boxes, kerb, far) >= -tol
            continue
        # The segment before the reading is free of obstacles.
        ts = np.linspace(0.0, r[i], 200)[1:-1]
        assert np.all(_inside_depth(o + ts[:, None] * d, boxes, kerb, far) <= tol)
        if r[i] < layout.max_range:  # the hit point lies on an obstacle boundary
            assert abs(_inside_depth(o + r[i] * d, boxes, kerb, far)) <= tol
