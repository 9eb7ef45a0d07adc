"""The continuous-curvature parallel-parking planner: two-arc design, β-spline, δ and speed.

:func:`plan_parking` turns a scene into a :class:`Plan`:

1. **Design** (seed 2.2–2.3). For R1 on a short ladder from Rmin upwards, the closed forms give
   the admissible R2 interval and the selector picks Lp in it: a two-arc manoeuvre. The section
   3.8 algorithm (seed δ bounds, :mod:`park_env.core.delta`) is evaluated for each design and
   reported; it does not decide the outcome.
2. **Spline**, one of two constructions (``PlannerConfig.spline``):

   * ``"clothoid"`` (default): the design's curvatures with clothoid transitions of the
     sharpness the steering rate allows at the speed tried (:mod:`park_env.core.cc_design`),
     β-spline vertices placed so that the spline follows that target;
   * ``"arcs"``: the seed's construction, vertices on the arcs at spacing δf of section 3.8,
     collinear end triples (:func:`spline_vertices`).

3. **Exact check and speed**: the sampled spline (≤ 2 cm) must be collision-free by the exact
   footprint check and keep |κ| ≤ 1/Rmin; its speed is the fastest at which the exact bound
   φ̇ = v·l·|dκ/ds| / (1 + (lκ)²) ≤ φ̇max holds everywhere (:func:`~park_env.core.delta.rate_ratio`).
   ``continuous`` if that is at least v_ini (driven at v_ini), ``reduced_speed`` if it is above
   v_thr (driven at that speed). The clothoid construction tries v_ini first, then slower
   targets (sharper clothoids) down to v_thr.
4. **Fallback**: the tightest verified two-arc manoeuvre, driven with stop-and-steer
   (``discontinuous``).

The full path is the straight along the driving line from the start to P2 (forward, or in
reverse when the start is beyond P2), then the reverse manoeuvre into the slot. A scene with no
verified manoeuvre gives ``feasible = False`` and a reason; never a colliding path.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from park_env.core.bspline import curvature_slope, end_vertices, evaluate, signed_curvature
from park_env.core.cc_design import (
    VERTEX_SPACING_RADII,
    CCManoeuvre,
    cc_manoeuvre,
    cc_vertices,
    sharpness_for_speed,
    target_poses,
)
from park_env.core.delta import (
    DeltaBounds,
    Outcome,
    SpeedChoice,
    choose_delta_and_speed,
    max_rate_speed,
    rate_ratio,
)
from park_env.core.geometry import FloatArray
from park_env.core.multi_move import MultiMovePlan, plan_multi_move
from park_env.core.path import PathSamples, concatenate, straight
from park_env.core.scene import CURVATURE_TOLERANCE, Scene, infeasibility_reason, path_problem
from park_env.core.selector import SELECTORS
from park_env.core.two_arc import ClosedForms, TwoArc, closed_forms, manoeuvre_for_lp

# R1 / Rmin candidates, tightest first.
R1_LADDER = (1.0, 1.1, 1.2, 1.35, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.25, 2.5)
SPLINES = ("clothoid", "arcs")
SPLINE_SAMPLE_SPACING = 0.018  # m, target spacing of spline samples (the contract allows 0.02)
# Seed construction ("arcs"): end triples spaced END_SPACING·δ, first vertex on the arc
# END_ARC_START·δ from the end: the least curvature overshoot in the end transitions over a
# grid (about 1.6 × 1/R), see docs/planner.md.
END_SPACING = 0.6
END_ARC_START = 1.6
SCREEN_SAMPLES = 6  # parameters per segment for the quick curvature screen
# Clothoid construction: target speeds tried below v_ini, geometric down to v_thr.
REDUCED_SPEED_STEPS = 8
SCAN_LEVELS = (3, 7)  # targets tried with every curvature pair; the rest refine the pair found
# The closed-form designs' curvatures are capped at this fraction of 1/Rmin: their splines
# overshoot the target's curvature by about 2.5 % (then they are retried scaled down).
CLOTHOID_CURVATURE_CAP = 0.975
# Curvatures tried after the closed-form designs' (fractions of 1/Rmin): κ1 tight for the corner
# of the car ahead, κ2 from tight (wide streets) to gentle (narrow streets).
CLOTHOID_GRID_K1 = (0.975, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4)
CLOTHOID_GRID_K2 = (0.9, 0.6, 0.4, 0.3, 0.2, 0.15, 0.1)
# A design whose spline overshoots 1/Rmin is retried once with its curvatures scaled by
# CURVATURE_RETRY · (1/Rmin) / peak.
CURVATURE_RETRY = 0.995
SPEED_DECIMALS = 4  # a reduced speed is rounded down to this many decimals (m/s)
SPLINE_CLEARANCE = 0.01  # m, see PlannerConfig.spline_clearance
MAX_APPROACH = 1000.0  # m: longest approach straight the planner samples


@dataclass(frozen=True)
class PlannerConfig:
    """Planner options."""

    selector: str = "fuzzy"  # "fuzzy" (seed-style rules) or "clearance" (optimising)
    r1_ladder: tuple[float, ...] = R1_LADDER
    spline: str = "clothoid"  # "clothoid" (CC target) or "arcs" (the seed's vertices on arcs)
    # Plan forward and reverse moves (park_env.core.multi_move) where no one-shot manoeuvre
    # exists or the start is off the driving line; False: one shot only.
    multi_move: bool = True
    # m: a β-spline keeps at least this clearance. It is driven while the steering turns, so
    # the tracker's millimetre errors and the check's 2 cm sampling must not make a graze a
    # collision; the two-arc manoeuvre (driven arc by arc) is checked at 0, as in the seed.
    spline_clearance: float = SPLINE_CLEARANCE

    def __post_init__(self) -> None:
        if self.selector not in SELECTORS:
            raise ValueError(
                f"unknown selector {self.selector!r}; choose one of {sorted(SELECTORS)}"
            )
        if not self.r1_ladder or any(not (f >= 1.0 and math.isfinite(f)) for f in self.r1_ladder):
            raise ValueError(f"r1_ladder must be factors >= 1, got {self.r1_ladder!r}")
        if not (0 <= self.spline_clearance < 1 and math.isfinite(self.spline_clearance)):
            raise ValueError(f"spline_clearance must be in [0, 1) m, got {self.spline_clearance!r}")
        if self.spline not in SPLINES:
            raise ValueError(f"unknown spline {self.spline!r}; choose one of {list(SPLINES)}")


@dataclass(frozen=True)
class Candidate:
    """A designed manoeuvre with its closed forms and section 3.8 decision."""

    forms: ClosedForms
    manoeuvre: TwoArc
    choice: SpeedChoice


@dataclass(frozen=True)
class VerifiedSpline:
    """A sampled β-spline that passed the exact checks, with its exact speed limit."""

    path: PathSamples
    vertices: FloatArray
    spacing: float  # m, the control-vertex spacing (the seed's δ)
    max_speed: float  # m/s, fastest speed within the exact steering-rate bound
    cc: CCManoeuvre | None = None


@dataclass(frozen=True)
class Plan:
    """The planner's result. Lengths in m, speeds in m/s, angles in rad."""

    scene: Scene
    feasible: bool
    reason: str
    outcome: Outcome | None = None
    manoeuvre: TwoArc | None = None
    forms: ClosedForms | None = None
    delta: float | None = None
    speed: float | None = None
    path: PathSamples | None = None
    two_arc_path: PathSamples | None = None
    vertices: FloatArray | None = None
    selector: str = "fuzzy"
    # Designs the seed's conditions accepted but the exact check rejected, as short reasons.
    exact_rejections: tuple[str, ...] = ()
    timings: dict[str, float] = field(default_factory=dict)
    spline: str = "clothoid"
    cc: CCManoeuvre | None = None  # the clothoid target of a "clothoid" spline
    # Section 3.8's decision for the seed's preferred design (its δ bounds at v_ini, outcome,
    # δf and speed): what the seed's algorithm decides for the scene before any exact check.
    seed_choice: SpeedChoice | None = None
    # Largest needed φ̇ / φ̇max at the planned speed over the moving samples (stop-and-steer
    # points, where the vehicle is at rest, excluded).
    max_rate_ratio: float | None = None
    # (R1, R2, Lp) of the manoeuvre driven: the clothoid target's 1/κ1, 1/κ2 and its P2, the
    # seed spline's design, or the two-arc manoeuvre.
    design: tuple[float, float, float] | None = None

    @property
    def bounds(self) -> DeltaBounds | None:
        """The seed's δ bounds (at v_ini) of its preferred design."""
        return self.seed_choice.bounds if self.seed_choice else None

    @property
    def seed_outcome(self) -> Outcome | None:
        """Section 3.8's label of the seed's preferred design."""
        return self.seed_choice.outcome if self.seed_choice else None

    @property
    def continuous(self) -> bool:
        """Curvature continuous along every constant-direction piece, zero at every stop (a
        multi-move plan that steers at a standstill somewhere is not)."""
        if self.outcome is Outcome.MULTI_MOVE:
            return self.path is not None and len(self.path.curvature_jumps()) == 0
        return self.outcome in (Outcome.CONTINUOUS, Outcome.REDUCED_SPEED)

    @property
    def moves(self) -> int:
        """Constant-direction pieces driven, the approach included (0 without a path)."""
        if self.path is None or len(self.path) == 0:
            return 0
        return 1 + len(self.path.direction_changes())

    @property
    def stop_points(self) -> list[tuple[float, float]]:
        """Where the vehicle must come to rest: direction changes and curvature jumps."""
        if self.path is None:
            return []
        p = self.path
        idx = np.flatnonzero((np.diff(p.direction) != 0) | (np.abs(np.diff(p.curvature)) > 1e-6))
        idx = idx[np.diff(p.s)[idx] < 1e-12]  # a jump between two samples at one place
        return [(float(p.x[i]), float(p.y[i])) for i in idx]


