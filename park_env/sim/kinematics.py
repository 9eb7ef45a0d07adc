"""Rear-axle kinematics with a speed- and steering-rate-limited actuator, as batched array code.

State
-----
A state is a float array of shape ``(..., 5)``; the columns are

======  ==========  ======  ======================================================
column  name        unit    meaning
======  ==========  ======  ======================================================
0       ``X``       m       rear-axle midpoint, world x
1       ``Y``       m       rear-axle midpoint, world y
2       ``HEADING`` rad     heading θ (not wrapped: it stays continuous)
3       ``SPEED``   m/s     signed speed v of the rear-axle midpoint (< 0: reverse)
4       ``STEER``   rad     steering angle φ of the virtual front wheel
======  ==========  ======  ======================================================

so one vehicle is a ``(5,)`` array and a batch is ``(N, 5)``. The model is the seed's
ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / l.

Commands and actuator
---------------------
:func:`step` takes a target speed (m/s, signed) and a steering-rate command (rad/s), both held
over the control step ``dt``, and :class:`ActuatorParams`:

* Speed moves towards the target (bounded to ±``max_speed``) with |v̇| ≤ ``max_accel``; with
  ``speed_lag`` τ > 0 it follows v̇ = clip((target − v)/τ, ±max_accel). Both are integrated in
  closed form, so speed and distance are exact.
* Steering obeys |φ| ≤ ``max_steer`` and |φ̇| ≤ ``max_steer_rate``. Without ``steer_lag`` the
  applied rate is the command saturated at the rate limit, and the angle stops at the angle
  limit (exact). With ``steer_lag`` τ > 0 the command integrates into a commanded angle ``u``
  (kept within ±max_steer) that φ follows through φ̇ = (u − φ)/τ, still rate- and
  angle-limited: per substep the linear lag is solved exactly for the ramp in ``u`` and the rate
  limit bounds that substep's change. ``u`` is actuator state: pass ``report.steer_command``
  back as ``steer_command`` on the next call.

The actuator saturates as a physical one does; :class:`ActuatorReport` records every
saturation (rate at its limit, angle at its limit, speed command beyond ``max_speed``) so that
metrics can count it. Non-finite commands or states raise ``ValueError``.

Integration and accuracy
------------------------
Each control step is split into ``substeps`` equal substeps of length h. Within a substep the
pose moves along an exact arc with the midpoint curvature κ = tan((φ₀ + φ₁)/2) / l over the
exact signed distance s = ∫v dt: the chord is ``s · sinc(Δθ/2)`` along θ + Δθ/2 with Δθ = κs,
which has no division and is exact in the straight limit κ → 0. Reversing within a substep is
exact too (the net motion along an arc depends only on the net signed distance).

* Constant curvature over a substep (steering held, or resting at its limit): exact up to
  rounding for any h, e.g. a circle of radius l / tan φ.
* Curvature varying at c = dκ/ds: the midpoint arc and the true path share their end heading to
  first order; the end-position error is ≈ |c| s³/12 per substep, so over a path of length L
  the position error is ≈ L · max|c| · s_max² / 12, second order in the substep length
  s_max = max|v| · h. For the ``car`` preset at 1 m/s and h = 0.1 s that is ≈ 2·10⁻⁴ m per
  metre driven.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from park_env.core.geometry import BoolArray, FloatArray, broadcast_rows
from park_env.core.jit import kernel
from park_env.core.vehicle import VehicleParams, require_finite, require_positive

X, Y, HEADING, SPEED, STEER = 0, 1, 2, 3, 4
STATE_SIZE = 5

# Defaults derived from a vehicle preset by ActuatorParams.from_vehicle.
DEFAULT_MAX_SPEED_FACTOR = 2.0  # max_speed = 2 × cruise_speed
DEFAULT_ACCEL_TIME = 0.5  # s from rest to cruise speed at max_accel

# Relative tolerance for "at the limit" and for a state's steering angle within its limit.
_LIMIT_TOL = 1e-9
_EPS = float(np.finfo(float).eps)  # numpy's sinc at 0


@dataclass(frozen=True)
class ActuatorParams:
    """Limits and response of the drive and steering actuators (SI units, radians)."""

    wheelbase: float  # m, l
    max_steer: float  # rad, |φ| bound
    max_steer_rate: float  # rad/s, |φ̇| bound
    max_speed: float  # m/s, bound on |speed command|
    max_accel: float  # m/s², |v̇| bound
    steer_lag: float = 0.0  # s, first-order time constant of the steering; 0 = none
    speed_lag: float = 0.0  # s, first-order time constant of the speed; 0 = none

    def __post_init__(self) -> None:
        for name in ("wheelbase", "max_steer", "max_steer_rate", "max_speed", "max_accel"):
            require_positive(name, getattr(self, name))
        if self.max_steer >= math.pi / 2:
            raise ValueError(f"max_steer must be < pi/2 rad, got {self.max_steer!r}")
        for name in ("steer_lag", "speed_lag"):
            value = getattr(self, name)
            require_finite(name, value)
            if value < 0:
                raise ValueError(f"{name} must be >= 0 (0 = no lag), got {value!r}")

    @classmethod
    def from_vehicle(cls, vehicle: VehicleParams, **overrides: Any) -> ActuatorParams:
        """Actuator of ``vehicle``: its wheelbase and steering limits, max_speed = 2 × cruise
        speed, max_accel reaching cruise speed from rest in 0.5 s, no lags; ``overrides``
        replace any field."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise ValueError(f"unknown actuator parameter(s) {unknown}; known: {sorted(known)}")
        values: dict[str, Any] = {
            "wheelbase": vehicle.wheelbase,
            "max_steer": vehicle.max_steer,
            "max_steer_rate": vehicle.max_steer_rate,
            "max_speed": DEFAULT_MAX_SPEED_FACTOR * vehicle.cruise_speed,
            "max_accel": vehicle.cruise_speed / DEFAULT_ACCEL_TIME,
            "steer_lag": 0.0,
            "speed_lag": 0.0,
        }
        values.update(overrides)
        return cls(**values)

    @property
    def max_curvature(self) -> float:
        """tan(max_steer) / wheelbase, in m⁻¹."""
        return math.tan(self.max_steer) / self.wheelbase

    @cached_property
    def kernel_rows(self) -> tuple[FloatArray, bool]:
        """The fields in :data:`ACTUATOR_FIELDS` order, shape ``(7,)``, and whether any lag
        acts on the steering (the integration kernel's parameters, built once)."""
        rows = _read_only(np.array([getattr(self, f) for f in ACTUATOR_FIELDS]))
        return rows, self.steer_lag > 0


