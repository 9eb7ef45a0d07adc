"""ParkingVehicle: park_env's kinematics inside a real highway-env vehicle on a real road."""

from __future__ import annotations

import math

import numpy as np
import pytest
from highway_env.road.road import Road, RoadNetwork
from highway_env.vehicle.kinematics import Vehicle
from highway_env.vehicle.objects import Obstacle

from park_env.core.geometry import footprint_corners
from park_env.core.vehicle import CAR, ROMEO_3R, VehicleParams
from park_env.sim import kinematics
from park_env.sim.hw_vehicle import ParkingVehicle
from park_env.sim.kinematics import ActuatorParams


def empty_road(record_history: bool = False) -> Road:
    return Road(
        network=RoadNetwork(),
        np_random=np.random.RandomState(0),
        record_history=record_history,
    )


def mid_wheelbase(v: ParkingVehicle) -> np.ndarray:
    x, y, heading = v.rear_axle_pose
    half = v.actuator.wheelbase / 2
    return np.array([x + half * math.cos(heading), y + half * math.sin(heading)])


# -- agreement with highway-env's own kinematic bicycle --------------------------------------
def _run_both(
    vehicle: VehicleParams, steer: float, speed: float, dt: float, duration: float
) -> tuple[float, float]:
    """Max distance between highway-env's centre and our mid-wheelbase point, and the max
    heading difference, driving the same constant steering and speed."""
    wheelbase = vehicle.wheelbase
    beta = math.atan(0.5 * math.tan(steer))
    theirs = Vehicle(empty_road_with_lane(), [0.0, 0.0], 0.3, speed / math.cos(beta))
    theirs.LENGTH = wheelbase  # lf = lr = LENGTH / 2: our wheelbase
    theirs.act({"steering": steer, "acceleration": 0.0})
    rear = (-wheelbase / 2 * math.cos(0.3), -wheelbase / 2 * math.sin(0.3), 0.3)
    ours = ParkingVehicle.from_rear_axle(empty_road(), vehicle, rear, speed=speed, steer=steer)
    ours.act({"speed": speed, "steer_rate": 0.0})
    np.testing.assert_allclose(mid_wheelbase(ours), theirs.position, atol=1e-12)
    gap = heading_gap = 0.0
    for _ in range(round(duration / dt)):
        theirs.step(dt)
        ours.step(dt)
        gap = max(gap, float(np.linalg.norm(mid_wheelbase(ours) - theirs.position)))
        heading_gap = max(heading_gap, abs(ours.heading - theirs.heading))
    return gap, heading_gap


def empty_road_with_lane() -> Road:
    # highway-env's own Vehicle needs a lane to be placed on.
    return Road(network=RoadNetwork.straight_road_network(), np_random=np.random.RandomState(0))


@pytest.mark.parametrize("vehicle", [CAR, ROMEO_3R])
@pytest.mark.parametrize("steer_fraction", [0.0, 0.5, -1.0])
@pytest.mark.parametrize("speed_fraction", [1.0, -0.8])
def test_matches_highway_env_bicycle_up_to_its_euler_error(
    vehicle: VehicleParams, steer_fraction: float, speed_fraction: float
) -> None:
    steer = steer_fraction * vehicle.max_steer
    speed = speed_fraction * vehicle.cruise_speed
    dt, duration = 0.01, 3.0 / vehicle.cruise_speed  # 3 m of travel
    gap, heading_gap = _run_both(vehicle, steer, speed, dt, duration)
    # Both headings grow linearly in time: they agree to rounding.
    assert heading_gap < 1e-9
    # highway-env's explicit Euler (a left Riemann sum of the velocity) is off the exact arc by
    # |v_c| dt/2 · |u(t) − u(0)| · (1 + O((ω dt)²)), u the direction of travel: at most one
    # step of travel |v_c| dt, reached after half a turn; ω dt < 0.01 here.
    beta = math.atan(0.5 * math.tan(steer))
    assert gap <= 1.001 * abs(speed) / math.cos(beta) * dt