def spline_vertices(manoeuvre: TwoArc, delta: float) -> FloatArray:
    """The seed's control vertices of the reverse β-spline P2 → P0 with spacing ≈ ``delta``.

    Vertices sit on L2 then L1 at arc-length positions σ (from P2) spaced as evenly as the arc
    lengths allow, with P1 a vertex; each end is a collinear triple on the tangent line
    (spaced ``END_SPACING · delta``), the first arc vertex ``END_ARC_START · delta`` from it.
    Raises ``ValueError`` for a ``delta`` too large for the manoeuvre.
    """
    r1, r2, theta1 = manoeuvre.r1, manoeuvre.r2, manoeuvre.theta1
    s2, s1 = r2 * theta1, r1 * theta1
    total = s2 + s1
    head = END_ARC_START * delta
    if total <= 2 * head:
        raise ValueError(f"delta={delta!r} is too large for a manoeuvre of length {total:.3f} m")

    def spread(a: float, b: float) -> list[float]:
        n = max(1, round((b - a) / delta))
        return [a + (b - a) * k / n for k in range(1, n + 1)]

    # P1 is a vertex unless that would leave a gap much shorter than δ beside it.
    if head + delta / 2 <= s2 <= total - head - delta / 2:
        sigmas = [head, *spread(head, s2), *spread(s2, total - head)]
    else:
        sigmas = [head, *spread(head, total - head)]
    ox, oy = manoeuvre.centre2
    inner = []
    for sigma in sigmas:
        if sigma <= s2:
            h = sigma / r2
            inner.append((ox - r2 * math.sin(h), oy + r2 * math.cos(h)))
        else:
            t = (total - sigma) / r1
            inner.append((r1 * math.sin(t), r1 * (1 - math.cos(t))))
    travel = np.array([-1.0, 0.0])  # both ends are driven in reverse, towards −x
    end_spacing = END_SPACING * delta
    start = end_vertices(np.array([manoeuvre.lp, manoeuvre.delta_y]), travel, end_spacing)
    goal = end_vertices(np.zeros(2), travel, end_spacing)
    return np.vstack([start, np.array(inner).reshape(-1, 2), goal])


