"""Feasibility and outcome of the planner over slot length and street width, per preset.

Runs :mod:`park_env.analysis.planner_sweep` for every preset over slot lengths 1.1–2.5 vehicle
lengths (step ``--step`` L) and the street gaps ``--street-gaps`` (× W, default 0.2, 0.5 and
1.0), both β-spline constructions each, with the one-shot limits and the kerb/rear gap study,
and writes ``sweep.csv``, ``sweep_gaps.csv``, ``sweep.md``, ``findings.md``
(:mod:`park_env.analysis.planner_sweep_report`) and ``sweep.png`` to ``--out``.
Deterministic; run from the repository root: ``python scripts/planner_sweep.py``.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from collections import Counter
from pathlib import Path
from typing import Any

from park_env.analysis.planner_sweep import (
    PRESETS,
    SELECTORS,
    STREET_GAPS,
    gap_study,
    limits_for,
    slot_factors,
    sweep_street,
)
from park_env.analysis.planner_sweep_report import csv_rows, markdown_files
from park_env.core.vehicle import vehicle_preset
from park_env.viz.plotting import save_sweep_figure


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/planner"))
    parser.add_argument("--step", type=float, default=0.02, help="slot step (vehicle lengths)")
    parser.add_argument(
        "--street-gaps",
        type=float,
        nargs="+",
        default=list(STREET_GAPS),
        metavar="W",
        help="gaps between the ego's street side and the far side (vehicle widths)",
    )
    args = parser.parse_args(argv)
    if not (args.step > 0 and math.isfinite(args.step)):
        parser.error(f"--step must be a positive number, got {args.step!r}")
    if not all(g > 0 and math.isfinite(g) for g in args.street_gaps):
        parser.error(f"--street-gaps must be positive numbers, got {args.street_gaps!r}")
    args.out.mkdir(parents=True, exist_ok=True)
    factors = slot_factors(args.step)
    command = "python scripts/planner_sweep.py" + (
        f" --step {args.step:g}" if args.step != 0.02 else ""
    )
    if list(args.street_gaps) != list(STREET_GAPS):
        command += " --street-gaps " + " ".join(f"{g:g}" for g in args.street_gaps)
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    limits: list[dict[str, Any]] = []
    gap_rows: list[dict[str, Any]] = []
    for name in PRESETS:
        vehicle = vehicle_preset(name)
        for gap in args.street_gaps:
            mine = sweep_street(vehicle, gap, factors)
            rows += mine
            limits.append(limits_for(vehicle, gap, mine))
            tally = Counter(r["outcome"] for r in mine if r["planner"] == SELECTORS[0])
            print(f"{name} street gap {gap:g} W: {dict(tally)} ({time.perf_counter() - t0:.0f} s)")
        gap_rows += gap_study(vehicle)
    write_csv(args.out / "sweep.csv", csv_rows(rows))
    write_csv(args.out / "sweep_gaps.csv", gap_rows)
    for name, text in markdown_files(rows, limits, gap_rows, command).items():
        (args.out / name).write_text(text)
    save_sweep_figure(rows, limits, args.out / "sweep.png")
    secs = time.perf_counter() - t0
    print(
        f"wrote sweep.csv, sweep_gaps.csv, sweep.md, sweep.png, findings.md to {args.out} "
        f"in {secs:.0f} s"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
