"""A highway-env vehicle driven by park_env's rear-axle kinematics.

:class:`ParkingVehicle` subclasses ``highway_env.vehicle.kinematics.Vehicle``. Its highway-env
attributes keep their meaning, so highway-env's road, collision handling, observations and
graphics accept it: ``position`` is the centre of the footprint, ``heading`` the body heading,
``speed`` the signed speed (of the rear-axle midpoint, which moves along the heading),
``LENGTH``/``WIDTH`` the footprint of its :class:`~park_env.core.vehicle.VehicleParams`. The
rear-axle pose the rest of park_env uses is :attr:`ParkingVehicle.rear_axle_pose`; the footprint
centre lies ``length/2 − rear_overhang`` ahead of it. The dynamics are
:func:`park_env.sim.kinematics.step`, the single implementation shared with the batched code.

Actions are ``act({"speed": v, "steer_rate": r})``: a target speed in m/s (negative: reverse)
and a steering-rate command in rad/s, repeated until the next ``act``.

How this differs from highway-env's own ``Vehicle``
---------------------------------------------------
highway-env integrates a kinematic bicycle about the centre with slip angle
β = arctan(½ tan δ) and lf = lr = LENGTH/2. With LENGTH equal to our wheelbase that is the same
rigid motion as the rear-axle model, described at the mid-wheelbase point instead of the rear
axle, and its speed is that point's speed v / cos β rather than the rear axle's v.
The differences:

* Reference point: highway-env's dynamics act on ``position``; ours on the rear axle, with
  ``position`` derived as the footprint centre (which is the mid-wheelbase point only when the
  overhangs are equal).
* Steering: highway-env sets the steering angle directly, with no angle-rate limit; ours is
  commanded through its rate, rate- and angle-limited, optionally lagged.
* Speed: highway-env commands an acceleration; ours a target speed reached under an
  acceleration limit.
* Integration: highway-env takes explicit Euler steps (first order: about half a step of travel
  off a circle); ours moves along exact arcs (exact at constant steering).
* A crashed highway-env vehicle steers erratically while braking; ours holds its steering and
  brakes to rest under the acceleration limit.
* A road whose network has no lanes is accepted (``lane`` and ``lane_index`` stay ``None``);
  highway-env's own ``Vehicle`` needs at least one lane.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from highway_env.road.road import Road
from highway_env.utils import Vector
from highway_env.vehicle.kinematics import Vehicle

from park_env.core.geometry import FloatArray
from park_env.core.vehicle import CAR, VehicleParams
from park_env.sim import kinematics
from park_env.sim.kinematics import ActuatorParams, ActuatorReport

ACTION_KEYS = ("speed", "steer_rate")


def _finite_float(name: str, value: Any) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number, got {value!r}") from None
    if not np.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


def _pose_floats(pose: Sequence[float]) -> tuple[float, float, float]:
    if len(pose) != 3:
        raise ValueError(f"pose must be (x, y, heading), got {pose!r}")
    x, y, heading = (_finite_float(n, v) for n, v in zip(("x", "y", "heading"), pose, strict=True))
    return x, y, heading


class ParkingVehicle(Vehicle):
    """A highway-env vehicle with park_env's rear-axle kinematics and limited actuator.

    The constructor follows highway-env's (``position`` is the footprint centre) so that
    highway-env's factories work; :meth:`from_rear_axle` places the vehicle by its rear axle.
    """

    crashed: bool
    impact: np.ndarray | None

    def __init__(
        self,
        road: Road | None,
        position: Vector,
        heading: float = 0.0,
        speed: float = 0.0,
        predition_type: str = "constant_steering",
        *,
        vehicle: VehicleParams = CAR,
        actuator: ActuatorParams | None = None,
        steer: float = 0.0,
        substeps: int = 1,
    ) -> None:
        self.params = vehicle
        self.actuator = actuator if actuator is not None else ActuatorParams.from_vehicle(vehicle)
        if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
            raise ValueError(f"substeps must be a positive integer, got {substeps!r}")
        self.substeps = substeps
        steer = _finite_float("steer", steer)
        if abs(steer) > self.actuator.max_steer:
            raise ValueError(f"steer {steer!r} exceeds max_steer {self.actuator.max_steer!r}")
        # Instance attributes shadow the class defaults; set before the base computes diagonal.
        self.LENGTH = vehicle.length
        self.WIDTH = vehicle.width
        # The base looks up the closest lane, which fails on a network without lanes, so place
        # the vehicle without a road and attach the road afterwards.
        super().__init__(None, position, _finite_float("heading", heading), 0.0, predition_type)
        self.speed = _finite_float("speed", speed)
        self.road = road
        self._update_lane()
        self.steer = steer
        self.steer_command = steer  # commanded angle of a lagged steering actuator
        self.action: dict[str, float] = {"speed": self.speed, "steer_rate": 0.0}
        self.last_report: ActuatorReport | None = None

    # -- construction ------------------------------------------------------------------------
    @classmethod
    def from_rear_axle(
        cls,
        road: Road | None,
        vehicle: VehicleParams,
        pose: Sequence[float],
        speed: float = 0.0,
        steer: float = 0.0,
        actuator: ActuatorParams | None = None,
        substeps: int = 1,
    ) -> ParkingVehicle:
        """A vehicle whose rear-axle midpoint is at ``pose = (x, y, heading)``."""
        x, y, heading = _pose_floats(pose)
        offset = vehicle.length / 2 - vehicle.rear_overhang
        return cls(
            road,
            (x + offset * np.cos(heading), y + offset * np.sin(heading)),
            heading,
            speed,
            vehicle=vehicle,
            actuator=actuator,
            steer=steer,
            substeps=substeps,
        )

    @classmethod
    def create_from(cls, vehicle: Vehicle) -> ParkingVehicle:
        """A copy of ``vehicle``'s dynamical state (used by highway-env for history)."""
        if isinstance(vehicle, ParkingVehicle):
            v = cls(
                vehicle.road,
                vehicle.position,
                vehicle.heading,
                vehicle.speed,
                vehicle=vehicle.params,
                actuator=vehicle.actuator,
                steer=vehicle.steer,
                substeps=vehicle.substeps,
            )
            v.steer_command = vehicle.steer_command
        else:
            v = cls(vehicle.road, vehicle.position, vehicle.heading, vehicle.speed)
        if hasattr(vehicle, "color"):
            v.color = vehicle.color
        return v

    # -- rear-axle view ----------------------------------------------------------------------
    @property
    def centre_offset(self) -> float:
        """Distance from the rear-axle midpoint forward to the footprint centre."""
        return self.params.length / 2 - self.params.rear_overhang

    @property
    def rear_axle_pose(self) -> FloatArray:
        """``(x, y, heading)`` of the rear-axle midpoint."""
        c, s = np.cos(self.heading), np.sin(self.heading)
        d = self.centre_offset
        return np.array([self.position[0] - d * c, self.position[1] - d * s, self.heading])

    def set_rear_axle_pose(self, pose: Sequence[float]) -> None:
        """Move the vehicle so that its rear-axle midpoint is at ``(x, y, heading)``."""
        x, y, heading = _pose_floats(pose)
        d = self.centre_offset
        self.heading = heading
        self.position = np.array([x + d * np.cos(heading), y + d * np.sin(heading)])
        self._update_lane()

    @property
    def kinematic_state(self) -> FloatArray:
        """The state of :mod:`park_env.sim.kinematics`: rear-axle x, y, heading, speed, steer."""
        return np.append(self.rear_axle_pose, [self.speed, self.steer])

    @property
    def curvature(self) -> float:
        """Signed path curvature of the rear axle, tan(steer) / wheelbase."""
        return float(np.tan(self.steer) / self.actuator.wheelbase)

    @property
    def velocity(self) -> FloatArray:
        """Velocity of ``position`` (the footprint centre): v·u + θ̇·d·n."""
        c, s = np.cos(self.heading), np.sin(self.heading)
        yaw_rate = self.speed * self.curvature
        d = self.centre_offset
        return np.array([self.speed * c - yaw_rate * d * s, self.speed * s + yaw_rate * d * c])

    # -- highway-env interface ---------------------------------------------------------------
    def act(self, action: Mapping[str, float] | None = None) -> None:
        """Store ``{"speed": m/s, "steer_rate": rad/s}`` to be repeated; ``None`` keeps the last."""
        if action is None:
            return
        if not isinstance(action, Mapping):
            raise ValueError(f"action must be a mapping with keys {ACTION_KEYS}, got {action!r}")
        if set(action) != set(ACTION_KEYS):
            raise ValueError(
                f"action must have exactly the keys {ACTION_KEYS}, got {sorted(action)}"
            )
        self.action = {key: _finite_float(f"action[{key!r}]", action[key]) for key in ACTION_KEYS}

    def step(self, dt: float) -> None:
        """Advance by ``dt`` seconds with the stored action (a crashed vehicle brakes to rest)."""
        if self.crashed:
            speed_command, steer_rate_command = 0.0, 0.0
        else:
            speed_command, steer_rate_command = self.action["speed"], self.action["steer_rate"]
        lagged = self.actuator.steer_lag > 0
        state, report = kinematics.step(
            self.kinematic_state,
            speed_command,
            steer_rate_command,
            self.actuator,
            dt,
            self.substeps,
            steer_command=self.steer_command if lagged else None,
        )
        x, y, heading = state[kinematics.X], state[kinematics.Y], state[kinematics.HEADING]
        d = self.centre_offset
        self.heading = float(heading)
        self.position = np.array([x + d * np.cos(heading), y + d * np.sin(heading)])
        self.speed = float(state[kinematics.SPEED])
        self.steer = float(state[kinematics.STEER])
        self.steer_command = float(report.steer_command)
        self.last_report = report
        if self.impact is not None:
            self.position += self.impact
            self.crashed = True
            self.impact = None
        self.on_state_update()

    def clip_actions(self) -> None:
        """Unused: the actuator limits live in :func:`park_env.sim.kinematics.step`."""

    def on_state_update(self) -> None:
        if self.road:
            self._update_lane()
            if self.road.record_history:
                self.history.appendleft(self.create_from(self))

    def predict_trajectory_constant_speed(
        self, times: np.ndarray
    ) -> tuple[list[np.ndarray], list[float]]:
        """Positions and headings at ``times`` holding the current speed and steering
        (``zero_steering`` prediction: straight ahead)."""
        if self.prediction_type not in ("constant_steering", "zero_steering"):
            raise ValueError(f"unknown prediction type {self.prediction_type!r}")
        v = copy.deepcopy(self)
        if self.prediction_type == "zero_steering":
            v.steer = v.steer_command = 0.0
        v.act({"speed": self.speed, "steer_rate": 0.0})
        positions, headings = [], []
        for t in np.diff(np.concatenate(([0.0], times))):
            v.step(float(t))
            positions.append(v.position.copy())
            headings.append(v.heading)
        return positions, headings

    def _update_lane(self) -> None:
        network = self.road.network if self.road else None
        if network is not None and any(
            lanes for to in network.graph.values() for lanes in to.values()
        ):
            self.lane_index = network.get_closest_lane_index(self.position, self.heading)
            self.lane = network.get_lane(self.lane_index)
        else:
            self.lane_index = None
            self.lane = None