def spline_peak_curvature(vertices: FloatArray) -> float:
    """max |κ| of the spline at a few parameters per segment: a lower bound of the true peak,
    enough to reject a spline before sampling it finely."""
    _, d1, d2 = evaluate(vertices, SCREEN_SAMPLES)
    return float(np.max(np.abs(signed_curvature(d1, d2))))


def _samples_per_segment(vertices: FloatArray) -> int:
    longest_edge = float(np.max(np.hypot(*np.diff(vertices, axis=0).T)))
    return max(2, math.ceil(longest_edge / SPLINE_SAMPLE_SPACING))


def sample_reverse_spline(vertices: FloatArray) -> PathSamples:
    """The spline through ``vertices`` sampled at ≤ SPLINE_SAMPLE_SPACING, driven in reverse."""
    pts, d1, d2 = evaluate(vertices, _samples_per_segment(vertices))
    # Driven in reverse: the nose points against the curve's tangent, and the steering
    # curvature is the negative of the geometric curvature along the direction of travel.
    heading = np.arctan2(-d1[:, 1], -d1[:, 0])
    curvature = -signed_curvature(d1, d2)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return PathSamples(pts[:, 0], pts[:, 1], heading, curvature, s, np.full_like(s, -1.0))


def spline_rate_ratio(vertices: FloatArray, speed: float, scene: Scene) -> float:
    """max φ̇ / φ̇max of the exact bound along the spline through ``vertices`` at ``speed``,
    from its exact curvature slope (both sides of every knot)."""
    v = scene.vehicle
    kappa, slope = curvature_slope(vertices, _samples_per_segment(vertices))
    return rate_ratio(kappa, slope, speed, v.wheelbase, v.max_steer_rate)


