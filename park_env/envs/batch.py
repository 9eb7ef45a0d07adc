"""The parking task as array code on a batch of N scenes: the one implementation of the step.

Every env is built on these functions: the single envs are a batch of one, the vector env a
batch of many. Nothing here imports gymnasium.

* :class:`TaskParams` — frozen parameters shared by the batch (vehicle preset, actuator, time
  step, reward weights, tolerances, sensor layout).
* :class:`BatchState` — the changing state: vehicle states, per-scene obstacles and plant
  parameters, the expert reference and its tracker progress, and the metrics accumulators.
* :func:`reset_scenes`, :func:`advance`, :func:`observe`, :func:`expert_commands` — reset some
  scenes from episode specs, step all of them under commands, read observations, and ask the
  expert tracker for its commands.

Observation (``float32``, every entry scaled to order 1; L = vehicle length, W = width)
-----------------------------------------------------------------------------------------------
``base`` (6 + 6 + S entries): ego pose relative to the goal ``x/L, y/L, cos θ, sin θ``, speed
``v / v_max``, steering ``φ / φmax``; the scene ``slot_length/L, front_gap/L, goal_rear_gap/L,
lateral_offset/L, street_width/L, kerb_gap/W``; the S range sensors ``range / max_range``.
``reference`` (8 + 2K entries, tracking and residual envs): lateral error ``e_y / W``,
``sin e_θ, cos e_θ``, reference speed ``v_ref / v_max`` (signed); the length of the current
piece driven so far ``q / L`` and its remaining length ``r / L`` (to its stop, along the
reference, negative past it), the next piece's initial curvature ``κ_next · Rmin`` and
direction (±1; on the last piece: its final curvature and 0); and for K preview points ahead
along the reference (never behind the progress) the curvature ``κ · Rmin`` and direction (±1).
``parked size`` (2 entries, with ``observe_parked_size``): the parked cars' ``parked_width / W``
and ``parked_length / L``.
``slow time`` (1 entry, with ``observe_slow_time``): the seconds since the speed was last at
least :data:`SLOW_SPEED_SHARE` × ``max_speed``, over :data:`SLOW_TIME_SCALE`, at most 1.
``curvature gain`` (1 entry, with ``observe_curvature_gain``): ``10 (ĝ − 1)``, the odometry's
estimate of the plant's curvature gain (:mod:`park_env.sim.odometry`). The residual task ends
with the expert's normalised action (2 entries).
:meth:`ParkingBatch.observation_bounds` gives every entry's declared bounds.
The piece entries are what a memoryless driver needs to stop at a piece end, steer at rest where
the curvature jumps and set off in the next gear; progress and pieces are those of
:func:`park_env.task.tracking.follow_progress`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from park_env.core.geometry import BoolArray, FloatArray
from park_env.core.path import MAX_SAMPLE_SPACING
from park_env.core.scene import Scene
from park_env.core.vehicle import VehicleParams, vehicle_preset
from park_env.envs import step_kernel
from park_env.envs.config import EnvConfig, RewardWeights
from park_env.plan_bank import VALUE_COLUMNS, WHERE_COLUMNS, BankedPlan, PlanBank
from park_env.sim import kinematics
from park_env.sim.kinematics import (
    ACTUATOR_FIELDS,
    HEADING,
    Actuator,
    ActuatorArrays,
    ActuatorParams,
    X,
    Y,
)
from park_env.sim.odometry import CurvatureGainEstimate
from park_env.sim.sensors import SensorLayout, default_layout
from park_env.task.metrics import MetricsAccumulator
from park_env.task.success import SuccessTolerance
from park_env.task.suites import EpisodeSpec
from park_env.task.tracking import (
    ReferenceBatch,
    TrackerParams,
    TrackerState,
    TrackingErrors,
    errors_at,
    track,
)

SCENE_FEATURES = 6
BASE_FEATURES = 6 + SCENE_FEATURES  # + sensors
REFERENCE_FEATURES = 8  # + 2 per preview point
PARKED_SIZE_FEATURES = 2  # with observe_parked_size
SLOW_SPEED_SHARE = 0.15  # × max_speed: below it the slow time runs (a ±10 % speed cycle too)
SLOW_TIME_SCALE = 10.0  # s: the slow-time entry reaches 1 (the expert stands ≤ about 3 s)
CURVATURE_GAIN_SCALE = 10.0  # observation entry 10 (ĝ − 1): order 1 for gains 0.9–1.1


@dataclass(frozen=True)
class TaskParams:
    """Parameters shared by every scene of a batch."""

    vehicle: VehicleParams  # the planner's (and controller's) model
    dt: float  # s, one policy step
    collision_substeps: int  # integration substeps per policy step, each ≤ 2 cm of travel
    max_speed: float  # m/s, speed command at action ±1
    max_episode_steps: int  # policy steps
    reward: RewardWeights
    success: SuccessTolerance
    sensors: SensorLayout
    preview_points: int
    preview_spacing: float  # m
    terminate_on_collision: bool
    track_error_limit: float  # m; inf: no limit
    track_error_along: bool
    observe_curvature_gain: bool
    observe_parked_size: bool
    observe_slow_time: bool
    goal_needs_stop: bool
    goal_reward: str
    tracker: TrackerParams

    @staticmethod
    def from_config(config: EnvConfig) -> TaskParams:
        c = config.resolved()
        v = c.vehicle_params
        # Enough substeps that no substep travels more than the contract's 2 cm at top speed,
        # so the collision check at substep ends is the contract's check of the executed path.
        travel = c.max_speed * c.dt
        substeps = max(c.substeps, math.ceil(travel / MAX_SAMPLE_SPACING))
        return TaskParams(
            vehicle=v,
            dt=c.dt,
            collision_substeps=substeps,
            max_speed=c.max_speed,
            max_episode_steps=c.max_episode_steps,
            reward=c.reward,
            success=c.success,
            sensors=default_layout(v, c.sensor_range),
            preview_points=c.preview_points,
            preview_spacing=c.preview_spacing,
            terminate_on_collision=c.terminate_on_collision,
            track_error_limit=math.inf if c.track_error_limit is None else c.track_error_limit,
            track_error_along=c.track_error_along,
            observe_curvature_gain=c.observe_curvature_gain,
            observe_parked_size=c.observe_parked_size,
            observe_slow_time=c.observe_slow_time,
            goal_needs_stop=c.goal_needs_stop,
            goal_reward=c.goal_reward,
            tracker=TrackerParams(),
        )

    @cached_property
    def kernel_vehicle(self) -> FloatArray:
        """``[length, width, rear_overhang, wheelbase]`` of the vehicle, for the kernels."""
        v = self.vehicle
        return np.array([v.length, v.width, v.rear_overhang, v.wheelbase])

    @cached_property
    def kernel_weights(self) -> FloatArray:
        """The reward weights in :data:`step_kernel.WEIGHT_NAMES` order, for the kernels."""
        return np.array([getattr(self.reward, name) for name in step_kernel.WEIGHT_NAMES])

    @cached_property
    def observation_scale(self) -> FloatArray:
        """``[length, max_speed, max_steer]``: the base observation's scales."""
        return np.array([self.vehicle.length, self.max_speed, self.vehicle.max_steer])

    @cached_property
    def reference_scale(self) -> FloatArray:
        """``[width, max_speed, length, min_radius]``: the reference observation's scales."""
        v = self.vehicle
        return np.array([v.width, self.max_speed, v.length, v.min_radius])

    @property
    def base_size(self) -> int:
        return BASE_FEATURES + self.sensors.size

    @property
    def reference_size(self) -> int:
        return REFERENCE_FEATURES + 2 * self.preview_points


