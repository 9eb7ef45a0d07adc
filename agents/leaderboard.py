"""The leaderboard: every agent on every randomised suite, one table of the headline metrics.

:func:`leaderboard_agents` is the default field (the main command's agents — the expert, the
stop-and-steer baseline and every shipped policy — with the adaptive expert,
:mod:`agents.adaptive`, and the closed-loop expert, :mod:`agents.replan`); :func:`leaderboard`
the Markdown table of the evaluations' rows per suite: per agent and suite the success rate
[95 % Wilson interval], the collisions and the mean episode time [95 % t interval];
:func:`reused_rows` reads an evaluation already run. The command is ``scripts/leaderboard.py``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agents.evaluate import DEFAULT_AGENTS, default_agent_specs, parse_agent_list, read_csv
from agents.report import t_interval, wilson_interval

DEFAULT_SUITES = ("standard", "tight", "disturbed", "tight_disturbed", "narrow")


def leaderboard_agents(agents: str | None) -> list[str]:
    """The agent specs of the comma-separated list ``agents``, or (``None``) the main
    command's agents with the adaptive and closed-loop experts after the built-in ones."""
    if agents is not None:
        return parse_agent_list(agents)
    specs = default_agent_specs()
    specs[len(DEFAULT_AGENTS) : len(DEFAULT_AGENTS)] = ["adaptive", "replan"]
    return specs


def cells(rows: Sequence[dict[str, Any]], agent: str) -> str:
    mine = [r for r in rows if r["agent"] == agent]
    parked = sum(r["success"] for r in mine)
    success = wilson_interval(parked, len(mine)).cell(2)
    time = t_interval([r["time"] for r in mine]).cell(1)
    return f"{success} ({parked}/{len(mine)}) | {sum(r['collision'] for r in mine)} | {time}"


def leaderboard(
    results: dict[str, list[dict[str, Any]]], agents: Sequence[str], episodes: int, vehicle: str
) -> str:
    suites = list(results)
    lines = [
        "# Leaderboard: every agent on every suite (`scripts/leaderboard.py`)",
        "",
        f"Vehicle `{vehicle}`, evaluation episodes 0–{episodes - 1} of each suite (`eval_seed(i)`, "
        "the same scenes for every agent). Per suite: success rate [95 % Wilson interval] "
        "(parked / episodes), collisions, mean episode time in s [95 % t interval]; the full "
        "tables are in `<suite>/summary.md`.",
        "",
        "| agent | " + " | ".join(f"`{s}` success | coll. | time (s)" for s in suites) + " |",
        "|---|" + "---|---:|---|" * len(suites),
    ]
    for agent in agents:
        lines.append(f"| {agent} | " + " | ".join(cells(results[s], agent) for s in suites) + " |")
    return "\n".join(lines) + "\n"


def reused_rows(folder: Path, suite: str, episodes: int, vehicle: str) -> list[dict[str, Any]]:
    """The CSV rows of an evaluation already in ``folder``; ``ValueError`` unless its run
    record is of ``suite``, ``vehicle`` and episodes 0 … ``episodes`` − 1."""
    try:
        run = json.loads((folder / "run.json").read_text())
        rows = read_csv(folder / "metrics.csv")
    except (OSError, ValueError) as e:
        raise ValueError(f"no evaluation to reuse in {str(folder)!r}: {e}") from None
    found = (run.get("suite"), run.get("vehicle"), run.get("episodes"), run.get("seed"))
    if found != (suite, vehicle, episodes, 0):
        raise ValueError(
            f"{str(folder)!r} holds suite, vehicle, episodes, seed {found}, not "
            f"{(suite, vehicle, episodes, 0)}"
        )
    return rows
