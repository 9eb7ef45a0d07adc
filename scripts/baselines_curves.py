"""Learning curves of the RL baselines: validation success against env steps and against wall
time, one figure per task, every run record given (one line per run; with --chain each run
continues the previous one and is drawn after it, with --chain-length K so within each K
consecutive records).

    python scripts/baselines_curves.py --task tracking RECORD.run.json ... \
        [--out results/baselines/curves_tracking.png]

Also writes the points as CSV beside the figure.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.curves import check_chain_length, save_curves


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--task", required=True)
    parser.add_argument("records", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument(
        "--chain",
        action="store_true",
        help="each record continues the previous one (init_policy): offset its steps and time",
    )
    parser.add_argument(
        "--chain-length",
        type=int,
        default=0,
        help="K: each K consecutive records form one chain (e.g. 2 stages of each seed)",
    )
    args = parser.parse_args()
    try:
        check_chain_length(len(args.records), args.chain_length)
    except ValueError as e:
        parser.error(f"--chain-length: {e}")
    out = args.out or Path(f"results/baselines/curves_{args.task}.png")
    title = f"{args.task}: validation success (64 validation scenes, deterministic policy)"
    save_curves(args.records, out, title, chain=args.chain, chain_length=args.chain_length)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
