"""Bounds on δ and the section 3.8 speed choice against hand-computed values."""

import math

import pytest

from park_env.core.delta import (
    K1,
    K2,
    K3,
    Outcome,
    choose_delta_and_speed,
    delta_bounds,
    max_speed_for_delta,
    steering_rate_bounds,
)
from park_env.core.scene import build_scene
from park_env.core.two_arc import TwoArc, r2_min
from park_env.core.vehicle import CAR, ROMEO_3R


def test_steering_rate_bounds_by_hand():
    m = TwoArc(r1=2.0, r2=4.0, delta_y=1.0)
    d5, d6, d7 = steering_rate_bounds(m, speed=0.5, wheelbase=1.5, max_steer_rate=0.25)
    scale = 0.5 * 1.5 / (3 * 0.25)  # = 1
    assert d5 == pytest.approx(6.6 * 0.5 * scale)
    assert d6 == pytest.approx(3.2 * 0.75 * scale)
    assert d7 == pytest.approx(6.6 * 0.25 * scale)


def test_vmax_makes_delta_vel_equal_the_chosen_delta():
    m = TwoArc(r1=2.0, r2=4.0, delta_y=1.0)
    v = max_speed_for_delta(m, 0.8, wheelbase=1.5, max_steer_rate=0.25)
    assert max(steering_rate_bounds(m, v, 1.5, 0.25)) == pytest.approx(0.8)
    assert (K1, K2, K3) == (6.6, 3.2, 6.6)


def test_collision_and_curvature_bounds_by_hand():
    s = build_scene(CAR)
    m = TwoArc(r1=1.5 * CAR.min_radius, r2=15.0, delta_y=s.lateral_offset)
    b = delta_bounds(s, m, CAR.cruise_speed)
    cx, cy = s.corner
    ox, oy = m.centre2
    rc = math.hypot(cx - ox, cy - oy)
    assert b.delta1 == pytest.approx(2 * 15.0 / 3 * math.acos((rc + CAR.width / 2) / 15.0))
    assert b.delta2 == pytest.approx(2 * 15.0 / 3 * math.acos(r2_min(s) / 15.0))
    assert b.delta3 == pytest.approx(2 * m.r1 / 3 * math.acos(1 / 1.5))
    assert b.delta4 == pytest.approx(2 * 15.0 / 3 * math.acos(CAR.min_radius / 15.0))
    assert b.delta_pi6 == pytest.approx(math.pi / 6 * m.r1)
    assert b.delta_col == min(b.delta1, b.delta2, b.delta3, b.delta4, b.delta_pi6)
    assert b.delta_vel == max(b.delta5, b.delta6, b.delta7)


def test_r1_at_rmin_leaves_no_spline_spacing():
    s = build_scene(ROMEO_3R)
    m = TwoArc(r1=ROMEO_3R.min_radius, r2=3.0, delta_y=s.lateral_offset)
    assert delta_bounds(s, m, ROMEO_3R.cruise_speed).delta3 == 0.0
    assert choose_delta_and_speed(s, m).outcome is Outcome.DISCONTINUOUS


def test_the_three_outcomes_follow_the_bounds():
    s = build_scene(ROMEO_3R)
    for r1 in (1.2, 1.6, 2.0, 2.5):
        for r2 in (2.0, 4.0, 8.0):
            m = TwoArc(r1=r1 * ROMEO_3R.min_radius, r2=r2, delta_y=s.lateral_offset)
            c = choose_delta_and_speed(s, m)
            b = c.bounds
            if b.delta_vel <= b.delta_col:
                assert c.outcome is Outcome.CONTINUOUS and c.delta == b.delta_vel
                assert c.speed == ROMEO_3R.cruise_speed
            else:
                vmax = max_speed_for_delta(
                    m, b.delta_col, ROMEO_3R.wheelbase, ROMEO_3R.max_steer_rate
                )
                if vmax > ROMEO_3R.min_speed:
                    assert c.outcome is Outcome.REDUCED_SPEED
                    assert c.delta == b.delta_col and c.speed == pytest.approx(vmax)
                else:
                    assert c.outcome is Outcome.DISCONTINUOUS and c.delta is None