class EpisodeSlots:
    """The episode of each of N scenes: an :class:`EpisodeSpec`, or a plan bank's row that
    becomes one when it is first read (a reset from the bank's tables builds no objects)."""

    def __init__(self, n: int) -> None:
        self._specs: list[EpisodeSpec | None] = [None] * n
        self._banked: dict[int, tuple[PlanBank, int]] = {}

    def __len__(self) -> int:
        return len(self._specs)

    def __getitem__(self, i: int) -> EpisodeSpec | None:
        i = range(len(self._specs))[i]  # IndexError out of range; -1 is the last scene
        banked = self._banked.pop(i, None)
        if banked is not None:
            bank, row = banked
            self._specs[i] = bank.episode(row)
        return self._specs[i]

    def __setitem__(self, i: int, episode: EpisodeSpec) -> None:
        i = range(len(self._specs))[i]
        self._banked.pop(i, None)
        self._specs[i] = episode

    def __iter__(self) -> Iterator[EpisodeSpec | None]:
        return (self[i] for i in range(len(self)))

    def set_banked(self, scenes: list[int], bank: PlanBank, rows: list[int]) -> None:
        """Scene ``scenes[j]`` plays the bank's episode ``rows[j]``."""
        for i, row in zip(scenes, rows, strict=True):
            self._banked[i] = (bank, row)


