"""The seed's reported ROMEO cases against our planner and expert, on scenes searched to match.

For each of the seed's cases (:data:`agents.paper_check.CASES`: Fig. 17(b), 19(a), 19(b)),
searches a scene where the section 3.8 algorithm reaches the reported outcome with the reported
numbers and drives the expert and the discontinuous baseline there
(:func:`agents.paper_check.check_case`), and writes ``paper_check.md``
(:mod:`agents.paper_check_report`) and ``paper_check.png`` (:mod:`agents.paper_check_figure`)
to ``--out``.

Run from the repository root: ``python scripts/paper_check.py [--out results]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.paper_check import CASES, check_case
from agents.paper_check_figure import save_figure
from agents.paper_check_report import report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    results = []
    for case in CASES:
        checked = check_case(case)
        results.append(checked)
        print(f"{case.name}: {checked.found.point}, error {checked.found.error:.4f}")
    (args.out / "paper_check.md").write_text(report(results))
    save_figure(results, args.out / "paper_check.png")


if __name__ == "__main__":
    main()
