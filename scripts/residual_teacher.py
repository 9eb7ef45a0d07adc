"""The residual env's teacher driving alone, against the expert, on the evaluation scenes.

Drives one episode in each of the first N evaluation scenes (``eval_seed(i)``, the scenes of
``park-bench evaluate``) of each suite with residuals on top of the expert: zero (the expert),
:class:`agents.bc.PlantWheelbaseTeacher` (the privileged teacher that the shipped residual
policy learns from: the tracker told the plant's wheelbase), the same with the odometry's
wheelbase estimate (an adaptive tracker without privileged information), and the teacher on
plans made with the plant's wheelbase as well (privileged planning: for the plant in every
scene, or only where the plant's turning radius is the larger, so that the plan stays within
both vehicles' reach). Writes a Markdown table of the success and collision counts, the mean
episode time and the parked episodes per quarter of the suite's wheelbase-scale range.

The expert here is the residual env's own controller, on the env's exact state; the
evaluation's ``expert`` agent reads its state from the ``float32`` observation, so some of its
episodes end a step (0.1 s) apart from these.

    python scripts/residual_teacher.py [--episodes 200] [--suites disturbed standard] \\
        [--out results/learned/residual_teacher.md]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from agents.bc import PlantWheelbaseTeacher
from park_env.core.planner import plan_parking
from park_env.core.scene import SceneParams, build_scene
from park_env.envs.vector import ParkingVecEnv
from park_env.suites import EpisodeSpec, eval_seed, get_suite, sample_episode

RESIDUAL_ENV = "park_env/ParallelParkingResidual-v0"
EXPERT, TEACHER, ESTIMATED = "expert", "teacher (plant wheelbase)", "tracker, estimated wheelbase"
PLANT_PLAN = "teacher on a plan for the plant"
REACHABLE_PLAN = "teacher on a plan within both turning radii"
DRIVERS = (EXPERT, TEACHER, ESTIMATED, PLANT_PLAN, REACHABLE_PLAN)
QUARTERS = 4  # bins of the suite's wheelbase-scale range in the table


def replanned(spec: EpisodeSpec, driver: str) -> tuple[EpisodeSpec, bool]:
    """The episode with the plan the driver uses, and whether the planner found it.

    ``PLANT_PLAN`` plans for the plant's vehicle; ``REACHABLE_PLAN`` does so only where the
    plant's wheelbase is the longer (its smallest turning radius the larger), so that the plan's
    curvature is within the reach of both the model and the plant; otherwise, and where the
    planning fails, the episode keeps its plan. The scene geometry and the start stay.
    """
    plant = spec.plant_vehicle
    longer = plant.wheelbase > spec.scene.vehicle.wheelbase
    if plant is spec.scene.vehicle or (driver == REACHABLE_PLAN and not longer):
        return spec, True
    plan = plan_parking(build_scene(plant, SceneParams.from_dict(spec.scene.to_dict())))
    return (replace(spec, plan=plan), True) if plan.feasible else (spec, False)


def drive(suite: str, driver: str, episodes: int) -> dict[str, Any]:
    """One episode per evaluation scene: success and collision counts, mean time (s), the
    parked episodes per quarter of the wheelbase-scale range, the scenes left unplanned."""
    env = ParkingVecEnv(RESIDUAL_ENV, episodes, {"suite": suite, "observe_curvature_gain": True})
    vehicle = env.scenes.batch.task.vehicle
    specs = [
        sample_episode(np.random.default_rng(eval_seed(i)), vehicle, suite) for i in range(episodes)
    ]
    scales = np.array([spec.disturbance.wheelbase_scale for spec in specs])
    unplanned = 0
    if driver in (PLANT_PLAN, REACHABLE_PLAN):
        options = []
        for spec in specs:
            spec, planned = replanned(spec, driver)
            options.append({"episode": spec})
            unplanned += not planned
        env.set_options(options)
    env.seed(eval_seed(0))
    env.reset()
    teacher = None if driver == EXPERT else PlantWheelbaseTeacher(env, driver == ESTIMATED)
    running = np.ones(episodes, dtype=bool)
    success, collision, time = np.zeros(episodes), np.zeros(episodes), np.zeros(episodes)
    try:
        while running.any():
            action = np.zeros((episodes, 2)) if teacher is None else teacher.actions()
            _, _, dones, infos = env.step(action)
            for i in np.flatnonzero(dones & running).tolist():
                success[i], collision[i] = infos[i]["success"], infos[i]["collision"]
                time[i] = infos[i]["time"]
                running[i] = False
    finally:
        env.close()
    low, high = get_suite(suite).disturbance.wheelbase_scale
    by_quarter = "—"
    if high > low:
        quarter = np.clip(((scales - low) / (high - low) * QUARTERS).astype(int), 0, QUARTERS - 1)
        by_quarter = ", ".join(
            f"{int(success[quarter == k].sum())}/{int((quarter == k).sum())}"
            for k in range(QUARTERS)
        )
    return {
        "success": int(success.sum()),
        "collision": int(collision.sum()),
        "time": float(time.mean()),
        "by_quarter": by_quarter,
        "unplanned": unplanned if driver in (PLANT_PLAN, REACHABLE_PLAN) else "—",
    }


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--suites", nargs="+", default=["disturbed", "standard"])
    parser.add_argument("--out", type=Path, default=Path("results/learned/residual_teacher.md"))
    args = parser.parse_args(argv)
    if args.episodes < 1:
        print(f"--episodes must be at least 1, got {args.episodes}", file=sys.stderr)
        return 2
    lines = [
        "# The residual's teacher driving alone (`scripts/residual_teacher.py`)",
        "",
        f"Vehicle `romeo-4r`; evaluation scenes `eval_seed(0)` … `eval_seed({args.episodes - 1})`,"
        " one episode each, the residual env with `observe_curvature_gain`. The expert is the"
        " residual env's own controller on the exact state (zero residual); the evaluation's"
        " `expert` agent reads the `float32` observation, so some episodes end a step apart.",
        "",
        "| suite | driver | success | collision | mean time (s) | parked by wheelbase quarter |"
        " no plan found |",
        "|---|---|---|---|---|---|---|",
    ]
    for suite in args.suites:
        for driver in DRIVERS:
            r = drive(suite, driver, args.episodes)
            lines.append(
                f"| `{suite}` | {driver} | {r['success']} / {args.episodes} | {r['collision']} "
                f"| {r['time']:.3f} | {r['by_quarter']} | {r['unplanned']} |"
            )
            print(lines[-1], file=sys.stderr)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
