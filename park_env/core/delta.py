"""Bounds on the control-vertex spacing δ and the speed choice (seed sections 3.4–3.8).

Upper bounds (collision and curvature, eq. 13–18), centre-line form as in
:mod:`park_env.core.two_arc`: the spline on an arc of radius R with vertex spacing δ keeps its
radius of curvature in [R′, R] and stays outside the circle of radius R′ = R cos(3δ / 2R)
(property 11, valid for δ ≤ (π/6) R), so

    δ1 = (2R2/3) acos((Rc + W/2) / R2)   C stays inside the inner edge of L2 (Rc = |C − O2|)
    δ2 = (2R2/3) acos(R2min / R2)        far side of the street
    δ3 = (2R1/3) acos(Rmin / R1)         curvature bound on L1
    δ4 = (2R2/3) acos(Rmin / R2)         curvature bound on L2
    δπ = (π/6) min(R1, R2)               where property (11) holds
    δ_col = min(δ1, δ2, δ3, δ4, δπ)

A bound whose acos argument exceeds 1 is 0: that condition fails for every δ.

Lower bounds (steering rate, eq. 20–24), with ρ1 = 1/R1, ρ2 = 1/R2 and the seed's constants
k1 = 6.6, k2 = 3.2, k3 = 6.6:

    δ5 = k1 ρ1 v l / (3 φ̇max),  δ6 = k2 (ρ1 + ρ2) v l / (3 φ̇max),  δ7 = k3 ρ2 v l / (3 φ̇max)
    δ_vel = max(δ5, δ6, δ7)

These are fitted, not derived: the exact requirement of a path is the steering rate it needs.
With φ = atan(l κ), driving it at speed v takes

    φ̇ = v · l · |dκ/ds| / (1 + (l κ)²)                                     (exact bound)

so a path whose largest ratio φ̇ / φ̇max at speed v is r can be driven without stopping at any
speed up to v / r (:func:`rate_ratio`, :func:`max_rate_speed`). The planner labels its outcomes
by this bound; δ5…δ7 and the section 3.8 decision are still computed and reported.

Speed for a chosen δf (eq. 26): v_i is the speed at which δ_{4+i} = δf; vmax = min(v1, v2, v3).

The section 3.8 algorithm: at v = v_ini, δf = δ_vel; if δf ≤ δ_col the manoeuvre is continuous at
v_ini. Otherwise δf = δ_col and v = vmax(δf); if v > v_thr it is continuous at that reduced
speed, else the discontinuous two-arc manoeuvre is driven with stops.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from enum import Enum

import numpy as np

from park_env.core.geometry import FloatArray
from park_env.core.scene import Scene
from park_env.core.two_arc import TwoArc, r2_min

K1, K2, K3 = 6.6, 3.2, 6.6  # fitted by the seed's authors (eq. 24)


def _acos_bound(radius: float, inner: float) -> float:
    """(2R/3) acos(inner / R), or 0 where inner > R (no δ satisfies the condition)."""
    ratio = inner / radius
    if ratio >= 1.0:
        return 0.0
    return (2.0 * radius / 3.0) * math.acos(max(ratio, -1.0))


@dataclass(frozen=True)
class DeltaBounds:
    """δ1…δ7 (m) for one manoeuvre at speed ``speed`` (m/s), plus δπ and the combinations."""

    delta1: float
    delta2: float
    delta3: float
    delta4: float
    delta5: float
    delta6: float
    delta7: float
    delta_pi6: float
    speed: float

    @property
    def delta_col(self) -> float:
        return min(self.delta1, self.delta2, self.delta3, self.delta4, self.delta_pi6)

    @property
    def delta_vel(self) -> float:
        return max(self.delta5, self.delta6, self.delta7)

    def to_dict(self) -> dict[str, float]:
        d = asdict(self)
        d.pop("speed")
        d["delta_col"] = self.delta_col
        d["delta_vel"] = self.delta_vel
        return d


def steering_rate_bounds(
    manoeuvre: TwoArc, speed: float, wheelbase: float, max_steer_rate: float
) -> tuple[float, float, float]:
    """δ5, δ6, δ7 (eq. 24) at ``speed``."""
    rho1, rho2 = 1.0 / manoeuvre.r1, 1.0 / manoeuvre.r2
    scale = speed * wheelbase / (3.0 * max_steer_rate)
    return K1 * rho1 * scale, K2 * (rho1 + rho2) * scale, K3 * rho2 * scale


def delta_bounds(scene: Scene, manoeuvre: TwoArc, speed: float) -> DeltaBounds:
    """Every bound on δ of the seed's sections 3.4–3.7 for ``manoeuvre`` driven at ``speed``."""
    v = scene.vehicle
    r1, r2 = manoeuvre.r1, manoeuvre.r2
    cx, cy = scene.corner
    ox, oy = manoeuvre.centre2
    rc = math.hypot(cx - ox, cy - oy)
    d5, d6, d7 = steering_rate_bounds(manoeuvre, speed, v.wheelbase, v.max_steer_rate)
    return DeltaBounds(
        delta1=_acos_bound(r2, rc + v.width / 2),
        delta2=_acos_bound(r2, r2_min(scene)),
        delta3=_acos_bound(r1, v.min_radius),
        delta4=_acos_bound(r2, v.min_radius),
        delta5=d5,
        delta6=d6,
        delta7=d7,
        delta_pi6=math.pi / 6 * min(r1, r2),
        speed=speed,
    )


