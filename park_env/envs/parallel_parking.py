"""``park_env/ParallelParking-v0``: park a car-like vehicle in a parallel slot.

Description
-----------
The ego vehicle starts stopped on the driving line beside a row of parked cars and must reach
the goal pose in the slot between two of them: rear-axle midpoint at the origin, heading 0,
stopped. The vehicle follows the rear-axle kinematics of the seed paper on highway-env's vehicle
model (:class:`park_env.sim.hw_vehicle.ParkingVehicle` shares the same step), with a steering
angle limit, a steering-rate limit and, in the ``disturbed`` suite, actuator lags and a
wheelbase that differs from the planner's model. Scenes come from a seeded suite
(:mod:`park_env.task.suites`); every scene has a feasible expert plan (the β-spline planner).

Action space
------------
``Box(-1, 1, (2,), float32)``: ``a[0] · v_max`` is the target speed (m/s; negative: reverse;
``v_max`` = config ``max_speed``, default the preset's cruise speed), ``a[1] · φ̇max`` the
steering-rate command (rad/s). The actuator saturates at its physical limits (recorded in the
``steer_rate_sat`` metric). An action outside [−1, 1] or not finite raises ``ValueError``.

Observation space
-----------------
``Box((12 + S,), float32)`` (S = 10 range sensors by default: 22 entries; layout in
:mod:`park_env.envs.batch`, sensors in :mod:`park_env.sim.sensors`). L is the vehicle's length,
W its width, positions are of the rear-axle midpoint in the goal's frame:

=========  ==========================================================  ============
index      observation                                                 bounds
=========  ==========================================================  ============
0, 1       ``x / L``, ``y / L``                                        (−∞, ∞)
2, 3       ``cos θ``, ``sin θ`` (θ the heading)                        [−1, 1]
4          speed ``v / v_max`` (negative: reversing)                   [−1, 1]
5          steering angle ``φ / φmax``                                 [−1, 1]
6          slot length ``/ L``                                         [0, ∞)
7          front gap ``/ L`` (goal pose to the car ahead)              [0, ∞)
8          rear gap ``/ L`` (goal pose to the car behind)              [0, ∞)
9          lateral offset of the driving line ``/ L``                  [0, ∞)
10         street width ``/ L``                                        [0, ∞)
11         kerb gap ``/ W``                                            [0, ∞)
12 … 11+S  range sensor i: ``range / max_range`` (1: nothing in range)  [0, 1]
next 2     with ``config["observe_parked_size"]``: the parked cars'      [0, ∞)
           ``parked_width / W`` and ``parked_length / L``
next       with ``config["observe_slow_time"]``: seconds since the speed   [0, 1]
           was last ≥ 15 % of ``v_max``, ``/ 10 s``, at most 1
next       with ``config["observe_curvature_gain"]``: ``10 (ĝ − 1)``,  (−∞, ∞)
           the odometry's estimate of the plant's curvature gain
           (:mod:`park_env.sim.odometry`; 0 until the vehicle turns)
=========  ==========================================================  ============

Starting state
--------------
Stopped (speed 0, steering 0) at the scene's start pose: on the driving line (``y`` = the
lateral offset), heading 0, ``x`` shifted by the suite's start shift (``standard``: −0.5…0 L
from the plan's own start); the ``disturbed`` suites add start-pose noise. With the training
options ``start_share`` / ``start_from`` (below) it starts stopped on the expert's path instead.

Rewards
-------
Per step: ``progress × (decrease of the goal distance, m)`` where the goal distance is
``|(x, y)| + L/2 · |θ|``; ``− time_penalty × dt``; ``− curvature_change × |Δκ|`` (m⁻¹);
``+ goal_bonus`` on success; ``− collision_penalty`` on a collision; with
``reward.reference_shaping`` > 0 (default 0 here), ``− reference_shaping × e_y × dt`` for the
lateral distance e_y (m) to the expert's reference path. Weights: :class:`RewardWeights`.

Episode end
-----------
Terminated on success (the contract's tolerance: 0.10 m longitudinal, 0.05 m lateral, 2°,
stopped, no collision) or on a collision (``terminate_on_collision``). Truncated after
``max_episode_steps`` policy steps (default from the suite's time limit:
``ceil(time_limit × policy_frequency)``; 10 Hz policy).

Info
----
``is_success`` and ``collided`` (during this step) every step; at the episode end every
metric of the contract (``success``, ``collision``, ``time``, ``path_length``, ``stops``,
``dry_steer``, ``max_curv_rate``, ``steer_rate_sat``, ``track_err`` {max, rms}, ``final_err``
{long, lat, heading}; definitions in ``docs/metrics.md``). ``reset`` returns the episode
spec and the expert plan in its info.

Arguments
---------
``gym.make("park_env/ParallelParking-v0", config={...}, render_mode=None|"rgb_array"|"human")``;
``config`` keys are those of :class:`park_env.envs.config.EnvConfig`, nested dicts for
``reward`` and ``success``. ``reset(options={"episode": EpisodeSpec})`` replays a given episode.
For training curricula, ``config["start_share"] = (lo, hi)`` starts each sampled episode on the
expert's path with a share in [lo, hi] of it driven (default (0, 0): the scene's start pose);
``config["start_from"] = "reversing_point"`` measures the share from the path's last gear change.

Version history
---------------
* v0: initial version; the opt-in ``observe_curvature_gain`` entry came later (off by
  default: the default observation is unchanged).
* v0, later: the opt-in ``observe_parked_size`` entries (off by default: the default
  observation is unchanged). The expert's reversing point depends on the parked cars' size,
  which the other entries do not give (from them alone a network predicts it to 0.13 L,
  median; with the size to 0.03 L: results/baselines/reversing_point.md).
* v0, later: the opt-in ``observe_slow_time`` entry (off by default: the default observation
  is unchanged): how long the vehicle has been slow, so that a policy at a standstill need not
  see the same observation every step (docs/envs.md).
* v0, later: the observation space declares finite bounds where they are known
  (:meth:`park_env.envs.batch.ParkingBatch.observation_bounds`); the observations are unchanged,
  so the id keeps its version (docs/reliability.md#observation-bounds).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec

from park_env.envs.batch import FREE, BatchState, ParkingBatch, TaskParams, Variant
from park_env.envs.config import EnvConfig
from park_env.plan_bank import PlanBank
from park_env.sim.kinematics import HEADING, STEER, X, Y
from park_env.task.suites import EpisodeSpec, sample_episode, started_along_plan
from park_env.viz.render import RENDER_MODES, ParkingRenderer

RESET_OPTIONS = ("episode",)


def check_action(action: Any, shape: tuple[int, ...] = (2,)) -> np.ndarray:
    """The action as a float array of ``shape``, or ``ValueError`` naming what is wrong."""
    a = np.asarray(action, dtype=float)
    if a.shape != shape:
        raise ValueError(f"action must have shape {shape}, got {a.shape}: {action!r}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"action must be finite, got {action!r}")
    if np.any(np.abs(a) > 1.0):
        raise ValueError(f"action must lie in [-1, 1], got {action!r}")
    return a


def draw_episode(
    rng: np.random.Generator,
    config: EnvConfig,
    options: dict[str, Any] | None,
    bank: PlanBank | None = None,
) -> EpisodeSpec:
    """The next episode: ``options["episode"]`` if given (as it is), else one sampled from the
    suite (read from ``bank`` where it holds the generator's state: the same episode; with
    ``config.oversample_share``, from the scenes of ``config.oversample_outcomes`` that often)
    and, with a curriculum's ``config.start_share``, started along its plan."""
    options = options or {}
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise ValueError(f"unknown reset option(s) {unknown}; known: {list(RESET_OPTIONS)}")
    episode = options.get("episode")
    if episode is None:
        # No extra draw without oversampling: the benchmark's episodes stay as they were.
        focused = config.oversample_share > 0 and rng.uniform() < config.oversample_share
        if focused:
            episode = sample_episode(rng, config.vehicle, config.suite, config.oversample_outcomes)
        else:
            episode = bank.draw(rng) if bank is not None else None
            if episode is None:
                episode = sample_episode(rng, config.vehicle, config.suite)
        low, high = config.start_share
        from_reversing_point = config.start_from == "reversing_point"
        if high > 0:  # no draw otherwise: the benchmark's episodes stay as they were
            share = float(rng.uniform(low, high))
            episode = started_along_plan(episode, share, from_reversing_point)
        elif from_reversing_point:
            episode = started_along_plan(episode, 0.0, from_reversing_point)
        return episode
    if not isinstance(episode, EpisodeSpec):
        raise ValueError(f"options['episode'] must be an EpisodeSpec, got {episode!r}")
    return episode


