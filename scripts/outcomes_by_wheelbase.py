"""Success and collisions of an evaluation's agents by the plant's wheelbase mismatch.

Reads an evaluation directory of ``park-bench evaluate`` (its ``metrics.csv`` and ``run.json``),
redraws each episode's spec from its seed (``sample_episode(default_rng(seed), vehicle,
suite)``, as the evaluation did) for the plant's ``wheelbase_scale`` (plant / planner
wheelbase), splits the suite's range of it into equal bins and writes, per agent and bin, the
success rate with its 95 % Wilson interval and the collision count: a Markdown table and a
figure (:mod:`agents.wheelbase_outcomes`). The table also counts the episodes whose expert
plan asks for more curvature than the plant can steer (``max |κ|`` of the planned path above
``tan φmax / l_plant``; the planner plans for the model's wheelbase ``l``), in each bin and
among each agent's failures.

    python scripts/outcomes_by_wheelbase.py [results/learned/residual_disturbed] [--bins 4] \\
        [--out results/learned/residual_by_wheelbase]
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from agents.evaluate import read_csv
from agents.wheelbase_outcomes import (
    bin_of,
    episode_plants,
    markdown,
    outcomes_by_bin,
    save_figure,
    wheelbase_edges,
)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "evaluation", nargs="?", type=Path, default=Path("results/learned/residual_disturbed")
    )
    parser.add_argument("--bins", type=int, default=4)
    parser.add_argument("--out", type=Path, default=Path("results/learned/residual_by_wheelbase"))
    args = parser.parse_args(argv)
    if args.bins < 1:
        print(f"--bins must be at least 1, got {args.bins}", file=sys.stderr)
        return 2
    try:
        run = json.loads((args.evaluation / "run.json").read_text())
        rows = read_csv(args.evaluation / "metrics.csv")
    except (OSError, ValueError) as e:
        print(f"cannot read the evaluation {str(args.evaluation)!r}: {e}", file=sys.stderr)
        return 2
    try:
        edges = wheelbase_edges(run["suite"], args.bins)
    except ValueError as e:  # a suite without a mismatch
        print(e, file=sys.stderr)
        return 2
    scales, beyond = episode_plants(run)
    bins = bin_of(scales, edges)
    table = outcomes_by_bin(rows, bins, args.bins)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".md").write_text(
        markdown(table, edges, args.evaluation, rows, bins, beyond)
    )
    save_figure(table, edges, args.out.with_suffix(".png"))
    print(
        f"wrote {args.out.with_suffix('.md')} and {args.out.with_suffix('.png')}", file=sys.stderr
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
