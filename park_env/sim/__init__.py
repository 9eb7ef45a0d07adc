"""Vehicle simulation of park_env: batched kinematics with a limited actuator, range sensors.

:mod:`park_env.sim.kinematics` and :mod:`park_env.sim.sensors` are pure numpy (no gymnasium,
pygame or matplotlib) and work on one vehicle or a batch. :mod:`park_env.sim.hw_vehicle` wraps
the same kinematics in a highway-env vehicle; import it explicitly, since highway-env brings in
gymnasium and pygame.
"""

from park_env.sim.kinematics import (
    HEADING,
    SPEED,
    STATE_SIZE,
    STEER,
    ActuatorParams,
    ActuatorReport,
    X,
    Y,
    command_bounds,
    curvature,
    make_state,
    step,
)
from park_env.sim.sensors import SensorLayout, default_layout, ranges

__all__ = [
    "HEADING",
    "SPEED",
    "STATE_SIZE",
    "STEER",
    "ActuatorParams",
    "ActuatorReport",
    "SensorLayout",
    "X",
    "Y",
    "command_bounds",
    "curvature",
    "default_layout",
    "make_state",
    "ranges",
    "step",
]
