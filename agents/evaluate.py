"""Evaluate agents on the same seeded scenes: logs, a metrics CSV, tables and figures.

Episode i of an evaluation with seed S is ``sample_episode(numpy.random.default_rng(
eval_seed(S + i)), vehicle, suite)``; every agent drives it through
``env.reset(options={"episode": spec})`` in its own env (``agent.env_id`` with the evaluation's
vehicle and suite and the agent's ``env_config``). Episodes run in parallel worker processes;
each result depends only on the agent and the episode, so the output does not depend on the
number of workers. With ``backend="ray"`` (``--backend ray``) the episodes are Ray tasks
instead (:func:`run_on_ray`, on a local Ray or a cluster), with the same outputs.

Written to ``out_dir``:

* ``logs/<agent>/episode_<i>.npz``: the trajectory log of every episode (:mod:`agents.logs`);
* ``metrics.csv``: one row per agent and episode — ``agent``, ``episode``, ``seed`` (the
  ``default_rng`` seed of the episode), ``plan_outcome`` (of the expert plan), the metrics of
  :data:`park_env.task.metrics.METRIC_NAMES` recomputed from the log (booleans as 0/1, undefined
  values ``nan``) and ``env_agrees`` (1 when the env's own metrics at the episode end agree);
* ``summary.md``: means with 95 % confidence intervals (:mod:`agents.report`);
* ``paths.png``, ``profiles.png``, ``outcomes.png`` (:mod:`agents.figures`);
* ``run.json``: the evaluation's parameters.

The command ``park-bench evaluate`` is :func:`add_evaluate_arguments` and
:func:`run_evaluate`.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import multiprocessing
import os
import re
import shutil
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm import tqdm

from agents.adaptive import AdaptiveExpertAgent
from agents.base import DEFAULT_VEHICLE, Agent
from agents.command import run_standalone
from agents.discontinuous import DiscontinuousAgent
from agents.expert import ExpertAgent
from agents.logs import (
    LOG_FORMAT,
    TrajectoryLog,
    join_agent_plans,
    json_ready,
    log_bytes,
    read_log,
    write_file,
    write_log,
)
from agents.manifest import SHIPPED_MANIFEST, shipped_policies
from agents.replan import ReplanAgent
from agents.report import by_outcome_table, means_table, paired_table
from park_env.core.jit import compiled_on_disk
from park_env.core.plan_file import VEHICLE_FIELDS
from park_env.core.planner import plan_summary
from park_env.core.vehicle import vehicle_preset
from park_env.envs.step_kernel import advance_rows
from park_env.task.metrics import METRIC_NAMES
from park_env.task.suites import EVAL_SEEDS, EpisodeSpec, eval_seed, get_suite, sample_episode

BUILTIN_AGENTS = {
    "expert": ExpertAgent,
    "discontinuous": DiscontinuousAgent,
    "adaptive": AdaptiveExpertAgent,
    "replan": ReplanAgent,
}
DEFAULT_AGENTS = ("expert", "discontinuous")
# Printed before the progress bar when the step kernel is not compiled yet (a fresh install, or
# an edited kernel module): the bar then sits at 0 while numba compiles.
COMPILING_NOTICE = "compiling the numba kernels, ~30 s on a first run (cached afterwards)"
DEFAULT_SUITE = "standard"
DEFAULT_EPISODES = 50
DEFAULT_OUT = Path("results/standard")
BACKENDS = ("local", "ray")
BASELINE = "discontinuous"
CSV_COLUMNS = (
    "agent",
    "episode",
    "seed",
    "plan_outcome",
    "plan_spline_rejections",
    *METRIC_NAMES,
    "env_agrees",
)
FIGURE_EPISODES = 3  # episodes drawn: the first of each plan outcome, then the first others
EXIT_OK, EXIT_OUTPUT_ERROR, EXIT_BAD_INPUT = 0, 1, 2
EXIT_EPISODES_FAILED = 3  # episodes that raised in their workers (after retries), named
EXIT_INTERRUPTED = 130  # as a shell reports a command stopped by Ctrl-C
MAX_WORKERS = 64  # processes; each holds its envs and, for a policy, torch
PARTIAL = ".partial"  # where an evaluation is written until it is complete
PARTIAL_PARAMS = "partial.json"
COMPLETE_MARKER = "complete.json"
COMPLETE_FORMAT = "park_env.evaluation_complete/1"
OUTPUTS = (
    "logs",
    "metrics.csv",
    "summary.md",
    "paths.png",
    "profiles.png",
    "outcomes.png",
    "run.json",
)
AGENT_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]{0,99}")  # a folder name under logs/


# -- agents ------------------------------------------------------------------------------------
def make_agent(spec: str, vehicle: str = DEFAULT_VEHICLE) -> Agent:
    """A built-in agent (:data:`BUILTIN_AGENTS`) or the path of an SB3 policy ``.zip``."""
    if spec in BUILTIN_AGENTS:
        return BUILTIN_AGENTS[spec](vehicle)
    if spec.endswith(".zip") or os.sep in spec or Path(spec).exists():
        if not Path(spec).is_file():
            raise ValueError(f"policy file {spec!r} does not exist")
        from agents.learned import LearnedAgent  # SB3 and torch only when a policy is asked for

        return LearnedAgent(spec, vehicle)
    raise ValueError(
        f"unknown agent {spec!r}; choose {', '.join(BUILTIN_AGENTS)} or the path of a policy .zip"
    )


def default_agent_specs(manifest: Path = SHIPPED_MANIFEST) -> list[str]:
    """The built-in agents and the shipped policies ``manifest`` lists (verified at loading);
    never the ``*.zip`` files a folder happens to hold."""
    return [*DEFAULT_AGENTS, *(str(p) for p in shipped_policies(manifest))]


def parse_agent_list(text: str) -> list[str]:
    specs = [s.strip() for s in text.split(",")]
    if not text.strip() or any(not s for s in specs):
        raise ValueError(f"--agents must be a comma-separated list of agents, got {text!r}")
    return specs


# -- one episode -------------------------------------------------------------------------------
def episode_spec(seed: int, index: int, vehicle: str, suite: str) -> tuple[int, EpisodeSpec]:
    """The ``default_rng`` seed and the spec of episode ``index`` of an evaluation."""
    rng_seed = eval_seed(seed + index)
    return rng_seed, sample_episode(np.random.default_rng(rng_seed), vehicle, suite)


def env_overrides(agent: Agent, suite: str) -> dict[str, Any]:
    return {"vehicle": agent.vehicle, "suite": suite, **agent.env_config}


def check_action(agent: Agent, action: Any) -> np.ndarray:
    a = np.asarray(action, dtype=float)
    if a.shape != (2,) or not np.all(np.isfinite(a)) or np.any(np.abs(a) > 1.0):
        raise ValueError(f"agent {agent.name!r} returned {action!r}: not an action in [-1, 1]^2")
    return a


def run_episode(
    agent: Agent, env: gym.Env[Any, Any], spec: EpisodeSpec, suite: str, episode: int, seed: int
) -> TrajectoryLog:
    """Drive one episode and return its trajectory log (metadata filled in)."""
    base = env.unwrapped
    obs, info = env.reset(options={"episode": spec})
    agent.reset(obs, info)
    states = [base.state.kin[0].copy()]  # type: ignore[attr-defined]
    actions = [np.zeros(2)]
    terminated = truncated = False
    while not (terminated or truncated):
        action = check_action(agent, agent.act(obs))
        obs, _, terminated, truncated, info = env.step(action)
        states.append(base.state.kin[0].copy())  # type: ignore[attr-defined]
        actions.append(action)
    k, a = np.array(states), np.array(actions)
    dt = float(base.task.dt)  # type: ignore[attr-defined]
    columns = {
        "t": np.arange(len(k)) * dt,
        "x": k[:, 0],
        "y": k[:, 1],
        "heading": k[:, 2],
        "speed": k[:, 3],
        "steer": k[:, 4],
        "steer_rate": np.concatenate([[0.0], np.diff(k[:, 4]) / dt]),
        "action_speed": a[:, 0],
        "action_steer": a[:, 1],
    }
    plan = spec.plan
    assert plan.path is not None
    v = spec.scene.vehicle
    config = base.config.resolved()  # type: ignore[attr-defined]
    env_metrics = info["metrics"]
    summary = plan_summary(plan)
    records, agent_plans = join_agent_plans(
        [
            (
                {
                    "step": d.step,
                    "trigger": d.trigger,
                    "kind": d.kind,
                    "speed": d.speed,
                    "wheelbase": d.wheelbase,
                },
                d.path,
            )
            for d in agent.driven_plans()
        ]
    )
    meta = {
        "format": LOG_FORMAT,
        "agent": agent.name,
        "env_id": agent.env_id,
        "env_config": config.to_dict(),
        "suite": suite,
        "episode": episode,
        "seed": seed,
        "scene": spec.scene.to_dict(),
        "vehicle": {f: getattr(v, f) for f in VEHICLE_FIELDS},
        "success_tolerance": config.success.to_dict(),
        "disturbance": spec.disturbance.to_dict(),
        "start_pose": list(spec.start_pose),
        "plan": {
            **{k: summary[k] for k in ("outcome", "speed", "delta", "R1", "R2", "Lp")},
            "spline_rejections": sum(r.split(" ")[1] == "spline" for r in plan.exact_rejections),
        },
        "outcome": {
            "terminated": bool(terminated),
            "truncated": bool(truncated),
            "steps": len(k) - 1,
            "success": bool(env_metrics["success"]),
            "collision": bool(env_metrics["collision"]),
            "time": float(env_metrics["time"]),
            "env_metrics": env_metrics,
        },
        **({"agent_plans": records} if records else {}),
    }
    return TrajectoryLog(columns, plan.path, json_ready(meta), agent_plans)


def metrics_agree(env_metrics: dict[str, Any], log_metrics: dict[str, float]) -> bool:
    """Whether the env's end-of-episode metrics equal those recomputed from the log."""
    for name in METRIC_NAMES:
        a = env_metrics.get(name)
        a = math.nan if a is None else float(a)  # the log's JSON holds NaN as null
        if not np.isclose(a, float(log_metrics[name]), rtol=1e-6, atol=1e-9, equal_nan=True):
            return False
    return True


