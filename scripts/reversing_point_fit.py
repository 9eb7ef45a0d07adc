"""How well the free env's observation determines where the expert's manoeuvre reverses.

    python scripts/reversing_point_fit.py [--scenes 6000] [--out results/baselines/…]

Writes :func:`agents.reversing_point_fit.markdown`'s report (a network fitted to the reversing
point from the six scene entries, and from those and the parked cars' size; errors on scenes it
was not fitted to) to ``--out`` and prints it. About 2–3.5 min on this 2-core machine under
load 2–3.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.reversing_point_fit import markdown


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scenes", type=int, default=6000)
    parser.add_argument("--vehicle", default="romeo-4r")
    parser.add_argument("--out", type=Path, default=Path("results/baselines/reversing_point.md"))
    args = parser.parse_args(argv)
    if args.scenes < 12:
        parser.error(f"--scenes must be at least 12, got {args.scenes}")
    text = markdown(args.vehicle, "standard", args.scenes)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
