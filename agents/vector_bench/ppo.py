"""PPO training steps per second: SB3 ``PPO("MlpPolicy")`` (default network) on the single env
under ``SubprocVecEnv`` (one worker process per env) against PPO on ``ParkingVecEnv``, with the
same samples per update ``n_envs × n_steps``, minibatch size and epochs.

The wall time of ``learn()`` is measured (construction excluded), and, by a callback
(:class:`PhaseTimer`), the part spent collecting rollouts (env steps and policy inference); the
rest is the gradient updates, the same work for every set-up. Best of round-robin runs
(:func:`measure_ppo`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import SubprocVecEnv, VecEnv

import park_env  # noqa: F401  (registers the env ids)
from agents.vector_bench.targets import FREE
from agents.vector_bench.turnover import limit_name
from park_env.envs.vector import ParkingVecEnv
from park_env.plan_bank import BankSpec, PlanBank, load_or_build

PPO_SHORT_SEED = 4_000_000
PPO_HEADER = ["setup", "n_envs", "n_steps", "batch_size", "episode_limit", "banked", "run"]
PPO_HEADER += ["learn_s", "rollout_s", "steps"]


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


def ppo_rows(ppo: list[PPOBench]) -> list[list[Any]]:
    """The rows of ``ppo.csv`` (header :data:`PPO_HEADER`): every run of every set-up."""
    rows = []
    for b in ppo:
        for i, (seconds, rollout, steps) in enumerate(b.runs):
            times = [f"{seconds:.3f}", f"{rollout:.3f}"]
            kind: list[Any] = [b.setup, b.n_envs, b.n_steps, b.batch_size]
            kind += [limit_name(b.episode_limit), b.bank is not None]
            rows.append([*kind, i + 1, *times, steps])
    return rows