def parking_spline(manoeuvre: TwoArc, delta: float) -> tuple[PathSamples, FloatArray]:
    """The seed's reverse β-spline P2 → P0 for ``manoeuvre`` and its control vertices."""
    vertices = spline_vertices(manoeuvre, delta)
    return sample_reverse_spline(vertices), vertices


def approach_path(scene: Scene, lp: float) -> PathSamples:
    """The straight along the driving line from the start pose to P2 = (lp, Δy)."""
    distance = lp - scene.start_x
    direction = 1 if distance >= 0 else -1
    return straight(scene.start_x, scene.lateral_offset, 0.0, abs(distance), direction)


_OUTCOME_RANK = {Outcome.CONTINUOUS: 0, Outcome.REDUCED_SPEED: 1, Outcome.DISCONTINUOUS: 2}


def design_candidates(scene: Scene, config: PlannerConfig) -> list[Candidate]:
    """Every closed-form-admissible design on the R1 ladder, best seed outcome first."""
    select = SELECTORS[config.selector](scene)
    r_min = scene.vehicle.min_radius
    out = []
    for factor in config.r1_ladder:
        forms = closed_forms(scene, r_min * factor)
        if not forms.admissible:
            continue
        manoeuvre = manoeuvre_for_lp(scene, forms.r1, select(forms))
        out.append(Candidate(forms, manoeuvre, choose_delta_and_speed(scene, manoeuvre)))
    out.sort(key=lambda c: (_OUTCOME_RANK[c.choice.outcome], -c.choice.speed, c.forms.r1))
    return out


def reduced_speed_targets(v_ini: float, v_thr: float) -> list[float]:
    """Target speeds below v_ini for the clothoid construction, geometric down to v_thr (a
    spline for target v has clothoids needing RATE_MARGIN of φ̇max at v, so it is feasible a
    little faster)."""
    ratio = v_thr / v_ini
    return [v_ini * ratio ** (k / REDUCED_SPEED_STEPS) for k in range(1, REDUCED_SPEED_STEPS + 1)]


