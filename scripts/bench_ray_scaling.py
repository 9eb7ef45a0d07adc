"""Scaling of the evaluation and the sweep with workers: the local process pool against Ray
tasks, on 1 and 2 workers, on this machine.

* evaluation: ``evaluate(["expert"], "standard", N, backend, workers)`` (ROMEO-4R) at
  N = --episodes / 5 and --episodes, timed whole (episodes, logs, tables and the three
  figures; for Ray also the start and stop of a local Ray), in ``--repeats`` round-robin
  rounds so that load from other jobs spreads over the set-ups alike; best and median
  reported, and the cost per episode (the slope between the two N) apart from the fixed cost;
* sweep: two tiny PPO runs of ``configs/residual_ppo.yaml`` (the test's overrides,
  ``--sweep-steps`` env steps each) with ``--backend local`` and ``--backend ray`` on 1 and 2
  workers, once each;
* the start and stop of an empty local Ray alone.

    python scripts/bench_ray_scaling.py [--episodes 200] [--repeats 2] [--sweep-steps 8192]

Writes ``results/scaling/``: ``scaling.csv``, ``scaling.md`` (with the machine and its load
average) and ``scaling.png``.
"""

from __future__ import annotations

import argparse
import csv
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import matplotlib.pyplot as plt
import ray

from agents.evaluate import evaluate
from agents.sweep import sweep

OUT = Path("results/scaling")
SETUPS = (("local", 1), ("local", 2), ("ray", 1), ("ray", 2))
CONFIG = Path("configs/residual_ppo.yaml")
TINY = (
    "env_config.vehicle=car",
    "n_envs=4",
    "eval_freq=1024",
    "eval_episodes=4",
    "eval_envs=4",
    "hyperparams.n_steps=64",
    "hyperparams.batch_size=64",
    "hyperparams.n_epochs=1",
)


def ray_start_stop() -> float:
    start = time.monotonic()
    ray.init(num_cpus=2, include_dashboard=False)
    ray.shutdown()
    return time.monotonic() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--sweep-steps", type=int, default=8192)
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        sizes = (args.episodes // 5, args.episodes)
        times: dict[tuple[str, int, int], list[float]] = {}
        loads = []
        for _ in range(args.repeats):
            for backend, workers in SETUPS:
                for n in sizes:
                    loads.append(os.getloadavg()[0])
                    start = time.monotonic()
                    evaluate(
                        ["expert"],
                        episodes=n,
                        out_dir=Path(tmp) / f"{backend}{workers}_{n}",
                        workers=workers,
                        progress=False,
                        backend=backend,
                    )
                    times.setdefault((backend, workers, n), []).append(time.monotonic() - start)
        for backend, workers in SETUPS:
            small, large = (min(times[(backend, workers, n)]) for n in sizes)
            per_episode = (large - small) / (sizes[1] - sizes[0])
            rows.append(
                {
                    "job": f"evaluate {sizes[1]} expert episodes",
                    "backend": backend,
                    "workers": workers,
                    "best_s": round(large, 1),
                    "median_s": round(statistics.median(times[(backend, workers, sizes[1])]), 1),
                    "runs": args.repeats,
                    "fixed_s": round(small - per_episode * sizes[0], 1),
                    "per_item_s": round(per_episode, 3),
                }
            )
        overrides = (*TINY, f"total_timesteps={args.sweep_steps}")
        for backend, workers in SETUPS:
            loads.append(os.getloadavg()[0])
            start = time.monotonic()
            out = Path(tmp) / f"sweep_{backend}{workers}"
            if backend == "local" and workers == 2:
                continue  # the local sweep runs one after another
            result = sweep(CONFIG, [0, 1], (), overrides, out, backend, workers)
            assert not result.failures, result.failures
            elapsed = round(time.monotonic() - start, 1)
            rows.append(
                {
                    "job": f"sweep of 2 PPO runs x {args.sweep_steps} steps",
                    "backend": backend,
                    "workers": workers,
                    "best_s": elapsed,
                    "median_s": elapsed,
                    "runs": 1,
                    "fixed_s": None,
                    "per_item_s": None,
                }
            )
    startup = round(min(ray_start_stop() for _ in range(2)), 1)
    OUT.mkdir(parents=True, exist_ok=True)
    with (OUT / "scaling.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores"
    lines = [
        "# Scaling with workers: the local pool against Ray",
        "",
        f"Made by `python scripts/bench_ray_scaling.py --episodes {args.episodes} --repeats "
        f"{args.repeats} --sweep-steps {args.sweep_steps}`. Machine: {machine}, shared with "
        f"other jobs (1-minute load average {min(loads):.1f}–{max(loads):.1f} during the "
        "runs, on 2 cores: the numbers are upper bounds of what an idle machine needs). "
        f"Starting and stopping an empty local Ray alone: {startup} s.",
        "",
        "Evaluation: the whole call timed at "
        f"{sizes[0]} and {sizes[1]} episodes (best of the rounds); *per episode* is the slope "
        "between the two (the cost of one more episode once the workers run), *fixed* the "
        "intercept (starting the workers — process spawn and imports, or a local Ray — the "
        "tables and the figures).",
        "",
        "| job | backend | workers | best (s) | median (s) | runs | fixed (s) | per episode (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['job']} | {r['backend']} | {r['workers']} | {r['best_s']} | {r['median_s']} | "
        f"{r['runs']} | {'–' if r['fixed_s'] is None else r['fixed_s']} | "
        f"{'–' if r['per_item_s'] is None else r['per_item_s']} |"
        for r in rows
    ]
    (OUT / "scaling.md").write_text("\n".join(lines) + "\n")

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, job in zip(axes, dict.fromkeys(r["job"] for r in rows), strict=True):
        mine = [r for r in rows if r["job"] == job]
        labels = [f"{r['backend']}\n{r['workers']} worker(s)" for r in mine]
        ax.bar(labels, [r["best_s"] for r in mine], color="tab:blue")
        ax.set_title(job, fontsize=9)
        ax.set_ylabel("wall time (s, best)")
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{machine}, shared (load {min(loads):.1f}–{max(loads):.1f})", fontsize=9)
    fig.tight_layout()
    fig.savefig(OUT / "scaling.png", dpi=110)
    print((OUT / "scaling.md").read_text())


if __name__ == "__main__":
    main()