def csv_row(log: TrajectoryLog, metrics: dict[str, float]) -> dict[str, Any]:
    row: dict[str, Any] = {
        "agent": log.meta["agent"],
        "episode": log.meta["episode"],
        "seed": log.meta["seed"],
        "plan_outcome": log.meta["plan"]["outcome"],
        "plan_spline_rejections": log.meta["plan"]["spline_rejections"],
    }
    for name in METRIC_NAMES:
        value = metrics[name]
        row[name] = int(value) if isinstance(value, bool) else value
    row["env_agrees"] = int(metrics_agree(log.meta["outcome"]["env_metrics"], metrics))
    return row


# -- the worker side ---------------------------------------------------------------------------
@dataclass(frozen=True)
class EpisodeTask:
    agent_index: int
    episode: int
    seed: int
    spec: EpisodeSpec
    suite: str
    log_path: str


_WORKER_AGENTS: list[Agent] = []
_WORKER_ENVS: dict[str, gym.Env[Any, Any]] = {}


def _init_worker(agents: list[Agent]) -> None:
    global _WORKER_AGENTS
    _WORKER_AGENTS = agents
    _WORKER_ENVS.clear()


def episode_log(task: EpisodeTask) -> TrajectoryLog:
    """The log of one episode task, driven by this worker's agents in its cached envs."""
    agent = _WORKER_AGENTS[task.agent_index]
    overrides = env_overrides(agent, task.suite)
    key = json.dumps([agent.env_id, overrides], sort_keys=True)
    if key not in _WORKER_ENVS:
        _WORKER_ENVS[key] = gym.make(agent.env_id, config=overrides)
    return run_episode(agent, _WORKER_ENVS[key], task.spec, task.suite, task.episode, task.seed)