def clothoid_curvatures(scene: Scene, candidates: list[Candidate]) -> list[tuple[float, float]]:
    """(κ1, κ2) pairs for the clothoid construction, in the order tried: the closed-form
    designs' 1/R1, 1/R2 (tightest R1 first, capped at CLOTHOID_CURVATURE_CAP / Rmin), then the grid
    CLOTHOID_GRID_K1 × CLOTHOID_GRID_K2 (fractions of 1/Rmin) for the scenes they miss."""
    k_max = scene.vehicle.max_curvature
    cap = CLOTHOID_CURVATURE_CAP * k_max
    pairs = [
        (min(1.0 / c.manoeuvre.r1, cap), min(1.0 / c.manoeuvre.r2, cap))
        for c in sorted(candidates, key=lambda c: c.forms.r1)
    ]
    pairs += [(f1 * k_max, f2 * k_max) for f1 in CLOTHOID_GRID_K1 for f2 in CLOTHOID_GRID_K2]
    return pairs


class _Planning:
    """One call of :func:`plan_parking`: the scene, timings and the rejections so far."""

    def __init__(self, scene: Scene, config: PlannerConfig) -> None:
        self.scene = scene
        self.config = config
        self.timings = {"design": 0.0, "spline": 0.0, "exact_check": 0.0}
        self.rejections: list[str] = []
        self.seed: Candidate | None = None  # the seed's preferred design (section 3.8 order)

    def timed(self, key: str, fn: Callable[..., Any], *args: Any) -> Any:
        t = time.perf_counter()
        result = fn(*args)
        self.timings[key] += time.perf_counter() - t
        return result

    def verify(self, vertices: FloatArray, label: str) -> VerifiedSpline | str:
        """The exact checks of the spline through ``vertices``: the verified spline, or why
        it fails (also recorded as a rejection)."""
        scene = self.scene
        peak = self.timed("spline", spline_peak_curvature, vertices)
        if peak > scene.vehicle.max_curvature + CURVATURE_TOLERANCE:
            problem = (
                f"|curvature| reaches {peak:.4f} > 1/Rmin = {scene.vehicle.max_curvature:.4f} m^-1"
            )
        else:
            path = self.timed("spline", sample_reverse_spline, vertices)
            problem = self.timed(
                "exact_check", path_problem, scene, path, self.config.spline_clearance
            )
        if problem is not None:
            self.rejections.append(f"{label}: {problem}")
            return problem
        v_ini = scene.vehicle.cruise_speed
        ratio = self.timed("exact_check", spline_rate_ratio, vertices, v_ini, scene)
        spacing = float(np.median(np.hypot(*np.diff(vertices, axis=0).T)))
        return VerifiedSpline(path, vertices, spacing, max_rate_speed(ratio, v_ini))

    def baseline(self, candidates: list[Candidate]) -> Candidate | None:
        """The tightest design whose two-arc path passes the exact check: the stop-and-steer
        manoeuvre, the plan's ``manoeuvre`` and the fallback."""
        for c in sorted(candidates, key=lambda c: c.forms.r1):
            problem = self.timed(
                "exact_check", path_problem, self.scene, c.manoeuvre.parking_path()
            )
            if problem is None:
                return c
            self.rejections.append(f"R1={c.forms.r1:.3f} two-arc: {problem}")
        return None

    def plan(
        self,
        baseline: Candidate | None,
        outcome: Outcome,
        design: tuple[float, float, float],
        manoeuvre_path: PathSamples,
        speed: float,
        reason: str,
        spline: VerifiedSpline | None = None,
    ) -> Plan:
        """A feasible plan driving ``manoeuvre_path`` after the approach to P2 = design[2]."""
        scene, config = self.scene, self.config
        approach = approach_path(scene, design[2])
        problem = self.timed("exact_check", path_problem, scene, approach)
        if problem is not None:  # the approach straight itself is blocked
            return self.infeasible(f"approach along the driving line {problem}")
        path = concatenate(approach, manoeuvre_path)
        ratio = 0.0
        if spline is not None:
            ratio = self.timed("exact_check", spline_rate_ratio, spline.vertices, speed, scene)
        return Plan(
            scene,
            True,
            reason,
            outcome,
            manoeuvre=baseline.manoeuvre if baseline else None,
            forms=baseline.forms if baseline else None,
            delta=spline.spacing if spline else None,
            speed=speed,
            path=path,
            two_arc_path=baseline.manoeuvre.parking_path() if baseline else None,
            vertices=spline.vertices if spline else None,
            selector=config.selector,
            exact_rejections=tuple(self.rejections),
            timings=self.timings,
            spline=config.spline,
            cc=spline.cc if spline else None,
            seed_choice=self.seed.choice if self.seed else None,
            max_rate_ratio=ratio,
            design=design,
        )

    def infeasible(self, reason: str) -> Plan:
        return Plan(
            self.scene,
            False,
            reason,
            selector=self.config.selector,
            exact_rejections=tuple(self.rejections),
            timings=self.timings,
            spline=self.config.spline,
        )

    def spline_plan(
        self,
        baseline: Candidate | None,
        design: tuple[float, float, float],
        spline: VerifiedSpline,
        what: str,
    ) -> Plan | None:
        """The plan of a verified spline, labelled by its exact speed limit; None when that
        limit is not above v_thr."""
        veh = self.scene.vehicle
        v_max = spline.max_speed
        if v_max >= veh.cruise_speed:
            reason = f"{what}: rate-feasible up to {v_max:.4f} m/s >= v_ini={veh.cruise_speed} m/s"
            return self.plan(
                baseline, Outcome.CONTINUOUS, design, spline.path, veh.cruise_speed, reason, spline
            )
        speed = math.floor(v_max * 10**SPEED_DECIMALS) / 10**SPEED_DECIMALS
        if speed <= veh.min_speed:
            self.rejections.append(
                f"{what}: rate-feasible only up to {v_max:.4f} m/s <= v_thr={veh.min_speed} m/s"
            )
            return None
        reason = f"{what}: rate-feasible up to {v_max:.4f} m/s, driven at {speed} m/s"
        return self.plan(
            baseline, Outcome.REDUCED_SPEED, design, spline.path, speed, reason, spline
        )


