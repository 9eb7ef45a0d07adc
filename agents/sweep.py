"""Training sweeps: one config over seeds and a grid of overrides, run one after another or as
Ray tasks, with a table across seeds and learning curves.

    park-bench sweep --config CONFIG [CONFIG ...] --seeds 0-2 [--grid KEY=V1,V2 ...]
                     [--set KEY=VALUE ...] [--backend local|ray] [--workers W] [--address ADDR]
                     [--out DIR] [--evaluate EPISODES]

Each grid point is the config with its overrides (``--set`` first, then the point's) and the
name ``<config name>__<key>-<value>...`` (the config's own name without a grid); each run is
:func:`agents.train.train` of that config at one seed, writing its normal run record, sidecar
and policy into ``DIR`` (default ``runs/sweep_<config name>``). With ``--backend ray`` every run
is a Ray task of one CPU (:func:`agents.ray_backend.map_tasks`); it returns its record,
sidecar and policy, which are written into ``DIR`` here when the worker's node does not share
the folder (its run folder — TensorBoard logs, checkpoints — stays on that node).

Written to ``DIR`` besides the runs: ``sweep.csv`` (one row per run), ``sweep.md`` (per grid
point, means over the seeds with 95 % Student-t intervals of the best and the final
validation success and collision rates, env steps and wall time), ``curves.png`` and
``curves.csv`` (:func:`agents.curves.save_curves`, one line per run), ``curves_mean.png``
(per grid point the mean over its seeds with the 95 % interval shaded) and ``sweep.json``
(the parameters).

``--evaluate EPISODES`` then scores every completed run's shipped policy on the held-out scenes
``eval_seed(0 … EPISODES − 1)`` at its config's level (``start``, the benchmark's task, where
the config names none; :func:`agents.baselines.policy_ends`) and adds per grid point, its
seeds' episodes pooled, success and collisions (Wilson), time, ``max_curv_rate`` and
``dry_steer`` (Student-t) with 95 % intervals and each seed's success, to ``sweep.md`` and
``evaluation.csv``: the RL baseline table's row of the config.

Several configs run one after another (a later one may start from an earlier one's policies,
``init_policy`` with ``{seed}``), each into ``DIR/sweep_<name>`` (default ``runs/``); with
``--evaluate`` their rows are gathered in ``DIR/table.md``: the baseline table from one command.
A run that fails is reported by name after the others finish (exit code 3).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import os
import re
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from agents.command import EXIT_OK, guarded
from agents.report import t_interval
from agents.train_config import TrainConfig, add_overrides_argument, load_config

BACKENDS = ("local", "ray")
EXIT_RUNS_FAILED = 3
MAX_RUNS = 1000
SEEDS = re.compile(r"(\d+)(?:-(\d+))?")
COLUMNS = (
    "point",
    "run",
    "seed",
    "status",
    "env_steps",
    "best_success",
    "best_collision",
    "final_success",
    "final_collision",
    "wall_time_s",
)


# -- what to run -------------------------------------------------------------------------------
def parse_seeds(text: str) -> list[int]:
    """``0-2`` → [0, 1, 2]; ``0,3,5-6`` → [0, 3, 5, 6]."""
    seeds: list[int] = []
    for part in text.split(","):
        m = SEEDS.fullmatch(part.strip())
        if m is None or (m.group(2) is not None and int(m.group(2)) < int(m.group(1))):
            raise ValueError(f"--seeds must look like 0-2 or 0,3,5-6, got {text!r}")
        low, high = int(m.group(1)), int(m.group(2) or m.group(1))
        seeds += range(low, high + 1)
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"--seeds {text!r} names a seed twice")
    return seeds


def parse_grid(items: Sequence[str]) -> list[tuple[str, list[Any]]]:
    """``key=v1,v2`` (values read as YAML, ``[64,64],[32,32]`` for lists) → (key, values)."""
    grid: list[tuple[str, list[Any]]] = []
    for text in items:
        key, sep, raw = text.partition("=")
        try:
            values = yaml.safe_load(f"[{raw}]") if sep else None
        except yaml.YAMLError:
            values = None
        if not key.strip() or not isinstance(values, list) or not values:
            raise ValueError(f"--grid must look like key=v1,v2, got {text!r}")
        if any(key.strip() == k for k, _ in grid):
            raise ValueError(f"--grid names {key.strip()!r} twice")
        grid.append((key.strip(), values))
    return grid


def _label(value: Any) -> str:
    text = json.dumps(value, separators=(",", ":")) if isinstance(value, list) else str(value)
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", text).strip("_") or "x"


@dataclass(frozen=True)
class SweepRun:
    point: str  # the grid point's name (the runs' config name)
    config: TrainConfig
    out_dir: str
    overwrite: bool = False  # remove an earlier run's files of this name first

    @property
    def name(self) -> str:
        return f"{self.config.name}_seed{self.config.seed}"


def plan_runs(
    config_path: str | Path,
    seeds: Sequence[int],
    grid: Sequence[tuple[str, list[Any]]] = (),
    overrides: Sequence[str] = (),
    out_dir: str | Path = "runs",
    overwrite: bool = False,
) -> list[SweepRun]:
    """Every (grid point, seed) as a validated config, before anything runs."""
    base = load_config(config_path, overrides)
    runs = []
    for values in itertools.product(*(v for _, v in grid)):
        chosen = [(k, v) for (k, _), v in zip(grid, values, strict=True)]
        point = [f"{k}={json.dumps(v)}" for k, v in chosen]  # JSON is YAML
        name = base.name
        if grid:
            name += "__" + "_".join(f"{k.split('.')[-1]}-{_label(v)}" for k, v in chosen)
        config = load_config(config_path, [*overrides, *point, f"name={name}"])
        runs += [SweepRun(name, replace(config, seed=s), str(out_dir), overwrite) for s in seeds]
    if len(runs) > MAX_RUNS:
        raise ValueError(f"the sweep has {len(runs)} runs; at most {MAX_RUNS}")
    return runs


# -- one run -----------------------------------------------------------------------------------
SHIPPED = (".run.json", ".json", ".zip")  # the files a run brings back


def train_run(_: Any, run: SweepRun) -> dict[str, Any]:
    """Train one run (in this process or a Ray worker); its record and shipped files."""
    from agents.train import train  # SB3 and torch in the process that trains

    command = ["park-bench", "sweep"]
    result = train(run.config, run.out_dir, command, progress=False, overwrite=run.overwrite)
    files = {}
    for path in (result.record, result.sidecar, result.policy):
        if path is not None:
            files[path.name] = path.read_bytes()
    return {"record": result.run, "files": files}


def completed_record(out: Path, run: SweepRun) -> dict[str, Any] | None:
    """The run record of ``run`` in ``out`` if it completed there with its policy, else None."""
    path = out / f"{run.name}.run.json"
    if not path.is_file() or not (out / f"{run.name}.zip").is_file():
        return None
    record = json.loads(path.read_text())
    return record if record.get("status") == "completed" else None


def bring_back(out: Path, files: dict[str, bytes]) -> None:
    """Write a run's returned files into ``out`` where they are missing or differ (a worker
    on a node that does not share ``out``)."""
    for name, content in files.items():
        path = out / name
        if not path.is_file() or path.read_bytes() != content:
            tmp = path.with_name(name + ".tmp")
            tmp.write_bytes(content)
            os.replace(tmp, path)


# -- the table ---------------------------------------------------------------------------------
def run_row(run: SweepRun, record: dict[str, Any]) -> dict[str, Any]:
    evaluations = record.get("evaluations") or []
    best = record.get("best_evaluation") or {}
    final = evaluations[-1] if evaluations else {}
    wall = record.get("wall_time_s") or {}
    return {
        "point": run.point,
        "run": run.name,
        "seed": run.config.seed,
        "status": record.get("status"),
        "env_steps": record.get("env_steps"),
        "best_success": best.get("success_rate"),
        "best_collision": best.get("collision_rate"),
        "final_success": final.get("success_rate"),
        "final_collision": final.get("collision_rate"),
        "wall_time_s": wall.get("total") if isinstance(wall, dict) else wall,
    }


def _estimate(values: Sequence[Any]) -> str:
    est = t_interval([math.nan if v is None else float(v) for v in values])
    if est.n == 0:
        return "–"
    if est.n == 1:
        return f"{est.mean:.3g} (n = 1)"
    return f"{est.mean:.3g} [{est.low:.3g}, {est.high:.3g}]"


def sweep_markdown(rows: Sequence[dict[str, Any]], config_path: str, seeds: Sequence[int]) -> str:
    metrics = [c for c in COLUMNS if c not in ("point", "run", "seed", "status")]
    lines = [
        f"# Sweep of `{config_path}` over seeds {', '.join(map(str, seeds))}",
        "",
        "Per grid point: mean over its seeds [95 % Student-t interval] of the best and the "
        "final validation (deterministic policy on the validation scenes), the env steps and "
        "the wall time (s); `runs` counts the completed runs of the point.",
        "",
        "| point | runs | " + " | ".join(metrics) + " |",
        "|---|---|" + "---|" * len(metrics),
    ]
    for point in dict.fromkeys(r["point"] for r in rows):
        mine = [r for r in rows if r["point"] == point and r["status"] == "completed"]
        cells = [_estimate([r[m] for r in mine]) for m in metrics]
        lines.append(f"| `{point}` | {len(mine)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _progress(run: SweepRun, outcome: Any, done: int, total: int) -> None:
    state = "failed" if isinstance(outcome, BaseException) else "done"
    print(f"sweep: {done}/{total} {run.name} {state}", file=sys.stderr)


EVALUATION_HEADER = (
    "| point | level | episodes | success | collision | time | max_curv_rate | dry_steer "
    "| success by seed |\n|---|---|---|---|---|---|---|---|---|"
)


def evaluation_rows(
    runs: Sequence[SweepRun], rows: Sequence[dict[str, Any]], out: Path, episodes: int
) -> list[dict[str, Any]]:
    """Per grid point: its completed runs' shipped policies on ``episodes`` held-out scenes at
    the config's level, pooled (:func:`agents.baselines.table_row`), with each seed's ends."""
    from agents.baselines import policy_ends, table_row  # SB3 and torch only here

    done = {r["run"] for r in rows if r["status"] == "completed"}
    table = []
    for point in dict.fromkeys(run.point for run in runs):
        mine = [run for run in runs if run.point == point and run.name in done]
        if not mine:
            continue
        level = mine[0].config.level or "start"
        groups = [policy_ends(out / f"{run.name}.zip", level, episodes) for run in mine]
        table.append(
            {
                "point": point,
                "level": level,
                "groups": groups,
                **table_row([e for g in groups for e in g]),
            }
        )
    return table


def evaluation_markdown(table: Sequence[dict[str, Any]]) -> list[str]:
    """The lines of :data:`EVALUATION_HEADER`'s table."""
    from agents.baselines import metric_cells, success_by_seed

    lines = [EVALUATION_HEADER]
    for row in table:
        cells = " | ".join(metric_cells(row))
        lines.append(
            f"| `{row['point']}` | `{row['level']}` | {row['episodes']} | {cells} | "
            f"{success_by_seed(row['groups'])} |"
        )
    return lines


