"""Timing of one plan: median over sampled scenes, split into design, spline and exact check.

    python scripts/bench_planner.py [--scenes 200] [--repeats 3] [--out results/planner]

Writes :func:`park_env.analysis.planner_timing.report` (scenes of the ``standard`` suite's
distribution, each planned ``--repeats`` times per planner configuration, the fastest kept) to
``timing.md`` in ``--out``. Run from the repository root.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from park_env.analysis.planner_timing import report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/planner"))
    parser.add_argument("--scenes", type=int, default=200, help="scenes per preset")
    parser.add_argument("--repeats", type=int, default=3, help="runs per scene (fastest kept)")
    args = parser.parse_args(argv)
    if args.scenes < 1 or args.repeats < 1:
        parser.error(f"--scenes and --repeats must be >= 1, got {args.scenes}, {args.repeats}")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "timing.md").write_text(report(args.scenes, args.repeats))
    print(f"wrote {args.out / 'timing.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
