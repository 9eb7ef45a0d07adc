"""Direct plans from a pose near the goal: one S-curve onto the goal's centre line, one straight.

:func:`plan_direct` is the short manoeuvre a closed-loop driver uses where it stands inside or
beside the slot, off its plan: an S-curve of CC turns (clothoid, arc, clothoid, as in
:mod:`park_env.core.multi_move`) from the start pose to the goal's centre line y = 0 at heading
0, driven forward or in reverse, then a straight along that line to the goal, in either
direction (a second move when it changes direction). Where the start already lies on the centre
line within ``line_tolerance`` (lateral m, heading rad), the plan is the straight alone, from
the start's projection on the line; the tracker absorbs the offset, which is below the success
tolerance.

The shortest candidate whose path passes the exact check (``Scene.collides`` on every sample,
grown by a small clearance margin in the search, |κ| ≤ 1/Rmin, the rate bound) is returned as a
:class:`~park_env.core.multi_move.MultiMovePlan`; a scene where none is free gives
``feasible = False`` and a reason. Planned at ``speed`` (default v_thr, the shortest clothoids).
"""

from __future__ import annotations

import math
import time

from park_env.core.multi_move import (
    SEARCH_STAGES,
    MultiMovePlan,
    TurnLimits,
    _Checker,
    line_move,
    make_move,
    rate_ratios,
    search_margin,
)
from park_env.core.path import PathSamples, arc, concatenate, straight
from park_env.core.scene import Scene, infeasibility_reason
from park_env.core.scene import path_problem as exact_problem

# Mid headings of the S-curve (rad, both signs): fine near 0, where a small lateral offset is
# removed, coarse up to the headings of a manoeuvre stopped half way into the slot.
DIRECT_HEADINGS = (0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8)
LINE_TOLERANCE = (0.01, math.radians(0.5))  # m, rad: on the centre line, a straight suffices
MAX_DIRECT_LENGTHS = 3.0  # × vehicle length: the longest direct plan tried
RATE_TOLERANCE = 1e-9
ARC_SHARES = (1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3)  # × κmax: the stop-and-steer arcs tried


def _candidates(scene: Scene, limits: TurnLimits) -> list[PathSamples]:
    """Every S-curve + straight (or straight alone) from the start pose, shortest first."""
    x0, y0, h0 = scene.start_pose
    line_lat, line_head = LINE_TOLERANCE
    out: list[tuple[float, PathSamples]] = []
    if abs(y0) <= line_lat and abs(h0) <= line_head:
        if abs(x0) > 1e-9:
            out.append((abs(x0), straight(x0, 0.0, 0.0, abs(x0), 1 if x0 < 0 else -1)))
        return [p for _, p in out]
    cap = MAX_DIRECT_LENGTHS * scene.vehicle.length
    for direction in (1, -1):
        mids = [h0, *(m * sign for m in DIRECT_HEADINGS for sign in (1, -1))]
        for mid in mids:
            found = line_move(scene.start_pose, direction, mid, 0.0, limits)
            if found is None:
                continue
            length, pieces = found
            move = make_move(scene.start_pose, pieces, direction)
            x1 = move.end[0]
            total = length + abs(x1)
            if total > cap:
                continue
            parts = [move.path]
            if abs(x1) > 1e-9:
                parts.append(straight(x1, 0.0, 0.0, abs(x1), 1 if x1 < 0 else -1))
            out.append((total, concatenate(*parts) if len(parts) > 1 else parts[0]))
    out.sort(key=lambda c: c[0])
    return [p for _, p in out] + _arc_candidates(scene, cap)


def _arc_candidates(scene: Scene, cap: float) -> list[PathSamples]:
    """Stop-and-steer completions, shortest first: a straight along the start heading (either
    way), an arc
    of constant curvature (steered at rest) that turns the heading to 0 exactly on the centre
    line, a straight along it to the goal; the two-arc manoeuvre's last arc, re-solved."""
    x0, y0, h0 = scene.start_pose
    if abs(h0) < 1e-6:
        return []
    out: list[tuple[float, PathSamples]] = []
    k_max = scene.vehicle.max_curvature
    for direction in (1, -1):
        sign = -math.copysign(1.0, h0) * direction  # dθ/ds = direction · κ turns h0 to 0
        for share in ARC_SHARES:
            kappa = sign * share * k_max
            length = abs(h0) / (share * k_max)
            dy_arc = (math.cos(h0) - 1.0) / kappa  # the arc's lateral travel, h0 to 0
            # The straight before it, forward or in reverse, puts the arc's end on y = 0.
            signed_run = -(y0 + dy_arc) / math.sin(h0)
            run, run_direction = abs(signed_run), 1 if signed_run >= 0 else -1
            a = straight(x0, y0, h0, run, run_direction) if run > 1e-9 else None
            sx = x0 + signed_run * math.cos(h0)
            sy = y0 + signed_run * math.sin(h0)
            turn = arc(sx, sy, h0, kappa, length, direction)
            x1 = float(turn.x[-1])
            total = run + length + abs(x1)
            if total > cap:
                continue
            parts = [p for p in (a, turn) if p is not None]
            if abs(x1) > 1e-9:
                parts.append(straight(x1, 0.0, 0.0, abs(x1), 1 if x1 < 0 else -1))
            out.append((total, concatenate(*parts)))
    out.sort(key=lambda c: c[0])
    return [p for _, p in out]


def _snap_end(path: PathSamples) -> PathSamples:
    """The path with its last sample exactly at the goal pose (removing round-off)."""
    x, y, h = path.x.copy(), path.y.copy(), path.heading.copy()
    x[-1], y[-1], h[-1] = 0.0, 0.0, 0.0
    return PathSamples(x, y, h, path.curvature, path.s, path.direction)


def plan_direct(scene: Scene, speed: float | None = None) -> MultiMovePlan:
    """The shortest free S-curve and straight from ``scene.start_pose`` to the goal (module
    docstring); ``speed`` (m/s, default the vehicle's ``min_speed``) sets the clothoids'
    sharpness. ``feasible = False`` with a reason where no candidate passes the exact check."""
    t0 = time.perf_counter()
    v = scene.vehicle
    speed = v.min_speed if speed is None else float(speed)
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"speed must be a finite number > 0 m/s, got {speed!r}")

    def result(feasible: bool, reason: str, **kw: object) -> MultiMovePlan:
        timings = {"total": time.perf_counter() - t0}
        return MultiMovePlan(scene, feasible, reason, timings=timings, **kw)  # type: ignore[arg-type]

    early = infeasibility_reason(scene)
    if early is not None:
        return result(False, early)
    checker = _Checker(scene, search_margin(scene, SEARCH_STAGES[0].clearance_share))
    limits = TurnLimits.at_speed(v, speed)
    candidates = _candidates(scene, limits)
    for path in candidates:
        path = _snap_end(path)
        if not checker.free(path) or exact_problem(scene, path) is not None:
            continue
        ratio = float(rate_ratios(path, v, speed).max(initial=0.0))
        if ratio > 1 + RATE_TOLERANCE:
            continue
        moves = 1 + len(path.direction_changes())
        return result(
            True,
            f"direct: {moves} move(s) at {speed:.3f} m/s",
            path=path,
            moves=moves,
            speed=speed,
            max_rate_ratio=ratio,
        )
    return result(False, f"no direct S-curve and straight is free ({len(candidates)} tried)")
