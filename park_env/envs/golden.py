"""Golden reference rollouts: seeded episodes of every env id that pin its observations and
dynamics, as Gymnasium pins an id's behaviour to its version.

Each :class:`GoldenCase` is an env id and config, a reset seed and a fixed action sequence (a
seeded random walk in [−1, 1]², so the vehicle drives, turns and reverses); :func:`rollout`
runs it for ``steps`` steps, resetting without a seed where an episode ends. The committed file
``tests/golden/rollouts.npz`` holds, per case, every ``stride``-th observation, every reward
and the step's terminated and truncated flags; ``scripts/golden_rollouts.py`` writes it and
``tests/test_golden.py`` compares a fresh rollout with it. A difference means the env's
observations or dynamics changed: bump the id's version (with a note in its docstring's
version history) and regenerate the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

GOLDEN_FILE = Path(__file__).resolve().parents[2] / "tests" / "golden" / "rollouts.npz"
REGENERATE = "python scripts/golden_rollouts.py"
STEPS = 300
STRIDE = 10  # observations kept: every STRIDE-th (a change propagates to the later ones)
ACTION_STEP = 0.35  # std of the random walk's increments


@dataclass(frozen=True)
class GoldenCase:
    """One pinned rollout: ``env_id`` made with ``config``, reset with ``seed``."""

    env_id: str
    seed: int
    config: dict[str, Any] = field(default_factory=dict)

    @property
    def key(self) -> str:
        """The case's name in the golden file."""
        name = self.env_id.split("/")[-1]
        suffix = "".join(f"_{k}-{v}" for k, v in sorted(self.config.items()))
        return f"{name}_seed{self.seed}{suffix}"


CASES = (
    GoldenCase("park_env/ParallelParking-v0", 11),
    GoldenCase("park_env/ParallelParking-v0", 12, {"suite": "disturbed", "vehicle": "car"}),
    GoldenCase("park_env/ParallelParkingTrack-v0", 13, {"max_episode_steps": 120}),
    GoldenCase("park_env/ParallelParkingResidual-v0", 14, {"suite": "disturbed"}),
    GoldenCase("park_env/ParallelParkingGoal-v0", 15, {"vehicle": "romeo-3r"}),
    GoldenCase("park_env/ParallelParkingTrackGoal-v0", 16, {"suite": "tight"}),
)


def actions(seed: int, steps: int = STEPS) -> np.ndarray:
    """The case's action sequence ``(steps, 2)``: a seeded random walk clipped to [−1, 1]."""
    rng = np.random.default_rng(seed)
    walk = np.cumsum(rng.normal(0.0, ACTION_STEP, (steps, 2)), axis=0)
    return np.clip(walk, -1.0, 1.0)


def flat_observation(obs: Any) -> np.ndarray:
    """The observation as one float32 vector (a goal env's entries in a fixed order)."""
    if isinstance(obs, dict):
        return np.concatenate([obs[k] for k in ("observation", "achieved_goal", "desired_goal")])
    return np.asarray(obs, dtype=np.float32)


def rollout(case: GoldenCase, steps: int = STEPS, stride: int = STRIDE) -> dict[str, np.ndarray]:
    """The case's rollout: ``obs`` (every ``stride``-th observation, the reset's first),
    ``reward``, ``terminated``, ``truncated`` (one per step)."""
    env = gym.make(case.env_id, config=case.config)
    obs, _ = env.reset(seed=case.seed)
    kept, rewards, terminated, truncated = [flat_observation(obs)], [], [], []
    for k, action in enumerate(actions(case.seed, steps), start=1):
        obs, reward, term, trunc, _ = env.step(action)
        rewards.append(reward)
        terminated.append(term)
        truncated.append(trunc)
        if term or trunc:
            obs, _ = env.reset()
        if k % stride == 0:
            kept.append(flat_observation(obs))
    env.close()
    return {
        "obs": np.stack(kept).astype(np.float32),
        "reward": np.array(rewards, dtype=np.float64),
        "terminated": np.array(terminated, dtype=bool),
        "truncated": np.array(truncated, dtype=bool),
    }


def golden_arrays(cases: tuple[GoldenCase, ...] = CASES) -> dict[str, np.ndarray]:
    """Every case's rollout, keyed ``"<case key>/<array>"`` as the golden file stores them."""
    return {f"{case.key}/{name}": array for case in cases for name, array in rollout(case).items()}


def write_golden(path: Path = GOLDEN_FILE) -> Path:
    """Write the golden file (compressed ``.npz``)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("wb") as f:
        np.savez_compressed(f, **golden_arrays())  # type: ignore[arg-type]
    return path


def first_difference(
    expected: dict[str, np.ndarray], actual: dict[str, np.ndarray], rtol: float, atol: float
) -> str | None:
    """What differs first between two sets of golden arrays, or None when they agree (floats
    within ``rtol``/``atol``, flags exactly)."""
    if sorted(expected) != sorted(actual):
        return f"cases differ: {sorted(set(expected) ^ set(actual))}"
    for key in sorted(expected):
        want, got = expected[key], actual[key]
        if want.shape != got.shape:
            return f"{key}: shape {got.shape}, golden {want.shape}"
        if want.dtype == bool:
            bad = np.flatnonzero(want != got)
        else:
            close = np.isclose(got, want, rtol=rtol, atol=atol).reshape(len(want), -1)
            bad = np.flatnonzero(~close.all(axis=1))
        if bad.size:
            row = int(bad[0])
            return f"{key}: row {row} is {got[row]!r}, golden {want[row]!r}"
    return None