@dataclass(frozen=True)
class ActuatorArrays:
    """The fields of :class:`ActuatorParams` as ``(N,)`` arrays: one actuator per scene of a
    batch (e.g. disturbed lags and wheelbases), stepped in one call."""

    wheelbase: FloatArray
    max_steer: FloatArray
    max_steer_rate: FloatArray
    max_speed: FloatArray
    max_accel: FloatArray
    steer_lag: FloatArray
    speed_lag: FloatArray

    @staticmethod
    def stack(actuators: list[ActuatorParams]) -> ActuatorArrays:
        """Stack validated :class:`ActuatorParams`, one per scene."""
        names = [f.name for f in fields(ActuatorParams)]
        return ActuatorArrays(
            **{name: np.array([getattr(a, name) for a in actuators]) for name in names}
        )

    @cached_property
    def kernel_rows(self) -> tuple[FloatArray, bool]:
        """The fields stacked on a last axis of 7 (:data:`ACTUATOR_FIELDS` order), and whether
        any lag acts on the steering (built once: the arrays are not modified in place)."""
        values = (np.asarray(getattr(self, f), dtype=float) for f in ACTUATOR_FIELDS)
        columns = np.broadcast_arrays(*values)
        rows = _read_only(np.stack(columns, axis=-1))
        return rows, bool(np.any(rows[..., 5] > 0))


Actuator = ActuatorParams | ActuatorArrays
ACTUATOR_FIELDS = tuple(f.name for f in fields(ActuatorParams))


def _read_only(a: FloatArray) -> FloatArray:
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class ActuatorReport:
    """What the actuator did during one control step; arrays of the batch shape ``(...)``."""

    steer_rate: FloatArray  # rad/s, applied steering rate averaged over the step
    rate_at_limit: BoolArray  # steering rate at ±max_steer_rate in some substep
    angle_at_limit: BoolArray  # steering angle at ±max_steer at the end of the step
    speed_command_limited: BoolArray  # |speed command| > max_speed: target held at the bound
    steer_command: FloatArray  # rad, commanded angle after the step (= steer without lag)


def command_bounds(params: ActuatorParams) -> tuple[FloatArray, FloatArray]:
    """Low and high bounds of the command vector ``[speed (m/s), steer rate (rad/s)]``."""
    high = np.array([params.max_speed, params.max_steer_rate])
    return -high, high


