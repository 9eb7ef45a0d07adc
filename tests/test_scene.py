"""The scene contract: geometry from the parameters alone, and validation."""

import math

import numpy as np
import pytest

from park_env.core.scene import SceneParams, build_scene, scene_from_dict
from park_env.core.vehicle import CAR, PRESETS, ROMEO_3R, vehicle_preset


def test_contract_geometry_of_the_default_car_scene():
    s = build_scene(CAR, SceneParams(slot_length=7.0, goal_rear_gap=0.3, kerb_gap=0.2))
    # Corner C of the car ahead: goal front reach + front gap, parked width − W/2.
    front_gap = 7.0 - CAR.length - 0.3
    assert s.corner == pytest.approx((CAR.front_reach + front_gap, CAR.width - CAR.width / 2))
    assert s.kerb_y == pytest.approx(-(CAR.width / 2 + 0.2))
    behind, ahead = s.boxes
    assert behind[1] == pytest.approx(-CAR.rear_overhang - 0.3)
    assert ahead[0] - behind[1] == pytest.approx(7.0)
    assert not s.collides(np.array(s.goal_pose))


def test_default_rear_gap_follows_the_contract():
    s = build_scene(CAR, SceneParams(slot_length=5.0))
    assert s.goal_rear_gap == pytest.approx(min(0.1 * CAR.length, (5.0 - CAR.length) / 2))


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("slot_length", -1.0),
        ("slot_length", 0.0),
        ("street_width", math.nan),
        ("lateral_offset", -2.0),
        ("kerb_gap", math.inf),
        ("goal_rear_gap", -0.1),
    ],
)
def test_bad_parameters_name_the_value(field, value):
    with pytest.raises(ValueError, match=field):
        build_scene(ROMEO_3R, SceneParams(**{field: value}))


def test_start_inside_an_obstacle_is_an_error():
    with pytest.raises(ValueError, match="start pose"):
        build_scene(CAR, SceneParams(lateral_offset=0.5, start_x=-3.0))


def test_unknown_preset_and_parameter():
    with pytest.raises(ValueError, match="nope"):
        vehicle_preset("nope")
    with pytest.raises(ValueError, match="slot_width"):
        SceneParams.from_dict({"slot_width": 3.0})


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_scene_round_trips_through_its_dict(name):
    s = build_scene(PRESETS[name])
    assert scene_from_dict(PRESETS[name], s.to_dict()) == s


def test_start_pose_defaults_to_the_driving_line_and_is_echoed() -> None:
    s = build_scene(CAR)
    assert s.start_pose == (s.start_x, s.lateral_offset, 0.0) and s.starts_on_driving_line
    off = build_scene(CAR, SceneParams(start_y=s.lateral_offset + 0.3, start_heading=-0.2))
    assert off.start_pose == (s.start_x, s.lateral_offset + 0.3, -0.2)
    assert not off.starts_on_driving_line
    d = off.to_dict()
    assert (d["start_y"], d["start_heading"]) == (off.start_y, -0.2)
    assert scene_from_dict(CAR, d) == off
    # A scene dict written before the start pose had these keys still rebuilds.
    old = {k: x for k, x in s.to_dict().items() if k not in ("start_y", "start_heading")}
    assert scene_from_dict(CAR, old) == s


@pytest.mark.parametrize("name", ["start_y", "start_heading"])
def test_start_pose_must_be_finite(name: str) -> None:
    with pytest.raises(ValueError, match=name):
        build_scene(CAR, SceneParams(**{name: math.inf}))


def test_start_pose_inside_an_obstacle_is_named() -> None:
    with pytest.raises(ValueError, match="start_heading"):
        build_scene(CAR, SceneParams(start_y=0.0, start_x=-3.0, start_heading=0.3))
