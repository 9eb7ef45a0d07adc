"""The odometry's curvature-gain estimate (park_env.sim.odometry), on the real kinematics."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.vehicle import vehicle_preset
from park_env.sim import kinematics
from park_env.sim.odometry import PRIOR_WEIGHT, CurvatureGainEstimate

VEHICLE = vehicle_preset("romeo-4r")


def drive(estimate: CurvatureGainEstimate, actuator, states, speed, rate, steps, steer_command):
    """``steps`` policy steps of 0.1 s under fixed commands, updating the estimate."""
    for _ in range(steps):
        new, report = kinematics.step(states, speed, rate, actuator, 0.1, 4, steer_command)
        estimate.update(states, new)
        states, steer_command = new, report.steer_command
    return states, steer_command


@settings(max_examples=25, deadline=None)
@given(
    scale=st.floats(0.85, 1.15),
    steer=st.floats(0.1, 0.9),
    reverse=st.booleans(),
    steer_lag=st.sampled_from([0.0, 0.2]),
)
def test_gain_converges_to_the_wheelbase_ratio(scale, steer, reverse, steer_lag):
    actuator = kinematics.ActuatorParams.from_vehicle(
        VEHICLE, wheelbase=scale * VEHICLE.wheelbase, steer_lag=steer_lag
    )
    states = kinematics.make_state(0.0, 0.0, 0.3, 0.0, steer=steer * VEHICLE.max_steer)[None]
    estimate = CurvatureGainEstimate(1, VEHICLE.wheelbase)
    speed = -VEHICLE.cruise_speed if reverse else VEHICLE.cruise_speed
    # Turn while the steering also moves (the rate is held, then the angle limit stops it).
    drive(estimate, actuator, states, speed, 0.05, 60, states[:, kinematics.STEER].copy())
    assert estimate.gain[0] == pytest.approx(1 / scale, rel=2e-3)


def test_gain_stays_at_the_prior_without_turning_and_restarts():
    actuator = kinematics.ActuatorParams.from_vehicle(VEHICLE, wheelbase=0.9 * VEHICLE.wheelbase)
    estimate = CurvatureGainEstimate(2, VEHICLE.wheelbase)
    states = np.stack([kinematics.make_state(0.0, 0.0, 0.0, 0.0, steer=0.0)] * 2)
    speeds = np.array([VEHICLE.cruise_speed, 0.0])  # straight ahead; at rest
    rates = np.array([0.0, VEHICLE.max_steer_rate])  # the resting one steers
    states, _ = drive(estimate, actuator, states, speeds, rates, 20, states[:, 4].copy())
    np.testing.assert_allclose(estimate.gain, 1.0, atol=1e-9)
    states[:, kinematics.STEER] = 0.5 * VEHICLE.max_steer
    speeds = np.array([VEHICLE.cruise_speed, VEHICLE.cruise_speed])
    drive(estimate, actuator, states, speeds, 0.0, 30, states[:, 4].copy())
    assert estimate.gain == pytest.approx(1 / 0.9, rel=2e-3)
    estimate.restart(np.array([1]))
    assert estimate.gain[1] == 1.0 and estimate.gain[0] == pytest.approx(1 / 0.9, rel=2e-3)
    assert estimate.model_square[0] > 100 * PRIOR_WEIGHT


def test_bad_wheelbase_is_named():
    with pytest.raises(ValueError, match="wheelbase must be a finite number > 0 m, got -1"):
        CurvatureGainEstimate(1, -1.0)