class BatchState:
    """Changing state of N scenes (arrays with leading dimension N)."""

    def __init__(self, n: int, task: TaskParams) -> None:
        v = task.vehicle
        self.n = n
        self.all_rows = np.arange(n)
        self.kin = np.zeros((n, kinematics.STATE_SIZE))
        self.steer_command = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)
        self.boxes = np.zeros((n, 2, 4))
        self.kerb_y = np.zeros(n)
        self.far_y = np.zeros(n)
        self.scene_features = np.zeros((n, SCENE_FEATURES))
        self.actuators: list[ActuatorParams] = [ActuatorParams.from_vehicle(v)] * n
        self.actuator: Actuator = self.actuators[0]
        self.goal_measure = np.zeros(n)
        self.progress = np.zeros(n)  # m, arc length of the reference reached
        self.collided = np.zeros(n, dtype=bool)
        self.episodes = EpisodeSlots(n)
        self.reference: ReferenceBatch | None = None
        self.tracker = TrackerState.start(n)  # progress of whoever drives (follow_progress)
        self.expert_tracker = TrackerState.start(n)  # the expert controller's own progress
        self.errors = TrackingErrors(np.zeros(n), np.zeros(n), np.zeros(n))
        self.metrics = MetricsAccumulator(n, v.wheelbase, v.max_steer_rate, task.success)
        self.curvature_gain = (
            CurvatureGainEstimate(n, v.wheelbase) if task.observe_curvature_gain else None
        )
        # s since the speed was last at least SLOW_SPEED_SHARE × max_speed (observe_slow_time)
        self.slow_time = np.zeros(n) if task.observe_slow_time else None

    @property
    def poses(self) -> FloatArray:
        return self.kin[:, [X, Y, HEADING]]


def scene_features(scene: Scene) -> FloatArray:
    """The observation's scene entries of ``scene`` (module docstring)."""
    v = scene.vehicle
    out = np.empty(SCENE_FEATURES)
    step_kernel.fill_scene_features(
        scene.slot_length,
        scene.goal_rear_gap,
        scene.lateral_offset,
        scene.street_width,
        scene.kerb_gap,
        v.length,
        v.width,
        out,
    )
    return out


def goal_measure(poses: FloatArray, length: float) -> FloatArray:
    """m: distance to the goal pose, with heading error weighted by half a vehicle length."""
    out = np.empty(len(poses))
    step_kernel.goal_measure_rows(np.asarray(poses, dtype=float), length, out)
    return out


def reset_scenes(
    state: BatchState, task: TaskParams, index: NDArray[np.int64], episodes: list[EpisodeSpec]
) -> None:
    """Start new episodes in the scenes ``index`` (one :class:`EpisodeSpec` each).

    The work is that of the scenes in ``index`` only (a few array copies aside), so a reset
    costs the same in a batch of any size."""
    rows = index.tolist()
    # One list per array, written at once: the work per scene stays a few Python operations.
    starts, boxes, kerb, far, features = [], [], [], [], []
    for i, ep in zip(rows, episodes, strict=True):
        scene = ep.scene
        state.episodes[i] = ep
        x, y, heading = ep.start_pose
        starts.append((x, y, heading, 0.0, ep.start_steer))  # kinematics.make_state's layout
        boxes.append(scene.boxes)
        kerb.append(scene.kerb_y)
        far.append(scene.far_y)
        features.append(scene_features(scene))
        d = ep.disturbance
        state.actuators[i] = _actuator(ep.plant_vehicle, task.max_speed, d.steer_lag, d.speed_lag)
    state.kin[index] = starts
    state.steer_command[index] = state.kin[index, kinematics.STEER]
    state.steps[index] = 0
    state.boxes[index] = boxes
    state.kerb_y[index] = kerb
    state.far_y[index] = far
    state.scene_features[index] = features
    state.collided[index] = False
    full = state.reference is None or len(index) == state.n
    state.actuator = _shared_actuator(state.actuators) if full else _updated_actuator(state, rows)
    specs = state.episodes if full else episodes
    paths, speeds, pieces = [], [], []
    for spec in specs:
        if spec is None or spec.plan.path is None or spec.plan.speed is None:
            raise ValueError("every scene needs an episode with a feasible expert plan")
        paths.append(spec.plan.path)
        speeds.append(spec.plan.speed)
        pieces.append(spec.plan.pieces if isinstance(spec.plan, BankedPlan) else None)
    if state.reference is None:
        state.reference = ReferenceBatch.from_paths(paths, speeds).with_room()
    else:  # in place (the padding to the longest path so far changes no result)
        rewritten = np.arange(state.n) if full else index
        state.reference = state.reference.with_rows(rewritten, paths, speeds, pieces)
    # Progress along the reference at the start: 0, or a curriculum episode's start on the path.
    start_progress = np.array([ep.start_progress for ep in episodes])
    _start_tracking(state, task, index, start_progress, full)


