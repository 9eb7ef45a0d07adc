"""A training run's checkpoint: what ``park-bench train --resume`` continues from.

``<run>/checkpoint/`` holds ``model.zip`` (SB3's file: policy and optimizer weights, the env
steps) and ``state.json`` (the config, the env steps, the validations so far and the best
score, the curriculum's starts, the wall time). A checkpoint is written whole or not at all:
into ``checkpoint.tmp/``, then renamed over the previous one. It is read back without
unpickling: every weight file through ``torch.load(weights_only=True)``
(:func:`restore_weights`); SB3's pickled ``data`` entries are not decoded.

Not kept: an off-policy algorithm's replay buffer (a resumed SAC/TD3/TQC run refills it) and
the training envs' positions in their scene streams (a resumed run starts the streams again),
so a resumed run is a continuation, not a bit-identical replay of an uninterrupted one.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import zipfile
from pathlib import Path
from typing import Any

from stable_baselines3.common.base_class import BaseAlgorithm

CHECKPOINT = "checkpoint"
STATE = "state.json"
MODEL = "model.zip"


def checkpoint_dir(run_dir: Path) -> Path:
    return run_dir / CHECKPOINT


def write_checkpoint(run_dir: Path, model: BaseAlgorithm, state: dict[str, Any]) -> Path:
    """Write ``model`` and ``state`` as the run's checkpoint, replacing the previous one whole."""
    final = checkpoint_dir(run_dir)
    tmp = run_dir / f"{CHECKPOINT}.tmp"
    old = run_dir / f"{CHECKPOINT}.old"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    model.save(tmp / MODEL)
    (tmp / STATE).write_text(json.dumps(state, indent=1) + "\n")
    shutil.rmtree(old, ignore_errors=True)
    if final.exists():
        os.replace(final, old)
    os.replace(tmp, final)
    shutil.rmtree(old, ignore_errors=True)
    return final


def read_state(run_dir: Path) -> dict[str, Any]:
    """The checkpoint's ``state.json`` (``ValueError`` naming the folder when there is none)."""
    path = checkpoint_dir(run_dir) / STATE
    old = run_dir / f"{CHECKPOINT}.old" / STATE
    if not path.is_file() and old.is_file():  # stopped between the two renames
        os.replace(old.parent, checkpoint_dir(run_dir))
    try:
        state = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"no checkpoint to resume in {str(run_dir)!r}: {e}") from None
    if not isinstance(state, dict) or "env_steps" not in state:
        raise ValueError(f"{str(path)!r} is not a checkpoint state")
    return state


def restore_weights(run_dir: Path, model: BaseAlgorithm) -> None:
    """Load the checkpoint's weights and optimizer states into ``model`` (weights only)."""
    import torch

    path = checkpoint_dir(run_dir) / MODEL
    names, variables = model._get_torch_save_params()
    try:
        with zipfile.ZipFile(path) as z:
            params = {
                n: torch.load(io.BytesIO(z.read(f"{n}.pth")), weights_only=True) for n in names
            }
            tensors = {}
            if variables and "pytorch_variables.pth" in z.namelist():
                raw = z.read("pytorch_variables.pth")
                tensors = torch.load(io.BytesIO(raw), weights_only=True)
    except (OSError, KeyError, zipfile.BadZipFile) as e:
        raise ValueError(f"cannot read the checkpoint {str(path)!r}: {e}") from None
    model.set_parameters(params, exact_match=True, device="cpu")
    for name, tensor in tensors.items():  # e.g. SAC's log_ent_coef
        target: Any = model
        for part in name.split("."):
            target = getattr(target, part)
        target.data = tensor.data
