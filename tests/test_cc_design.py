"""The clothoid target of the one-shot manoeuvre, its spline vertices and the exact rate bound."""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.bspline import curvature_slope, evaluate, signed_curvature
from park_env.core.cc_design import cc_manoeuvre, cc_vertices, sharpness_for_speed
from park_env.core.clothoid import end_pose, sampled
from park_env.core.delta import max_rate_speed, rate_ratio
from park_env.core.plan_file import plan_to_dict
from park_env.core.planner import plan_parking, sample_reverse_spline
from park_env.core.scene import build_scene
from park_env.core.vehicle import PRESETS, ROMEO_4R


@settings(max_examples=60, deadline=None)
@given(st.floats(0.3, 0.99), st.floats(0.1, 0.99), st.floats(0.5, 3.0), st.floats(0.4, 1.2))
def test_target_closes_heading_and_ends_on_the_driving_line(f1, f2, speed_scale, dy_scale):
    v = ROMEO_4R
    dy = dy_scale * v.width * 1.5
    sigma = sharpness_for_speed(v.cruise_speed * speed_scale, v.wheelbase, v.max_steer_rate)
    target = cc_manoeuvre(dy, f1 * v.max_curvature, f2 * v.max_curvature, sigma)
    if target is None:
        return
    x, y, h = end_pose((0.0, 0.0, 0.0), target.pieces, 1)
    assert (x, y, h) == pytest.approx((target.lp, dy, 0.0), abs=1e-9)
    path = sampled((0.0, 0.0, 0.0), target.pieces, 1)
    assert np.max(np.abs(np.diff(path.curvature))) <= sigma * 0.02 + 1e-12  # continuous


def test_spline_follows_the_target_and_pins_both_ends():
    v = ROMEO_4R
    sigma = sharpness_for_speed(v.cruise_speed, v.wheelbase, v.max_steer_rate)
    target = cc_manoeuvre(1.8, 0.8 * v.max_curvature, 0.4 * v.max_curvature, sigma)
    assert target is not None
    vertices = cc_vertices(target, 0.1 * v.min_radius)
    spline = sample_reverse_spline(vertices)
    assert (spline.x[0], spline.y[0], spline.heading[0]) == pytest.approx((target.lp, 1.8, 0))
    assert (spline.x[-1], spline.y[-1], spline.heading[-1]) == pytest.approx((0, 0, 0), abs=1e-12)
    assert spline.curvature[0] == pytest.approx(0, abs=1e-12)
    assert spline.curvature[-1] == pytest.approx(0, abs=1e-12)
    ref = sampled((0.0, 0.0, 0.0), target.pieces, 1, spacing=0.002)
    gap = np.min(np.hypot(spline.x[:, None] - ref.x, spline.y[:, None] - ref.y), axis=1)
    assert np.max(gap) < 0.005  # the spline stays within 5 mm of its target
    # Its curvature follows the target's (reversed, the steering curvature has the same sign).
    assert np.max(np.abs(spline.curvature)) == pytest.approx(0.8 * v.max_curvature, rel=0.05)


def test_curvature_slope_matches_finite_differences():
    rng = np.random.default_rng(3)
    vertices = np.cumsum(rng.uniform(0.2, 0.5, (9, 2)), axis=0)
    kappa, slope = curvature_slope(vertices, 400)
    pts, d1, d2 = evaluate(vertices, 400)
    k = signed_curvature(d1, d2)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    fd = np.gradient(k, s)
    # Compare inside segments (slope jumps at knots).
    # Sample j of segment i is u = j / 400 in both (curvature_slope adds u = 1 per segment).
    inner = np.concatenate([np.arange(i * 401 + 5, i * 401 + 395) for i in range(6)])
    inner_pts = np.concatenate([np.arange(i * 400 + 5, i * 400 + 395) for i in range(6)])
    assert np.allclose(kappa[inner], k[inner_pts], atol=1e-9)
    assert np.allclose(slope[inner], fd[inner_pts], rtol=2e-3, atol=1e-3)


def test_rate_ratio_is_the_exact_steering_rate():
    v = ROMEO_4R
    kappa = np.array([0.0, 0.2, 0.4])
    slope = np.array([0.5, 0.5, 0.5])
    need = v.cruise_speed * v.wheelbase * 0.5 / (1 + (v.wheelbase * kappa) ** 2)
    ratio = rate_ratio(kappa, slope, v.cruise_speed, v.wheelbase, v.max_steer_rate)
    assert ratio == pytest.approx(need.max() / v.max_steer_rate)
    assert max_rate_speed(ratio, v.cruise_speed) == pytest.approx(v.cruise_speed / ratio)
    assert math.isinf(max_rate_speed(0.0, v.cruise_speed))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_plan_file_has_the_contract_keys(name):
    plan = plan_parking(build_scene(PRESETS[name]))
    data = json.loads(json.dumps(plan_to_dict(plan)))
    for key in ("moves", "max_rate_ratio", "R1", "R2", "Lp", "delta", "speed", "delta_bounds"):
        assert data[key] is not None, key
    assert data["moves"] == 2 and 0 < data["max_rate_ratio"] <= 1
    assert data["outcome"] == "continuous" and data["clothoid"]["Lp"] == data["Lp"]
    assert data["path"][0]["x"] == pytest.approx(data["scene"]["start_x"])
