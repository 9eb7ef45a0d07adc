"""Steering at a stop: what the default reward and the excess-curvature-rate term say about
holding still while steering against creeping while steering.

    python scripts/reward_stop_steer.py [--out results/baselines/reward_stop_steer.md]

Drives the two manoeuvres of :mod:`agents.stop_steer_reward` (from the start pose of held-out
scene eval_seed(0) of the free env: a lock-to-lock sweep at rest, *stopped*, or creeping in
reverse, *creep*, then reversing towards the slot) under the default reward and with
``reward.excess_curvature_rate`` = 1, writes their returns and metrics to ``--out`` and prints
the file.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.stop_steer_reward import manoeuvres, markdown


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("results/baselines/reward_stop_steer.md"))
    args = parser.parse_args(argv)
    text = markdown(manoeuvres())
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(args.out.read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
