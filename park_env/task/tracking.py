"""Path tracking of a planned parking path, as batched array code.

The expert controller: curvature feed-forward from the plan plus feedback on lateral and
heading error, a steering-rate command that respects the actuator's limit, and a speed profile
from the plan that stops at every stop point (gear change, stop-and-steer) and at the goal.

Reference
---------
:class:`ReferenceBatch` holds N planned paths padded to a common length. A path splits into
*pieces* at its stops: a direction change or a curvature jump, both two samples at one place.
The tracker follows one piece at a time and looks for the nearest reference sample only ahead of
its progress and inside the current piece, so it never jumps to a piece that passes nearby.

Control law
-----------
With distance travelled σ, direction d = ±1 of the piece, lateral error e_y (left of the
reference, m) and heading error e_θ (rad), the rear-axle errors obey e_y′ = d sin e_θ and
e_θ′ ≈ d (κ − κ_ref), so the curvature command

    κ = κ_ref − ω² e_y − 2 ζ ω d sin e_θ

gives e_y″ + 2ζω e_y′ + ω² e_y ≈ 0 in distance, independent of the speed. The steering target
φ* = atan(κ l) is tracked with a rate command φ̇ = clip(k_φ (φ* − φ) + φ̇_ff, ±φ̇max), where the
feed-forward φ̇_ff follows the reference curvature's change at the current speed.

The speed target is d · min(v_plan, sqrt(2 a_b r)) for a remaining distance r to the piece end
(never below a creep speed until the end is reached), then 0. At a piece end the vehicle waits
at rest while it steers to the next piece's initial curvature (dry steering: only where the
plan has a curvature jump), then drives on; while it rolls to rest at a piece end it holds the
steering. After the last piece it holds still.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from park_env.core.geometry import FloatArray
from park_env.core.path import PathSamples
from park_env.task.tracking_kernels import SEARCH_WINDOW as SEARCH_WINDOW
from park_env.task.tracking_kernels import (
    error_rows,
    fill_row,
    follow_rows,
    nearest_rows,
    piece_cuts,
    track_rows,
)

IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class TrackerParams:
    """Gains and thresholds of the tracker (SI units)."""

    omega_wheelbases: float = 0.8  # ω = omega_wheelbases / l, spatial bandwidth in 1/m
    damping: float = 0.9  # ζ
    steer_gain: float = 4.0  # k_φ in 1/s
    brake_decel_fraction: float = 0.5  # a_b as a fraction of the actuator's max_accel
    creep_fraction: float = 0.25  # creep speed as a fraction of the plan's speed
    arrive_tolerance: float = 0.005  # m: a piece end counts as reached this close
    rest_speed: float = 0.01  # m/s: at rest below this (the success tolerance's stopped speed)
    steer_tolerance: float = 0.005  # rad: steering matches a curvature within this

    def __post_init__(self) -> None:
        for name in (
            "omega_wheelbases",
            "damping",
            "steer_gain",
            "brake_decel_fraction",
            "creep_fraction",
            "arrive_tolerance",
            "rest_speed",
            "steer_tolerance",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


PATH_FIELDS = ("x", "y", "heading", "curvature", "s", "direction")


@dataclass(frozen=True)
class ReferenceBatch:
    """N reference paths padded to M samples (padding repeats the last sample)."""

    x: FloatArray  # (N, M)
    y: FloatArray
    heading: FloatArray
    curvature: FloatArray
    s: FloatArray
    direction: FloatArray
    piece_start: IntArray  # (N, P) first sample of each piece, padded with the last piece's
    piece_end: IntArray  # (N, P) last sample of each piece
    piece_count: IntArray  # (N,)
    speed: FloatArray  # (N,) plan speed, m/s

    @staticmethod
    def from_paths(paths: list[PathSamples], speeds: ArrayLike) -> ReferenceBatch:
        speeds = np.broadcast_to(np.asarray(speeds, dtype=float), (len(paths),))
        if len(paths) == 0:
            raise ValueError("at least one reference path is needed")
        m = max(len(p) for p in paths)
        pieces = [path_pieces(p) for p in paths]
        n_pieces = max(len(pc) for pc in pieces)

        def pad(values: FloatArray) -> FloatArray:
            return np.concatenate([values, np.full(m - len(values), values[-1])])

        cols = {f: np.stack([pad(getattr(p, f)) for p in paths]) for f in PATH_FIELDS}
        start = np.array([[pc[min(i, len(pc) - 1)][0] for i in range(n_pieces)] for pc in pieces])
        end = np.array([[pc[min(i, len(pc) - 1)][1] for i in range(n_pieces)] for pc in pieces])
        return ReferenceBatch(
            **cols,
            piece_start=start.astype(np.int64),
            piece_end=end.astype(np.int64),
            piece_count=np.array([len(pc) for pc in pieces], dtype=np.int64),
            speed=np.array(speeds, dtype=float),
        )

    def with_rows(
        self,
        index: IntArray,
        paths: list[PathSamples],
        speeds: ArrayLike,
        pieces: Sequence[IntArray | None] | None = None,
    ) -> ReferenceBatch:
        """This batch with rows ``index`` replaced: in place when the new paths fit the padded
        size, otherwise a new, larger batch (rows not in ``index`` are kept). ``pieces``: each
        path's :func:`piece_bounds` where known (``None``: found here)."""
        speeds = np.broadcast_to(np.asarray(speeds, dtype=float), (len(paths),))
        known = pieces if pieces is not None else [None] * len(paths)
        bounds = [
            piece_bounds(path) if b is None else b for path, b in zip(paths, known, strict=True)
        ]
        m, p = self.x.shape[1], self.piece_start.shape[1]
        new_m, new_p = max(len(path) for path in paths), max(len(b) for b in bounds)
        if new_m > m or new_p > p:
            grown = _grown(self, *_with_room(max(m, new_m), max(p, new_p)))
            return grown.with_rows(index, paths, speeds, bounds)
        # Row by row, padded as from_paths pads (repeating the last sample and piece).
        for i, path, b in zip(index.tolist(), paths, bounds, strict=True):
            for name in PATH_FIELDS:
                fill_row(getattr(self, name)[i], getattr(path, name))
            for out, column in ((self.piece_start, 0), (self.piece_end, 1)):
                out[i, : len(b)] = b[:, column]
                out[i, len(b) :] = b[-1, column]
        self.piece_count[index] = [len(b) for b in bounds]
        self.speed[index] = speeds
        return self

    def with_room_for(self, samples: int, pieces: int) -> ReferenceBatch:
        """This batch, or one grown as :meth:`with_rows` grows it, with room for paths of
        ``samples`` samples and ``pieces`` pieces (rows then written in place)."""
        m, p = self.x.shape[1], self.piece_start.shape[1]
        if samples <= m and pieces <= p:
            return self
        return _grown(self, *_with_room(max(m, samples), max(p, pieces)))

    def with_room(self) -> ReferenceBatch:
        """This batch padded with room for longer paths than its own (a quarter more samples,
        two more pieces), so that replacing rows seldom copies the whole batch; the padding
        repeats the last sample, which no kernel reads past."""
        return _grown(self, *_with_room(self.x.shape[1], self.piece_start.shape[1]))

    def kernel_arrays(self) -> tuple[NDArray[Any], ...]:
        """The arrays in field order ``(x, y, heading, curvature, s, direction, piece_start,
        piece_end, piece_count, speed)``: the ``reference`` bundle of every kernel."""
        return tuple(getattr(self, f.name) for f in fields(self))

    def rows(self, index: IntArray) -> ReferenceBatch:
        """The rows ``index`` as a batch of their own (copies)."""
        return ReferenceBatch(**{f.name: getattr(self, f.name)[index] for f in fields(self)})