def _target_clear(planning: _Planning, target: CCManoeuvre, spacing: float) -> bool:
    """Screen: the CC target's own footprint at its vertex samples is collision-free (the spline
    follows the target to a few millimetres; the exact check of the spline decides)."""
    s = np.linspace(0.0, target.length, max(8, math.ceil(target.length / spacing)) + 1)
    poses = target_poses(target, s)[:, :3]
    return not planning.timed("exact_check", planning.scene.path_collides, poses)


def _clothoid_spline(
    planning: _Planning, kappa1: float, kappa2: float, target_speed: float
) -> VerifiedSpline | None:
    """The verified spline of the CC target with curvatures κ1, κ2 at ``target_speed``."""
    scene = planning.scene
    veh = scene.vehicle
    sigma = sharpness_for_speed(target_speed, veh.wheelbase, veh.max_steer_rate)
    spacing = VERTEX_SPACING_RADII * veh.min_radius
    label = (
        f"clothoid spline kappa1={kappa1:.4f} kappa2={kappa2:.4f} m^-1 "
        f"(target {target_speed:.3f} m/s)"
    )
    for _attempt in range(2):
        target = planning.timed("spline", cc_manoeuvre, scene.lateral_offset, kappa1, kappa2, sigma)
        if target is None:
            planning.rejections.append(f"{label}: no clothoid target reaches the driving line")
            return None
        if not _target_clear(planning, target, spacing):
            planning.rejections.append(f"{label}: the clothoid target collides")
            return None
        vertices = planning.timed("spline", cc_vertices, target, spacing)
        result = planning.verify(vertices, label)
        if isinstance(result, VerifiedSpline):
            return VerifiedSpline(
                result.path, result.vertices, result.spacing, result.max_speed, target
            )
        if "|curvature|" not in result:
            return None
        # The spline overshoots the target's curvature a little: scale it down once.
        peak = float(np.max(np.abs(sample_reverse_spline(vertices).curvature)))
        scale = CURVATURE_RETRY * veh.max_curvature / max(peak, 1e-12)
        kappa1, kappa2 = kappa1 * scale, kappa2 * scale
    return None


