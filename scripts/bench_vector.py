"""Batched vector env throughput: env steps per second and SB3 PPO training steps per second.

Env steps per second, all in this one process: highway-env's ``parking-v0``, the single env
``park_env/ParallelParking-v0`` and :class:`park_env.envs.vector.ParkingVecEnv` with N scenes
(``--sizes``, default 1, 64, 1024, 8192). Every env simulates 0.1 s per step: ours at
``policy_frequency`` 10 (the default), ``parking-v0`` configured to ``policy_frequency`` 10 and
``simulation_frequency`` 10. Actions are uniform in [-1, 1] from a seeded generator. Only the
step calls are timed: the reset at construction is excluded (and reported: a reset plans every
scene), the resets after an episode end (autoresets, inside the vector env's step) are
included. Each env is stepped in ``--repeats`` round-robin rounds of ``--seconds`` of stepping
each, so that load from other jobs on the machine spreads over all envs alike; the best round
is reported.

PPO training steps per second: SB3 ``PPO("MlpPolicy")`` (default network, two hidden layers of
64 for policy and value) on the single env under ``SubprocVecEnv`` (one worker process per env;
``--subproc-envs``, default 2 and 8) against PPO on ``ParkingVecEnv`` (``--ppo-vec-envs``,
default 64 scenes), with the same samples per update ``n_envs × n_steps`` (``--samples``,
default 2048), the same minibatch size (``--batch-sizes``, default SB3's 64 and the shipped
training configs' 2048) and epochs (SB3's 10), for ``--ppo-timesteps`` timesteps (default
20480, ten updates). The wall time of ``learn()`` is measured (construction excluded), and,
by a callback, the part spent collecting rollouts (env steps and policy inference); the rest is
the gradient updates, which are the same work for every set-up. Best of ``--ppo-repeats``
round-robin runs.

Run from the repository root: ``python scripts/bench_vector.py`` (writes ``results/vector/``:
``bench.md``, ``env_steps.csv``, ``ppo.csv``); about 5-6 minutes with the defaults on two cores.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import platform
import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import highway_env  # registers parking-v0; its version goes into the report
import numpy as np
import stable_baselines3
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import SubprocVecEnv, VecEnv

import park_env  # noqa: F401  (registers the env ids)
from agents.provenance import git_sha
from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.envs.turnover import StepRun, TurnoverCase, measure
from park_env.envs.vector import ParkingVecEnv
from park_env.plan_bank import BankSpec, PlanBank, load_or_build

FREE = "park_env/ParallelParking-v0"
SEED = 2008
HIGHWAY_CONFIG = {"policy_frequency": 10, "simulation_frequency": 10}
BASELINE = "highway-env parking-v0"
SINGLE = f"{FREE} (single env)"
TARGET_ENV_RATIO = 1000.0  # ParkingVecEnv at N = TARGET_N against parking-v0
TARGET_N = 1024
TARGET_PPO_RATIO = 3.0  # PPO on ParkingVecEnv against PPO on SubprocVecEnv
BATCHED_IDS = (FREE, "park_env/ParallelParkingTrack-v0", "park_env/ParallelParkingResidual-v0")
# Turnover regimes: (driver, episode limit or None for the env's default)
REGIMES = (("random", None), ("fixed", 50), ("fixed", 200), ("fixed", None))
TARGET_TURNOVER_SHARE = 0.8  # banked, fixed actions, limit 200, against random actions
TARGET_TURNOVER_LIMIT = 200
TARGET_FREE_RATE = 200_000.0
TURNOVER_SEEDS = {1: 3_000_000, 64: 3_100_000}  # else 2_000_000: every N its own scenes
PPO_SHORT_SEED = 4_000_000


# -- env steps per second ------------------------------------------------------------------------
@dataclass
class EnvBench:
    """One env under measurement: ``step_fn(env, actions)`` steps it with actions ``(n, 2)``
    and returns the number of episodes that ended (and were reset) in the step."""

    name: str
    n: int
    dt: float  # simulated s per step
    episode_steps: int  # the episode limit, steps
    env: Any
    step_fn: Callable[[Any, np.ndarray], int]
    reset_seconds: float  # the reset at construction (every scene)
    rounds: list[tuple[float, int, int]] = field(default_factory=list)  # steps/s, steps, ends
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(SEED))

    def run(self, seconds: float, record: bool = True) -> None:
        """Step for about ``seconds`` of timed stepping; record the rate (env steps per s)."""
        stepping, steps, ends = 0.0, 0, 0
        while stepping < seconds:
            actions = self.rng.uniform(-1.0, 1.0, (self.n, 2)).astype(np.float32)
            start = time.perf_counter()
            ends += self.step_fn(self.env, actions)
            stepping += time.perf_counter() - start
            steps += self.n
        if record:
            self.rounds.append((steps / stepping, steps, ends))

    @property
    def best_round(self) -> tuple[float, int, int]:
        return max(self.rounds)

    @property
    def best(self) -> float:
        return self.best_round[0]

    @property
    def amortised(self) -> float:
        """Steps/s if every scene also paid one reset (as timed at construction) per episode
        limit: what a long run converges to when episodes run to the limit."""
        reset_per_step = self.reset_seconds / self.n / self.episode_steps
        return 1.0 / (1.0 / self.best + reset_per_step)

    def release(self) -> None:
        """Drop the env (a vector env of many scenes holds much memory)."""
        self.env.close()
        self.env = None


def single_env_bench(name: str, env: gym.Env) -> EnvBench:
    start = time.perf_counter()
    env.reset(seed=SEED)
    reset_seconds = time.perf_counter() - start
    u: Any = env.unwrapped
    if isinstance(u, ParallelParkingEnv):
        dt, limit = u.task.dt, u.task.max_episode_steps
    else:  # highway-env: the episode lasts "duration" simulated seconds
        dt = 1.0 / float(u.config["policy_frequency"])
        limit = round(float(u.config["duration"]) / dt)
    return EnvBench(name, 1, dt, limit, env, single_step, reset_seconds)


def single_step(env: gym.Env, actions: np.ndarray) -> int:
    _, _, terminated, truncated, _ = env.step(actions[0])
    if terminated or truncated:
        env.reset()
        return 1
    return 0


def vec_step(venv: ParkingVecEnv, actions: np.ndarray) -> int:
    return int(venv.step(actions)[2].sum())


def vec_env_bench(n: int) -> EnvBench:
    venv = ParkingVecEnv(FREE, n)
    venv.seed(SEED)
    start = time.perf_counter()
    venv.reset()
    reset_seconds = time.perf_counter() - start
    task = venv.scenes.batch.task
    name = f"ParkingVecEnv N = {n}"
    return EnvBench(name, n, task.dt, task.max_episode_steps, venv, vec_step, reset_seconds)


def env_benches(sizes: list[int]) -> list[EnvBench]:
    # The suite's one-shot limit is computed once per vehicle and cached; a throw-away reset
    # fills the cache so that no timed reset pays for it.
    gym.make(FREE).reset(seed=0)
    out = [
        single_env_bench(BASELINE, gym.make("parking-v0", config=HIGHWAY_CONFIG)),
        single_env_bench(SINGLE, gym.make(FREE)),
    ]
    for n in sizes:
        out.append(vec_env_bench(n))
        print(f"{out[-1].name}: reset {out[-1].reset_seconds:.2f} s", flush=True)
    return out


def measure_envs(items: list[EnvBench], seconds: float, repeats: int) -> None:
    for b in items:
        b.run(0.2, record=False)  # warm-up: caches, first-call costs
    for r in range(repeats):
        for b in items:
            b.run(seconds)
        print(f"env round {r + 1}/{repeats}: " + ", ".join(f"{b.best:,.0f}" for b in items))


# -- turnover: episodes that end early, resets read from a plan bank or planned -----------------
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


# -- PPO training steps per second --------------------------------------------------------------
class PhaseTimer(BaseCallback):
    """Wall time spent collecting rollouts (env steps and policy inference)."""

    def __init__(self) -> None:
        super().__init__()
        self.rollout_seconds = 0.0
        self._start = 0.0

    def _on_rollout_start(self) -> None:
        self._start = time.perf_counter()

    def _on_rollout_end(self) -> None:
        self.rollout_seconds += time.perf_counter() - self._start

    def _on_step(self) -> bool:
        return True


def make_single_env() -> gym.Env:
    return gym.make(FREE)


@dataclass
class PPOBench:
    setup: str  # "SubprocVecEnv" or "ParkingVecEnv"
    n_envs: int
    n_steps: int
    batch_size: int
    runs: list[tuple[float, float, int]] = field(default_factory=list)  # learn s, rollout s, steps
    episode_limit: int | None = None  # None: the env's default
    bank: PlanBank | None = None
    scene_seed: int = 0  # scenes of run r: scene_seed + r + i

    def make_env(self) -> VecEnv:
        if self.setup == "SubprocVecEnv":
            return SubprocVecEnv([make_single_env] * self.n_envs, start_method="fork")
        config = {} if self.episode_limit is None else {"max_episode_steps": self.episode_limit}
        return ParkingVecEnv(FREE, self.n_envs, config, plan_bank=self.bank)

    def run(self, timesteps: int, seed: int) -> None:
        env = self.make_env()
        model = PPO(
            "MlpPolicy",
            env,
            n_steps=self.n_steps,
            batch_size=self.batch_size,
            seed=seed,
            device="cpu",
        )
        env.seed(self.scene_seed + seed)  # after the model's seeding, which reseeds the env
        timer = PhaseTimer()
        start = time.perf_counter()
        model.learn(timesteps, callback=timer)
        seconds = time.perf_counter() - start
        env.close()
        self.runs.append((seconds, timer.rollout_seconds, model.num_timesteps))

    @property
    def name(self) -> str:
        if self.episode_limit is None:
            return f"{self.setup} × {self.n_envs}"
        how = "banked" if self.bank is not None else "planned"
        return f"{self.setup} × {self.n_envs}, episodes ≤ {self.episode_limit} steps, {how}"

    @property
    def best(self) -> tuple[float, float, int]:
        return min(self.runs, key=lambda r: r[0] / r[2])

    @property
    def rate(self) -> float:
        seconds, _, steps = self.best
        return steps / seconds

    @property
    def rollout_rate(self) -> float:
        _, rollout, steps = self.best
        return steps / rollout


def ppo_benches(
    subproc_envs: list[int], vec_envs: list[int], samples: int, batch_sizes: list[int]
) -> list[PPOBench]:
    out = []
    for batch in batch_sizes:
        for n in subproc_envs:
            out.append(PPOBench("SubprocVecEnv", n, samples // n, batch))
        for n in vec_envs:
            out.append(PPOBench("ParkingVecEnv", n, samples // n, batch))
    for b in out:
        if b.n_envs * b.n_steps != samples:
            raise ValueError(f"--samples {samples} is not a multiple of n_envs {b.n_envs}")
    return out


def short_episode_ppo_benches(
    n: int, samples: int, batch_size: int, limit: int, timesteps: int, repeats: int, root: Path
) -> list[PPOBench]:
    """PPO on ``n`` batched scenes whose episodes end at ``limit`` steps, resets planned and
    read from a plan bank of the runs' scenes (built here, cold)."""
    per_scene = math.ceil(timesteps / n / limit * 1.25) + 2
    seeds = range(PPO_SHORT_SEED, PPO_SHORT_SEED + n + repeats)
    bank = load_or_build(BankSpec("romeo-4r", "standard", seeds, per_scene), root)
    return [
        PPOBench("ParkingVecEnv", n, samples // n, batch_size, [], limit, b, PPO_SHORT_SEED)
        for b in (None, bank)
    ]


def measure_ppo(items: list[PPOBench], timesteps: int, repeats: int) -> None:
    for r in range(repeats):
        for b in items:
            b.run(timesteps, seed=r)
            seconds, rollout, steps = b.runs[-1]
            print(
                f"PPO round {r + 1}/{repeats} {b.name} batch {b.batch_size}: "
                f"{steps / seconds:,.0f} steps/s (rollouts {rollout:.1f} of {seconds:.1f} s)",
                flush=True,
            )


# -- report -------------------------------------------------------------------------------------
def env_table(items: list[EnvBench]) -> str:
    base = next(b for b in items if b.name == BASELINE).best
    single = next(b for b in items if b.name == SINGLE).best
    lines = [
        "| env | scenes per call | reset at construction, s | episode limit, steps "
        "| env steps/s (best round) | episode ends in that round | × parking-v0 | × single env "
        "| env steps/s, resets amortised |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for b in items:
        _, _, ends = b.best_round
        lines.append(
            f"| {b.name} | {b.n} | {b.reset_seconds:.3g} | {b.episode_steps} | {b.best:,.0f} "
            f"| {ends:,} | {b.best / base:,.1f}× | {b.best / single:,.1f}× | {b.amortised:,.0f} |"
        )
    return "\n".join(lines)


def ppo_table(items: list[PPOBench]) -> str:
    lines = [
        "| set-up | n_envs × n_steps | batch size | learn() s (best) | of which rollouts, s "
        "| training steps/s | rollout steps/s | × best SubprocVecEnv |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for b in items:
        seconds, rollout, _ = b.best
        base = best_subproc(items, b.batch_size).rate
        lines.append(
            f"| {b.name} | {b.n_envs} × {b.n_steps} | {b.batch_size} | {seconds:.1f} "
            f"| {rollout:.1f} | {b.rate:,.0f} | {b.rollout_rate:,.0f} | {b.rate / base:.2f}× |"
        )
    return "\n".join(lines)


def best_subproc(items: list[PPOBench], batch_size: int) -> PPOBench:
    return max(
        (b for b in items if b.setup == "SubprocVecEnv" and b.batch_size == batch_size),
        key=lambda b: b.rate,
    )


def verdicts(envs: list[EnvBench], ppo: list[PPOBench]) -> list[str]:
    out = []
    baseline = next(b for b in envs if b.name == BASELINE)
    target = next((b for b in envs if b.n == TARGET_N and b.name != SINGLE), None)
    if target is not None:
        ratio = target.best / baseline.best
        met = "meets" if ratio >= TARGET_ENV_RATIO else "does not meet"
        median = statistics.median(r[0] for r in target.rounds) / statistics.median(
            r[0] for r in baseline.rounds
        )
        out.append(
            f"* Env steps: `ParkingVecEnv` at N = {TARGET_N} runs {ratio:,.0f}× highway-env "
            f"`parking-v0` in one process (best rounds): it {met} the target of "
            f"{TARGET_ENV_RATIO:,.0f}×. Median rounds: {median:,.0f}×; with resets amortised: "
            f"{target.amortised / baseline.amortised:,.0f}×."
        )
    for batch in sorted({b.batch_size for b in ppo}):
        base_ppo = best_subproc(ppo, batch)
        for b in ppo:
            if b.setup != "ParkingVecEnv" or b.batch_size != batch or b.episode_limit:
                continue
            ratio = b.rate / base_ppo.rate
            met = "meets" if ratio >= TARGET_PPO_RATIO else "does not meet"
            out.append(
                f"* PPO, batch size {batch}: {b.name} trains at {ratio:.2f}× the faster "
                f"SubprocVecEnv set-up ({base_ppo.name}): it {met} the target of "
                f"{TARGET_PPO_RATIO:g}×. Rollouts alone: "
                f"{b.rollout_rate / base_ppo.rollout_rate:.1f}×."
            )
    return out


def git_commit() -> str:
    return git_sha(short=True) or "unknown"


def short_ppo_lines(ppo: list[PPOBench]) -> list[str]:
    short = [b for b in ppo if b.episode_limit is not None]
    planned = {(b.n_envs, b.batch_size): b for b in short if b.bank is None}
    out = []
    for b in short:
        if b.bank is None:
            continue
        p = planned[(b.n_envs, b.batch_size)]
        out.append(
            f"* PPO with episodes of at most {b.episode_limit} steps, {b.name.split(',')[0]}, "
            f"batch size {b.batch_size}: {b.rate:,.0f} training steps/s with the plan bank, "
            f"{p.rate:,.0f} planning every reset ({b.rate / p.rate:.2f}×; rollouts "
            f"{b.rollout_rate / p.rollout_rate:.1f}×)."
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


def report(
    envs: list[EnvBench],
    ppo: list[PPOBench],
    turnover: list[TurnoverBench],
    banks: dict[int, tuple[PlanBank, float, float]],
    args: argparse.Namespace,
    load: tuple[tuple[float, ...], tuple[float, ...]],
    command: str,
    commit: str,
) -> str:
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    lines = [
        "# Batched vector env throughput",
        "",
        f"Generated by `{command}`.",
        "",
        "## Env steps per second (one process)",
        "",
        "Every env simulates 0.1 s per step: park_env at its default `policy_frequency` 10",
        "(romeo-4r, `standard` suite, default episode limit), highway-env `parking-v0`",
        "configured to `policy_frequency` = 10 and `simulation_frequency` = 10. Uniformly",
        "random actions in [-1, 1] from a seeded generator. One env step is one scene advanced",
        "by 0.1 s, so a vector step of N scenes counts N.",
        "",
        "Only step calls are timed. The reset at construction is excluded (its own column: a",
        "reset plans every scene). Resets after an episode end are included: the vector env",
        "autoresets inside `step`, the single envs are reset inside the timed loop; the episode",
        "ends column says how many fell into the reported round. Random actions seldom end an",
        "episode before its limit, and all scenes of a vector env start together, so a vector",
        "env's autoresets come in one burst at the limit that a short round mostly misses; the",
        "last column charges every scene one reset (as timed at construction) per episode limit,",
        "what a long run converges to.",
        "",
        f"Best of {args.repeats} round-robin rounds of {args.seconds:g} s of stepping per env",
        "(the machine is shared with other jobs; every round is in `env_steps.csv`).",
        "",
        env_table(envs),
        "",
    ]
    if turnover:
        lines += turnover_section(turnover, banks, args.turnover_repeats)
    if ppo:
        lines += [
            "## PPO training steps per second",
            "",
            'SB3 `PPO("MlpPolicy")` with its default network (64-64 for policy and value), on',
            f"`{FREE}` at its defaults; the single env under `SubprocVecEnv` (one worker process",
            "per env, fork) against `ParkingVecEnv` in the training process, with the same",
            f"samples per update (n_envs × n_steps = {args.samples}), minibatch size and SB3's",
            f"other defaults (10 epochs); {args.ppo_timesteps} timesteps per run, on the CPU,",
            f"{args.torch_threads} torch thread(s). Wall time of `learn()` (its initial reset",
            "included, construction excluded); rollouts = env steps and policy inference, the",
            "rest is the gradient updates, the same work in every set-up. Best of",
            f"{args.ppo_repeats} round-robin runs.",
            "",
            ppo_table(ppo),
            "",
        ]
    lines += ["## Targets", "", *verdicts(envs, ppo), *turnover_verdicts(turnover)]
    lines += [*short_ppo_lines(ppo), ""]
    lines += [
        "## Machine",
        "",
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs ({cores} usable "
        f"by this process), shared with other jobs: load average (1, 5, 15 min) "
        f"{', '.join(f'{x:.1f}' for x in load[0])} at the start and "
        f"{', '.join(f'{x:.1f}' for x in load[1])} at the end. Python "
        f"{platform.python_version()}, numpy {np.__version__}, torch {torch.__version__}, "
        f"gymnasium {gym.__version__}, highway-env {highway_env.__version__}, "
        f"stable-baselines3 {stable_baselines3.__version__}; commit {commit}.",
        "",
    ]
    return "\n".join(lines)


def write_env_steps_csv(out: Path, envs: list[EnvBench]) -> None:
    with (out / "env_steps.csv").open("w", newline="") as f:
        w = csv.writer(f)
        head = ["env", "scenes", "sim_dt_s", "episode_limit", "reset_s", "round"]
        w.writerow([*head, "steps_per_s", "timed_steps", "episode_ends"])
        for e in envs:
            for i, (rate, steps, ends) in enumerate(e.rounds):
                row: list[Any] = [e.name, e.n, e.dt, e.episode_steps, f"{e.reset_seconds:.4f}"]
                w.writerow([*row, i + 1, f"{rate:.1f}", steps, ends])


def turnover_only(
    args: argparse.Namespace, command: str, load_start: tuple[float, ...], commit: str
) -> None:
    """Measure the turnover section alone and put it, with its target lines, into the report
    in place of the old ones (the other sections stand as they were measured)."""
    report_path = args.out / "bench.md"
    if not report_path.exists():
        raise SystemExit(f"--turnover-only replaces a section of {report_path}, which is missing")
    with tempfile.TemporaryDirectory(prefix="park_env_bank_") as cache:
        banks = turnover_banks(args.turnover_sizes, Path(cache), args.bank_workers)
        items = measure_turnover(
            args.turnover_envs, args.turnover_sizes, banks, args.turnover_repeats
        )
        section = turnover_section(items, banks, args.turnover_repeats)
    load_end = os.getloadavg()
    section.insert(
        2,
        f"This section alone regenerated by `{command}` (commit {commit}; load average (1, 5, "
        f"15 min) {', '.join(f'{x:.1f}' for x in load_start)} at its start and "
        f"{', '.join(f'{x:.1f}' for x in load_end)} at its end: compare ratios measured in "
        "this section, not its absolute figures with other sections).\n",
    )
    text = replace_turnover(report_path.read_text(), section, turnover_verdicts(items))
    report_path.write_text(text)
    write_csvs(args.out, [], [], items, env_steps=False)
    print("\n".join(section))
    print("\n".join(turnover_verdicts(items)))


TURNOVER_HEADING = "## Episode turnover"


def replace_turnover(report: str, section: list[str], verdict_lines: list[str]) -> str:
    """``report`` with its turnover section replaced by ``section`` and its turnover target
    lines (those :func:`turnover_verdicts` writes) by ``verdict_lines``."""
    start = report.find(TURNOVER_HEADING)
    if start < 0:
        raise SystemExit("the report has no turnover section to replace")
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
        raise SystemExit("the report has no turnover target lines to replace")
    lines[old[0] : old[-1] + 1] = verdict_lines
    return "\n".join(lines)


def write_csvs(
    out: Path,
    envs: list[EnvBench],
    ppo: list[PPOBench],
    turnover: list[TurnoverBench],
    env_steps: bool = True,
) -> None:
    """The rounds of every measurement, a CSV per section (``env_steps``: also the env steps
    section's, which a turnover-only run leaves as it was)."""
    if env_steps:
        write_env_steps_csv(out, envs)
    if turnover:
        with (out / "turnover.csv").open("w", newline="") as f:
            w = csv.writer(f)
            head = ["env", "scenes", "driver", "episode_limit", "banked", "round", "steps_per_s"]
            more = ["scene_steps", "episode_ends", "mean_episode", "reset_s", "resets", "planned"]
            w.writerow([*head, *more, "dynamics_s"])
            for t in turnover:
                c = t.case
                for i, r in enumerate(t.runs):
                    row = [c.env_id, c.n, c.driver, limit_name(c.episode_limit), c.banked, i + 1]
                    values = [f"{r.rate:.1f}", r.scene_steps, r.episode_ends]
                    values += [f"{r.mean_episode:.1f}", f"{r.reset_seconds:.4f}", r.resets]
                    w.writerow([*row, *values, r.planned, f"{r.dynamics_seconds:.4f}"])
    if not ppo:
        return
    with (out / "ppo.csv").open("w", newline="") as f:
        w = csv.writer(f)
        head = ["setup", "n_envs", "n_steps", "batch_size", "episode_limit", "banked", "run"]
        w.writerow([*head, "learn_s", "rollout_s", "steps"])
        for b in ppo:
            for i, (seconds, rollout, steps) in enumerate(b.runs):
                times = [f"{seconds:.3f}", f"{rollout:.3f}"]
                kind = [b.setup, b.n_envs, b.n_steps, b.batch_size]
                kind += [limit_name(b.episode_limit), b.bank is not None]
                w.writerow([*kind, i + 1, *times, steps])


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/vector"))
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 64, 1024, 8192])
    parser.add_argument("--seconds", type=float, default=1.5, help="stepping per env per round")
    parser.add_argument("--repeats", type=int, default=3, help="env rounds (best kept)")
    parser.add_argument("--ppo-timesteps", type=int, default=20480)
    parser.add_argument("--ppo-repeats", type=int, default=2, help="PPO runs (best kept)")
    parser.add_argument("--subproc-envs", type=int, nargs="+", default=[2, 8])
    parser.add_argument("--ppo-vec-envs", type=int, nargs="+", default=[64])
    parser.add_argument("--samples", type=int, default=2048, help="n_envs × n_steps per update")
    parser.add_argument("--batch-sizes", type=int, nargs="+", default=[64, 2048])
    parser.add_argument("--torch-threads", type=int, default=1)
    parser.add_argument("--no-ppo", action="store_true", help="env steps only")
    parser.add_argument("--turnover-envs", nargs="+", default=list(BATCHED_IDS))
    parser.add_argument("--turnover-sizes", type=int, nargs="+", default=[1, 64, TARGET_N])
    parser.add_argument("--turnover-repeats", type=int, default=2, help="rounds (best kept)")
    parser.add_argument("--bank-workers", type=int, default=None, help="default: one per core")
    parser.add_argument("--ppo-short-limit", type=int, default=50, help="short episodes, steps")
    parser.add_argument("--no-turnover", action="store_true", help="no turnover section")
    parser.add_argument(
        "--turnover-only",
        action="store_true",
        help="measure the turnover section only and replace it (and its target lines) in the "
        "existing report, keeping the other sections",
    )
    args = parser.parse_args(argv)
    positive = ("seconds", "repeats", "ppo_timesteps", "ppo_repeats", "samples", "torch_threads")
    for name in (*positive, "turnover_repeats", "ppo_short_limit"):
        if getattr(args, name) <= 0:
            parser.error(f"--{name.replace('_', '-')} must be > 0, got {getattr(args, name)}")
    if args.turnover_only and args.no_turnover:
        parser.error("--turnover-only and --no-turnover exclude each other")
    torch.set_num_threads(args.torch_threads)
    args.out.mkdir(parents=True, exist_ok=True)
    command = " ".join(["python scripts/bench_vector.py", *(argv or [])])
    load_start = os.getloadavg()
    commit = git_commit()
    if args.turnover_only:
        turnover_only(args, command, load_start, commit)
        return

    envs = env_benches(args.sizes)
    measure_envs(envs, args.seconds, args.repeats)
    for b in envs:
        b.release()
    with tempfile.TemporaryDirectory(prefix="park_env_bank_") as cache:
        root = Path(cache)  # a cold cache: the report gives what a first run pays
        turnover: list[TurnoverBench] = []
        banks: dict[int, tuple[PlanBank, float, float]] = {}
        if not args.no_turnover:
            banks = turnover_banks(args.turnover_sizes, root, args.bank_workers)
            turnover = measure_turnover(
                args.turnover_envs, args.turnover_sizes, banks, args.turnover_repeats
            )
        ppo: list[PPOBench] = []
        if not args.no_ppo:
            ppo = ppo_benches(args.subproc_envs, args.ppo_vec_envs, args.samples, args.batch_sizes)
            for n in args.ppo_vec_envs:
                ppo += short_episode_ppo_benches(
                    n,
                    args.samples,
                    max(args.batch_sizes),
                    args.ppo_short_limit,
                    args.ppo_timesteps,
                    args.ppo_repeats,
                    root,
                )
            measure_ppo(ppo, args.ppo_timesteps, args.ppo_repeats)

        load = (load_start, os.getloadavg())
        text = report(envs, ppo, turnover, banks, args, load, command, commit)
    report_path = args.out / "bench.md"
    # keep the gym.make_vec section that scripts/bench_make_vec.py writes at the end
    old = report_path.read_text() if report_path.exists() else ""
    kept = old[old.index("<!-- make_vec: begin -->") :] if "<!-- make_vec: begin -->" in old else ""
    report_path.write_text(text + ("\n" + kept if kept else ""))
    write_csvs(args.out, envs, ppo, turnover)
    print(text)


if __name__ == "__main__":
    import sys

    main(sys.argv[1:])
