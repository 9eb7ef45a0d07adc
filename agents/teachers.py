"""The teachers that label states for behaviour cloning (:mod:`agents.bc`), one per batched env.

* :class:`ExpertLabeller`: the path tracker of :mod:`park_env.task.tracking` following the
  episode's plan, the controller that drives the residual env and
  :class:`agents.expert.ExpertAgent`. It runs beside the env with its own tracker progress, so it
  labels any state with its action: the expert's own rollouts and the states a cloned policy
  visits (DAgger).
* :class:`ReplanLabeller` (free env): the same tracker while the vehicle keeps to the plan; where
  it leaves the plan (the tracking error of the closed-loop expert's re-plan rule) or stands
  still outside the goal's tolerance near the goal (:data:`CORRECTION_RADIUS`) or at the plan's
  end, the closed-loop expert of
  :mod:`agents.replan` takes that scene over for the rest of the episode and re-plans from where
  the vehicle stands: a direct S-curve to the goal, one shot from the driving line or several
  moves. The tracker alone labels such states "back to the plan" or "stand": a clone that
  stops 6 cm beside the goal is taught to stay there. The re-planner labels them with a way to the
  goal from there, the corrections that no demonstration of the plan shows (in the free recipe
  this made the clones worse: results/baselines/README.md).
* :class:`PlantWheelbaseTeacher` (residual env, where the expert already drives): the
  *privileged* residual that turns the expert's steering command into the one the same tracker
  gives when it knows the plant's true wheelbase — information the policy does not observe (it
  may observe an estimate, ``observe_curvature_gain``).

Every teacher has ``restart(index)`` (new episodes in those scenes) and ``actions()`` (the
``(N, 2)`` normalised labels of the current states; called once per env step).
"""

from __future__ import annotations

import typing
from typing import Any

import numpy as np

from agents.base import state_from_observation
from agents.replan import ReplanAgent, ReplanRules
from agents.train_config import BCConfig
from park_env.envs.batch import track_expert
from park_env.envs.config import EnvConfig, ResolvedEnvConfig
from park_env.envs.vector import ParkingVecEnv
from park_env.sim.kinematics import SPEED
from park_env.task.metrics import tolerance_array, within_pose_tolerance
from park_env.task.tracking import TrackerParams, TrackerState, TrackingErrors, track

TEACHERS: tuple[str, ...] = typing.get_args(typing.get_type_hints(BCConfig)["teacher"])
# × L: the re-planning teacher corrects a vehicle at rest this near the goal and not parked
# (a one-shot plan stops nowhere else this near it; the clones stop 5–12 cm beside it).
CORRECTION_RADIUS = 0.15


class ExpertLabeller:
    """The expert tracker's normalised action for every scene of a batched env."""

    def __init__(self, env: ParkingVecEnv, params: TrackerParams | None = None) -> None:
        self.env = env
        self.params = params or TrackerParams()
        self.tracker = TrackerState.start(env.num_envs)
        self.errors: TrackingErrors | None = None  # of the last labelled states

    def restart(self, index: np.ndarray) -> None:
        """New episodes in the scenes ``index``: their trackers start at the path's beginning."""
        self.tracker.index[index] = 0
        self.tracker.piece[index] = 0
        self.tracker.done[index] = False

    def _synced(self, env_progress: TrackerState, direction: np.ndarray) -> TrackerState:
        """The expert's progress, moved on to the env's piece where the vehicle has already
        changed gear into it (the env follows a driver onto the next piece once it moves in
        that piece's direction). Without this, a policy that reversed a few millimetres short
        of the expert's 5 mm arrival tolerance gets "creep forward" labels on observations
        that show the reverse piece, and the clone learns to stall at the gear change."""
        own = self.tracker
        rows = np.arange(len(own.index))
        own_direction = direction[rows, own.index]
        env_direction = direction[rows, env_progress.index]
        adopt = (env_progress.piece > own.piece) & (env_direction != own_direction)
        return TrackerState(
            np.where(adopt, env_progress.index, own.index),
            np.where(adopt, env_progress.piece, own.piece),
            own.done,
        )

    def actions(self) -> np.ndarray:
        """``(N, 2)`` expert actions in [−1, 1] for the current states (advances the trackers)."""
        batch = self.env.scenes.batch
        state, task = batch.state, batch.task
        assert state.reference is not None, "reset the env first"
        v = task.vehicle
        accel = np.array([a.max_accel for a in state.actuators])
        speed, rate, self.tracker, self.errors = track(
            state.kin,
            state.reference,
            self._synced(state.tracker, state.reference.direction),
            v.wheelbase,
            v.max_steer,
            v.max_steer_rate,
            accel,
            self.params,
        )
        action = np.stack([speed / task.max_speed, rate / v.max_steer_rate], axis=1)
        return np.clip(action, -1.0, 1.0)


