"""Multi-move parallel parking from any start pose, with continuous curvature in every move.

:func:`plan_multi_move` plans forward and reverse moves from the scene's start pose to the goal
pose. Every move is built from CC turns (clothoid 0 → ±κ, arc, clothoid ±κ → 0, with
|κ| ≤ 1/Rmin and sharpness σ = 0.9 φ̇max / (l v) at the planned speed v) and straights, so the
curvature is continuous along a move, zero at every stop, and the steering rate the path needs,
v · l · |dκ/ds| / (1 + (lκ)²), stays within 0.9 φ̇max.

The design, in three parts (see docs/planner.md, "Multi-move plans and any start pose"):

1. **Leaving the slot** from the goal pose: a beam search over alternating forward and reverse
   moves, each the longest collision-free CC turn towards +κmax, +κmax/2 or 0 that raises the
   heading (bisection on its length), keeping per depth the nodes best in (heading, y); after
   every reverse move a one-move exit is tried, a forward S-curve (CC turn to a mid heading,
   straight, CC turn back to heading 0) that ends on the driving line. Parking drives the
   sequence backwards.
2. **Reaching the driving line** from the start pose the same way (S-curves forward or reverse,
   shuffles of either turning sense when none is free); a start on the line, heading 0, is
   already there.
3. **Joining** the two along the driving line with a straight. The plan with the fewest moves
   (then the shortest) is verified by the exact check: ``Scene.collides`` on every sample
   (≤ 2 cm apart), |κ| ≤ 1/Rmin, the rate bound, exact start and goal poses.

The search runs in up to four stages (:data:`SEARCH_STAGES`), each only where the one before
found no plan: CC moves alone with a clearance margin of 1 % of the width; then shuffles that may
also **steer at their stops** (an arc at ±κmax from stop to stop: the vehicle stops, steers at a
standstill, drives the arc, stops and steers back through zero before it changes gear), which turn
the heading two to six times as far as a CC turn of the same short length; then those shuffles
with a margin of 0.7 % of the width, a wider beam and longer sequences; last, where the beam's
shuffles stall wedged in the slot, a best-first *climbing* search (:func:`climb`) over arcs
steered at their stops that may also lower the heading, so that loops driven forward at a higher
heading than in reverse gain the lateral room the heading needs to grow. The margin keeps the
search's footprints that far (less where the start or goal pose is closer than that to an
obstacle) from the obstacles, and a shuffle steered at its stops stays free for one control
step's roll past its end (:data:`STOP_OVERRUN_TIME`); the returned path is judged by the exact
check alone. Curvature is zero at every direction change in every stage; a plan of the later
stages has curvature jumps at stops within a move (:attr:`MultiMovePlan.continuous` is false,
:attr:`MultiMovePlan.stop_steers` counts them). A scene with no plan gives ``feasible = False``
and a reason.
"""

from __future__ import annotations

import functools
import heapq
import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from park_env.core.clothoid import CurvaturePiece, clothoid_to, sampled
from park_env.core.delta import rate_needs
from park_env.core.path import (
    CURVATURE_JUMP,
    MAX_SAMPLE_SPACING,
    PATH_FIELDS,
    SAMPLE_SPACING,
    PathSamples,
    concatenate,
    straight,
)
from park_env.core.scene import CURVATURE_TOLERANCE, Scene, infeasibility_reason
from park_env.core.scene import path_problem as exact_problem
from park_env.core.vehicle import VehicleParams, require_positive

Pose = tuple[float, float, float]

SHARPNESS_SHARE = 0.9  # σ = 0.9 φ̇max / (l v): the rate bound holds with 10 % to spare
RATE_TOLERANCE = 1e-9  # round-off allowed in max_rate_ratio ≤ 1
HEADING_CAP = 1.3  # rad: no shuffle ends with |heading| above this
BISECTION_STEPS = 10  # for the longest collision-free shuffle
MAX_LEAVE_MOVES = 16  # moves of one leaving sequence (shuffles and the exit)
SHUFFLE_PEAKS = (1.0, 0.5, 0.0)  # × κmax, sign 1: raises the heading in the search's sense
SHUFFLE_LENGTHS = 1.0  # × vehicle length: the longest shuffle
BEAM_WIDTH = 4  # nodes kept per depth
# Weight of y / W against heading in the beam's score: the one-move exit needs about
# heading + 0.7 y / W above a threshold (measured for every preset at 1.15 L).
EXIT_Y_WEIGHT = 0.7
# Mid headings of the S-curves to the driving line (rad, by magnitude).
LINE_HEADINGS = (0.15, 0.25, 0.35, 0.45, 0.55, 0.7, 0.85, 1.0, 1.15, 1.3)
MAX_MOVE_LENGTHS = 50.0  # × vehicle length: the longest move the search builds
MAX_PATH_SAMPLES = 250_000  # bound on the returned path (≈ 4.7 km at SAMPLE_SPACING)
# s: a shuffle steered at its stops ends millimetres from a parked car; it stays free for the
# distance rolled in one 10 Hz control step at the planned speed, so that a tracker that stops a
# step late does not touch (without it the expert hit the car behind in 2 of 50 narrow scenes).
STOP_OVERRUN_TIME = 0.1