def _arcs_spline(planning: _Planning, c: Candidate) -> VerifiedSpline | None:
    """The verified seed spline of design ``c`` at its section 3.8 δ, or None."""
    assert c.choice.delta is not None
    label = f"R1={c.forms.r1:.3f} spline (delta={c.choice.delta:.3f})"
    try:
        vertices = planning.timed("spline", spline_vertices, c.manoeuvre, c.choice.delta)
    except ValueError as err:  # δ longer than the manoeuvre allows: that design has no spline
        planning.rejections.append(f"{label}: {err}")
        return None
    result = planning.verify(vertices, label)
    return result if isinstance(result, VerifiedSpline) else None


def _clothoid_plan(
    planning: _Planning, candidates: list[Candidate], baseline: Candidate | None
) -> Plan | None:
    """A clothoid spline whose exact speed limit is above v_thr, or None.

    Every curvature pair is tried for v_ini. Failing that, every pair for the slowest target
    (the sharpest clothoids, nearest to the two-arc manoeuvre); failing that too, there is no
    spline. Otherwise the pair found there is tried at the faster targets, fastest first, and
    drives the first that passes: a reduced speed found in a few trials, not the fastest over
    every pair.
    """
    veh = planning.scene.vehicle
    pairs = clothoid_curvatures(planning.scene, candidates)

    def first(speeds: list[float], pairs: list[tuple[float, float]]) -> Plan | None:
        for target_speed in speeds:
            for k1, k2 in pairs:
                spline = _clothoid_spline(planning, k1, k2, target_speed)
                if spline is None or spline.cc is None:
                    continue
                cc = spline.cc
                design = (1.0 / cc.kappa1, 1.0 / cc.kappa2, cc.lp)
                what = f"clothoid beta-spline, R1={design[0]:.3f} m, R2={design[1]:.3f} m"
                plan = planning.spline_plan(baseline, design, spline, what)
                if plan is not None:
                    return plan
        return None

    plan = first([veh.cruise_speed], pairs)
    if plan is not None:
        return plan
    targets = reduced_speed_targets(veh.cruise_speed, veh.min_speed)
    for k in SCAN_LEVELS:
        plan = first([targets[k]], pairs)
        if plan is not None and plan.cc is not None:
            found = [(plan.cc.kappa1, plan.cc.kappa2)]
            return first(targets[:k], found) or plan
    return None


def _arcs_plan(
    planning: _Planning, candidates: list[Candidate], baseline: Candidate | None
) -> Plan | None:
    """The seed's spline with the fastest exact speed limit above v_thr (capped at v_ini)."""
    veh = planning.scene.vehicle
    verified = []
    for c in candidates:
        if c.choice.delta is None:
            continue  # section 3.8 gives this design no spline
        spline = _arcs_spline(planning, c)
        if spline is not None:
            verified.append((c, spline))
    # Fastest exact speed first (capped at v_ini), tightest R1 among equals.
    verified.sort(key=lambda cs: (-min(cs[1].max_speed, veh.cruise_speed), cs[0].forms.r1))
    for c, spline in verified:
        m = c.manoeuvre
        plan = planning.spline_plan(
            baseline, (m.r1, m.r2, m.lp), spline, f"beta-spline, R1={m.r1:.3f} m"
        )
        if plan is not None:
            return plan
    return None