def make_state(
    x: ArrayLike,
    y: ArrayLike,
    heading: ArrayLike,
    speed: ArrayLike = 0.0,
    steer: ArrayLike = 0.0,
) -> FloatArray:
    """A state array ``(..., 5)`` from its columns (broadcast together)."""
    columns = (np.asarray(c, dtype=float) for c in (x, y, heading, speed, steer))
    return np.stack(np.broadcast_arrays(*columns), axis=-1)


def curvature(state: ArrayLike, params: ActuatorParams) -> FloatArray:
    """Signed path curvature tan(φ) / l of each state, in m⁻¹."""
    s = np.asarray(state, dtype=float)
    return np.asarray(np.tan(s[..., STEER]) / params.wheelbase)


def _finite_array(name: str, value: Any, shape: tuple[int, ...] | None = None) -> FloatArray:
    """``value`` as a float array (broadcast to ``shape``); ValueError naming it if not finite."""
    if value is None:
        raise ValueError(f"{name} must be a finite number or array, got None")
    if (
        isinstance(value, np.ndarray)
        and value.dtype == np.float64
        and (shape is None or value.shape == shape)
        and np.isfinite(value).all()
    ):
        return value  # the common case in a simulation loop
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number or array, got {value!r}") from None
    if not np.all(np.isfinite(arr)):
        index = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        bad = arr[index] if index else arr
        where = f" at index {index}" if index else ""
        raise ValueError(f"{name} must be finite, got {float(bad)!r}{where}")
    if shape is not None:
        try:
            arr = np.broadcast_to(arr, shape)
        except ValueError:
            raise ValueError(
                f"{name} of shape {arr.shape} does not broadcast to the batch shape {shape}"
            ) from None
    return arr


def _check_steer_within(name: str, steer: FloatArray, max_steer: float | FloatArray) -> None:
    over = np.abs(steer) > np.asarray(max_steer) * (1 + _LIMIT_TOL)
    if np.any(over):
        index = tuple(int(i) for i in np.argwhere(over)[0])
        bound = np.broadcast_to(np.asarray(max_steer, dtype=float), over.shape)[index]
        raise ValueError(
            f"{name} {float(steer[index])!r}{f' at index {index}' if index else ''} "
            f"exceeds max_steer {float(bound)!r}"
        )


def step(
    state: ArrayLike,
    speed_command: ArrayLike,
    steer_rate_command: ArrayLike,
    params: Actuator,
    dt: float,
    substeps: int = 1,
    steer_command: ArrayLike | None = None,
) -> tuple[FloatArray, ActuatorReport]:
    """Advance states ``(..., 5)`` by ``dt`` seconds under commands held over the step.

    See :func:`step_path`, which also returns the pose after every substep.
    """
    new_state, report, _ = step_path(
        state, speed_command, steer_rate_command, params, dt, substeps, steer_command
    )
    return new_state, report


