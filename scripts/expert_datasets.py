"""The shipped Minari datasets' recipe: 300 episodes of the expert and 300 of the noisy expert
(action noise std 0.1, clipped to [-1, 1]) in the free env, and 300 of the expert in the
tracking env, on the ``standard`` suite (ROMEO-4R, training scenes), written to ``datasets/``
(not committed) and summarised in ``results/datasets/summary.md`` and ``summary.json``
(committed).

    python scripts/expert_datasets.py [--episodes 300] [--out datasets]

Load one with ``MINARI_DATASETS_PATH=datasets`` and
``minari.load_dataset("park_env/standard/expert-v0")``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from agents.dataset import DatasetSpec, write_dataset

DATASETS = (("free", 0.0), ("free", 0.1), ("tracking", 0.0))  # (task, action noise std)
SUMMARY = Path("results/datasets")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--out", type=Path, default=Path("datasets"))
    args = parser.parse_args()
    rows = []
    for task, noise in DATASETS:
        start = time.monotonic()
        spec = DatasetSpec(episodes=args.episodes, noise=noise, task=task)
        _, facts = write_dataset(spec, args.out)
        files = list((args.out / facts["dataset_id"]).rglob("*"))
        facts["size_mb"] = round(sum(f.stat().st_size for f in files if f.is_file()) / 1e6, 1)
        facts["wall_time_s"] = round(time.monotonic() - start)
        rows.append(facts)
        print(f"{facts['dataset_id']}: {facts['episodes']} episodes in {facts['wall_time_s']} s")
    SUMMARY.mkdir(parents=True, exist_ok=True)
    (SUMMARY / "summary.json").write_text(json.dumps(rows, indent=1) + "\n")
    lines = [
        "# Minari datasets of the expert",
        "",
        "Made by `python scripts/expert_datasets.py` (each dataset is "
        "`park-bench dataset --agent expert --suite standard --episodes "
        f"{args.episodes} --out datasets [--noise 0.1] [--task tracking]`); the datasets "
        "themselves are not committed. Env `park_env/ParallelParking-v0` (`tracking-`: "
        "`park_env/ParallelParkingTrack-v0`), ROMEO-4R, suite `standard`; episode i "
        "is `reset(seed=train_seed(i))`, a training scene. Time on a 2-core machine shared "
        "with other jobs.",
        "",
        "| dataset id | noise std | episodes | steps | success | collision | return mean "
        "[min, max] | size (MB) | time (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| `{r['dataset_id']}` | {r['noise_std']} | {r['episodes']} | {r['steps']} | "
            f"{r['success_share']:.3f} | {r['collision_share']:.3f} | {r['return_mean']:.2f} "
            f"[{r['return_min']:.2f}, {r['return_max']:.2f}] | {r['size_mb']} | "
            f"{r['wall_time_s']} |"
        )
    (SUMMARY / "summary.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
