"""The interface every agent of the evaluation implements.

An agent acts in one registered env (``env_id``) configured with ``env_config`` overrides on
top of the evaluation's vehicle and suite. The evaluation calls :meth:`Agent.reset` with the
first observation and the reset ``info`` of every episode, then :meth:`Agent.act` once per
control step; an action is the env's normalised action in [−1, 1]².

A new agent is one small class::

    class ReverseAgent(Agent):
        name = "reverse"

        def reset(self, observation, info):
            pass

        def act(self, observation):
            return np.array([-1.0, 0.0])

Agents are pickled to the evaluation's worker processes, so they keep no open resources
between episodes (a learned agent loads its model lazily in the worker).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from park_env import ENV_IDS
from park_env.core.path import PathSamples
from park_env.core.vehicle import vehicle_preset
from park_env.envs.config import EnvConfig, ResolvedEnvConfig
from park_env.registration import FREE_ID
from park_env.sim.kinematics import ActuatorParams, make_state

FREE_ENV_ID = FREE_ID
DEFAULT_VEHICLE = "romeo-4r"
# Keys of the env config that the evaluation sets for every agent alike.
EVALUATION_KEYS = ("vehicle", "suite")


def check_env_id(env_id: str) -> str:
    """``env_id`` if it is one of park_env's registered envs, else ``ValueError`` naming it."""
    if env_id not in ENV_IDS:
        raise ValueError(f"unknown env id {env_id!r}; choose one of {sorted(ENV_IDS)}")
    return env_id


def check_env_config(env_config: Mapping[str, Any]) -> dict[str, Any]:
    """The overrides as a dict, validated by :class:`EnvConfig` (vehicle and suite excluded)."""
    overrides = dict(env_config)
    fixed = sorted(set(overrides) & set(EVALUATION_KEYS))
    if fixed:
        raise ValueError(
            f"env_config must not set {fixed}: the evaluation sets them for every agent"
        )
    EnvConfig.from_overrides(None, overrides)  # raises naming an unknown key or a bad value
    return overrides


class Agent(ABC):
    """A controller acting in one park_env env (see the module docstring).

    ``vehicle`` is the preset the agent drives (the evaluation's vehicle). Subclasses set the
    class attribute ``name`` (or an instance attribute), and override ``env_id`` and
    :attr:`env_config` when they act in another env or with other settings.
    """

    name: str = "agent"
    env_id: str = FREE_ENV_ID

    def __init__(self, vehicle: str = DEFAULT_VEHICLE) -> None:
        vehicle_preset(vehicle)  # raises naming an unknown preset
        self.vehicle = vehicle

    @property
    def env_config(self) -> dict[str, Any]:
        """Env config overrides beyond the evaluation's ``vehicle`` and ``suite``."""
        return {}

    def config(self, suite: str = "standard") -> ResolvedEnvConfig:
        """The resolved config of the env this agent acts in, for ``suite``."""
        overrides = {"vehicle": self.vehicle, "suite": suite, **self.env_config}
        return EnvConfig.from_overrides(None, overrides).resolved()

    def check(self) -> None:
        """Raise ``ValueError`` if the agent cannot act (called once before an evaluation)."""
        return None

    @abstractmethod
    def reset(self, observation: Any, info: dict[str, Any]) -> None:
        """Start an episode from the env's first observation and reset ``info``."""

    @abstractmethod
    def act(self, observation: Any) -> np.ndarray:
        """The normalised action in [−1, 1]² for ``observation``."""

    def driven_plans(self) -> list[DrivenPlan]:
        """The plans the agent drove in the episode just run, when it plans itself (a
        re-planning agent); none by default. The evaluation writes them to the log."""
        return []


@dataclass(frozen=True)
class DrivenPlan:
    """One plan an agent drove: from log row ``step`` on (the state it planned from), made
    because of ``trigger`` (``initial``, ``tracking``, ``move_end``, ``correction``), of kind
    ``kind`` (the planner's outcome, or ``direct``, ``one_shot``, ``multi_move``), its path,
    speed (m/s) and the wheelbase (m) of the vehicle it was planned for."""

    step: int
    trigger: str
    kind: str
    path: PathSamples
    speed: float
    wheelbase: float


def state_from_observation(observation: Any, config: ResolvedEnvConfig) -> np.ndarray:
    """The kinematic state ``(5,)`` (x, y, heading, speed, steer) from an observation.

    Uses only the observation's first six entries, ``x/L, y/L, cos θ, sin θ, v/v_max, φ/φmax``
    (:mod:`park_env.envs.batch`), with L, v_max and φmax of the resolved ``config``.
    A ``Dict`` observation (goal-conditioned envs) is read from its ``observation`` entry.
    """
    if isinstance(observation, Mapping):
        observation = observation["observation"]
    obs = np.asarray(observation, dtype=float)
    if obs.ndim != 1 or obs.shape[0] < 6:
        raise ValueError(f"observation must be a vector of at least 6 entries, got {obs.shape}")
    v = config.vehicle_params
    length = v.length
    return make_state(
        obs[0] * length,
        obs[1] * length,
        np.arctan2(obs[3], obs[2]),
        obs[4] * config.max_speed,
        obs[5] * v.max_steer,
    )


def actuator_of(config: ResolvedEnvConfig) -> ActuatorParams:
    """The nominal actuator of the config's vehicle (the controller's model of the plant)."""
    return ActuatorParams.from_vehicle(config.vehicle_params, max_speed=config.max_speed)