def test_the_gap_is_first_order_in_highway_envs_step() -> None:
    steer, speed = 0.5, 1.0
    coarse, _ = _run_both(CAR, steer, speed, 0.02, 4.0)
    fine, _ = _run_both(CAR, steer, speed, 0.01, 4.0)
    assert coarse > 1e-4
    assert coarse / fine == pytest.approx(2.0, rel=0.05)


# -- the vehicle's state -----------------------------------------------------------------------
def test_position_is_the_footprint_centre_and_polygon_matches_park_env_geometry() -> None:
    pose = (1.0, -0.5, 0.7)
    v = ParkingVehicle.from_rear_axle(empty_road(), CAR, pose, speed=0.5, steer=0.2)
    np.testing.assert_allclose(v.rear_axle_pose, pose, atol=1e-12)
    assert (v.LENGTH, v.WIDTH) == (CAR.length, CAR.width)
    assert v.diagonal == pytest.approx(math.hypot(CAR.length, CAR.width))
    ours = footprint_corners(np.array(pose), CAR.length, CAR.width, CAR.rear_overhang)
    theirs = v.polygon()[:4]  # rear-right, rear-left, front-left, front-right (closed ring)
    np.testing.assert_allclose(theirs, ours[[0, 3, 2, 1]], atol=1e-12)
    np.testing.assert_allclose(v.kinematic_state, [*pose, 0.5, 0.2], atol=1e-12)
    v.set_rear_axle_pose((0.0, 0.0, 0.0))
    np.testing.assert_allclose(v.position, [CAR.length / 2 - CAR.rear_overhang, 0.0])


def test_steps_are_the_batched_kinematics() -> None:
    actuator = ActuatorParams.from_vehicle(CAR, steer_lag=0.1, speed_lag=0.2)
    v = ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0, 0.0), actuator=actuator, substeps=3)
    state, u = v.kinematic_state, np.array(0.0)
    commands = [(1.0, 0.9), (1.5, 0.2), (-0.5, -0.5), (-0.5, 0.0)] * 5
    for speed, rate in commands:
        v.act({"speed": speed, "steer_rate": rate})
        v.step(0.1)
        state, report = kinematics.step(state, speed, rate, actuator, 0.1, 3, steer_command=u)
        u = report.steer_command
        np.testing.assert_allclose(v.kinematic_state, state, atol=1e-12)
        assert v.last_report is not None
        assert bool(v.last_report.rate_at_limit) == bool(report.rate_at_limit)
    assert v.steer_command == pytest.approx(float(u))


def test_velocity_is_the_centre_velocity() -> None:
    v = ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0, 0.4), speed=-0.8, steer=-0.5)
    v.act({"speed": -0.8, "steer_rate": 0.0})
    before = v.position.copy()
    expected = v.velocity
    h = 1e-6
    v.step(h)
    np.testing.assert_allclose((v.position - before) / h, expected, atol=1e-5)
    assert np.linalg.norm(expected) > abs(v.speed)  # the centre swings out around the turn


# -- on a highway-env road -------------------------------------------------------------------
def test_drives_on_a_road_without_lanes_and_records_history() -> None:
    road = empty_road(record_history=True)
    v = ParkingVehicle.from_rear_axle(road, CAR, (0.0, 0.0, 0.0))
    road.vehicles.append(v)
    assert v.lane is None and v.lane_index is None
    v.act({"speed": 1.0, "steer_rate": 0.2})
    for _ in range(10):
        road.act()  # no new action: the last one is repeated
        road.step(0.1)
    assert v.rear_axle_pose[0] > 0.5 and v.steer == pytest.approx(0.2)
    assert len(v.history) == 10
    past = v.history[0]
    assert isinstance(past, ParkingVehicle) and past.params is CAR
    np.testing.assert_allclose(past.position, v.position)


