"""Choosing the forward displacement Lp in the admissible interval [Lp_min, Lp_max].

The seed picks Lp with a fuzzy system that mimics a driver, from the lateral distances to the
inner and outer lines and the size of the slot; its rules are not published. Ours is a
zero-order Sugeno system on three inputs, each normalised by the vehicle's size:

* outer gap  g_out = (H − Δy − W/2) / W: room between the ego and the far side of the street;
* inner gap  g_in  = (Δy − W/2 − Cy) / W: room between the ego and the parked cars' street side;
* slot margin m    = (slot_length − length) / length.

Memberships are linear shoulders: ``narrow(g_out)`` falls from 1 at 0.5 to 0 at 1.5,
``close(g_in)`` from 1 at 0.2 to 0 at 0.8, ``tight(m)`` from 1 at 0.3 to 0 at 0.8; their
complements are ``wide``, ``far`` and ``roomy``. Each of the eight rules "IF outer is A AND inner
is B AND slot is C THEN α = α_ABC" fires with the product of its memberships, and α is the
firing-weighted mean of the consequents, which positions Lp = Lp_min + α (Lp_max − Lp_min).
The consequents follow what a driver does:

* a narrow street asks for a wider second arc (larger R2, larger α): the front swings out less;
* parked cars close beside, or a tight slot, ask to keep away from R2T (smaller α), where the
  inner side of the vehicle grazes the corner C of the car ahead.

With α_ABC = 0.5 + 0.25·[narrow] − 0.15·[close] − 0.15·[tight], the weighted mean is the
multilinear form 0.5 + 0.25 μ_narrow − 0.15 μ_close − 0.15 μ_tight, so α ∈ [0.2, 0.75]: never
on a bound of the interval, monotone in each input.

:func:`clearance_lp` is the optimising alternative: the Lp on a grid over the interval whose
two-arc path keeps the largest exact clearance to the obstacles.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from park_env.core.scene import Scene
from park_env.core.two_arc import ClosedForms, manoeuvre_for_lp

ALPHA_BASE = 0.5
ALPHA_NARROW_STREET = 0.25
ALPHA_CLOSE_CARS = -0.15
ALPHA_TIGHT_SLOT = -0.15
CLEARANCE_GRID = 25
CLEARANCE_SPACING = 5  # check every 5th path sample (≈ 5 cm) when ranking candidates


def _falling(x: float, one_at: float, zero_at: float) -> float:
    """Shoulder membership: 1 below ``one_at``, 0 above ``zero_at``, linear between."""
    return float(np.clip((zero_at - x) / (zero_at - one_at), 0.0, 1.0))


def fuzzy_inputs(scene: Scene) -> dict[str, float]:
    v = scene.vehicle
    _, cy = scene.corner
    return {
        "outer_gap": (scene.street_width - scene.lateral_offset - v.width / 2) / v.width,
        "inner_gap": (scene.lateral_offset - v.width / 2 - cy) / v.width,
        "slot_margin": (scene.slot_length - v.length) / v.length,
    }


def fuzzy_alpha(outer_gap: float, inner_gap: float, slot_margin: float) -> float:
    """Position α ∈ [0.2, 0.75] of Lp in its admissible interval (see the module docstring)."""
    narrow = _falling(outer_gap, 0.5, 1.5)
    close = _falling(inner_gap, 0.2, 0.8)
    tight = _falling(slot_margin, 0.3, 0.8)
    weighted = 0.0
    total = 0.0
    for street, mu_street in ((1, narrow), (0, 1 - narrow)):
        for cars, mu_cars in ((1, close), (0, 1 - close)):
            for slot, mu_slot in ((1, tight), (0, 1 - tight)):
                firing = mu_street * mu_cars * mu_slot
                consequent = (
                    ALPHA_BASE
                    + ALPHA_NARROW_STREET * street
                    + ALPHA_CLOSE_CARS * cars
                    + ALPHA_TIGHT_SLOT * slot
                )
                weighted += firing * consequent
                total += firing
    return weighted / total


def fuzzy_lp(scene: Scene, forms: ClosedForms) -> float:
    alpha = fuzzy_alpha(**fuzzy_inputs(scene))
    return forms.lp_min + alpha * (forms.lp_max - forms.lp_min)


def clearance_lp(scene: Scene, forms: ClosedForms) -> float:
    """The Lp on a grid over [Lp_min, Lp_max] whose two-arc path has the largest clearance."""
    best_lp, best_clearance = forms.lp_min, -np.inf
    for lp in np.linspace(forms.lp_min, forms.lp_max, CLEARANCE_GRID)[1:-1]:
        path = manoeuvre_for_lp(scene, forms.r1, float(lp)).parking_path()
        clearance = float(np.min(scene.clearance(path.poses[::CLEARANCE_SPACING])))
        if clearance > best_clearance:
            best_lp, best_clearance = float(lp), clearance
    return best_lp


def fuzzy_selector(scene: Scene) -> Callable[[ClosedForms], float]:
    """:func:`fuzzy_lp` for one scene, its α computed once (α does not depend on R1)."""
    alpha = fuzzy_alpha(**fuzzy_inputs(scene))
    return lambda forms: forms.lp_min + alpha * (forms.lp_max - forms.lp_min)


def clearance_selector(scene: Scene) -> Callable[[ClosedForms], float]:
    """:func:`clearance_lp` for one scene."""
    return lambda forms: clearance_lp(scene, forms)


# name → factory of the scene's selector, a function of the closed forms of one R1.
SELECTORS: dict[str, Callable[[Scene], Callable[[ClosedForms], float]]] = {
    "fuzzy": fuzzy_selector,
    "clearance": clearance_selector,
}
