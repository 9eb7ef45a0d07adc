"""Steering at a stop: what the default reward and the excess-curvature-rate term say about
holding still while steering against creeping while steering.

    python scripts/reward_stop_steer.py [--out results/baselines/reward_stop_steer.md]

From the start pose of held-out scene eval_seed(0) of the free env, at rest, the steering
sweeps to full lock towards the kerb (31 steps at the steering-rate limit) and the vehicle
then reverses towards the slot at cruise speed for 15 steps: *stopped* holds the speed
action at 0 during the sweep, *creep* reverses at 0.1 (0.03 m/s). The returns of both under
the default reward and with ``reward.excess_curvature_rate`` = 1, and the benchmark's
``max_curv_rate`` and ``dry_steer`` of each, show which one a return-maximising policy is
pushed towards.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np

import park_env  # noqa: F401  (registers the env ids)
from park_env.task.suites import eval_seed

SWEEP, DRIVE = 31, 15


def episode(creep: float, reward: dict[str, float]) -> tuple[float, dict[str, float]]:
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("results/baselines/reward_stop_steer.md"))
    args = parser.parse_args()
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
    returns = {}
    for name, creep in (("stopped", 0.0), ("creep", 0.1)):
        default, m = episode(creep, {})
        shaped, _ = episode(creep, {"excess_curvature_rate": 1.0})
        returns[name] = (default, shaped)
        lines.append(
            f"| {name} | {default:.3f} | {shaped:.3f} | {m['max_curv_rate']:.2f} "
            f"| {m['dry_steer']:.3f} |"
        )
    gap_default = returns["stopped"][0] - returns["creep"][0]
    gap_shaped = returns["stopped"][1] - returns["creep"][1]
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
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines))
    print(args.out.read_text())


if __name__ == "__main__":
    main()
