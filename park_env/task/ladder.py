"""A difficulty ladder for reinforcement learning: named env configs from easy to the benchmark.

Each :class:`Level` is a set of :class:`park_env.envs.config.EnvConfig` overrides that changes
one thing at a time on the way to the benchmark's task (``start``, the ``standard`` suite from
the scene's start pose with the contract's tolerance):

* where an episode starts — near the goal on the expert's path (``near_goal``: 90–97 % of
  the path driven, the last 0.4–1.3 m of the final reverse, a 200-step horizon), stopped at
  the reversing point (``reversing``: the final reverse manoeuvre, no gear change), or at the
  scene's start pose on the driving line (``start``: forward to the reversing point, stop,
  reverse);
* the success tolerance — the contract's 0.10 m / 0.05 m / 2° or a loose one (``*_loose``:
  0.50 m / 0.25 m / 10°, five times wider, closer to highway-env ``parking-v0``'s goal test,
  which accepts positions about a metre off); stopped is required at every level;
* disturbances — ``start_disturbed`` is the ``disturbed`` suite (actuator lags, wheelbase
  mismatch, start-pose noise) from the start pose.

Levels apply to every env id (free, tracking, residual, goal). ``level_overrides(name, extra)``
gives the overrides of a level with further ``EnvConfig`` overrides on top (the level's
``success`` merged, not replaced); :data:`LEVELS` lists them in order of difficulty.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

LOOSE_SUCCESS: dict[str, float] = {
    "longitudinal": 0.50,
    "lateral": 0.25,
    "heading": math.radians(10.0),
}
NEAR_GOAL_SHARE = (0.9, 0.97)


@dataclass(frozen=True)
class Level:
    """One rung: a name, what it changes, and its ``EnvConfig`` overrides."""

    name: str
    description: str
    overrides: Mapping[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "description": self.description, "overrides": _plain(self)}


def _plain(level: Level) -> dict[str, Any]:
    return {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in level.overrides.items()}


NEAR_GOAL_STEPS = 200  # 20 s for the last 0.4-1.3 m and a steering sweep: a short horizon
_NEAR = {"start_share": NEAR_GOAL_SHARE, "max_episode_steps": NEAR_GOAL_STEPS}
_REVERSING = {"start_from": "reversing_point"}
_LOOSE = {"success": LOOSE_SUCCESS}

LEVELS: dict[str, Level] = {
    level.name: level
    for level in (
        Level(
            "near_goal_loose",
            "start on the expert's path 90-97 % along it; loose tolerance",
            {**_NEAR, **_LOOSE},
        ),
        Level("near_goal", "start on the expert's path 90-97 % along it", _NEAR),
        Level(
            "reversing_loose",
            "start stopped at the reversing point (no gear change left); loose tolerance",
            {**_REVERSING, **_LOOSE},
        ),
        Level(
            "reversing", "start stopped at the reversing point (no gear change left)", _REVERSING
        ),
        Level(
            "start_loose",
            "the scene's start pose (forward, gear change, reverse); loose tolerance",
            _LOOSE,
        ),
        Level("start", "the benchmark's task: standard suite from the start pose", {}),
        Level(
            "start_disturbed",
            "the disturbed suite from the start pose (lags, wheelbase mismatch, pose noise)",
            {"suite": "disturbed"},
        ),
    )
}


def get_level(name: str) -> Level:
    """The level called ``name``."""
    try:
        return LEVELS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown level {name!r}; choose one of {list(LEVELS)}") from None


def level_overrides(name: str, extra: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The ``EnvConfig`` overrides of level ``name`` with ``extra`` on top; a nested
    ``success`` or ``reward`` dict in ``extra`` is merged into the level's."""
    out = _plain(get_level(name))
    for key, value in dict(extra or {}).items():
        if key in ("success", "reward") and isinstance(value, Mapping):
            base = out.get(key)
            out[key] = {**(dict(base) if isinstance(base, Mapping) else {}), **dict(value)}
        else:
            out[key] = value
    return out
