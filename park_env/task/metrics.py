"""The benchmark's episode metrics as batched array code, with one implementation used two ways.

* :class:`MetricsAccumulator` holds state arrays of shape ``(N,)`` for N parallel episodes; the
  env calls :meth:`~MetricsAccumulator.reset` with the initial sample of an episode and
  :meth:`~MetricsAccumulator.update` after every control step, and reads the metrics of an
  episode when it ends.
* :func:`metrics_from_log` recomputes the same numbers from a trajectory log by replaying its
  rows through a one-episode accumulator; collisions are re-checked on the scene geometry at
  ≤ 2 cm spacing and the rate-limit flag is recomputed from the logged steering rate.

Definitions (every metric and unit: ``docs/metrics.md``). Samples are the control-step states;
a *step* joins two consecutive samples.

* At rest: |speed| < ``SuccessTolerance.stopped_speed`` (0.01 m/s by default).
* A step is a *rest step* when both its samples are at rest, a *moving step* when neither is and
  the speed keeps its sign, otherwise a transition (starting, stopping, reversing).
* ``stops``: rests before the end: each restart (rest → moving after the vehicle has moved) and
  each reversal between two moving samples (a gear change that skipped the rest threshold).
* ``dry_steer``: Σ |Δsteer| over rest steps, rad.
* ``max_curv_rate``: max over moving steps of |Δκ| / Δs, m⁻², with κ = tan(steer) / wheelbase and
  Δs the chord length between the samples' rear-axle points.
* ``steer_rate_sat``: Σ dt over moving steps at the rate limit / Σ dt over moving steps. A step is
  at the limit when the applied steering rate averaged over the step, |Δsteer|/dt, is within
  ``STEER_RATE_LIMIT_RTOL`` of ``max_steer_rate`` (:func:`at_steer_rate_limit`).
* ``track_err_max``, ``track_err_rms``: max and time-weighted RMS of the lateral tracking error
  passed with each step (the sample after the step, weight dt), m; NaN without a reference.

Undefined values are NaN: ``max_curv_rate`` and ``steer_rate_sat`` without a moving step, track
errors without a reference. Aggregate with ``nanmean``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from park_env.core.geometry import BoolArray, FloatArray, broadcast_rows, wrap_angle, wrapped
from park_env.core.jit import kernel
from park_env.core.path import PathSamples
from park_env.core.scene import Scene
from park_env.task.success import SuccessTolerance

STEER_RATE_LIMIT_RTOL = 1e-3  # a step within 0.1 % of the rate limit counts as at the limit
COLLISION_SPACING = 0.02  # m, the contract's spacing for re-checking a path

METRIC_NAMES = (
    "success",
    "collision",
    "time",
    "path_length",
    "stops",
    "dry_steer",
    "max_curv_rate",
    "steer_rate_sat",
    "track_err_max",
    "track_err_rms",
    "final_err_long",
    "final_err_lat",
    "final_err_heading",
)

LOG_COLUMNS = ("t", "x", "y", "heading", "speed", "steer", "steer_rate")


# -- pure helpers, shared with the envs ----------------------------------------------------------
def goal_errors(poses: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Signed (longitudinal m, lateral m, heading rad) error of poses ``(..., 3)``.

    The goal is the contract's origin pose (0, 0, 0), so the goal frame is the world frame.
    """
    p = np.asarray(poses, dtype=float)
    return p[..., 0], p[..., 1], wrap_angle(p[..., 2])


def goal_reached(poses: ArrayLike, speed: ArrayLike, tolerance: SuccessTolerance) -> BoolArray:
    """Whether each pose is within ``tolerance`` of the goal and its vehicle is at rest."""
    p = np.asarray(poses, dtype=float)
    v = np.asarray(speed, dtype=float)
    lead = np.broadcast_shapes(p.shape[:-1], v.shape)
    out = np.empty(math.prod(lead), dtype=bool)
    _goal_rows(
        broadcast_rows(p, lead, 1), broadcast_rows(v, lead, 0), tolerance_array(tolerance), out
    )
    return out.reshape(lead)


