"""The RL baseline table: every row of a YAML spec scored on held-out scenes of its level.

    python scripts/baselines_table.py [--spec results/baselines/table.yaml] [--episodes 200]
        [--out results/baselines]

The spec, the scoring and the table's columns are :mod:`agents.baselines_table`'s: each row's
policies (seeds, pooled) or the expert drive one episode in each of the held-out scenes
eval_seed(0 … episodes − 1) of the row's level; a row's own ``episodes`` entry overrides
--episodes. Writes table.md and table.csv (``--append``: adds the rows to them).
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import yaml

from agents.baselines_table import header_lines, markdown_file, table_entry


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spec", type=Path, default=Path("results/baselines/table.yaml"))
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--out", type=Path, default=Path("results/baselines"))
    parser.add_argument(
        "--append", action="store_true", help="add the rows to an existing table.md/table.csv"
    )
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be at least 1, got {args.episodes}")
    if not args.spec.is_file():
        parser.error(f"--spec {args.spec} is not a file")
    rows = yaml.safe_load(args.spec.read_text())
    md = header_lines()
    out_rows = []
    for row in rows:
        csv_row, line = table_entry(row, args.episodes)
        out_rows.append(csv_row)
        md.append(line)
        print(line, flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    md_file, csv_file = args.out / "table.md", args.out / "table.csv"
    if args.append:
        md_file.write_text(md_file.read_text() + "\n".join(md[2:]) + "\n")
    else:
        md_file.write_text(markdown_file(md))
    with open(csv_file, "a" if args.append else "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(out_rows[0]))
        if not args.append:
            writer.writeheader()
        writer.writerows(out_rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