def plan_parking(scene: Scene, config: PlannerConfig | None = None) -> Plan:
    """Plan parking for ``scene`` (see the module docstring): one shot from a start on the
    driving line, else (``config.multi_move``) forward and reverse moves."""
    config = config or PlannerConfig()
    if not scene.starts_on_driving_line:
        if not config.multi_move:
            return _Planning(scene, config).infeasible(
                "the start is off the driving line: one-shot plans start on it (multi_move off)"
            )
        return _multi_move_plan(scene, config, plan_multi_move(scene))
    one_shot = plan_one_shot(scene, config)
    if one_shot.feasible or not config.multi_move or infeasibility_reason(scene) is not None:
        return one_shot
    multi = plan_multi_move(scene)
    if not multi.feasible:
        return replace(one_shot, reason=f"one shot: {one_shot.reason}; multi-move: {multi.reason}")
    return _multi_move_plan(scene, config, multi, one_shot.reason)


def _multi_move_plan(
    scene: Scene, config: PlannerConfig, multi: MultiMovePlan, one_shot_reason: str | None = None
) -> Plan:
    """A multi-move result as a :class:`Plan` (no two-arc design, spline or seed bounds)."""
    planning = _Planning(scene, config)
    if not multi.feasible:
        return planning.infeasible(f"multi-move: {multi.reason}")
    reason = f"multi-move, {multi.moves} moves at {multi.speed} m/s: {multi.reason}"
    if one_shot_reason:
        reason = f"{reason} (one shot: {one_shot_reason})"
    return Plan(
        scene,
        True,
        reason,
        Outcome.MULTI_MOVE,
        speed=multi.speed,
        path=multi.path,
        selector=config.selector,
        timings=dict(multi.timings),
        spline=config.spline,
        max_rate_ratio=multi.max_rate_ratio,
    )


def plan_one_shot(scene: Scene, config: PlannerConfig | None = None) -> Plan:
    """The one-shot plan from a start on the driving line (``feasible = False`` if none)."""
    config = config or PlannerConfig()
    planning = _Planning(scene, config)
    early = infeasibility_reason(scene)
    if early is not None:
        return planning.infeasible(early)
    if abs(scene.start_x) > MAX_APPROACH:
        return planning.infeasible(
            f"start_x={scene.start_x!r} m is more than {MAX_APPROACH} m from the goal: the "
            "planner plans manoeuvres, not the drive there"
        )
    t0 = time.perf_counter()
    candidates = design_candidates(scene, config)
    planning.timings["design"] = time.perf_counter() - t0
    if not candidates:
        return planning.infeasible(
            "no manoeuvre meets the closed-form conditions (eq. 4-6) for any R1 on the ladder"
        )
    planning.seed = candidates[0]
    baseline = planning.baseline(candidates)
    splined = (_clothoid_plan if config.spline == "clothoid" else _arcs_plan)(
        planning, candidates, baseline
    )
    if splined is not None:
        return splined
    if baseline is None:
        return planning.infeasible(
            "every manoeuvre accepted by the closed forms fails the exact check: "
            + "; ".join(planning.rejections)
        )
    splines_rejected = sum("spline" in r for r in planning.rejections)
    m = baseline.manoeuvre
    reason = (
        f"{splines_rejected} beta-spline trial(s) failed the exact checks (see "
        f"exact_rejections); stop-and-steer two-arc manoeuvre with R1={m.r1:.3f} m at v_ini"
        if splines_rejected
        else baseline.choice.reason
    )
    return planning.plan(
        baseline,
        Outcome.DISCONTINUOUS,
        (m.r1, m.r2, m.lp),
        m.parking_path(),
        scene.vehicle.cruise_speed,
        reason,
    )


def max_spacing(path: PathSamples) -> float:
    return float(np.max(np.diff(path.s))) if len(path) > 1 else 0.0


def plan_summary(plan: Plan) -> dict[str, Any]:
    """The scalar part of the plan, for tables (R1, R2, Lp of the manoeuvre driven)."""
    d = plan.design
    return {
        "feasible": plan.feasible,
        "outcome": plan.outcome.value if plan.outcome else None,
        "continuous": plan.continuous,
        "R1": d[0] if d else None,
        "R2": d[1] if d else None,
        "Lp": d[2] if d else None,
        "delta": plan.delta,
        "speed": plan.speed,
        "moves": plan.moves,
        "max_rate_ratio": plan.max_rate_ratio,
        "reason": plan.reason,
    }