def _start_tracking(
    state: BatchState,
    task: TaskParams,
    index: NDArray[np.int64],
    start_progress: FloatArray,
    full: bool,
) -> None:
    """The trackers' progress, tracking errors, goal measure and metrics of the scenes
    ``index``, which start their episodes ``start_progress`` m along their references (read
    already); ``full``: every scene restarts."""
    ref = state.reference
    assert ref is not None
    rows = index.tolist()
    start_index = np.zeros(len(index), dtype=np.int64)
    start_piece = np.zeros(len(index), dtype=np.int64)
    # Progress 0 on a path from s = 0 is its first sample and piece: searched only otherwise.
    searched = np.flatnonzero((start_progress != 0) | (ref.s[index, 0] < 0)).tolist()
    for j in searched:
        i = rows[j]
        start_index[j] = np.searchsorted(ref.s[i], start_progress[j])
        start_piece[j] = np.searchsorted(ref.piece_end[i], start_index[j])
    for t in (state.tracker, state.expert_tracker):
        t.index[index] = start_index
        t.piece[index] = start_piece
        t.done[index] = False
    poses = state.poses if full else state.kin[index][:, [X, Y, HEADING]]
    if full:
        state.errors = errors_at(ref, state.tracker.index, poses[:, :2], poses[:, 2])
        poses = poses[index]
    else:
        fresh = errors_at(ref, start_index, poses[:, :2], poses[:, 2], rows=index)
        old = state.errors
        errors = [a.copy() for a in (old.lateral, old.heading, old.along)]
        for kept, new in zip(errors, (fresh.lateral, fresh.heading, fresh.along), strict=True):
            kept[index] = new
        state.errors = TrackingErrors(*errors)
    state.goal_measure[index] = goal_measure(poses, task.vehicle.length)
    state.progress[index] = start_progress
    state.metrics.reset(index, poses, 0.0, state.kin[index, kinematics.STEER], False)
    _restart_estimates(state, index)


def _restart_estimates(state: BatchState, index: NDArray[np.int64]) -> None:
    """The odometry's estimate and the slow time of the scenes ``index``, at their start."""
    if state.curvature_gain is not None:
        state.curvature_gain.restart(index)
    if state.slow_time is not None:
        state.slow_time[index] = 0.0


def reset_banked_scenes(
    state: BatchState,
    task: TaskParams,
    index: NDArray[np.int64],
    bank: PlanBank,
    episodes: NDArray[np.int64],
) -> None:
    """:func:`reset_scenes` of the bank's episodes ``episodes`` (rows of its tables) in the
    scenes ``index`` (after the batch's first reset), read from the bank's tables by one
    kernel call (:func:`step_kernel.start_rows`): the same state, without an
    :class:`EpisodeSpec` per scene (each is built when first asked for,
    :class:`EpisodeSlots`) or Python work per scene beyond the actuator's lookup."""
    if state.reference is None:
        raise ValueError("a reset from a bank's tables restarts scenes of a started batch")
    _check_rows("index", index, state.n)
    t = bank.reset_tables
    _check_rows("episodes", episodes, len(t.values))
    vehicle = vehicle_preset(bank.spec.vehicle)  # the vehicle of the bank's scenes
    state.episodes.set_banked(index.tolist(), bank, episodes.tolist())
    _set_banked_actuators(state, task, vehicle, index, t.values[episodes[:, None], _LAG_COLUMNS])
    where = t.where[episodes]
    ref = state.reference.with_room_for(
        int(where[:, _SAMPLES_COLUMN].max()), int(where[:, _PIECES_COLUMN].max())
    )
    state.reference = ref
    old = state.errors  # kept by whoever holds them: the new errors are new arrays
    errors = TrackingErrors(old.lateral.copy(), old.heading.copy(), old.along.copy())
    state.errors = errors
    tracker, expert = state.tracker, state.expert_tracker
    step_kernel.start_rows(
        index,
        episodes,
        (t.values, _START_VALUE_COLUMNS, t.where, _START_WHERE_COLUMNS, t.words, t.piece_bounds),
        (np.array([vehicle.length, vehicle.width, vehicle.rear_overhang]), task.vehicle.length),
        ref.kernel_arrays(),
        (
            state.kin,
            state.steer_command,
            state.steps,
            state.boxes,
            state.kerb_y,
            state.far_y,
            state.scene_features,
            state.collided,
            state.progress,
            state.goal_measure,
        ),
        (tracker.index, tracker.piece, tracker.done, expert.index, expert.piece, expert.done),
        (errors.lateral, errors.heading, errors.along),
        state.metrics.state_arrays(),
    )
    _restart_estimates(state, index)


_START_VALUE_COLUMNS = np.array([VALUE_COLUMNS[name] for name in step_kernel.START_VALUES])
_START_WHERE_COLUMNS = np.array([WHERE_COLUMNS[name] for name in step_kernel.START_WHERE])
_LAG_COLUMNS = np.array([VALUE_COLUMNS[n] for n in ("steer_lag", "speed_lag", "wheelbase_scale")])
_SAMPLES_COLUMN, _PIECES_COLUMN = WHERE_COLUMNS["samples"], WHERE_COLUMNS["piece_count"]


