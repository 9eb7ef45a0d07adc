"""Piecewise-linear-curvature paths against closed forms (arcs, Fresnel integrals)."""

import math

import numpy as np
import pytest
from scipy.special import fresnel

from park_env.core.clothoid import CurvaturePiece, clothoid_to, end_pose, sampled
from park_env.core.path import MAX_SAMPLE_SPACING, arc


def test_arc_piece_matches_the_closed_form_arc() -> None:
    p = sampled((1.0, 2.0, 0.3), [CurvaturePiece(0.5, 0.0, 3.0)], -1)
    a = arc(1.0, 2.0, 0.3, 0.5, 3.0, -1)
    assert p.x[-1] == pytest.approx(a.x[-1], abs=1e-10)
    assert p.y[-1] == pytest.approx(a.y[-1], abs=1e-10)
    assert p.heading[-1] == pytest.approx(a.heading[-1], abs=1e-12)


@pytest.mark.parametrize("sharpness,length", [(0.8, 2.5), (0.2, 6.0), (3.0, 1.0)])
def test_clothoid_from_zero_matches_fresnel(sharpness: float, length: float) -> None:
    scale = math.sqrt(math.pi / sharpness)
    s_f, c_f = fresnel(length / scale)
    x, y, h = end_pose((0.0, 0.0, 0.0), [CurvaturePiece(0.0, sharpness, length)], 1)
    assert x == pytest.approx(scale * c_f, abs=1e-9)
    assert y == pytest.approx(scale * s_f, abs=1e-9)
    assert h == pytest.approx(0.5 * sharpness * length**2, abs=1e-12)


def test_reversed_profile_retraces_the_path() -> None:
    pieces = [clothoid_to(0.0, 0.6, 0.5), CurvaturePiece(0.6, 0.0, 1.0), clothoid_to(0.6, 0.0, 0.5)]
    end = end_pose((0.0, 0.0, 0.0), pieces, 1)
    back = [CurvaturePiece(p.kappa1, -p.sharpness, p.length) for p in reversed(pieces)]
    x, y, h = end_pose(end, back, -1)
    assert (x, y, h) == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


def test_samples_are_dense_and_curvature_is_continuous() -> None:
    pieces = [
        clothoid_to(0.0, 0.6, 0.5),
        CurvaturePiece(0.6, 0.0, 1.0),
        clothoid_to(0.6, -0.3, 0.5),
    ]
    p = sampled((0.0, 0.0, 0.0), pieces, 1)
    assert np.max(np.diff(p.s)) <= MAX_SAMPLE_SPACING
    assert np.max(np.abs(np.diff(p.curvature))) <= 0.5 * MAX_SAMPLE_SPACING + 1e-12
    assert p.curvature[-1] == pytest.approx(-0.3)


def test_bad_pieces_are_named() -> None:
    with pytest.raises(ValueError, match="length"):
        CurvaturePiece(0.0, 0.0, -1.0)
    with pytest.raises(ValueError, match="sharpness"):
        clothoid_to(0.0, 1.0, 0.0)


def test_zero_length_pieces_change_nothing() -> None:
    with_empty = [
        clothoid_to(0.0, 1.4, 4.0),
        CurvaturePiece(0.0, 0.0, 0.0),
        CurvaturePiece(1.4, 0, 1),
    ]
    without = [with_empty[0], with_empty[2]]
    for direction in (1, -1):
        a = sampled((0.5, -0.2, 0.4), with_empty, direction)
        b = sampled((0.5, -0.2, 0.4), without, direction)
        for name in ("x", "y", "heading", "curvature", "s"):
            np.testing.assert_allclose(getattr(a, name), getattr(b, name), atol=1e-12)