def tolerance_array(tolerance: SuccessTolerance) -> FloatArray:
    """``[longitudinal, lateral, heading, stopped_speed]`` of ``tolerance``, for the kernels."""
    return np.array(
        [tolerance.longitudinal, tolerance.lateral, tolerance.heading, tolerance.stopped_speed]
    )


@kernel
def is_moving_step(v0: float, v1: float, rest_speed: float) -> bool:
    """Whether a step from speed ``v0`` to ``v1`` is a *moving step* of the definitions above:
    neither sample at rest and the speed keeping its sign."""
    return abs(v0) >= rest_speed and abs(v1) >= rest_speed and np.sign(v0) == np.sign(v1)


@kernel
def within_pose_tolerance(
    along: float, across: float, heading: float, tolerance: FloatArray
) -> bool:
    """Whether a pose error (along and across the goal's heading, m; heading, rad) is within
    ``tolerance`` (:func:`tolerance_array`; the speed entry is not read): the goal test's
    geometry, for the goal pose at the origin and for any goal (the goal envs' relabelled
    goals)."""
    return (
        abs(along) <= tolerance[0]
        and abs(across) <= tolerance[1]
        and abs(wrapped(heading)) <= tolerance[2]
    )


@kernel
def in_goal(x: float, y: float, heading: float, speed: float, tolerance: FloatArray) -> bool:
    """:func:`goal_reached` of one pose; ``tolerance`` from :func:`tolerance_array`."""
    return within_pose_tolerance(x, y, heading, tolerance) and abs(speed) < tolerance[3]


@kernel
def _goal_rows(poses: FloatArray, speed: FloatArray, tolerance: FloatArray, out: BoolArray) -> None:
    nv = speed.shape[0]
    for j in range(poses.shape[0]):
        out[j] = in_goal(poses[j, 0], poses[j, 1], poses[j, 2], speed[j % nv], tolerance)


def at_steer_rate_limit(steer_rate: ArrayLike, max_steer_rate: ArrayLike) -> BoolArray:
    """Whether the step-averaged steering rate (rad/s) is at the rate limit (rad/s)."""
    rate = np.abs(np.asarray(steer_rate, dtype=float))
    return np.asarray(rate >= (1.0 - STEER_RATE_LIMIT_RTOL) * np.asarray(max_steer_rate))


def distance_to_path(points: ArrayLike, path_xy: ArrayLike) -> FloatArray:
    """Distance (m) from points ``(..., 2)`` to the polyline ``path_xy`` ``(..., M, 2)``.

    The polyline broadcasts against the points' leading dimensions (one shared reference, or
    one per batch element).
    """
    p = np.asarray(points, dtype=float)[..., None, :]  # (..., 1, 2)
    q = np.asarray(path_xy, dtype=float)
    if q.shape[-2] < 1:
        raise ValueError("path_xy must hold at least one point")
    if q.shape[-2] == 1:
        return np.asarray(np.hypot(*np.moveaxis(p[..., 0, :] - q[..., 0, :], -1, 0)))
    a, b = q[..., :-1, :], q[..., 1:, :]
    ab = b - a
    length2 = np.sum(ab * ab, axis=-1)
    along = np.sum((p - a) * ab, axis=-1) / np.where(length2 > 0, length2, 1.0)
    along = np.clip(along, 0.0, 1.0)  # the nearest point of each segment, not of its line
    nearest = a + along[..., None] * ab
    return np.asarray(np.min(np.linalg.norm(p - nearest, axis=-1), axis=-1))