def _check_rows(name: str, rows: NDArray[np.int64], n: int) -> None:
    """``IndexError`` unless ``rows`` are int64 row numbers in [0, n) (kernels index with
    them unchecked)."""
    if rows.dtype != np.int64 or rows.ndim != 1:
        raise IndexError(f"{name} must be a 1-d int64 array, got {rows.dtype} {rows.shape}")
    if len(rows) and (rows.min() < 0 or rows.max() >= n):
        raise IndexError(f"{name} must lie in [0, {n}), got {rows!r}")


def _set_banked_actuators(
    state: BatchState,
    task: TaskParams,
    vehicle: VehicleParams,
    index: NDArray[np.int64],
    lags: FloatArray,
) -> None:
    """The actuators of banked episodes in the scenes ``index``, as :func:`reset_scenes` finds
    them from each episode's plant (``vehicle``, the scenes' preset, with its disturbed
    wheelbase) and lags (``lags``: steer lag, speed lag and wheelbase scale of each): the
    undisturbed ones share one object, found once."""
    rows = index.tolist()
    steer_lag, speed_lag, wheelbase_scale = lags.T
    nominal = (wheelbase_scale == 1.0) & (steer_lag == 0.0) & (speed_lag == 0.0)
    shared = None
    for j, i in enumerate(rows):
        if nominal[j]:
            if shared is None:
                shared = _actuator(vehicle, task.max_speed, 0.0, 0.0)
            state.actuators[i] = shared
        else:
            scale, lag, slag = float(wheelbase_scale[j]), float(steer_lag[j]), float(speed_lag[j])
            plant = vehicle  # EpisodeSpec.plant_vehicle
            if scale != 1.0:
                plant = vehicle.with_changes(wheelbase=vehicle.wheelbase * scale)
            state.actuators[i] = _actuator(plant, task.max_speed, lag, slag)
    state.actuator = _updated_actuator(state, rows)


@lru_cache(maxsize=1024)
def _actuator(
    plant: VehicleParams, max_speed: float, steer_lag: float, speed_lag: float
) -> ActuatorParams:
    """The actuator of a plant (validated once per distinct plant: episodes share it)."""
    return ActuatorParams.from_vehicle(
        plant, max_speed=max_speed, steer_lag=steer_lag, speed_lag=speed_lag
    )


def _shared_actuator(actuators: list[ActuatorParams]) -> Actuator:
    """One actuator for the whole batch when all scenes share it, else per-scene arrays."""
    first = actuators[0]
    if all(a is first or a == first for a in actuators):
        return first
    return ActuatorArrays.stack(actuators)


def _updated_actuator(state: BatchState, rows: list[int]) -> Actuator:
    """:func:`_shared_actuator` of the batch after the scenes ``rows`` got new actuators, from
    the batch's actuator before (the work of those scenes only)."""
    current, new = state.actuator, [state.actuators[i] for i in rows]
    if isinstance(current, ActuatorParams):
        if all(a is current or a == current for a in new):
            return current
        return _shared_actuator(state.actuators)
    columns = {name: getattr(current, name).copy() for name in ACTUATOR_FIELDS}
    for name, column in columns.items():
        column[rows] = [getattr(a, name) for a in new]
    if all(np.all(column == column[0]) for column in columns.values()):
        return _shared_actuator(state.actuators)  # all scenes alike again
    return ActuatorArrays(**columns)


@dataclass(frozen=True)
class BatchStep:
    """What one step of a batch returns besides observations (arrays (N,))."""

    reward: FloatArray
    terminated: BoolArray
    truncated: BoolArray
    success: BoolArray
    collided: BoolArray  # collided during this step
    track_error: FloatArray  # m, lateral distance to the reference
    expert_action: FloatArray | None = None  # (N, 2), residual task only
    residual_clipped: BoolArray | None = None


