"""The closed-loop expert: the seed's plan tracked, re-planned from the current pose when off it.

Not the seed's method (the ``expert`` is, open loop) but what a parking assistant adds to it.
The agent starts on the episode's plan and tracks it as the expert does; it re-plans from where
it stands, stopped, when

* **tracking**: the lateral or heading error to its current plan passes
  :attr:`ReplanRules.lateral_error` (× W) or :attr:`ReplanRules.heading_error` while it drives;
  it brakes to rest first, holding the steering;
* **clearance**: the footprint, carried along the next :attr:`ReplanRules.lookahead` (× L)
  of the plan with the lateral and heading error it has now, would touch an obstacle of the
  scene (the vehicle sees the parked cars and the kerb), or, once a lag is measured, would come
  nearer than :attr:`ReplanRules.clearance_near` (× W) to one with less than
  :attr:`ReplanRules.clearance_share` of the plan's own clearance there; it brakes to rest
  first;
* **reach**: the rest of its plan asks for more curvature than the steering reaches with the
  wheelbase the odometry now estimates (by more than :attr:`ReplanRules.reach_margin`); it
  brakes to rest first;
* **move end**: a move ends (the tracker at rest at a stop of the plan) farther from where the
  plan put that stop than :attr:`ReplanRules.end_lateral_error` across the path or
  :attr:`ReplanRules.end_along_error` along it (both × W; on a curve, a stop-and-steer
  point, the lateral bound holds along it too), or turned by more than
  :attr:`ReplanRules.end_heading_error` (an overshoot along a straight is left to the next
  move: re-planning it would only move the stop back and forth; so is a stop on the driving
  line, where the one-shot re-plan would be the plan it has);
* **correction**: the plan is finished and the vehicle stopped outside the success tolerance.

A re-plan (:func:`plan_from_pose`) is, in this order: the one-shot plan from the driving line
where the vehicle stands on it (within :data:`ON_LINE`), driven at most at
:attr:`ReplanRules.speed_share` × v_ini; the shortest direct S-curve and straight to the goal
(:func:`park_env.core.correction.plan_direct`), or the multi-move planner from the pose, each
planned at ``speed_share`` × v_ini (or the lag-capped speed, below) and else at v_thr; once a
lag is measured, multi-move plans at v_thr only. A re-plan creeps into its stops at the
tracker's creep share of v_thr whatever its speed: multi-move plans stop a centimetre or two
from the parked cars, and a stop arrived at faster ends farther from where it was commanded.
A re-plan starts at rest: the vehicle steers to its first curvature before it drives.
It plans for a vehicle with :attr:`ReplanRules.plan_margin` × the wheelbase the odometry
estimates, ``l / ĝ`` (the env's ``observe_curvature_gain`` entry), and tracks with ``l / ĝ``;
it knows nothing else of the
plant (no lags, no true wheelbase). Where no plan is found it drives on with the
plan it has. At most :attr:`ReplanRules.max_replans` re-plans per episode.

Every plan driven is recorded (:attr:`ReplanAgent.plans`: the control step it began at, what
triggered it, its path and speed) and written to the trajectory log (``agent_plan_*`` arrays,
``meta["agent_plans"]``; :mod:`agents.logs`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from agents.adaptive import odometry_wheelbase
from agents.base import DEFAULT_VEHICLE, DrivenPlan, actuator_of, state_from_observation
from agents.expert import TrackingAgent
from park_env.core.correction import plan_direct
from park_env.core.geometry import wrap_angle
from park_env.core.multi_move import SEARCH_STAGES, plan_multi_move
from park_env.core.path import PathSamples
from park_env.core.planner import Plan, PlannerConfig, plan_parking
from park_env.core.scene import Scene, SceneParams, build_scene
from park_env.envs.config import EnvConfig, ResolvedEnvConfig
from park_env.task.tracking import ReferenceBatch, TrackerParams, TrackerState, track
from park_env.task.tracking_kernels import remaining_row

# (× W, rad): a pose this near the driving line plans one shot from the line, as the expert
# starts from a noisy start pose (the disturbed suite's noise std is 0.02 W, 1°).
ON_LINE = (0.08, math.radians(3.0))
MIN_LAG_SIGNAL = 0.01  # Σ e² over the fit, × the command scale²: below it no lag is estimated
LIMIT_SHARE = 0.99  # a step that changed the response by this share of its rate limit is left out


@dataclass(frozen=True)
class ReplanRules:
    """When the closed-loop expert re-plans (lengths × the vehicle's width W, angles in rad)."""

    lateral_error: float = 0.15  # × W: tracking error that stops the vehicle to re-plan
    heading_error: float = math.radians(8.0)
    end_lateral_error: float = 0.04  # × W: a move that ends this far across its path re-plans
    end_along_error: float = 0.25  # × W: ... or this far along it where it stops on a straight
    end_heading_error: float = math.radians(2.0)
    speed_share: float = 0.7  # re-planned one-shot manoeuvres are driven at ≤ this × v_ini
    # Re-plans are made for this × the estimated wheelbase: their curvature leaves the tracker's
    # feedback that share of the steering's reach.
    plan_margin: float = 1.05
    # × L: the speed is capped (not below v_thr) so that the vehicle drives at most this far in
    # the longest time constant it has measured of its steering and speed response.
    lag_travel: float = 0.05
    lookahead: float = 0.3  # × L: how far along its plan the clearance trigger looks
    # With a lag measured, the clearance trigger also fires where the carried footprint comes
    # nearer than clearance_near (× W) to an obstacle and keeps less than clearance_share of
    # the plan's own clearance there: a lagged steering meets the plan's curvature late, so the
    # error grows on ahead. (Without a lag the error is the tracker's own transient, which it
    # takes out: the rule would stop undisturbed episodes.)
    clearance_share: float = 0.5
    clearance_near: float = 0.1
    reach_margin: float = 0.01  # share of κmax: plans this far beyond the steering's reach re-plan
    max_replans: int = 12

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"ReplanRules.{f.name} must be a number, got {value!r}")
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"ReplanRules.{f.name} must be finite and > 0, got {value!r}")


