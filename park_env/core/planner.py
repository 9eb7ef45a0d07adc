"""The continuous-curvature parallel-parking planner: two-arc design, β-spline, δ and speed.

:func:`plan_parking` turns a scene into a :class:`Plan`:

1. **Design** (seed 2.2–2.3). For R1 on a short ladder from Rmin upwards (R1 = Rmin gives
   δ3 = 0: no spline on L1 can keep |κ| ≤ 1/Rmin there, so the β-spline needs R1 a little above
   Rmin), the closed forms give the admissible R2 interval and the selector picks Lp in it.
2. **δ and speed** (3.4–3.8): each design gets the outcome of the section 3.8 algorithm.
   Designs are tried best outcome first (continuous at v_ini, then reduced speed, fastest first,
   then discontinuous), smallest R1 first within an outcome.
3. **Spline** (3.1–3.6): control vertices on L2 then L1 at spacing ≈ δf, with collinear end
   triples that pin the start and goal poses with zero curvature
   (:mod:`park_env.core.bspline`).
4. **Exact check**: the sampled path (≤ 2 cm) must be collision-free by the exact footprint
   check and keep |κ| ≤ 1/Rmin; a design that fails is dropped and the next is tried, and the
   disagreement between the seed's conditions and the exact check is recorded.

The full path is the straight along the driving line from the start to P2 (forward, or in
reverse when the start is beyond P2), then the reverse manoeuvre into the slot. A scene with no
verified manoeuvre gives ``feasible = False`` and a reason; never a colliding path.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from park_env.core.bspline import end_vertices, evaluate, signed_curvature
from park_env.core.delta import DeltaBounds, Outcome, SpeedChoice, choose_delta_and_speed
from park_env.core.geometry import FloatArray
from park_env.core.path import PathSamples, concatenate, straight
from park_env.core.scene import Scene
from park_env.core.selector import SELECTORS
from park_env.core.two_arc import ClosedForms, TwoArc, closed_forms, manoeuvre_for_lp

# R1 / Rmin candidates, tightest first.
R1_LADDER = (1.0, 1.1, 1.2, 1.35, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.25, 2.5)
CURVATURE_TOLERANCE = 1e-9  # m⁻¹, for floating-point round-off in |κ| ≤ 1/Rmin
SPLINE_SAMPLE_SPACING = 0.018  # m, target spacing of spline samples (the contract allows 0.02)
# End triples spaced END_SPACING·δ, first vertex on the arc END_ARC_START·δ from the end: the
# least curvature overshoot in the end transitions over a grid (about 1.6 × 1/R; spacing δ and
# the first arc vertex at 2δ overshoot about 2 ×), see docs/planner.md.
END_SPACING = 0.6
END_ARC_START = 1.6
SCREEN_SAMPLES = 6  # parameters per segment for the quick curvature screen


@dataclass(frozen=True)
class PlannerConfig:
    """Planner options."""

    selector: str = "fuzzy"  # "fuzzy" (seed-style rules) or "clearance" (optimising)
    r1_ladder: tuple[float, ...] = R1_LADDER

    def __post_init__(self) -> None:
        if self.selector not in SELECTORS:
            raise ValueError(
                f"unknown selector {self.selector!r}; choose one of {sorted(SELECTORS)}"
            )
        if not self.r1_ladder or any(not (f >= 1.0 and math.isfinite(f)) for f in self.r1_ladder):
            raise ValueError(f"r1_ladder must be factors >= 1, got {self.r1_ladder!r}")


@dataclass(frozen=True)
class Candidate:
    """A designed manoeuvre with its closed forms and section 3.8 decision."""

    forms: ClosedForms
    manoeuvre: TwoArc
    choice: SpeedChoice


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
    bounds: DeltaBounds | None = None
    path: PathSamples | None = None
    two_arc_path: PathSamples | None = None
    vertices: FloatArray | None = None
    selector: str = "fuzzy"
    # Designs the seed's conditions accepted but the exact check rejected, as short reasons.
    exact_rejections: tuple[str, ...] = ()
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def continuous(self) -> bool:
        return self.outcome in (Outcome.CONTINUOUS, Outcome.REDUCED_SPEED)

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
    """Control vertices of the reverse β-spline P2 → P0 with spacing ≈ ``delta``.

    Vertices sit on L2 then L1 at arc-length positions σ (from P2) spaced as evenly as the arc
    lengths allow, with P1 a vertex; each end is a collinear triple on the tangent line
    (spaced ``END_SPACING · delta``), the first arc vertex ``END_ARC_START · delta`` from it.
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


