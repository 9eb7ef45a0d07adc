"""Why the full task is hard, measured per rung of the difficulty ladder (park_env.task.ladder).

For each level (:func:`level_lines`): the horizon (max_episode_steps), the expert's episodes
from the level's start (steps, gear changes and stops left, path length, success) and a
uniformly random policy's success; then (:func:`tolerance_lines`) the numbers behind the
tolerance and the steering-rate action (one step's travel at cruise speed against the
tolerance, steps of a lock-to-lock sweep at rest, and the chance a Gaussian speed action stays
below the stopped speed through such a sweep). Held-out scenes eval_seed(0 ...); nothing is
tuned on them. :func:`markdown` is the whole report, the command
``scripts/ladder_difficulty.py``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from agents.baselines import expert_driver, level_ends, level_env
from park_env.envs.config import EnvConfig
from park_env.task.ladder import LEVELS, level_overrides
from park_env.task.suites import eval_seed

LOG_STDS = (-0.5, -1.0, -2.0, -3.0)  # the Gaussian policies of the sweep's stop chance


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


def header_lines(episodes: int) -> list[str]:
    """The report's title, what it measured and the level table's header."""
    return [
        "# Why the full task is hard: the ladder's levels measured",
        "",
        f"`python scripts/ladder_difficulty.py --episodes {episodes}` (romeo-4r, held-out "
        f"scenes `eval_seed(0…{episodes - 1})`). Expert: the planner's plan tracked from "
        "the level's start (the residual env with a zero residual). Random: uniform actions "
        "in the free env.",
        "",
        "| level | what changes | horizon (steps) | gear changes left | expert steps mean [max] "
        "| expert stops | expert path (m) | expert success | random success |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]


def level_lines(episodes: int, levels: tuple[str, ...] | None = None) -> list[str]:
    """One table line per level of ``levels`` (None: every level of the ladder), the expert
    and the random policy (one generator, seed 0, through the levels) over ``episodes``."""
    env_id, env_config, expert = expert_driver()
    rng = np.random.default_rng(0)

    def random_act(obs: np.ndarray) -> np.ndarray:
        return rng.uniform(-1, 1, (len(obs), 2))

    lines = []
    for name, level in LEVELS.items():
        if levels is not None and name not in levels:
            continue
        resolved = EnvConfig.from_overrides(None, level_overrides(name)).resolved()
        ends = level_ends(env_id, name, env_config, expert, episodes)
        steps = np.array([e["time"] for e in ends]) * resolved.policy_frequency
        rnd = level_ends("park_env/ParallelParking-v0", name, {}, random_act, episodes)
        lines.append(
            f"| `{name}` | {level.description} | {resolved.max_episode_steps} "
            f"| {gear_changes_left(name, episodes):.2f} "
            f"| {steps.mean():.0f} [{steps.max():.0f}] "
            f"| {np.mean([e['stops'] for e in ends]):.2f} "
            f"| {np.mean([e['path_length'] for e in ends]):.2f} "
            f"| {np.mean([bool(e['success']) for e in ends]):.2f} "
            f"| {np.mean([bool(e['success']) for e in rnd]):.2f} |"
        )
    return lines


def stop_chance(still: float, log_std: float) -> float:
    """P(|a| < ``still``) for a speed action a ~ N(0, exp(``log_std``)²)."""
    sigma = math.exp(log_std)
    return float(stats.norm.cdf(still / sigma) - stats.norm.cdf(-still / sigma))


def tolerance_lines() -> list[str]:
    """The section on the tolerance and the steering-rate action (the default config)."""
    c = EnvConfig().resolved()
    v = c.vehicle_params
    step_travel = c.max_speed * c.dt
    sweep_steps = math.ceil(2 * v.max_steer / v.max_steer_rate / c.dt)
    still = c.success.stopped_speed / c.max_speed  # |speed action| that counts as stopped
    lines = [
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
    for log_std in LOG_STDS:
        p_step = stop_chance(still, log_std)
        lines.append(
            f"  * a Gaussian policy with mean speed action 0 and log-std {log_std} (σ = "
            f"{math.exp(log_std):.3f}): P(stopped in one step) = {p_step:.3f}, through a whole "
            f"sweep {p_step**sweep_steps:.1e}"
        )
    lines += [
        "* The benchmark's horizon is "
        f"{c.max_episode_steps} steps; the expert needs about half of it from the start pose "
        "(above), so a discount of 0.99 (a 100-step horizon) sees the goal bonus only in the "
        "last fifth of the manoeuvre.",
        "",
    ]
    return lines


def markdown(episodes: int) -> str:
    """The whole report (``difficulty.md``) over ``episodes`` held-out scenes per level."""
    return "\n".join([*header_lines(episodes), *level_lines(episodes), *tolerance_lines()])
