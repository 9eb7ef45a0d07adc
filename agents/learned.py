"""A learned policy: any stable-baselines3 PPO, SAC or TD3 model file, loaded by path.

The algorithm, the env and its config come from the sidecar ``<policy>.json`` next to the
model (``policy.zip`` → ``policy.json``) written by the training code::

    {"algo": "sac", "env_id": "park_env/ParallelParkingTrack-v0", "env_config": {...},
     "vec_normalize": "policy_vecnormalize.pkl"}          # optional, relative to the sidecar

Without a sidecar the algorithm is read from the model file itself (the policy class and the
algorithm's own hyper-parameters in its ``data`` entry) and the agent acts in the free env
with the default config. ``docs/evaluation.md`` defines the sidecar.

At the first reset the model is loaded (on the CPU) and its observation and action spaces are
checked against the env's: a mismatch raises ``ValueError`` naming both. Actions are the
policy's deterministic ones.
"""

from __future__ import annotations

import json
import pickle
import zipfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from agents.base import (
    DEFAULT_VEHICLE,
    EVALUATION_KEYS,
    FREE_ENV_ID,
    Agent,
    check_env_config,
    check_env_id,
)

ALGORITHMS = ("ppo", "sac", "td3", "tqc")
SIDECAR_KEYS = ("algo", "env_id", "env_config", "vec_normalize")


def sidecar_path(policy: str | Path) -> Path:
    """Where the sidecar of a model file lives: the same path with the suffix ``.json``."""
    return Path(policy).with_suffix(".json")


def detect_algorithm(policy: str | Path) -> str:
    """``ppo``, ``sac``, ``td3`` or ``tqc`` from an SB3 model file's ``data`` entry."""
    try:
        with zipfile.ZipFile(policy) as z:
            data = json.loads(z.read("data"))
    except (OSError, KeyError, zipfile.BadZipFile, json.JSONDecodeError) as e:
        raise ValueError(f"{str(policy)!r} is not a stable-baselines3 model file: {e}") from None
    module = str(data.get("policy_class", {}).get("__module__", ""))
    for algo in ("sac", "td3"):
        if f"stable_baselines3.{algo}." in module:
            return algo
    if "sb3_contrib.tqc." in module:
        return "tqc"

    if "clip_range" in data and "n_epochs" in data:  # PPO's hyper-parameters (A2C has neither)
        return "ppo"
    raise ValueError(
        f"cannot tell the algorithm of {str(policy)!r} (policy class from {module!r}); "
        f'write a sidecar {str(sidecar_path(policy))!r} with "algo" one of {list(ALGORITHMS)}'
    )


def read_sidecar(policy: str | Path) -> dict[str, Any]:
    """The sidecar's content, validated (``{}`` when there is none)."""
    path = sidecar_path(policy)
    if not path.exists():
        return {}
    try:
        values = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"cannot read the sidecar {str(path)!r}: {e}") from None
    if not isinstance(values, dict):
        raise ValueError(f"the sidecar {str(path)!r} must hold a JSON object, got {values!r}")
    unknown = sorted(set(values) - set(SIDECAR_KEYS))
    if unknown:
        raise ValueError(
            f"unknown key(s) {unknown} in the sidecar {str(path)!r}; known: {list(SIDECAR_KEYS)}"
        )
    algo = values.get("algo")
    if algo is not None and (not isinstance(algo, str) or algo.lower() not in ALGORITHMS):
        raise ValueError(
            f"sidecar {str(path)!r}: algo must be one of {list(ALGORITHMS)}, got {algo!r}"
        )
    if not isinstance(values.get("env_config", {}), dict):
        raise ValueError(f"sidecar {str(path)!r}: env_config must be an object")
    return values


def spaces_mismatch(expected: gym.Space[Any], actual: gym.Space[Any]) -> str | None:
    """Why a policy's space ``actual`` does not fit the env's ``expected``, or None."""
    if isinstance(expected, gym.spaces.Dict):
        if not isinstance(actual, gym.spaces.Dict):
            return f"expected a Dict space {expected}, got {actual}"
        if set(expected.spaces) != set(actual.spaces):
            return f"expected keys {sorted(expected.spaces)}, got {sorted(actual.spaces)}"
        for key, space in expected.spaces.items():
            why = spaces_mismatch(space, actual.spaces[key])
            if why is not None:
                return f"{key!r}: {why}"
        return None
    if isinstance(expected, gym.spaces.Box):
        if not isinstance(actual, gym.spaces.Box):
            return f"expected a Box space {expected}, got {actual}"
        if expected.shape != actual.shape:
            return f"expected shape {expected.shape}, got {actual.shape}"
        same_low = np.array_equal(expected.low, actual.low)
        if not (same_low and np.array_equal(expected.high, actual.high)):
            return (
                f"expected bounds [{expected.low}, {expected.high}], "
                f"got [{actual.low}, {actual.high}]"
            )
        return None
    return None if expected == actual else f"expected {expected}, got {actual}"