@dataclass(frozen=True)
class SearchStage:
    """One pass of the search: its footprint margin (× width), whether shuffles may steer at
    their stops, the nodes kept per depth and the moves of one leaving sequence."""

    clearance_share: float
    steer_at_stops: bool
    beam_width: int = BEAM_WIDTH
    max_moves: int = MAX_LEAVE_MOVES
    # > 0: instead of the beam, a best-first search over arcs steered at their stops that may
    # also lower the heading to gain room (:func:`climb`), expanding at most this many poses.
    climb_expansions: int = 0


# The climbing search (last stage): poses within CLIMB_GRID × L and CLIMB_HEADING_GRID rad count
# as one; arcs are checked CLIMB_STEP × L apart to find their longest free length; each move
# costs CLIMB_MOVE_COST in the score, so that of two ways to the same progress the one with fewer
# moves comes first.
CLIMB_GRID = 0.0045  # × vehicle length
CLIMB_HEADING_GRID = 0.02
CLIMB_STEP = 0.001  # × vehicle length
CLIMB_MOVE_COST = 0.005
CLIMB_MAX_MOVES = 40  # moves of one climbing sequence before its exit
CLIMB_PEAKS = (1.0, -1.0, 0.0)  # × κmax, sign 1 raises the heading in the search's sense
CLIMB_LENGTHS = (1.0, 0.5)  # × the longest free length of an arc: the lengths tried
CLIMB_REACH = 0.5  # × vehicle length: the longest arc of the climbing search
CLIMB_EXIT_SLACK = 0.02  # exits are tried at poses within this of the best score so far

SEARCH_STAGES = (
    SearchStage(0.01, False),
    SearchStage(0.01, True),
    # Slots near 1.15 L: millimetres and more, shorter shuffles decide (docs/planner.md).
    SearchStage(0.007, True, beam_width=8, max_moves=24),
    # Where the shuffles stall (wedged between the kerb or the car behind and the car ahead):
    # climb out with moves that also lower the heading to gain lateral room.
    SearchStage(0.007, True, climb_expansions=2000),
)


@dataclass(frozen=True)
class TurnLimits:
    """What a CC turn may use: peak curvature κmax (m⁻¹) and sharpness σ (m⁻²)."""

    max_curvature: float
    sharpness: float

    @staticmethod
    def at_speed(vehicle: VehicleParams, speed: float) -> TurnLimits:
        sharpness = SHARPNESS_SHARE * vehicle.max_steer_rate / (vehicle.wheelbase * speed)
        return TurnLimits(vehicle.max_curvature, sharpness)


@dataclass(frozen=True)
class Move:
    """One CC-curvature piece of driving in a constant direction, sampled."""

    direction: int
    path: PathSamples

    @property
    def end(self) -> Pose:
        p = self.path
        return float(p.x[-1]), float(p.y[-1]), float(p.heading[-1])

    @property
    def length(self) -> float:
        return self.path.length

    def backwards(self) -> PathSamples:
        """The same path driven the other way (the same steering retraces it)."""
        p = self.path
        return PathSamples(
            p.x[::-1].copy(),
            p.y[::-1].copy(),
            p.heading[::-1].copy(),
            p.curvature[::-1].copy(),
            p.s[-1] - p.s[::-1],
            -p.direction[::-1],
        )


@dataclass(frozen=True)
class MultiMovePlan:
    """The result of :func:`plan_multi_move`. Lengths in m, speed in m/s.

    ``moves``: constant-direction pieces driven (the approach included); ``max_rate_ratio``:
    the largest v · l · |dκ/ds| / ((1 + (lκ)²) φ̇max) over moving samples at ``speed``;
    ``stop_steers``: stops where the vehicle steers at a standstill (curvature jumps).
    """

    scene: Scene
    feasible: bool
    reason: str
    path: PathSamples | None = None
    moves: int = 0
    speed: float | None = None
    max_rate_ratio: float | None = None
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def stop_steers(self) -> int:
        return 0 if self.path is None else len(self.path.curvature_jumps())

    @property
    def continuous(self) -> bool:
        """Feasible, with curvature continuous along every move (no steering at a stop)."""
        return self.feasible and self.stop_steers == 0

    @property
    def stop_points(self) -> list[tuple[float, float]]:
        """Where the vehicle stops to change direction (before the goal)."""
        if self.path is None:
            return []
        p = self.path
        return [(float(p.x[i]), float(p.y[i])) for i in p.direction_changes()]


