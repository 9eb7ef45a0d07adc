"""Success of trained policies by where the episode starts along the expert's path.

:func:`success_by_start` drives, for one policy (an SB3 PPO zip with its sidecar) and each start
share f, one episode in each of N validation scenes (``validation_seed(i)``) starting stopped on
the expert's path with the share f of it driven (the env's ``start_share = (f, f)``; f = 0 is
the scene's start pose, the benchmark's task), deterministically; :func:`markdown` is the table
of the success and collision rates. The command is ``scripts/success_by_start.py``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from stable_baselines3 import PPO

from agents.bc import validate
from agents.learned import read_sidecar, sidecar_path
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import validation_seed

COLUMNS = ("policy", "start_share", "episodes", "success_rate", "collision_rate")


def success_by_start(
    policy: Path, shares: Sequence[float], episodes: int
) -> list[dict[str, object]]:
    """One row per start share: the policy's success and collision rates there. The sidecar is
    ``<policy>.json``, or for a model inside a run directory (``<run>/final_model.zip``) the
    run's ``<run>.json``."""
    if episodes < 1:
        raise ValueError(f"episodes must be at least 1, got {episodes!r}")
    in_run_dir = not sidecar_path(policy).is_file()
    sidecar = read_sidecar(policy.parent if in_run_dir else policy)
    if not sidecar:
        raise ValueError(
            f"no sidecar for {str(policy)!r}: neither {str(sidecar_path(policy))!r} "
            f"nor {str(sidecar_path(policy.parent))!r}"
        )
    if sidecar["algo"] != "ppo":
        raise ValueError(f"{policy}: only PPO policies are supported, got {sidecar['algo']!r}")
    model = PPO.load(policy, device="cpu")
    rows: list[dict[str, object]] = []
    for share in shares:
        config = {**sidecar["env_config"], "start_share": (share, share)}
        env = ParkingVecEnv(sidecar["env_id"], episodes, config)
        checked = validate(env, model.policy, validation_seed(0))
        env.close()
        rows.append(
            {
                "policy": f"{policy.parent.name}/{policy.stem}" if in_run_dir else policy.stem,
                "start_share": share,
                "episodes": episodes,
                "success_rate": checked.success_rate,
                "collision_rate": checked.collision_rate,
            }
        )
    return rows


def markdown(rows: list[dict[str, object]], shares: Sequence[float]) -> str:
    policies = list(dict.fromkeys(str(r["policy"]) for r in rows))
    head = "| policy | " + " | ".join(f"from {s:g}" for s in shares) + " |"
    lines = [head, "|---|" + "---:|" * len(shares)]
    for p in policies:
        cells = []
        for s in shares:
            (row,) = [r for r in rows if r["policy"] == p and r["start_share"] == s]
            cells.append(f"{row['success_rate']:.2f} ({row['collision_rate']:.2f})")
        lines.append(f"| `{p}` | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def report(rows: list[dict[str, object]], shares: Sequence[float], episodes: int) -> str:
    """The Markdown file: what the table holds, then :func:`markdown`."""
    return (
        "Success rate (collision rate) from starts on the expert's path with the given share of "
        f"it driven; {episodes} validation scenes each, deterministic policy.\n\n"
        + markdown(rows, shares)
    )