def test_on_a_road_with_lanes_it_finds_its_lane() -> None:
    road = empty_road_with_lane()
    v = ParkingVehicle.make_on_lane(road, ("0", "1", 1), 20.0, speed=0.0)
    assert isinstance(v, ParkingVehicle) and v.lane_index == ("0", "1", 1)
    assert v.lane is not None and v.on_road
    road.vehicles.append(v)
    v.act({"speed": 1.0, "steer_rate": 0.0})
    road.step(0.5)
    assert v.lane_index == ("0", "1", 1)
    assert v.to_dict()["vx"] > 0


def test_hitting_an_obstacle_crashes_and_brakes_to_rest() -> None:
    road = empty_road()
    v = ParkingVehicle.from_rear_axle(road, ROMEO_3R, (0.0, 0.0, 0.0), speed=0.2)
    road.vehicles.append(v)
    wall = Obstacle(None, [3.0, 0.0])  # 2 m × 2 m: its face is at x = 2
    wall.road = road
    road.objects.append(wall)
    v.act({"speed": 0.2, "steer_rate": 0.0})
    steps = 0
    while not v.crashed and steps < 200:
        road.step(0.1)
        steps += 1
    assert v.crashed
    # Contact within a step's travel of the front bumper meeting the face at x = 2.
    assert steps > 1
    front = v.rear_axle_pose[0] + ROMEO_3R.front_reach
    assert front == pytest.approx(2.0, abs=0.2 * 0.1 + 1e-9)
    for _ in range(10):
        v.step(0.1)
    assert v.speed == 0.0


def test_predicts_along_its_arc() -> None:
    v = ParkingVehicle.from_rear_axle(empty_road(), CAR, (0.0, 0.0, 0.0), speed=1.0, steer=0.3)
    positions, headings = v.predict_trajectory_constant_speed(np.array([0.5, 1.0, 2.0]))
    assert headings[-1] == pytest.approx(2.0 * math.tan(0.3) / CAR.wheelbase)
    radius = CAR.wheelbase / math.tan(0.3)
    for p, h in zip(positions, headings, strict=True):
        rear = p - (CAR.length / 2 - CAR.rear_overhang) * np.array([math.cos(h), math.sin(h)])
        assert math.hypot(rear[0], rear[1] - radius) == pytest.approx(radius)
    assert v.rear_axle_pose == pytest.approx([0.0, 0.0, 0.0])  # the vehicle itself stays


def test_renders_with_highway_env_graphics() -> None:
    import pygame
    from highway_env.road.graphics import WorldSurface
    from highway_env.vehicle.graphics import VehicleGraphics

    size = (200, 200)
    surface = WorldSurface(size, 0, pygame.Surface(size))
    surface.fill((0, 0, 0))
    surface.origin = np.array([-10.0, -10.0])
    v = ParkingVehicle.from_rear_axle(empty_road(), CAR, (0.0, 0.0, 0.5))
    VehicleGraphics.display(v, surface, offscreen=True)
    pixels = pygame.surfarray.array3d(surface)
    centre = surface.vec2pix(v.position)
    assert pixels[centre[0], centre[1]].any()  # the body is drawn where position says


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("action", "match"),
    [
        ({"speed": 1.0}, "exactly the keys"),
        ({"speed": 1.0, "steer_rate": 0.0, "steering": 0.1}, "exactly the keys"),
        ({"speed": math.nan, "steer_rate": 0.0}, "speed"),
        ({"speed": 1.0, "steer_rate": "left"}, "steer_rate"),
        ([1.0, 0.0], "mapping"),
    ],
)
def test_bad_actions_raise(action: object, match: str) -> None:
    v = ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=match):
        v.act(action)  # type: ignore[arg-type]


def test_bad_construction_raises() -> None:
    with pytest.raises(ValueError, match="max_steer"):
        ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0, 0.0), steer=1.0)
    with pytest.raises(ValueError, match="substeps"):
        ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0, 0.0), substeps=0)
    with pytest.raises(ValueError, match="heading"):
        ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0, math.inf))
    with pytest.raises(ValueError, match="pose"):
        ParkingVehicle.from_rear_axle(None, CAR, (0.0, 0.0))