class PlantWheelbaseTeacher:
    """Residual env: the residual toward the expert tracker that knows the plant's wheelbase.

    While the vehicle moves, the steering entry is the difference between the tracker's
    steering-rate command with each scene's plant wheelbase and with the model's (the
    expert's), both from the expert's own progress, in units of the residual bound (clipped to
    [−1, 1]). At rest it is 0: there the expert waits until the steering matches its own
    target curvature before it sets off, and a correction held against that target would keep
    it waiting. The speed entry is always 0 (the expert keeps the speed).

    ``estimated``: use the odometry's wheelbase estimate ``l / ĝ`` (the env's
    ``observe_curvature_gain``) instead of the true one — an adaptive tracker, not privileged.
    """

    def __init__(self, env: ParkingVecEnv, estimated: bool = False) -> None:
        if estimated and env.scenes.batch.state.curvature_gain is None:
            raise ValueError("estimated=True needs the env's observe_curvature_gain")
        self.env = env
        self.estimated = estimated  # the odometry's estimate l / ĝ instead of the true wheelbase

    def restart(self, index: np.ndarray) -> None:
        """Nothing to restart: the teacher reads the env's expert progress."""

    def actions(self) -> np.ndarray:
        """``(N, 2)`` residual labels in [−1, 1] for the current states."""
        batch = self.env.scenes.batch
        state, task = batch.state, batch.task
        if state.reference is None or any(ep is None for ep in state.episodes):
            raise RuntimeError("reset the env first")
        v = task.vehicle
        if self.estimated:
            assert state.curvature_gain is not None
            plant = v.wheelbase / state.curvature_gain.gain
        else:
            plant = np.array([ep.plant_vehicle.wheelbase for ep in state.episodes if ep])
        knowing = track_expert(state, task, plant)[1]
        expert = track_expert(state, task)[1]
        moving = np.abs(state.kin[:, SPEED]) >= task.tracker.rest_speed
        bound = batch.config.residual_bound * v.max_steer_rate
        steer = np.where(moving, np.clip((knowing - expert) / bound, -1.0, 1.0), 0.0)
        return np.stack([np.zeros(len(steer)), steer], axis=1)


class LabellingReplanAgent(ReplanAgent):
    """:class:`ReplanAgent` labelling states that another driver chose.

    It plans and tracks with the model's wheelbase (the training env has no odometry entry to
    estimate one from), in the env's own config, and it measures no lags: the commands it
    compares the responses with are not the ones applied. So it is a teacher for the nominal
    plant. :meth:`take_over` starts it on a scene mid-episode."""

    def __init__(self, config: ResolvedEnvConfig, rules: ReplanRules | None = None) -> None:
        super().__init__(config.vehicle, rules)
        self._env_config = config

    def config(self, suite: str = "standard") -> ResolvedEnvConfig:
        return self._env_config  # the scales, limits and tolerance of the env it labels

    def wheelbase(self, observation: Any, config: EnvConfig) -> float:
        return config.vehicle_params.wheelbase

    def _measure_lags(self, state: np.ndarray) -> None:
        return None

    def _angle_command(self, state: np.ndarray) -> float:
        return float(state[4])  # the nominal plant's steering is at its command

    def take_over(
        self, observation: np.ndarray, plan: Any, tracker: TrackerState, trigger: str
    ) -> None:
        """Start on the episode's ``plan`` at the tracker progress ``tracker`` (a batch of one)
        and re-plan for ``trigger`` once at rest (braking first, holding the steering)."""
        self.reset(observation, {"plan": plan})
        self._tracker = tracker
        self._stopping = trigger


