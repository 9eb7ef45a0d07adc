"""The seed's reported ROMEO cases against our planner and expert, on scenes searched to match.

The seed (Gómez-Bravo et al. 2008, section 4) reports three outcomes of its section 3.8
algorithm without the scene geometry (:data:`CASES`):

* Fig. 17(b), ROMEO-3R: δ_col < δ_vel at v = 0.2 m/s; a feasible manoeuvre needed
  δf = 0.59 m and v = 0.123 m/s (the experiment kept 0.2 m/s and the steering lagged);
* Fig. 19(a), ROMEO-4R: δ_col < δ_vel at 0.3 m/s, speed cut to vmax = 0.25 m/s, parked;
* Fig. 19(b), ROMEO-4R: vmax < v_thr, the discontinuous two-arc manoeuvre with stops.

For each case :func:`search` searches the scene parameters the seed leaves open — slot length,
lateral offset Δy of the driving line and street width H, every other parameter at the
contract's default — on a grid for scenes where our planner (fuzzy selector) reaches the
reported outcome with the reported numbers, refines the best on a finer grid, and takes among
the scenes within ``MATCH_TOLERANCE`` the one nearest the default scene. On that scene
:func:`runs_for` drives the expert (at the plan's speed and, for the speed-cut cases, at the
seed's uncut speed) and the discontinuous baseline; :func:`check_case` does both. The report is
:mod:`agents.paper_check_report`'s, the figure :mod:`agents.paper_check_figure`'s, the command
``scripts/paper_check.py``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import NamedTuple

import gymnasium as gym
import numpy as np

from agents.base import Agent
from agents.discontinuous import DiscontinuousAgent
from agents.evaluate import env_overrides, run_episode
from agents.expert import ExpertAgent
from agents.logs import TrajectoryLog
from park_env.core.delta import Outcome, max_speed_for_delta
from park_env.core.planner import Plan, PlannerConfig, design_candidates, plan_parking
from park_env.core.scene import (
    DEFAULT_LANE_GAP,
    DEFAULT_STREET_GAP,
    Scene,
    SceneParams,
    build_scene,
)
from park_env.core.vehicle import VehicleParams, vehicle_preset
from park_env.task.suites import Disturbance, EpisodeSpec

MATCH_TOLERANCE = 0.01  # relative error of every reported number
# The seed's construction: its section 3.8 decision (Plan.seed_choice) is matched to the
# reported numbers; the plan's own outcome and speed are the exact steering-rate bound's.
SEED_CONFIG = PlannerConfig(spline="arcs", multi_move=False)
SUITE = "nominal"  # only the time limit and the tolerance come from the suite (the defaults)
# Coarse grid (× L, × W, × W) then a finer one around the best match.
SLOTS = np.round(np.arange(1.30, 2.301, 0.02), 4)
LANE_GAPS = np.round(np.arange(0.10, 1.001, 0.05), 4)
STREET_GAPS = np.round(np.arange(0.30, 1.501, 0.10), 4)
FINE_STEPS = (0.002, 0.01, 0.02)
FINE_HALF_WIDTH = 5  # fine steps either side of the coarse best


@dataclass(frozen=True)
class Case:
    name: str
    figure: str
    vehicle: str
    outcome: Outcome
    delta: float | None  # m, the reported δf
    speed: float | None  # m/s, the reported speed
    held_speed: float | None  # m/s, the uncut speed the seed compares with
    named: str  # the named scene of park_env.task.named_scenes for this outcome
    reported: str


CASES = (
    Case(
        "fig17b",
        "Fig. 17(b)",
        "romeo-3r",
        Outcome.REDUCED_SPEED,
        0.59,
        0.123,
        0.2,
        "romeo3r_reduced_speed",
        "δ_col < δ_vel at 0.2 m/s; a feasible manoeuvre needed δf = 0.59 m and v = 0.123 m/s "
        "(the experiment held 0.2 m/s with δf = δ_col and the steering could not follow)",
    ),
    Case(
        "fig19a",
        "Fig. 19(a)",
        "romeo-4r",
        Outcome.REDUCED_SPEED,
        None,
        0.25,
        0.3,
        "romeo4r_reduced_speed",
        "δ_col < δ_vel at 0.3 m/s; δf = δ_col, speed cut to vmax = 0.25 m/s; parked",
    ),
    Case(
        "fig19b",
        "Fig. 19(b)",
        "romeo-4r",
        Outcome.DISCONTINUOUS,
        None,
        None,
        None,
        "romeo4r_discontinuous",
        "vmax ≤ v_thr = 0.1 m/s: the continuous path discarded, the two-arc manoeuvre driven "
        "with stops, steering constant along each arc and turned at rest",
    ),
)


# -- scenes ------------------------------------------------------------------------------------
def scene_params(v: VehicleParams, slot: float, lane_gap: float, street_gap: float) -> SceneParams:
    """Scene parameters from the slot (× L), lane gap and street gap (× W) of the suites."""
    lateral_offset = v.width + lane_gap * v.width  # default parked width = W
    return SceneParams(
        slot_length=slot * v.length,
        lateral_offset=lateral_offset,
        street_width=lateral_offset + v.width / 2 + street_gap * v.width,
    )


def vmax_at_delta_col(plan: Plan) -> float | None:
    """m/s, eq. 26's vmax at δf = δ_col for the plan's manoeuvre."""
    if plan.manoeuvre is None or plan.bounds is None:
        return None
    v = plan.scene.vehicle
    return max_speed_for_delta(plan.manoeuvre, plan.bounds.delta_col, v.wheelbase, v.max_steer_rate)


def fastest_design_vmax(scene: Scene) -> float | None:
    """m/s, the largest eq. 26 vmax(δ_col) over every design the closed forms admit: the
    fastest β-spline the planner had (the fallback plan reports its tightest design's)."""
    v = scene.vehicle
    speeds = [
        max_speed_for_delta(c.manoeuvre, c.choice.bounds.delta_col, v.wheelbase, v.max_steer_rate)
        for c in design_candidates(scene, SEED_CONFIG)
    ]
    return max(speeds) if speeds else None


def mismatch(case: Case, plan: Plan) -> float:
    """Largest relative error of the reported numbers (inf: another outcome).

    The stop-and-steer case asks for a speed cut that is real: some design has
    0 < vmax(δ_col) ≤ v_thr (not only designs with R1 = Rmin, where δ3 = 0 and vmax = 0).
    """
    seed = plan.seed_choice
    if not plan.feasible or seed is None or seed.outcome is not case.outcome:
        return math.inf
    if case.outcome is Outcome.DISCONTINUOUS:
        fastest = fastest_design_vmax(plan.scene)
        if fastest is None or fastest > plan.scene.vehicle.min_speed:
            return math.inf  # some design had a speed above v_thr: not the seed's reason
        return 0.0 if fastest > 0 else 1.0
    errors = [0.0]
    if case.delta is not None:
        assert seed.delta is not None
        errors.append(abs(seed.delta - case.delta) / case.delta)
    if case.speed is not None:
        errors.append(abs(seed.speed - case.speed) / case.speed)
    return max(errors)


def distance_to_default(point: tuple[float, float, float]) -> float:
    """How far (slot × L, lane gap × W, street gap × W) is from the contract's default scene."""
    slot, lane, street = point
    return math.hypot(slot - 2.0, lane - DEFAULT_LANE_GAP, street - DEFAULT_STREET_GAP)


@dataclass(frozen=True)
class Search:
    point: tuple[float, float, float]  # slot × L, lane gap × W, street gap × W
    scene: Scene
    plan: Plan
    error: float
    searched: int
    with_outcome: int
    within_tolerance: int


def _plans(
    v: VehicleParams, points: Iterable[tuple[float, float, float]]
) -> list[tuple[tuple[float, float, float], Plan]]:
    out = []
    for point in points:
        try:
            scene = build_scene(v, scene_params(v, *point))
        except ValueError:  # e.g. a start pose against the far side: not a scene
            continue
        out.append((point, plan_parking(scene, SEED_CONFIG)))
    return out


def search(case: Case) -> Search:
    v = vehicle_preset(case.vehicle)
    coarse = [(s, g, h) for s in SLOTS for g in LANE_GAPS for h in STREET_GAPS]
    results = _plans(v, coarse)
    best_point = min(results, key=lambda r: (mismatch(case, r[1]), distance_to_default(r[0])))[0]
    axes = [
        best_point[i] + step * np.arange(-FINE_HALF_WIDTH, FINE_HALF_WIDTH + 1)
        for i, step in enumerate(FINE_STEPS)
    ]
    fine = [
        (round(float(s), 4), round(float(g), 4), round(float(h), 4))
        for s in axes[0]
        for g in axes[1]
        for h in axes[2]
        if g > 0 and h > 0
    ]
    results += _plans(v, fine)
    errors = [(p, plan, mismatch(case, plan)) for p, plan in results]
    with_outcome = [e for e in errors if math.isfinite(e[2])]
    within = [e for e in with_outcome if e[2] <= MATCH_TOLERANCE]
    pool = within or with_outcome
    if not pool:
        raise RuntimeError(f"{case.name}: no scene of the grid reaches {case.outcome.value}")
    key = (lambda e: distance_to_default(e[0])) if within else (lambda e: e[2])
    point, plan, error = min(pool, key=key)
    return Search(point, plan.scene, plan, error, len(results), len(with_outcome), len(within))


# -- driving -----------------------------------------------------------------------------------
def drive(agent: Agent, plan: Plan) -> TrajectoryLog:
    scene = plan.scene
    spec = EpisodeSpec(scene, Disturbance(), scene.start_pose, plan)
    env = gym.make(agent.env_id, config=env_overrides(agent, SUITE))
    try:
        return run_episode(agent, env, spec, SUITE, 0, 0)
    finally:
        env.close()


@dataclass(frozen=True)
class Run:
    label: str
    log: TrajectoryLog
    metrics: dict[str, float]


def runs_for(case: Case, plan: Plan) -> list[Run]:
    agents: list[tuple[str, Agent]] = [
        (f"expert at the plan's {plan.speed:.3f} m/s", ExpertAgent(case.vehicle))
    ]
    seed = plan.seed_choice
    if seed is not None and plan.continuous and seed.speed != plan.speed:
        agents.append(
            (
                f"expert at the seed's {seed.speed:.3f} m/s",
                ExpertAgent(case.vehicle, speed=seed.speed),
            )
        )
    if case.held_speed is not None:
        agents.append(
            (
                f"expert at the uncut {case.held_speed:.3f} m/s",
                ExpertAgent(case.vehicle, speed=case.held_speed),
            )
        )
    agents.append(("discontinuous baseline", DiscontinuousAgent(case.vehicle)))
    out = []
    for label, agent in agents:
        log = drive(agent, plan)
        out.append(Run(label, log, log.metrics()))
    return out


def curvature_demand(plan: Plan, speed: float) -> float:
    """max over the plan's moving samples of |dκ/ds| / (what the steering rate gives at
    ``speed``): above 1, the steering cannot follow the path at that speed."""
    p = plan.path
    assert p is not None
    v = plan.scene.vehicle
    ds = np.diff(p.s)
    same = (ds > 1e-9) & (np.diff(p.direction) == 0)
    dkds = np.abs(np.diff(p.curvature))[same] / ds[same]
    phi = np.arctan(p.curvature[:-1][same] * v.wheelbase)
    # dκ/dt = φ̇ / (l cos² φ) ≤ φ̇max / (l cos² φ), and dκ/ds = (dκ/dt) / v.
    available = v.max_steer_rate / (v.wheelbase * np.cos(phi) ** 2 * speed)
    return float(np.max(dkds / available)) if len(dkds) else 0.0


class CaseCheck(NamedTuple):
    """One case checked: the scene searched to match it and the agents driven there."""

    case: Case
    found: Search
    runs: list[Run]


def check_case(case: Case) -> CaseCheck:
    """Search the scene of ``case`` and drive the agents on it."""
    found = search(case)
    return CaseCheck(case, found, runs_for(case, found.plan))
