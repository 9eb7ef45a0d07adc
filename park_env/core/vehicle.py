"""Vehicle parameters: a frozen, validated description of a car-like vehicle.

The reference point is the midpoint of the rear axle (the seed's point *i*). The footprint is
the rectangle ``length × width`` that reaches ``rear_overhang`` behind the rear axle and
``front_reach = length − rear_overhang`` ahead of it.

Presets
-------
ROMEO-3R and ROMEO-4R come from the seed paper's section 4. The paper gives no overhangs, so we
choose them:

* ROMEO-3R (1.34 m long, wheelbase 0.94 m): rear overhang 0.20 m, front reach 1.14 m.
* ROMEO-4R (2.10 m long, wheelbase 1.64 m): rear overhang 0.20 m, front reach 1.90 m.
* ``car``, a compact passenger car (4.50 m × 1.80 m, wheelbase 2.70 m): rear overhang 0.80 m,
  front reach 3.70 m, steering limit 0.60 rad, steering rate 0.50 rad/s at the road wheels.

``min_radius`` is always derived, ``wheelbase / tan(max_steer)``. For ROMEO-3R that gives
0.671 m (curvature 1.49 m⁻¹), not the 1.4 m⁻¹ the paper states: we keep the value implied by
the stated steering limit so that planner and plant agree.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any


def require_positive(name: str, value: float) -> None:
    """Raise ``ValueError`` naming ``name`` unless ``value`` is a finite number > 0."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise ValueError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


def require_finite(name: str, value: float) -> None:
    """Raise ``ValueError`` naming ``name`` unless ``value`` is a finite number."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise ValueError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")


@dataclass(frozen=True)
class VehicleParams:
    """Geometry and actuator limits of a car-like vehicle (SI units, radians)."""

    name: str
    length: float  # m, bumper to bumper
    width: float  # m
    wheelbase: float  # m, l in the seed
    rear_overhang: float  # m, rear axle to rear bumper
    max_steer: float  # rad, φmax
    max_steer_rate: float  # rad/s, φ̇max
    cruise_speed: float  # m/s, the seed's v_ini
    min_speed: float  # m/s, the seed's v_thr: slowest speed the speed controller holds

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        for field in (
            "length",
            "width",
            "wheelbase",
            "max_steer",
            "max_steer_rate",
            "cruise_speed",
            "min_speed",
        ):
            require_positive(field, getattr(self, field))
        require_finite("rear_overhang", self.rear_overhang)
        if self.rear_overhang < 0:
            raise ValueError(f"rear_overhang must be >= 0, got {self.rear_overhang!r}")
        if self.rear_overhang + self.wheelbase > self.length:
            raise ValueError(
                f"rear_overhang + wheelbase ({self.rear_overhang + self.wheelbase!r}) "
                f"exceeds length ({self.length!r})"
            )
        if self.max_steer >= math.pi / 2:
            raise ValueError(f"max_steer must be < pi/2 rad, got {self.max_steer!r}")
        if self.min_speed >= self.cruise_speed:
            raise ValueError(
                f"min_speed ({self.min_speed!r}) must be below cruise_speed ({self.cruise_speed!r})"
            )

    @property
    def front_reach(self) -> float:
        """Distance from the rear axle to the front bumper (the seed's *l* in eq. 5)."""
        return self.length - self.rear_overhang

    @property
    def min_radius(self) -> float:
        """Rmin = l / tan φmax, the tightest turning radius of the rear-axle midpoint."""
        return self.wheelbase / math.tan(self.max_steer)

    @property
    def max_curvature(self) -> float:
        return 1.0 / self.min_radius

    def with_changes(self, **changes: Any) -> VehicleParams:
        """A copy with some fields replaced (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


ROMEO_3R = VehicleParams(
    name="romeo-3r",
    length=1.34,
    width=0.70,
    wheelbase=0.94,
    rear_overhang=0.20,
    max_steer=0.95,
    max_steer_rate=0.38,
    cruise_speed=0.2,
    min_speed=0.08,
)

ROMEO_4R = VehicleParams(
    name="romeo-4r",
    length=2.10,
    width=1.20,
    wheelbase=1.64,
    rear_overhang=0.20,
    max_steer=0.58,
    max_steer_rate=0.38,
    cruise_speed=0.3,
    min_speed=0.1,
)

CAR = VehicleParams(
    name="car",
    length=4.50,
    width=1.80,
    wheelbase=2.70,
    rear_overhang=0.80,
    max_steer=0.60,
    max_steer_rate=0.50,
    cruise_speed=1.0,
    min_speed=0.2,
)

PRESETS: dict[str, VehicleParams] = {v.name: v for v in (ROMEO_3R, ROMEO_4R, CAR)}


def vehicle_preset(name: str) -> VehicleParams:
    """The preset called ``name`` (``romeo-3r``, ``romeo-4r`` or ``car``)."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(
            f"unknown vehicle preset {name!r}; choose one of {sorted(PRESETS)}"
        ) from None