class ReplanLabeller:
    """The expert tracker's labels, and the closed-loop expert's where the vehicle left the
    plan or stands beside the goal (module docstring)."""

    def __init__(self, env: ParkingVecEnv, rules: ReplanRules | None = None) -> None:
        batch = env.scenes.batch
        if batch.variant.expert_drives or batch.variant.reference_observation:
            # The tracking and residual envs observe the episode's plan, which a re-plan leaves.
            raise ValueError(
                f"teacher 'replan' labels the free task only, not {batch.variant.name!r}"
            )
        self.env = env
        self.rules = rules or ReplanRules()
        self.config = batch.config.resolved()
        self._tolerance = tolerance_array(self.config.success)
        self.tracker = ExpertLabeller(env)
        self.agents: list[LabellingReplanAgent | None] = [None] * env.num_envs
        self.replans = 0  # re-plans made in the episodes labelled to their end

    def restart(self, index: np.ndarray) -> None:
        """New episodes in the scenes ``index``: the tracker labels them again."""
        self.tracker.restart(index)
        for i in np.asarray(index, dtype=np.int64).tolist():
            ending = self.agents[i]
            if ending is not None:
                self.replans += len(ending.plans) - 1
            self.agents[i] = None

    def actions(self) -> np.ndarray:
        """``(N, 2)`` actions in [−1, 1] for the current states (advances every teacher)."""
        out = self.tracker.actions()
        errors, progress = self.tracker.errors, self.tracker.tracker
        assert errors is not None
        batch = self.env.scenes.batch
        observations = batch.observe()
        moving = np.abs(batch.state.kin[:, SPEED]) >= self.tracker.params.rest_speed
        width = self.config.vehicle_params.width
        off_plan = (
            moving
            & ~progress.done
            & (
                (np.abs(errors.lateral) > self.rules.lateral_error * width)
                | (np.abs(errors.heading) > self.rules.heading_error)
            )
        )
        xy = batch.state.kin[:, :2]  # the goal frame
        near_goal = (
            np.hypot(xy[:, 0], xy[:, 1]) <= CORRECTION_RADIUS * self.config.vehicle_params.length
        )
        beside_goal = (progress.done | near_goal) & ~moving
        for i in np.flatnonzero(off_plan | beside_goal).tolist():
            if self.agents[i] is not None:
                continue
            if beside_goal[i] and self._parked(observations[i]):
                continue
            episode = batch.state.episodes[i]
            assert episode is not None
            taking = LabellingReplanAgent(self.config, self.rules)
            row = slice(i, i + 1)
            here = TrackerState(
                progress.index[row].copy(), progress.piece[row].copy(), progress.done[row].copy()
            )
            taking.take_over(
                observations[i], episode.plan, here, "tracking" if off_plan[i] else "correction"
            )
            self.agents[i] = taking
        for i, agent in enumerate(self.agents):
            if agent is not None:
                out[i] = agent.act(observations[i])
        return out

    def _parked(self, observation: np.ndarray) -> bool:
        """Whether the pose is within the success tolerance of the goal (speed aside)."""
        x, y, heading = state_from_observation(observation, self.config)[:3]
        return bool(within_pose_tolerance(x, y, heading, self._tolerance))


Labeller = ExpertLabeller | PlantWheelbaseTeacher | ReplanLabeller


def labeller_for(env: ParkingVecEnv, teacher: str = "tracker") -> Labeller:
    """The residual env's privileged teacher, or for the free and tracking envs the expert
    tracker (``teacher="tracker"``) or, free env only, the tracker with the closed-loop
    expert's re-plans (``"replan"``)."""
    if teacher not in TEACHERS:
        raise ValueError(f"unknown teacher {teacher!r}; choose one of {TEACHERS}")
    if env.scenes.batch.variant.expert_drives:
        if teacher != "tracker":
            raise ValueError(
                f"teacher {teacher!r} labels the free task only; the residual env has its own"
            )
        return PlantWheelbaseTeacher(env)
    if teacher == "replan":
        return ReplanLabeller(env)
    return ExpertLabeller(env)