def advance(
    state: BatchState,
    speed_cmd: FloatArray,
    rate_cmd: FloatArray,
    task: TaskParams,
    progress_along_reference: bool,
    reference_shaping: bool,
    expert_action: FloatArray | None = None,
    residual_clipped: BoolArray | None = None,
) -> BatchStep:
    """One policy step of every scene under the commands (m/s, rad/s), with its reward.

    Reward terms (weights in :class:`RewardWeights`): progress per metre, along the expert's
    reference (tracking envs) or of :func:`goal_measure` (free envs); goal bonus on success;
    collision penalty (also charged where the tracking error passes ``track_error_limit``);
    time penalty per second; |Δκ| steering-effort penalty per m⁻¹; with
    ``reference_shaping`` the lateral distance to the reference, per metre and second.
    ``expert_action`` and ``residual_clipped`` (residual task) pass into the result.

    The whole step of every scene is one kernel call, :func:`step_kernel.advance_rows`.
    """
    assert state.reference is not None
    ref = state.reference
    n = state.n
    act, lagged = state.actuator.kernel_rows
    before = state.kin.copy() if state.curvature_gain is not None else None
    new_index, new_piece = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    errors = np.empty((4, n))
    reward = np.empty(n)
    outcome = np.empty((4, n), dtype=bool)
    ok = step_kernel.advance_rows(
        state.kin,
        (speed_cmd, rate_cmd),
        (state.steer_command, lagged, act.reshape(-1, act.shape[-1])),
        (state.boxes, state.kerb_y, state.far_y, task.kernel_vehicle),
        ref.kernel_arrays(),
        (state.tracker.index, state.tracker.piece),
        state.metrics.state_arrays(),
        (state.steps, state.collided, state.progress, state.goal_measure),
        (
            task.dt,
            task.collision_substeps,
            task.kernel_weights,
            progress_along_reference,
            reference_shaping,
            task.terminate_on_collision,
            task.track_error_limit,
            task.track_error_along,
            task.max_episode_steps,
        ),
        (np.empty((task.collision_substeps, n, 3)), np.empty((n, 3), dtype=bool), np.empty(n)),
        (new_index, new_piece, errors, reward, outcome),
    )
    if not ok:
        kinematics.validate(
            state.kin, speed_cmd, rate_cmd, state.steer_command, state.actuator, lagged
        )
        raise AssertionError("the step kernel rejected inputs the validation accepts")
    if state.curvature_gain is not None:
        assert before is not None
        state.curvature_gain.update(before, state.kin)
    if state.slow_time is not None:
        slow = np.abs(state.kin[:, kinematics.SPEED]) < SLOW_SPEED_SHARE * task.max_speed
        state.slow_time = np.where(slow, state.slow_time + task.dt, 0.0)
    state.tracker = TrackerState(new_index, new_piece, state.tracker.done)
    state.errors = TrackingErrors(errors[0], errors[1], errors[2])
    terminated, truncated, success, hit = outcome
    return BatchStep(
        reward, terminated, truncated, success, hit, errors[3], expert_action, residual_clipped
    )


def track_expert(
    state: BatchState,
    task: TaskParams,
    wheelbase: ArrayLike | None = None,
    rows: NDArray[np.int64] | None = None,
) -> tuple[FloatArray, FloatArray, TrackerState]:
    """The expert tracker's (speed m/s, steering rate rad/s) commands from its own progress, and
    its progress after them (not stored); ``wheelbase`` (m, one or one per scene) replaces the
    model's, the one the expert assumes. With ``rows``: of those scenes only."""
    assert state.reference is not None
    v = task.vehicle
    accel = state.actuator.max_accel  # one value, or one per scene when they differ
    kin, ref, progress = state.kin, state.reference, state.expert_tracker
    if rows is not None:
        kin, ref = kin[rows], ref.rows(rows)
        progress = TrackerState(progress.index[rows], progress.piece[rows], progress.done[rows])
        accel = accel if np.ndim(accel) == 0 else np.asarray(accel)[rows]
        if wheelbase is not None and np.ndim(wheelbase) > 0:
            wheelbase = np.asarray(wheelbase)[rows]
    speed, rate, tracker, _ = track(
        kin,
        ref,
        progress,
        v.wheelbase if wheelbase is None else wheelbase,
        v.max_steer,
        v.max_steer_rate,
        accel,
        task.tracker,
    )
    return speed, rate, tracker


def expert_commands(
    state: BatchState, task: TaskParams, rows: NDArray[np.int64] | None = None
) -> tuple[FloatArray, FloatArray]:
    """The expert tracker's (speed m/s, steering rate rad/s) commands; advances its pieces.
    With ``rows``: the commands of those scenes only, whose progress alone advances."""
    speed, rate, tracker = track_expert(state, task, rows=rows)
    if rows is None:
        state.expert_tracker = tracker
    else:
        t = state.expert_tracker
        t.index[rows], t.piece[rows], t.done[rows] = tracker.index, tracker.piece, tracker.done
    return speed, rate


def observe(state: BatchState, task: TaskParams, with_reference: bool) -> NDArray[np.float32]:
    """Observations ``(N, D)``, see the module docstring."""
    size = task.base_size + (task.reference_size if with_reference else 0)
    return observe_into(state, task, with_reference, np.empty((state.n, size), np.float32))