def step_collisions(
    scene: Scene, poses: ArrayLike, spacing: float = COLLISION_SPACING
) -> BoolArray:
    """Per sample of a path ``(T, 3)``: whether the footprint hits an obstacle on the way to it.

    Entry 0 checks the first pose; entry k > 0 checks the poses interpolated (linearly in x, y
    and unwrapped heading) at ≤ ``spacing`` from sample k − 1 (excluded) to sample k.
    """
    p = np.array(poses, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise ValueError(f"poses must have shape (T, 3) with T >= 1, got {p.shape}")
    p[:, 2] = np.unwrap(p[:, 2])
    out = np.zeros(len(p), dtype=bool)
    out[0] = bool(scene.collides(p[0]))
    if len(p) == 1:
        return out
    chord = np.hypot(np.diff(p[:, 0]), np.diff(p[:, 1]))
    counts = np.maximum(1, np.ceil(chord / spacing).astype(int))
    segment = np.repeat(np.arange(len(p) - 1), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    fraction = (np.arange(len(segment)) - first + 1) / counts[segment]
    dense = p[segment] + fraction[:, None] * (p[segment + 1] - p[segment])
    hits = np.bincount(segment, weights=scene.collides(dense), minlength=len(p) - 1)
    out[1:] = hits > 0
    return out


# -- the accumulator -----------------------------------------------------------------------------
def _batch(name: str, value: ArrayLike, shape: tuple[int, ...], dtype: Any = float) -> Any:
    if isinstance(value, np.ndarray) and value.shape == shape and value.dtype == dtype:
        return value  # the common case in the envs' hot loop
    if type(value) in (float, int, bool):
        return np.full(shape, value, dtype)  # a reset's one value for all (faster than below)
    arr = np.asarray(value, dtype=dtype)
    try:
        return np.broadcast_to(arr, shape)
    except ValueError:
        raise ValueError(
            f"{name} of shape {arr.shape} does not fit the batch shape {shape}"
        ) from None


class MetricsAccumulator:
    """Running metrics of ``num_envs`` episodes, updated once per control step.

    ``wheelbase`` (m) and ``max_steer_rate`` (rad/s) are those of the vehicle preset (the
    planner's model), scalars or ``(N,)`` arrays. ``tolerance`` defines success and rest.
    """

    def __init__(
        self,
        num_envs: int,
        wheelbase: ArrayLike,
        max_steer_rate: ArrayLike,
        tolerance: SuccessTolerance | None = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        n = (num_envs,)
        self.num_envs = num_envs
        self.wheelbase = np.array(_batch("wheelbase", wheelbase, n))
        self.max_steer_rate = np.array(_batch("max_steer_rate", max_steer_rate, n))
        for name, arr in (("wheelbase", self.wheelbase), ("max_steer_rate", self.max_steer_rate)):
            if not np.all(np.isfinite(arr) & (arr > 0)):
                raise ValueError(f"{name} must be finite and > 0, got {arr!r}")
        self.tolerance = tolerance or SuccessTolerance()
        self.pose = np.zeros((*n, 3))
        self.speed = np.zeros(n)
        self.steer = np.zeros(n)
        self.curvature = np.zeros(n)
        self.t = np.zeros(n)
        self.path_length = np.zeros(n)
        self.stops = np.zeros(n, dtype=int)
        self.dry_steer = np.zeros(n)
        self.max_curv_rate = np.full(n, np.nan)
        self.moving_time = np.zeros(n)
        self.saturated_time = np.zeros(n)
        self.track_max = np.full(n, np.nan)
        self.track_sq = np.zeros(n)
        self.track_time = np.zeros(n)
        self.collided = np.zeros(n, dtype=bool)
        self.has_moved = np.zeros(n, dtype=bool)
        self.goal_since = np.full(n, np.nan)  # s: start of the current stay in the goal

    def reset(
        self,
        index: Any,
        pose: ArrayLike,
        speed: ArrayLike = 0.0,
        steer: ArrayLike = 0.0,
        collided: ArrayLike = False,
    ) -> None:
        """Start the episodes at ``index`` (an int, index array or mask) at their first sample."""
        idx = np.arange(self.num_envs)[index]
        shape = idx.shape
        pose_a = _batch("pose", pose, (*shape, 3))
        speed_a = _batch("speed", speed, shape)
        self.pose[idx] = pose_a
        self.speed[idx] = speed_a
        self.steer[idx] = _batch("steer", steer, shape)
        self.curvature[idx] = np.tan(self.steer[idx]) / self.wheelbase[idx]
        self.t[idx] = 0.0
        self.path_length[idx] = 0.0
        self.stops[idx] = 0
        self.dry_steer[idx] = 0.0
        self.max_curv_rate[idx] = np.nan
        self.moving_time[idx] = 0.0
        self.saturated_time[idx] = 0.0
        self.track_max[idx] = np.nan
        self.track_sq[idx] = 0.0
        self.track_time[idx] = 0.0
        self.collided[idx] = _batch("collided", collided, shape, bool)
        self.has_moved[idx] = np.abs(speed_a) >= self.tolerance.stopped_speed
        in_goal = goal_reached(pose_a, speed_a, self.tolerance)
        self.goal_since[idx] = np.where(in_goal, 0.0, np.nan)

    def update(
        self,
        pose: ArrayLike,
        speed: ArrayLike,
        steer: ArrayLike,
        steer_rate: ArrayLike,
        at_rate_limit: ArrayLike | None,
        collided: ArrayLike,
        dt: ArrayLike,
        track_err: ArrayLike | None = None,
    ) -> None:
        """Add one control step of every episode, given the sample at its end.

        ``steer_rate`` (rad/s) is the applied rate averaged over the step; ``at_rate_limit``
        ``None`` derives the flag from it with :func:`at_steer_rate_limit` (pass it explicitly
        only if computed the same way, or logs will not reproduce ``steer_rate_sat``).
        ``collided``: the footprint hit an obstacle during the step. ``dt`` in s.
        ``track_err`` (m): lateral distance to the reference; NaN entries or ``None``: no reference.
        """
        n = (self.num_envs,)
        pose_a = _batch("pose", pose, (*n, 3))
        v1 = _batch("speed", speed, n)
        steer_a = _batch("steer", steer, n)
        dt_a = _batch("dt", dt, n)
        if at_rate_limit is None:
            limit = _NO_FLAGS
            rate = _batch("steer_rate", steer_rate, n)
        else:
            limit = _batch("at_rate_limit", at_rate_limit, n, bool)
            rate = _NO_VALUES
        err = _NO_VALUES if track_err is None else _batch("track_err", track_err, n)
        ok = update_rows(
            self.state_arrays(),
            pose_a,
            v1,
            steer_a,
            rate,
            limit,
            _batch("collided", collided, n, bool),
            dt_a,
            err,
        )
        if not ok:
            raise ValueError(f"dt must be > 0, got {dt!r}")

    def state_arrays(self) -> tuple[Any, ...]:
        """The state arrays in the order :func:`update_row` takes them (updated in place)."""
        return (
            self.wheelbase,
            self.max_steer_rate,
            tolerance_array(self.tolerance),
            self.pose,
            self.speed,
            self.steer,
            self.curvature,
            self.t,
            self.path_length,
            self.stops,
            self.dry_steer,
            self.max_curv_rate,
            self.moving_time,
            self.saturated_time,
            self.track_max,
            self.track_sq,
            self.track_time,
            self.collided,
            self.has_moved,
            self.goal_since,
        )

    def metrics(self, rows: NDArray[np.int64] | None = None) -> dict[str, np.ndarray]:
        """Every metric of every episode so far (with ``rows``: of those episodes only):
        ``(N,)`` arrays keyed by :data:`METRIC_NAMES`."""

        def pick(a: np.ndarray) -> np.ndarray:
            return a.copy() if rows is None else a[rows]

        collided, goal_since = pick(self.collided), pick(self.goal_since)
        moving_time, track_time = pick(self.moving_time), pick(self.track_time)
        success = ~np.isnan(goal_since) & ~collided
        long, lat, heading = goal_errors(pick(self.pose))
        moving = moving_time > 0
        tracked = track_time > 0
        with np.errstate(invalid="ignore", divide="ignore"):
            sat = np.where(moving, pick(self.saturated_time) / moving_time, np.nan)
            rms = np.where(tracked, np.sqrt(pick(self.track_sq) / track_time), np.nan)
        return {
            "success": success,
            "collision": collided,
            "time": np.where(success, goal_since, pick(self.t)),
            "path_length": pick(self.path_length),
            "stops": pick(self.stops),
            "dry_steer": pick(self.dry_steer),
            "max_curv_rate": pick(self.max_curv_rate),
            "steer_rate_sat": sat,
            "track_err_max": pick(self.track_max),
            "track_err_rms": rms,
            "final_err_long": np.abs(long),
            "final_err_lat": np.abs(lat),
            "final_err_heading": np.abs(heading),
        }

    def episode_metrics(self, index: int) -> dict[str, float]:
        """The metrics of episode ``index`` as plain Python values (bool, int, float)."""
        return self.episodes_metrics([index])[0]

    def episodes_metrics(self, indices: list[int]) -> list[dict[str, float]]:
        """:meth:`episode_metrics` of each episode in ``indices`` (computed for those
        episodes only, together, by one kernel call: :func:`metric_rows`)."""
        if not indices:
            return []
        rows = np.asarray(indices, dtype=np.int64)
        if rows.min() < 0 or rows.max() >= self.num_envs:
            raise IndexError(f"episode indices must lie in [0, {self.num_envs}), got {indices}")
        values = np.empty((len(rows), len(METRIC_NAMES)))
        metric_rows(self.state_arrays(), rows, values)
        return [_typed_metrics(row) for row in values.tolist()]


def _typed_metrics(row: list[float]) -> dict[str, float]:
    """A row of :func:`metric_rows` keyed by :data:`METRIC_NAMES`, with the types of
    :meth:`MetricsAccumulator.metrics`' values (bool success and collision, int stops)."""
    metrics: dict[str, Any] = dict(zip(METRIC_NAMES, row, strict=True))
    metrics["success"] = row[_SUCCESS] != 0.0
    metrics["collision"] = row[_COLLISION] != 0.0
    metrics["stops"] = int(row[_STOPS])
    return metrics


_SUCCESS, _COLLISION, _STOPS = (METRIC_NAMES.index(n) for n in ("success", "collision", "stops"))


@kernel
def metric_rows(acc: tuple[Any, ...], rows: NDArray[np.int64], out: FloatArray) -> None:
    """:meth:`MetricsAccumulator.metrics` of the episodes ``rows`` into ``out`` ``(k, 13)``,
    columns in :data:`METRIC_NAMES` order (success and collision 1 or 0); ``acc`` as in
    :func:`update_row`."""
    (
        _wheelbase,
        _max_steer_rate,
        _tolerance,
        pose,
        _speed,
        _steer,
        _curvature,
        t,
        path_length,
        stops,
        dry_steer,
        max_curv_rate,
        moving_time,
        saturated_time,
        track_max,
        track_sq,
        track_time,
        collided,
        _has_moved,
        goal_since,
    ) = acc
    for k in range(rows.shape[0]):
        j = rows[k]
        success = not np.isnan(goal_since[j]) and not collided[j]
        out[k, 0] = 1.0 if success else 0.0
        out[k, 1] = 1.0 if collided[j] else 0.0
        out[k, 2] = goal_since[j] if success else t[j]
        out[k, 3] = path_length[j]
        out[k, 4] = stops[j]
        out[k, 5] = dry_steer[j]
        out[k, 6] = max_curv_rate[j]
        out[k, 7] = saturated_time[j] / moving_time[j] if moving_time[j] > 0 else np.nan
        out[k, 8] = track_max[j]
        out[k, 9] = np.sqrt(track_sq[j] / track_time[j]) if track_time[j] > 0 else np.nan
        out[k, 10] = abs(pose[j, 0])
        out[k, 11] = abs(pose[j, 1])
        out[k, 12] = abs(wrapped(pose[j, 2]))


_NO_VALUES = np.zeros(0)
_NO_FLAGS = np.zeros(0, dtype=bool)


@kernel
def _fmax(a: float, b: float) -> float:
    """np.fmax of two numbers: the larger, ignoring a NaN."""
    if a != a:
        return b
    if b != b:
        return a
    return max(a, b)


@kernel
def update_row(
    j: int,
    acc: tuple[Any, ...],
    x: float,
    y: float,
    heading: float,
    v1: float,
    steer: float,
    steer_rate: float,
    limit_flag: int,
    collided: bool,
    dt: float,
    track_err: float,
) -> None:
    """:meth:`MetricsAccumulator.update` of episode ``j`` (the sample after the step).

    ``acc`` is :meth:`MetricsAccumulator.state_arrays`; ``limit_flag`` 1 or 0 gives the
    rate-limit flag, −1 derives it from ``steer_rate``; a NaN ``track_err``: no reference.
    """
    (
        wheelbase,
        max_steer_rate,
        tolerance,
        pose,
        speed,
        steer0,
        curvature,
        t,
        path_length,
        stops,
        dry_steer,
        max_curv_rate,
        moving_time,
        saturated_time,
        track_max,
        track_sq,
        track_time,
        collided_acc,
        has_moved,
        goal_since,
    ) = acc
    if limit_flag < 0:
        limit = abs(steer_rate) >= (1.0 - STEER_RATE_LIMIT_RTOL) * max_steer_rate[j]
    else:
        limit = limit_flag > 0
    rest_speed = tolerance[3]
    v0 = speed[j]
    rest0, rest1 = abs(v0) < rest_speed, abs(v1) < rest_speed
    rest_step = rest0 and rest1
    reversal = not rest0 and not rest1 and np.sign(v0) != np.sign(v1)
    moving_step = is_moving_step(v0, v1, rest_speed)
    if (rest0 and not rest1 and has_moved[j]) or reversal:
        stops[j] += 1
    if not rest1:
        has_moved[j] = True

    ds = np.hypot(x - pose[j, 0], y - pose[j, 1])
    path_length[j] += ds
    if rest_step:
        dry_steer[j] += abs(steer - steer0[j])
    kappa = np.tan(steer) / wheelbase[j]
    if moving_step and ds > 0:
        max_curv_rate[j] = _fmax(max_curv_rate[j], abs(kappa - curvature[j]) / ds)
    if moving_step:
        moving_time[j] += dt
        if limit:
            saturated_time[j] += dt
    if collided:
        collided_acc[j] = True
    t[j] += dt

    err = abs(track_err)
    if np.isfinite(err):
        track_max[j] = _fmax(track_max[j], err)
        track_sq[j] += err * err * dt
        track_time[j] += dt

    if in_goal(x, y, heading, v1, tolerance):
        if np.isnan(goal_since[j]):
            goal_since[j] = t[j]
    else:
        goal_since[j] = np.nan
    pose[j, 0], pose[j, 1], pose[j, 2] = x, y, heading
    speed[j] = v1
    steer0[j] = steer
    curvature[j] = kappa


@kernel
def start_at_rest_row(j: int, acc: tuple[Any, ...], x: float, y: float, heading: float) -> None:
    """:meth:`MetricsAccumulator.reset` of episode ``j`` starting at rest, steering 0 and not
    collided at the pose (x, y, heading); ``acc`` as in :func:`update_row`."""
    (
        _wheelbase,
        _max_steer_rate,
        tolerance,
        pose,
        speed,
        steer,
        curvature,
        t,
        path_length,
        stops,
        dry_steer,
        max_curv_rate,
        moving_time,
        saturated_time,
        track_max,
        track_sq,
        track_time,
        collided,
        has_moved,
        goal_since,
    ) = acc
    pose[j, 0], pose[j, 1], pose[j, 2] = x, y, heading
    speed[j] = 0.0
    steer[j] = 0.0
    curvature[j] = 0.0  # tan(0) / wheelbase
    t[j] = 0.0
    path_length[j] = 0.0
    stops[j] = 0
    dry_steer[j] = 0.0
    max_curv_rate[j] = np.nan
    moving_time[j] = 0.0
    saturated_time[j] = 0.0
    track_max[j] = np.nan
    track_sq[j] = 0.0
    track_time[j] = 0.0
    collided[j] = False
    has_moved[j] = 0.0 >= tolerance[3]
    goal_since[j] = 0.0 if in_goal(x, y, heading, 0.0, tolerance) else np.nan


@kernel
def update_rows(
    acc: tuple[Any, ...],
    pose: FloatArray,
    speed: FloatArray,
    steer: FloatArray,
    steer_rate: FloatArray,
    at_rate_limit: BoolArray,
    collided: BoolArray,
    dt: FloatArray,
    track_err: FloatArray,
) -> bool:
    """:meth:`MetricsAccumulator.update` of every episode; an empty ``at_rate_limit`` derives
    the flag from ``steer_rate``, an empty ``track_err`` means no reference. False (and no
    update) if some ``dt`` is not > 0."""
    n = pose.shape[0]
    for j in range(n):
        if not dt[j] > 0:
            return False
    for j in range(n):
        flag = -1 if at_rate_limit.shape[0] == 0 else int(at_rate_limit[j])
        err = np.nan if track_err.shape[0] == 0 else track_err[j]
        rate = 0.0 if steer_rate.shape[0] == 0 else steer_rate[j]
        update_row(
            j,
            acc,
            pose[j, 0],
            pose[j, 1],
            pose[j, 2],
            speed[j],
            steer[j],
            rate,
            flag,
            collided[j],
            dt[j],
            err,
        )
    return True


# -- recomputation from a log ------------------------------------------------------------------
def metrics_from_log(
    arrays: Mapping[str, ArrayLike],
    scene: Scene,
    *,
    tolerance: SuccessTolerance | None = None,
    reference: PathSamples | None = None,
    reference_xy: ArrayLike | None = None,
    wheelbase: float | None = None,
    max_steer_rate: float | None = None,
) -> dict[str, float]:
    """The metrics of one logged episode.

    ``arrays`` holds the columns :data:`LOG_COLUMNS` (row 0: the initial state; row k: the state
    after control step k; ``steer_rate`` of row k: the rate applied over step k, row 0 unused),
    and optionally ``track_err``. ``scene`` rebuilds the obstacles (and carries the vehicle,
    whose wheelbase and steering-rate limit are the defaults). With ``reference`` (the expert's
    path) the tracking error is recomputed as the envs compute it: the lateral error to the
    reference sample reached by :func:`park_env.task.tracking.follow_progress`; with
    ``reference_xy`` ``(M, 2)`` it is the distance to that polyline (:func:`distance_to_path`,
    which can be smaller where the path passes near itself); else a ``track_err`` column is
    used if present.
    """
    missing = [c for c in LOG_COLUMNS if c not in arrays]
    if missing:
        raise ValueError(f"log is missing column(s) {missing}; required: {list(LOG_COLUMNS)}")
    cols = {c: np.asarray(arrays[c], dtype=float) for c in LOG_COLUMNS}
    rows = len(cols["t"])
    for name, col in cols.items():
        if col.shape != (rows,):
            raise ValueError(f"log column {name!r} has shape {col.shape}, expected ({rows},)")
        if not np.all(np.isfinite(col)):
            raise ValueError(f"log column {name!r} has non-finite values")
    if rows < 1:
        raise ValueError("log has no rows")
    dts = np.diff(cols["t"])
    if not np.all(dts > 0):
        raise ValueError("log column 't' must be strictly increasing")

    poses = np.stack([cols["x"], cols["y"], cols["heading"]], axis=-1)
    collided = step_collisions(scene, poses)
    if reference is not None:
        from park_env.task.tracking import progress_errors  # the envs' definition of progress

        rest = (tolerance or SuccessTolerance()).stopped_speed
        track: FloatArray | None = progress_errors(reference, poses, cols["speed"], rest)
    elif reference_xy is not None:
        track = distance_to_path(poses[:, :2], reference_xy)
    elif "track_err" in arrays:
        track = np.asarray(arrays["track_err"], dtype=float)
        if track.shape != (rows,):
            raise ValueError(f"log column 'track_err' has shape {track.shape}, expected ({rows},)")
    else:
        track = None

    v = scene.vehicle
    acc = MetricsAccumulator(
        1,
        v.wheelbase if wheelbase is None else wheelbase,
        v.max_steer_rate if max_steer_rate is None else max_steer_rate,
        tolerance,
    )
    acc.reset(0, poses[0], cols["speed"][0], cols["steer"][0], collided[0])
    for k in range(1, rows):
        acc.update(
            poses[k : k + 1],
            cols["speed"][k],
            cols["steer"][k],
            cols["steer_rate"][k],
            None,
            collided[k],
            dts[k - 1],
            None if track is None else track[k],
        )
    return acc.episode_metrics(0)