class LagEstimate:
    """The first-order time constant τ of a response y to a command c held over each control
    step, from the errors before and after the step: e_after = e^(−dt/τ) · e_before, fitted by
    least squares over the steps where the response was not at a rate limit. 0 (no lag) until
    the errors carry :data:`MIN_LAG_SIGNAL` of signal, and for a response that meets its command
    within a step."""

    def __init__(self, dt: float, scale: float) -> None:
        self.dt, self.scale = dt, scale  # scale: a typical command size (rad, m/s)
        self.cross = self.square = 0.0

    def add(self, before: float, after: float) -> None:
        self.cross += before * after
        self.square += before * before

    @property
    def time_constant(self) -> float:
        if self.square < MIN_LAG_SIGNAL * self.scale**2:
            return 0.0
        decay = min(max(self.cross / self.square, 0.0), 0.999)
        return 0.0 if decay < 1e-6 else -self.dt / math.log(decay)


def scene_at(scene: Scene, pose: tuple[float, float, float], wheelbase: float) -> Scene:
    """``scene`` started at ``pose`` (stopped) for its vehicle with ``wheelbase`` (m)."""
    params = SceneParams.from_dict(
        {**scene.to_dict(), "start_x": pose[0], "start_y": pose[1], "start_heading": pose[2]}
    )
    return build_scene(scene.vehicle.with_changes(wheelbase=wheelbase), params)


