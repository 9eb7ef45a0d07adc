"""Kernels of :mod:`park_env.task.tracking`: progress along the reference, tracking errors and the
expert's control law, one batch row at a time (numba, see :mod:`park_env.core.jit`).

The functions of :mod:`park_env.task.tracking` call these; the definitions (search windows, piece
switching, the control law) are documented there. Reference arrays are the fields of
:class:`park_env.task.tracking.ReferenceBatch` (rows of M samples, P pieces).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from park_env.core.geometry import BoolArray, FloatArray, wrapped
from park_env.core.jit import kernel

IntArray = NDArray[np.int64]

SEARCH_WINDOW = 16  # reference samples (≈ 30 cm) ahead of the progress searched each step


@kernel
def nearest_in_window(
    rx: FloatArray, ry: FloatArray, first: int, last: int, px: float, py: float
) -> tuple[int, float]:
    """The sample of ``first, first + 1, … (capped at last)`` nearest to the point, the first
    of equals, and its squared distance."""
    best, best_d2 = first, np.inf
    for w in range(SEARCH_WINDOW):
        i = min(first + w, last)
        dx, dy = rx[i] - px, ry[i] - py
        d2 = dx * dx + dy * dy
        if d2 < best_d2:
            best, best_d2 = i, d2
    return best, best_d2


@kernel
def nearest_rows(
    x: FloatArray,
    y: FloatArray,
    piece_end: IntArray,
    index: IntArray,
    piece: IntArray,
    xy: FloatArray,
    out: IntArray,
) -> None:
    """:func:`park_env.task.tracking.nearest_ahead` of every row."""
    for j in range(index.shape[0]):
        end = piece_end[j, piece[j]]
        out[j], _ = nearest_in_window(x[j], y[j], index[j], end, xy[j, 0], xy[j, 1])


@kernel
def follow_row(
    j: int,
    x: FloatArray,
    y: FloatArray,
    direction: FloatArray,
    piece_start: IntArray,
    piece_end: IntArray,
    piece_count: IntArray,
    index: IntArray,
    piece: IntArray,
    px: float,
    py: float,
    speed: float,
    rest_speed: float,
) -> tuple[int, int]:
    """:func:`park_env.task.tracking.follow_progress` of row ``j``: its new (index, piece)."""
    p = piece[j]
    last = piece_count[j] - 1
    following = min(p + 1, last)
    end = piece_end[j, p]
    here, d_here = nearest_in_window(x[j], y[j], index[j], end, px, py)
    there, d_there = nearest_in_window(
        x[j], y[j], piece_start[j, following], piece_end[j, following], px, py
    )
    moving = 0.0 if abs(speed) < rest_speed else np.sign(speed)
    if p < last and moving == direction[j, there] and (here >= end or d_there < d_here):
        return there, following
    return here, p


@kernel
def follow_rows(
    x: FloatArray,
    y: FloatArray,
    direction: FloatArray,
    piece_start: IntArray,
    piece_end: IntArray,
    piece_count: IntArray,
    index: IntArray,
    piece: IntArray,
    xy: FloatArray,
    speed: FloatArray,
    rest_speed: float,
    new_index: IntArray,
    new_piece: IntArray,
) -> None:
    """:func:`follow_row` of every row."""
    for j in range(index.shape[0]):
        new_index[j], new_piece[j] = follow_row(
            j,
            x,
            y,
            direction,
            piece_start,
            piece_end,
            piece_count,
            index,
            piece,
            xy[j, 0],
            xy[j, 1],
            speed[j],
            rest_speed,
        )


@kernel
def remaining_row(s: FloatArray, end: int, i: int, direction: float, along: float) -> float:
    """m of the current piece left to its stop (sample ``end`` of the row's arc lengths ``s``)
    from a pose at progress sample ``i`` with along-path error ``along``; negative past it."""
    return s[end] - s[i] - direction * along


@kernel
def error_row(
    x: FloatArray,
    y: FloatArray,
    heading: FloatArray,
    i: int,
    px: float,
    py: float,
    ph: float,
) -> tuple[float, float, float]:
    """(lateral, heading, along) errors of one pose to reference sample ``i`` of its row; a NaN
    heading ``ph`` gives heading error 0."""
    rh = heading[i]
    dx, dy = px - x[i], py - y[i]
    c, s = np.cos(rh), np.sin(rh)
    head = 0.0 if np.isnan(ph) else wrapped(ph - rh)
    return -dx * s + dy * c, head, dx * c + dy * s


@kernel
def error_rows(
    x: FloatArray,
    y: FloatArray,
    heading: FloatArray,
    index: IntArray,
    xy: FloatArray,
    pose_heading: FloatArray,
    lateral: FloatArray,
    heading_error: FloatArray,
    along: FloatArray,
) -> None:
    """:func:`park_env.task.tracking.errors_at` of every row; an empty ``pose_heading``: none."""
    for j in range(index.shape[0]):
        ph = np.nan if pose_heading.shape[0] == 0 else pose_heading[j]
        lateral[j], heading_error[j], along[j] = error_row(
            x[j], y[j], heading[j], index[j], xy[j, 0], xy[j, 1], ph
        )


@kernel
def track_rows(
    state: FloatArray,
    ref: tuple[Any, ...],
    tracker: tuple[IntArray, IntArray, BoolArray],
    model: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    gains: FloatArray,
    out: tuple[FloatArray, FloatArray, IntArray, IntArray, BoolArray, FloatArray],
) -> None:
    """:func:`park_env.task.tracking.track` of every row.

    Bundles (tuples, in this order): ``ref``, the reference arrays
    (:meth:`park_env.task.tracking.ReferenceBatch.kernel_arrays`); ``tracker``, the progress
    ``(index, piece, done)``; ``model``, the controller's ``(wheelbase, max_steer,
    max_steer_rate, max_accel)`` (arrays of one entry apply to all rows); ``gains``, the
    :class:`~park_env.task.tracking.TrackerParams` fields in order; ``out`` (written), the
    ``(speed_command, rate_command, new_index, new_piece, new_done, errors)``, ``errors``
    (N, 3) receiving (lateral, heading, along)."""
    x, y, heading, curvature, s, direction, piece_start, piece_end, piece_count, plan_speed = ref
    index, piece, done = tracker
    wheelbase, max_steer, max_steer_rate, max_accel = model
    speed_command, rate_command, new_index, new_piece, new_done, errors = out
    omega_wheelbases, damping, steer_gain, brake_fraction = gains[0], gains[1], gains[2], gains[3]
    creep_fraction, arrive_tolerance, rest_speed, steer_tolerance = (
        gains[4],
        gains[5],
        gains[6],
        gains[7],
    )
    nw, ns, nr, na = (
        wheelbase.shape[0],
        max_steer.shape[0],
        max_steer_rate.shape[0],
        (max_accel.shape[0]),
    )
    for j in range(state.shape[0]):
        l_m, phi_max = wheelbase[j % nw], max_steer[j % ns]
        rate_max, accel = max_steer_rate[j % nr], max_accel[j % na]
        p = piece[j]
        end = piece_end[j, p]
        i, _ = nearest_in_window(x[j], y[j], index[j], end, state[j, 0], state[j, 1])
        lateral, heading_error, along = error_row(
            x[j], y[j], heading[j], i, state[j, 0], state[j, 1], state[j, 2]
        )
        errors[j, 0], errors[j, 1], errors[j, 2] = lateral, heading_error, along
        d = direction[j, i]
        kappa_ref = curvature[j, i]
        speed, phi = state[j, 3], state[j, 4]

        # Progress along the piece: remaining distance to its end, corrected by the along error.
        remaining = remaining_row(s[j], end, i, d, along)
        arrived = i >= end and remaining <= arrive_tolerance
        at_rest = abs(speed) < rest_speed
        last_piece = p >= piece_count[j] - 1

        # Steering: feedback law while driving; at a piece end, steer to the next piece's start.
        omega = omega_wheelbases / l_m
        kappa = (
            kappa_ref - omega * omega * lateral - 2 * damping * omega * d * np.sin(heading_error)
        )
        following = min(p + 1, piece_count[j] - 1)
        next_start = piece_start[j, following]
        kappa_next = curvature[j, next_start]
        if arrived:
            kappa = kappa_ref if last_piece else kappa_next
        phi_target = min(max(np.arctan(kappa * l_m), -phi_max), phi_max)
        # At a piece end, hold the steering until the vehicle is at rest.
        if arrived and not at_rest:
            phi_target = phi
        # Feed-forward: the reference curvature's rate of change at the current speed.
        ahead = min(i + 1, end)
        ds = max(s[j, ahead] - s[j, i], 1e-9)
        dkappa_ds = (curvature[j, ahead] - kappa_ref) / ds
        kl = kappa_ref * l_m
        dphi_dkappa = l_m / (1 + kl * kl)
        feed_forward = 0.0 if arrived else dphi_dkappa * dkappa_ds * abs(speed)
        rate = min(max(steer_gain * (phi_target - phi) + feed_forward, -rate_max), rate_max)

        # Speed: the plan's speed, braking to stop at the piece end.
        brake = brake_fraction * accel
        v_stop = np.sqrt(2 * brake * max(remaining, 0.0))
        v_profile = max(min(plan_speed[j], v_stop), creep_fraction * plan_speed[j])
        command = 0.0 if arrived else d * v_profile

        # Switch to the next piece once at rest at the end with the steering matched.
        steer_ready = abs(phi - np.arctan(kappa_next * l_m)) <= steer_tolerance
        if arrived and at_rest and not last_piece and steer_ready:
            new_piece[j], new_index[j] = p + 1, next_start
        else:
            new_piece[j], new_index[j] = p, i
        finished = done[j] or (arrived and at_rest and last_piece)
        new_done[j] = finished
        speed_command[j] = 0.0 if finished else command
        rate_command[j] = 0.0 if finished else rate


@kernel
def piece_cuts(s: FloatArray, direction: FloatArray, curvature: FloatArray, out: IntArray) -> int:
    """Write into ``out`` the samples ``i`` where a piece ends before sample ``i + 1`` (the two
    at one place, with a change of direction or a curvature jump); returns how many."""
    n = 0
    for i in range(s.shape[0] - 1):
        if s[i + 1] - s[i] <= 0 and (
            direction[i + 1] - direction[i] != 0 or abs(curvature[i + 1] - curvature[i]) > 1e-9
        ):
            out[n] = i
            n += 1
    return n


@kernel
def fill_row(row: FloatArray, values: FloatArray) -> None:
    """``row[:k] = values`` and the rest of ``row`` padded with the last value (k = len)."""
    k = values.shape[0]
    row[:k] = values
    row[k:] = values[k - 1]


@kernel
def fill_stored_row(
    columns: tuple[FloatArray, ...],
    piece_start: IntArray,
    piece_end: IntArray,
    i: int,
    words: FloatArray,
    at: int,
    samples: int,
    bounds: IntArray,
    first: int,
    count: int,
) -> None:
    """Row ``i`` of a reference batch (``columns``: its path fields, then its piece bounds)
    from a path stored column after column in ``words`` (``samples`` values per field from
    ``at``) with its pieces in rows ``first`` … ``first + count − 1`` of ``bounds``, padded as
    :func:`fill_row` pads (repeating the last sample and the last piece)."""
    for f in range(len(columns)):
        fill_row(columns[f][i], words[at + f * samples : at + (f + 1) * samples])
    last = first + count - 1
    for p in range(piece_start.shape[1]):
        b = min(first + p, last)
        piece_start[i, p] = bounds[b, 0]
        piece_end[i, p] = bounds[b, 1]