def step_path(
    state: ArrayLike,
    speed_command: ArrayLike,
    steer_rate_command: ArrayLike,
    params: Actuator,
    dt: float,
    substeps: int = 1,
    steer_command: ArrayLike | None = None,
) -> tuple[FloatArray, ActuatorReport, FloatArray]:
    """Advance states ``(..., 5)`` by ``dt`` seconds under commands held over the step.

    ``speed_command`` (m/s, signed) and ``steer_rate_command`` (rad/s) broadcast against the
    batch shape ``state.shape[:-1]``. ``steer_command`` (rad) is the commanded steering angle,
    required when ``params.steer_lag > 0`` (start it at the state's steering angle and pass
    ``report.steer_command`` back each step) and ignored otherwise.

    Returns the new states, an :class:`ActuatorReport` and the poses ``(x, y, heading)`` after
    each substep, shape ``(substeps, ..., 3)`` (for collision checks along the step). Raises
    ``ValueError`` for a non-finite command or state, a steering angle beyond ``max_steer``,
    ``dt`` not a finite positive number, or ``substeps`` not a positive integer.
    """
    require_positive("dt", dt)
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise ValueError(f"substeps must be a positive integer, got {substeps!r}")
    try:
        s = _float_array(state)
    except ValueError:
        _finite_array("state", state)
        raise
    if s.ndim == 0 or s.shape[-1] != STATE_SIZE:
        raise ValueError(f"state must have shape (..., {STATE_SIZE}), got {s.shape}")
    batch = s.shape[:-1]
    act, lagged = params.kernel_rows
    if lagged and steer_command is None:
        raise ValueError(
            f"steer_command is required with steer_lag={params.steer_lag!r}: start it at "
            "the steering angle and pass report.steer_command back each step"
        )
    try:
        v_cmd = broadcast_rows(_float_array(speed_command), batch, 0)
        r_cmd = broadcast_rows(_float_array(steer_rate_command), batch, 0)
        u0 = broadcast_rows(_float_array(steer_command if lagged else 0.0), batch, 0)
        act_rows = broadcast_rows(act, batch, 1)
    except (TypeError, ValueError):
        validate(s, speed_command, steer_rate_command, steer_command, params, lagged)
        raise
    m = math.prod(batch)
    new_state = np.empty((m, STATE_SIZE))
    poses = np.empty((substeps, m, 3))
    flags = np.empty((m, 3), dtype=bool)  # rate at limit, angle at limit, speed limited
    steer_rate, u1 = np.empty(m), np.empty(m)
    ok = _step_rows(
        np.ascontiguousarray(s).reshape(m, STATE_SIZE),
        v_cmd,
        r_cmd,
        u0,
        lagged,
        act_rows,
        dt,
        substeps,
        new_state,
        poses,
        flags,
        steer_rate,
        u1,
    )
    if not ok:
        validate(s, speed_command, steer_rate_command, steer_command, params, lagged)
        raise AssertionError("the integration kernel rejected inputs the validation accepts")
    report = ActuatorReport(
        steer_rate=steer_rate.reshape(batch),
        rate_at_limit=flags[:, 0].reshape(batch),
        angle_at_limit=flags[:, 1].reshape(batch),
        speed_command_limited=flags[:, 2].reshape(batch),
        steer_command=u1.reshape(batch),
    )
    return new_state.reshape(*batch, STATE_SIZE), report, poses.reshape(substeps, *batch, 3)


def _float_array(value: Any) -> FloatArray:
    if isinstance(value, np.ndarray) and value.dtype == np.float64:
        return value  # the common case in a simulation loop
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"expected a finite number or array, got {value!r}") from None


def validate(
    state: FloatArray,
    speed_command: ArrayLike,
    steer_rate_command: ArrayLike,
    steer_command: ArrayLike | None,
    params: Actuator,
    lagged: bool,
) -> None:
    """Raise the ``ValueError`` that names the first bad input (the kernel only detects it)."""
    _finite_array("state", state)
    batch = state.shape[:-1]
    _finite_array("speed_command", speed_command, batch)
    _finite_array("steer_rate_command", steer_rate_command, batch)
    _check_steer_within("state steering angle", state[..., STEER], params.max_steer)
    if lagged:
        u = _finite_array("steer_command", steer_command, batch)
        _check_steer_within("steer_command", u, params.max_steer)
    act, _ = params.kernel_rows
    np.broadcast_to(act, (*batch, len(ACTUATOR_FIELDS)))  # actuator arrays against the batch


