"""The residual env's teacher driving alone, against the expert, on the evaluation scenes.

Drives one episode in each of the first N evaluation scenes (``eval_seed(i)``, the scenes of
``park-bench evaluate``) of each suite with three residuals on top of the expert: zero (the
expert), :class:`agents.bc.PlantWheelbaseTeacher` (the privileged teacher that the shipped
residual policy learns from: the tracker told the plant's wheelbase), and the same with the
odometry's wheelbase estimate (an adaptive tracker without privileged information). Writes a
Markdown table of the success and collision counts and the mean episode time.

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
from pathlib import Path

import numpy as np

from agents.bc import PlantWheelbaseTeacher
from park_env.envs.vector import ParkingVecEnv
from park_env.suites import eval_seed

RESIDUAL_ENV = "park_env/ParallelParkingResidual-v0"
DRIVERS = ("expert", "teacher (plant wheelbase)", "tracker with the estimated wheelbase")


def drive(suite: str, driver: str, episodes: int) -> dict[str, float]:
    """One episode per evaluation scene; success and collision counts, mean time (s)."""
    env = ParkingVecEnv(RESIDUAL_ENV, episodes, {"suite": suite, "observe_curvature_gain": True})
    env.seed(eval_seed(0))
    env.reset()
    teacher = None if driver == DRIVERS[0] else PlantWheelbaseTeacher(env, driver == DRIVERS[2])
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
    return {"success": success.sum(), "collision": collision.sum(), "time": time.mean()}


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
        "| suite | driver | success | collision | mean time (s) |",
        "|---|---|---|---|---|",
    ]
    for suite in args.suites:
        for driver in DRIVERS:
            r = drive(suite, driver, args.episodes)
            lines.append(
                f"| `{suite}` | {driver} | {int(r['success'])} / {args.episodes} "
                f"| {int(r['collision'])} | {r['time']:.3f} |"
            )
            print(lines[-1], file=sys.stderr)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