def _with_room(m: int, p: int) -> tuple[int, int]:
    return m + m // 4, p + 2


def _grown(ref: ReferenceBatch, m: int, p: int) -> ReferenceBatch:
    """``ref`` padded to M = ``m`` samples and P = ``p`` pieces (repeating the last ones)."""

    def pad(a: NDArray[Any], size: int) -> NDArray[Any]:
        extra = size - a.shape[1]
        return a if extra <= 0 else np.concatenate([a, np.repeat(a[:, -1:], extra, axis=1)], 1)

    return ReferenceBatch(
        x=pad(ref.x, m),
        y=pad(ref.y, m),
        heading=pad(ref.heading, m),
        curvature=pad(ref.curvature, m),
        s=pad(ref.s, m),
        direction=pad(ref.direction, m),
        piece_start=pad(ref.piece_start, p),
        piece_end=pad(ref.piece_end, p),
        piece_count=ref.piece_count.copy(),
        speed=ref.speed.copy(),
    )


def piece_bounds(path: PathSamples) -> IntArray:
    """:func:`path_pieces` as a (P, 2) array."""
    return np.array(path_pieces(path), dtype=np.int64).reshape(-1, 2)


def path_pieces(path: PathSamples) -> list[tuple[int, int]]:
    """(first, last) sample index of each piece between stops of ``path``."""
    out = np.empty(max(len(path) - 1, 0), dtype=np.int64)
    cut = out[: piece_cuts(path.s, path.direction, path.curvature, out)].tolist()
    starts = [0, *(c + 1 for c in cut)]
    ends = [*cut, len(path) - 1]
    return list(zip(starts, ends, strict=True))


@dataclass(frozen=True)
class TrackerState:
    """Progress of each tracker: reference sample index and current piece, shape (N,)."""

    index: IntArray
    piece: IntArray
    done: NDArray[np.bool_]

    @staticmethod
    def start(n: int) -> TrackerState:
        return TrackerState(
            np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=bool)
        )


@dataclass(frozen=True)
class TrackingErrors:
    """Errors to the reference sample nearest to the rear axle, shape (N,)."""

    lateral: FloatArray  # m, positive: vehicle left of the reference
    heading: FloatArray  # rad, vehicle heading − reference heading, wrapped to (−π, π]
    along: FloatArray  # m, position ahead (+) or behind (−) the reference sample along it


