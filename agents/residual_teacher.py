"""The residual env's teacher driving alone, against the expert, on the evaluation scenes.

Drives one episode in each of the first N evaluation scenes (``eval_seed(i)``, the scenes of
``park-bench evaluate``) of each suite, in the residual env, for every combination of

* a plan: the scene's own (the expert's, planned for the model's wheelbase); one planned for
  the plant's vehicle (privileged); one planned for the plant only where its wheelbase is the
  longer, so that the plan stays within both vehicles' turning radii (privileged); or one
  planned for the longest wheelbase of the suite's range in every scene (a margin: no
  knowledge of the scene's plant);
* a steering correction: none (the expert), :class:`agents.teachers.PlantWheelbaseTeacher` (the
  privileged teacher the shipped residual policy learns from: the tracker told the plant's
  wheelbase), or the same tracker with the odometry's wheelbase estimate (not privileged).

:func:`drive` gives the success and collision counts, the mean episode time and the parked
episodes per quarter of the suite's wheelbase-scale range of one combination; :func:`table_head`
and :func:`table_row` lay them out as Markdown.

The expert here is the residual env's own controller, on the env's exact state; the
evaluation's ``expert`` agent reads its state from the ``float32`` observation, so some of its
episodes end a step (0.1 s) apart from these.

The command is ``scripts/residual_teacher.py``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from agents.adaptive import plan_for_wheelbase
from agents.bc import episode_ends
from agents.teachers import PlantWheelbaseTeacher
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import EpisodeSpec, eval_seed, get_suite, sample_episode

RESIDUAL_ENV = "park_env/ParallelParkingResidual-v0"
# How the steering is corrected: not at all (the expert), by the privileged teacher, or by the
# same tracker with the odometry's wheelbase estimate.
EXPERT, TEACHER, ESTIMATED = "expert", "teacher (plant wheelbase)", "tracker, estimated wheelbase"
TRACKERS = (EXPERT, TEACHER, ESTIMATED)
# Which plan is driven: the scene's own (for the model), one for the plant (privileged), one for
# the plant only where its turning radius is the larger (privileged), or one for the longest
# wheelbase of the suite's range (a margin; no knowledge of the scene's plant).
OWN, PLANT, REACHABLE, MARGIN = (
    "own",
    "for the plant",
    "within both turning radii",
    "for the suite's longest wheelbase",
)
PLANS = (OWN, PLANT, REACHABLE, MARGIN)
QUARTERS = 4  # bins of the suite's wheelbase-scale range in the table


def replanned(spec: EpisodeSpec, plan: str, suite: str) -> tuple[EpisodeSpec, bool]:
    """The episode with the plan ``plan`` names, and whether the planner found it (where it
    does not, and where the plan would be the model's, the episode keeps its own plan). The
    scene geometry and the start stay."""
    model = spec.scene.vehicle.wheelbase
    wheelbase = spec.plant_vehicle.wheelbase  # m, the wheelbase to plan for
    if plan == MARGIN:
        wheelbase = model * get_suite(suite).disturbance.wheelbase_scale[1]
    if plan == OWN or wheelbase == model or (plan == REACHABLE and wheelbase < model):
        return spec, True
    found = plan_for_wheelbase(spec.scene, wheelbase)
    return (replace(spec, plan=found), True) if found.feasible else (spec, False)


def drive(suite: str, plan: str, tracker: str, episodes: int) -> dict[str, Any]:
    """One episode per evaluation scene: success and collision counts, mean time (s), the
    parked episodes per quarter of the wheelbase-scale range, the scenes left unplanned."""
    if episodes < 1:
        raise ValueError(f"episodes must be at least 1, got {episodes!r}")
    if plan not in PLANS:
        raise ValueError(f"plan must be one of {list(PLANS)}, got {plan!r}")
    if tracker not in TRACKERS:
        raise ValueError(f"tracker must be one of {list(TRACKERS)}, got {tracker!r}")
    env = ParkingVecEnv(RESIDUAL_ENV, episodes, {"suite": suite, "observe_curvature_gain": True})
    vehicle = env.scenes.batch.task.vehicle
    specs = [
        sample_episode(np.random.default_rng(eval_seed(i)), vehicle, suite) for i in range(episodes)
    ]
    scales = np.array([spec.disturbance.wheelbase_scale for spec in specs])
    options, unplanned = [], 0
    for spec in specs:
        spec, found = replanned(spec, plan, suite)
        options.append({"episode": spec})
        unplanned += not found
    env.set_options(options)
    teacher = None if tracker == EXPERT else PlantWheelbaseTeacher(env, tracker == ESTIMATED)
    try:
        ends = episode_ends(
            env,
            lambda obs: np.zeros((episodes, 2)) if teacher is None else teacher.actions(),
            eval_seed(0),
        )
    finally:
        env.close()
    success = np.array([bool(info["success"]) for info in ends])
    collision = np.array([bool(info["collision"]) for info in ends])
    time = np.array([info["time"] for info in ends])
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
        "unplanned": unplanned,
    }


def table_head(episodes: int) -> list[str]:
    """The table's title, what it holds, and its header, for ``episodes`` scenes per suite."""
    return [
        "# The residual's teacher driving alone (`scripts/residual_teacher.py`)",
        "",
        f"Vehicle `romeo-4r`; evaluation scenes `eval_seed(0)` … `eval_seed({episodes - 1})`,"
        " one episode each, the residual env with `observe_curvature_gain`. The expert is the"
        " residual env's own controller on the exact state (zero residual); the evaluation's"
        " `expert` agent reads the `float32` observation, so some episodes end a step apart.",
        "",
        "| suite | plan | steering | success | collision | mean time (s) |"
        " parked by wheelbase quarter | no plan found |",
        "|---|---|---|---|---|---|---|---|",
    ]


def table_row(suite: str, plan: str, tracker: str, result: dict[str, Any], episodes: int) -> str:
    """The table's row of one combination (``result``: :func:`drive`'s)."""
    r = result
    return (
        f"| `{suite}` | {plan} | {tracker} | {r['success']} / {episodes} "
        f"| {r['collision']} | {r['time']:.3f} | {r['by_quarter']} "
        f"| {r['unplanned']} |"
    )
