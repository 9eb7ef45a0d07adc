"""Configuration of the parking environments: frozen, validated dataclasses.

:class:`EnvConfig` is what ``gym.make(id, config={...})`` builds: a flat dict of overrides (as in
highway-env) goes through :meth:`EnvConfig.from_overrides`, which accepts nested dicts for the
``reward`` and ``success`` groups. Every field is type-checked on construction: an unknown key
or a bad value raises ``ValueError`` naming it; nothing is coerced except an ``int`` given for a
``float`` field.

Action mapping (longitudinal mode ``"speed"``): the action is ``a = (a_speed, a_steer)`` in
``[-1, 1]²``.

* ``a_speed × max_speed`` is the target speed of the rear-axle midpoint, m/s (negative: reverse).
* ``a_steer × vehicle.max_steer_rate`` is the commanded steering rate at the road wheels, rad/s.

``max_speed`` defaults to the vehicle's ``cruise_speed``; :meth:`EnvConfig.command_from_action`
implements the mapping.

Fields left ``None`` take a vehicle- or suite-dependent default; :meth:`EnvConfig.resolved`
fills them in and returns a :class:`ResolvedEnvConfig`, whose types say so (use
``config.resolved().to_dict()`` for run records).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from park_env.core.fields import check_fields, from_dict, require
from park_env.core.geometry import FloatArray
from park_env.core.path import MAX_SAMPLE_SPACING
from park_env.core.vehicle import VehicleParams, vehicle_preset
from park_env.task.success import SuccessTolerance
from park_env.task.suites import PLAN_OUTCOMES, get_suite

LONGITUDINAL_MODES = ("speed",)


# -- parameter groups ----------------------------------------------------------------------------
@dataclass(frozen=True)
class RewardWeights:
    """Weights of the reward terms; all ≥ 0 (penalties are subtracted by the env).

    * ``progress``: reward per metre of decrease of the env's distance-to-goal measure.
    * ``goal_bonus``: reward, once, on success.
    * ``collision_penalty``: reward subtracted, once, on a collision.
    * ``time_penalty``: reward subtracted per second of simulated time.
    * ``curvature_change``: reward subtracted per m⁻¹ of change of the steering curvature
      κ = tan(steer)/wheelbase, i.e. Σ|Δκ| over a step: the steering effort, which over a moving
      step is |dκ/ds|·ds (curvature rate times distance) and while stopped is dry steering.
    * ``reference_shaping``: reward subtracted per metre of lateral distance to the expert's
      reference path per second (tracking env only; others ignore it).
    * ``excess_curvature_rate``: reward subtracted per m⁻¹ of curvature change beyond what
      ``curvature_rate_limit`` allows over the distance driven in a step,
      ``max(0, |Δκ| − curvature_rate_limit · Δs)``, in every step that is not at rest (at rest,
      |v| < ``stopped_speed`` before and after, it is 0): steering while creeping costs nearly
      the whole |Δκ|, steering at a standstill or slowly enough while driving costs nothing, so
      a policy learns to hold still while it steers at a stop. 0 (the default): no term.
    * ``curvature_rate_limit``: m⁻², the curvature rate per metre the term above allows (1.0:
      about the steering-rate limit at cruise speed for ROMEO-4R, 0.38 rad/s / (0.3 m/s ·
      1.64 m) = 0.77 m⁻² straight ahead, more when steered).
    * ``wrong_way``: reward subtracted per metre driven against the direction of the reference
      piece the progress point is on, or on in its direction past the piece's stop (tracking
      and residual envs; the others ignore it). The progress term pays for metres gained and
      its progress point never moves back, so without this term reversing along a forward
      piece, or driving on past the reversing point, costs nothing until the episode ends. 0
      (the default): no term.
    * ``curvature_rate_steps``: reward subtracted per moving step (both its samples moving,
      in one direction, as ``max_curv_rate`` counts them) whose curvature rate |Δκ| / Δs
      exceeds ``curvature_rate_limit``. ``max_curv_rate`` is a maximum: one step of steering
      while pulling away from a stop (9 mm driven) sets it, and ``excess_curvature_rate``
      charges that step almost nothing (its excess |Δκ| is a hundredth of a radian per metre);
      this term charges each such step the same. 0 (the default): no term.
    * ``piece_bonus``: reward, once per piece, when the progress point moves on to the next
      piece of the reference (tracking and residual envs; the others ignore it): the gear
      change at the reversing point and each stop-and-steer point passed. The progress term
      pays nothing for stopping there, and the goal bonus lies a whole reverse manoeuvre
      later, so without it nothing near the reversing point says "stop here and change gear".
      The progress point never moves back, so it is paid at most once per piece. 0 (the
      default): no term.
    """

    progress: float = 1.0
    goal_bonus: float = 10.0
    collision_penalty: float = 10.0
    time_penalty: float = 0.05
    curvature_change: float = 0.1
    reference_shaping: float = 1.0
    excess_curvature_rate: float = 0.0
    curvature_rate_limit: float = 1.0
    wrong_way: float = 0.0
    piece_bonus: float = 0.0
    curvature_rate_steps: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)
        for f in fields(self):
            value = getattr(self, f.name)
            require("RewardWeights", f.name, value, value >= 0, ">= 0")
        limit = self.curvature_rate_limit
        require("RewardWeights", "curvature_rate_limit", limit, limit > 0, "> 0")

    def to_dict(self) -> dict[str, float]:
        return asdict(self)


MAX_SUBSTEPS = 1000  # integration substeps of one env step (each <= 2 cm of travel)
UPPER_BOUNDS: dict[str, float] = {
    "policy_frequency": 1000.0,  # Hz
    "substeps": MAX_SUBSTEPS,
    "max_episode_steps": 1_000_000,
    "max_speed": 20.0,  # m/s, far above any parking manoeuvre
    "sensor_range": 100.0,  # m
    "preview_points": 256,
    "preview_spacing": 100.0,  # m
    "render_width": 4096,  # px
    "render_height": 4096,
}


@dataclass(frozen=True)
class EnvConfig:
    """Everything an env is configured with (SI units; frequencies in Hz).

    * ``vehicle``: preset name (``romeo-3r``, ``romeo-4r``, ``car``).
    * ``suite``: scene suite name (see :mod:`park_env.task.suites`).
    * ``policy_frequency``: Hz, actions per simulated second; one env step lasts
      ``1 / policy_frequency`` s.
    * ``substeps``: kinematic integration substeps per policy step, at least; the env adds
      substeps so that none travels more than 2 cm at ``max_speed`` (the contract's collision
      check spacing).
    * ``max_episode_steps``: episode limit in *policy* steps (truncation); ``None`` derives it
      from the suite's time limit for the vehicle, ``ceil(time_limit × policy_frequency)``.
    * ``longitudinal``: the longitudinal action mode; ``"speed"`` (a target-speed command).
    * ``max_speed``: m/s, target speed at ``a_speed = ±1``; ``None``: the vehicle's cruise speed.
    * ``sensor_range``: m, the range sensors' maximum range; ``None``: 2 vehicle lengths.
    * the range sensors are the ten of :func:`park_env.sim.sensors.default_layout`.
    * ``residual_bound``: residual env: the residual action in [−1, 1] is scaled by this and
      added to the expert's normalised action, so it is the residual's authority as a fraction
      of the action half-range (the action range is [−1, 1]); in (0, 2].
    * ``preview_points``: tracking env: reference points ahead in the observation.
    * ``preview_spacing``: m, arc length between preview points; ``None``: 0.1 vehicle length.
    * ``terminate_on_collision``: end the episode at the first collision.
    * ``track_error_limit``: m, or ``None`` (the default: no limit). A training aid: an
      episode whose distance to its progress point on the expert's reference path (lateral
      and along the path: off it, or behind or past the point, as when driving the wrong way
      or overshooting a stop) exceeds it ends there (terminated, charged the collision
      penalty), so exploration away from the path costs a few steps instead of the rest of
      the episode. Every env id (the free env's reference is the same plan, never observed).
    * ``track_error_along``: with ``track_error_limit``, whether the distance counts the error
      along the path (the default) or the lateral error alone (off the path only: driving the
      wrong way along it is not cut short; what a policy learning from scratch needs while it
      does not yet know which way to drive).
    * ``progress_along_reference``: the free env's step reward (the tracking and residual
      envs always pay it so; the goal envs' ``compute_reward`` ignores it): the progress term
      pays for metres gained along the expert's reference path, as in the tracking env,
      instead of the decrease of the goal distance, and ``wrong_way`` and ``piece_bonus``
      apply. A training aid: the goal distance grows along the forward straight that every
      manoeuvre starts with, so the default progress term charges the first half of the
      expert's own manoeuvre; the reference is never observed.
    * ``observe_curvature_gain``: append the odometry's curvature-gain estimate ĝ
      (:mod:`park_env.sim.odometry`) to the observation as ``10 (ĝ − 1)``, one entry (before
      the residual env's expert action).
    * ``observe_parked_size``: append the parked cars' size, ``parked_width / W`` and
      ``parked_length / L`` (two entries, after the reference features and before the
      curvature gain): scene geometry like the slot length, which the expert's plan depends
      on (where it reverses) and the range sensors see only in part.
    * ``observe_slow_time``: append how long the vehicle has been slow, one entry after the
      parked size: the seconds since its speed was last at least 15 % of ``max_speed``, over
      10 s, at most 1 (0 while it drives). The expert stands at most about 3 s (its steering
      at rest, a full swing); a memoryless policy that stands still with the same
      observation every step cannot tell a halt from that pause.
    * ``goal_needs_stop``: goal envs only (others ignore it): the goal bonus of
      ``compute_reward`` is paid only where the vehicle is also stopped (``info["stopped"]``,
      |v| < the tolerance's ``stopped_speed``), that is once, at the success that ends the
      episode. ``False`` (the default, v0's reward): in every step within the tolerance,
      moving or not, which a policy can farm by driving through the goal box and then
      ending the episode in a collision (results/baselines/README.md).
    * ``goal_reward``: goal envs only (others ignore it): the distance term of
      ``compute_reward``. ``"distance"`` (the default, v0's reward): minus ``progress`` × the
      pose distance to the desired goal in every step, so that every step away costs and an
      episode ended early by a collision costs less than a long careful one. ``"progress"``:
      ``progress`` × the decrease of that distance over the step (potential-based shaping:
      over an episode it sums to the distance closed, whatever the episode's length), from
      ``info["previous_achieved_goal"]``, the pose before the step, which every goal-env step
      info carries so that HER's relabelled goals are rewarded the same way.
    * ``start_share``: (lo, hi), a training curriculum's episode starts: each episode starts
      stopped on the expert's planned path with a share drawn uniformly from [lo, hi] of it
      already driven (:func:`park_env.task.suites.started_along_plan`); ``0 ≤ lo ≤ hi < 1``.
      (0, 0), the default and the benchmark's task: at the scene's start pose.
    * ``start_from``: where ``start_share`` is measured from: ``"start_pose"`` (the default:
      shares of the whole path) or ``"reversing_point"`` (shares of the path after its last
      gear change; with (0, 0) every episode starts stopped at the reversing point, the
      start of the final reverse manoeuvre).
    * ``oversample_outcomes``, ``oversample_share``: a training aid: each episode is drawn,
      with probability ``oversample_share`` (in [0, 1)), from the suite's scenes whose expert
      plan has one of the outcomes ``oversample_outcomes`` (names of ``PLAN_OUTCOMES``, e.g.
      ``["discontinuous", "reduced_speed"]``: the plans that stop to steer or slow down, 23 %
      of ``standard``), and otherwise from the suite as it is. 0 (the default): the suite's
      episodes, no extra draw. Episodes drawn so are planned at their reset (a plan bank does
      not hold them).
    * ``reward``: :class:`RewardWeights`.
    * ``success``: :class:`SuccessTolerance`; ``None``: the suite's tolerance.
    * ``render_width``, ``render_height``: px, size of rendered frames.

    Bounds on what sets the work of a step or an episode (:data:`UPPER_BOUNDS`): e.g.
    ``policy_frequency`` <= 1000 Hz, ``max_speed`` <= 20 m/s, and at most
    :data:`MAX_SUBSTEPS` substeps a step (``max_speed / policy_frequency / 2 cm``), each
    ``ValueError`` naming the value.
    """

    vehicle: str = "romeo-4r"
    suite: str = "standard"
    policy_frequency: float = 10.0
    substeps: int = 1
    max_episode_steps: int | None = None
    longitudinal: Literal["speed"] = "speed"
    max_speed: float | None = None
    sensor_range: float | None = None
    residual_bound: float = 0.25
    preview_points: int = 8
    preview_spacing: float | None = None
    terminate_on_collision: bool = True
    track_error_limit: float | None = None
    track_error_along: bool = True
    progress_along_reference: bool = False
    observe_curvature_gain: bool = False
    observe_parked_size: bool = False
    observe_slow_time: bool = False
    goal_needs_stop: bool = False
    goal_reward: Literal["distance", "progress"] = "distance"
    start_share: tuple[float, float] = (0.0, 0.0)
    start_from: Literal["start_pose", "reversing_point"] = "start_pose"
    oversample_outcomes: tuple[str, ...] = ()
    oversample_share: float = 0.0
    reward: RewardWeights = field(default_factory=RewardWeights)
    success: SuccessTolerance | None = None
    render_width: int = 600
    render_height: int = 300

    def __post_init__(self) -> None:
        check_fields(self)
        vehicle_preset(self.vehicle)  # raises naming an unknown preset
        get_suite(self.suite)  # raises naming an unknown suite
        positive = (
            "policy_frequency",
            "substeps",
            "max_episode_steps",
            "max_speed",
            "sensor_range",
            "preview_points",
            "preview_spacing",
            "track_error_limit",
            "render_width",
            "render_height",
        )
        for name in positive:
            value = getattr(self, name)
            if value is not None:
                require("EnvConfig", name, value, value > 0, "> 0")
        # Upper bounds on what sets an env's work and memory per step and per episode.
        for name, limit in UPPER_BOUNDS.items():
            value = getattr(self, name)
            if value is not None:
                require("EnvConfig", name, value, value <= limit, f"<= {limit}")
        speed = self.vehicle_params.cruise_speed if self.max_speed is None else self.max_speed
        substeps = math.ceil(speed / self.policy_frequency / MAX_SAMPLE_SPACING)
        if max(substeps, self.substeps) > MAX_SUBSTEPS:
            raise ValueError(
                f"EnvConfig: max_speed {speed!r} m/s at policy_frequency "
                f"{self.policy_frequency!r} Hz needs {substeps} substeps of <= "
                f"{MAX_SAMPLE_SPACING} m a step; at most {MAX_SUBSTEPS} (raise policy_frequency "
                "or lower max_speed)"
            )
        low, high = self.start_share
        require(
            "EnvConfig", "start_share", self.start_share, 0 <= low <= high < 1, "0 <= lo <= hi < 1"
        )
        require(
            "EnvConfig",
            "oversample_share",
            self.oversample_share,
            0 <= self.oversample_share < 1,
            "in [0, 1)",
        )
        outcomes = self.oversample_outcomes
        require(
            "EnvConfig",
            "oversample_outcomes",
            outcomes,
            set(outcomes) <= set(PLAN_OUTCOMES) and len(set(outcomes)) == len(outcomes),
            f"distinct names of {list(PLAN_OUTCOMES)}",
        )
        if self.oversample_share > 0:
            require("EnvConfig", "oversample_outcomes", outcomes, bool(outcomes), "given")
        require(
            "EnvConfig",
            "residual_bound",
            self.residual_bound,
            0 < self.residual_bound <= 2,
            "in (0, 2]",
        )

    # -- building ---------------------------------------------------------------------------
    @classmethod
    def from_overrides(
        cls, base: EnvConfig | None = None, overrides: dict[str, Any] | None = None
    ) -> EnvConfig:
        """``base`` (default: ``EnvConfig()``) with the flat ``overrides`` applied.

        ``reward`` and ``success`` may be nested dicts, merged into the base's values (for
        ``success`` on ``None``: into the suite's tolerance).
        """
        base = cls() if base is None else base
        if overrides is not None and not isinstance(overrides, dict):
            raise ValueError(f"config overrides must be a dict, got {overrides!r}")
        overrides = dict(overrides or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise ValueError(f"unknown config key(s) {unknown}; known: {sorted(known)}")
        if "reward" in overrides:
            overrides["reward"] = from_dict(
                RewardWeights, overrides["reward"], base.reward, "config['reward']"
            )
        if isinstance(overrides.get("success"), dict):
            suite_name = overrides.get("suite", base.suite)
            if base.success is not None:
                success_base = base.success
            elif isinstance(suite_name, str):
                success_base = get_suite(suite_name).success
            else:
                success_base = SuccessTolerance()  # the bad suite value is reported below
            overrides["success"] = from_dict(
                SuccessTolerance, overrides["success"], success_base, "config['success']"
            )
        return replace(base, **overrides)

    def to_dict(self) -> dict[str, Any]:
        """Plain-dict form; ``EnvConfig.from_overrides(None, c.to_dict()) == c``."""
        return asdict(self)

    # -- derived values ---------------------------------------------------------------------
    @property
    def vehicle_params(self) -> VehicleParams:
        return vehicle_preset(self.vehicle)

    @property
    def dt(self) -> float:
        """s, duration of one policy step."""
        return 1.0 / self.policy_frequency

    @property
    def sim_dt(self) -> float:
        """s, duration of one integration substep."""
        return self.dt / self.substeps

    def resolved(self) -> ResolvedEnvConfig:
        """A copy with every ``None`` replaced by the value it stands for."""
        if isinstance(self, ResolvedEnvConfig):
            return self
        suite = get_suite(self.suite)
        v = self.vehicle_params
        steps = self.max_episode_steps
        if steps is None:
            steps = math.ceil(suite.time_limit(v) * self.policy_frequency)
        given = {f.name: getattr(self, f.name) for f in fields(EnvConfig)}
        return ResolvedEnvConfig(
            **{
                **given,
                "max_episode_steps": steps,
                "max_speed": v.cruise_speed if self.max_speed is None else self.max_speed,
                "sensor_range": 2.0 * v.length if self.sensor_range is None else self.sensor_range,
                "preview_spacing": (
                    0.1 * v.length if self.preview_spacing is None else self.preview_spacing
                ),
                "success": suite.success if self.success is None else self.success,
            }
        )

    def command_from_action(self, action: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(target speed m/s, steering-rate command rad/s) for actions ``(..., 2)`` in [−1, 1]."""
        a = np.asarray(action, dtype=float)
        if a.shape[-1:] != (2,):
            raise ValueError(f"action must have shape (..., 2), got {a.shape}")
        if not np.all(np.abs(a) <= 1.0):
            raise ValueError(f"action must lie in [-1, 1], got {action!r}")
        v = self.vehicle_params
        max_speed = v.cruise_speed if self.max_speed is None else self.max_speed
        return a[..., 0] * max_speed, a[..., 1] * v.max_steer_rate


# The fields whose None means "derive it from the vehicle or the suite", narrowed to their
# values. Keyword-only and without defaults (``field()``: a bare annotation would inherit the
# base's None), so that a resolved config cannot be built without them.
@dataclass(frozen=True, kw_only=True)
class ResolvedEnvConfig(EnvConfig):
    """An :class:`EnvConfig` with every derived field filled in (:meth:`EnvConfig.resolved`);
    ``None`` in any of them is a ``ValueError`` naming it."""

    max_episode_steps: int = field()
    max_speed: float = field()
    sensor_range: float = field()
    preview_spacing: float = field()
    success: SuccessTolerance = field()


def highway_env_config(config: EnvConfig) -> dict[str, Any]:
    """The one place that speaks highway-env's config dialect (for its viewer and classes).

    Frequencies: highway-env's ``simulation_frequency`` is our policy frequency × substeps;
    ``duration`` is the episode limit in seconds; ``scaling`` is px per metre for its viewer.
    """
    c = config.resolved()
    v = c.vehicle_params
    span = 4.0 * v.length  # show about four vehicle lengths across the frame
    return {
        "policy_frequency": c.policy_frequency,
        "simulation_frequency": c.policy_frequency * c.substeps,
        "duration": c.max_episode_steps / c.policy_frequency,
        "screen_width": c.render_width,
        "screen_height": c.render_height,
        "scaling": c.render_width / span,
        "centering_position": [0.5, 0.5],
        "offscreen_rendering": True,
        "real_time_rendering": False,
    }
