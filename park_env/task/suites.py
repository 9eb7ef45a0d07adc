"""Scene suites: seeded distributions over the scene contract's parameters, per vehicle preset.

A :class:`Suite` couples a :class:`SceneDistribution` (ranges in units of the vehicle's length
L and width W, so one suite serves every preset) with a :class:`DisturbanceDistribution` (the
plant's deviations from the planner's model) and the success tolerance.
:func:`sample_episode` draws one :class:`EpisodeSpec` from a passed ``numpy.random.Generator``
and from nothing else. Every range is sampled uniformly, one draw per range even when it is a
single value, so the number of draws per episode is fixed.

Suites
------
Slot lengths are set relative to the planner's *one-shot limit* (:func:`one_shot_limit`), which
differs much between presets (the shortest slot the expert parks in one manoeuvre is about
1.4 L for ROMEO-3R and 1.7 L for ROMEO-4R), so a suite is equally hard for every preset.

=====================  ===========================================================================
``nominal``            the contract's default scene (:func:`park_env.core.scene.build_scene`
                       defaults), no disturbance, no randomness
``standard``           slot = limit + 0.05–0.40 L, lane gap 0.3–0.7 W, street gap 0.8–1.3 W, start
                       shift −0.5…0 L, parked cars 0.9–1.1 W × 0.8–1.2 L, kerb gap 0.08–0.12 W
``tight``              slot = limit + 0.01–0.05 L, other parameters at their defaults, start shift
                       −0.25…0 L
``disturbed``          ``standard`` scenes; steering lag 0.1–0.3 s, speed lag 0.1–0.3 s, plant
                       wheelbase 0.92–1.08 × the planner's, start-pose noise std (0.02 L, 0.02 W,
                       1°)
``tight_disturbed``    ``tight`` scenes with ``disturbed``'s disturbances
``narrow``             slot 1.15 L (:data:`NARROW_SLOT_LOW`; the multi-move planner reaches
                       1.15–1.181 L at the defaults, so the shortest slots are those of scenes
                       it parks) up to 0.01 L below the one-shot limit,
                       only scenes the planner parks in several moves (``plan_outcome``), lane
                       gap 0.3–0.7 W, street gap 1.2–2.0 W (street ≥ Δy + 1.7 W), other ranges
                       as ``standard``; time budget 40 L, no disturbance
=====================  ===========================================================================

Every suite requires an expert plan: :func:`sample_episode` redraws a scene until
:func:`park_env.core.planner.plan_parking` finds a feasible one (so scenes follow the ranges
conditioned on feasibility) and returns the plan with the episode. All suites use the contract's
success tolerance (:class:`SuccessTolerance` defaults) and the time limit
``time_budget × L / cruise_speed + 4 × max_steer / max_steer_rate`` (driving plus two full
lock-to-lock steering sweeps at rest), with ``time_budget = 12`` vehicle lengths (40 for
``narrow``, whose multi-move plans are driven at v_thr).

The one-shot limit is the shortest slot for which the planner finds a feasible one-shot
manoeuvre at the default values of every other parameter, found by bisection to 1 mm and cached
per vehicle.

Seeds
-----
``TRAIN_SEEDS``, ``VALIDATION_SEEDS`` and ``EVAL_SEEDS`` are disjoint ranges of
``reset(seed=...)`` values: train with :func:`train_seed`, select checkpoints with
:func:`validation_seed`, report with :func:`eval_seed`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace
from functools import cache
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from park_env.core.scene import (
    DEFAULT_LANE_GAP,
    DEFAULT_SLOT_LENGTHS,
    DEFAULT_STREET_GAP,
    Scene,
    SceneParams,
    build_scene,
)
from park_env.core.vehicle import VehicleParams, vehicle_preset
from park_env.task.success import SuccessTolerance

if TYPE_CHECKING:
    from park_env.core.planner import Plan

Interval = tuple[float, float]
PLAN_OUTCOMES = ("continuous", "reduced_speed", "discontinuous", "multi_move")
SLOT_BASES = ("zero", "one_shot_limit", "below_one_shot_limit")
BELOW_LIMIT_MARGIN = 0.01  # × L: "below_one_shot_limit" slots end this far below the limit

# -- seeds -------------------------------------------------------------------------------------
TRAIN_SEEDS = range(0, 1_000_000_000)
VALIDATION_SEEDS = range(1_000_000_000, 1_000_100_000)
EVAL_SEEDS = range(2_000_000_000, 2_000_100_000)


def _seed(seeds: range, i: int, what: str) -> int:
    if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
        raise ValueError(f"{what} index must be an integer, got {i!r}")
    if not 0 <= i < len(seeds):
        raise ValueError(f"{what} index must be in [0, {len(seeds)}), got {i!r}")
    return seeds[int(i)]


def train_seed(i: int) -> int:
    """The ``i``-th training seed."""
    return _seed(TRAIN_SEEDS, i, "train seed")


def validation_seed(i: int) -> int:
    """The ``i``-th validation seed (checkpoint selection during training)."""
    return _seed(VALIDATION_SEEDS, i, "validation seed")


def eval_seed(i: int) -> int:
    """The ``i``-th evaluation seed (reported results)."""
    return _seed(EVAL_SEEDS, i, "eval seed")


# -- distributions -----------------------------------------------------------------------------
def _check_interval(owner: str, name: str, value: Any, low_bound: float | None = None) -> None:
    ok = (
        isinstance(value, tuple)
        and len(value) == 2
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
        and all(math.isfinite(v) for v in value)
    )
    if not ok:
        raise ValueError(f"{owner}.{name} must be a (low, high) pair of numbers, got {value!r}")
    if value[0] > value[1]:
        raise ValueError(f"{owner}.{name} must have low <= high, got {value!r}")
    if low_bound is not None and value[0] < low_bound:
        raise ValueError(f"{owner}.{name} must be >= {low_bound}, got {value!r}")


def _uniform(rng: np.random.Generator, interval: Interval) -> float:
    return float(rng.uniform(interval[0], interval[1]))


@dataclass(frozen=True)
class SceneDistribution:
    """Uniform ranges for the scene parameters, in vehicle lengths L or widths W.

    * ``slot_length`` (× L): added to ``slot_base``, which is 0 (``"zero"``) or the planner's
      one-shot limit (``"one_shot_limit"``); with ``"below_one_shot_limit"`` the range is
      absolute and its upper end is capped :data:`BELOW_LIMIT_MARGIN` × L below the one-shot
      limit (slots that need several moves).
    * ``lane_gap`` (× W): gap between the ego on its driving line and the parked cars' street
      side, so ``lateral_offset = parked_width + lane_gap·W``.
    * ``street_gap`` (× W): gap between the ego's street side on the driving line and the far
      side, so ``street_width = lateral_offset + W/2 + street_gap·W``.
    * ``start_shift`` (× L): ``start_x`` relative to the contract's default start
      (``−goal_rear_gap``: the ego's rear bumper abreast the car behind); negative = further back.
    * ``kerb_gap`` (× W), ``parked_width`` (× W), ``parked_length`` (× L).

    ``goal_rear_gap`` always takes the contract's default.
    """

    slot_length: Interval = (DEFAULT_SLOT_LENGTHS, DEFAULT_SLOT_LENGTHS)
    slot_base: Literal["zero", "one_shot_limit", "below_one_shot_limit"] = "zero"
    lane_gap: Interval = (DEFAULT_LANE_GAP, DEFAULT_LANE_GAP)
    street_gap: Interval = (DEFAULT_STREET_GAP, DEFAULT_STREET_GAP)
    start_shift: Interval = (0.0, 0.0)
    kerb_gap: Interval = (0.1, 0.1)
    parked_width: Interval = (1.0, 1.0)
    parked_length: Interval = (1.0, 1.0)

    def __post_init__(self) -> None:
        if self.slot_base not in SLOT_BASES:
            raise ValueError(
                f"SceneDistribution.slot_base must be one of {list(SLOT_BASES)}, "
                f"got {self.slot_base!r}"
            )
        for f in fields(self):
            if f.name == "slot_base":
                continue
            bound = None if f.name == "start_shift" else 0.0
            _check_interval("SceneDistribution", f.name, getattr(self, f.name), bound)
        positive = ["street_gap", "kerb_gap", "parked_width", "parked_length"]
        if self.slot_base != "one_shot_limit":  # an absolute slot length, not an offset
            positive.append("slot_length")
        for name in positive:
            if getattr(self, name)[0] <= 0:
                raise ValueError(f"SceneDistribution.{name} must be > 0, got {getattr(self, name)}")

    @property
    def is_fixed(self) -> bool:
        """Whether every range is a single value (the distribution is one scene)."""
        return all(
            getattr(self, f.name)[0] == getattr(self, f.name)[1]
            for f in fields(self)
            if f.name != "slot_base"
        )

    def sample(self, rng: np.random.Generator, vehicle: VehicleParams) -> SceneParams:
        """Scene parameters for ``vehicle``; draws exactly seven numbers from ``rng``."""
        L, W = vehicle.length, vehicle.width
        if self.slot_base == "below_one_shot_limit":
            low, high = self.slot_length
            top = min(high * L, one_shot_limit(vehicle) - BELOW_LIMIT_MARGIN * L)
            if top < low * L:
                raise ValueError(
                    f"{vehicle.name!r}: the one-shot limit ({one_shot_limit(vehicle) / L:.3f} L) "
                    f"is below the slot range {self.slot_length} L"
                )
            slot_length = _uniform(rng, (low * L, top))
        else:
            base = one_shot_limit(vehicle) if self.slot_base == "one_shot_limit" else 0.0
            slot_length = base + _uniform(rng, self.slot_length) * L
        parked_width = _uniform(rng, self.parked_width) * W
        parked_length = _uniform(rng, self.parked_length) * L
        lateral_offset = parked_width + _uniform(rng, self.lane_gap) * W
        street_width = lateral_offset + W / 2 + _uniform(rng, self.street_gap) * W
        kerb_gap = _uniform(rng, self.kerb_gap) * W
        start_shift = _uniform(rng, self.start_shift) * L
        # The contract's default goal_rear_gap, hence the default start_x, depends on the slot.
        rear_gap = max(0.0, min(0.1 * L, (slot_length - L) / 2))
        return SceneParams(
            slot_length=slot_length,
            kerb_gap=kerb_gap,
            parked_width=parked_width,
            parked_length=parked_length,
            street_width=street_width,
            lateral_offset=lateral_offset,
            start_x=-rear_gap + start_shift,
        )

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class Disturbance:
    """How the plant of one episode deviates from the planner's model.

    * ``steer_lag``: s, first-order time constant of the steering response (0: none).
    * ``speed_lag``: s, first-order time constant of the speed response (0: none).
    * ``wheelbase_scale``: plant wheelbase / planner (preset) wheelbase.
    * ``pose_noise_std``: (m, m, rad), standard deviation of the start-pose noise in x, y and
      heading that :func:`sample_episode` drew :attr:`EpisodeSpec.start_pose` with.
    """

    steer_lag: float = 0.0
    speed_lag: float = 0.0
    wheelbase_scale: float = 1.0
    pose_noise_std: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("steer_lag", "speed_lag", "wheelbase_scale"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"Disturbance.{name} must be a number, got {value!r}")
            if not math.isfinite(value) or value < 0:
                raise ValueError(f"Disturbance.{name} must be finite and >= 0, got {value!r}")
        if self.wheelbase_scale <= 0:
            raise ValueError(f"Disturbance.wheelbase_scale must be > 0, got {self.wheelbase_scale}")
        std = self.pose_noise_std
        if not (
            isinstance(std, tuple)
            and len(std) == 3
            and all(isinstance(s, (int, float)) and not isinstance(s, bool) for s in std)
            and all(math.isfinite(s) and s >= 0 for s in std)
        ):
            raise ValueError(
                f"Disturbance.pose_noise_std must be three finite numbers >= 0, got {std!r}"
            )

    @property
    def is_nominal(self) -> bool:
        return self == Disturbance()

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class DisturbanceDistribution:
    """Uniform ranges for the disturbance; ``pose_noise_std`` is (× L, × W, rad)."""

    steer_lag: Interval = (0.0, 0.0)
    speed_lag: Interval = (0.0, 0.0)
    wheelbase_scale: Interval = (1.0, 1.0)
    pose_noise_std: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("steer_lag", "speed_lag", "wheelbase_scale"):
            _check_interval("DisturbanceDistribution", name, getattr(self, name), 0.0)
        if self.wheelbase_scale[0] <= 0:
            raise ValueError(
                f"DisturbanceDistribution.wheelbase_scale must be > 0, got {self.wheelbase_scale}"
            )
        Disturbance(pose_noise_std=self.pose_noise_std)  # validates the triple

    def sample(self, rng: np.random.Generator, vehicle: VehicleParams) -> Disturbance:
        """A disturbance for ``vehicle``; draws exactly three numbers from ``rng``."""
        sx, sy, sh = self.pose_noise_std
        return Disturbance(
            steer_lag=_uniform(rng, self.steer_lag),
            speed_lag=_uniform(rng, self.speed_lag),
            wheelbase_scale=_uniform(rng, self.wheelbase_scale),
            pose_noise_std=(sx * vehicle.length, sy * vehicle.width, sh),
        )

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class Suite:
    """A named benchmark suite.

    ``time_budget`` (vehicle lengths) sets the episode time limit, see :meth:`time_limit`.
    ``plan_outcome``: the expert plan's outcome every scene must have (``"multi_move"``: the
    scenes are redrawn until the planner parks them in several moves); None: any.
    """

    name: str
    description: str
    scene: SceneDistribution = field(default_factory=SceneDistribution)
    disturbance: DisturbanceDistribution = field(default_factory=DisturbanceDistribution)
    success: SuccessTolerance = field(default_factory=SuccessTolerance)
    time_budget: float = 12.0
    plan_outcome: str | None = None

    def __post_init__(self) -> None:
        if self.plan_outcome is not None and self.plan_outcome not in PLAN_OUTCOMES:
            raise ValueError(
                f"Suite.plan_outcome must be None or one of {list(PLAN_OUTCOMES)}, "
                f"got {self.plan_outcome!r}"
            )
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"Suite.name must be a non-empty string, got {self.name!r}")
        budget = self.time_budget
        if isinstance(budget, bool) or not isinstance(budget, (int, float)) or not budget > 0:
            raise ValueError(f"Suite.time_budget must be a number > 0, got {budget!r}")

    def time_limit(self, vehicle: VehicleParams) -> float:
        """s: ``time_budget`` vehicle lengths at cruise speed plus two lock-to-lock sweeps."""
        drive = self.time_budget * vehicle.length / vehicle.cruise_speed
        steer = 4.0 * vehicle.max_steer / vehicle.max_steer_rate
        return drive + steer

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


STANDARD_SCENES = SceneDistribution(
    slot_length=(0.05, 0.40),
    slot_base="one_shot_limit",
    lane_gap=(0.3, 0.7),
    street_gap=(0.8, 1.3),
    start_shift=(-0.5, 0.0),
    kerb_gap=(0.08, 0.12),
    parked_width=(0.9, 1.1),
    parked_length=(0.8, 1.2),
)

NARROW_TIME_BUDGET = 40.0  # vehicle lengths: multi-move plans are driven at v_thr
NARROW_SLOT_LOW = 1.15  # × L; scenes without a multi-move plan are redrawn
NARROW_SCENES = SceneDistribution(
    slot_length=(NARROW_SLOT_LOW, 2.0),  # capped just below each preset's one-shot limit
    slot_base="below_one_shot_limit",
    lane_gap=(0.3, 0.7),
    street_gap=(1.2, 2.0),  # street ≥ Δy + 1.7 W
    start_shift=(-0.5, 0.0),
    kerb_gap=(0.08, 0.12),
    parked_width=(0.9, 1.1),
    parked_length=(0.8, 1.2),
)
DISTURBANCES = DisturbanceDistribution(
    steer_lag=(0.1, 0.3),
    speed_lag=(0.1, 0.3),
    wheelbase_scale=(0.92, 1.08),
    pose_noise_std=(0.02, 0.02, math.radians(1.0)),
)
TIGHT_SCENES = SceneDistribution(
    slot_length=(0.01, 0.05), slot_base="one_shot_limit", start_shift=(-0.25, 0.0)
)

SUITES: dict[str, Suite] = {
    s.name: s
    for s in (
        Suite("nominal", "the contract's default scene, no disturbance"),
        Suite("standard", "randomised scenes with room to spare, no disturbance", STANDARD_SCENES),
        Suite(
            "tight", "slots just above the planner's one-shot limit, no disturbance", TIGHT_SCENES
        ),
        Suite(
            "disturbed",
            "standard scenes; steering and speed lag, wheelbase mismatch, start-pose noise",
            STANDARD_SCENES,
            DISTURBANCES,
        ),
        Suite(
            "tight_disturbed",
            "tight scenes with the disturbed suite's lags, wheelbase mismatch and start noise",
            TIGHT_SCENES,
            DISTURBANCES,
        ),
        Suite(
            "narrow",
            "slots below the one-shot limit, parked in several moves; no disturbance",
            NARROW_SCENES,
            time_budget=NARROW_TIME_BUDGET,
            plan_outcome="multi_move",
        ),
    )
}


def get_suite(name: str) -> Suite:
    """The suite called ``name``."""
    try:
        return SUITES[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown suite {name!r}; choose one of {sorted(SUITES)}") from None


# -- the planner's one-shot limit --------------------------------------------------------------
ONE_SHOT_TOLERANCE = 1e-3  # m, bisection stops when the bracket is this narrow


def _feasible(vehicle: VehicleParams, slot_length: float) -> bool:
    from park_env.core.planner import PlannerConfig, plan_parking  # heavy: load on demand

    scene = build_scene(vehicle, SceneParams(slot_length=slot_length))
    return bool(plan_parking(scene, PlannerConfig(multi_move=False)).feasible)


@cache
def one_shot_limit(vehicle: VehicleParams) -> float:
    """m, the shortest slot with a feasible one-shot plan, all else at the defaults (cached).

    Returns the feasible end of the final bisection bracket, so a slot of this length is
    feasible; the true limit lies within ``ONE_SHOT_TOLERANCE`` below it.
    """
    low = vehicle.length  # no slot this short holds the vehicle with a gap
    high = DEFAULT_SLOT_LENGTHS * vehicle.length
    while not _feasible(vehicle, high):
        high *= 1.25
        if high > 4.0 * vehicle.length:
            raise ValueError(f"no feasible slot up to 4 vehicle lengths for {vehicle.name!r}")
    if _feasible(vehicle, low):
        raise ValueError(f"the planner accepts a slot of the vehicle's length for {vehicle.name!r}")
    while high - low > ONE_SHOT_TOLERANCE:
        mid = 0.5 * (low + high)
        if _feasible(vehicle, mid):
            high = mid
        else:
            low = mid
    return high


# -- episodes ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class EpisodeSpec:
    """One sampled episode.

    * ``scene``: the scene, built with the preset vehicle (the planner's model).
    * ``disturbance``: the plant's deviations.
    * ``start_pose``: (m, m, rad), where the ego starts stopped: the scene's start pose plus the
      drawn noise (equal to ``scene.start_pose`` without noise). Collision-free.
    * ``plan``: the expert's feasible plan of the scene (from ``scene.start_pose``).
    * ``start_progress``: m of the plan's path already driven at the start; 0 for the
      benchmark's episodes. Above 0 (a curriculum's episode, :func:`started_along_plan`) the ego
      starts stopped on the path there: ``start_pose`` is the path's pose and ``start_steer``
      (rad) the steering angle of the path's curvature.
    """

    scene: Scene
    disturbance: Disturbance
    start_pose: tuple[float, float, float]
    plan: Plan = field(compare=False, repr=False)
    start_progress: float = 0.0
    start_steer: float = 0.0

    @property
    def plant_vehicle(self) -> VehicleParams:
        """The vehicle the simulation runs: the preset with the disturbed wheelbase."""
        v = self.scene.vehicle
        if self.disturbance.wheelbase_scale == 1.0:
            return v
        return v.with_changes(wheelbase=v.wheelbase * self.disturbance.wheelbase_scale)

    def to_dict(self) -> dict[str, Any]:
        return {
            "scene": scalar_fields(self.scene, skip="vehicle"),  # = scene.to_dict(), faster
            "vehicle": self.scene.vehicle.name,
            "disturbance": scalar_fields(self.disturbance),  # = disturbance.to_dict()
            "start_pose": list(self.start_pose),
            **(
                {"start_progress": self.start_progress, "start_steer": self.start_steer}
                if self.start_progress > 0
                else {}
            ),
        }


def scalar_fields(obj: Any, skip: str | None = None) -> dict[str, Any]:
    """``dataclasses.asdict(obj)`` without the field ``skip``, for a dataclass of numbers,
    strings and tuples of them, without asdict's deep copies (an env builds one per reset);
    any other field type: asdict itself."""
    out = {}
    for name in _field_names(type(obj)):
        if name == skip:
            continue
        value = getattr(obj, name)
        if not isinstance(value, _SCALARS) and not (
            isinstance(value, tuple) and all(isinstance(v, _SCALARS) for v in value)
        ):
            d = asdict(obj)
            if skip is not None:
                d.pop(skip)
            return d
        out[name] = value
    return out


def _field_names(cls: type) -> tuple[str, ...]:
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(f.name for f in fields(cls))
    return names


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}

_SCALARS = (bool, int, float, str)


def started_along_plan(
    episode: EpisodeSpec, share: float, from_reversing_point: bool = False
) -> EpisodeSpec:
    """``episode`` started stopped on its plan's path with ``share`` of the path driven: at the
    first path sample at or beyond that arc length, heading along the path, steered to its
    curvature (the preset's wheelbase, within the steering limit). The path is collision-free by
    the planner's exact check, so the start is too; the disturbance's pose noise is not applied.

    ``from_reversing_point``: ``share`` is of the path after its last gear change (share 0: at
    the first sample of the final piece, stopped at the reversing point); ``ValueError`` if the
    path has no gear change.
    """
    if not 0 <= share < 1:
        raise ValueError(f"start share must be in [0, 1), got {share!r}")
    path = episode.plan.path
    if path is None:
        raise ValueError("the episode has no planned path to start along")
    if from_reversing_point:
        changes = np.flatnonzero(np.diff(path.direction) != 0)
        if len(changes) == 0:
            raise ValueError("the episode's path has no gear change to start at")
        first = int(changes[-1]) + 1  # the final piece's first sample
        target = path.s[first] + share * (path.s[-1] - path.s[first])
        k = first + int(np.searchsorted(path.s[first:], target, side="left"))
    elif share == 0:
        return episode
    else:
        k = int(np.searchsorted(path.s, share * path.s[-1], side="left"))
    v = episode.scene.vehicle
    steer = float(np.clip(np.arctan(path.curvature[k] * v.wheelbase), -v.max_steer, v.max_steer))
    pose = (float(path.x[k]), float(path.y[k]), float(path.heading[k]))
    return replace(episode, start_pose=pose, start_progress=float(path.s[k]), start_steer=steer)


MAX_SCENE_DRAWS = 20  # suites are tuned so that nearly every scene has a plan
OUTCOME_SCENE_DRAWS = 1000  # a plan outcome of a few per cent of a suite's scenes is found
MAX_POSE_DRAWS = 100  # a collision-free noisy start pose is expected on the first draw


def sample_episode(
    rng: np.random.Generator,
    vehicle: VehicleParams | str,
    suite: Suite | str,
    plan_outcomes: tuple[str, ...] = (),
) -> EpisodeSpec:
    """Draw an episode of ``suite`` for ``vehicle``, using only ``rng``.

    Scenes are redrawn while the planner finds no feasible plan (or, with ``plan_outcomes``,
    one of an outcome not among them: up to :data:`OUTCOME_SCENE_DRAWS` draws), the
    start-pose noise while the noisy pose overlaps an obstacle; ``ValueError`` if either keeps
    failing.
    """
    from park_env.core.planner import plan_parking  # the planner is heavy; load it on demand

    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {rng!r}")
    v = vehicle_preset(vehicle) if isinstance(vehicle, str) else vehicle
    s = get_suite(suite) if isinstance(suite, str) else suite
    draws = 1 if s.scene.is_fixed else MAX_SCENE_DRAWS
    wanted: tuple[str, ...] = (s.plan_outcome,) if s.plan_outcome else ()
    if plan_outcomes:
        if wanted and s.plan_outcome not in plan_outcomes:
            raise ValueError(
                f"suite {s.name!r} holds only {s.plan_outcome} plans, none of {plan_outcomes!r}"
            )
        wanted = wanted or tuple(plan_outcomes)
        draws = 1 if s.scene.is_fixed else OUTCOME_SCENE_DRAWS
    for _ in range(draws):
        scene = build_scene(v, s.scene.sample(rng, v))
        plan = plan_parking(scene)
        if plan.feasible and (not wanted or (plan.outcome and plan.outcome.value) in wanted):
            break
    else:
        kind = f" {' or '.join(wanted)}" if wanted else ""
        raise ValueError(
            f"suite {s.name!r}: no scene with a feasible{kind} plan for {v.name!r} in "
            f"{draws} draw(s); "
            f"last: {scene.to_dict()} ({plan.reason})"
        )
    disturbance = s.disturbance.sample(rng, v)
    start = np.array(scene.start_pose)
    std = np.array(disturbance.pose_noise_std)
    for _ in range(MAX_POSE_DRAWS):
        pose = start + std * rng.standard_normal(3)
        if not scene.collides(pose):
            x, y, heading = (float(p) for p in pose)
            return EpisodeSpec(scene, disturbance, (x, y, heading), plan)
    raise ValueError(
        f"no collision-free start pose in {MAX_POSE_DRAWS} draws with noise std {tuple(std)}"
    )
