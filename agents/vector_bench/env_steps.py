"""Env steps per second, all in one process: highway-env's ``parking-v0``, the single env
``park_env/ParallelParking-v0`` and :class:`park_env.envs.vector.ParkingVecEnv` with N scenes.

Every env simulates 0.1 s per step: ours at ``policy_frequency`` 10 (the default),
``parking-v0`` configured to ``policy_frequency`` 10 and ``simulation_frequency`` 10. Actions
are uniform in [-1, 1] from a seeded generator. Only the step calls are timed: the reset at
construction is excluded (and reported: a reset plans every scene), the resets after an episode
end (autoresets, inside the vector env's step) are included. :func:`measure_envs` steps each env
in round-robin rounds, so that load from other jobs on the machine spreads over all envs alike;
the best round is reported.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import highway_env  # noqa: F401  (registers parking-v0)
import numpy as np

import park_env  # noqa: F401  (registers the env ids)
from agents.vector_bench.targets import BASELINE, FREE, SINGLE
from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.envs.vector import ParkingVecEnv

SEED = 2008
HIGHWAY_CONFIG = {"policy_frequency": 10, "simulation_frequency": 10}
ENV_STEPS_HEADER = ["env", "scenes", "sim_dt_s", "episode_limit", "reset_s", "round"]
ENV_STEPS_HEADER += ["steps_per_s", "timed_steps", "episode_ends"]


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


def env_steps_rows(envs: list[EnvBench]) -> list[list[Any]]:
    """The rows of ``env_steps.csv`` (header :data:`ENV_STEPS_HEADER`): every round of every
    env."""
    rows = []
    for e in envs:
        for i, (rate, steps, ends) in enumerate(e.rounds):
            row: list[Any] = [e.name, e.n, e.dt, e.episode_steps, f"{e.reset_seconds:.4f}"]
            rows.append([*row, i + 1, f"{rate:.1f}", steps, ends])
    return rows
