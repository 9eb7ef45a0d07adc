"""Rear-axle kinematics and actuator limits of park_env.sim.kinematics."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from park_env.core.vehicle import CAR, PRESETS, ROMEO_3R
from park_env.sim.kinematics import (
    HEADING,
    SPEED,
    STATE_SIZE,
    STEER,
    ActuatorParams,
    X,
    Y,
    command_bounds,
    curvature,
    make_state,
    step,
)

CAR_ACT = ActuatorParams.from_vehicle(CAR)


# -- parameters ------------------------------------------------------------------------------
def test_from_vehicle_derives_limits_from_the_preset() -> None:
    for vehicle in PRESETS.values():
        p = ActuatorParams.from_vehicle(vehicle)
        assert p.wheelbase == vehicle.wheelbase
        assert p.max_steer == vehicle.max_steer
        assert p.max_steer_rate == vehicle.max_steer_rate
        assert p.max_speed == pytest.approx(2 * vehicle.cruise_speed)
        assert p.max_accel == pytest.approx(vehicle.cruise_speed / 0.5)
        assert p.steer_lag == 0 and p.speed_lag == 0
        assert p.max_curvature == pytest.approx(vehicle.max_curvature)


def test_from_vehicle_overrides_and_rejects_unknown_fields() -> None:
    p = ActuatorParams.from_vehicle(ROMEO_3R, steer_lag=0.1, max_accel=1.0)
    assert (p.steer_lag, p.max_accel) == (0.1, 1.0)
    with pytest.raises(ValueError, match="max_sped"):
        ActuatorParams.from_vehicle(ROMEO_3R, max_sped=1.0)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("wheelbase", -1.0),
        ("max_steer", 0.0),
        ("max_steer", 2.0),
        ("max_steer_rate", math.nan),
        ("max_speed", math.inf),
        ("max_accel", 0.0),
        ("steer_lag", -0.1),
        ("speed_lag", math.nan),
    ],
)
def test_invalid_parameters_raise_naming_the_field(field: str, value: float) -> None:
    with pytest.raises(ValueError, match=field):
        ActuatorParams.from_vehicle(CAR, **{field: value})


def test_command_bounds_and_helpers() -> None:
    low, high = command_bounds(CAR_ACT)
    np.testing.assert_array_equal(high, [CAR_ACT.max_speed, CAR_ACT.max_steer_rate])
    np.testing.assert_array_equal(low, -high)
    s = make_state([1.0, 2.0], 3.0, 0.5, steer=[0.1, -0.2])
    assert s.shape == (2, STATE_SIZE)
    np.testing.assert_array_equal(s[:, X], [1.0, 2.0])
    np.testing.assert_array_equal(s[:, Y], [3.0, 3.0])
    np.testing.assert_array_equal(s[:, SPEED], [0.0, 0.0])
    np.testing.assert_allclose(curvature(s, CAR_ACT), np.tan([0.1, -0.2]) / CAR.wheelbase)


# -- exact motion at constant steering -------------------------------------------------------
@pytest.mark.parametrize("speed", [1.0, -0.7])
@pytest.mark.parametrize("steer", [0.3, -0.6, 1e-9])
def test_constant_steering_follows_the_exact_circle_at_any_step(speed: float, steer: float) -> None:
    radius = CAR.wheelbase / math.tan(steer)
    state = make_state(0.0, 0.0, 0.0, speed, steer)
    dt, n = 0.7, 12  # large steps: the arc is exact, not an approximation
    for k in range(1, n + 1):
        state, _ = step(state, speed, 0.0, CAR_ACT, dt)
        t = k * dt
        theta = speed * t / radius
        np.testing.assert_allclose(state[HEADING], theta, rtol=1e-12, atol=1e-15)
        # Exact arc from the origin, centre (0, radius): written with sin/cos for large radius.
        expected_x = speed * t * np.sinc(theta / (2 * np.pi)) * math.cos(theta / 2)
        expected_y = speed * t * np.sinc(theta / (2 * np.pi)) * math.sin(theta / 2)
        np.testing.assert_allclose([state[X], state[Y]], [expected_x, expected_y], atol=1e-12)


def test_straight_line_has_no_division_by_zero() -> None:
    state = make_state(1.0, 2.0, 0.25, 0.8, 0.0)
    with np.errstate(all="raise"):
        new, _ = step(state, 0.8, 0.0, CAR_ACT, 0.5, substeps=3)
    expected = [1.0 + 0.4 * math.cos(0.25), 2.0 + 0.4 * math.sin(0.25), 0.25]
    np.testing.assert_allclose(new[:3], expected)


def test_reversing_on_an_arc_comes_back_to_the_start() -> None:
    forward, _ = step(make_state(0, 0, 0, 1.0, 0.4), 1.0, 0.0, CAR_ACT, 1.0)
    hard_brake = ActuatorParams.from_vehicle(CAR, max_accel=1e9)
    back, _ = step(forward, -1.0, 0.0, hard_brake, 1.0)
    # Braking from +1 to −1 m/s takes 2e-9 s at 1e9 m/s²; the rest is 1 m of reverse on the arc.
    np.testing.assert_allclose(back[:3], [0.0, 0.0, 0.0], atol=1e-8)


# -- actuator limits -------------------------------------------------------------------------
def test_steering_rate_saturates_and_is_reported() -> None:
    state = make_state(0, 0, 0, 1.0, 0.0)
    new, report = step(state, 1.0, 10 * CAR.max_steer_rate, CAR_ACT, 0.2)
    assert new[STEER] == pytest.approx(CAR.max_steer_rate * 0.2)
    assert report.steer_rate == pytest.approx(CAR.max_steer_rate)
    assert report.rate_at_limit and not report.angle_at_limit
    new, report = step(state, 1.0, 0.5 * CAR.max_steer_rate, CAR_ACT, 0.2)
    assert report.steer_rate == pytest.approx(0.5 * CAR.max_steer_rate)
    assert not report.rate_at_limit


def test_steering_angle_stops_at_its_limit() -> None:
    start = CAR.max_steer - 0.03  # the first substep moves 0.025 rad, the second reaches the stop
    state = make_state(0, 0, 0, 1.0, start)
    new, report = step(state, 1.0, CAR.max_steer_rate, CAR_ACT, 0.2, substeps=4)
    assert new[STEER] == CAR.max_steer
    assert report.angle_at_limit
    assert report.steer_rate == pytest.approx(0.03 / 0.2)
    assert report.rate_at_limit  # the first substep still ran at the rate limit
    new2, report2 = step(new, 1.0, CAR.max_steer_rate, CAR_ACT, 0.2)
    assert new2[STEER] == CAR.max_steer and report2.steer_rate == 0 and not report2.rate_at_limit


def test_speed_follows_the_acceleration_limit_exactly() -> None:
    a = CAR_ACT.max_accel
    # Not reached within the step: uniform acceleration.
    new, _ = step(make_state(0, 0, 0), 1.5, 0.0, CAR_ACT, 0.25)
    assert new[SPEED] == pytest.approx(a * 0.25)
    assert new[X] == pytest.approx(0.5 * a * 0.25**2)
    # Reached within the step: accelerate for v/a, then cruise.
    new, _ = step(make_state(0, 0, 0), 1.0, 0.0, CAR_ACT, 1.0)
    t1 = 1.0 / a
    assert new[SPEED] == 1.0
    assert new[X] == pytest.approx(0.5 * a * t1**2 + 1.0 * (1.0 - t1))


def test_speed_command_beyond_max_speed_is_held_at_the_bound_and_reported() -> None:
    state = make_state(0, 0, 0)
    for _ in range(20):
        state, report = step(state, -5.0, 0.0, CAR_ACT, 0.2)
        assert report.speed_command_limited
    assert state[SPEED] == -CAR_ACT.max_speed
    _, report = step(state, -CAR_ACT.max_speed, 0.0, CAR_ACT, 0.2)
    assert not report.speed_command_limited


def test_speed_lag_is_an_exact_first_order_response() -> None:
    tau = 0.4
    p = ActuatorParams.from_vehicle(CAR, speed_lag=tau, max_accel=100.0)  # accel limit inactive
    state = make_state(0, 0, 0)
    target, dt = 0.9, 0.3
    for k in range(1, 8):
        state, _ = step(state, target, 0.0, p, dt)
        t = k * dt
        assert state[SPEED] == pytest.approx(target * -math.expm1(-t / tau), rel=1e-12)
        assert state[X] == pytest.approx(target * (t + tau * math.expm1(-t / tau)), rel=1e-12)


def test_speed_lag_respects_the_acceleration_limit() -> None:
    p = ActuatorParams.from_vehicle(CAR, speed_lag=0.2)
    a = p.max_accel
    # Error 2 m/s > a·τ = 0.4 m/s: the limit holds for (2 − 0.4)/a = 0.8 s.
    new, _ = step(make_state(0, 0, 0), 2.0, 0.0, p, 0.5)
    assert new[SPEED] == pytest.approx(a * 0.5)
    new, _ = step(make_state(0, 0, 0), 2.0, 0.0, p, 0.8)
    assert new[SPEED] == pytest.approx(2.0 - a * 0.2)
    new, _ = step(make_state(0, 0, 0), 2.0, 0.0, p, 1.0)
    assert new[SPEED] == pytest.approx(2.0 - 0.4 * math.exp(-0.2 / 0.2))


def test_steer_lag_follows_the_commanded_angle() -> None:
    tau, rate = 0.3, 0.2  # rate below the limit, and so is the lagged angle's rate
    p = ActuatorParams.from_vehicle(CAR, steer_lag=tau)
    state, u = make_state(0, 0, 0, 1.0), 0.0
    ramp_time = 1.0
    for substeps in (1, 7):  # the ramp response is solved exactly: any substep count agrees
        new, report = step(state, 1.0, rate, p, ramp_time, substeps, steer_command=u)
        expected = rate * ramp_time - rate * tau * -math.expm1(-ramp_time / tau)
        assert new[STEER] == pytest.approx(expected, rel=1e-12)
        assert report.steer_command == pytest.approx(rate * ramp_time)
        assert not report.rate_at_limit
    # Hold the command: the angle closes on it exponentially.
    held, report = step(new, 1.0, 0.0, p, 0.6, steer_command=report.steer_command)
    gap = rate * ramp_time - new[STEER]
    assert held[STEER] == pytest.approx(rate * ramp_time - gap * math.exp(-0.6 / tau), rel=1e-12)


def test_steer_lag_is_still_rate_and_angle_limited() -> None:
    p = ActuatorParams.from_vehicle(CAR, steer_lag=0.05)
    state, u = make_state(0, 0, 0, 1.0), np.array(0.0)
    for _ in range(40):
        new, report = step(state, 1.0, 5.0, p, 0.1, 2, steer_command=u)
        assert abs(new[STEER] - state[STEER]) <= p.max_steer_rate * 0.1 * (1 + 1e-12)
        assert abs(report.steer_command) <= p.max_steer
        state, u = new, report.steer_command
    assert state[STEER] == p.max_steer and report.angle_at_limit


def test_steer_lag_needs_the_commanded_angle() -> None:
    p = ActuatorParams.from_vehicle(CAR, steer_lag=0.1)
    with pytest.raises(ValueError, match="steer_command"):
        step(make_state(0, 0, 0), 1.0, 0.0, p, 0.1)


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_commands_raise_naming_the_value(bad: float) -> None:
    state = np.zeros((3, 5))
    with pytest.raises(ValueError, match=rf"speed_command.*{bad!r}.*\(1,\)"):
        step(state, [0.0, bad, 0.0], 0.0, CAR_ACT, 0.1)
    with pytest.raises(ValueError, match=rf"steer_rate_command.*{bad!r}"):
        step(state[0], 0.0, bad, CAR_ACT, 0.1)
    bad_state = state.copy()
    bad_state[2, HEADING] = bad
    with pytest.raises(ValueError, match="state"):
        step(bad_state, 0.0, 0.0, CAR_ACT, 0.1)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"dt": 0.0}, "dt"),
        ({"dt": math.nan}, "dt"),
        ({"substeps": 0}, "substeps"),
        ({"substeps": 1.5}, "substeps"),
        ({"state": np.zeros(4)}, "shape"),
        ({"state": make_state(0, 0, 0, 0, 0.7)}, "max_steer"),
        ({"speed_command": np.zeros(3)}, "broadcast"),
        ({"speed_command": None}, "speed_command"),
        ({"steer_rate_command": "fast"}, "steer_rate_command"),
    ],
)
def test_bad_arguments_raise(kwargs: dict[str, object], match: str) -> None:
    args: dict[str, object] = {
        "state": np.zeros((2, 5)),
        "speed_command": 0.0,
        "steer_rate_command": 0.0,
        "params": CAR_ACT,
        "dt": 0.1,
        "substeps": 1,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        step(**args)  # type: ignore[arg-type]


# -- batching --------------------------------------------------------------------------------
def _random_states(rng: np.random.Generator, n: int, p: ActuatorParams) -> np.ndarray:
    return make_state(
        rng.uniform(-5, 5, n),
        rng.uniform(-5, 5, n),
        rng.uniform(-np.pi, np.pi, n),
        rng.uniform(-p.max_speed, p.max_speed, n),
        rng.uniform(-p.max_steer, p.max_steer, n),
    )


def test_a_batch_steps_like_its_vehicles_one_by_one() -> None:
    rng = np.random.default_rng(1)
    p = ActuatorParams.from_vehicle(CAR, steer_lag=0.1, speed_lag=0.2)
    states = _random_states(rng, 16, p)
    v_cmd = rng.uniform(-3, 3, 16)
    r_cmd = rng.uniform(-1, 1, 16)
    u = rng.uniform(-p.max_steer, p.max_steer, 16)
    batch, report = step(states, v_cmd, r_cmd, p, 0.1, 3, steer_command=u)
    for i in range(16):
        single, rep = step(states[i], v_cmd[i], r_cmd[i], p, 0.1, 3, steer_command=u[i])
        np.testing.assert_allclose(batch[i], single, rtol=0, atol=1e-14)
        assert rep.rate_at_limit == report.rate_at_limit[i]
        assert rep.steer_command == pytest.approx(report.steer_command[i], abs=1e-15)
    grid, _ = step(states.reshape(4, 4, 5), v_cmd.reshape(4, 4), 0.0, CAR_ACT, 0.1)
    assert grid.shape == (4, 4, 5)


def test_a_batch_of_1024_steps_fast() -> None:
    rng = np.random.default_rng(2)
    states = _random_states(rng, 1024, CAR_ACT)
    v_cmd, r_cmd = rng.uniform(-2, 2, 1024), rng.uniform(-1, 1, 1024)
    step(states, v_cmd, r_cmd, CAR_ACT, 0.1)
    times = []
    for _ in range(21):
        start = time.perf_counter()
        step(states, v_cmd, r_cmd, CAR_ACT, 0.1)
        times.append(time.perf_counter() - start)
    # Vectorised this is ~0.2 ms; a Python loop over the vehicles would take tens of ms.
    assert float(np.median(times)) < 3e-3


# -- accuracy against a fine reference -------------------------------------------------------
def _reference(
    state: np.ndarray, commands: list[tuple[float, float]], p: ActuatorParams, dt: float
) -> np.ndarray:
    """RK4 on ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / l with φ(t), v(t) of the ideal actuator
    written out independently (no lags), at 1 ms steps."""
    x, y, th, v0, phi0 = (float(c) for c in state)
    h = 1e-3
    n = round(dt / h)
    for v_cmd, r_cmd in commands:
        rate = max(-p.max_steer_rate, min(p.max_steer_rate, r_cmd))
        target = max(-p.max_speed, min(p.max_speed, v_cmd))
        t_reach = abs(target - v0) / p.max_accel
        sign = math.copysign(1.0, target - v0)

        def phi_at(t: float, phi0: float = phi0, rate: float = rate) -> float:
            return max(-p.max_steer, min(p.max_steer, phi0 + rate * t))

        def v_at(
            t: float,
            v0: float = v0,
            target: float = target,
            t_reach: float = t_reach,
            sign: float = sign,
        ) -> float:
            return target if t >= t_reach else v0 + sign * p.max_accel * t

        def deriv(t: float, th: float, phi_at=phi_at, v_at=v_at) -> tuple[float, float, float]:
            v = v_at(t)
            return v * math.cos(th), v * math.sin(th), v * math.tan(phi_at(t)) / p.wheelbase

        for k in range(n):
            t = k * h
            k1 = deriv(t, th)
            k2 = deriv(t + h / 2, th + h / 2 * k1[2])
            k3 = deriv(t + h / 2, th + h / 2 * k2[2])
            k4 = deriv(t + h, th + h * k3[2])
            x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            th += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
        v0, phi0 = v_at(dt), phi_at(dt)
    return np.array([x, y, th, v0, phi0])


def test_substep_integration_matches_a_fine_reference_to_second_order() -> None:
    # Start from rest, steer at up to the rate limit back and forth, reverse half way.
    p = CAR_ACT
    commands = [(1.0, 0.5)] * 6 + [(1.0, -0.3)] * 8 + [(-0.8, 0.4)] * 10 + [(-0.8, 0.0)] * 3
    dt = 0.1
    start = make_state(0.0, 0.0, 0.0, 0.0, 0.1)
    reference = _reference(start, commands, p, dt)
    errors = []
    for substeps in (1, 2, 4):
        state = start
        length = 0.0
        for v_cmd, r_cmd in commands:
            new, _ = step(state, v_cmd, r_cmd, p, dt, substeps)
            length += float(np.hypot(*(new[:2] - state[:2])))
            state = new
        np.testing.assert_allclose(state[3:], reference[3:], atol=1e-12)
        errors.append(float(np.hypot(*(state[:2] - reference[:2]))))
        # Stated bound: L · max|dκ/ds| · s_max² / 12, doubled for the higher-order terms
        # (curvature not linear in s, speed changes and the reversal within substeps).
        # max|dκ/ds| over moving samples is unbounded near v = 0, so use the rate form:
        # |dκ/dt| ≤ sec²(φmax) φ̇max / l and s = |v| h, hence |dκ/ds| s² ≤ |dκ/dt| v_max h².
        h = dt / substeps
        kappa_rate = p.max_steer_rate / (math.cos(p.max_steer) ** 2 * p.wheelbase)
        bound = 2 * length * kappa_rate * p.max_speed * h**2 / 12
        assert errors[-1] <= bound, (substeps, errors[-1], bound)
    assert errors[0] > 0
    # Second order: halving the substep divides the error by about four.
    assert errors[0] / errors[1] > 3.0 and errors[1] / errors[2] > 3.0


# -- properties ------------------------------------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(
    preset=st.sampled_from(sorted(PRESETS)),
    speed=st.floats(-1, 1),
    steer=st.floats(-1, 1),
    v_cmd=st.floats(-3, 3),
    r_cmd=st.floats(-3, 3),
    dt=st.floats(1e-3, 1.0),
    substeps=st.integers(1, 5),
    steer_lag=st.sampled_from([0.0, 0.05, 0.5]),
    speed_lag=st.sampled_from([0.0, 0.1, 1.0]),
)
def test_one_step_keeps_every_limit(
    preset: str,
    speed: float,
    steer: float,
    v_cmd: float,
    r_cmd: float,
    dt: float,
    substeps: int,
    steer_lag: float,
    speed_lag: float,
) -> None:
    p = ActuatorParams.from_vehicle(PRESETS[preset], steer_lag=steer_lag, speed_lag=speed_lag)
    state = make_state(0.3, -0.2, 1.0, speed * p.max_speed, steer * p.max_steer)
    u = state[STEER]
    new, report = step(state, v_cmd * p.max_speed, r_cmd, p, dt, substeps, steer_command=u)
    tol = 1e-12
    assert abs(new[STEER]) <= p.max_steer
    assert abs(new[STEER] - state[STEER]) <= p.max_steer_rate * dt * (1 + 1e-9) + tol
    assert abs(new[SPEED] - state[SPEED]) <= p.max_accel * dt * (1 + 1e-9) + tol
    assert abs(new[SPEED]) <= max(abs(state[SPEED]), p.max_speed) + tol
    reach = max(abs(state[SPEED]), abs(new[SPEED]))  # speed moves monotonically to the target
    assert np.hypot(new[X] - state[X], new[Y] - state[Y]) <= reach * dt + tol
    assert report.steer_rate == pytest.approx((new[STEER] - state[STEER]) / dt, abs=1e-9)
    assert report.speed_command_limited == (abs(v_cmd * p.max_speed) > p.max_speed)
    if report.rate_at_limit:  # the lag never runs faster than the command that drives it
        assert abs(r_cmd) >= p.max_steer_rate * (1 - 1e-6)
