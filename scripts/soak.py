"""Soak and fuzz every env id (park_env.envs.soak) and write results/reliability/soak.md.

python scripts/soak.py --steps 400000 --seed 0
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
from pathlib import Path

from park_env.envs.soak import report, soak

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400_000, help="env steps in all")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps-per-run", type=int, default=1500, help="steps per config")
    parser.add_argument("--machine", default=None, help="how to describe the machine and load")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "reliability" / "soak.md")
    args = parser.parse_args()
    if args.steps < 1 or args.steps_per_run < 1:
        parser.error(
            f"--steps and --steps-per-run must be >= 1, got {args.steps}, {args.steps_per_run}"
        )
    counts = soak(args.steps, args.seed, args.steps_per_run)
    machine = (
        args.machine
        or f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    )
    command = f"python scripts/soak.py --steps {args.steps} --seed {args.seed}"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(report(counts, command, machine))
    print(
        f"{counts.steps:,} steps, {counts.episodes:,} episodes, {counts.scenes:,} scenes, "
        f"{sum(counts.violations.values())} violations; wrote {args.out}"
    )
    sys.exit(1 if counts.violations else 0)


if __name__ == "__main__":
    main()