class _Checker:
    """Footprint test of the search: the exact check with the footprint grown by ``margin``."""

    def __init__(self, scene: Scene, margin: float) -> None:
        self.scene, self.margin = scene, margin

    def free(self, path: PathSamples) -> bool:
        return not self.scene.path_collides(path.poses, self.margin)


def search_margin(scene: Scene, share: float) -> float:
    """The search's clearance margin: ``share`` × width, at most half the clearance of the
    start and goal poses (so that neither counts as blocked)."""
    ends = np.array([scene.start_pose, scene.goal_pose])
    return float(min(share * scene.vehicle.width, 0.5 * scene.clearance(ends).min()))


# -- primitives -----------------------------------------------------------------------------------
def cc_turn(change: float, direction: int, limits: TurnLimits) -> list[CurvaturePiece]:
    """The CC turn that changes the heading by ``change`` (rad, signed) driven in
    ``direction``: clothoid up, arc at κmax (when the change allows one), clothoid down."""
    magnitude = abs(change)
    if magnitude == 0:
        return []
    sign = math.copysign(1.0, change) * direction
    k_max, sigma = limits.max_curvature, limits.sharpness
    full = k_max**2 / sigma  # heading change of the two clothoids up to κmax and back
    peak = k_max if magnitude >= full else math.sqrt(magnitude * sigma)
    pieces = [clothoid_to(0.0, sign * peak, sigma)]
    if magnitude > full:
        pieces.append(CurvaturePiece(sign * peak, 0.0, (magnitude - full) / k_max))
    pieces.append(clothoid_to(sign * peak, 0.0, sigma))
    return pieces


def cc_by_length(length: float, peak: float, sharpness: float) -> list[CurvaturePiece]:
    """The CC turn of ``length`` metres towards steering curvature ``peak`` (signed; 0: a
    straight): up to ``peak``, hold, back to 0; a short one peaks at σ · length / 2."""
    if peak == 0:
        return [CurvaturePiece(0.0, 0.0, length)]
    ramp = abs(peak) / sharpness
    if length >= 2 * ramp:
        return [
            clothoid_to(0.0, peak, sharpness),
            CurvaturePiece(peak, 0.0, length - 2 * ramp),
            clothoid_to(peak, 0.0, sharpness),
        ]
    top = math.copysign(sharpness * length / 2, peak)
    return [clothoid_to(0.0, top, sharpness), clothoid_to(top, 0.0, sharpness)]


def length_for_turn(change: float, peak: float, sharpness: float) -> float:
    """The length of :func:`cc_by_length` that turns the heading by ``change`` (≥ 0, rad)."""
    ramp = abs(peak) / sharpness
    if change <= abs(peak) * ramp:
        return 2 * math.sqrt(change / sharpness)
    return change / abs(peak) + ramp


def make_move(pose: Pose, pieces: Sequence[CurvaturePiece], direction: int) -> Move:
    """The move of ``pieces``; one that starts or ends steered gains a zero-curvature sample
    at that stop (steering at a standstill), so that every direction change is at κ = 0."""
    path = sampled(pose, pieces, direction)
    cols = [getattr(path, f) for f in PATH_FIELDS]
    k = PATH_FIELDS.index("curvature")
    if abs(path.curvature[0]) > CURVATURE_JUMP:
        cols = [np.concatenate([c[:1], c]) for c in cols]
        cols[k][0] = 0.0
    if abs(path.curvature[-1]) > CURVATURE_JUMP:
        cols = [np.concatenate([c, c[-1:]]) for c in cols]
        cols[k][-1] = 0.0
    return Move(direction, PathSamples(*cols))


def arc_by_length(length: float, peak: float) -> list[CurvaturePiece]:
    """An arc of ``length`` metres at steering curvature ``peak``, steered at its stops."""
    return [CurvaturePiece(peak, 0.0, length)]


@functools.lru_cache(maxsize=4096)
def _turn_offset(heading: float, change: float, direction: int, limits: TurnLimits) -> Pose:
    """Displacement (dx, dy) and length of the CC turn ``change`` from ``heading``."""
    pieces = cc_turn(change, direction, limits)
    end = sampled((0.0, 0.0, heading), pieces, direction)
    return float(end.x[-1]), float(end.y[-1]), sum(p.length for p in pieces)


