"""Scaling of the evaluation and the sweep with workers: the local process pool against Ray
tasks, on 1 and 2 workers, on this machine.

* evaluation (:func:`time_evaluations`): ``evaluate(["expert"], "standard", N, backend,
  workers)`` (ROMEO-4R) at two episode counts, timed whole (episodes, logs, tables and the
  three figures; for Ray also the start and stop of a local Ray), in round-robin rounds so that
  load from other jobs spreads over the set-ups alike; :func:`evaluation_rows` reports the best
  and median and the cost per episode (the slope between the two counts) apart from the fixed
  cost;
* sweep (:func:`time_sweeps`): two tiny PPO runs of ``configs/residual_ppo.yaml`` with each
  backend and worker count, once each;
* :func:`ray_start_stop`: the start and stop of an empty local Ray alone.

:func:`write_outputs` writes ``scaling.csv``, ``scaling.md`` (with the machine and its load
average) and ``scaling.png``; the command is ``scripts/bench_ray_scaling.py``.
"""

from __future__ import annotations

import csv
import os
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from agents.evaluate import evaluate
from agents.sweep import sweep
from park_env.analysis.text import processor_name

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
Setup = tuple[str, int]  # backend, workers


@dataclass(frozen=True)
class BenchSettings:
    """The command's options, as the report states them."""

    episodes: int
    repeats: int
    sweep_steps: int

    @property
    def sizes(self) -> tuple[int, int]:
        """The two episode counts the evaluation is timed at: ``episodes`` / 5 and ``episodes``."""
        return (self.episodes // 5, self.episodes)


def ray_start_stop() -> float:
    """Seconds to start and stop an empty local Ray."""
    import ray

    start = time.monotonic()
    ray.init(num_cpus=2, include_dashboard=False)
    ray.shutdown()
    return time.monotonic() - start


def time_evaluations(
    sizes: tuple[int, int], repeats: int, tmp: Path, setups: Sequence[Setup], loads: list[float]
) -> dict[tuple[str, int, int], list[float]]:
    """Seconds of each whole evaluation call per (backend, workers, episodes), ``repeats``
    round-robin rounds; the load average before each call is appended to ``loads``."""
    times: dict[tuple[str, int, int], list[float]] = {}
    for _ in range(repeats):
        for backend, workers in setups:
            for n in sizes:
                loads.append(os.getloadavg()[0])
                start = time.monotonic()
                evaluate(
                    ["expert"],
                    episodes=n,
                    out_dir=tmp / f"{backend}{workers}_{n}",
                    workers=workers,
                    progress=False,
                    backend=backend,
                )
                times.setdefault((backend, workers, n), []).append(time.monotonic() - start)
    return times


def evaluation_rows(
    times: dict[tuple[str, int, int], list[float]],
    sizes: tuple[int, int],
    setups: Sequence[Setup],
) -> list[dict[str, Any]]:
    """Per set-up: the best and median time of the larger evaluation, and the fixed cost and
    the cost per episode from the two sizes' best times (intercept and slope)."""
    rows = []
    for backend, workers in setups:
        small, large = (min(times[(backend, workers, n)]) for n in sizes)
        per_episode = (large - small) / (sizes[1] - sizes[0])
        rows.append(
            {
                "job": f"evaluate {sizes[1]} expert episodes",
                "backend": backend,
                "workers": workers,
                "best_s": round(large, 1),
                "median_s": round(statistics.median(times[(backend, workers, sizes[1])]), 1),
                "runs": len(times[(backend, workers, sizes[1])]),
                "fixed_s": round(small - per_episode * sizes[0], 1),
                "per_item_s": round(per_episode, 3),
            }
        )
    return rows


def time_sweeps(
    sweep_steps: int, tmp: Path, setups: Sequence[Setup], loads: list[float]
) -> list[dict[str, Any]]:
    """A sweep of two tiny PPO runs per set-up (the local backend once: it runs them one after
    another whatever the workers)."""
    overrides = (*TINY, f"total_timesteps={sweep_steps}")
    rows = []
    for backend, workers in setups:
        if backend == "local" and workers == 2:
            continue
        loads.append(os.getloadavg()[0])
        start = time.monotonic()
        result = sweep(
            CONFIG, [0, 1], (), overrides, tmp / f"sweep_{backend}{workers}", backend, workers
        )
        if result.failures:
            raise RuntimeError(f"sweep with {backend} × {workers} failed: {result.failures}")
        elapsed = round(time.monotonic() - start, 1)
        rows.append(
            {
                "job": f"sweep of 2 PPO runs x {sweep_steps} steps",
                "backend": backend,
                "workers": workers,
                "best_s": elapsed,
                "median_s": elapsed,
                "runs": 1,
                "fixed_s": None,
                "per_item_s": None,
            }
        )
    return rows


def machine() -> str:
    return f"{processor_name()}, {os.cpu_count()} cores"


def report(
    rows: list[dict[str, Any]],
    settings: BenchSettings,
    loads: list[float],
    startup: float,
) -> str:
    """``scaling.md``."""
    sizes = settings.sizes
    lines = [
        "# Scaling with workers: the local pool against Ray",
        "",
        f"Made by `python scripts/bench_ray_scaling.py --episodes {settings.episodes} --repeats "
        f"{settings.repeats} --sweep-steps {settings.sweep_steps}`. Machine: {machine()}, "
        f"shared with other jobs (1-minute load average {min(loads):.1f}–{max(loads):.1f} "
        "during the runs, on 2 cores: the numbers are upper bounds of what an idle machine "
        f"needs). Starting and stopping an empty local Ray alone: {startup} s.",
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
    return "\n".join(lines) + "\n"


def write_outputs(out: Path, rows: list[dict[str, Any]], text: str, loads: list[float]) -> None:
    """``scaling.csv``, ``scaling.md`` (``text``) and ``scaling.png`` in ``out``."""
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    with (out / "scaling.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    (out / "scaling.md").write_text(text)
    jobs = list(dict.fromkeys(r["job"] for r in rows))
    fig, axes = plt.subplots(1, len(jobs), figsize=(5 * len(jobs), 3.8), squeeze=False)
    for ax, job in zip(axes[0], jobs, strict=True):
        mine = [r for r in rows if r["job"] == job]
        labels = [f"{r['backend']}\n{r['workers']} worker(s)" for r in mine]
        ax.bar(labels, [r["best_s"] for r in mine], color="tab:blue")
        ax.set_title(job, fontsize=9)
        ax.set_ylabel("wall time (s, best)")
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{machine()}, shared (load {min(loads):.1f}–{max(loads):.1f})", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "scaling.png", dpi=110)
    plt.close(fig)