class LearnedAgent(Agent):
    """A stable-baselines3 policy loaded from ``policy`` (a model ``.zip``)."""

    def __init__(self, policy: str | Path, vehicle: str = DEFAULT_VEHICLE) -> None:
        super().__init__(vehicle)
        path = Path(policy)
        if not path.is_file():
            raise ValueError(f"policy file {str(policy)!r} does not exist")
        sidecar = read_sidecar(path)
        self.policy_path = path
        self.name = path.stem
        self.algo = str(sidecar.get("algo") or detect_algorithm(path)).lower()
        self.env_id = check_env_id(str(sidecar.get("env_id", FREE_ENV_ID)))
        config = dict(sidecar.get("env_config", {}))
        trained_vehicle = config.pop("vehicle", vehicle)
        if trained_vehicle != vehicle:
            raise ValueError(
                f"policy {str(path)!r} was trained for vehicle {trained_vehicle!r}, "
                f"the evaluation drives {vehicle!r}"
            )
        for key in EVALUATION_KEYS:
            config.pop(key, None)  # the evaluation's suite replaces the training suite
        self._env_config = check_env_config(config)
        normalizer = sidecar.get("vec_normalize")
        self.vec_normalize = None if normalizer is None else path.parent / str(normalizer)
        if self.vec_normalize is not None and not self.vec_normalize.is_file():
            raise ValueError(
                f"the VecNormalize statistics {str(self.vec_normalize)!r} named by "
                f"{str(sidecar_path(path))!r} do not exist"
            )
        self._model: Any = None
        self._normalizer: Any = None

    @property
    def env_config(self) -> dict[str, Any]:
        return dict(self._env_config)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_model"] = None  # reloaded in the process that acts
        state["_normalizer"] = None
        return state

    def load(self) -> None:
        """Load the model and check its spaces against the env's (``ValueError`` if they differ)."""
        import torch

        from agents.algorithms import ALGORITHM_CLASSES

        # Small MLPs run fastest on one thread; an evaluation runs episodes in parallel.
        torch.set_num_threads(1)

        cls: Any = ALGORITHM_CLASSES[self.algo]
        env = gym.make(self.env_id, config={"vehicle": self.vehicle, **self.env_config})
        try:
            try:
                model = cls.load(str(self.policy_path), device="cpu")
            except Exception:
                # A HER replay buffer needs the env (for compute_reward) to be rebuilt.
                from stable_baselines3.common.vec_env import DummyVecEnv

                try:
                    vec = DummyVecEnv([lambda: env.unwrapped])
                    model = cls.load(str(self.policy_path), env=vec, device="cpu")
                except Exception as e:  # a corrupt or foreign file: say which and why
                    raise ValueError(
                        f"cannot load {str(self.policy_path)!r} as {self.algo.upper()}: {e}"
                    ) from None
            for what, expected, actual in (
                ("observation", env.observation_space, model.observation_space),
                ("action", env.action_space, model.action_space),
            ):
                why = spaces_mismatch(expected, actual)
                if why is not None:
                    raise ValueError(
                        f"policy {str(self.policy_path)!r} does not fit {self.env_id} "
                        f"({self.vehicle}): {what} space mismatch: {why}"
                    )
        finally:
            env.close()
        if self.vec_normalize is not None:
            with open(self.vec_normalize, "rb") as f:
                self._normalizer = pickle.load(f)
        self._model = model

    def check(self) -> None:
        if self._model is None:
            self.load()

    def reset(self, observation: Any, info: dict[str, Any]) -> None:
        if self._model is None:
            self.load()

    def act(self, observation: Any) -> np.ndarray:
        if self._model is None:
            raise RuntimeError(f"{self.name}: call reset() before act()")
        if self._normalizer is not None:
            observation = self._normalizer.normalize_obs(observation)
        action, _ = self._model.predict(observation, deterministic=True)
        # SB3 clips (PPO) or squashes (SAC, TD3) into the Box; float32 rounding aside.
        return np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
