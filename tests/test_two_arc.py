"""Closed forms of the two-arc manoeuvre (seed eq. 3-8) against hand-computed values."""

import math

import numpy as np
import pytest

from park_env.core.scene import SceneParams, build_scene
from park_env.core.selector import fuzzy_alpha, fuzzy_lp
from park_env.core.two_arc import (
    TwoArc,
    closed_forms,
    lateral_margin,
    lp_from_radius,
    manoeuvre_for_lp,
    r1_max,
    r2_min,
    radius_from_lp,
)
from park_env.core.vehicle import CAR, ROMEO_4R


def test_eq3_end_point_of_the_two_arcs():
    m = TwoArc(r1=4.0, r2=6.0, delta_y=2.0)
    # cos θ1 = 1 − Δy/(R1 + R2) = 0.8 → sin θ1 = 0.6, Lp = 10 · 0.6 = 6.
    assert m.theta1 == pytest.approx(math.acos(0.8))
    assert m.lp == pytest.approx(6.0)
    path = m.parking_path()
    assert (path.x[0], path.y[0], path.heading[0]) == pytest.approx((6.0, 2.0, 0.0))
    assert (path.x[-1], path.y[-1], path.heading[-1]) == pytest.approx((0, 0, 0), abs=1e-12)
    # P1 = (R1 sin θ1, R1 (1 − cos θ1)) is where the curvature jumps.
    jump = int(np.flatnonzero(np.diff(path.curvature) != 0)[0])
    assert (path.x[jump], path.y[jump]) == pytest.approx((2.4, 0.8))
    assert path.curvature[0] == pytest.approx(-1 / 6) and path.curvature[-1] == pytest.approx(1 / 4)


def test_lp_and_radius_are_inverse():
    assert radius_from_lp(2.0, lp_from_radius(2.0, 7.5)) == pytest.approx(7.5)
    # eq. 7 by hand: sqrt(2 Δy R − Δy²) with Δy = 2, R = 10 → sqrt(36) = 6.
    assert lp_from_radius(2.0, 10.0) == pytest.approx(6.0)


def test_r1max_by_hand_and_equal_to_the_seed_form_on_the_kerb_edge():
    s = build_scene(CAR, SceneParams(slot_length=7.0))
    cx, cy = s.corner
    reach, w = CAR.front_reach, CAR.width
    assert r1_max(s) == pytest.approx((cx**2 + cy**2 - reach**2 - w**2 / 4) / (2 * cy + w))
    # The seed's |Cx² + Cy² − l²| / (2 Cy) with R and Cy measured from the kerb-side edge,
    # where R_edge = R_centre + W/2 and Cy_edge = Cy + W/2.
    cy_edge = cy + w / 2
    seed = abs(cx**2 + cy_edge**2 - reach**2) / (2 * cy_edge)
    assert r1_max(s) + w / 2 == pytest.approx(seed)


def test_r2min_by_hand_and_no_bound_in_a_wide_street():
    s = build_scene(ROMEO_4R, SceneParams(street_width=2.6, lateral_offset=1.6))
    room, reach, w = 1.0, ROMEO_4R.front_reach, ROMEO_4R.width
    assert r2_min(s) == pytest.approx((reach**2 + w**2 / 4 - room**2) / (2 * room - w))
    wide = build_scene(ROMEO_4R, SceneParams(street_width=8.0))
    assert r2_min(wide) == 0.0  # the seed's absolute value would give a spurious bound here


def test_r2t_is_where_the_lateral_margin_vanishes_and_theta_t_matches():
    s = build_scene(CAR)
    forms = closed_forms(s, 1.2 * CAR.min_radius)
    assert forms.admissible
    assert float(lateral_margin(s, forms.r1, forms.r2_t)) == pytest.approx(0.0, abs=1e-7)
    assert float(lateral_margin(s, forms.r1, forms.r2_t * 1.01)) < 0
    dy = s.lateral_offset
    assert forms.r2_t == pytest.approx(dy / (1 - math.cos(forms.theta_t)) - forms.r1)
    assert forms.lp_min < forms.lp_max
    assert forms.lp_min == pytest.approx(lp_from_radius(dy, forms.r1 + forms.r2_low))


def test_short_slot_is_not_admissible():
    s = build_scene(CAR, SceneParams(slot_length=1.2 * CAR.length))
    assert r1_max(s) < CAR.min_radius
    assert not closed_forms(s, CAR.min_radius).admissible


def test_fuzzy_selector_is_monotone_and_inside_the_interval():
    narrow, wide = fuzzy_alpha(0.6, 0.5, 0.6), fuzzy_alpha(1.4, 0.5, 0.6)
    assert narrow > wide  # a narrow street asks for a wider second arc
    assert fuzzy_alpha(1.0, 0.5, 0.35) < fuzzy_alpha(1.0, 0.5, 0.75)  # tight slot: away from R2T
    assert fuzzy_alpha(1.0, 0.25, 0.6) < fuzzy_alpha(1.0, 0.75, 0.6)  # cars close: away from R2T
    grid = np.linspace(-1, 3, 9)
    alphas = [fuzzy_alpha(a, b, c) for a in grid for b in grid for c in grid]
    assert min(alphas) >= 0.2 - 1e-12 and max(alphas) <= 0.75 + 1e-12
    s = build_scene(CAR)
    forms = closed_forms(s, 1.2 * CAR.min_radius)
    lp = fuzzy_lp(s, forms)
    assert forms.lp_min < lp < forms.lp_max
    m = manoeuvre_for_lp(s, forms.r1, lp)
    assert forms.r2_low <= m.r2 <= forms.r2_t