def _run_task(task: EpisodeTask) -> tuple[int, int, dict[str, Any]]:
    log = episode_log(task)
    write_log(task.log_path, log)
    return task.agent_index, task.episode, csv_row(log, log.metrics())


def ray_episode(agents: list[Agent], task: EpisodeTask) -> tuple[dict[str, Any], bytes]:
    """In a Ray worker: one episode's CSV row and log file; the file travels back and the
    driver writes it (so no node but the driver's needs the output folder)."""
    if _WORKER_AGENTS is not agents:  # the first task of this evaluation in this process
        _init_worker(agents)
    log = episode_log(task)
    return csv_row(log, log.metrics()), log_bytes(log)


def run_on_ray(
    agents: list[Agent],
    tasks: Sequence[EpisodeTask],
    workers: int | None,
    address: str | None,
    done: Callable[[], Any],
) -> list[tuple[int, int, dict[str, Any]]]:
    """Episodes as Ray tasks (:func:`agents.ray_backend.map_tasks`), each log written here
    as it comes back (``done()`` called); :class:`EpisodeFailures` names the episodes that
    failed after the retries, once the others are written."""
    from agents.ray_backend import map_tasks  # Ray only when asked for

    results, failures = [], []
    for task, outcome in map_tasks(ray_episode, agents, tasks, workers, address):
        if isinstance(outcome, BaseException):
            failures.append((agents[task.agent_index].name, task.episode, repr(outcome)))
            continue
        row, content = outcome
        write_file(task.log_path, content)
        results.append((task.agent_index, task.episode, row))
        done()
    if failures:
        raise EpisodeFailures(sorted(failures))
    return results