def sample_reverse_spline(vertices: FloatArray) -> PathSamples:
    """The spline through ``vertices`` sampled at ≤ SPLINE_SAMPLE_SPACING, driven in reverse."""
    longest_edge = float(np.max(np.hypot(*np.diff(vertices, axis=0).T)))
    per_segment = max(2, math.ceil(longest_edge / SPLINE_SAMPLE_SPACING))
    pts, d1, d2 = evaluate(vertices, per_segment)
    # Driven in reverse: the nose points against the curve's tangent, and the steering
    # curvature is the negative of the geometric curvature along the direction of travel.
    heading = np.arctan2(-d1[:, 1], -d1[:, 0])
    curvature = -signed_curvature(d1, d2)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return PathSamples(pts[:, 0], pts[:, 1], heading, curvature, s, np.full_like(s, -1.0))


def parking_spline(manoeuvre: TwoArc, delta: float) -> tuple[PathSamples, FloatArray]:
    """The reverse β-spline P2 → P0 for ``manoeuvre`` and its control vertices."""
    vertices = spline_vertices(manoeuvre, delta)
    return sample_reverse_spline(vertices), vertices


def approach_path(scene: Scene, lp: float) -> PathSamples:
    """The straight along the driving line from the start pose to P2 = (lp, Δy)."""
    distance = lp - scene.start_x
    direction = 1 if distance >= 0 else -1
    return straight(scene.start_x, scene.lateral_offset, 0.0, abs(distance), direction)


def _path_problem(scene: Scene, path: PathSamples) -> str | None:
    """Why a path fails the exact checks, or None."""
    hits = scene.collides(path.poses)
    if np.any(hits):
        i = int(np.argmax(hits))
        return f"collides at s={path.s[i]:.3f} m (x={path.x[i]:.3f}, y={path.y[i]:.3f})"
    kmax = float(np.max(np.abs(path.curvature)))
    if kmax > scene.vehicle.max_curvature + CURVATURE_TOLERANCE:
        return f"|curvature| reaches {kmax:.4f} > 1/Rmin = {scene.vehicle.max_curvature:.4f} m^-1"
    return None


_OUTCOME_RANK = {Outcome.CONTINUOUS: 0, Outcome.REDUCED_SPEED: 1, Outcome.DISCONTINUOUS: 2}


def design_candidates(scene: Scene, config: PlannerConfig) -> list[Candidate]:
    """Every closed-form-admissible design on the R1 ladder, best first."""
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


def infeasibility_reason(scene: Scene) -> str | None:
    """Reasons a scene cannot be parked in, found before any design."""
    v = scene.vehicle
    if scene.front_gap < 0:
        return (
            f"slot_length={scene.slot_length:.3f} m is shorter than the vehicle plus the rear gap "
            f"({v.length + scene.goal_rear_gap:.3f} m)"
        )
    if np.any(scene.collides(np.array(scene.goal_pose))):
        return "the goal pose overlaps an obstacle (kerb or parked car)"
    return None


