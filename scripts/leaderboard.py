"""Every agent on every randomised suite: one table of the headline metrics.

Runs ``park-bench evaluate`` (:func:`agents.evaluate.evaluate`) for each suite with the same
agents (default: the main command's — the expert, the stop-and-steer baseline and every policy
under ``results/policies/`` — the adaptive expert, :mod:`agents.adaptive`, and the closed-loop
expert, :mod:`agents.replan`), each evaluation
in ``<out>/<suite>/`` (its summary, CSV, figures and run record; the trajectory logs are not
kept in git), and writes ``<out>/leaderboard.md``: per agent and suite the success rate [95 %
Wilson interval], the collisions and the mean episode time [95 % t interval].

    python scripts/leaderboard.py [--suites standard tight disturbed tight_disturbed narrow] \\
        [--episodes 50] [--agents expert,discontinuous,...] [--out results/suites] [--reuse]

``--reuse`` writes the table from evaluations already run (``park-bench evaluate --out
<out>/<suite>``, e.g. one suite per process) instead of running them.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agents.evaluate import (
    DEFAULT_AGENTS,
    default_agent_specs,
    evaluate,
    parse_agent_list,
    read_csv,
)
from agents.report import t_interval, wilson_interval

DEFAULT_SUITES = ("standard", "tight", "disturbed", "tight_disturbed", "narrow")


def cells(rows: Sequence[dict[str, Any]], agent: str) -> str:
    mine = [r for r in rows if r["agent"] == agent]
    parked = sum(r["success"] for r in mine)
    success = wilson_interval(parked, len(mine)).cell(2)
    time = t_interval([r["time"] for r in mine]).cell(1)
    return f"{success} ({parked}/{len(mine)}) | {sum(r['collision'] for r in mine)} | {time}"


def leaderboard(
    results: dict[str, list[dict[str, Any]]], agents: Sequence[str], episodes: int, vehicle: str
) -> str:
    suites = list(results)
    lines = [
        "# Leaderboard: every agent on every suite (`scripts/leaderboard.py`)",
        "",
        f"Vehicle `{vehicle}`, evaluation episodes 0–{episodes - 1} of each suite (`eval_seed(i)`, "
        "the same scenes for every agent). Per suite: success rate [95 % Wilson interval] "
        "(parked / episodes), collisions, mean episode time in s [95 % t interval]; the full "
        "tables are in `<suite>/summary.md`.",
        "",
        "| agent | " + " | ".join(f"`{s}` success | coll. | time (s)" for s in suites) + " |",
        "|---|" + "---|---:|---|" * len(suites),
    ]
    for agent in agents:
        lines.append(f"| {agent} | " + " | ".join(cells(results[s], agent) for s in suites) + " |")
    return "\n".join(lines) + "\n"


def reused_rows(folder: Path, suite: str, episodes: int, vehicle: str) -> list[dict[str, Any]]:
    """The CSV rows of an evaluation already in ``folder``; ``ValueError`` unless its run
    record is of ``suite``, ``vehicle`` and episodes 0 … ``episodes`` − 1."""
    try:
        run = json.loads((folder / "run.json").read_text())
        rows = read_csv(folder / "metrics.csv")
    except (OSError, ValueError) as e:
        raise ValueError(f"no evaluation to reuse in {str(folder)!r}: {e}") from None
    found = (run.get("suite"), run.get("vehicle"), run.get("episodes"), run.get("seed"))
    if found != (suite, vehicle, episodes, 0):
        raise ValueError(
            f"{str(folder)!r} holds suite, vehicle, episodes, seed {found}, not "
            f"{(suite, vehicle, episodes, 0)}"
        )
    return rows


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
        if args.agents is None:  # the main command's agents, the adaptive and closed-loop experts
            specs = default_agent_specs()
            specs[len(DEFAULT_AGENTS) : len(DEFAULT_AGENTS)] = ["adaptive", "replan"]
        else:
            specs = parse_agent_list(args.agents)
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
