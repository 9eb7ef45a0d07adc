"""Scaling of the evaluation and the sweep with workers: the local process pool against Ray
tasks, on 1 and 2 workers, on this machine.

    python scripts/bench_ray_scaling.py [--episodes 200] [--repeats 2] [--sweep-steps 8192]

Times the evaluation at ``--episodes`` / 5 and ``--episodes`` episodes in ``--repeats``
round-robin rounds and a sweep of two tiny PPO runs per set-up, and the start of an empty
local Ray (:mod:`agents.scaling_bench`); writes ``results/scaling/``: ``scaling.csv``,
``scaling.md`` (with the machine and its load average) and ``scaling.png``.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from agents.scaling_bench import (
    SETUPS,
    BenchSettings,
    evaluation_rows,
    ray_start_stop,
    report,
    time_evaluations,
    time_sweeps,
    write_outputs,
)

OUT = Path("results/scaling")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--sweep-steps", type=int, default=8192)
    args = parser.parse_args(argv)
    if args.episodes < 10:
        parser.error(f"--episodes must be at least 10 (two sizes, N/5 and N), got {args.episodes}")
    if args.repeats < 1 or args.sweep_steps < 1:
        parser.error(
            f"--repeats and --sweep-steps must be >= 1, got {args.repeats}, {args.sweep_steps}"
        )
    settings = BenchSettings(args.episodes, args.repeats, args.sweep_steps)
    sizes = settings.sizes
    loads: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        times = time_evaluations(sizes, args.repeats, Path(tmp), SETUPS, loads)
        rows = evaluation_rows(times, sizes, SETUPS)
        rows += time_sweeps(args.sweep_steps, Path(tmp), SETUPS, loads)
    startup = round(min(ray_start_stop() for _ in range(2)), 1)
    text = report(rows, settings, loads, startup)
    write_outputs(OUT, rows, text, loads)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
