"""Why the full task is hard, measured per rung of the difficulty ladder (park_env.task.ladder).

    python scripts/ladder_difficulty.py [--episodes 64] [--out results/baselines/difficulty.md]

For each level: the horizon (max_episode_steps), the expert's episodes from the level's start
(steps, gear changes and stops left, path length, success) and a uniformly random policy's
success; then the numbers behind the tolerance and the steering-rate action (one step's travel
at cruise speed against the tolerance, steps of a lock-to-lock sweep at rest, and the chance a
Gaussian speed action stays below the stopped speed through such a sweep). Held-out scenes
eval_seed(0 ...); nothing is tuned on them.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from scipy import stats

from agents.baselines import expert_driver, level_ends, level_env
from park_env.envs.config import EnvConfig
from park_env.task.ladder import LEVELS, level_overrides
from park_env.task.suites import eval_seed


def gear_changes_left(level: str, episodes: int) -> float:
    """Mean number of gear changes on the expert's path after each episode's start."""
    env = level_env("park_env/ParallelParking-v0", level, {}, episodes)
    env.seed(eval_seed(0))
    env.reset()
    counts = []
    for episode in env.scenes.episodes:  # type: ignore[attr-defined]
        path = episode.plan.path
        change_at = path.s[1:][np.diff(path.direction) != 0]
        counts.append(int(np.sum(change_at > episode.start_progress)))
    env.close()
    return float(np.mean(counts))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=64)
    parser.add_argument("--out", type=Path, default=Path("results/baselines/difficulty.md"))
    args = parser.parse_args()
    env_id, env_config, expert = expert_driver()
    rng = np.random.default_rng(0)

    def random_act(obs: np.ndarray) -> np.ndarray:
        return rng.uniform(-1, 1, (len(obs), 2))

    lines = [
        "# Why the full task is hard: the ladder's levels measured",
        "",
        f"`python scripts/ladder_difficulty.py --episodes {args.episodes}` (romeo-4r, held-out "
        f"scenes `eval_seed(0…{args.episodes - 1})`). Expert: the planner's plan tracked from "
        "the level's start (the residual env with a zero residual). Random: uniform actions "
        "in the free env.",
        "",
        "| level | what changes | horizon (steps) | gear changes left | expert steps mean [max] "
        "| expert stops | expert path (m) | expert success | random success |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, level in LEVELS.items():
        resolved = EnvConfig.from_overrides(None, level_overrides(name)).resolved()
        ends = level_ends(env_id, name, env_config, expert, args.episodes)
        steps = np.array([e["time"] for e in ends]) * resolved.policy_frequency
        rnd = level_ends("park_env/ParallelParking-v0", name, {}, random_act, args.episodes)
        lines.append(
            f"| `{name}` | {level.description} | {resolved.max_episode_steps} "
            f"| {gear_changes_left(name, args.episodes):.2f} "
            f"| {steps.mean():.0f} [{steps.max():.0f}] "
            f"| {np.mean([e['stops'] for e in ends]):.2f} "
            f"| {np.mean([e['path_length'] for e in ends]):.2f} "
            f"| {np.mean([bool(e['success']) for e in ends]):.2f} "
            f"| {np.mean([bool(e['success']) for e in rnd]):.2f} |"
        )
    c = EnvConfig().resolved()
    v = c.vehicle_params
    step_travel = c.max_speed * c.dt
    sweep_steps = math.ceil(2 * v.max_steer / v.max_steer_rate / c.dt)
    still = c.success.stopped_speed / c.max_speed  # |speed action| that counts as stopped
    lines += [
        "",
        "## The tolerance and the steering-rate action",
        "",
        f"* One step at cruise speed travels {step_travel * 1000:.0f} mm; the contract's "
        f"tolerance is {c.success.longitudinal * 1000:.0f} mm along, "
        f"{c.success.lateral * 1000:.0f} mm across and {math.degrees(c.success.heading):.0f}°, "
        f"stopped (|v| < {c.success.stopped_speed} m/s): the goal box is "
        f"{2 * c.success.longitudinal / step_travel:.0f} steps long at cruise speed, and the "
        "vehicle must stop inside it.",
        f"* The action is a steering *rate*: a lock-to-lock sweep takes "
        f"{2 * v.max_steer / v.max_steer_rate:.2f} s = {sweep_steps} steps. Steering at rest "
        f"(what the expert does at every stop) needs |speed action| < {still:.3f} in each of "
        "those steps.",
    ]
    for log_std in (-0.5, -1.0, -2.0, -3.0):
        sigma = math.exp(log_std)
        p_step = float(stats.norm.cdf(still / sigma) - stats.norm.cdf(-still / sigma))
        lines.append(
            f"  * a Gaussian policy with mean speed action 0 and log-std {log_std} (σ = "
            f"{sigma:.3f}): P(stopped in one step) = {p_step:.3f}, through a whole sweep "
            f"{p_step**sweep_steps:.1e}"
        )
    lines += [
        "* The benchmark's horizon is "
        f"{c.max_episode_steps} steps; the expert needs about half of it from the start pose "
        "(above), so a discount of 0.99 (a 100-step horizon) sees the goal bonus only in the "
        "last fifth of the manoeuvre.",
        "",
    ]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines))
    print(args.out.read_text())


if __name__ == "__main__":
    main()