def max_speed_for_delta(
    manoeuvre: TwoArc, delta: float, wheelbase: float, max_steer_rate: float
) -> float:
    """vmax = min(v1, v2, v3) of eq. 26: the fastest speed whose δ_vel is at most ``delta``."""
    rho1, rho2 = 1.0 / manoeuvre.r1, 1.0 / manoeuvre.r2
    num = 3.0 * max_steer_rate * delta / wheelbase
    return min(num / (K1 * rho1), num / (K2 * (rho1 + rho2)), num / (K3 * rho2))


def rate_needs(
    kappa: FloatArray, dkappa_ds: FloatArray, speed: float, wheelbase: float, max_steer_rate: float
) -> FloatArray:
    """φ̇ / φ̇max of the exact bound at each sample with curvature ``kappa`` and slope
    ``dkappa_ds``, driven at ``speed``."""
    k, dk = np.asarray(kappa, dtype=float), np.asarray(dkappa_ds, dtype=float)
    need = speed * wheelbase * np.abs(dk) / (1.0 + (wheelbase * k) ** 2)
    return np.asarray(need / max_steer_rate)


def rate_ratio(
    kappa: FloatArray, dkappa_ds: FloatArray, speed: float, wheelbase: float, max_steer_rate: float
) -> float:
    """max φ̇ / φ̇max of the exact bound (:func:`rate_needs`); 0 for no samples."""
    need = rate_needs(kappa, dkappa_ds, speed, wheelbase, max_steer_rate)
    return float(np.max(need, initial=0.0))


def max_rate_speed(ratio_at_speed: float, speed: float) -> float:
    """The fastest speed at which the exact bound holds, given the ratio at ``speed`` (the
    needed rate is proportional to the speed); infinite for a path that needs no steering."""
    return math.inf if ratio_at_speed <= 0 else speed / ratio_at_speed


class Outcome(str, Enum):
    """The three outcomes of the section 3.8 algorithm."""

    # The planner labels by the exact rate bound: continuous = the β-spline is rate-feasible at
    # v_ini; reduced_speed = only below v_ini (and above v_thr). choose_delta_and_speed labels by
    # the seed's δ bounds (vmax(δ_col) for the reduced speed), for reporting.
    CONTINUOUS = "continuous"  # β-spline at v_ini
    REDUCED_SPEED = "reduced_speed"  # β-spline below v_ini, above v_thr
    DISCONTINUOUS = "discontinuous"  # two-arc manoeuvre with stop-and-steer
    MULTI_MOVE = "multi_move"  # forward and reverse CC moves (park_env.core.multi_move)


@dataclass(frozen=True)
class SpeedChoice:
    """What section 3.8 decides for one manoeuvre, and why."""

    outcome: Outcome
    delta: float | None  # m, δf; None for the discontinuous outcome
    speed: float  # m/s
    bounds: DeltaBounds  # evaluated at v_ini
    reason: str


def choose_delta_and_speed(scene: Scene, manoeuvre: TwoArc) -> SpeedChoice:
    """The section 3.8 algorithm for one two-arc manoeuvre."""
    veh = scene.vehicle
    bounds = delta_bounds(scene, manoeuvre, veh.cruise_speed)
    d_col, d_vel = bounds.delta_col, bounds.delta_vel
    if d_vel <= d_col:
        return SpeedChoice(
            Outcome.CONTINUOUS,
            d_vel,
            veh.cruise_speed,
            bounds,
            f"delta_vel={d_vel:.4f} m <= delta_col={d_col:.4f} m at v_ini={veh.cruise_speed} m/s",
        )
    v = max_speed_for_delta(manoeuvre, d_col, veh.wheelbase, veh.max_steer_rate)
    if v > veh.min_speed:
        return SpeedChoice(
            Outcome.REDUCED_SPEED,
            d_col,
            v,
            bounds,
            f"delta_vel={d_vel:.4f} m > delta_col={d_col:.4f} m: speed cut to vmax={v:.4f} m/s "
            f"> v_thr={veh.min_speed} m/s",
        )
    return SpeedChoice(
        Outcome.DISCONTINUOUS,
        None,
        veh.cruise_speed,
        bounds,
        f"delta_vel={d_vel:.4f} m > delta_col={d_col:.4f} m and vmax={v:.4f} m/s <= "
        f"v_thr={veh.min_speed} m/s: stop-and-steer two-arc manoeuvre",
    )
