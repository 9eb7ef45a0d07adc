"""When the goal counts as reached: the success tolerance of the benchmark contract."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

from park_env.core.fields import check_fields, require


@dataclass(frozen=True)
class SuccessTolerance:
    """When the goal counts as reached (the contract's defaults); errors in the goal frame.

    * ``longitudinal``: m, |x error| of the rear-axle midpoint along the goal heading.
    * ``lateral``: m, |y error| across it.
    * ``heading``: rad, |heading error| (wrapped to [−π, π]); default 2° = 0.0349 rad.
    * ``stopped_speed``: m/s; the vehicle is *stopped* (at rest) when |speed| < this. The same
      threshold defines rest for the ``stops`` and ``dry_steer`` metrics.
    """

    longitudinal: float = 0.10
    lateral: float = 0.05
    heading: float = math.radians(2.0)
    stopped_speed: float = 0.01

    def __post_init__(self) -> None:
        check_fields(self)
        for f in fields(self):
            value = getattr(self, f.name)
            require("SuccessTolerance", f.name, value, value > 0, "> 0")
        require("SuccessTolerance", "heading", self.heading, self.heading < math.pi, "< pi rad")

    def to_dict(self) -> dict[str, float]:
        return asdict(self)
