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
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from park_env.core.geometry import BoolArray, FloatArray
from park_env.core.vehicle import VehicleParams, require_finite, require_positive

X, Y, HEADING, SPEED, STEER = 0, 1, 2, 3, 4
STATE_SIZE = 5

# Defaults derived from a vehicle preset by ActuatorParams.from_vehicle.
DEFAULT_MAX_SPEED_FACTOR = 2.0  # max_speed = 2 × cruise_speed
DEFAULT_ACCEL_TIME = 0.5  # s from rest to cruise speed at max_accel

# Relative tolerance for "at the limit" and for a state's steering angle within its limit.
_LIMIT_TOL = 1e-9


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


Actuator = ActuatorParams | ActuatorArrays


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


def _advance_speed(
    v0: FloatArray, target: FloatArray, params: Actuator, h: float
) -> tuple[FloatArray, FloatArray]:
    """Speed after h and signed distance travelled, in closed form.

    Phase 1 runs at the acceleration limit while the lag would ask for more (without a lag: until
    the target is reached); phase 2 is the exponential approach of the lag.
    """
    a, tau = params.max_accel, params.speed_lag
    err0 = target - v0
    direction = np.sign(err0)
    t1 = np.minimum(np.maximum((np.abs(err0) - a * tau) / a, 0.0), h)
    v1 = v0 + direction * a * t1
    dist = 0.5 * (v0 + v1) * t1
    t2 = h - t1
    if np.ndim(tau) == 0 and tau == 0.0:
        # Phase 1 ended at the target (or lasted the whole substep, t2 = 0).
        return v1, dist + v1 * t2
    lagged = np.asarray(tau) > 0
    safe_tau = np.where(lagged, tau, 1.0)
    err1 = target - v1
    decay = np.exp(-t2 / safe_tau)
    lag_dist = dist + target * t2 + err1 * safe_tau * np.expm1(-t2 / safe_tau)
    return (
        np.where(lagged, target - err1 * decay, v1),
        np.where(lagged, lag_dist, dist + v1 * t2),
    )


def _advance_steer(
    phi0: FloatArray,
    u0: FloatArray | None,
    rate_command: FloatArray,
    params: Actuator,
    h: float,
) -> tuple[FloatArray, FloatArray | None]:
    """Steering angle (and commanded angle, with a lag) after h."""
    limit, rate_limit = params.max_steer, params.max_steer_rate * h
    if u0 is None:
        change = np.minimum(np.maximum(rate_command * h, -rate_limit), rate_limit)
        return np.minimum(np.maximum(phi0 + change, -limit), limit), None
    tau = np.asarray(params.steer_lag)
    lagged = tau > 0
    # Without a lag (τ = 0 in a batch) the commanded angle is the angle itself.
    u0 = np.where(lagged, u0, phi0)
    u1 = np.clip(u0 + rate_command * h, -limit, limit)
    ramp = (u1 - u0) / h
    # Linear lag driven by a ramp: e = u − φ obeys ė = ramp − e/τ.
    safe_tau = np.where(lagged, tau, 1.0)
    memory = np.where(lagged, np.exp(-h / safe_tau), 0.0)
    err1 = np.where(lagged, ramp * tau, 0.0) + (u0 - phi0 - ramp * tau) * memory
    change = np.clip(u1 - err1 - phi0, -rate_limit, rate_limit)
    return np.clip(phi0 + change, -limit, limit), u1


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
    s = _finite_array("state", state)
    if s.ndim == 0 or s.shape[-1] != STATE_SIZE:
        raise ValueError(f"state must have shape (..., {STATE_SIZE}), got {s.shape}")
    batch = s.shape[:-1]
    v_cmd = _finite_array("speed_command", speed_command, batch)
    r_cmd = _finite_array("steer_rate_command", steer_rate_command, batch)
    x, y, heading = s[..., X], s[..., Y], s[..., HEADING]
    speed, phi = s[..., SPEED], s[..., STEER]
    _check_steer_within("state steering angle", phi, params.max_steer)
    phi = np.minimum(np.maximum(phi, -params.max_steer), params.max_steer)  # rounding only

    u: FloatArray | None = None
    if np.any(np.asarray(params.steer_lag) > 0):
        if steer_command is None:
            raise ValueError(
                f"steer_command is required with steer_lag={params.steer_lag!r}: start it at "
                "the steering angle and pass report.steer_command back each step"
            )
        u = _finite_array("steer_command", steer_command, batch)
        _check_steer_within("steer_command", u, params.max_steer)
        u = np.clip(u, -params.max_steer, params.max_steer)

    speed_limited = np.abs(v_cmd) > params.max_speed
    target = np.minimum(np.maximum(v_cmd, -params.max_speed), params.max_speed)
    h = dt / substeps
    rate_at_limit = np.zeros(batch, dtype=bool)
    phi_start = phi
    poses = np.empty((substeps, *batch, 3))
    rate_threshold = params.max_steer_rate * h * (1 - _LIMIT_TOL)
    for k in range(substeps):
        phi_next, u = _advance_steer(phi, u, r_cmd, params, h)
        rate_at_limit |= np.abs(phi_next - phi) >= rate_threshold
        kappa = np.tan(0.5 * (phi + phi_next)) / params.wheelbase
        speed, dist = _advance_speed(speed, target, params, h)
        turn = kappa * dist
        chord = dist * np.sinc(turn / (2 * np.pi))  # np.sinc(z) = sin(πz)/(πz)
        mid_heading = heading + 0.5 * turn
        x = x + chord * np.cos(mid_heading)
        y = y + chord * np.sin(mid_heading)
        heading = heading + turn
        phi = phi_next
        poses[k, ..., 0], poses[k, ..., 1], poses[k, ..., 2] = x, y, heading

    new_state = np.empty((*batch, STATE_SIZE))
    new_state[..., X], new_state[..., Y], new_state[..., HEADING] = x, y, heading
    new_state[..., SPEED], new_state[..., STEER] = speed, phi
    report = ActuatorReport(
        steer_rate=np.asarray((phi - phi_start) / dt),
        rate_at_limit=rate_at_limit,
        angle_at_limit=np.asarray(np.abs(phi) >= params.max_steer * (1 - _LIMIT_TOL)),
        speed_command_limited=np.asarray(speed_limited),
        steer_command=np.asarray(phi if u is None else u),
    )
    return new_state, report, poses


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
