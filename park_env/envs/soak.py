"""Soak and fuzz: many steps of every env id under random, expert and adversarial actions with
fuzzed configs, counting what went wrong.

:func:`soak` makes each env id in turn with a fuzzed valid config (:func:`fuzzed_config`:
suite, vehicle, policy frequency, speed, sensors, previews, curricula, reward weights,
tolerances, short episode limits), drives it with one policy (:data:`POLICIES`) and, every few
steps, tries a bad action (not finite, outside [−1, 1], wrong shape), which must raise a
``ValueError`` and leave the episode going. Between runs it builds a corrupted config
(:func:`corrupted_config`), which must raise a ``ValueError`` naming the key.

Violations: an observation that is not finite or outside the declared space, a reward or an
info number that is not finite (the metrics documented as undefined without a moving step
excepted), a bad action or config accepted, and any exception other than those named
``ValueError``. A ``ValueError`` of a valid config (e.g. a suite with no feasible scene for a
fuzzed vehicle) is counted as a named refusal, not a violation.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

import park_env
from park_env.core.vehicle import PRESETS
from park_env.envs.batch import expert_commands
from park_env.task.suites import SUITES

POLICIES = ("random", "expert", "adversarial")
BAD_ACTION_EVERY = 50  # steps between tries of a bad action
UNDEFINED_WITHOUT_MOVING = {"max_curv_rate", "steer_rate_sat"}
MAX_DETAILS = 20  # violations described in full


@dataclass
class SoakCounts:
    """What a soak did and found."""

    steps: int = 0
    episodes: int = 0  # episodes ended
    scenes: int = 0  # episodes started: a scene drawn and planned by the suite
    configs: int = 0  # fuzzed valid configs made into envs
    bad_actions_refused: int = 0
    bad_configs_refused: int = 0
    named_refusals: Counter[str] = field(default_factory=Counter)  # ValueErrors of valid configs
    violations: Counter[str] = field(default_factory=Counter)
    details: list[str] = field(default_factory=list)
    steps_by_id: Counter[str] = field(default_factory=Counter)
    episodes_by_id: Counter[str] = field(default_factory=Counter)
    steps_by_policy: Counter[str] = field(default_factory=Counter)
    seconds: float = 0.0

    def violation(self, kind: str, detail: str) -> None:
        self.violations[kind] += 1
        if len(self.details) < MAX_DETAILS:
            self.details.append(f"{kind}: {detail}")


def fuzzed_config(rng: np.random.Generator) -> dict[str, Any]:
    """A valid config with some of its fields drawn at random (each with probability 1/2)."""
    config: dict[str, Any] = {
        "suite": str(rng.choice(sorted(SUITES))),
        "vehicle": str(rng.choice(sorted(PRESETS))),
        "max_episode_steps": int(rng.integers(20, 400)),
    }
    low, high = sorted(rng.uniform(0.0, 0.95, 2))
    draws: dict[str, Callable[[], Any]] = {
        "policy_frequency": lambda: float(rng.uniform(2.0, 40.0)),
        "max_speed": lambda: float(rng.uniform(0.05, 2.0)),
        "substeps": lambda: int(rng.integers(1, 8)),
        "sensor_range": lambda: float(rng.uniform(0.5, 20.0)),
        "preview_points": lambda: int(rng.integers(1, 33)),
        "preview_spacing": lambda: float(rng.uniform(0.05, 2.0)),
        "residual_bound": lambda: float(rng.uniform(0.05, 2.0)),
        "terminate_on_collision": lambda: bool(rng.integers(2)),
        "track_error_limit": lambda: float(rng.uniform(0.1, 3.0)),
        "observe_curvature_gain": lambda: bool(rng.integers(2)),
        "observe_parked_size": lambda: bool(rng.integers(2)),
        "observe_slow_time": lambda: bool(rng.integers(2)),
        "start_share": lambda: (float(low), float(high)),
        "start_from": lambda: str(rng.choice(["start_pose", "reversing_point"])),
        "reward": lambda: {
            "progress": float(rng.uniform(0, 5)),
            "goal_bonus": float(rng.uniform(0, 50)),
            "time_penalty": float(rng.uniform(0, 1)),
            "excess_curvature_rate": float(rng.uniform(0, 2)),
        },
        "success": lambda: {"longitudinal": float(rng.uniform(0.02, 0.5))},
    }
    for name, draw in draws.items():
        if rng.integers(2):
            config[name] = draw()
    return config


NONE_MEANS_DEFAULT = (
    "max_speed", "sensor_range", "preview_spacing", "track_error_limit", "max_episode_steps"
)  # fmt: skip
CORRUPTIONS: tuple[Any, ...] = (-1.0, 0.0, math.nan, math.inf, 1e12, "fast", True, None, [1, 2])


CORRUPTIBLE = (
    "policy_frequency", "max_speed", "substeps", "sensor_range", "preview_points",
    "preview_spacing", "residual_bound", "track_error_limit", "max_episode_steps",
    "render_width", "suite", "vehicle", "start_share",
)  # fmt: skip


def corrupted(config: dict[str, Any], name: str, bad: Any) -> dict[str, Any]:
    """``config`` with ``name`` given the bad value ``bad`` (one that is valid for that key,
    such as ``None`` where it means the default, replaced by a negative number)."""
    if bad is None and name in NONE_MEANS_DEFAULT:
        bad = 0 if name == "max_episode_steps" else -1.0
    if bad == 1e12 and name == "track_error_limit":
        bad = -1.0  # no upper bound there: a huge limit is no limit, and sets no work
    return {**config, name: bad}


def corrupted_config(rng: np.random.Generator) -> tuple[dict[str, Any], str]:
    """A fuzzed config with one key given a bad value (or an unknown key), and that key."""
    config = fuzzed_config(rng)
    if rng.integers(8) == 0:
        return {**config, "max_sped": 1.0}, "max_sped"
    name = str(rng.choice(CORRUPTIBLE))
    return corrupted(config, name, CORRUPTIONS[int(rng.integers(len(CORRUPTIONS)))]), name


BAD_ACTIONS: tuple[Any, ...] = (
    np.array([math.nan, 0.0]),
    np.array([0.0, math.inf]),
    np.array([1.0 + 1e-6, 0.0]),
    np.array([0.0, -2.0]),
    np.zeros(3),
    np.zeros((1, 2)),
)


def expert_action(env: gym.Env[Any, Any]) -> np.ndarray:
    """The expert tracker's normalised action (zero, no correction, in the residual env)."""
    u: Any = env.unwrapped
    if u.variant.expert_drives:
        return np.zeros(2)
    speed, rate = expert_commands(u.state, u.task)
    return np.clip([speed[0] / u.task.max_speed, rate[0] / u.task.vehicle.max_steer_rate], -1, 1)


