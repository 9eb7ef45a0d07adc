"""The kernels of :mod:`park_env.envs.batch`: one policy step and the base observation of every
scene of a batch, one row at a time (numba, see :mod:`park_env.core.jit`).

They only compose the row kernels of the modules that define each part — the actuator
integration (:func:`park_env.sim.kinematics.step_row`), the SAT footprint check
(:func:`park_env.core.geometry.pose_collides`), progress and errors along the reference
(:mod:`park_env.task.tracking_kernels`), the metrics
(:func:`park_env.task.metrics.update_row`) and the range sensors
(:func:`park_env.sim.sensors.range_row`) — with the reward of
:func:`park_env.envs.batch.advance`, so a step costs one call for a batch of one or of many.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from park_env.core.geometry import BoolArray, FloatArray, pose_collides, wrapped
from park_env.core.jit import kernel
from park_env.core.scene import fill_obstacle_boxes, kerb_line_y
from park_env.sim.kinematics import step_row
from park_env.sim.sensors import range_row
from park_env.task.metrics import in_goal, is_moving_step, start_at_rest_row, update_row
from park_env.task.tracking_kernels import error_row, fill_stored_row, follow_row, remaining_row

IntArray = NDArray[np.int64]

# Order of the reward weights in the ``weights`` argument of advance_rows.
WEIGHT_NAMES = (
    "time_penalty",
    "progress",
    "curvature_change",
    "reference_shaping",
    "goal_bonus",
    "collision_penalty",
    "excess_curvature_rate",
    "curvature_rate_limit",
    "wrong_way",
    "piece_bonus",
    "curvature_rate_steps",
)


@kernel
def goal_measure_of(x: float, y: float, heading: float, length: float) -> float:
    """:func:`park_env.envs.batch.goal_measure` of one pose."""
    return np.hypot(x, y) + 0.5 * length * abs(wrapped(heading))


@kernel
def goal_measure_rows(poses: FloatArray, length: float, out: FloatArray) -> None:
    for j in range(poses.shape[0]):
        out[j] = goal_measure_of(poses[j, 0], poses[j, 1], poses[j, 2], length)


@kernel
def fill_scene_features(
    slot_length: float,
    rear_gap: float,
    lateral_offset: float,
    street_width: float,
    kerb_gap: float,
    length: float,
    width: float,
    out: FloatArray,
) -> None:
    """The observation's scene features into ``out``: slot, front gap, rear gap, lateral
    offset and street width in vehicle lengths, the kerb gap in vehicle widths (``length``
    and ``width`` of the ego)."""
    out[0] = slot_length / length
    out[1] = (slot_length - length - rear_gap) / length  # Scene.front_gap
    out[2] = rear_gap / length
    out[3] = lateral_offset / length
    out[4] = street_width / length
    out[5] = kerb_gap / width


# What start_rows reads of a plan bank's tables, in the order of its column arguments:
# the "values" table's (park_env.plan_bank.VALUE_COLUMNS) and the "where" table's.
START_VALUES = (
    "start_pose_x",
    "start_pose_y",
    "start_pose_heading",
    "slot_length",
    "goal_rear_gap",
    "kerb_gap",
    "parked_width",
    "parked_length",
    "street_width",
    "lateral_offset",
    "plan_speed",
)
START_WHERE = ("path_byte", "samples", "piece_first", "piece_count")


@kernel
def start_rows(
    index: IntArray,
    episodes: IntArray,
    bank: tuple[FloatArray, IntArray, IntArray, IntArray, FloatArray, IntArray],
    vehicle: tuple[FloatArray, float],
    reference: tuple[Any, ...],
    scenes: tuple[Any, ...],
    trackers: tuple[Any, ...],
    errors: tuple[Any, ...],
    acc: tuple[Any, ...],
) -> None:
    """Start the plan bank's episodes ``episodes`` in the scenes ``index``, in place (see
    :func:`park_env.envs.batch.reset_banked_scenes`): at rest, steering 0, at the start of
    their paths.

    Bundles (tuples, in this order): ``bank``, the bank's tables ``(values, value_columns,
    where, where_columns, words, bounds)`` (columns :data:`START_VALUES` and
    :data:`START_WHERE` of ``values`` and ``where`` at ``value_columns`` and ``where_columns``;
    paths in ``words``, pieces in ``bounds``); ``vehicle``, the scene's ``[length, width,
    rear_overhang]`` and the vehicle length of the goal measure; ``reference``,
    :meth:`park_env.task.tracking.ReferenceBatch.kernel_arrays` (its first six, the path
    fields, are written by :func:`park_env.task.tracking_kernels.fill_stored_row`);
    ``scenes`` (written), ``(kin, steer_command, steps, boxes, kerb_y, far_y, features,
    collided, progress, goal_measure)``; ``trackers`` (written), index, piece
    and done of both trackers; ``errors`` (written) at the path's start; ``acc``, the
    metrics."""
    values, value_columns, where, where_columns, words, bounds = bank
    scene_vehicle, goal_length = vehicle
    ref = reference[:6]  # the path fields (PATH_FIELDS)
    ref_piece_start, ref_piece_end, ref_piece_count, ref_speed = reference[6:]
    kin, steer_command, steps, boxes, kerb_y, far_y = scenes[:6]
    features, collided, progress, goal_measure = scenes[6:]
    length, width, rear_overhang = scene_vehicle[0], scene_vehicle[1], scene_vehicle[2]
    rs = ref[4]
    lateral, heading_error, along = errors
    vc, wc = value_columns, where_columns
    for j in range(index.shape[0]):
        i, e = index[j], episodes[j]
        x, y, heading = values[e, vc[0]], values[e, vc[1]], values[e, vc[2]]
        slot, rear_gap, kerb_gap = values[e, vc[3]], values[e, vc[4]], values[e, vc[5]]
        parked_width, parked_length = values[e, vc[6]], values[e, vc[7]]
        street_width, lateral_offset = values[e, vc[8]], values[e, vc[9]]
        kin[i, 0], kin[i, 1], kin[i, 2], kin[i, 3], kin[i, 4] = x, y, heading, 0.0, 0.0
        steer_command[i] = 0.0
        steps[i] = 0
        collided[i] = False
        # the Scene's obstacles and the observation's scene features, from the bank's numbers
        fill_obstacle_boxes(
            width, rear_overhang, rear_gap, slot, parked_width, parked_length, boxes[i]
        )
        kerb_y[i] = kerb_line_y(width, kerb_gap)
        far_y[i] = street_width
        fill_scene_features(
            slot, rear_gap, lateral_offset, street_width, kerb_gap, length, width, features[i]
        )
        count = where[e, wc[3]]
        fill_stored_row(
            ref,
            ref_piece_start,
            ref_piece_end,
            i,
            words,
            where[e, wc[0]] // 8,
            where[e, wc[1]],
            bounds,
            where[e, wc[2]],
            count,
        )
        ref_piece_count[i] = count
        ref_speed[i] = values[e, vc[10]]
        # Progress 0: the path's first sample and piece, unless the path starts before s = 0.
        start, piece = 0, 0
        if rs[i, 0] < 0:
            start = int(np.searchsorted(rs[i], 0.0))
            piece = int(np.searchsorted(ref_piece_end[i], start))
        trackers[0][i], trackers[1][i], trackers[2][i] = start, piece, False
        trackers[3][i], trackers[4][i], trackers[5][i] = start, piece, False
        lateral[i], heading_error[i], along[i] = error_row(
            ref[0][i], ref[1][i], ref[2][i], start, x, y, heading
        )
        goal_measure[i] = goal_measure_of(x, y, heading, goal_length)
        progress[i] = 0.0
        start_at_rest_row(i, acc, x, y, heading)


@kernel
def advance_rows(
    kin: FloatArray,
    commands: tuple[FloatArray, FloatArray],
    actuator: tuple[FloatArray, bool, FloatArray],
    scene: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    ref: tuple[Any, ...],
    tracker: tuple[IntArray, IntArray],
    acc: tuple[Any, ...],
    episode: tuple[IntArray, BoolArray, FloatArray, FloatArray],
    task: tuple[Any, ...],
    scratch: tuple[FloatArray, BoolArray, FloatArray],
    out: tuple[IntArray, IntArray, FloatArray, FloatArray, BoolArray],
) -> bool:
    """One policy step of every scene, in place (see :func:`park_env.envs.batch.advance`).

    Bundles (tuples, in this order):

    * ``commands``: the speed (m/s) and steering-rate (rad/s) commands ``(N,)``;
    * ``actuator``: the commanded steering angles ``(N,)`` (updated), whether the rows carry
      lags, and the actuator rows (:attr:`park_env.sim.kinematics.Actuator.kernel_rows`);
    * ``scene``: the obstacle boxes, kerb and far-side lines, and the planner's model
      ``[length, width, rear_overhang, wheelbase]``;
    * ``ref``: the reference arrays
      (:meth:`park_env.task.tracking.ReferenceBatch.kernel_arrays`); ``tracker``: the progress
      ``(index, piece)`` before the step;
    * ``acc``: :meth:`park_env.task.metrics.MetricsAccumulator.state_arrays`;
    * ``episode``: the steps, collided flags, reference progress (m) and goal measure (m) of
      each episode (updated);
    * ``task``: ``(dt, substeps, weights, progress_along_reference, reference_shaping,
      terminate_on_collision, track_error_limit, track_error_along, max_episode_steps)``
      (``weights`` in :data:`WEIGHT_NAMES` order);
    * ``scratch``: the substep poses ``(substeps, N, 3)``, flags ``(N, 3)`` and steering rates
      ``(N,)`` of the plant step;
    * ``out`` (written): the progress ``(index, piece)`` after the step, ``errors`` (4, N:
      lateral, heading, along, |lateral|), ``reward`` and ``outcome`` (4, N: terminated,
      truncated, success, collided during the step).

    False at an input that is not finite (then nothing is valid).
    """
    speed_cmd, rate_cmd = commands
    steer_command, lagged, act = actuator
    boxes, kerb_y, far_y, vehicle = scene
    index, piece = tracker
    steps, collided, progress, goal_measure = episode
    dt, substeps, weights = task[0], task[1], task[2]
    progress_along_reference, reference_shaping, terminate_on_collision = task[3], task[4], task[5]
    track_error_limit, track_error_along, max_episode_steps = task[6], task[7], task[8]
    poses, flags, steer_rate = scratch
    new_index, new_piece, errors, reward, outcome = out
    length, width, rear_overhang, wheelbase = vehicle[0], vehicle[1], vehicle[2], vehicle[3]
    rx, ry, rh, _, rs, rdir, piece_start, piece_end, piece_count, _ = ref
    tolerance = acc[2]
    rest_speed = tolerance[3]
    time_penalty, w_progress, curvature_change = weights[0], weights[1], weights[2]
    shaping, goal_bonus, collision_penalty = weights[3], weights[4], weights[5]
    excess_rate, rate_limit, wrong_way = weights[6], weights[7], weights[8]
    piece_bonus, rate_steps = weights[9], weights[10]
    for j in range(kin.shape[0]):
        phi_start = kin[j, 4]
        x_start, y_start, speed_start = kin[j, 0], kin[j, 1], kin[j, 3]
        kappa_before = np.tan(phi_start) / wheelbase
        ok = step_row(
            j,
            kin,
            speed_cmd,
            rate_cmd,
            steer_command,
            lagged,
            act,
            dt,
            substeps,
            kin,
            poses,
            flags,
            steer_rate,
            steer_command,
        )
        if not ok:
            return False
        # Collisions after every substep (each ≤ 2 cm of travel).
        hit = False
        for k in range(substeps):
            if pose_collides(
                poses[k, j, 0],
                poses[k, j, 1],
                poses[k, j, 2],
                boxes[j],
                kerb_y[j],
                far_y[j],
                length,
                width,
                rear_overhang,
            ):
                hit = True
        x, y, heading, speed, phi = kin[j, 0], kin[j, 1], kin[j, 2], kin[j, 3], kin[j, 4]
        rate = (phi - phi_start) / dt
        driven = np.hypot(x - x_start, y - y_start)  # m, the chord of the step
        steps[j] += 1
        # Progress along the reference, the same for every driver (so a log replays it).
        i, p = follow_row(
            j,
            rx,
            ry,
            rdir,
            piece_start,
            piece_end,
            piece_count,
            index,
            piece,
            x,
            y,
            speed,
            rest_speed,
        )
        new_index[j], new_piece[j] = i, p
        lateral, heading_error, along = error_row(rx[j], ry[j], rh[j], i, x, y, heading)
        track_error = abs(lateral)
        errors[0, j], errors[1, j], errors[2, j] = lateral, heading_error, along
        errors[3, j] = track_error
        # The rate-limit flag from the step's average rate, as a log recomputes it.
        update_row(j, acc, x, y, heading, speed, phi, rate, -1, hit, dt, track_error)
        collided[j] = collided[j] or hit
        success = in_goal(x, y, heading, speed, tolerance) and not collided[j]

        r = -time_penalty * dt * 1.0
        if progress_along_reference:
            s_now = rs[j, i]
            r += w_progress * (s_now - progress[j])
            progress[j] = s_now
            if wrong_way > 0 and abs(speed) >= rest_speed:
                # Against the piece's direction, or on in it past the piece's stop.
                d = rdir[j, i]
                past_stop = remaining_row(rs[j], piece_end[j, p], i, d, along) < 0
                if np.sign(speed) != d or past_stop:
                    r -= wrong_way * driven
            r += piece_bonus * (p - piece[j])  # the progress point's pieces only move on
        else:
            measure = goal_measure_of(x, y, heading, length)
            r += w_progress * (goal_measure[j] - measure)
            goal_measure[j] = measure
        kappa_after = np.tan(phi) / wheelbase
        r -= curvature_change * abs(kappa_after - kappa_before)
        if excess_rate > 0 and not (abs(speed_start) < rest_speed and abs(speed) < rest_speed):
            excess = abs(kappa_after - kappa_before) - rate_limit * driven
            if excess > 0:
                r -= excess_rate * excess
        if rate_steps > 0 and is_moving_step(speed_start, speed, rest_speed) and driven > 0:
            if abs(kappa_after - kappa_before) > rate_limit * driven:
                r -= rate_steps  # a moving step above the limit, as max_curv_rate sees it
        if reference_shaping:
            r -= shaping * track_error * dt
        if success:
            r += goal_bonus
        # Off the path, or (track_error_along) behind or past its progress point (driving the
        # wrong way).
        error = np.hypot(lateral, along) if track_error_along else abs(lateral)
        off_track = error > track_error_limit and not success
        if hit or off_track:
            r -= collision_penalty
        reward[j] = r
        terminated = success or (hit and terminate_on_collision) or off_track
        outcome[0, j] = terminated
        outcome[1, j] = not terminated and steps[j] >= max_episode_steps
        outcome[2, j] = success
        outcome[3, j] = hit
    return True


@kernel
def observe_rows(
    kin: FloatArray,
    scale: FloatArray,
    scene_features: FloatArray,
    mounts: FloatArray,
    directions: FloatArray,
    boxes: FloatArray,
    kerb_y: FloatArray,
    far_y: FloatArray,
    max_range: float,
    rows: IntArray,
    out: NDArray[np.float32],
) -> None:
    """The base observation (see :mod:`park_env.envs.batch`) of scene ``rows[j]`` into
    ``out[j, :12 + S]``.

    ``scale``: ``[length, max_speed, max_steer]``.
    """
    length, max_speed, max_steer = scale[0], scale[1], scale[2]
    nf = scene_features.shape[1]
    readings = np.empty(mounts.shape[0])
    for j in range(rows.shape[0]):
        r = rows[j]
        x, y, heading = kin[r, 0], kin[r, 1], kin[r, 2]
        out[j, 0] = x / length
        out[j, 1] = y / length
        out[j, 2] = np.cos(heading)
        out[j, 3] = np.sin(heading)
        out[j, 4] = kin[r, 3] / max_speed
        out[j, 5] = kin[r, 4] / max_steer
        for f in range(nf):
            out[j, 6 + f] = scene_features[r, f]
        range_row(
            x, y, heading, mounts, directions, boxes[r], kerb_y[r], far_y[r], max_range, readings
        )
        for i in range(readings.shape[0]):
            out[j, 6 + nf + i] = readings[i] / max_range


@kernel
def reference_rows(
    reference: tuple[Any, ...],
    progress: tuple[IntArray, IntArray],
    errors: tuple[FloatArray, FloatArray, FloatArray],
    layout: tuple[FloatArray, float, int, int],
    rows: IntArray,
    out: NDArray[np.float32],
) -> None:
    """The reference observation (see :mod:`park_env.envs.batch`) of scene ``rows[j]`` into
    ``out[j, column : column + 8 + 2K]``.

    Bundles: ``reference``, :meth:`park_env.task.tracking.ReferenceBatch.kernel_arrays`;
    ``progress``, ``(index, piece)``; ``errors``, ``(lateral, heading, along)``; ``layout``,
    ``(scale, preview_spacing, preview_points, column)`` with ``scale`` ``[width,
    max_speed, length, min_radius]``. Preview point k is the first
    reference sample at or after the progress whose arc length reaches ``s + k · spacing``
    (the last sample where none does): never behind the progress, so at a curvature jump (two
    samples at one arc length) it is the new piece's sample, not the end of the piece left.
    """
    _, _, _, curvature, s, direction, piece_start, piece_end, piece_count, speed = reference
    index, piece = progress
    lateral, heading_error, along = errors
    scale, preview_spacing, preview_points, column = layout
    width, max_speed, length, min_radius = scale[0], scale[1], scale[2], scale[3]
    m = s.shape[1]
    for j in range(rows.shape[0]):
        r = rows[j]
        i, p = index[r], piece[r]
        d = direction[r, i]
        end = piece_end[r, p]
        last = p >= piece_count[r] - 1
        next_start = piece_start[r, min(p + 1, piece_count[r] - 1)]
        out[j, column + 0] = lateral[r] / width
        out[j, column + 1] = np.sin(heading_error[r])
        out[j, column + 2] = np.cos(heading_error[r])
        out[j, column + 3] = d * speed[r] / max_speed
        out[j, column + 4] = (s[r, i] - s[r, piece_start[r, p]] + d * along[r]) / length
        out[j, column + 5] = remaining_row(s[r], end, i, d, along[r]) / length
        if last:
            out[j, column + 6] = curvature[r, end] * min_radius
            out[j, column + 7] = 0.0
        else:
            out[j, column + 6] = curvature[r, next_start] * min_radius
            out[j, column + 7] = direction[r, next_start]
        c = i
        for k in range(preview_points):
            target = s[r, i] + preview_spacing * k
            while c < m and s[r, c] < target:
                c += 1
            col = min(c, m - 1)
            out[j, column + 8 + k] = curvature[r, col] * min_radius
            out[j, column + 8 + preview_points + k] = direction[r, col]