def observe_into(
    state: BatchState,
    task: TaskParams,
    with_reference: bool,
    out: NDArray[np.float32],
    rows: NDArray[np.int64] | None = None,
) -> NDArray[np.float32]:
    """:func:`observe` written into the first columns of ``out`` ``(N, D + extra)``; with
    ``rows``, of those scenes only, into the first ``len(rows)`` rows of ``out``."""
    scenes = state.all_rows if rows is None else rows  # read in place by the kernels
    if rows is not None:
        _check_rows("rows", rows, state.n)
    if out.shape[0] < len(scenes):
        raise ValueError(f"out has {out.shape[0]} rows for the observations of {len(scenes)}")
    sensors = task.sensors
    step_kernel.observe_rows(
        state.kin,
        task.observation_scale,
        state.scene_features,
        sensors.mount_array(),
        sensors.direction_array(),
        state.boxes,
        state.kerb_y,
        state.far_y,
        sensors.max_range,
        scenes,
        out,
    )
    if with_reference:
        ref, err = state.reference, state.errors
        assert ref is not None
        step_kernel.reference_rows(
            ref.kernel_arrays(),
            (state.tracker.index, state.tracker.piece),
            (err.lateral, err.heading, err.along),
            (task.reference_scale, task.preview_spacing, task.preview_points, task.base_size),
            scenes,
            out,
        )
    return out


# -- the task variants on a batch --------------------------------------------------------------
@dataclass(frozen=True)
class Variant:
    """What distinguishes the free, tracking and residual tasks."""

    name: str
    reference_observation: bool  # observation includes the reference features
    progress_along_reference: bool  # progress reward along the reference, not to the goal
    expert_drives: bool  # the policy's action is a residual on the expert's
    default_overrides: tuple[tuple[str, Any], ...] = ()  # config defaults of this task

    def config(self, overrides: dict[str, Any] | None) -> EnvConfig:
        base = EnvConfig.from_overrides(None, dict(self.default_overrides))
        return EnvConfig.from_overrides(base, overrides or {})


FREE = Variant("free", False, False, False, (("reward", {"reference_shaping": 0.0}),))
TRACK = Variant("track", True, True, False)
RESIDUAL = Variant("residual", True, True, True)