def write_evaluation_csv(table: Sequence[dict[str, Any]], path: Path) -> None:
    from agents.baselines import METRICS, success_by_seed

    with path.open("w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(
            [
                "point",
                "level",
                "episodes",
                *(f"{m}{s}" for m in METRICS for s in ("", "_low", "_high")),
                "success_by_seed",
            ]
        )
        for row in table:
            values = [x for m in METRICS for x in row[m]]
            writer.writerow(
                [
                    row["point"],
                    row["level"],
                    row["episodes"],
                    *values,
                    success_by_seed(row["groups"]),
                ]
            )


@dataclass(frozen=True)
class SweepResult:
    rows: list[dict[str, Any]]
    failures: list[tuple[str, str]]  # (run, error)
    out_dir: Path
    summary: str
    evaluation: list[dict[str, Any]] = field(default_factory=list)


def sweep(
    config_path: str | Path,
    seeds: Sequence[int],
    grid: Sequence[tuple[str, list[Any]]] = (),
    overrides: Sequence[str] = (),
    out_dir: str | Path | None = None,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    overwrite: bool = False,
    evaluate: int = 0,
    reuse: bool = False,
) -> SweepResult:
    """Train every run of :func:`plan_runs` and write the table and the curves (see the
    module docstring). ``workers``: Ray tasks at once (default ``min(2, cpu count)`` on a
    local Ray, every CPU of the cluster at ``address``). ``evaluate``: held-out episodes per
    run's policy (0: none). ``reuse``: runs already completed in the folder (their run record
    says so) are taken as they are, not trained again; the rest train."""
    if reuse and overwrite:
        raise ValueError("reuse and overwrite exclude each other: reuse keeps completed runs")
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, got {backend!r}")
    if address is not None and backend != "ray":
        raise ValueError(f"an address ({address!r}) needs the ray backend")
    if workers is not None and (isinstance(workers, bool) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if isinstance(evaluate, bool) or not isinstance(evaluate, int) or evaluate < 0:
        raise ValueError(f"evaluate must be an integer >= 0 (episodes), got {evaluate!r}")
    probe = load_config(config_path, overrides)
    out = Path(out_dir) if out_dir is not None else Path("runs") / f"sweep_{probe.name}"
    # An absolute folder, whatever the working directory of a worker.
    runs = plan_runs(config_path, seeds, grid, overrides, out.resolve(), overwrite)
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    outcomes: list[tuple[SweepRun, Any]] = []
    runs_to_train = []
    for run in runs:
        completed = completed_record(out, run) if reuse else None
        if completed is None:
            runs_to_train.append(run)
        else:
            outcomes.append((run, {"record": completed, "files": {}}))
            _progress(run, outcomes[-1][1], len(outcomes), len(runs))
    if backend == "ray" and runs_to_train:
        from agents.ray_backend import map_tasks  # Ray only when asked for

        local = workers if workers is not None else min(2, os.cpu_count() or 1)
        cap = workers if address is not None else local
        for run, outcome in map_tasks(train_run, None, runs_to_train, cap, address, False):
            outcomes.append((run, outcome))
            _progress(run, outcome, len(outcomes), len(runs))
    else:
        for run in runs_to_train:
            try:
                outcomes.append((run, train_run(None, run)))
            except Exception as e:  # reported by run, like a failed Ray task
                outcomes.append((run, e))
            _progress(run, outcomes[-1][1], len(outcomes), len(runs))
    order = {run.name: i for i, run in enumerate(runs)}
    outcomes.sort(key=lambda x: order[x[0].name])
    rows, failures = [], []
    for run, outcome in outcomes:
        if isinstance(outcome, BaseException):
            failures.append((run.name, repr(outcome)))
            continue
        bring_back(out, outcome["files"])
        rows.append(run_row(run, outcome["record"]))
    summary = sweep_markdown(rows, str(config_path), seeds)
    if not rows:  # nothing ran: an earlier sweep's table in ``out`` stays as it was
        return SweepResult(rows, failures, out, summary)
    evaluation = evaluation_rows(runs, rows, out, evaluate) if evaluate else []
    if evaluation:
        summary += (
            f"\n## Held-out evaluation\n\nEach run's shipped policy on {evaluate} held-out "
            "scenes at its config's level, the seeds' episodes pooled: 95 % intervals "
            "(Wilson for shares, Student-t for means).\n\n"
            + "\n".join(evaluation_markdown(evaluation))
            + "\n"
        )
        write_evaluation_csv(evaluation, out / "evaluation.csv")
    with (out / "sweep.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(COLUMNS), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    (out / "sweep.md").write_text(summary)
    from agents.curves import save_curves, save_mean_curves  # matplotlib only here

    title = f"sweep of {Path(config_path).name}"
    records = [out / f"{r['run']}.run.json" for r in rows]
    save_curves(records, out / "curves.png", title)
    groups: dict[str, list[Path]] = {}
    for r, record in zip(rows, records, strict=True):
        groups.setdefault(r["point"], []).append(record)
    save_mean_curves(groups, out / "curves_mean.png", f"{title}: over seeds {list(seeds)}")
    params = {
        "config": str(config_path),
        "seeds": list(seeds),
        "grid": [[k, v] for k, v in grid],
        "overrides": list(overrides),
        "backend": backend,
        "workers": workers,
        "address": address,
        "runs": [run.name for run in runs],
        "failures": failures,
        "evaluate": evaluate,
        "wall_time_s": round(time.monotonic() - started, 1),
    }
    (out / "sweep.json").write_text(json.dumps(params, indent=1) + "\n")
    return SweepResult(rows, failures, out, summary, evaluation)


# -- the command -------------------------------------------------------------------------------
def add_sweep_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``park-bench sweep`` (pair with :func:`run_sweep`)."""
    parser.add_argument(
        "--config",
        required=True,
        type=Path,
        nargs="+",
        help="YAML training config(s); several run one after another, each into DIR/sweep_<name>",
    )
    parser.add_argument(
        "--seeds", required=True, metavar="LIST", help="run seeds, e.g. 0-2 or 0,3,5-6"
    )
    parser.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=V1,V2",
        help="a config entry over values (read as YAML; repeat for a product grid), e.g. "
        "--grid hyperparams.learning_rate=1e-4,3e-4",
    )
    add_overrides_argument(
        parser, "override a config entry in every run (as park-bench train --set)"
    )
    parser.add_argument("--backend", choices=BACKENDS, default="local", help="(default local)")
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="W",
        help="runs at once with --backend ray (default min(2, cpu count) on a local Ray; "
        "every CPU of a cluster)",
    )
    parser.add_argument(
        "--address", default=None, metavar="ADDR", help="a running Ray cluster (--backend ray)"
    )
    parser.add_argument(
        "--out", type=Path, default=None, metavar="DIR", help="(default runs/sweep_<name>)"
    )
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="remove earlier runs' files of the same names in DIR first (else they are refused)",
    )
    parser.add_argument(
        "--reuse",
        action="store_true",
        help="take runs already completed in DIR as they are (e.g. to evaluate or tabulate "
        "them again) and train only the others",
    )
    parser.add_argument(
        "--evaluate",
        type=int,
        default=0,
        metavar="EPISODES",
        help="score each run's policy on this many held-out scenes at its config's level; "
        "several configs: their rows gathered in DIR/table.md (default 0: none)",
    )


def sweep_configs(args: argparse.Namespace) -> list[SweepResult]:
    """Every ``--config`` swept in order (several: each into ``DIR/sweep_<name>``), with the
    gathered evaluation table in ``DIR/table.md``."""
    configs, seeds, grid = list(args.config), parse_seeds(args.seeds), parse_grid(args.grid)
    several = len(configs) > 1
    root = Path(args.out) if args.out is not None else Path("runs")
    for path in configs:  # every config valid before the first trains
        load_config(path, args.overrides)
    results = []
    for path in configs:
        name = load_config(path, args.overrides).name
        out = root / f"sweep_{name}" if several else args.out
        results.append(
            sweep(
                path,
                seeds,
                grid,
                args.overrides,
                out,
                args.backend,
                args.workers,
                args.address,
                args.overwrite,
                args.evaluate,
                args.reuse,
            )
        )
    rows = [row for result in results for row in result.evaluation]
    if several and rows:
        root.mkdir(parents=True, exist_ok=True)
        table = "\n".join(evaluation_markdown(rows))
        (root / "table.md").write_text(
            f"# Held-out evaluation of {len(configs)} swept configs, seeds {args.seeds}\n\n"
            f"{args.evaluate} held-out scenes per run at its config's level; the seeds' "
            "episodes pooled, 95 % intervals (Wilson for shares, Student-t for means).\n\n"
            f"{table}\n"
        )
    return results


def run_sweep(args: argparse.Namespace) -> int:
    """Run ``park-bench sweep``; 0 ok, 1 output error, 2 bad input, 3 runs failed."""
    code, results = guarded(lambda: sweep_configs(args))
    if results is None:
        return code
    failures = [f for result in results for f in result.failures]
    for result in results:
        print(result.summary)
    if failures:
        listed = "; ".join(f"{name}: {error}" for name, error in failures)
        print(f"park-bench: error: {len(failures)} run(s) failed: {listed}", file=sys.stderr)
        return EXIT_RUNS_FAILED
    for result in results:
        print(f"wrote {len(result.rows)} runs and the table to {result.out_dir}", file=sys.stderr)
    return EXIT_OK
