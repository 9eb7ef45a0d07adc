"""The RL baseline table: policies and reference drivers scored on rungs of the difficulty
ladder (:mod:`park_env.task.ladder`) over held-out scenes, and learning curves from run records.

* :func:`level_ends` drives one episode in each of ``episodes`` held-out scenes (scene i is
  ``reset(seed=eval_seed(i))``) of a level of a task with a driver's actions and returns the
  end-of-episode metrics of each; the free, tracking and residual tasks run as one batched env,
  the goal envs as SB3's ``DummyVecEnv``.
* Drivers: :func:`policy_driver` (an SB3 model file with its sidecar, deterministic actions)
  and :func:`expert_driver` (the expert tracker from the level's start: the residual env with a
  zero residual).
* :func:`table_row` summarises the ends with 95 % intervals (Wilson for shares, Student-t for
  means; pooled over the seeds' episodes when several runs make one row);
  :func:`metric_cells` and :func:`success_by_seed` format them for the tables.
* :func:`curve_points` reads a run record's validations (success against env steps and wall
  time) for the learning-curve figures.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

import park_env  # noqa: F401  (registers the env ids)
from agents.bc import episode_ends
from agents.learned import read_sidecar
from agents.policy_file import load_policy
from agents.report import t_interval, wilson_interval
from agents.train_config import BATCHED_ENV_IDS
from park_env.envs.vector import ParkingVecEnv
from park_env.registration import RESIDUAL_ID
from park_env.task.ladder import level_overrides
from park_env.task.suites import eval_seed

Act = Callable[[Any], np.ndarray]
METRICS = ("success", "collision", "time", "max_curv_rate", "dry_steer")


def level_env(env_id: str, level: str, env_config: dict[str, Any], n: int) -> VecEnv:
    """``n`` scenes of ``env_id`` at ``level`` (the level's overrides under ``env_config``)."""
    config = level_overrides(level, env_config)
    if env_id in BATCHED_ENV_IDS:
        return ParkingVecEnv(env_id, n, config)
    return DummyVecEnv([lambda: gym.make(env_id, config=dict(config)) for _ in range(n)])


def level_ends(
    env_id: str, level: str, env_config: dict[str, Any], act: Act, episodes: int
) -> list[dict[str, Any]]:
    """The end-of-episode infos of one episode in each of held-out scenes 0 … episodes − 1."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes!r}")
    env = level_env(env_id, level, env_config, episodes)
    try:
        return episode_ends(env, act, eval_seed(0))
    finally:
        env.close()


def policy_driver(policy: str | Path) -> tuple[str, dict[str, Any], Act]:
    """(env id, env config, deterministic actions) of an SB3 model file and its sidecar."""
    side = read_sidecar(policy)
    if not side:
        raise ValueError(f"{str(policy)!r} has no sidecar (the env it was trained on)")
    env_id, env_config = side["env_id"], dict(side.get("env_config", {}))
    spaces = level_env(env_id, "start", env_config, 1)
    try:  # weights only, no unpickling (agents.policy_file)
        model = load_policy(
            Path(policy).read_bytes(),
            str(policy),
            side["algo"],
            spaces.observation_space,
            spaces.action_space,
        )
    finally:
        spaces.close()

    def act(obs: Any) -> np.ndarray:
        action, _ = model.predict(obs, deterministic=True)
        return np.clip(np.asarray(action, dtype=float), -1, 1)

    return env_id, env_config, act


def policy_ends(policy: str | Path, level: str, episodes: int) -> list[dict[str, Any]]:
    """:func:`level_ends` of a policy file (its sidecar's env) at ``level``."""
    env_id, env_config, act = policy_driver(policy)
    return level_ends(env_id, level, env_config, act, episodes)


def expert_driver() -> tuple[str, dict[str, Any], Act]:
    """The expert tracker from each level's start: the residual env with a zero residual."""
    return RESIDUAL_ID, {}, lambda obs: np.zeros((len(obs), 2))


def table_row(ends: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Estimates with 95 % intervals of :data:`METRICS` over episode ends (several seeds' ends
    pooled): ``{metric: (mean, low, high)}`` and ``episodes``."""
    row: dict[str, Any] = {"episodes": len(ends)}
    for metric in METRICS:
        values = np.array([float(e[metric]) for e in ends], dtype=float)
        if metric in ("success", "collision"):
            est = wilson_interval(int(np.sum(values > 0.5)), len(values))
        else:
            est = t_interval(values)
        row[metric] = (est.mean, est.low, est.high)
    return row


def success_by_seed(groups: Sequence[Sequence[dict[str, Any]]]) -> str:
    """Each driver's (seed's) success rate, "—" for a single driver."""
    if len(groups) < 2:
        return "—"
    return " / ".join(f"{np.mean([float(e['success']) > 0.5 for e in g]):.3f}" for g in groups)


def estimate_cell(value: tuple[float, float, float], digits: int = 3) -> str:
    """``mean [low, high]`` of a :func:`table_row` entry ("—" for none, the mean alone where
    the interval is undefined)."""
    mean, low, high = value
    if mean != mean:
        return "—"
    if low != low:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def metric_cells(row: dict[str, Any]) -> list[str]:
    """The :data:`METRICS` cells of a :func:`table_row` (shares to 3 digits, others to 2)."""
    return [estimate_cell(row[m], 3 if m in ("success", "collision") else 2) for m in METRICS]


def curve_points(record: str | Path) -> list[dict[str, Any]]:
    """A run record's validations: env steps, wall time (s), success and collision rates."""
    run = json.loads(Path(record).read_text())
    points = []
    for e in run.get("evaluations") or []:
        points.append(
            {
                "env_steps": int(e["timesteps"]),
                "wall_time_s": e.get("wall_time_s"),
                "success_rate": e.get("success_rate"),
                "collision_rate": e.get("collision_rate"),
            }
        )
    return points
