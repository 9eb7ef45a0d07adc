"""Reading stable-baselines3 model files without running code from them.

SB3's own ``load`` unpickles parts of a model file (the ``:serialized:`` entries of its ``data``
JSON: the policy class, spaces, schedules), so a crafted file runs code when it is loaded. Here a
model file is read as data only:

* ``data`` is parsed as JSON; its pickled ``:serialized:`` entries are never decoded. Only the
  readable copies SB3 writes beside them are used: the policy's constructor arguments
  (``policy_kwargs``: ``net_arch``, ``activation_fn`` by class name, ``log_std_init`` ...),
  ``use_sde`` and the observation space's shape.
* The policy is built afresh (SB3's ``MlpPolicy`` or ``MultiInputPolicy`` of the algorithm)
  for the env's spaces, and its weights come from ``policy.pth`` through
  ``torch.load(weights_only=True)``, whose unpickler accepts tensors and plain containers only.

The optimizer state, ``pytorch_variables.pth`` (SAC's entropy coefficient) and the replay buffer
are not read: acting needs none of them. Observation-normalisation statistics are read from an
``.npz`` file without pickle (:func:`read_normalizer`; :func:`save_normalizer` writes one from an
SB3 ``VecNormalize``).
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

WEIGHTS_ENTRY = "policy.pth"
# Activation classes a policy may name (the readable ``activation_fn`` SB3 writes).
ACTIVATION_NAMES = ("ReLU", "Tanh", "ELU", "LeakyReLU", "SiLU", "GELU", "Sigmoid")
# Policy constructor arguments read from the file; anything else is refused, not guessed.
POLICY_KWARGS = (
    "net_arch",
    "activation_fn",
    "log_std_init",
    "ortho_init",
    "use_sde",
    "use_expln",
    "squash_output",
    "full_std",
    "clip_mean",
    "n_critics",
    "n_quantiles",
    "share_features_extractor",
    "normalize_images",
)


def read_model_data(content: bytes, where: str) -> dict[str, Any]:
    """The ``data`` JSON of a model file's bytes (``ValueError`` naming ``where`` otherwise)."""
    try:
        with zipfile.ZipFile(io.BytesIO(content)) as z:
            data = json.loads(z.read("data"))
    except (KeyError, zipfile.BadZipFile, json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{where!r} is not a stable-baselines3 model file: {e}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{where!r} is not a stable-baselines3 model file: data is not an object")
    return data


def _readable(value: Any) -> Any:
    """A JSON value, or the readable text SB3 stores beside a pickled one, parsed as JSON."""
    if isinstance(value, str):
        try:
            return json.loads(value)
        except json.JSONDecodeError:
            return value
    return value


def _activation(text: Any, where: str) -> Any:
    import torch

    for name in ACTIVATION_NAMES:
        if text == f"<class 'torch.nn.modules.activation.{name}'>":
            return getattr(torch.nn, name)
    raise ValueError(
        f"{where!r}: unsupported activation_fn {text!r}; known: {list(ACTIVATION_NAMES)}"
    )


def policy_kwargs_of(data: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The policy's constructor arguments from the readable part of ``data``."""
    raw = data.get("policy_kwargs") or {}
    if not isinstance(raw, Mapping):
        raise ValueError(f"{where!r}: policy_kwargs is not an object")
    raw = {k: v for k, v in raw.items() if k not in (":type:", ":serialized:")}
    unknown = sorted(set(raw) - set(POLICY_KWARGS))
    if unknown:
        raise ValueError(
            f"{where!r}: policy argument(s) {unknown} cannot be rebuilt without unpickling; "
            f"supported: {list(POLICY_KWARGS)}"
        )
    kwargs = {k: _readable(v) for k, v in raw.items() if k != "activation_fn"}
    if "activation_fn" in raw:
        kwargs["activation_fn"] = _activation(raw["activation_fn"], where)
    if data.get("use_sde"):
        kwargs["use_sde"] = True
    return kwargs


def observation_shape(data: Mapping[str, Any]) -> tuple[int, ...] | None:
    """The shape of a Box observation space as the file records it (None for other spaces)."""
    space = data.get("observation_space")
    if not isinstance(space, Mapping) or "Box" not in str(space.get(":type:", "")):
        return None
    shape = _readable(space.get("_shape"))
    return tuple(int(n) for n in shape) if isinstance(shape, list) else None


def read_weights(content: bytes, where: str) -> dict[str, Any]:
    """The policy's state dict from ``policy.pth``, unpickled with ``weights_only=True``."""
    import torch

    try:
        with zipfile.ZipFile(io.BytesIO(content)) as z:
            weights = z.read(WEIGHTS_ENTRY)
        state = torch.load(io.BytesIO(weights), map_location="cpu", weights_only=True)
    except KeyError:
        raise ValueError(f"{where!r} has no {WEIGHTS_ENTRY}") from None
    except Exception as e:  # torch raises UnpicklingError or RuntimeError for refused content
        raise ValueError(f"{where!r}: {WEIGHTS_ENTRY} is not a plain state dict: {e}") from None
    if not isinstance(state, Mapping):
        raise ValueError(f"{where!r}: {WEIGHTS_ENTRY} is not a state dict")
    return dict(state)


def build_policy(
    algo: str,
    observation_space: gym.Space[Any],
    action_space: gym.Space[Any],
    policy_kwargs: Mapping[str, Any],
) -> Any:
    """A fresh SB3 policy of ``algo`` for the spaces (weights as initialised)."""
    from agents.algorithms import ALGORITHM_CLASSES

    aliases: Any = ALGORITHM_CLASSES[algo].policy_aliases
    dict_obs = isinstance(observation_space, gym.spaces.Dict)
    cls = aliases["MultiInputPolicy" if dict_obs else "MlpPolicy"]
    return cls(observation_space, action_space, lambda _: 0.0, **policy_kwargs)


def load_policy(
    content: bytes,
    where: str,
    algo: str,
    observation_space: gym.Space[Any],
    action_space: gym.Space[Any],
) -> Any:
    """The SB3 policy in a model file's bytes, for the env's spaces, ready to ``predict``.

    ``ValueError`` (naming ``where``) when the file's shape or weights do not fit the spaces."""
    data = read_model_data(content, where)
    kwargs = policy_kwargs_of(data, where)
    shape = observation_shape(data)
    expected = getattr(observation_space, "shape", None)
    if shape is not None and isinstance(observation_space, gym.spaces.Box) and shape != expected:
        raise ValueError(f"observation space mismatch: expected shape {expected}, got {shape}")
    policy = build_policy(algo, observation_space, action_space, kwargs)
    try:
        policy.load_state_dict(read_weights(content, where))
    except RuntimeError as e:
        raise ValueError(f"the weights do not fit the env's spaces: {e}") from None
    policy.set_training_mode(False)
    return policy


# -- observation normalisation -----------------------------------------------------------------
@dataclass(frozen=True)
class Normalizer:
    """SB3 ``VecNormalize``'s observation normalisation: (obs − mean) / √(var + ε), clipped."""

    mean: dict[str, np.ndarray]  # "" for a Box observation, else the Dict keys normalised
    var: dict[str, np.ndarray]
    clip_obs: float
    epsilon: float

    def _one(self, obs: Any, key: str) -> np.ndarray:
        scaled = (obs - self.mean[key]) / np.sqrt(self.var[key] + self.epsilon)
        return np.clip(scaled, -self.clip_obs, self.clip_obs).astype(np.float32)

    def normalize_obs(self, obs: Any) -> Any:
        if "" in self.mean:
            return self._one(obs, "")
        out = dict(obs)
        for key in self.mean:
            out[key] = self._one(obs[key], key)
        return out


def save_normalizer(vec_normalize: Any, path: str | Path) -> None:
    """Write an SB3 ``VecNormalize``'s observation statistics as an ``.npz`` (no pickle)."""
    rms = vec_normalize.obs_rms
    arrays: dict[str, Any] = {
        "clip_obs": np.array(float(vec_normalize.clip_obs)),
        "epsilon": np.array(float(vec_normalize.epsilon)),
    }
    if isinstance(rms, Mapping):
        for key in vec_normalize.norm_obs_keys:
            arrays[f"mean.{key}"], arrays[f"var.{key}"] = rms[key].mean, rms[key].var
    else:
        arrays["mean"], arrays["var"] = rms.mean, rms.var
    np.savez(path, **arrays)


def read_normalizer(path: str | Path) -> Normalizer:
    """The statistics :func:`save_normalizer` wrote (``ValueError`` naming the file)."""
    try:
        with np.load(path, allow_pickle=False) as f:
            arrays = {k: np.asarray(f[k]) for k in f.files}
    except (OSError, ValueError) as e:
        raise ValueError(f"cannot read the normalisation statistics {str(path)!r}: {e}") from None
    try:
        means = {
            k.removeprefix("mean").removeprefix("."): v
            for k, v in arrays.items()
            if k == "mean" or k.startswith("mean.")
        }
        variances = {k: arrays["var" if not k else f"var.{k}"] for k in means}
        if not means:
            raise KeyError("mean")
        return Normalizer(means, variances, float(arrays["clip_obs"]), float(arrays["epsilon"]))
    except KeyError as e:
        raise ValueError(f"{str(path)!r} lacks the statistics entry {e}") from None