class EpisodeFailures(RuntimeError):
    """Episodes that failed in their workers (after retries); the others' logs are kept in
    the evaluation's ``.partial`` folder, so ``resume`` runs only the failed ones again."""

    def __init__(self, failures: Sequence[tuple[str, int, str]]) -> None:
        self.failures = list(failures)  # (agent, episode, error)
        listed = "; ".join(f"{a} episode {e}: {msg}" for a, e, msg in self.failures)
        super().__init__(f"{len(self.failures)} episode(s) failed: {listed}")


# -- the evaluation ----------------------------------------------------------------------------
@dataclass(frozen=True)
class EvaluationResult:
    rows: list[dict[str, Any]]  # the CSV rows, sorted by agent then episode
    out_dir: Path
    files: list[Path]  # every file written
    summary: str  # the markdown of summary.md
    resumed: int = 0  # episodes kept from an interrupted evaluation (``resume``)


def _check_int(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def _agents(agents: Sequence[Agent | str], vehicle: str) -> list[Agent]:
    if not agents:
        raise ValueError("at least one agent is needed")
    out = [make_agent(a, vehicle) if isinstance(a, str) else a for a in agents]
    for agent in out:
        if not isinstance(agent, Agent):
            raise ValueError(f"not an agent: {agent!r}")
        if agent.vehicle != vehicle:
            raise ValueError(
                f"agent {agent.name!r} drives {agent.vehicle!r}, the evaluation {vehicle!r}"
            )
    for agent in out:
        agent.check()  # e.g. a policy's spaces against its env, before any worker starts
    names = [a.name for a in out]
    for name in names:
        if not AGENT_NAME.fullmatch(name):
            raise ValueError(
                f"agent name {name!r} cannot name its log folder: use letters, digits and "
                "_ . + - (not first), e.g. rename the policy file"
            )
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"agent names must be unique, got {repeated} more than once")
    return out


def figure_episodes(rows: Sequence[dict[str, Any]], count: int = FIGURE_EPISODES) -> list[int]:
    """Episodes to draw: the first of each expert-plan outcome, then more β-spline episodes
    (where the agents differ), then the lowest others."""
    ordered = sorted({(int(r["episode"]), str(r["plan_outcome"])) for r in rows})
    first: dict[str, int] = {}
    for episode, outcome in ordered:
        first.setdefault(outcome, episode)
    chosen = sorted(first.values())[:count]
    spline = [e for e, o in ordered if o != "discontinuous"]
    for e in [*spline, *(e for e, _ in ordered)]:
        if len(chosen) >= count:
            break
        if e not in chosen:
            chosen.append(e)
    return sorted(chosen)


def log_path(out_dir: Path, agent: str, episode: int) -> Path:
    return out_dir / "logs" / agent / f"episode_{episode:04d}.npz"


