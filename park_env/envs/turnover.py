"""Drivers and a timed loop for measuring a batched env under episode turnover.

Uniform random actions seldom end an episode before its limit, so they hide what resets cost.
:class:`FixedActionDriver` drives each scene with one action for its whole episode, drawn at
the episode's start: it drives off with purpose and mostly ends in a collision, as an early
policy does (in the free and tracking envs about 240 steps on average at the default limit,
181 with a limit of 200). :func:`run_steps` steps a vector env under a driver and reports the
rate with the episodes that ended and the time spent resetting; :func:`measure` runs one
:class:`TurnoverCase`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from park_env.envs.vector import ParkingVecEnv
from park_env.plan_bank import PlanBank


@dataclass
class RandomActionDriver:
    """Fresh uniform actions in [-1, 1] every step."""

    n: int
    rng: np.random.Generator

    def start(self) -> np.ndarray:
        return self.next(np.zeros(self.n, dtype=bool))

    def next(self, ended: np.ndarray) -> np.ndarray:
        return self.rng.uniform(-1.0, 1.0, (self.n, 2)).astype(np.float32)


@dataclass
class FixedActionDriver:
    """One action per scene, held until its episode ends: speed magnitude uniform in ``speed``
    (a share of the top speed, either direction), steering rate uniform in [-1, 1]."""

    n: int
    rng: np.random.Generator
    speed: tuple[float, float] = (0.05, 0.5)

    def __post_init__(self) -> None:
        low, high = self.speed
        if not 0 <= low <= high <= 1:
            raise ValueError(
                f"speed must be a (low, high) share with 0 <= low <= high <= 1, got {self.speed!r}"
            )
        self.actions = np.zeros((self.n, 2), dtype=np.float32)

    def start(self) -> np.ndarray:
        return self.next(np.ones(self.n, dtype=bool))

    def next(self, ended: np.ndarray) -> np.ndarray:
        k = int(ended.sum())
        if k:
            magnitude = self.rng.uniform(*self.speed, k)
            sign = np.where(self.rng.uniform(size=k) < 0.5, -1.0, 1.0)
            self.actions[ended, 0] = magnitude * sign
            self.actions[ended, 1] = self.rng.uniform(-1.0, 1.0, k)
        return self.actions


Driver = RandomActionDriver | FixedActionDriver


@dataclass(frozen=True)
class StepRun:
    """What :func:`run_steps` measured."""

    seconds: float  # wall time of the step calls
    scene_steps: int  # scenes × steps
    episode_ends: int
    episode_steps: int  # steps of the episodes that ended
    reset_seconds: float  # of ``seconds``, spent starting new episodes
    resets: int
    planned: int  # of ``resets``, those planned (not read from a plan bank)
    dynamics_seconds: float  # of ``seconds``, the batch's steps (dynamics and rewards)

    @property
    def rate(self) -> float:
        """Scene steps per second."""
        return self.scene_steps / self.seconds

    @property
    def rate_between_resets(self) -> float:
        """Scene steps per second of the step calls' time outside starting new episodes."""
        return self.scene_steps / (self.seconds - self.reset_seconds)

    @property
    def dynamics_rate(self) -> float:
        """Scene steps per second of the batch's steps alone (what the actions drive: the
        same work whatever resets cost)."""
        return self.scene_steps / self.dynamics_seconds

    @property
    def mean_episode(self) -> float:
        """Mean length (steps) of the episodes that ended; nan if none did."""
        return self.episode_steps / self.episode_ends if self.episode_ends else float("nan")

    @property
    def reset_cost(self) -> float:
        """s per scene reset; nan if none."""
        return self.reset_seconds / self.resets if self.resets else float("nan")


def run_steps(
    venv: ParkingVecEnv, driver: Driver, steps: int, actions: np.ndarray
) -> tuple[StepRun, np.ndarray]:
    """Step ``venv`` (already reset) ``steps`` times under ``driver``, starting with
    ``actions``; returns the measurement and the actions for the next step."""
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps!r}")
    scenes = venv.scenes
    reset_before, resets_before = scenes.reset_seconds, scenes.resets
    dynamics_before = scenes.dynamics_seconds
    bank = scenes.plan_bank
    misses_before = bank.misses if bank is not None else 0
    seconds, ends, episode_steps = 0.0, 0, 0
    for _ in range(steps):
        lengths = scenes.batch.state.steps.copy()
        start = time.perf_counter()
        _, _, dones, _ = venv.step(actions)
        seconds += time.perf_counter() - start
        if dones.any():
            ends += int(dones.sum())
            episode_steps += int(lengths[dones].sum()) + int(dones.sum())
        actions = driver.next(dones)
    run = StepRun(
        seconds,
        steps * venv.num_envs,
        ends,
        episode_steps,
        scenes.reset_seconds - reset_before,
        scenes.resets - resets_before,
        scenes.resets - resets_before if bank is None else bank.misses - misses_before,
        scenes.dynamics_seconds - dynamics_before,
    )
    return run, actions


@dataclass(frozen=True)
class TurnoverCase:
    """One measurement: an env id with N scenes, a driver, an episode limit (``None``: the
    env's default) and whether resets read a plan bank or plan."""

    env_id: str
    n: int
    driver: str  # "random" or "fixed"
    episode_limit: int | None
    banked: bool

    def __post_init__(self) -> None:
        if self.driver not in DRIVERS:
            raise ValueError(f"driver must be one of {sorted(DRIVERS)}, got {self.driver!r}")
        if self.episode_limit is not None and self.episode_limit < 1:
            raise ValueError(f"episode_limit must be >= 1 or None, got {self.episode_limit!r}")

    def make_driver(self, seed: int) -> Driver:
        return DRIVERS[self.driver](self.n, np.random.default_rng(seed))


DRIVERS: dict[str, type[RandomActionDriver] | type[FixedActionDriver]] = {
    "random": RandomActionDriver,
    "fixed": FixedActionDriver,
}


def measure(
    case: TurnoverCase, bank: PlanBank, seed: int, warmup_steps: int, timed_steps: int
) -> StepRun:
    """Scenes seeded ``seed`` + i, reset and stepped ``warmup_steps`` (episodes out of step
    with each other), then ``timed_steps`` timed. The reset at construction reads ``bank`` in
    either case (it is not timed); a planned case then plans every reset."""
    config = {} if case.episode_limit is None else {"max_episode_steps": case.episode_limit}
    venv = ParkingVecEnv(case.env_id, case.n, config, plan_bank=bank)
    venv.seed(seed)
    venv.reset()
    if not case.banked:
        venv.use_plan_bank(None)
    driver = case.make_driver(seed)
    actions = driver.start()
    if warmup_steps > 0:
        _, actions = run_steps(venv, driver, warmup_steps, actions)
    run, _ = run_steps(venv, driver, timed_steps, actions)
    venv.close()
    return run
