"""The residual env's teacher driving alone, against the expert, on the evaluation scenes.

Drives one episode in each of the first N evaluation scenes of each suite in the residual env
for every combination of plan and steering correction that :mod:`agents.residual_teacher`
describes.

Writes a Markdown table of the success and collision counts, the mean episode time and the
parked episodes per quarter of the suite's wheelbase-scale range (:mod:`agents.residual_teacher`).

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

from agents.residual_teacher import PLANS, TRACKERS, drive, table_head, table_row


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--suites", nargs="+", default=["disturbed", "standard"])
    parser.add_argument("--out", type=Path, default=Path("results/learned/residual_teacher.md"))
    args = parser.parse_args(argv)
    if args.episodes < 1:
        print(f"--episodes must be at least 1, got {args.episodes}", file=sys.stderr)
        return 2
    lines = table_head(args.episodes)
    for suite in args.suites:
        for plan in PLANS:
            for tracker in TRACKERS:
                r = drive(suite, plan, tracker, args.episodes)
                lines.append(table_row(suite, plan, tracker, r, args.episodes))
                print(lines[-1], file=sys.stderr)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