def summary_markdown(
    rows: Sequence[dict[str, Any]], agents: Sequence[str], suite: str, vehicle: str, seed: int
) -> str:
    tolerance = get_suite(suite).success
    episodes = len({r["episode"] for r in rows})
    disagreements = [
        f"{r['agent']} episode {r['episode']}" for r in rows if not int(r["env_agrees"])
    ]
    parts = [
        f"# Evaluation: suite `{suite}`, vehicle `{vehicle}`",
        "",
        f"{episodes} episodes (episode i: `sample_episode(default_rng(eval_seed({seed} + i)))`), "
        f"the same scenes for every agent. Success tolerance: "
        f"{tolerance.longitudinal} m longitudinal, {tolerance.lateral} m lateral, "
        f"{math.degrees(tolerance.heading):.1f}° heading, stopped below "
        f"{tolerance.stopped_speed} m/s (the contract's defaults). Metrics are recomputed from "
        "the trajectory logs with `park_env.task.metrics.metrics_from_log`; `track_err_*` is the "
        "lateral error to the expert plan's path (progress as in `docs/metrics.md`) for every "
        "agent.",
        "",
        "## Means with 95 % confidence intervals",
        "",
        "Mean [95 % CI]; `success` and `collision` are shares of episodes with the Wilson "
        "interval, the rest means over the episodes where the metric is defined (n given when "
        "fewer) with the Student-t interval.",
        "",
        means_table(rows, agents),
    ]
    baseline = BASELINE if BASELINE in agents else agents[0]
    paired = paired_table(rows, baseline, agents)
    if paired:
        parts += [
            "",
            f"## Paired differences to `{baseline}` (same episodes)",
            "",
            "Mean of (agent − baseline) per episode [95 % paired t-interval]; negative is "
            "better for every row. Success and collision: episodes where only one of the two "
            "succeeded (collided).",
            "",
            paired,
        ]
    plans = {int(r["episode"]): r for r in rows}.values()
    fallbacks = [r for r in plans if r["plan_outcome"] == "discontinuous"]
    rejected = sum(1 for r in fallbacks if int(r["plan_spline_rejections"]) > 0)
    parts += [
        "",
        "## By the expert plan's outcome",
        "",
        "Where the planner falls back to the two-arc manoeuvre (`discontinuous`), the expert "
        "drives the same path as the discontinuous baseline. "
        f"{len(fallbacks)} of {episodes} expert plans fall back; in {rejected} of them every "
        "β-spline the planner tried failed its exact checks (collision within its clearance, "
        "|curvature| above 1/Rmin, or no rate-feasible speed above v_thr; "
        "`plan_spline_rejections` in the CSV counts them).",
        "",
        by_outcome_table(rows, agents),
        "",
        "## Consistency with the env",
        "",
        (
            "The env's own end-of-episode metrics agree with the log recomputation in every "
            "episode (every metric)."
            if not disagreements
            else "The env's end-of-episode metrics differ from the log recomputation in: "
            + ", ".join(disagreements)
            + "."
        ),
        "",
    ]
    return "\n".join(parts)


def write_csv(path: Path, rows: Sequence[dict[str, Any]]) -> None:
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(CSV_COLUMNS), lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})


def read_csv(path: str | Path) -> list[dict[str, Any]]:
    """The rows of a ``metrics.csv`` with numbers parsed (ints for the integer columns)."""
    ints = {"episode", "seed", "plan_spline_rejections", "success", "collision", "stops"}
    ints.add("env_agrees")
    out = []
    with Path(path).open(newline="") as f:
        for r in csv.DictReader(f):
            row: dict[str, Any] = {}
            for k, v in r.items():
                if k in ("agent", "plan_outcome"):
                    row[k] = v
                else:
                    row[k] = int(v) if k in ints else float(v)
            out.append(row)
    return out