class ParkingBatch:
    """N scenes of one task variant: the single envs are a batch of one, the vector envs many.

    Actions are normalised ``(N, 2)`` arrays in [−1, 1] (validated by the caller).
    """

    def __init__(self, n: int, variant: Variant, config: EnvConfig) -> None:
        self.variant = variant
        self.config = config
        self.task = TaskParams.from_config(config)
        self.state = BatchState(n, self.task)
        self.expert_action = np.zeros((n, 2))

    @property
    def n(self) -> int:
        return self.state.n

    @property
    def observation_size(self) -> int:
        size = self.task.base_size
        if self.variant.reference_observation:
            size += self.task.reference_size
        if self.task.observe_parked_size:
            size += PARKED_SIZE_FEATURES
        if self.task.observe_slow_time:
            size += 1
        if self.task.observe_curvature_gain:
            size += 1
        return size + (2 if self.variant.expert_drives else 0)

    def observation_bounds(self) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """(low, high) of every observation entry (module docstring): [−1, 1] for cosines,
        sines, speed and steering over their limits, curvatures × Rmin, directions and the
        expert's steering rate; ± cruise speed / ``max_speed`` (at least 1) for the reference
        speed and the expert's speed, which follow the plan's speed; [0, 1] for the range
        readings and the slow time; [0, ∞) for the scene's lengths; unbounded where the state
        is (position, tracking errors, lengths along the reference, the curvature-gain
        estimate)."""
        task, inf = self.task, np.inf
        plan_speed = max(1.0, task.vehicle.cruise_speed / task.max_speed)
        low: list[float] = [-inf, -inf, -1, -1, -1, -1] + [0.0] * SCENE_FEATURES
        high: list[float] = [inf, inf, 1, 1, 1, 1] + [inf] * SCENE_FEATURES
        low += [0.0] * task.sensors.size
        high += [1.0] * task.sensors.size
        if self.variant.reference_observation:
            k = task.preview_points
            bound = [inf, 1, 1, plan_speed, inf, inf, 1, 1] + [1.0] * (2 * k)
            low += [-b for b in bound]
            high += bound
        if task.observe_parked_size:
            low += [0.0] * PARKED_SIZE_FEATURES
            high += [inf] * PARKED_SIZE_FEATURES
        if task.observe_slow_time:
            low.append(0.0)
            high.append(1.0)
        if task.observe_curvature_gain:
            low.append(-inf)
            high.append(inf)
        if self.variant.expert_drives:
            low += [-plan_speed, -1.0]
            high += [plan_speed, 1.0]
        assert len(low) == len(high) == self.observation_size
        return np.array(low, np.float32), np.array(high, np.float32)

    def reset(self, index: NDArray[np.int64], episodes: list[EpisodeSpec]) -> None:
        reset_scenes(self.state, self.task, index, episodes)
        if self.variant.expert_drives:  # the other scenes' expert actions stand
            self._update_expert_action(None if len(index) == self.n else index)

    def reset_banked(
        self, index: NDArray[np.int64], bank: PlanBank, rows: NDArray[np.int64]
    ) -> None:
        """:meth:`reset` with the bank's episodes ``rows`` (:func:`reset_banked_scenes`)."""
        reset_banked_scenes(self.state, self.task, index, bank, rows)
        if self.variant.expert_drives:
            self._update_expert_action(None if len(index) == self.n else index)

    def _update_expert_action(self, rows: NDArray[np.int64] | None = None) -> None:
        speed, rate = expert_commands(self.state, self.task, rows)
        action = np.stack(
            [speed / self.task.max_speed, rate / self.task.vehicle.max_steer_rate], axis=1
        )
        if rows is None:
            self.expert_action = action
        else:
            self.expert_action = self.expert_action.copy()  # a step's output keeps the old one
            self.expert_action[rows] = action

    def step(self, actions: FloatArray) -> BatchStep:
        expert, clipped_flags = None, None
        if self.variant.expert_drives:
            expert = self.expert_action
            total = expert + self.config.residual_bound * actions
            applied = np.clip(total, -1.0, 1.0)  # the command range; reported, not hidden
            clipped_flags = np.any(applied != total, axis=1)
        else:
            applied = actions
        speed, rate = self.config.command_from_action(applied)
        result = advance(
            self.state,
            speed,
            rate,
            self.task,
            progress_along_reference=(
                self.variant.progress_along_reference or self.config.progress_along_reference
            ),
            reference_shaping=self.config.reward.reference_shaping > 0,
            expert_action=expert,
            residual_clipped=clipped_flags,
        )
        if self.variant.expert_drives:
            self._update_expert_action()  # the expert acts on the state it now observes
        return result

    def observe(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.float32]:
        """Observations of every scene, or of the scenes ``rows`` only (the same rows)."""
        n = self.n if rows is None else len(rows)
        out = np.empty((n, self.observation_size), np.float32)
        observe_into(self.state, self.task, self.variant.reference_observation, out, rows)
        column = self.task.base_size
        if self.variant.reference_observation:
            column += self.task.reference_size
        if self.task.observe_parked_size:
            boxes = self.state.boxes if rows is None else self.state.boxes[rows]
            v = self.task.vehicle
            # Both parked cars have the scene's size (core.scene.fill_obstacle_boxes).
            out[:, column] = (boxes[:, 0, 3] - boxes[:, 0, 2]) / v.width
            out[:, column + 1] = (boxes[:, 0, 1] - boxes[:, 0, 0]) / v.length
            column += PARKED_SIZE_FEATURES
        slow_time = self.state.slow_time
        if slow_time is not None:
            values = slow_time if rows is None else slow_time[rows]
            out[:, column] = np.minimum(values / SLOW_TIME_SCALE, 1.0)
            column += 1
        gain = self.state.curvature_gain
        if gain is not None:
            values = gain.gain if rows is None else gain.gain[rows]
            out[:, column] = CURVATURE_GAIN_SCALE * (values - 1.0)
        if self.variant.expert_drives:
            out[:, -2:] = self.expert_action if rows is None else self.expert_action[rows]
        return out

    def step_infos(self, out: BatchStep) -> list[dict[str, Any]]:
        """``info`` of every scene after a step, with the episode's metrics where it ended."""
        infos: list[dict[str, Any]] = [
            {"is_success": s, "collided": c}
            for s, c in zip(out.success.tolist(), out.collided.tolist(), strict=True)
        ]
        if out.expert_action is not None and out.residual_clipped is not None:
            for info, a, clipped in zip(
                infos, out.expert_action, out.residual_clipped.tolist(), strict=True
            ):
                info["expert_action"] = a.copy()
                info["residual_clipped"] = clipped
        ended = np.flatnonzero(out.terminated | out.truncated).tolist()
        for i, metrics in zip(ended, self.state.metrics.episodes_metrics(ended), strict=True):
            infos[i].update(episode_info(metrics))
        return infos


def episode_info(metrics: dict[str, float]) -> dict[str, Any]:
    """The contract's metrics as they appear in ``info`` at the end of an episode."""
    return {
        "success": bool(metrics["success"]),
        "collision": bool(metrics["collision"]),
        "time": metrics["time"],
        "path_length": metrics["path_length"],
        "stops": int(metrics["stops"]),
        "dry_steer": metrics["dry_steer"],
        "max_curv_rate": metrics["max_curv_rate"],
        "steer_rate_sat": metrics["steer_rate_sat"],
        "track_err": {"max": metrics["track_err_max"], "rms": metrics["track_err_rms"]},
        "final_err": {
            "long": metrics["final_err_long"],
            "lat": metrics["final_err_lat"],
            "heading": metrics["final_err_heading"],
        },
        "metrics": metrics,
    }
