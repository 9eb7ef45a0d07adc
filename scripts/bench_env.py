"""Env steps per second: highway-env's ``parking-v0`` next to each park_env single env.

Runs :mod:`agents.env_bench` (one process, one env at a time, seeded random actions; every env
simulates 0.1 s per step; ``--rounds`` round-robin rounds of ``--seconds / --rounds`` seconds
each after a warm-up, the median round reported, resets timed separately) and writes the report
``bench.md`` to ``--out`` (and prints it). ``--frames`` also saves a rendered frame of the free
env and the tracking env at 80 % of an expert episode (:mod:`agents.env_bench_frames`) to
``frame_free.png`` and ``frame_track.png``.

Run from the repository root: ``python scripts/bench_env.py`` (writes ``results/env/bench.md``).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from agents.env_bench import benches, measure, report
from agents.env_bench_frames import save_frames


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/env"))
    parser.add_argument("--seconds", type=float, default=4.0, help="stepping time per env")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--frames", action="store_true", help="also save mid-episode frames")
    args = parser.parse_args(argv)
    if not (args.seconds > 0 and math.isfinite(args.seconds)):
        parser.error(f"--seconds must be a positive number, got {args.seconds!r}")
    if args.rounds < 1:
        parser.error(f"--rounds must be at least 1, got {args.rounds}")
    args.out.mkdir(parents=True, exist_ok=True)
    items = benches()
    measure(items, args.seconds, args.rounds)
    text = report(items, args.seconds, args.rounds)
    (args.out / "bench.md").write_text(text)
    print(text)
    if args.frames:
        for path in save_frames(args.out):
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