def evaluate(
    agents: Sequence[Agent | str],
    suite: str = DEFAULT_SUITE,
    episodes: int = DEFAULT_EPISODES,
    seed: int = 0,
    out_dir: str | Path = DEFAULT_OUT,
    vehicle: str = DEFAULT_VEHICLE,
    workers: int | None = None,
    progress: bool = True,
    resume: bool = False,
    backend: str = "local",
    address: str | None = None,
) -> EvaluationResult:
    """Run every agent on ``episodes`` seeded episodes and write the results to ``out_dir``.

    ``agents``: :class:`Agent` objects or names for :func:`make_agent`. ``workers``: processes
    (default ``min(2, cpu count)``, at most :data:`MAX_WORKERS` and the episodes to run; 1 runs
    in this process). Everything is written into ``out_dir/.partial`` and moved into
    ``out_dir`` when complete, with the marker ``complete.json`` (:func:`publish`); an
    interruption leaves ``out_dir`` as it was. ``resume``: keep the episodes an interrupted
    evaluation of the same agents finished. ``backend``: ``local`` (the process pool) or
    ``ray`` (episodes as Ray tasks on ``workers`` CPUs of a local Ray, or of the cluster at
    ``address``; :mod:`agents.ray_backend`), the same outputs for the same seeds. Bad input
    raises ``ValueError`` naming the value.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, got {backend!r}")
    if address is not None and backend != "ray":
        raise ValueError(f"an address ({address!r}) needs the ray backend")
    vehicle_preset(vehicle)
    get_suite(suite)
    episodes = _check_int("episodes", episodes, 1)
    seed = _check_int("seed", seed, 0)
    if seed + episodes > len(EVAL_SEEDS):
        raise ValueError(
            f"seed + episodes must be at most {len(EVAL_SEEDS)}, got {seed} + {episodes}"
        )
    requested = None if workers is None else _check_int("workers", workers, 1)
    workers = min(2, os.cpu_count() or 1) if requested is None else requested
    if workers > MAX_WORKERS:
        raise ValueError(f"workers must be at most {MAX_WORKERS}, got {workers}")
    agent_list = _agents(agents, vehicle)
    out = Path(out_dir)
    names = [a.name for a in agent_list]
    run = {
        "agents": [
            {"name": a.name, "env_id": a.env_id, "env_config": a.env_config} for a in agent_list
        ],
        "suite": suite,
        "episodes": episodes,
        "seed": seed,
        "vehicle": vehicle,
    }
    partial = start_partial(out, run, resume)

    specs = [episode_spec(seed, i, vehicle, suite) for i in range(episodes)]
    tasks = [
        EpisodeTask(j, i, rng_seed, spec, suite, str(log_path(partial, agent.name, i)))
        for j, agent in enumerate(agent_list)
        for i, (rng_seed, spec) in enumerate(specs)
    ]
    results: list[tuple[int, int, dict[str, Any]]] = []
    todo = []
    for task in tasks:
        kept = finished_row(task, names[task.agent_index]) if resume else None
        if kept is None:
            todo.append(task)
        else:
            results.append((task.agent_index, task.episode, kept))
    workers = min(workers, max(1, len(todo)))  # no idle processes for a short run
    if progress and not compiled_on_disk(advance_rows):
        print(COMPILING_NOTICE, file=sys.stderr)
    bar = tqdm(total=len(tasks), desc="evaluate", unit="episode", disable=not progress)
    bar.update(len(results))
    if backend == "ray" and todo:
        # On a cluster every CPU it offers unless --workers caps the episodes in flight.
        cap = requested if address is not None else workers
        results += run_on_ray(agent_list, todo, cap, address, bar.update)
    elif workers == 1:
        _init_worker(agent_list)
        for task in todo:
            results.append(_run_task(task))
            bar.update()
        _WORKER_ENVS.clear()
    elif todo:
        ctx = multiprocessing.get_context("spawn")  # no forked torch or env state
        with ctx.Pool(workers, initializer=_init_worker, initargs=(agent_list,)) as pool:
            for result in pool.imap_unordered(_run_task, todo):
                results.append(result)
                bar.update()
    bar.close()
    rows = [r for _, _, r in sorted(results, key=lambda x: (x[0], x[1]))]

    write_csv(partial / "metrics.csv", rows)
    summary = summary_markdown(rows, names, suite, vehicle, seed)
    (partial / "summary.md").write_text(summary)
    write_figures(partial, rows, names)
    run["episode_seeds"] = [s for s, _ in specs]
    (partial / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    files = publish(partial, out, {"run": run, "resumed_episodes": len(tasks) - len(todo)})
    return EvaluationResult(rows, out, files, summary, len(tasks) - len(todo))


# -- outputs written whole ---------------------------------------------------------------------
def start_partial(out: Path, run: dict[str, Any], resume: bool) -> Path:
    """The folder the evaluation writes into, ``out/.partial``: kept for ``resume`` when an
    interrupted evaluation of the same agents, suite, seed and vehicle left it, else new."""
    partial = out / PARTIAL
    params = partial / PARTIAL_PARAMS
    if partial.exists() and resume and params.is_file():
        before = json.loads(params.read_text())
        changed = sorted(k for k in run if k != "episodes" and before.get(k) != run[k])
        if changed:
            raise ValueError(
                f"--resume: the interrupted evaluation in {str(partial)!r} differs in {changed}; "
                "run without --resume to start afresh"
            )
    else:
        shutil.rmtree(partial, ignore_errors=True)  # an earlier interrupted evaluation's
    partial.mkdir(parents=True, exist_ok=True)
    params.write_text(json.dumps(run, indent=1) + "\n")
    return partial


def finished_row(task: EpisodeTask, agent: str) -> dict[str, Any] | None:
    """The CSV row of an episode an interrupted evaluation finished (its log, checked to be
    this agent's episode of these seeds), or None."""
    path = Path(task.log_path)
    if not path.is_file():
        return None
    try:
        log = read_log(path)
    except ValueError:
        return None
    m = log.meta
    same = (m["agent"], m["episode"], m["seed"], m["suite"]) == (
        agent,
        task.episode,
        task.seed,
        task.suite,
    )
    return csv_row(log, log.metrics()) if same else None


def publish(partial: Path, out: Path, marker: dict[str, Any]) -> list[Path]:
    """Move a finished evaluation from ``partial`` into ``out``, replacing the outputs of an
    earlier one (its ``logs/`` whole, so no other agent's logs stay) and keeping files that
    are not evaluation outputs; the completion marker is removed first and written last."""
    (out / COMPLETE_MARKER).unlink(missing_ok=True)
    files = []
    for name in OUTPUTS:
        target = out / name
        if target.is_dir():
            shutil.rmtree(target)
        elif target.exists():
            target.unlink()
        os.replace(partial / name, target)
        files += sorted(target.rglob("*.npz")) if target.is_dir() else [target]
    shutil.rmtree(partial)
    tmp = out / (COMPLETE_MARKER + ".tmp")
    tmp.write_text(json.dumps({"format": COMPLETE_FORMAT, **marker}, indent=1) + "\n")
    os.replace(tmp, out / COMPLETE_MARKER)
    return [*files, out / COMPLETE_MARKER]


def is_complete(out: str | Path) -> bool:
    """Whether ``out`` holds a finished evaluation (its completion marker)."""
    return (Path(out) / COMPLETE_MARKER).is_file()


def write_figures(out: Path, rows: Sequence[dict[str, Any]], agents: Sequence[str]) -> list[Path]:
    """The three figures of an evaluation, from its logs in ``out``."""
    from agents.figures import save_outcome_figure, save_paths_figure, save_profiles_figure

    chosen = figure_episodes(rows)
    logs = [[read_log(log_path(out, a, e)) for a in agents] for e in chosen]
    paths = [out / "paths.png", out / "profiles.png", out / "outcomes.png"]
    save_paths_figure(logs, paths[0])
    save_profiles_figure(logs, paths[1])
    save_outcome_figure(rows, paths[2])
    return paths


# -- the command -------------------------------------------------------------------------------
def add_evaluate_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``park-bench evaluate`` (pair with :func:`run_evaluate`)."""
    parser.add_argument(
        "--agents",
        default=None,
        metavar="LIST",
        help=f"comma-separated agents: {', '.join(BUILTIN_AGENTS)} or paths of SB3 policy "
        f".zip files (default: {','.join(DEFAULT_AGENTS)} and the policies listed, with their "
        "sha256, in the shipped results/policies/manifest.json). A policy named here that no "
        "manifest lists is loaded unverified: its weights are read without unpickling "
        "anything but tensors (torch.load weights_only=True), but name only files you trust",
    )
    parser.add_argument(
        "--suite", default=DEFAULT_SUITE, help=f"scene suite (default {DEFAULT_SUITE})"
    )
    parser.add_argument(
        "--episodes",
        type=int,
        default=DEFAULT_EPISODES,
        metavar="N",
        help=f"episodes per agent (default {DEFAULT_EPISODES})",
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="S",
        help="episode i uses eval_seed(S + i) (default 0)",
    )
    parser.add_argument(
        "--vehicle", default=DEFAULT_VEHICLE, help=f"vehicle preset (default {DEFAULT_VEHICLE})"
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=DEFAULT_OUT,
        metavar="DIR",
        help=f"output directory (default {DEFAULT_OUT})",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="W",
        help=f"worker processes (default min(2, cpu count); at most {MAX_WORKERS})",
    )
    parser.add_argument(
        "--resume",
        action="store_true",
        help=f"keep the episodes an interrupted evaluation into --out finished (in DIR/{PARTIAL})",
    )
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="local: a process pool (default); ray: episodes as Ray tasks (pip install "
        "'park_env[ray]'), on --workers CPUs of a local Ray or on the cluster at --address",
    )
    parser.add_argument(
        "--address",
        default=None,
        metavar="ADDR",
        help="a running Ray cluster (e.g. 10.0.0.1:6379 or 'auto'; with --backend ray)",
    )


def run_evaluate(args: argparse.Namespace) -> int:
    """Run ``park-bench evaluate``; returns the exit code (0 ok, 1 output error, 2 bad input)."""
    try:
        specs = default_agent_specs() if args.agents is None else parse_agent_list(args.agents)
        result = evaluate(
            specs,
            suite=args.suite,
            episodes=args.episodes,
            seed=args.seed,
            out_dir=args.out,
            vehicle=args.vehicle,
            workers=args.workers,
            resume=args.resume,
            backend=args.backend,
            address=args.address,
        )
    except ValueError as e:
        print(f"park-bench: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(
            f"park-bench: interrupted: {args.out} is as it was; the finished episodes are in "
            f"{args.out / PARTIAL} (--resume keeps them)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    except EpisodeFailures as e:
        print(
            f"park-bench: error: {e}; {args.out} is as it was, the finished episodes are in "
            f"{args.out / PARTIAL} (--resume runs the failed ones again)",
            file=sys.stderr,
        )
        return EXIT_EPISODES_FAILED
    except OSError as e:
        print(f"park-bench: error: cannot write output: {e}", file=sys.stderr)
        return EXIT_OUTPUT_ERROR
    print(f"wrote {len(result.files)} files to {result.out_dir}", file=sys.stderr)
    print(console_summary(result))
    return EXIT_OK


def console_summary(result: EvaluationResult) -> str:
    """A few lines for the terminal: each agent's successes and collisions and where the full
    tables are (``summary.md``; the per-episode CSV is beside it)."""
    agents = list(dict.fromkeys(str(r["agent"]) for r in result.rows))
    width = max((len(a) for a in agents), default=0)
    lines = []
    for agent in agents:
        rows = [r for r in result.rows if r["agent"] == agent]
        success = sum(int(float(r["success"])) for r in rows)
        collision = sum(int(float(r["collision"])) for r in rows)
        lines.append(
            f"{agent:<{width}}  success {success}/{len(rows)} ({100 * success / len(rows):.0f} %), "
            f"collision {collision}/{len(rows)}"
        )
    disagree = sum(1 for r in result.rows if not int(r["env_agrees"]))
    if disagree:
        lines.append(f"{disagree} episode(s) where the env's metrics disagree with the log")
    lines.append(f"tables with 95 % confidence intervals: {result.out_dir / 'summary.md'}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.evaluate``: the same options as ``park-bench evaluate``."""
    return run_standalone(
        "park-bench evaluate", __doc__, add_evaluate_arguments, run_evaluate, argv
    )


if __name__ == "__main__":
    sys.exit(main())