def line_move(
    pose: Pose, direction: int, mid_heading: float, target_y: float, limits: TurnLimits
) -> tuple[float, list[CurvaturePiece]] | None:
    """The S-curve from ``pose`` to the line y = ``target_y`` at heading 0, driven in
    ``direction``: CC turn to ``mid_heading``, straight, CC turn to 0. Returns its length and
    pieces, or None where the straight would be negative."""
    _, y0, h0 = pose
    if abs(math.sin(mid_heading)) < 1e-6:
        return None
    _, dy1, len1 = _turn_offset(h0, mid_heading - h0, direction, limits)
    _, dy2, len2 = _turn_offset(mid_heading, -mid_heading, direction, limits)
    run = (target_y - y0 - dy1 - dy2) / (direction * math.sin(mid_heading))
    if run < 0:
        return None
    pieces = cc_turn(mid_heading - h0, direction, limits)
    if run > 0:
        pieces.append(CurvaturePiece(0.0, 0.0, run))
    pieces += cc_turn(-mid_heading, direction, limits)
    return len1 + run + len2, pieces


def best_line_move(
    pose: Pose,
    directions: Sequence[int],
    mid_headings: Sequence[float],
    target_y: float,
    limits: TurnLimits,
    checker: _Checker,
    max_length: float,
) -> Move | None:
    """The shortest collision-free S-curve from ``pose`` to the driving line, or None."""
    candidates = []
    for d in directions:
        for h in mid_headings:
            found = line_move(pose, d, h, target_y, limits)
            if found is not None and found[0] <= max_length:
                turn = len(cc_turn(h - pose[2], d, limits))
                candidates.append((found[0], d, found[1], turn))
    return shortest_free_move(pose, candidates, checker)


def shortest_free_move(
    pose: Pose, candidates: list[tuple[float, int, list[CurvaturePiece], int]], checker: _Checker
) -> Move | None:
    """The shortest collision-free move of ``candidates`` (length, direction, pieces, number
    of pieces of the first turn) from ``pose``, or None."""
    for _, d, pieces, turn in sorted(candidates, key=lambda c: c[0]):
        # Most candidates hit the car ahead in their first turn: check that part alone first.
        if not checker.free(sampled(pose, pieces[:turn], d)):
            continue
        move = make_move(pose, pieces, d)
        if checker.free(move.path):
            return move
    return None


def longest_free(
    pose: Pose,
    direction: int,
    build: Callable[[float], list[CurvaturePiece]],
    checker: _Checker,
    cap: float,
    overrun: float = 0.0,
) -> Move | None:
    """The longest collision-free move ``build(length)`` (length ≤ ``cap`` m) from ``pose``,
    by bisection on the length, that would also be free driven ``overrun`` metres further;
    None when it would be shorter than a sample step."""

    def attempt(length: float) -> Move | None:
        if overrun > 0 and not checker.free(
            make_move(pose, build(length + overrun), direction).path
        ):
            return None
        move = make_move(pose, build(length), direction)
        return move if checker.free(move.path) else None

    best = attempt(cap)
    lo, hi = 0.0, cap
    if best is None:
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            move = attempt(mid)
            if move is None:
                hi = mid
            else:
                lo, best = mid, move
    return best if best is not None and best.length > SAMPLE_SPACING else None


def shuffle_builders(
    direction: int, sense: int, limits: TurnLimits, steer_at_stops: bool = False
) -> list[Callable[[float], list[CurvaturePiece]]]:
    """The shuffle families in ``direction``: CC turns towards SHUFFLE_PEAKS × κmax, signed so
    that 1 raises ``sense`` · heading (0: a straight), and with ``steer_at_stops`` first the arc
    at that κmax steered at its stops."""
    k_max, sigma = limits.max_curvature, limits.sharpness
    out: list[Callable[[float], list[CurvaturePiece]]] = []
    if steer_at_stops:
        out.append(functools.partial(arc_by_length, peak=sense * direction * k_max))
    for share in SHUFFLE_PEAKS:
        peak = share * sense * direction * k_max
        out.append(functools.partial(cc_by_length, peak=peak, sharpness=sigma))
    return out


@dataclass(frozen=True)
class _Node:
    pose: Pose
    moves: tuple[Move, ...]

    @property
    def direction(self) -> int:
        return self.moves[-1].direction if self.moves else 0