def with_episode_limit(spec: EnvSpec | None, steps: int) -> EnvSpec | None:
    """``spec`` saying ``max_episode_steps = steps``: the limit an env truncates at itself,
    which its config sets (suite, vehicle, policy frequency), not its id."""
    return None if spec is None else dataclasses.replace(spec, max_episode_steps=steps)


class ParallelParkingEnv(gym.Env[np.ndarray, np.ndarray]):
    """Free parallel parking (see the module docstring)."""

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10}  # noqa: RUF012
    variant: ClassVar[Variant] = FREE

    def __init__(self, config: dict[str, Any] | None = None, render_mode: str | None = None):
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode must be one of {RENDER_MODES} or None, got {render_mode!r}"
            )
        self.config = self.variant.config(config)
        self.batch = ParkingBatch(1, self.variant, self.config)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": round(self.config.policy_frequency)}
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        self.observation_space = spaces.Box(*self.batch.observation_bounds(), dtype=np.float32)
        self.episode: EpisodeSpec | None = None
        self._trace: list[tuple[float, float]] = []
        self._ended = False  # the episode terminated or was truncated: reset() comes next
        self._renderer: ParkingRenderer | None = None

    @property
    def spec(self) -> EnvSpec | None:
        """The spec ``gym.make`` set, with ``max_episode_steps`` this env's episode limit."""
        return with_episode_limit(self.__dict__.get("_spec"), self.task.max_episode_steps)

    @spec.setter
    def spec(self, spec: EnvSpec | None) -> None:
        self.__dict__["_spec"] = spec

    @property
    def task(self) -> TaskParams:
        return self.batch.task

    @property
    def state(self) -> BatchState:
        return self.batch.state

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        episode = draw_episode(self.np_random, self.config, options)
        self.episode = episode
        self.batch.reset(np.array([0]), [episode])
        self._ended = False
        self._trace = [(episode.start_pose[0], episode.start_pose[1])]
        info = {"is_success": False, "episode_spec": episode.to_dict(), "plan": episode.plan}
        return self.batch.observe()[0], info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.episode is None:
            raise RuntimeError("call reset() before step()")
        if self._ended:  # a step past the end would pay the end's reward again
            raise RuntimeError(
                f"the episode ended (terminated or truncated) after {len(self._trace) - 1} "
                "steps; call reset() before step()"
            )
        a = check_action(action)
        out = self.batch.step(a[None, :])
        self._ended = bool(out.terminated[0] or out.truncated[0])
        k = self.state.kin[0]
        self._trace.append((float(k[X]), float(k[Y])))
        info = self.batch.step_infos(out)[0]
        if self.render_mode == "human":
            self.render()
        return (
            self.batch.observe()[0],
            float(out.reward[0]),
            bool(out.terminated[0]),
            bool(out.truncated[0]),
            info,
        )

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to make()")
            return None
        if self.episode is None:
            raise RuntimeError("call reset() before render()")
        if self._renderer is None:
            self._renderer = ParkingRenderer(
                self.render_mode, self.config.render_width, self.config.render_height
            )
        k = self.state.kin[0]
        plan_path = self.episode.plan.path
        reference = None if plan_path is None else np.stack([plan_path.x, plan_path.y], axis=1)
        return self._renderer.render(
            self.episode.scene,
            np.array([k[X], k[Y], k[HEADING]]),
            float(k[STEER]),
            reference_xy=reference,
            trace_xy=np.array(self._trace),
            vehicle=self.episode.plant_vehicle,
        )

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
