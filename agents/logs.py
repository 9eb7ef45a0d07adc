"""Trajectory logs: one compressed NumPy file (``.npz``) per evaluated episode.

A log holds, as 1-D ``float64`` arrays of equal length T + 1 (row 0: the initial state, row k:
the state after control step k):

* ``t`` (s), ``x``, ``y`` (m, rear-axle midpoint), ``heading`` (rad, unwrapped), ``speed`` (m/s,
  signed), ``steer`` (rad), ``steer_rate`` (rad/s, applied over the step ending at the row,
  ``Δsteer / dt``; row 0: 0) — :data:`park_env.task.metrics.LOG_COLUMNS`;
* ``action_speed``, ``action_steer``: the normalised action applied over the step ending at the
  row (row 0: 0);

the expert plan's path as ``reference_x``, ``reference_y``, ``reference_heading``,
``reference_curvature``, ``reference_s``, ``reference_direction`` (the plan file's path fields;
the reference of the tracking error), and ``meta``: one JSON string with ``format``,
``agent``, ``env_id``, ``env_config`` (resolved), ``suite``, ``episode``, ``seed``, ``scene``
and ``vehicle`` (as in the plan file, so :func:`park_env.core.plan_file.scene_of_plan_file`
rebuilds the scene), ``success_tolerance``, ``disturbance``, ``start_pose``, ``plan``
(outcome, speed, δ, R1, R2, Lp) and ``outcome`` (terminated, truncated, steps, success,
collision and the metrics the env reported).

An agent that plans itself (the closed-loop ``replan`` expert) drives several plans in one
episode; its log adds them (format ``/2``): the arrays ``agent_plan_x``, ``agent_plan_y``,
``agent_plan_heading``, ``agent_plan_curvature``, ``agent_plan_s``, ``agent_plan_direction``
(every plan's path, one after the other) and ``meta["agent_plans"]``, one record per plan in
order: ``step`` (the log row it was planned from), ``trigger``, ``kind``, ``speed`` (m/s),
``wheelbase`` (m, of the vehicle it was planned for), ``first`` and ``samples`` (its rows in the
``agent_plan_*`` arrays). :meth:`TrajectoryLog.agent_plan_paths` splits them again and
:func:`agent_plan_problems` re-checks each on the rebuilt scene. A log without them (every
other agent's, and every ``/1`` log) reads the same.

Read a log with ``numpy.load(path)`` (no pickle needed) or :func:`read_log`;
:meth:`TrajectoryLog.metrics` recomputes every metric with
:func:`park_env.task.metrics.metrics_from_log`.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from park_env.core.path import PATH_FIELDS, PathSamples
from park_env.core.plan_file import scene_of_plan_file
from park_env.core.scene import Scene, path_problem
from park_env.task.metrics import LOG_COLUMNS, metrics_from_log
from park_env.task.success import SuccessTolerance

LOG_FORMAT = "park_env.trajectory_log/2"
READABLE_FORMATS = ("park_env.trajectory_log/1", LOG_FORMAT)  # /2 adds the agent's own plans
ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # the earliest a zip file can record
ACTION_COLUMNS = ("action_speed", "action_steer")
COLUMNS = (*LOG_COLUMNS, *ACTION_COLUMNS)
REFERENCE_COLUMNS = tuple(f"reference_{f}" for f in PATH_FIELDS)
AGENT_PLAN_COLUMNS = tuple(f"agent_plan_{f}" for f in PATH_FIELDS)
AGENT_PLAN_KEYS = ("step", "trigger", "kind", "speed", "wheelbase", "first", "samples")
META_KEYS = (
    "format",
    "agent",
    "env_id",
    "env_config",
    "suite",
    "episode",
    "seed",
    "scene",
    "vehicle",
    "success_tolerance",
    "disturbance",
    "start_pose",
    "plan",
    "outcome",
)


@dataclass(frozen=True)
class TrajectoryLog:
    """One episode: per-step columns, the expert plan's path and the metadata."""

    columns: dict[str, np.ndarray]
    reference: PathSamples
    meta: dict[str, Any]
    # The agent's own plans, one after the other (empty: it drove the episode's plan alone);
    # meta["agent_plans"] says where each begins.
    agent_plans: PathSamples | None = None

    def __post_init__(self) -> None:
        missing = [c for c in COLUMNS if c not in self.columns]
        if missing:
            raise ValueError(f"log is missing column(s) {missing}; required: {list(COLUMNS)}")
        rows = {c: np.shape(self.columns[c]) for c in COLUMNS}
        if len(set(rows.values())) != 1 or len(next(iter(rows.values()))) != 1:
            raise ValueError(f"log columns must be 1-D and of one length, got shapes {rows}")
        if len(self.reference) < 1:
            raise ValueError("the reference path has no samples")
        absent = [k for k in META_KEYS if k not in self.meta]
        if absent:
            raise ValueError(f"log metadata is missing key(s) {absent}")
        records = self.meta.get("agent_plans", [])
        total = sum(int(r["samples"]) for r in records)
        have = 0 if self.agent_plans is None else len(self.agent_plans)
        if total != have or any(set(AGENT_PLAN_KEYS) - set(r) for r in records):
            raise ValueError(
                f"the agent plans' records ({len(records)}, {total} samples, keys "
                f"{list(AGENT_PLAN_KEYS)}) do not match the {have} agent_plan samples"
            )

    def agent_plan_paths(self) -> list[tuple[dict[str, Any], PathSamples]]:
        """Each plan the agent drove: its record and its path (none for most agents)."""
        out = []
        for r in self.meta.get("agent_plans", []):
            assert self.agent_plans is not None
            rows = slice(int(r["first"]), int(r["first"]) + int(r["samples"]))
            p = self.agent_plans
            out.append((r, PathSamples(*(getattr(p, f)[rows] for f in PATH_FIELDS))))
        return out

    def __len__(self) -> int:
        return len(self.columns["t"])

    def scene(self) -> Scene:
        """The scene rebuilt from the logged parameters and vehicle."""
        return scene_of_plan_file(self.meta)

    def tolerance(self) -> SuccessTolerance:
        return SuccessTolerance(**self.meta["success_tolerance"])

    def metrics(self) -> dict[str, float]:
        """Every metric recomputed from the log (collisions re-checked on the scene)."""
        return metrics_from_log(
            self.columns,
            self.scene(),
            tolerance=self.tolerance(),
            reference=self.reference,
        )

    @property
    def reference_xy(self) -> np.ndarray:
        """``(M, 2)`` rear-axle points of the reference path."""
        return np.stack([self.reference.x, self.reference.y], axis=1)