def select_beam(nodes: list[_Node], sense: int, width: float, size: int) -> list[_Node]:
    """The beam of the next depth: the nodes not dominated in (sense · heading, y), spread over
    heading, then the best others by sense · heading + EXIT_Y_WEIGHT · y / width, at most
    ``size`` in all and no two within a millimetre and a milliradian of each other."""

    def score(n: _Node) -> float:
        return sense * n.pose[2] + EXIT_Y_WEIGHT * n.pose[1] / width

    keyed = sorted(nodes, key=lambda n: (-sense * n.pose[2], -n.pose[1]))
    front: list[_Node] = []
    best_y = -math.inf
    for n in keyed:
        if n.pose[1] > best_y + 1e-6:
            front.append(n)
            best_y = n.pose[1]
    if len(front) > size // 2:
        picks = np.unique(np.linspace(0, len(front) - 1, size // 2).round().astype(int))
        front = [front[i] for i in picks]
    chosen: list[_Node] = []
    for n in [*front, *sorted(nodes, key=score, reverse=True)]:
        if len(chosen) == size:
            break
        if all(
            abs(n.pose[0] - c.pose[0]) + abs(n.pose[1] - c.pose[1]) > 1e-3
            or abs(n.pose[2] - c.pose[2]) > 1e-3
            for c in chosen
        ):
            chosen.append(n)
    return chosen


@dataclass(frozen=True)
class _Search:
    """What one stage of the search builds with: turn limits, footprint test, longest move."""

    limits: TurnLimits
    checker: _Checker
    max_length: float
    stage: SearchStage
    speed: float

    @property
    def overrun(self) -> float:
        """How far a shuffle must stay free past its stop (m): none for CC moves, one control
        step's roll at the planned speed for shuffles steered at their stops."""
        return STOP_OVERRUN_TIME * self.speed if self.stage.steer_at_stops else 0.0


def leave(
    pose: Pose,
    sense: int,
    line: tuple[Sequence[int], Sequence[float]],
    target_y: float,
    search: _Search,
) -> list[Move] | None:
    """The fewest moves from ``pose`` to the driving line at heading 0: a beam search over
    alternating forward and reverse moves (each the longest free move of a
    :func:`shuffle_builders` family, signed so that it raises ``sense`` · heading), keeping the
    nodes with the best (heading, y), until an S-curve of ``line`` = (directions, mid headings)
    is free."""
    if search.stage.climb_expansions > 0:
        return climb(pose, sense, line, target_y, search)
    exit_directions, headings = line
    limits, checker = search.limits, search.checker
    cap = SHUFFLE_LENGTHS * checker.scene.vehicle.length
    builders = {d: shuffle_builders(d, sense, limits, search.stage.steer_at_stops) for d in (1, -1)}
    beam = [_Node(pose, ())]
    for _ in range(search.stage.max_moves):
        for node in beam:
            dirs = [d for d in exit_directions if d != node.direction or not node.moves]
            exit_move = best_line_move(
                node.pose, dirs, headings, target_y, limits, checker, search.max_length
            )
            if exit_move is not None:
                return [*node.moves, exit_move]
        children = []
        for node in beam:
            for d in (1, -1) if not node.moves else (-node.direction,):
                for build in builders[d]:
                    move = longest_free(node.pose, d, build, checker, cap, search.overrun)
                    if move is not None and abs(move.end[2]) <= HEADING_CAP:
                        children.append(_Node(move.end, (*node.moves, move)))
        if not children:
            return None
        beam = select_beam(children, sense, checker.scene.vehicle.width, search.stage.beam_width)
    return None


# -- the climbing search (last stage) -------------------------------------------------------------
def arc_poses(
    pose: Pose, curvature: float, direction: int, length: float, step: float
) -> np.ndarray:
    """``(M, 3)`` poses every ``step`` metres (from 0) along the arc of steering curvature
    ``curvature`` (0: a straight) driven ``length`` metres in ``direction`` from ``pose``."""
    s = np.arange(0.0, length + 1e-12, step)
    x0, y0, h0 = pose
    heading = h0 + direction * curvature * s
    if curvature == 0:
        x = x0 + direction * s * math.cos(h0)
        y = y0 + direction * s * math.sin(h0)
    else:
        x = x0 + (np.sin(heading) - math.sin(h0)) / curvature
        y = y0 - (np.cos(heading) - math.cos(h0)) / curvature
    return np.stack([x, y, heading], axis=-1)


def longest_free_arc(
    pose: Pose, curvature: float, direction: int, search: _Search, cap: float
) -> float:
    """The longest length (≤ ``cap``) of the arc from ``pose`` that stays free of the search's
    grown footprint also ``search.overrun`` metres further: the arc is checked every
    CLIMB_STEP × L and cut one step before its first hit."""
    scene = search.checker.scene
    step = CLIMB_STEP * scene.vehicle.length
    poses = arc_poses(pose, curvature, direction, cap + search.overrun, step)
    hits = scene.collides(poses, search.checker.margin)
    if not np.any(hits):
        return cap
    first = int(np.argmax(hits))
    return max(0.0, (first - 1) * step - search.overrun)


def steered_turn(change: float, direction: int, limits: TurnLimits) -> list[CurvaturePiece]:
    """The turn by ``change`` (rad, signed) that starts steered at a standstill: an arc at κmax
    (at less where the change is small), then the clothoid back to 0."""
    magnitude = abs(change)
    sign = math.copysign(1.0, change) * direction
    k_max, sigma = limits.max_curvature, limits.sharpness
    peak = min(k_max, math.sqrt(2 * sigma * magnitude))
    arc = max(0.0, (magnitude - peak**2 / (2 * sigma)) / peak)
    return [CurvaturePiece(sign * peak, 0.0, arc), clothoid_to(sign * peak, 0.0, sigma)]


def steered_line_move(
    pose: Pose, direction: int, mid_heading: float, target_y: float, limits: TurnLimits
) -> tuple[float, list[CurvaturePiece], int] | None:
    """As :func:`line_move`, but the first turn starts steered at a standstill
    (:func:`steered_turn`). Returns the length, the pieces and how many pieces the first turn
    has, or None."""
    _, y0, h0 = pose
    if abs(math.sin(mid_heading)) < 1e-6 or mid_heading == h0:
        return None
    first = steered_turn(mid_heading - h0, direction, limits)
    dy1 = float(sampled((0.0, 0.0, h0), first, direction).y[-1])
    _, dy2, _ = _turn_offset(mid_heading, -mid_heading, direction, limits)
    run = (target_y - y0 - dy1 - dy2) / (direction * math.sin(mid_heading))
    if run < 0:
        return None
    pieces = list(first)
    if run > 0:
        pieces.append(CurvaturePiece(0.0, 0.0, run))
    pieces += cc_turn(-mid_heading, direction, limits)
    return sum(p.length for p in pieces), pieces, len(first)


def best_exit(
    pose: Pose,
    directions: Sequence[int],
    mid_headings: Sequence[float],
    target_y: float,
    search: _Search,
) -> Move | None:
    """The shortest collision-free S-curve to the driving line from ``pose``
    (:func:`best_line_move`), else the shortest one whose first turn starts steered."""
    limits, checker = search.limits, search.checker
    move = best_line_move(
        pose, directions, mid_headings, target_y, limits, checker, search.max_length
    )
    if move is not None:
        return move
    candidates = []
    for d in directions:
        for h in mid_headings:
            found = steered_line_move(pose, d, h, target_y, limits)
            if found is not None and found[0] <= search.max_length:
                candidates.append((found[0], d, found[1], found[2]))
    return shortest_free_move(pose, candidates, checker)


def climb(
    pose: Pose,
    sense: int,
    line: tuple[Sequence[int], Sequence[float]],
    target_y: float,
    search: _Search,
) -> list[Move] | None:
    """Moves from ``pose`` to the driving line at heading 0 by a best-first search over arcs
    steered at their stops (at ±κmax or straight, forward or reverse, the longest free length
    and half of it), ordered by sense · heading + EXIT_Y_WEIGHT · y / W less CLIMB_MOVE_COST per
    move. Unlike the beam it also takes moves that lower the heading: where the shuffles stall,
    wedged between the kerb or the car behind and the car ahead, loops that drive forward at a
    higher heading than they reverse gain the lateral room that lets the heading grow. An exit
    (:func:`best_exit`) is tried at every pose within CLIMB_EXIT_SLACK of the best score so far.
    None when ``search.stage.climb_expansions`` poses were expanded without an exit."""
    exit_directions, headings = line
    scene = search.checker.scene
    v = scene.vehicle
    cap = CLIMB_REACH * v.length
    grid = CLIMB_GRID * v.length

    def score(p: Pose) -> float:
        return sense * p[2] + EXIT_Y_WEIGHT * p[1] / v.width

    order = itertools.count()
    heap: list[tuple[float, int, Pose, tuple[Move, ...], float]] = [
        (-score(pose), next(order), pose, (), math.nan)
    ]
    seen: set[tuple[int, int, int]] = set()
    best_tried = -math.inf
    expanded = 0
    while heap and expanded < search.stage.climb_expansions:
        priority, _, node, moves, curvature = heapq.heappop(heap)
        key = (
            round(node[0] / grid),
            round(node[1] / grid),
            round(node[2] / CLIMB_HEADING_GRID),
        )
        if key in seen:
            continue
        seen.add(key)
        expanded += 1
        if -priority >= best_tried - CLIMB_EXIT_SLACK:
            best_tried = max(best_tried, -priority)
            exit_move = best_exit(node, exit_directions, headings, target_y, search)
            if exit_move is not None:
                return [*moves, exit_move]
        if len(moves) >= CLIMB_MAX_MOVES:
            continue
        last = moves[-1].direction if moves else 0
        for d in (1, -1):
            for share in CLIMB_PEAKS:
                k = share * sense * d * v.max_curvature
                if d == last and k == curvature:
                    continue  # the same arc driven on
                free = longest_free_arc(node, k, d, search, cap)
                for part in CLIMB_LENGTHS:
                    length = part * free
                    if length <= SAMPLE_SPACING:
                        continue
                    move = make_move(node, arc_by_length(length, k), d)
                    if abs(move.end[2]) > HEADING_CAP or not search.checker.free(move.path):
                        continue
                    rank = score(move.end) - CLIMB_MOVE_COST * (len(moves) + 1)
                    heapq.heappush(heap, (-rank, next(order), move.end, (*moves, move), k))
    return None


# -- checks ---------------------------------------------------------------------------------------
def rate_ratios(path: PathSamples, vehicle: VehicleParams, speed: float) -> np.ndarray:
    """v · l · |dκ/ds| / ((1 + (lκ)²) φ̇max) on each moving interval between samples (dκ/ds by
    finite differences, exact on clothoids; κ the smaller of the two ends in magnitude)."""
    ds = np.diff(path.s)
    moving = ds > 0
    slope = np.abs(np.diff(path.curvature)[moving]) / ds[moving]
    k = np.minimum(np.abs(path.curvature[:-1]), np.abs(path.curvature[1:]))[moving]
    return rate_needs(k, slope, speed, vehicle.wheelbase, vehicle.max_steer_rate)


def path_problem(scene: Scene, path: PathSamples, speed: float) -> str | None:
    """Why a multi-move path fails the contract's checks, or None: exact footprint check on
    every sample, spacing, |κ| ≤ 1/Rmin, rate bound, zero curvature at each direction change,
    exact start and goal poses."""
    problem = exact_problem(scene, path)
    if problem is not None:
        return problem
    spacing = float(np.max(np.diff(path.s))) if len(path) > 1 else 0.0
    if spacing > MAX_SAMPLE_SPACING:
        return f"sample spacing {spacing:.4f} m exceeds {MAX_SAMPLE_SPACING} m"
    v = scene.vehicle
    ratio = rate_ratios(path, v, speed)
    if ratio.size and float(ratio.max()) > 1 + RATE_TOLERANCE:
        return f"steering rate reaches {float(ratio.max()):.3f} x the limit at {speed:.3f} m/s"
    turns = path.direction_changes()
    if turns.size and float(np.max(np.abs(path.curvature[turns]))) > CURVATURE_TOLERANCE:
        return "non-zero curvature at a direction change"
    for name, pose, i in (("start", scene.start_pose, 0), ("goal", scene.goal_pose, -1)):
        got = (path.x[i], path.y[i], path.heading[i])
        if not np.allclose(got, pose, atol=1e-6, rtol=0):
            return f"the path's {name} {got} is not the {name} pose {pose}"
    return None


# -- the planner ----------------------------------------------------------------------------------
def _goal_side(scene: Scene, search: _Search) -> list[Move] | None:
    """The leaving sequence from the goal pose (heading raised towards the street), exit last."""
    return leave(scene.goal_pose, 1, ((1,), LINE_HEADINGS), scene.lateral_offset, search)


def _start_side(scene: Scene, search: _Search) -> list[Move] | None:
    """Moves from the start pose to the driving line at heading 0 (none for a start on it)."""
    if scene.starts_on_driving_line:
        return []
    start = scene.start_pose
    headings = (start[2], *LINE_HEADINGS, *(-h for h in LINE_HEADINGS))
    line = ((1, -1), headings)
    for sense in (1, -1):
        moves = leave(start, sense, line, scene.lateral_offset, search)
        if moves is not None:
            return moves
    return None


def _join(
    scene: Scene,
    start_moves: list[Move],
    goal_moves: list[Move],
    checker: _Checker,
) -> PathSamples | str:
    """The whole path: start moves, the straight along the driving line, the goal-side moves
    driven backwards. A reason string where the straight is blocked or too long."""
    a = start_moves[-1].end if start_moves else scene.start_pose
    b = goal_moves[-1].end
    run = b[0] - a[0]
    parts = [m.path for m in start_moves]
    if abs(run) > 1e-9:
        n = abs(run) / SAMPLE_SPACING + sum(len(m.path) for m in start_moves + goal_moves)
        if n > MAX_PATH_SAMPLES:
            return (
                f"the path would need {n:.3g} samples (a {abs(run):.4g} m run along the driving "
                f"line), more than MAX_PATH_SAMPLES={MAX_PATH_SAMPLES}"
            )
        line = straight(a[0], a[1], 0.0, abs(run), 1 if run > 0 else -1)
        if not checker.free(line):
            return "the straight along the driving line to the exit is blocked"
        parts.append(line)
    parts += [m.backwards() for m in reversed(goal_moves)]
    return concatenate(*parts)


def _moves(path: PathSamples) -> int:
    return int(len(path.direction_changes()) + 1) if len(path) > 1 else 0


def _candidate_speeds(vehicle: VehicleParams, speed: float | None) -> tuple[float, ...]:
    if speed is None:
        return (vehicle.min_speed,)
    require_positive("speed", speed)
    if speed < vehicle.min_speed:
        raise ValueError(
            f"speed={speed!r} is below {vehicle.name}'s min_speed ({vehicle.min_speed} m/s)"
        )
    return (float(speed),)


def plan_multi_move(
    scene: Scene, speed: float | None = None, stages: Sequence[SearchStage] = SEARCH_STAGES
) -> MultiMovePlan:
    """Plan forward and reverse CC moves from ``scene.start_pose`` to the goal pose.

    ``speed`` (m/s, ≥ the vehicle's ``min_speed``) is the planned speed that fixes the clothoid
    sharpness σ = 0.9 φ̇max / (l v); ``None`` plans at ``min_speed`` (v_thr), where the clothoids
    are shortest and the moves in a short slot turn the most. ``stages`` are tried in order, each
    where the ones before found no plan (:data:`SEARCH_STAGES`: CC moves, then shuffles steered
    at their stops, then the climbing search). Raises ``ValueError`` only for a bad ``speed``;
    a valid scene with no plan gives ``feasible = False`` and a reason.

    The returned path runs from the start pose to the goal pose exactly (``PathSamples``, s
    increasing, direction ±1 per sample, two samples at one place at each stop), sampled at
    ≤ 2 cm, collision-free by ``Scene.collides`` on every sample, |κ| ≤ 1/Rmin, curvature
    continuous within each move and zero at each stop, ``max_rate_ratio`` ≤ 0.9.
    ``timings``: seconds spent in ``search``, ``verify`` and ``total``.
    """
    speeds = _candidate_speeds(scene.vehicle, speed)
    t0 = time.perf_counter()
    timings = {"search": 0.0, "verify": 0.0, "total": 0.0}

    def result(feasible: bool, reason: str, **kw: object) -> MultiMovePlan:
        timings["total"] = time.perf_counter() - t0
        return MultiMovePlan(scene, feasible, reason, timings=timings, **kw)  # type: ignore[arg-type]

    early = infeasibility_reason(scene)
    if early is not None:
        return result(False, early)
    max_length = MAX_MOVE_LENGTHS * scene.vehicle.length
    reasons = []
    for v in speeds:
        limits = TurnLimits.at_speed(scene.vehicle, v)
        for stage in stages:
            t = time.perf_counter()
            checker = _Checker(scene, search_margin(scene, stage.clearance_share))
            search = _Search(limits, checker, max_length, stage, v)
            goal_moves = _goal_side(scene, search)
            start_moves = _start_side(scene, search) if goal_moves is not None else None
            joined = (
                _join(scene, start_moves, goal_moves, checker)
                if goal_moves is not None and start_moves is not None
                else None
            )
            timings["search"] += time.perf_counter() - t
            if goal_moves is None:
                reasons.append(f"at {v:.3f} m/s no shuffle sequence leaves the slot")
                continue  # a later stage may find one
            if start_moves is None:
                reasons.append(f"at {v:.3f} m/s no moves take the start pose to the driving line")
                continue
            if not isinstance(joined, PathSamples):
                reasons.append(f"at {v:.3f} m/s {joined}")
                break  # the same straight blocks every stage
            t = time.perf_counter()
            problem = path_problem(scene, joined, v)
            timings["verify"] += time.perf_counter() - t
            if problem is not None:
                reasons.append(f"at {v:.3f} m/s the path fails the exact check: {problem}")
                continue
            return result(
                True,
                _feasible_reason(joined, v),
                path=joined,
                moves=_moves(joined),
                speed=v,
                max_rate_ratio=float(rate_ratios(joined, scene.vehicle, v).max(initial=0.0)),
            )
    return result(False, "; ".join(dict.fromkeys(reasons)))


def _feasible_reason(path: PathSamples, speed: float) -> str:
    steers = len(path.curvature_jumps())
    how = "continuous curvature" if steers == 0 else f"steered at a standstill at {steers} stop(s)"
    return f"{_moves(path)} move(s) at {speed:.3f} m/s, {how}"