def policy_action(
    policy: str, env: gym.Env[Any, Any], step: int, rng: np.random.Generator
) -> np.ndarray:
    if policy == "random":
        return rng.uniform(-1.0, 1.0, 2)
    if policy == "expert":
        return expert_action(env)
    # Adversarial: the corners of the action box, flipped every few steps (bang-bang gears
    # and full steering-rate reversals), with exact ±1 and zero-speed steering in between.
    period = 1 + step // 7 % 5
    corner = np.array([1.0 if (step // period) % 2 else -1.0, 1.0 if step % 3 else -1.0])
    return corner if step % 11 else np.array([0.0, corner[1]])


def numbers(value: Any, path: str = "") -> Iterator[tuple[str, float]]:
    """Every number inside nested dicts, lists and arrays, with its path."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield from numbers(item, f"{path}.{key}" if path else str(key))
    elif isinstance(value, (list, tuple)):
        for k, item in enumerate(value):
            yield from numbers(item, f"{path}[{k}]")
    elif isinstance(value, np.ndarray) and value.dtype.kind in "fiub":
        for k, item in enumerate(value.ravel().tolist()):
            yield f"{path}[{k}]", float(item)
    elif isinstance(value, (bool, int, float, np.number)):
        yield path, float(value)


def check_step(
    counts: SoakCounts, where: str, space: gym.Space[Any], obs: Any, reward: Any, info: Any
) -> None:
    """Record the violations of one step's outputs."""
    flat = np.concatenate([np.ravel(v) for v in obs.values()]) if isinstance(obs, dict) else obs
    if not np.all(np.isfinite(flat)):
        counts.violation("non-finite observation", where)
    elif not space.contains(obs):
        counts.violation("observation outside the declared space", where)
    if reward is not None and not math.isfinite(float(reward)):
        counts.violation("non-finite reward", f"{where}: {reward!r}")
    found = list(numbers({k: v for k, v in info.items() if k != "plan"}))
    # The metrics undefined without a moving step (a vehicle that only crept below the rest
    # speed has a path length but none) are NaN together or not at all: one moving step
    # defines both.
    defined: set[str] = set()  # the info dicts in which one of them has a value
    for path, number in found:
        parent, _, name = path.rpartition(".")
        if name in UNDEFINED_WITHOUT_MOVING and not math.isnan(number):
            defined.add(parent)
    for path, number in found:
        parent, _, name = path.rpartition(".")
        undefined_ok = name in UNDEFINED_WITHOUT_MOVING and parent not in defined
        if not math.isfinite(number) and not (undefined_ok and math.isnan(number)):
            counts.violation("non-finite info", f"{where}: {path} = {number}")


def try_bad_action(counts: SoakCounts, env: gym.Env[Any, Any], action: Any, where: str) -> None:
    try:
        env.step(action)
    except ValueError as error:
        if "action" in str(error):
            counts.bad_actions_refused += 1
        else:
            counts.violation("bad action refused without naming it", f"{where}: {error}")
    except Exception as error:  # the soak's purpose: any other exception is a finding
        counts.violation("unexpected exception", f"{where}: bad action: {error!r}")
    else:
        counts.violation("bad action accepted", f"{where}: {action!r}")


def try_bad_config(counts: SoakCounts, env_id: str, rng: np.random.Generator) -> None:
    config, name = corrupted_config(rng)
    try:
        gym.make(env_id, config=config).close()
    except ValueError as error:
        if name in str(error):
            counts.bad_configs_refused += 1
        else:
            counts.violation("bad config refused without naming it", f"{name}: {error}")
    except Exception as error:
        counts.violation("unexpected exception", f"config {name}={config[name]!r}: {error!r}")
    else:
        counts.violation("bad config accepted", f"{env_id}: {name}={config[name]!r}")


def run(counts: SoakCounts, env_id: str, policy: str, steps: int, rng: np.random.Generator) -> None:
    """``steps`` steps of ``env_id`` under one fuzzed config and ``policy``."""
    config = fuzzed_config(rng)
    where = f"{env_id} {policy} {config}"
    try:
        env = gym.make(env_id, config=config)
        env.reset(seed=int(rng.integers(2**31)))
    except ValueError as error:  # a valid config the suite cannot serve, named
        counts.named_refusals[str(error).split(":")[0]] += 1
        return
    except Exception as error:
        counts.violation("unexpected exception", f"{where}: make/reset: {error!r}")
        return
    counts.configs += 1
    counts.scenes += 1
    space = env.observation_space
    done = 0
    try:
        for k in range(steps):
            if k % BAD_ACTION_EVERY == BAD_ACTION_EVERY - 1:
                bad = BAD_ACTIONS[int(rng.integers(len(BAD_ACTIONS)))]
                try_bad_action(counts, env, bad, where)
            obs, reward, terminated, truncated, info = env.step(policy_action(policy, env, k, rng))
            done += 1
            check_step(counts, f"{where} step {k}", space, obs, reward, info)
            if terminated or truncated:
                counts.episodes += 1
                counts.episodes_by_id[env_id] += 1
                obs, info = env.reset()
                counts.scenes += 1
                check_step(counts, f"{where} reset", space, obs, None, info["episode_spec"])
    except ValueError as error:  # a later episode the suite cannot serve, named
        counts.named_refusals[str(error).split(":")[0]] += 1
    except Exception as error:
        counts.violation("unexpected exception", f"{where}: {error!r}")
    finally:
        env.close()
        counts.steps += done
        counts.steps_by_id[env_id] += done
        counts.steps_by_policy[policy] += done


def soak(total_steps: int, seed: int = 0, steps_per_run: int = 1500) -> SoakCounts:
    """At least ``total_steps`` steps over every env id and policy in turn (see the module
    docstring), each run with a fresh fuzzed config; all randomness from ``seed``."""
    rng = np.random.default_rng(seed)
    counts = SoakCounts()
    start = time.perf_counter()
    ids = sorted(park_env.ENV_IDS)
    k = 0
    while counts.steps < total_steps:
        env_id, policy = ids[k % len(ids)], POLICIES[(k // len(ids)) % len(POLICIES)]
        run(counts, env_id, policy, min(steps_per_run, total_steps - counts.steps), rng)
        try_bad_config(counts, env_id, rng)
        k += 1
    counts.seconds = time.perf_counter() - start
    return counts


def report(counts: SoakCounts, command: str, machine: str) -> str:
    """The soak's results as Markdown."""
    total = sum(counts.violations.values())
    lines = [
        "# Soak and fuzz run",
        "",
        f"`{command}` ({machine}; {counts.seconds / 60:.1f} min, "
        f"{counts.steps / max(counts.seconds, 1e-9):,.0f} steps/s including resets and planning).",
        "Generated by `park_env.envs.soak`: every env id in turn under random, expert and "
        "adversarial actions, each run with a fuzzed valid config; a bad action every "
        f"{BAD_ACTION_EVERY} steps and a corrupted config after every run.",
        "",
        "| | count |",
        "|---|---:|",
        f"| steps | {counts.steps:,} |",
        f"| episodes ended | {counts.episodes:,} |",
        f"| scenes tried (episodes started, each drawn and planned) | {counts.scenes:,} |",
        f"| fuzzed configs run | {counts.configs:,} |",
        f"| bad actions refused with a named `ValueError` | {counts.bad_actions_refused:,} |",
        f"| corrupted configs refused with a named `ValueError` | {counts.bad_configs_refused:,} |",
        f"| valid configs refused with a named `ValueError` | "
        f"{sum(counts.named_refusals.values()):,} |",
        f"| **violations** | **{total}** |",
        "",
        "| env id | steps | episodes |",
        "|---|---:|---:|",
    ]
    for env_id in sorted(counts.steps_by_id):
        lines.append(
            f"| `{env_id}` | {counts.steps_by_id[env_id]:,} | {counts.episodes_by_id[env_id]:,} |"
        )
    lines += ["", "| policy | steps |", "|---|---:|"]
    lines += [f"| {p} | {counts.steps_by_policy[p]:,} |" for p in POLICIES]
    if counts.named_refusals:
        lines += ["", "Valid configs refused (named errors):", ""]
        lines += [f"* {n} × {reason}" for reason, n in counts.named_refusals.most_common()]
    lines += ["", "Violations by kind:" if total else "No violations.", ""]
    lines += [f"* {kind}: {n}" for kind, n in counts.violations.most_common()]
    lines += [f"  * {detail}" for detail in counts.details]
    return "\n".join(lines).rstrip() + "\n"
