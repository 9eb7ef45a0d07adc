"""Steering at a stop: what the default reward and the excess-curvature-rate term say about
holding still while steering against creeping while steering.

From the start pose of held-out scene eval_seed(0) of the free env, at rest, the steering
sweeps to full lock towards the kerb (31 steps at the steering-rate limit) and the vehicle
then reverses towards the slot at cruise speed for 15 steps: *stopped* holds the speed
action at 0 during the sweep, *creep* reverses at 0.1 (0.03 m/s) (:func:`episode`). The
returns of both under the default reward and with ``reward.excess_curvature_rate`` = 1, and
the benchmark's ``max_curv_rate`` and ``dry_steer`` of each (:func:`manoeuvres`), show which
one a return-maximising policy is pushed towards (:func:`markdown`). The command is
``scripts/reward_stop_steer.py``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

import park_env  # noqa: F401  (registers the env ids)
from park_env.task.suites import eval_seed

SWEEP, DRIVE = 31, 15
MANOEUVRES = (("stopped", 0.0), ("creep", 0.1))  # name, |speed action| during the sweep
SHAPED = {"excess_curvature_rate": 1.0}

# A manoeuvre's returns (default reward, with the term) and its metrics under the default.
Manoeuvre = tuple[float, float, dict[str, float]]


def episode(creep: float, reward: dict[str, float]) -> tuple[float, dict[str, float]]:
    """The return of the sweep-and-reverse episode reversing at ``creep`` during the sweep,
    under reward overrides ``reward``, and its ``max_curv_rate`` and ``dry_steer``."""
    env = gym.make(
        "park_env/ParallelParking-v0", config={"reward": reward, "terminate_on_collision": False}
    )
    env.reset(seed=eval_seed(0))
    actions = [(-creep, -1.0)] * SWEEP + [(-1.0, 0.0)] * DRIVE + [(0.0, 0.0)] * 10
    total = 0.0
    for k, a in enumerate(actions):
        _, r, terminated, truncated, _ = env.step(np.array(a, dtype=np.float32))
        total += float(r)
        if terminated or truncated:
            raise RuntimeError(f"episode ended at step {k}")
    metrics = env.unwrapped.state.metrics.episode_metrics(0)  # type: ignore[attr-defined]
    return total, {"max_curv_rate": metrics["max_curv_rate"], "dry_steer": metrics["dry_steer"]}


def manoeuvres() -> dict[str, Manoeuvre]:
    """Per manoeuvre of :data:`MANOEUVRES`: its two returns and its metrics."""
    out = {}
    for name, creep in MANOEUVRES:
        default, m = episode(creep, {})
        shaped, _ = episode(creep, SHAPED)
        out[name] = (default, shaped, m)
    return out


def markdown(results: dict[str, Any]) -> str:
    """``reward_stop_steer.md`` from :func:`manoeuvres`' results."""
    lines = [
        "# Steering at a stop under the default reward and with the excess-curvature-rate term",
        "",
        "`python scripts/reward_stop_steer.py` (free env, held-out scene `eval_seed(0)`): a "
        f"lock-to-lock sweep at rest ({SWEEP} steps), then {DRIVE} steps reversing towards the "
        "slot at cruise speed and 10 stopped; *stopped* holds the speed action at 0 during the "
        "sweep, *creep* reverses at 0.1 (0.03 m/s).",
        "",
        "| manoeuvre | return, default reward | return, excess_curvature_rate 1 "
        "| max_curv_rate (m⁻²) | dry_steer (rad) |",
        "|---|---:|---:|---:|---:|",
    ]
    for name, (default, shaped, m) in results.items():
        lines.append(
            f"| {name} | {default:.3f} | {shaped:.3f} | {m['max_curv_rate']:.2f} "
            f"| {m['dry_steer']:.3f} |"
        )
    gap_default = results["stopped"][0] - results["creep"][0]
    gap_shaped = results["stopped"][1] - results["creep"][1]
    lines += [
        "",
        f"Return of stopping minus creeping: {gap_default:+.3f} under the default reward, "
        f"{gap_shaped:+.3f} with the term. The default reward prices the steering the same "
        "whether the vehicle stands or creeps (0.1 per m⁻¹ of |Δκ|), so the difference comes "
        "from progress and heading alone and is small against the noise of a policy gradient; "
        "the term charges the creeping sweep its whole curvature change beyond 1 m⁻² per metre "
        "driven.",
        "",
    ]
    return "\n".join(lines)
