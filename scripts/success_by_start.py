"""Success of trained policies by where the episode starts along the expert's path.

For each policy (an SB3 zip with its sidecar) and each start share f, drives one episode in
each of N validation scenes (``validation_seed(i)``) starting stopped on the expert's path with
the share f of it driven (the env's ``start_share = (f, f)``; f = 0 is the scene's start pose,
the benchmark's task), deterministically, and writes a Markdown table and a CSV of the success
and collision rates (:mod:`agents.success_by_start`).

    python scripts/success_by_start.py results/learned/shaping/*curriculum*_seed?/final_model.zip \\
        [--shares 0.9 0.7 0.5 0.3 0.0] [--episodes 32] [--out results/learned/shaping_by_start]
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections.abc import Sequence
from pathlib import Path

from agents.success_by_start import COLUMNS, markdown, report, success_by_start


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("policies", nargs="+", type=Path)
    parser.add_argument("--shares", nargs="+", type=float, default=[0.9, 0.7, 0.5, 0.3, 0.0])
    parser.add_argument("--episodes", type=int, default=32)
    parser.add_argument("--out", type=Path, default=Path("results/learned/shaping_by_start"))
    args = parser.parse_args(argv)
    try:
        if args.episodes < 1:
            raise ValueError(f"--episodes must be at least 1, got {args.episodes}")
        rows = [r for p in args.policies for r in success_by_start(p, args.shares, args.episodes)]
    except (ValueError, OSError, KeyError) as e:
        print(f"success_by_start: error: {e}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.with_suffix(".csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(COLUMNS), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    args.out.with_suffix(".md").write_text(report(rows, args.shares, args.episodes))
    print(markdown(rows, args.shares), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
