"""Env steps per second: highway-env's ``parking-v0`` next to each park_env single env.

Everything runs in one process, one env at a time, with uniformly random actions from a seeded
generator. Every env simulates 0.1 s per step: ours at ``policy_frequency`` 10 (the default),
``parking-v0`` configured to ``policy_frequency`` 10 with ``simulation_frequency`` 10 (one
simulation step per policy step, its cheapest setting: the baseline of the ratio column) and,
for comparison, 50 (five simulation steps per policy step). The table also lists the
integration steps per env step (ours: the substeps that keep each under 2 cm of travel).

Measurement (:func:`measure`): each env is warmed up for one short episode, then stepped in
``rounds`` round-robin rounds of ``seconds / rounds`` wall-clock seconds each, so that load from
other processes on the machine spreads over all envs alike; the median round is reported
(:func:`report`). Resets are timed separately and excluded from steps/s (their mean time is its
own column). The command is ``scripts/bench_env.py``; its frames are
:mod:`agents.env_bench_frames`'.
"""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import highway_env  # registers parking-v0; its version goes into the report
import numpy as np

import park_env
from agents.provenance import git_sha
from park_env.analysis.text import processor_name
from park_env.envs.parallel_parking import ParallelParkingEnv

SEED = 2008
BASELINE = "parking-v0 (sim 10 Hz)"
TARGET_RATIO = 20.0


@dataclass
class Bench:
    """One env under measurement and what was measured so far."""

    name: str
    make: Callable[[], gym.Env]
    env: gym.Env = field(init=False)
    dt: float = field(init=False)
    substeps: int = field(init=False)
    rates: list[float] = field(default_factory=list)
    reset_times: list[float] = field(default_factory=list)
    steps: int = 0
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(SEED))

    def __post_init__(self) -> None:
        self.env = self.make()
        self.dt, self.substeps = step_timing(self.env)
        self._reset(SEED)

    def _reset(self, seed: int | None = None) -> None:
        start = time.perf_counter()
        self.env.reset(seed=seed)
        self.reset_times.append(time.perf_counter() - start)

    def run(self, seconds: float, record: bool = True) -> None:
        """Step for about ``seconds`` of wall time (resets excluded); record the rate."""
        actions = self.rng.uniform(-1.0, 1.0, (256, 2)).astype(np.float32)
        stepping, steps = 0.0, 0
        while stepping < seconds:
            start = time.perf_counter()
            ended = False
            for a in actions:
                _, _, terminated, truncated, _ = self.env.step(a)
                steps += 1
                if terminated or truncated:
                    ended = True
                    break
            stepping += time.perf_counter() - start
            if ended:
                self._reset()
        if record:
            self.rates.append(steps / stepping)
            self.steps += steps


def step_timing(env: gym.Env) -> tuple[float, int]:
    """Simulated seconds per env step and integration steps per env step."""
    u: Any = env.unwrapped
    if isinstance(u, ParallelParkingEnv):
        return u.task.dt, u.task.collision_substeps
    policy, simulation = u.config["policy_frequency"], u.config["simulation_frequency"]
    return 1.0 / float(policy), int(simulation // policy)


def parking_v0(simulation_frequency: int) -> Callable[[], gym.Env]:
    config = {"policy_frequency": 10, "simulation_frequency": simulation_frequency}
    return lambda: gym.make("parking-v0", config=config)


def benches() -> list[Bench]:
    out = [
        Bench(BASELINE, parking_v0(10)),
        Bench("parking-v0 (sim 50 Hz)", parking_v0(50)),
    ]
    for env_id in park_env.ENV_IDS:
        out.append(Bench(env_id, ours(env_id)))
    residual = "park_env/ParallelParkingResidual-v0"
    gain = {"observe_curvature_gain": True}  # the shipped residual policy's observation
    out.append(Bench(f"{residual} + observe_curvature_gain", ours(residual, gain)))
    return out


def ours(env_id: str, config: dict[str, Any] | None = None) -> Callable[[], gym.Env]:
    return lambda: gym.make(env_id, config=config)


def measure(items: list[Bench], seconds: float, rounds: int) -> None:
    for b in items:
        b.run(0.2, record=False)  # warm-up: caches, first-call costs
        b.reset_times.clear()
    for _ in range(rounds):
        for b in items:
            b.run(seconds / rounds)


def table(items: list[Bench]) -> str:
    base = statistics.median(next(b for b in items if b.name == BASELINE).rates)
    lines = [
        "| env | simulated s/step | integration steps/step | steps/s | ratio to parking-v0 "
        "| resets timed | mean reset ms |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for b in items:
        rate = statistics.median(b.rates)
        reset_ms = 1e3 * statistics.fmean(b.reset_times) if b.reset_times else float("nan")
        lines.append(
            f"| `{b.name}` | {b.dt:.2f} | {b.substeps} | {rate:,.0f} | {rate / base:.1f}× "
            f"| {len(b.reset_times)} | {reset_ms:.1f} |"
        )
    return "\n".join(lines)


def report(items: list[Bench], seconds: float, rounds: int) -> str:
    ours = [b for b in items if b.name.startswith("park_env/")]
    base = statistics.median(next(b for b in items if b.name == BASELINE).rates)
    worst = min(statistics.median(b.rates) for b in ours) / base
    verdict = "meets" if worst >= TARGET_RATIO else "does not meet"
    commit = git_sha(short=True) or "unknown"
    return "\n".join(
        [
            "# Env step speed",
            "",
            "Generated by `python scripts/bench_env.py`; one process, one env at a time, random",
            f"actions. Median of {rounds} round-robin rounds, {seconds:g} s of stepping per env in",
            "all; steps/s exclude resets (timed separately: the last two columns). Every env",
            "simulates 0.1 s per step. park_env envs at their defaults (romeo-4r, `standard`",
            "suite, 10 Hz policy; the last row with the opt-in curvature-gain entry);",
            "`parking-v0` at policy_frequency 10 with simulation_frequency 10 (the ratio's",
            "baseline) or 50.",
            "",
            table(items),
            "",
            f"The slowest park_env env runs at {worst:.1f}× `parking-v0`: it {verdict} the",
            f"target of {TARGET_RATIO:g}× in one process.",
            "",
            f"Machine: {processor_name()}, {os.cpu_count()} CPUs, "
            f"Python {platform.python_version()}, numpy {np.__version__}, gymnasium "
            f"{gym.__version__}, highway-env {highway_env.__version__}; commit {commit}.",
            "",
        ]
    )
