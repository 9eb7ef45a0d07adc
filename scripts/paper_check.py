"""The seed's reported ROMEO cases against our planner and expert, on scenes searched to match.

The seed (Gómez-Bravo et al. 2008, section 4) reports three outcomes of its section 3.8
algorithm without the scene geometry:

* Fig. 17(b), ROMEO-3R: δ_col < δ_vel at v = 0.2 m/s; a feasible manoeuvre needed
  δf = 0.59 m and v = 0.123 m/s (the experiment kept 0.2 m/s and the steering lagged);
* Fig. 19(a), ROMEO-4R: δ_col < δ_vel at 0.3 m/s, speed cut to vmax = 0.25 m/s, parked;
* Fig. 19(b), ROMEO-4R: vmax < v_thr, the discontinuous two-arc manoeuvre with stops.

For each case the script searches the scene parameters the seed leaves open — slot length,
lateral offset Δy of the driving line and street width H, every other parameter at the
contract's default — on a grid for scenes where our planner (fuzzy selector) reaches the
reported outcome with the reported numbers, refines the best on a finer grid, and takes among
the scenes within ``MATCH_TOLERANCE`` the one nearest the default scene. On that scene it drives
the expert (at the plan's speed and, for the speed-cut cases, at the seed's uncut speed) and
the discontinuous baseline, and writes ``results/paper_check.md`` and
``results/paper_check.png``.

Run from the repository root: ``python scripts/paper_check.py [--out results]``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from agents.base import Agent
from agents.discontinuous import DiscontinuousAgent
from agents.evaluate import env_overrides, run_episode
from agents.expert import ExpertAgent
from agents.figures import arc_length, draw_executed_path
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
from park_env.task.named_scenes import NAMED_SCENES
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


# -- report ------------------------------------------------------------------------------------
def fmt(x: float | None, digits: int = 3) -> str:
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def plan_row(label: str, plan: Plan, point: tuple[float, float, float] | None) -> str:
    s = plan.scene
    v = s.vehicle
    b = plan.bounds
    m = plan.manoeuvre
    seed = plan.seed_choice
    where = (
        f"slot {s.slot_length:.3f} m ({s.slot_length / v.length:.3f} L), "
        f"Δy {s.lateral_offset:.3f} m, H {s.street_width:.3f} m"
    )
    if point is not None:
        where += f" (lane gap {point[1]:.3f} W, street gap {point[2]:.3f} W)"
    return (
        f"| {label} | {where} | {seed.outcome.value if seed else '—'} | "
        f"{plan.outcome.value if plan.outcome else 'infeasible'} ({plan.spline}) | "
        f"{fmt(m.r1 if m else None)} / {fmt(m.r2 if m else None)} / {fmt(m.lp if m else None)} | "
        f"{fmt(b.delta_col if b else None)} | {fmt(b.delta_vel if b else None)} | "
        f"{fmt(seed.delta if seed else None)} | {fmt(fastest_design_vmax(s))} | "
        f"{fmt(seed.speed if seed else None)} | {fmt(plan.speed)} | "
        f"{fmt(plan.max_rate_ratio, 2)} |"
    )


METRIC_COLUMNS = (
    ("success", "success", 0),
    ("collision", "collision", 0),
    ("time", "time (s)", 1),
    ("stops", "stops", 0),
    ("dry_steer", "dry steer (rad)", 3),
    ("steer_rate_sat", "rate-limited share", 3),
    ("track_err_max", "track err max (m)", 4),
    ("track_err_rms", "track err RMS (m)", 4),
    ("final_err_heading", "final heading err (rad)", 4),
)


def run_rows(runs: list[Run]) -> list[str]:
    head = "| agent | " + " | ".join(c[1] for c in METRIC_COLUMNS) + " |"
    lines = [head, "|---|" + "---|" * len(METRIC_COLUMNS)]
    for r in runs:
        cells = []
        for key, _, digits in METRIC_COLUMNS:
            value = r.metrics[key]
            if isinstance(value, bool):
                cells.append("yes" if value else "no")
            elif digits == 0:
                cells.append(str(int(value)))
            else:
                cells.append(fmt(float(value), digits))
        lines.append(f"| {r.label} | " + " | ".join(cells) + " |")
    return lines


def findings(case: Case, found: Search, runs: list[Run]) -> list[str]:
    """Sentences derived from the numbers of this case."""
    plan = found.plan
    seed = plan.seed_choice
    assert seed is not None
    out = []
    got = []
    if case.delta is not None:
        got.append(f"δf = {fmt(seed.delta)} m (seed {case.delta})")
    if case.speed is not None:
        got.append(f"v = {fmt(seed.speed)} m/s (seed {case.speed})")
    if got:
        out.append(
            f"Section 3.8 reaches `{case.outcome.value}` with {', '.join(got)}: largest "
            f"relative difference {100 * found.error:.2f} %; {found.within_tolerance} of the "
            f"{found.with_outcome} searched scenes with this outcome are within "
            f"{100 * MATCH_TOLERANCE:.0f} %. By the exact steering-rate bound the seed's spline "
            f"there is `{plan.outcome.value if plan.outcome else 'infeasible'}`"
            + (
                f", rate-feasible up to {fmt(plan.speed)} m/s "
                f"({fmt(seed.speed / plan.speed, 2)}× below the seed's speed)"
                if plan.continuous and plan.speed
                else ""
            )
            + "."
        )
    else:
        fastest = fastest_design_vmax(plan.scene)
        v_thr = plan.scene.vehicle.min_speed
        tight = plan.manoeuvre.r1 if plan.manoeuvre else None
        out.append(
            f"Section 3.8 falls back to the two-arc manoeuvre for the seed's reason: the "
            f"fastest design reaches vmax(δ_col) = {fmt(fastest)} m/s ≤ v_thr = {v_thr} m/s. "
            f"The fallback drives the tightest design (R1 = {fmt(tight)} m), whose δ_col = "
            f"{fmt(plan.bounds.delta_col if plan.bounds else None)} m gives vmax = "
            f"{fmt(vmax_at_delta_col(plan))} m/s. Of the {found.with_outcome} searched scenes "
            f"with this outcome for this reason, {found.within_tolerance} have a design with "
            "0 < vmax ≤ v_thr (a speed cut too deep, as in the seed); in the others every "
            "design has δ_col = 0."
        )
    expert = runs[0]
    if plan.speed is not None:
        demand = curvature_demand(plan, plan.speed)
        out.append(
            f"At the plan's speed the β-spline asks for up to {demand:.2f}× the curvature rate "
            "the steering-rate limit gives (above 1: the steering cannot follow there)."
            if plan.continuous
            else "The two-arc path has no curvature rate to follow while moving: every change "
            "of curvature is steered at rest."
        )
    if plan.continuous and plan.manoeuvre is not None and plan.path is not None:
        arcs = max(1 / plan.manoeuvre.r1, 1 / plan.manoeuvre.r2)
        at = int(np.argmax(np.abs(plan.path.curvature)))
        peak = float(abs(plan.path.curvature[at]))
        before_goal = float(plan.path.s[-1] - plan.path.s[at])
        out.append(
            f"The β-spline's peak |κ| is {peak:.3f} m⁻¹, {peak / arcs:.2f}× the two-arc "
            f"manoeuvre's largest 1/R = {arcs:.3f} m⁻¹ (1/Rmin = "
            f"{plan.scene.vehicle.max_curvature:.3f} m⁻¹), {before_goal:.2f} m before the goal."
        )
    if case.held_speed is not None and plan.continuous:
        held = runs[1]
        demand_held = curvature_demand(plan, case.held_speed)
        out.append(
            f"At the uncut {case.held_speed} m/s the demand is {demand_held:.2f}×; the expert's "
            f"maximum tracking error grows from {fmt(expert.metrics['track_err_max'], 4)} m to "
            f"{fmt(held.metrics['track_err_max'], 4)} m and its rate-limited share of moving "
            f"time from {fmt(expert.metrics['steer_rate_sat'])} to "
            f"{fmt(held.metrics['steer_rate_sat'])}; it "
            + ("still parks" if held.metrics["success"] else "does not park")
            + (", with a collision" if held.metrics["collision"] else "")
            + f", {held.metrics['time']:.1f} s against {expert.metrics['time']:.1f} s."
        )
    baseline = runs[-1]
    out.append(
        "The discontinuous baseline "
        + ("parks" if baseline.metrics["success"] else "does not park")
        + f" with {int(baseline.metrics['stops'])} stops and "
        f"{baseline.metrics['dry_steer']:.3f} rad of dry steering in "
        f"{baseline.metrics['time']:.1f} s; the expert "
        + ("parks" if expert.metrics["success"] else "does not park")
        + f" with {int(expert.metrics['stops'])} stop(s) and "
        f"{expert.metrics['dry_steer']:.3f} rad in {expert.metrics['time']:.1f} s."
    )
    return out


def save_figure(results: list[tuple[Case, Search, list[Run]]], path: Path) -> None:
    fig = Figure(figsize=(15, 3.0 * len(results)), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.subplots(len(results), 3, squeeze=False)

    def colour(label: str) -> str:
        if label.startswith("discontinuous"):
            return "#d62728"
        return "#ff7f0e" if "uncut" in label else "#1f77b4"

    for r, (case, found, runs) in enumerate(results):
        draw_executed_path(grid[r][0], runs[0].log, 0)
        grid[r][0].set_title(f"{case.figure}, {case.vehicle}: {runs[0].label}", fontsize=9)
        ref = found.plan.path
        assert ref is not None
        grid[r][1].plot(ref.s, ref.curvature, "k--", lw=0.8, label="plan")
        for run in runs:
            wheelbase = found.scene.vehicle.wheelbase
            kappa = np.tan(run.log.columns["steer"]) / wheelbase
            grid[r][1].plot(
                arc_length(run.log), kappa, color=colour(run.label), lw=1.1, label=run.label
            )
            grid[r][2].plot(run.log.columns["t"], kappa, color=colour(run.label), lw=1.1)
        grid[r][1].set_xlabel("arc length (m)")
        grid[r][2].set_xlabel("time (s)")
        for ax in grid[r][1:]:
            ax.set_ylabel("κ (1/m)")
            ax.grid(True, lw=0.3)
        grid[r][1].legend(fontsize=7)
        grid[r][1].set_title("curvature against arc length (cf. Fig. 17)", fontsize=9)
        grid[r][2].set_title("curvature against time (cf. Fig. 19)", fontsize=9)
    fig.savefig(path, dpi=100)


def report(results: list[tuple[Case, Search, list[Run]]]) -> str:
    lines = [
        "# The seed's ROMEO cases against our planner and expert",
        "",
        "Generated by `python scripts/paper_check.py`. The seed reports outcomes and a few "
        "numbers but not its scenes, so for each case the scene parameters it leaves open — "
        "slot length, lateral offset Δy of the driving line, street width H (every other "
        "parameter at the contract's default) — were searched on a grid "
        f"(slot {SLOTS[0]}–{SLOTS[-1]} L, lane gap {LANE_GAPS[0]}–{LANE_GAPS[-1]} W, street gap "
        f"{STREET_GAPS[0]}–{STREET_GAPS[-1]} W, refined around the best) for scenes where our "
        "seed's section 3.8 algorithm (as implemented here: fuzzy selector, the seed's "
        "vertices-on-arcs β-spline, `--spline arcs`) reaches the reported outcome with the "
        "reported numbers; among those within "
        f"{100 * MATCH_TOLERANCE:.0f} % the scene nearest the default was taken. The same "
        "spline is then labelled by the exact steering-rate bound (*exact*: the outcome and "
        "the fastest rate-feasible speed; *ratio*: its largest φ̇ / φ̇max at that speed) and "
        "driven. Lengths in m, speeds in m/s; δ bounds at v_ini; *fastest design's vmax* is "
        "eq. 26 at δ_col, the largest over every design the closed forms admit. The named "
        "scene's row is the default planner (clothoid β-spline). `track err` is the lateral "
        "error to the plan's path, so for the discontinuous baseline it measures how far the "
        "two-arc path lies from the β-spline.",
        "",
    ]
    for case, found, runs in results:
        named = NAMED_SCENES[case.named]
        lines += [
            f"## {case.figure}: {case.vehicle}",
            "",
            f"Seed: {case.reported}.",
            "",
            "| scene | parameters | section 3.8 | exact | R1 / R2 / Lp (two-arc) | δ_col | δ_vel "
            "| δf | fastest design's vmax | section 3.8 speed | exact speed | ratio |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|",
            plan_row("searched match", found.plan, found.point),
            plan_row("searched match, default planner", plan_parking(found.scene), found.point),
            plan_row(f"named scene `{named.name}`", plan_parking(named.scene()), None),
            "",
            "Driven on the searched scene (nominal plant, 10 Hz):",
            "",
            *run_rows(runs),
            "",
            *(f"- {s}" for s in findings(case, found, runs)),
            "",
        ]
    lines += [
        "## Why the numbers differ from the seed's",
        "",
        "- **The scenes are ours.** The seed gives no slot, Δy or H, so a match of δf and v "
        "is reached by choosing the scene: many scenes reproduce the numbers (counts above), "
        "and what is checked is that the section 3.8 logic reaches each reported outcome on "
        "plausible scenes and that driving the result behaves as the seed describes.",
        "- **Vehicle model.** ROMEO-3R's curvature limit is tan(0.95)/0.94 = 1.49 m⁻¹ here, "
        "not the stated 1.4 m⁻¹, and both ROMEOs' overhangs are our choice "
        "(`park_env/core/vehicle.py`); the closed forms use the front reach, which sets R1max "
        "and so which R1 the planner can use.",
        "- **The planner is stricter.** R1 comes from a ladder starting at Rmin, Lp from our "
        "fuzzy rules (the seed's are unpublished), δ1 uses the inner edge Rc + W/2, δπ = "
        "(π/6) min(R1, R2) also bounds δ_col, and every path passes the exact footprint check.",
        "- **The seed's speed model is approximate.** Eq. 20–26 model the curvature rate of a "
        "spline with vertex spacing δ as k·ρ/(3δ) with fitted k; on our splines the largest "
        "curvature rate is in the end transitions (a collinear end triple spaced 0.6 δ), and "
        "the exact bound φ̇ = v·l·|dκ/ds| / (1 + (lκ)²) cuts the speed further (the *exact* "
        "columns). The planner's default β-spline follows a clothoid target instead and is "
        "rate-feasible at v_ini on the default scenes (docs/planner.md).",
        "- **Tracking.** The seed's vehicles ran pure-pursuit, predictive or fuzzy trackers on "
        "real actuators; ours is a curvature feed-forward plus lateral/heading feedback "
        "tracker on the ideal kinematic plant with the rate limit, braking to a creep speed "
        "before each stop. Its error against the plan stays within a few centimetres, so the "
        "seed's visible lag at the uncut speed appears here only as a larger tracking error "
        "and more time at the rate limit.",
        "",
        "Figure: `paper_check.png` (executed path, curvature against arc length and time).",
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    results = []
    for case in CASES:
        found = search(case)
        results.append((case, found, runs_for(case, found.plan)))
        print(f"{case.name}: {found.point}, error {found.error:.4f}")
    (args.out / "paper_check.md").write_text(report(results))
    save_figure(results, args.out / "paper_check.png")


if __name__ == "__main__":
    main()