def plan_from_pose(
    scene: Scene,
    pose: tuple[float, float, float],
    wheelbase: float,
    speed_share: float = 1.0,
    drive_speed: float | None = None,
) -> tuple[PathSamples, float, str] | None:
    """A plan from ``pose`` to the goal of ``scene`` for a vehicle of ``wheelbase``: its path,
    speed (m/s) and kind (``direct``, ``one_shot`` or ``multi_move``), or None (module
    docstring); a one-shot plan's speed is capped at ``speed_share`` × v_ini (not below v_thr).
    A pose that overlaps an obstacle has no plan."""
    try:
        here = scene_at(scene, pose, wheelbase)
    except ValueError:  # the pose touches an obstacle: no planner starts there
        return None
    if near_line(scene, pose):
        on_line = scene_at(scene, (pose[0], scene.lateral_offset, 0.0), wheelbase)  # free:
        plan = plan_parking(on_line, PlannerConfig(multi_move=False))  # the line clears the cars
        if plan.feasible:
            path, speed = _path_of(plan)
            v = scene.vehicle
            return path, min(speed, max(v.min_speed, speed_share * v.cruise_speed)), "one_shot"
    v = here.vehicle
    slow = v.min_speed  # the shortest clothoids
    fast = min(v.cruise_speed, speed_share * v.cruise_speed, drive_speed or slow)
    speeds = tuple(dict.fromkeys((max(slow, fast), slow)))
    for speed in speeds:
        direct = plan_direct(here, speed)
        if direct.feasible and direct.path is not None:
            return direct.path, speed, "direct"
    # With a lag measured (drive_speed below v_ini), the stops a centimetre or two from the
    # parked cars are arrived at from v_thr only.
    lagged = drive_speed is not None and drive_speed < v.cruise_speed
    for stage in SEARCH_STAGES:  # continuous moves at either speed before stop-and-steer
        for speed in (slow,) if lagged else speeds:
            multi = plan_multi_move(here, speed, (stage,))
            if multi.feasible and multi.path is not None:
                return multi.path, speed, "multi_move"
    return None


def near_line(scene: Scene, pose: tuple[float, float, float]) -> bool:
    """Whether ``pose`` is within :data:`ON_LINE` of the driving line at heading 0."""
    lateral, heading = ON_LINE
    return bool(
        abs(pose[1] - scene.lateral_offset) <= lateral * scene.vehicle.width
        and abs(pose[2]) <= heading
    )


def coast_distance(speed: float, lag: float, max_accel: float) -> float:
    """m: how far a first-order speed lag ``lag`` (s) limited to ``max_accel`` (m/s²) rolls
    from ``speed`` (m/s) once the command drops to 0: at the limit down to ``max_accel`` ×
    ``lag``, then the lag's exponential approach (``speed`` × ``lag`` below that speed)."""
    knee = max_accel * lag
    if speed <= knee:
        return speed * lag
    return (speed**2 - knee**2) / (2 * max_accel) + knee * lag


def suffix_reach(path: PathSamples) -> np.ndarray:
    """The largest |curvature| of ``path`` from each sample to its end (m⁻¹)."""
    return np.maximum.accumulate(np.abs(path.curvature)[::-1])[::-1].copy()


def _path_of(plan: Plan) -> tuple[PathSamples, float]:
    assert plan.path is not None and plan.speed is not None
    return plan.path, plan.speed


