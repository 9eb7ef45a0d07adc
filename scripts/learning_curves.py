"""Learning curves of free parking with and without expert reference shaping.

Reads the run records of the shaping configs (``shaping_{on,off}_ppo`` and their curriculum
variants, one per seed) under ``--runs`` and draws against env steps the validation success
rate, the curriculum's hardest training start and the validation mean return, the mean over
seeds with the range shaded (:mod:`agents.shaping_curves`). Writes the figure and a CSV of
every evaluation.

    python scripts/learning_curves.py [--runs results/learned/shaping]
                                      [--out results/learned/shaping_curves]
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections.abc import Sequence
from pathlib import Path

from agents.shaping_curves import CSV_COLUMNS, csv_rows, read_runs, save_figure


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=Path, default=Path("results/learned/shaping"))
    parser.add_argument("--out", type=Path, default=Path("results/learned/shaping_curves"))
    args = parser.parse_args(argv)
    try:
        runs = read_runs(args.runs)
    except ValueError as e:
        print(f"learning_curves: error: {e}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(runs, args.out.with_suffix(".png"))
    with args.out.with_suffix(".csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(CSV_COLUMNS), lineterminator="\n")
        writer.writeheader()
        writer.writerows(csv_rows(runs))
    print(f"wrote {args.out.with_suffix('.png')} and {args.out.with_suffix('.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
