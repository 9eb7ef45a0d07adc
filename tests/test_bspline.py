"""Uniform cubic B-spline: basis, end conditions and the Barsky property (11)-(12)."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.bspline import basis_weights, end_vertices, evaluate, signed_curvature


def test_basis_is_a_partition_of_unity_with_seed_weights():
    u = np.linspace(0, 1, 11)
    w = basis_weights(u)
    np.testing.assert_allclose(w.sum(axis=1), 1.0)
    np.testing.assert_allclose(w[:, 0], (1 - u) ** 3 / 6, atol=1e-15)
    np.testing.assert_allclose(w[:, 1], (3 * u**3 - 6 * u**2 + 4) / 6)
    np.testing.assert_allclose(w[:, 2], (-3 * u**3 + 3 * u**2 + 3 * u + 1) / 6)
    np.testing.assert_allclose(w[:, 3], u**3 / 6)
    np.testing.assert_allclose(basis_weights(u, 1).sum(axis=1), 0.0, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(
    st.floats(-5, 5),
    st.floats(-5, 5),
    st.floats(-math.pi, math.pi),
    st.floats(0.05, 2),
    st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=1, max_size=5),
)
def test_end_triples_pin_pose_and_zero_curvature(x, y, th, spacing, middle):
    t = np.array([math.cos(th), math.sin(th)])
    start = end_vertices(np.array([x, y]), t, spacing)
    goal = end_vertices(np.array([1.0, 2.0]), np.array([0.0, 1.0]), spacing)
    vertices = np.vstack([start, np.array(middle), goal])
    pts, d1, d2 = evaluate(vertices, 8)
    np.testing.assert_allclose(pts[0], [x, y], atol=1e-12)
    np.testing.assert_allclose(pts[-1], [1.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(d1[0] / np.linalg.norm(d1[0]), t, atol=1e-12)
    np.testing.assert_allclose(d1[-1] / np.linalg.norm(d1[-1]), [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(d2[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(d2[-1], 0.0, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(st.floats(0.5, 20.0), st.floats(0.05, 1.0))
def test_vertices_on_a_circle_keep_the_curve_between_r_prime_and_r(radius, frac):
    """Property (11)-(12): spacing δ ≤ (π/6) R keeps the radius of curvature and the distance
    from the centre within [R cos(3δ / 2R), R]."""
    delta = frac * math.pi / 6 * radius
    step = 2 * math.asin(delta / (2 * radius))  # chord δ
    angles = step * np.arange(8)
    vertices = radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    pts, d1, d2 = evaluate(vertices, 20)
    r_prime = radius * math.cos(3 * delta / (2 * radius))
    dist = np.hypot(pts[:, 0], pts[:, 1])
    assert np.all(dist <= radius + 1e-9) and np.all(dist >= r_prime - 1e-9)
    rc = 1 / signed_curvature(d1, d2)
    assert np.all(rc <= radius + 1e-9) and np.all(rc >= r_prime - 1e-9)