def log_bytes(log: TrajectoryLog) -> bytes:
    """The ``.npz`` file of ``log``: as ``numpy.savez_compressed``, with a fixed time stamp, so
    the same log gives the same bytes."""
    arrays: dict[str, Any] = {c: np.asarray(log.columns[c], dtype=float) for c in COLUMNS}
    for name in PATH_FIELDS:
        arrays[f"reference_{name}"] = np.asarray(getattr(log.reference, name), dtype=float)
        if log.agent_plans is not None:
            arrays[f"agent_plan_{name}"] = np.asarray(getattr(log.agent_plans, name), dtype=float)
    meta = json.dumps(json_ready(log.meta), sort_keys=True, allow_nan=False)
    arrays["meta"] = np.array(meta)
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name, array in arrays.items():
            info = zipfile.ZipInfo(f"{name}.npy", date_time=ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            with z.open(info, "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.asanyarray(array), allow_pickle=False)
    return buffer.getvalue()


def write_file(path: str | Path, content: bytes) -> None:
    """Write ``content`` to ``path`` whole (parent directories are created): a temporary
    file renamed, so no half-written file has the name."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(target.name + ".tmp")
    tmp.write_bytes(content)
    os.replace(tmp, target)


def write_log(path: str | Path, log: TrajectoryLog) -> None:
    """Write ``log`` to ``path`` (a ``.npz`` file, :func:`log_bytes`) whole."""
    write_file(path, log_bytes(log))


def read_log(path: str | Path) -> TrajectoryLog:
    """The log in ``path``; ``ValueError`` naming the file if it is not one."""
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError) as e:
        raise ValueError(f"cannot read the trajectory log {str(path)!r}: {e}") from None
    if "meta" not in arrays:
        raise ValueError(f"{str(path)!r} is not a trajectory log: no 'meta' entry")
    meta = json.loads(str(arrays["meta"]))
    if meta.get("format") not in READABLE_FORMATS:
        raise ValueError(
            f"{str(path)!r}: unknown log format {meta.get('format')!r}; expected one of "
            f"{list(READABLE_FORMATS)}"
        )
    missing = [c for c in (*COLUMNS, *REFERENCE_COLUMNS) if c not in arrays]
    if missing:
        raise ValueError(f"{str(path)!r} is missing column(s) {missing}")
    reference = PathSamples(**{f: arrays[f"reference_{f}"] for f in PATH_FIELDS})
    plans = None
    if all(c in arrays for c in AGENT_PLAN_COLUMNS):
        plans = PathSamples(**{f: arrays[f"agent_plan_{f}"] for f in PATH_FIELDS})
    return TrajectoryLog({c: arrays[c] for c in COLUMNS}, reference, meta, plans)


def agent_plan_problems(log: TrajectoryLog) -> list[str | None]:
    """Per agent plan of ``log``, why it fails the exact checks on the rebuilt scene (for the
    vehicle it was planned for: collision-free at every sample, |κ| ≤ 1/Rmin, ending at the goal
    pose), or None."""
    scene = log.scene()
    out: list[str | None] = []
    for record, path in log.agent_plan_paths():
        vehicle = scene.vehicle.with_changes(wheelbase=float(record["wheelbase"]))
        problem = path_problem(replace(scene, vehicle=vehicle), path)
        end = (path.x[-1], path.y[-1], path.heading[-1])
        if problem is None and not np.allclose(end, scene.goal_pose, atol=1e-6, rtol=0):
            problem = f"the plan ends at {end}, not at the goal pose"
        out.append(problem)
    return out


def join_agent_plans(
    plans: list[tuple[dict[str, Any], PathSamples]],
) -> tuple[list[dict[str, Any]], PathSamples | None]:
    """The ``meta["agent_plans"]`` records (with ``first`` and ``samples``) and the paths one
    after the other, for :class:`TrajectoryLog`; (``[]``, None) for no plans."""
    if not plans:
        return [], None
    records, first = [], 0
    for record, path in plans:
        records.append({**record, "first": first, "samples": len(path)})
        first += len(path)
    joined = PathSamples(*(np.concatenate([getattr(p, f) for _, p in plans]) for f in PATH_FIELDS))
    return records, joined


def json_ready(value: Any) -> Any:
    """``value`` as strict JSON: numpy scalars and arrays as plain values, NaN and ±inf as None."""
    if isinstance(value, float):
        return value if np.isfinite(value) else None
    if isinstance(value, Mapping):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, np.generic):
        return json_ready(value.item())
    return value