def _rows(a: NDArray[Any], idx: IntArray) -> Any:
    """``a[i, idx[i]]`` for every row i."""
    return a[np.arange(len(idx)), idx]


def nearest_ahead(ref: ReferenceBatch, tstate: TrackerState, xy: FloatArray) -> IntArray:
    """New progress index: the nearest reference sample at or ahead of the current one, within
    ``SEARCH_WINDOW`` samples and never past the current piece's end."""
    best = np.empty(len(tstate.index), dtype=np.int64)
    nearest_rows(ref.x, ref.y, ref.piece_end, tstate.index, tstate.piece, xy, best)
    return best


def errors_at(
    ref: ReferenceBatch,
    index: IntArray,
    xy: FloatArray,
    heading: FloatArray | None,
    rows: IntArray | None = None,
) -> TrackingErrors:
    """Errors of positions ``xy`` (N, 2) and headings to reference samples ``index``; with
    ``rows``, of those rows of ``ref`` (``index``, ``xy`` and ``heading`` given for them)."""
    n = len(index)
    lateral, head, along = np.empty(n), np.empty(n), np.empty(n)
    x, y, h = (
        (ref.x, ref.y, ref.heading)
        if rows is None
        else (ref.x[rows], ref.y[rows], ref.heading[rows])
    )
    error_rows(
        x,
        y,
        h,
        index,
        xy,
        _NO_HEADING if heading is None else heading,
        lateral,
        head,
        along,
    )
    return TrackingErrors(lateral=lateral, heading=head, along=along)


_NO_HEADING = np.zeros(0)


def track(
    state: FloatArray,
    ref: ReferenceBatch,
    tstate: TrackerState,
    wheelbase: ArrayLike,
    max_steer: ArrayLike,
    max_steer_rate: ArrayLike,
    max_accel: ArrayLike,
    params: TrackerParams,
) -> tuple[FloatArray, FloatArray, TrackerState, TrackingErrors]:
    """Speed (m/s) and steering-rate (rad/s) commands for states ``(N, 5)``.

    ``wheelbase`` etc. describe the controller's model of each vehicle (they broadcast to N).
    Returns the commands, the new tracker state and the tracking errors.
    """
    n = state.shape[0]
    speed, rate = np.empty(n), np.empty(n)
    index, piece = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    done = np.empty(n, dtype=bool)
    errors = np.empty((n, 3))
    track_rows(
        state,
        ref.kernel_arrays(),
        (tstate.index, tstate.piece, tstate.done),
        (
            _per_row(wheelbase, n),
            _per_row(max_steer, n),
            _per_row(max_steer_rate, n),
            _per_row(max_accel, n),
        ),
        _gains(params),
        (speed, rate, index, piece, done, errors),
    )
    err = TrackingErrors(lateral=errors[:, 0], heading=errors[:, 1], along=errors[:, 2])
    return speed, rate, TrackerState(index, piece, done), err


def _per_row(value: ArrayLike, n: int) -> FloatArray:
    """One value (applied to every row) or one per row, as a 1-D array for the kernel."""
    if isinstance(value, float):
        return np.full(1, value)
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        return a.reshape(1)
    return np.ascontiguousarray(np.broadcast_to(a, (n,)))


@lru_cache(maxsize=16)
def _gains(params: TrackerParams) -> FloatArray:
    return np.array([getattr(params, f.name) for f in fields(TrackerParams)])


def follow_progress(
    ref: ReferenceBatch, tstate: TrackerState, xy: FloatArray, speed: FloatArray, rest_speed: float
) -> TrackerState:
    """Progress of any driver (not only the tracker) along the reference.

    The nearest sample is searched ahead within the current piece. The next piece takes over
    once the vehicle moves in that piece's direction and either has reached the end of the
    current piece or is nearer to the next one: a policy that changes gear early is followed
    onto the next piece instead of being held at the end of the last one.
    """
    n = len(tstate.index)
    index, piece = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    follow_rows(
        ref.x,
        ref.y,
        ref.direction,
        ref.piece_start,
        ref.piece_end,
        ref.piece_count,
        tstate.index,
        tstate.piece,
        xy,
        speed,
        rest_speed,
        index,
        piece,
    )
    return TrackerState(index, piece, tstate.done)


def progress_errors(
    path: PathSamples, poses: FloatArray, speeds: FloatArray, rest_speed: float
) -> FloatArray:
    """|lateral error| to ``path`` of each logged pose ``(T, 3)``, replaying
    :func:`follow_progress` from the start as the envs do (entry 0: the start pose)."""
    ref = ReferenceBatch.from_paths([path], [0.0])
    tstate = TrackerState.start(1)
    out = np.empty(len(poses))
    for k in range(len(poses)):
        xy = poses[k : k + 1, :2]
        if k > 0:
            tstate = follow_progress(ref, tstate, xy, speeds[k : k + 1], rest_speed)
        out[k] = abs(float(errors_at(ref, tstate.index, xy, None).lateral[0]))
    return out
