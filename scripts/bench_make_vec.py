"""gym.make_vec's batched vector env beside gymnasium's SyncVectorEnv of single envs.

    python scripts/bench_make_vec.py [--sizes 8 64] [--calls 300] [--repeats 5]

Times both for each N in ``--sizes`` (:mod:`agents.vector_bench.make_vec`) and writes
``results/vector/make_vec.csv`` (every round) and the section between the ``make_vec`` markers
of ``results/vector/bench.md``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from agents.vector_bench.make_vec import time_make_vec, write_outputs


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ids", nargs="+", default=["park_env/ParallelParking-v0"])
    p.add_argument("--sizes", type=int, nargs="+", default=[8, 64])
    p.add_argument("--calls", type=int, default=300)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=Path("results/vector"))
    args = p.parse_args(argv)
    for name in ("sizes", "calls", "repeats"):
        value = getattr(args, name)
        if min(value if isinstance(value, list) else [value]) < 1:
            p.error(f"--{name} must be at least 1, got {value}")
    rows = time_make_vec(args.ids, args.sizes, args.calls, args.repeats, args.seed)
    for row in rows:
        for t in (row.batched, row.sync):
            print(f"{row.env_id} N={row.num_envs} {t.name}: best {t.best:,.0f} env steps/s")
    write_outputs(args.out, rows, args.calls, args.repeats)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