@kernel
def step_row(
    j: int,
    state: FloatArray,
    speed_command: FloatArray,
    rate_command: FloatArray,
    steer_command: FloatArray,
    lagged: bool,
    act: FloatArray,
    dt: float,
    substeps: int,
    new_state: FloatArray,
    poses: FloatArray,
    flags: BoolArray,
    steer_rate: FloatArray,
    steer_command_out: FloatArray,
) -> bool:
    """Integrate row ``j`` (inputs of fewer rows repeat: row ``j % rows``; ``new_state`` may be
    ``state``); False on an input that is not finite or a steering angle beyond its limit."""
    nv, nr, nu, na = (
        speed_command.shape[0],
        rate_command.shape[0],
        steer_command.shape[0],
        act.shape[0],
    )
    h = dt / substeps
    p = act[j % na]
    wheelbase, max_steer, max_steer_rate, max_speed, max_accel = p[0], p[1], p[2], p[3], p[4]
    steer_lag, speed_lag = p[5], p[6]
    x, y, heading, speed, phi = state[j, 0], state[j, 1], state[j, 2], state[j, 3], state[j, 4]
    v_cmd, r_cmd = speed_command[j % nv], rate_command[j % nr]
    if not (
        np.isfinite(x)
        and np.isfinite(y)
        and np.isfinite(heading)
        and np.isfinite(speed)
        and np.isfinite(phi)
        and np.isfinite(v_cmd)
        and np.isfinite(r_cmd)
    ):
        return False
    if abs(phi) > max_steer * (1 + _LIMIT_TOL):
        return False
    phi = min(max(phi, -max_steer), max_steer)  # rounding only
    u = 0.0
    if lagged:
        u = steer_command[j % nu]
        if not np.isfinite(u) or abs(u) > max_steer * (1 + _LIMIT_TOL):
            return False
        u = min(max(u, -max_steer), max_steer)
    flags[j, 2] = abs(v_cmd) > max_speed
    target = min(max(v_cmd, -max_speed), max_speed)
    rate_at_limit = False
    phi_start = phi
    rate_threshold = max_steer_rate * h * (1 - _LIMIT_TOL)
    rate_limit = max_steer_rate * h
    for k in range(substeps):
        # Steering (without a lag anywhere in the batch the commanded angle is not used).
        if not lagged:
            change = min(max(r_cmd * h, -rate_limit), rate_limit)
            phi_next = min(max(phi + change, -max_steer), max_steer)
        else:
            # Linear lag driven by a ramp: e = u − φ obeys ė = ramp − e/τ.
            steer_lagged = steer_lag > 0
            u0 = u if steer_lagged else phi  # τ = 0: the commanded angle is the angle
            u1 = min(max(u0 + r_cmd * h, -max_steer), max_steer)
            ramp = (u1 - u0) / h
            memory = np.exp(-h / steer_lag) if steer_lagged else 0.0
            err1 = (ramp * steer_lag if steer_lagged else 0.0) + (
                u0 - phi - ramp * steer_lag
            ) * memory
            change = min(max(u1 - err1 - phi, -rate_limit), rate_limit)
            phi_next = min(max(phi + change, -max_steer), max_steer)
            u = u1
        rate_at_limit = rate_at_limit or abs(phi_next - phi) >= rate_threshold
        kappa = np.tan(0.5 * (phi + phi_next)) / wheelbase
        # Speed in closed form: phase 1 at the acceleration limit while the lag would ask
        # for more (without a lag: until the target), phase 2 the lag's exponential approach.
        err0 = target - speed
        direction = 1.0 if err0 > 0 else (-1.0 if err0 < 0 else 0.0)
        t1 = min(max((abs(err0) - max_accel * speed_lag) / max_accel, 0.0), h)
        v1 = speed + direction * max_accel * t1
        dist = 0.5 * (speed + v1) * t1
        t2 = h - t1
        if speed_lag > 0:
            err1 = target - v1
            speed = target - err1 * np.exp(-t2 / speed_lag)
            dist = dist + target * t2 + err1 * speed_lag * np.expm1(-t2 / speed_lag)
        else:
            speed = v1
            dist = dist + v1 * t2
        turn = kappa * dist
        # Chord of the arc: dist · sinc(turn / 2), as numpy's sinc(turn / 2π) computes it.
        z = np.pi * (turn / (2 * np.pi))
        if z == 0.0:
            z = _EPS
        chord = dist * (np.sin(z) / z)
        mid_heading = heading + 0.5 * turn
        x = x + chord * np.cos(mid_heading)
        y = y + chord * np.sin(mid_heading)
        heading = heading + turn
        phi = phi_next
        poses[k, j, 0], poses[k, j, 1], poses[k, j, 2] = x, y, heading
    new_state[j, 0], new_state[j, 1], new_state[j, 2] = x, y, heading
    new_state[j, 3], new_state[j, 4] = speed, phi
    flags[j, 0] = rate_at_limit
    flags[j, 1] = abs(phi) >= max_steer * (1 - _LIMIT_TOL)
    steer_rate[j] = (phi - phi_start) / dt
    steer_command_out[j] = u if lagged else phi
    return True


@kernel
def _step_rows(
    state: FloatArray,
    speed_command: FloatArray,
    rate_command: FloatArray,
    steer_command: FloatArray,
    lagged: bool,
    act: FloatArray,
    dt: float,
    substeps: int,
    new_state: FloatArray,
    poses: FloatArray,
    flags: BoolArray,
    steer_rate: FloatArray,
    steer_command_out: FloatArray,
) -> bool:
    """:func:`step_row` of every row; False (nothing then valid) at the first bad input."""
    for j in range(state.shape[0]):
        if not step_row(
            j,
            state,
            speed_command,
            rate_command,
            steer_command,
            lagged,
            act,
            dt,
            substeps,
            new_state,
            poses,
            flags,
            steer_rate,
            steer_command_out,
        ):
            return False
    return True


__all__ = [
    "HEADING",
    "SPEED",
    "STATE_SIZE",
    "STEER",
    "Actuator",
    "ActuatorArrays",
    "ActuatorParams",
    "ActuatorReport",
    "X",
    "Y",
    "command_bounds",
    "curvature",
    "make_state",
    "step",
    "step_path",
]
