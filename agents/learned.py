"""A learned policy: any stable-baselines3 PPO, SAC, TD3 or TQC model file, loaded by path.

The algorithm, the env and its config come from the sidecar ``<policy>.json`` next to the
model (``policy.zip`` → ``policy.json``) written by the training code::

    {"algo": "sac", "env_id": "park_env/ParallelParkingTrack-v0", "env_config": {...},
     "vec_normalize": "policy_vecnormalize.npz"}   # optional, in the policy's folder

Without a sidecar the algorithm is read from the model file itself (the policy class and the
algorithm's own hyper-parameters in its ``data`` entry) and the agent acts in the free env
with the default config. ``docs/evaluation.md`` defines the sidecar.

At the first reset the model is loaded (on the CPU) without unpickling anything but tensors
(:mod:`agents.policy_file`): the policy is built for the env's spaces from the file's readable
settings and its weights are read with ``torch.load(weights_only=True)``; a file whose shape or
weights do not fit the env raises ``ValueError`` naming both. A policy in a folder whose
``manifest.json`` lists it is checked against its sha256 first (:mod:`agents.manifest`).
Actions are the policy's deterministic ones.
"""

from __future__ import annotations

import json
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
from agents.manifest import ManifestEntry, check_hash, manifest_entry
from agents.policy_file import Normalizer, load_policy, read_model_data, read_normalizer

ALGORITHMS = ("ppo", "sac", "td3", "tqc")
SIDECAR_KEYS = ("algo", "env_id", "env_config", "vec_normalize")


def sidecar_path(policy: str | Path) -> Path:
    """Where the sidecar of a model file lives: the same path with the suffix ``.json``."""
    return Path(policy).with_suffix(".json")


def detect_algorithm(policy: str | Path) -> str:
    """``ppo``, ``sac``, ``td3`` or ``tqc`` from an SB3 model file's ``data`` entry."""
    try:
        content = Path(policy).read_bytes()
    except OSError as e:
        raise ValueError(f"cannot read the model file {str(policy)!r}: {e}") from None
    data = read_model_data(content, str(policy))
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


def normalizer_path(policy: Path, name: Any) -> Path:
    """The ``vec_normalize`` file a sidecar names: an ``.npz`` inside the policy's folder."""
    side = str(sidecar_path(policy))
    folder = policy.parent.resolve()
    target = (policy.parent / str(name)).resolve()
    if not target.is_relative_to(folder):
        raise ValueError(
            f"the sidecar {side!r} names vec_normalize {name!r} outside the policy's folder "
            f"{str(folder)!r}"
        )
    if target.suffix != ".npz":
        raise ValueError(
            f"the sidecar {side!r} names vec_normalize {name!r}: it must be an .npz of the "
            "statistics (agents.policy_file.save_normalizer); pickled VecNormalize files are "
            "not loaded"
        )
    if not target.is_file():
        raise ValueError(
            f"the VecNormalize statistics {str(target)!r} named by {side!r} do not exist"
        )
    return target


class LearnedAgent(Agent):
    """A stable-baselines3 policy loaded from ``policy`` (a model ``.zip``)."""

    def __init__(self, policy: str | Path, vehicle: str = DEFAULT_VEHICLE) -> None:
        super().__init__(vehicle)
        path = Path(policy)
        if not path.is_file():
            raise ValueError(f"policy file {str(policy)!r} does not exist")
        self.manifest: ManifestEntry | None = manifest_entry(path)
        self._verify_sidecar(path)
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
        self.vec_normalize = None if normalizer is None else normalizer_path(path, normalizer)
        self._model: Any = None
        self._normalizer: Normalizer | None = None

    def _verify_sidecar(self, path: Path) -> None:
        side = sidecar_path(path)
        if self.manifest is None or self.manifest.sidecar_sha256 is None or not side.is_file():
            return
        manifest = path.parent / "manifest.json"
        check_hash(side, side.read_bytes(), self.manifest.sidecar_sha256, manifest)

    @property
    def env_config(self) -> dict[str, Any]:
        return dict(self._env_config)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_model"] = None  # reloaded in the process that acts
        state["_normalizer"] = None
        return state

    def load(self) -> None:
        """Load the policy for its env's spaces (``ValueError`` if the file does not fit)."""
        import torch

        # Small MLPs run fastest on one thread; an evaluation runs episodes in parallel.
        torch.set_num_threads(1)
        content = self.policy_path.read_bytes()  # hashed and parsed from the same bytes
        if self.manifest is not None:
            manifest = self.policy_path.parent / "manifest.json"
            check_hash(self.policy_path, content, self.manifest.sha256, manifest)
        env = gym.make(self.env_id, config={"vehicle": self.vehicle, **self.env_config})
        try:
            where = str(self.policy_path)
            model = load_policy(content, where, self.algo, env.observation_space, env.action_space)
        except ValueError as e:
            raise ValueError(
                f"policy {str(self.policy_path)!r} does not fit {self.env_id} ({self.vehicle}): {e}"
            ) from None
        finally:
            env.close()
        if self.vec_normalize is not None:
            self._normalizer = read_normalizer(self.vec_normalize)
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