def plan_parking(scene: Scene, config: PlannerConfig | None = None) -> Plan:
    """Plan a one-shot parallel-parking manoeuvre for ``scene`` (see the module docstring)."""
    config = config or PlannerConfig()
    t0 = time.perf_counter()
    timings = {"design": 0.0, "spline": 0.0, "exact_check": 0.0}
    early = infeasibility_reason(scene)
    if early is not None:
        return Plan(scene, False, early, selector=config.selector, timings=timings)
    candidates = design_candidates(scene, config)
    timings["design"] = time.perf_counter() - t0
    if not candidates:
        return Plan(
            scene,
            False,
            "no manoeuvre meets the closed-form conditions (eq. 4-6) for any R1 on the ladder",
            selector=config.selector,
            timings=timings,
        )
    rejections: list[str] = []

    def timed(key: str, fn: Any, *args: Any) -> Any:
        t = time.perf_counter()
        result = fn(*args)
        timings[key] += time.perf_counter() - t
        return result

    def finish(
        c: Candidate,
        outcome: Outcome,
        two_arc: PathSamples,
        manoeuvre_path: PathSamples,
        delta: float | None,
        vertices: FloatArray | None,
        speed: float,
        reason: str,
    ) -> Plan:
        approach = approach_path(scene, c.manoeuvre.lp)
        problem = timed("exact_check", _path_problem, scene, approach)
        path = concatenate(approach, manoeuvre_path)
        if problem is not None:  # the approach straight itself is blocked
            return Plan(
                scene,
                False,
                f"approach along the driving line {problem}",
                selector=config.selector,
                timings=timings,
            )
        return Plan(
            scene,
            True,
            reason,
            outcome,
            c.manoeuvre,
            c.forms,
            delta,
            speed,
            c.choice.bounds,
            path,
            two_arc,
            vertices,
            config.selector,
            tuple(rejections),
            timings,
        )

    for c in candidates:
        if c.choice.outcome is Outcome.DISCONTINUOUS or c.choice.delta is None:
            break  # candidates are sorted: no later one is continuous
        vertices = timed("spline", spline_vertices, c.manoeuvre, c.choice.delta)
        peak = timed("spline", spline_peak_curvature, vertices)
        if peak > scene.vehicle.max_curvature + CURVATURE_TOLERANCE:
            rejections.append(
                f"R1={c.forms.r1:.3f} spline (delta={c.choice.delta:.3f}): |curvature| reaches "
                f"{peak:.4f} > 1/Rmin = {scene.vehicle.max_curvature:.4f} m^-1"
            )
            continue
        spline = timed("spline", sample_reverse_spline, vertices)
        spline_problem = timed("exact_check", _path_problem, scene, spline)
        if spline_problem is None:
            return finish(
                c,
                c.choice.outcome,
                c.manoeuvre.parking_path(),
                spline,
                c.choice.delta,
                vertices,
                c.choice.speed,
                c.choice.reason,
            )
        rejections.append(
            f"R1={c.forms.r1:.3f} spline (delta={c.choice.delta:.3f}): {spline_problem}"
        )
    # Stop-and-steer fallback: the tightest design whose two-arc path is verified.
    for c in sorted(candidates, key=lambda c: c.forms.r1):
        two_arc = c.manoeuvre.parking_path()
        arc_problem = timed("exact_check", _path_problem, scene, two_arc)
        if arc_problem is not None:
            rejections.append(f"R1={c.forms.r1:.3f} two-arc: {arc_problem}")
            continue
        splines_rejected = sum("spline" in r for r in rejections)
        if splines_rejected:
            reason = (
                f"{splines_rejected} beta-spline design(s) failed the exact check (see "
                f"exact_rejections); stop-and-steer two-arc manoeuvre with R1={c.forms.r1:.3f} m "
                "at v_ini"
            )
        else:
            reason = c.choice.reason
        return finish(
            c,
            Outcome.DISCONTINUOUS,
            two_arc,
            two_arc,
            None,
            None,
            scene.vehicle.cruise_speed,
            reason,
        )
    return Plan(
        scene,
        False,
        "every manoeuvre accepted by the closed forms fails the exact check: "
        + "; ".join(rejections),
        selector=config.selector,
        exact_rejections=tuple(rejections),
        timings=timings,
    )


def max_spacing(path: PathSamples) -> float:
    return float(np.max(np.diff(path.s))) if len(path) > 1 else 0.0


def plan_summary(plan: Plan) -> dict[str, Any]:
    """The scalar part of the plan, for tables."""
    m = plan.manoeuvre
    return {
        "feasible": plan.feasible,
        "outcome": plan.outcome.value if plan.outcome else None,
        "continuous": plan.continuous,
        "R1": m.r1 if m else None,
        "R2": m.r2 if m else None,
        "Lp": m.lp if m else None,
        "delta": plan.delta,
        "speed": plan.speed,
        "reason": plan.reason,
    }
