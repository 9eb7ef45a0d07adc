"""Multi-move plans below the one-shot limit and re-plans from off-line starts, per preset.

Runs :func:`park_env.analysis.multi_move_bench.run_bench` (every preset, slot lengths from
1.15 L to its two-arc one-shot limit on three streets, ``--repeats`` plannings per scene; the
smallest slot with a plan; re-plans of a 1.4 L slot from starts off the driving line) and
writes ``multi_move.md`` (:mod:`park_env.analysis.multi_move_bench_report`), ``multi_move.csv``
and, in the style of the seed's Fig. 13, ``multi_move_<preset>.png`` (the plan of the target
slot, 1.15 L, or of the smallest slot where 1.15 L has none) and ``multi_move_replan.png`` to
``--out``. Run from the repository root: ``python scripts/bench_multi_move.py``.
"""

from __future__ import annotations

import argparse
import csv
import os
from pathlib import Path

from park_env.analysis.multi_move_bench import run_bench
from park_env.analysis.multi_move_bench_report import markdown
from park_env.viz.plotting import save_multi_move_figure


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/planner", type=Path)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    if args.repeats < 1:
        ap.error(f"--repeats must be at least 1, got {args.repeats}")
    args.out.mkdir(parents=True, exist_ok=True)
    load0 = os.getloadavg()
    bench = run_bench(args.repeats)
    load1 = os.getloadavg()
    for name, plan in bench.figure_plans.items():
        save_multi_move_figure(plan, args.out / f"multi_move_{name.replace('-', '')}.png")
    if bench.replan_figure is not None:
        save_multi_move_figure(bench.replan_figure, args.out / "multi_move_replan.png")
    rows = bench.csv_rows()
    with open(args.out / "multi_move.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    text = markdown(
        bench.rows, bench.replans, bench.limits, (load0, load1), args.repeats, bench.figure_slots
    )
    (args.out / "multi_move.md").write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
