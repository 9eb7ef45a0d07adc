"""The batched envs under episode turnover: episodes that end early (as a policy ends them),
resets read from a plan bank or planned (:mod:`park_env.envs.turnover` measures one case).

For every env id, N and regime (:data:`REGIMES`) a banked and a planned case from the same
scenes and actions; :func:`turnover_section` is the report's section, :func:`turnover_verdicts`
its target lines, :func:`replace_turnover` puts a new section into an existing report.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from agents.vector_bench.targets import (
    BATCHED_IDS,
    FREE,
    TARGET_FREE_RATE,
    TARGET_N,
    TARGET_TURNOVER_LIMIT,
    TARGET_TURNOVER_SHARE,
)
from park_env.envs.turnover import StepRun, TurnoverCase, measure
from park_env.plan_bank import BankSpec, PlanBank, load_or_build

# Turnover regimes: (driver, episode limit or None for the env's default)
REGIMES = (("random", None), ("fixed", 50), ("fixed", 200), ("fixed", None))
TURNOVER_SEEDS = {1: 3_000_000, 64: 3_100_000}  # else 2_000_000: every N its own scenes
TURNOVER_HEADING = "## Episode turnover"
TURNOVER_HEADER = ["env", "scenes", "driver", "episode_limit", "banked", "round", "steps_per_s"]
TURNOVER_HEADER += ["scene_steps", "episode_ends", "mean_episode", "reset_s", "resets"]
TURNOVER_HEADER += ["planned", "dynamics_s"]


def turnover_steps(n: int, limit: int | None) -> tuple[int, int]:
    """(warm-up, timed) steps of a case: a warm-up of one episode limit (at most 200) puts the
    scenes' episodes out of step; small batches step longer to time enough scene steps."""
    warmup = min(limit or 200, 200)
    return warmup, max(2 * warmup, 20_000 // n)


def turnover_seed(n: int) -> int:
    return TURNOVER_SEEDS.get(n, 2_000_000)


def episodes_per_scene(n: int) -> int:
    """Bank episodes per scene: enough for the shortest regime's steps, with a margin (fixed
    actions mostly end near the limit; any further episode is planned and counted)."""
    need = 0
    for _, limit in REGIMES:
        warmup, timed = turnover_steps(n, limit)
        mean = 0.75 * min(limit or 240, 240)
        need = max(need, math.ceil((warmup + timed) / mean))
    return need + 1


def turnover_banks(
    sizes: list[int], root: Path, workers: int | None
) -> dict[int, tuple[PlanBank, float, float]]:
    """The bank of each size's scenes, built cold into ``root``, then opened again (warm):
    (bank, build s, warm open s)."""
    out = {}
    for n in sizes:
        spec = BankSpec(
            "romeo-4r",
            "standard",
            range(turnover_seed(n), turnover_seed(n) + n),
            episodes_per_scene(n),
        )
        start = time.perf_counter()
        load_or_build(spec, root, workers)
        cold = time.perf_counter() - start
        start = time.perf_counter()
        bank = load_or_build(spec, root, workers)
        out[n] = (bank, cold, time.perf_counter() - start)
        print(
            f"bank N = {n}: {len(bank)} episodes, built in {cold:.1f} s, "
            f"opened again in {out[n][2] * 1e3:.1f} ms",
            flush=True,
        )
    return out


@dataclass
class TurnoverBench:
    case: TurnoverCase
    runs: list[StepRun] = field(default_factory=list)

    @property
    def best(self) -> StepRun:
        return max(self.runs, key=lambda r: r.rate)


def measure_turnover(
    env_ids: list[str],
    sizes: list[int],
    banks: dict[int, tuple[PlanBank, float, float]],
    repeats: int,
) -> list[TurnoverBench]:
    items = [
        TurnoverBench(TurnoverCase(env_id, n, driver, limit, banked))
        for env_id in env_ids
        for n in sizes
        for driver, limit in REGIMES
        for banked in (True, False)
    ]
    for r in range(repeats):
        for b in items:
            c = b.case
            warmup, timed = turnover_steps(c.n, c.episode_limit)
            b.runs.append(measure(c, banks[c.n][0], turnover_seed(c.n), warmup, timed))
            run = b.runs[-1]
            print(
                f"turnover round {r + 1}/{repeats} {c.env_id} N = {c.n} {c.driver} "
                f"limit {c.episode_limit} {'banked' if c.banked else 'planned'}: "
                f"{run.rate:,.0f} steps/s, episodes {run.mean_episode:.0f} steps, "
                f"reset {run.reset_cost * 1e6:.0f} us/scene",
                flush=True,
            )
    return items


def turnover_pairs(items: list[TurnoverBench]) -> list[tuple[TurnoverBench, TurnoverBench]]:
    """(banked, planned) of every case."""
    planned = {replace(b.case, banked=True): b for b in items if not b.case.banked}
    return [(b, planned[b.case]) for b in items if b.case.banked]


def random_reference(items: list[TurnoverBench], case: TurnoverCase) -> TurnoverBench:
    """The banked random-action, default-limit case of the same env and N."""
    key = replace(case, driver="random", episode_limit=None, banked=True)
    return next(b for b in items if b.case == key)


def number(value: float, spec: str) -> str:
    """``value`` formatted, or a dash where nothing was measured (no episode ended)."""
    return "–" if math.isnan(value) else format(value, spec)


def limit_name(limit: int | None) -> str:
    return "default" if limit is None else str(limit)


def turnover_table(items: list[TurnoverBench]) -> str:
    lines = [
        "| env | N | actions | episode limit | mean episode, steps | planned: steps/s "
        "| planned: reset per scene, ms | banked: steps/s | banked: reset per scene, µs "
        "| banked: steps/s outside resets | banked: steps/s of the dynamics alone "
        "| banked / planned | banked / random actions | resets planned in the banked run |",
        "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for banked, planned in turnover_pairs(items):
        c, b, p = banked.case, banked.best, planned.best
        share = b.rate / random_reference(items, c).best.rate
        lines.append(
            f"| {c.env_id.removeprefix('park_env/')} | {c.n} | {c.driver} "
            f"| {limit_name(c.episode_limit)} "
            f"| {number(b.mean_episode, '.0f')} | {p.rate:,.0f} "
            f"| {number(p.reset_cost * 1e3, '.2f')} | {b.rate:,.0f} "
            f"| {number(b.reset_cost * 1e6, '.0f')} | {b.rate_between_resets:,.0f} "
            f"| {b.dynamics_rate:,.0f} | {b.rate / p.rate:.2f}× | {share:.0%} "
            f"| {b.planned} |"
        )
    return "\n".join(lines)


def turnover_verdicts(items: list[TurnoverBench]) -> list[str]:
    out = []
    for banked, _ in turnover_pairs(items):
        c = banked.case
        if c.n != TARGET_N or c.driver != "fixed" or c.episode_limit != TARGET_TURNOVER_LIMIT:
            continue
        b, reference = banked.best, random_reference(items, c).best
        share = b.rate / reference.rate
        met = "meets" if share >= TARGET_TURNOVER_SHARE else "misses"
        why = ""
        if share < TARGET_TURNOVER_SHARE:
            # Where the rest goes: the resets' share of the step calls' time, and the rate of
            # the other work (stepping, observations, the ended episodes' infos).
            why = (
                f" by {(TARGET_TURNOVER_SHARE - share) * 100:.0f} percentage points: resets take "
                f"{b.reset_seconds / b.seconds:.0%} of the step calls' time, and outside them "
                f"it steps at {b.rate_between_resets / reference.rate:.0%} of the random-action "
                "rate (stepping, observations and infos, those of the ended episodes included); "
                "the dynamics alone (the batch's step: the kernel and its rewards) run at "
                f"{b.dynamics_rate / reference.dynamics_rate:.0%} of their random-action rate"
            )
        out.append(
            f"* `{c.env_id}` at N = {TARGET_N}, episodes of {b.mean_episode:.0f} steps "
            f"(limit {TARGET_TURNOVER_LIMIT}): {b.rate:,.0f} steps/s, {share:.0%} of "
            f"its random-action rate in this run: it {met} the target of "
            f"{TARGET_TURNOVER_SHARE:.0%}{why}."
        )
        if c.env_id == FREE:
            met = "meets" if banked.best.rate >= TARGET_FREE_RATE else "misses"
            out.append(
                f"* The free env there: {banked.best.rate:,.0f} steps/s, it {met} the target "
                f"of {TARGET_FREE_RATE:,.0f} steps/s (on this machine and load)."
            )
    return out


def turnover_section(
    items: list[TurnoverBench], banks: dict[int, tuple[PlanBank, float, float]], repeats: int
) -> list[str]:
    built = ", ".join(
        f"N = {n}: {len(b):,} episodes ({b.spec.episodes} per scene) built in {cold:.1f} s, "
        f"opened again in {warm * 1e3:.1f} ms"
        for n, (b, cold, warm) in banks.items()
    )
    return [
        "## Episode turnover: resets read from a plan bank or planned",
        "",
        "Random actions seldom end an episode before its limit. Here episodes end as a policy",
        "ends them: `fixed` holds one action per scene for its whole episode (drawn at its",
        "start: speed 5-50 % of the top speed either way, any steering rate), which drives off",
        "and mostly collides; with an episode limit of 50 or 200 steps (config",
        "`max_episode_steps`) or the env's default. `random` is fresh uniform actions at the",
        "default limit, the figure of the table above. Each case is run twice, from the same",
        "scenes and actions: *planned* plans every reset (as without a bank), *banked* reads",
        "the resets' scenes and plans from a plan bank (`park_env.plan_bank`), the same",
        "episodes. Scenes are seeded per N; a warm-up of one episode limit (at most 200 steps)",
        "puts their episodes out of step, then "
        "max(2 × warm-up, 20 000 / N) steps are timed; the reset at construction is not timed.",
        "Reset per scene: time spent drawing and starting episodes (inside `step`) per episode",
        "started; steps/s outside resets: the rate of the rest of the step calls' time (the",
        "stepping, observations and infos of the same run); steps/s of the dynamics alone: the",
        "rate of the batch's step (the kernel that moves the vehicles, checks collisions and",
        "computes rewards), what the actions drive whatever resets cost. Banked / random",
        "actions: against the banked `random` row of the same env and N.",
        f"Best of {repeats} round-robin rounds (every round in `turnover.csv`).",
        "",
        f"Plan banks, built cold into an empty cache with one worker per core: {built}.",
        "",
        turnover_table(items),
        "",
    ]


def regenerated_section(
    items: list[TurnoverBench],
    banks: dict[int, tuple[PlanBank, float, float]],
    repeats: int,
    command: str,
    commit: str,
    load: tuple[tuple[float, ...], tuple[float, ...]],
) -> list[str]:
    """:func:`turnover_section` with a note that it alone was measured again by ``command``
    (its figures are not comparable with the other sections')."""
    section = turnover_section(items, banks, repeats)
    load_start, load_end = load
    section.insert(
        2,
        f"This section alone regenerated by `{command}` (commit {commit}; load average (1, 5, "
        f"15 min) {', '.join(f'{x:.1f}' for x in load_start)} at its start and "
        f"{', '.join(f'{x:.1f}' for x in load_end)} at its end: compare ratios measured in "
        "this section, not its absolute figures with other sections).\n",
    )
    return section


def replace_turnover(report: str, section: list[str], verdict_lines: list[str]) -> str:
    """``report`` with its turnover section replaced by ``section`` and its turnover target
    lines (those :func:`turnover_verdicts` writes) by ``verdict_lines``."""
    start = report.find(TURNOVER_HEADING)
    if start < 0:
        raise ValueError("the report has no turnover section to replace")
    end = report.find("\n## ", start + len(TURNOVER_HEADING))
    report = report[:start] + "\n".join(section).rstrip("\n") + "\n" + report[end:]
    lines = report.split("\n")
    turnover_ids = tuple(f"* `{env_id}` at N = {TARGET_N}, episodes" for env_id in BATCHED_IDS)
    old = [
        k
        for k, line in enumerate(lines)
        if line.startswith(turnover_ids) or line.startswith("* The free env there:")
    ]
    if not old:
        raise ValueError("the report has no turnover target lines to replace")
    lines[old[0] : old[-1] + 1] = verdict_lines
    return "\n".join(lines)


def turnover_rows(turnover: list[TurnoverBench]) -> list[list[Any]]:
    """The rows of ``turnover.csv`` (header :data:`TURNOVER_HEADER`): every round of every
    case."""
    rows = []
    for t in turnover:
        c = t.case
        for i, r in enumerate(t.runs):
            row = [c.env_id, c.n, c.driver, limit_name(c.episode_limit), c.banked, i + 1]
            values = [f"{r.rate:.1f}", r.scene_steps, r.episode_ends]
            values += [f"{r.mean_episode:.1f}", f"{r.reset_seconds:.4f}", r.resets]
            rows.append([*row, *values, r.planned, f"{r.dynamics_seconds:.4f}"])
    return rows
