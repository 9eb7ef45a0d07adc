"""Every agent on every randomised suite: one table of the headline metrics.

Runs ``park-bench evaluate`` (:func:`agents.evaluate.evaluate`) for each suite with the same
agents (default: the main command's — the expert, the stop-and-steer baseline and every policy
under ``results/policies/`` — the adaptive expert, :mod:`agents.adaptive`, and the closed-loop
expert, :mod:`agents.replan`), each evaluation
in ``<out>/<suite>/`` (its summary, CSV, figures and run record; the trajectory logs are not
kept in git), and writes ``<out>/leaderboard.md`` (:mod:`agents.leaderboard`): per agent and
suite the success rate [95 % Wilson interval], the collisions and the mean episode time [95 % t
interval].

    python scripts/leaderboard.py [--suites standard tight disturbed tight_disturbed narrow] \\
        [--episodes 50] [--agents expert,discontinuous,...] [--out results/suites] [--reuse]

``--reuse`` writes the table from evaluations already run (``park-bench evaluate --out
<out>/<suite>``, e.g. one suite per process) instead of running them.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from agents.evaluate import evaluate
from agents.leaderboard import DEFAULT_SUITES, leaderboard, leaderboard_agents, reused_rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--suites", nargs="+", default=list(DEFAULT_SUITES))
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--agents", default=None, help="comma-separated, as for evaluate")
    parser.add_argument("--vehicle", default="romeo-4r")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--out", type=Path, default=Path("results/suites"))
    parser.add_argument(
        "--reuse",
        action="store_true",
        help="build the table from the evaluations already in <out>/<suite>/ (metrics.csv, "
        "run.json; written by park-bench evaluate --out <out>/<suite>) instead of running them",
    )
    args = parser.parse_args(argv)
    try:
        specs = leaderboard_agents(args.agents)
        results, names = {}, []
        for suite in args.suites:
            if args.reuse:
                rows = reused_rows(args.out / suite, suite, args.episodes, args.vehicle)
            else:
                rows = evaluate(
                    specs,
                    suite,
                    args.episodes,
                    0,
                    args.out / suite,
                    args.vehicle,
                    args.workers,
                    False,
                ).rows
            results[suite] = rows
            names = list(dict.fromkeys(r["agent"] for r in rows))
            print(f"{'read' if args.reuse else 'evaluated'} {suite}", file=sys.stderr)
    except ValueError as e:  # a bad agent, suite, vehicle or count: named by the error
        print(e, file=sys.stderr)
        return 2
    out = args.out / "leaderboard.md"
    out.write_text(leaderboard(results, names, args.episodes, args.vehicle))
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
