"""Why the full task is hard, measured per rung of the difficulty ladder (park_env.task.ladder).

    python scripts/ladder_difficulty.py [--episodes 64] [--out results/baselines/difficulty.md]

Writes :func:`agents.ladder_difficulty.markdown`'s report (per level the horizon, the expert's
episodes from the level's start and a random policy's success; the numbers behind the tolerance
and the steering-rate action; held-out scenes eval_seed(0 ...)) to ``--out`` and prints it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.ladder_difficulty import markdown


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=64)
    parser.add_argument("--out", type=Path, default=Path("results/baselines/difficulty.md"))
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be at least 1, got {args.episodes}")
    text = markdown(args.episodes)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(args.out.read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