class ReplanAgent(TrackingAgent):
    """The expert with closed-loop re-planning (module docstring)."""

    name = "replan"

    def __init__(
        self,
        vehicle: str = DEFAULT_VEHICLE,
        rules: ReplanRules | None = None,
        tracker: TrackerParams | None = None,
    ) -> None:
        super().__init__(vehicle, tracker)
        self.rules = rules or ReplanRules()
        self.plans: list[DrivenPlan] = []
        self._scene: Scene | None = None
        self._step = 0
        self._attempts = 0  # re-plans tried this episode, found or not
        self._stopping: str | None = None  # the trigger it brakes for
        self._aligning = False  # a re-plan found: steering at rest to its first curvature
        self._reach = np.zeros(1)  # the current plan's largest |κ| from each sample to its end

    @property
    def env_config(self) -> dict[str, Any]:
        return {"observe_curvature_gain": True}

    def wheelbase(self, observation: Any, config: EnvConfig) -> float:
        return odometry_wheelbase(observation, config)

    def reset(self, observation: Any, info: dict[str, Any]) -> None:
        super().reset(observation, info)
        plan: Plan = info["plan"]
        self._scene = plan.scene
        self._step = 0
        self._attempts = 0
        self._stopping = None
        self._aligning = False
        path, speed = self.reference(plan)
        kind = plan.outcome.value if plan.outcome else ""
        wheelbase = plan.scene.vehicle.wheelbase
        self.plans = [DrivenPlan(0, "initial", kind, path, speed, wheelbase)]
        self._reach = suffix_reach(path)
        self._plan_speed = speed
        assert self._config is not None
        v, dt = self._config.vehicle_params, self._config.dt
        self._steer_lag = LagEstimate(dt, v.max_steer)
        self._speed_lag = LagEstimate(dt, v.cruise_speed)
        self._last: tuple[np.ndarray, float, float] | None = None  # state, speed cmd, angle cmd

    def driven_plans(self) -> list[DrivenPlan]:
        return list(self.plans)

    def act(self, observation: Any) -> np.ndarray:
        if self._config is None or self._reference is None or self._scene is None:
            raise RuntimeError(f"{self.name}: call reset() before act()")
        self._step += 1
        config = self._config
        v = config.vehicle_params
        state = state_from_observation(observation, config)
        self._measure_lags(state)
        speed, rate = self._decide(state, self.wheelbase(observation, config))
        angle = float(
            np.clip(self._angle_command(state) + rate * config.dt, -v.max_steer, v.max_steer)
        )
        self._last = (state, speed, angle)
        action = np.array([speed / config.max_speed, rate / v.max_steer_rate])
        return np.clip(action, -1.0, 1.0)

    def lag_estimates(self) -> tuple[float, float]:
        """s: the steering's and the speed's time constants measured so far this episode."""
        return self._steer_lag.time_constant, self._speed_lag.time_constant

    def drive_speed(self) -> float:
        """m/s: the speed cap from the measured lags (v_ini without lag, never below v_thr)."""
        assert self._config is not None
        v = self._config.vehicle_params
        lag = max(self.lag_estimates())
        if lag <= 0:
            return v.cruise_speed
        return min(v.cruise_speed, max(v.min_speed, self.rules.lag_travel * v.length / lag))

    def _angle_command(self, state: np.ndarray) -> float:
        """rad: the commanded steering angle the last step ended with (the measured angle at
        the start of the episode)."""
        return float(state[4]) if self._last is None else self._last[2]

    def _measure_lags(self, state: np.ndarray) -> None:
        """Add the last step's responses to the lag estimates (steps at a rate limit left out)."""
        if self._last is None:
            return
        assert self._config is not None
        config = self._config
        v, dt = config.vehicle_params, config.dt
        before, speed_command, angle_command = self._last
        if abs(state[4] - before[4]) < LIMIT_SHARE * v.max_steer_rate * dt:
            self._steer_lag.add(angle_command - before[4], angle_command - state[4])
        if abs(state[3] - before[3]) < LIMIT_SHARE * actuator_of(config).max_accel * dt:
            self._speed_lag.add(speed_command - before[3], speed_command - state[3])

    def _decide(self, state: np.ndarray, wheelbase: float) -> tuple[float, float]:
        """The speed (m/s) and steering-rate (rad/s) commands for ``state``."""
        assert self._config is not None and self._reference is not None
        assert self._scene is not None
        config = self._config
        v = config.vehicle_params
        at_rest = abs(state[3]) < self.tracker_params.rest_speed
        self._reference.speed[0] = min(self._plan_speed, self.drive_speed())
        params = self._params_now()
        if self._stopping is not None:
            if not at_rest:
                return 0.0, 0.0  # brake, holding the steering
            stopped_for = self._stopping
            self._stopping = None
            self._replan(state, wheelbase, stopped_for)
        align = self._align_rate(state, wheelbase)
        if align is not None:
            return 0.0, align
        before = self._tracker
        speed, rate, after, errors = track(
            state[None, :],
            self._reference,
            before,
            wheelbase,
            v.max_steer,
            v.max_steer_rate,
            actuator_of(config).max_accel,
            params,
        )
        rules, width = self.rules, v.width
        can_replan = self._attempts < rules.max_replans
        moving = not at_rest and not after.done[0]
        reach = math.tan(v.max_steer) / wheelbase * (1 + rules.reach_margin)
        if can_replan and moving:
            if (
                abs(errors.lateral[0]) > rules.lateral_error * width
                or abs(errors.heading[0]) > rules.heading_error
            ):
                self._stopping = "tracking"
            elif self._reach[int(after.index[0])] > reach:
                self._stopping = "reach"
            elif self._heading_for_contact(
                int(after.index[0]), float(errors.lateral[0]), float(errors.heading[0])
            ):
                self._stopping = "clearance"
            if self._stopping is not None:
                return 0.0, 0.0
        trigger = None
        if after.piece[0] > before.piece[0] or (after.done[0] and not before.done[0]):
            end = int(self._reference.piece_end[0, before.piece[0]])
            pose = (float(state[0]), float(state[1]), float(state[2]))
            if not after.done[0] and self._off_by(state, end) and not near_line(self._scene, pose):
                trigger = "move_end"
        if after.done[0] and not self._parked(state, config):
            trigger = "correction"
        if trigger is not None and can_replan and self._replan(state, wheelbase, trigger):
            align = self._align_rate(state, wheelbase)
            if align is not None:
                return 0.0, align
            speed, rate, self._tracker, errors = track(
                state[None, :],
                self._reference,
                self._tracker,
                wheelbase,
                v.max_steer,
                v.max_steer_rate,
                actuator_of(config).max_accel,
                self._params_now(),
            )
        else:
            self._tracker = after
        return self._lead_stop(float(speed[0]), float(state[3]), float(errors.along[0])), float(
            rate[0]
        )

    def _align_rate(self, state: np.ndarray, wheelbase: float) -> float | None:
        """rad/s: after a re-plan, the steering rate, at rest, that turns the commanded angle to
        the new plan's first curvature; None once the measured angle is there too (a lagged
        steering follows its command late), and for a plan already aligned. A re-plan starts
        where the vehicle stopped, with its wheels wherever they were: driven off at once, it
        would leave its path (often a centimetre from a parked car) turning."""
        if not self._aligning:
            return None
        assert self._config is not None and self._reference is not None
        v, dt = self._config.vehicle_params, self._config.dt
        kappa = float(self._reference.curvature[0, 0])
        target = float(np.clip(math.atan(kappa * wheelbase), -v.max_steer, v.max_steer))
        tolerance = self.tracker_params.steer_tolerance
        command = self._angle_command(state)
        if abs(state[4] - target) <= tolerance and abs(command - target) <= tolerance:
            self._aligning = False
            return None
        return float(np.clip((target - command) / dt, -v.max_steer_rate, v.max_steer_rate))

    def _params_now(self) -> TrackerParams:
        """The tracker's parameters for the current plan: the episode's plan is tracked as the
        expert tracks it; a re-plan creeps at the creep share of v_thr (see the module
        docstring)."""
        assert self._reference is not None and self._config is not None
        if len(self.plans) == 1:
            return self.tracker_params
        share = self.tracker_params.creep_fraction
        slow = self._config.vehicle_params.min_speed
        return replace(
            self.tracker_params,
            creep_fraction=share * min(1.0, slow / float(self._reference.speed[0])),
        )

    def _lead_stop(self, command: float, speed: float, along: float) -> float:
        """``command``, or 0 where the vehicle, with the speed lag it has measured, would coast
        past the end of the current piece if the stop were commanded a control step later
        (:func:`coast_distance`; the tracker creeps the rest of a stop commanded early)."""
        ref, tracker, config = self._reference, self._tracker, self._config
        assert ref is not None and config is not None
        lag = self._speed_lag.time_constant
        creep = self._params_now().creep_fraction * float(ref.speed[0])
        if command == 0 or lag <= 0 or abs(speed) <= 2 * creep:  # creeping: a short coast
            return command
        i, end = int(tracker.index[0]), int(ref.piece_end[0, tracker.piece[0]])
        remaining = remaining_row(ref.s[0], end, i, float(ref.direction[0, i]), along)
        coast = coast_distance(abs(speed), lag, actuator_of(config).max_accel)
        return 0.0 if remaining - abs(speed) * config.dt <= coast else command

    # -- helpers ----------------------------------------------------------------------------
    def _off_by(self, state: np.ndarray, sample: int) -> bool:
        ref = self._reference
        assert ref is not None and self._config is not None
        dx, dy = state[0] - ref.x[0, sample], state[1] - ref.y[0, sample]
        h = ref.heading[0, sample]
        along, across = dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h)
        heading = abs(float(wrap_angle(state[2] - h)))
        width, rules = self._config.vehicle_params.width, self.rules
        on_curve = abs(ref.curvature[0, sample]) > 1e-9
        along_bound = rules.end_lateral_error if on_curve else rules.end_along_error
        return bool(
            abs(across) > rules.end_lateral_error * width
            or abs(along) > along_bound * width
            or heading > rules.end_heading_error
        )

    def _heading_for_contact(self, index: int, lateral: float, heading: float) -> bool:
        """Whether the plan's next ``lookahead`` metres, carried with the pose error the vehicle
        has now (``lateral`` m across the path, ``heading`` rad), bring the footprint into
        contact with an obstacle, or, with a lag measured, near one with less than
        ``clearance_share`` of the plan's own clearance left there."""
        ref, scene, rules = self._reference, self._scene, self.rules
        assert ref is not None and scene is not None
        ahead = ref.s[0, index] + rules.lookahead * scene.vehicle.length
        stop = int(np.searchsorted(ref.s[0], ahead, side="right"))
        h = ref.heading[0, index:stop]
        if not len(h):
            return False
        x, y = ref.x[0, index:stop], ref.y[0, index:stop]
        carried = np.stack([x - lateral * np.sin(h), y + lateral * np.cos(h), h + heading], axis=1)
        if scene.path_collides(carried):
            return True
        if max(self.lag_estimates()) <= 0:
            return False
        left = scene.clearance(carried)
        near = left < rules.clearance_near * scene.vehicle.width
        if not np.any(near):
            return False
        planned = scene.clearance(np.stack([x[near], y[near], h[near]], axis=1))
        return bool(np.any(left[near] < rules.clearance_share * planned))

    def _parked(self, state: np.ndarray, config: ResolvedEnvConfig) -> bool:
        tol = config.success  # the suite's tolerance (every suite keeps the contract's)
        heading = abs(float(wrap_angle(state[2])))
        return bool(
            abs(state[0]) <= tol.longitudinal
            and abs(state[1]) <= tol.lateral
            and heading <= tol.heading
        )

    def _replan(self, state: np.ndarray, wheelbase: float, trigger: str) -> bool:
        """Re-plan from the stopped ``state``; False (the plan kept) where none is found."""
        assert self._scene is not None
        self._attempts += 1
        pose = (float(state[0]), float(state[1]), float(state[2]))
        planned_for = wheelbase * self.rules.plan_margin
        found = plan_from_pose(
            self._scene, pose, planned_for, self.rules.speed_share, self.drive_speed()
        )
        if found is None:
            return False
        path, speed, kind = found
        self._plan_speed = speed
        self._reference = ReferenceBatch.from_paths([path], [min(speed, self.drive_speed())])
        self._tracker = TrackerState.start(1)
        self._reach = suffix_reach(path)
        self._aligning = True
        self.plans.append(DrivenPlan(self._step - 1, trigger, kind, path, speed, planned_for))
        return True
