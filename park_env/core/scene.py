"""The parallel-parking scene of the benchmark contract, built from its parameters alone.

World frame: x along the kerb in the direction of traffic, y towards the street; the origin is
the rear-axle midpoint of the ego vehicle in its goal pose, heading 0. Obstacles are the parked
car behind the slot, the parked car ahead of it (both rectangles with their kerb-side edge on the
line ``y = −W/2``), the kerb line ``y = −(W/2 + kerb_gap)`` and the far side of the street
``y = street_width``. The ego starts stopped at ``(start_x, start_y)`` with heading
``start_heading``; by default on the driving line, ``start_y = lateral_offset``, heading 0.

:class:`SceneParams` holds the parameters as given (``None`` means the vehicle-dependent
default); :func:`build_scene` resolves the defaults and returns a :class:`Scene` with every
value filled in and the obstacles as arrays, ready for :mod:`park_env.core.geometry`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np

from park_env.core.geometry import FloatArray, footprint_clearance, footprint_collides
from park_env.core.jit import kernel
from park_env.core.path import PathSamples
from park_env.core.vehicle import VehicleParams, require_finite, require_positive


# The obstacles' geometry as kernels, so that the batched env's table resets
# (park_env.envs.step_kernel.start_rows) write the same numbers without building a Scene.
@kernel
def kerb_line_y(width: float, kerb_gap: float) -> float:
    """y of the kerb line: ``kerb_gap`` beyond the ego's kerb-side edge in the goal pose."""
    return -(width / 2 + kerb_gap)


@kernel
def fill_obstacle_boxes(
    width: float,
    rear_overhang: float,
    rear_gap: float,
    slot_length: float,
    parked_width: float,
    parked_length: float,
    out: FloatArray,
) -> None:
    """:attr:`Scene.boxes` into ``out`` (2, 4) from the scene's numbers (``width`` and
    ``rear_overhang`` of the ego)."""
    y0 = -width / 2
    y1 = y0 + parked_width
    x_behind = -rear_overhang - rear_gap  # the rear car's front face
    x_ahead = x_behind + slot_length
    out[0, 0], out[0, 1] = x_behind - parked_length, x_behind
    out[1, 0], out[1, 1] = x_ahead, x_ahead + parked_length
    for b in range(2):
        out[b, 2], out[b, 3] = y0, y1


# Vehicle-relative defaults, chosen so that the default scene parks in one continuous manoeuvre.
DEFAULT_SLOT_LENGTHS = 2.0  # × vehicle length
DEFAULT_LANE_GAP = 0.5  # × vehicle width: lateral gap between the ego and the parked cars
DEFAULT_STREET_GAP = 1.0  # × vehicle width: gap between the ego and the far side of the street


@dataclass(frozen=True)
class SceneParams:
    """Scene parameters of the contract; ``None`` takes the vehicle-dependent default."""

    slot_length: float | None = None
    goal_rear_gap: float | None = None
    kerb_gap: float | None = None
    parked_width: float | None = None
    parked_length: float | None = None
    street_width: float | None = None
    lateral_offset: float | None = None
    start_x: float | None = None
    start_y: float | None = None
    start_heading: float | None = None

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> SceneParams:
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown scene parameter(s) {unknown}; known: {sorted(known)}")
        return cls(**values)


@dataclass(frozen=True)
class Scene:
    """A fully resolved scene (metres, radians)."""

    slot_length: float
    goal_rear_gap: float
    kerb_gap: float
    parked_width: float
    parked_length: float
    street_width: float
    lateral_offset: float
    start_x: float
    start_y: float
    start_heading: float
    vehicle: VehicleParams

    # -- derived geometry -------------------------------------------------------------------
    @property
    def kerb_y(self) -> float:
        return kerb_line_y(self.vehicle.width, self.kerb_gap)

    @property
    def far_y(self) -> float:
        return self.street_width

    @property
    def rear_car_front_x(self) -> float:
        """x of the front face of the parked car behind the slot."""
        return -self.vehicle.rear_overhang - self.goal_rear_gap

    @property
    def front_gap(self) -> float:
        """Gap between the ego's front bumper and the car ahead, in the goal pose."""
        return self.slot_length - self.vehicle.length - self.goal_rear_gap

    @property
    def corner(self) -> tuple[float, float]:
        """C = (Cx, Cy): the street-side rear corner of the parked car ahead."""
        cx = self.rear_car_front_x + self.slot_length
        cy = self.parked_width - self.vehicle.width / 2
        return cx, cy

    @property
    def boxes(self) -> FloatArray:
        """The two parked cars as ``(xmin, xmax, ymin, ymax)``, behind then ahead."""
        v = self.vehicle
        out = np.empty((2, 4))
        fill_obstacle_boxes(
            v.width,
            v.rear_overhang,
            self.goal_rear_gap,
            self.slot_length,
            self.parked_width,
            self.parked_length,
            out,
        )
        return out

    @property
    def start_pose(self) -> tuple[float, float, float]:
        return (self.start_x, self.start_y, self.start_heading)

    @property
    def starts_on_driving_line(self) -> bool:
        """Whether the start pose is on the driving line, heading 0 (the one-shot start)."""
        return self.start_y == self.lateral_offset and self.start_heading == 0.0

    @property
    def goal_pose(self) -> tuple[float, float, float]:
        return (0.0, 0.0, 0.0)

    # -- exact checks -----------------------------------------------------------------------
    def collides(self, poses: Any, margin: float = 0.0) -> Any:
        """Whether the ego footprint at each pose ``(..., 3)``, grown by ``margin`` (m) on every
        side, overlaps an obstacle."""
        v = self.vehicle
        return footprint_collides(
            poses,
            self.boxes,
            self.kerb_y,
            self.far_y,
            v.length + 2 * margin,
            v.width + 2 * margin,
            v.rear_overhang + margin,
        )

    def clearance(self, poses: Any) -> Any:
        """Distance from the ego footprint at each pose to the nearest obstacle (0: overlap)."""
        v = self.vehicle
        return footprint_clearance(
            poses, self.boxes, self.kerb_y, self.far_y, v.length, v.width, v.rear_overhang
        )

    def path_collides(self, poses: Any, margin: float = 0.0) -> bool:
        """Whether a sampled path (``(M, 3)`` poses) hits an obstacle anywhere."""
        return bool(np.any(self.collides(poses, margin)))

    def to_dict(self) -> dict[str, float]:
        d = asdict(self)
        d.pop("vehicle")
        return d


def infeasibility_reason(scene: Scene) -> str | None:
    """Why no manoeuvre can park in ``scene``, found before any planning; None if none."""
    v = scene.vehicle
    if scene.front_gap < 0:
        return (
            f"slot_length={scene.slot_length:.3f} m is shorter than the vehicle plus the rear gap "
            f"({v.length + scene.goal_rear_gap:.3f} m)"
        )
    if np.any(scene.collides(np.array(scene.goal_pose))):
        return "the goal pose overlaps an obstacle (kerb or parked car)"
    return None


CURVATURE_TOLERANCE = 1e-9  # m⁻¹, for floating-point round-off in |κ| ≤ 1/Rmin


def path_problem(scene: Scene, path: PathSamples, margin: float = 0.0) -> str | None:
    """Why a sampled path fails the exact checks every planned path must pass, or None: the
    footprint (grown by ``margin``, m) collision-free at every sample and |κ| ≤ 1/Rmin."""
    hits = scene.collides(path.poses, margin)
    if np.any(hits):
        i = int(np.argmax(hits))
        within = f" within {margin * 100:.0f} cm" if margin > 0 else ""
        return f"collides{within} at s={path.s[i]:.3f} m (x={path.x[i]:.3f}, y={path.y[i]:.3f})"
    v = scene.vehicle
    kmax = float(np.max(np.abs(path.curvature)))
    if kmax > v.max_curvature + CURVATURE_TOLERANCE:
        return f"|curvature| reaches {kmax:.4f} > 1/Rmin = {v.max_curvature:.4f} m^-1"
    return None


def default_scene_params(vehicle: VehicleParams) -> dict[str, float]:
    """The defaults :func:`build_scene` uses for ``vehicle`` where a parameter is ``None``."""
    parked_width = vehicle.width
    lateral_offset = parked_width + DEFAULT_LANE_GAP * vehicle.width
    return {
        "slot_length": DEFAULT_SLOT_LENGTHS * vehicle.length,
        "kerb_gap": 0.1 * vehicle.width,
        "parked_width": parked_width,
        "parked_length": vehicle.length,
        "lateral_offset": lateral_offset,
        "street_width": lateral_offset + vehicle.width / 2 + DEFAULT_STREET_GAP * vehicle.width,
    }


def build_scene(vehicle: VehicleParams, params: SceneParams | None = None) -> Scene:
    """Resolve defaults, validate, and return the scene.

    Raises ``ValueError`` naming the parameter for a non-positive or non-finite length, and for
    a start pose that overlaps an obstacle. A slot shorter than the vehicle is a valid scene
    (the planner reports it infeasible).
    """
    params = params or SceneParams()
    defaults = default_scene_params(vehicle)
    values: dict[str, float] = {}
    for name in ("slot_length", "kerb_gap", "parked_width", "parked_length", "street_width"):
        given = getattr(params, name)
        value = defaults[name] if given is None else given
        require_positive(name, value)
        values[name] = float(value)
    lateral_offset = (
        defaults["lateral_offset"] if params.lateral_offset is None else params.lateral_offset
    )
    require_positive("lateral_offset", lateral_offset)
    values["lateral_offset"] = float(lateral_offset)

    free = values["slot_length"] - vehicle.length
    rear_gap = params.goal_rear_gap
    if rear_gap is None:
        rear_gap = max(0.0, min(0.1 * vehicle.length, free / 2))
    require_finite("goal_rear_gap", rear_gap)
    if rear_gap < 0 or (params.goal_rear_gap is not None and rear_gap == 0):
        raise ValueError(
            f"goal_rear_gap must be > 0, got {rear_gap!r}: at 0 the goal pose touches the car "
            "behind, and touching counts as a collision"
        )
    values["goal_rear_gap"] = float(rear_gap)

    start_x = params.start_x
    if start_x is None:
        start_x = -rear_gap  # rear bumper abreast the front face of the car behind
    require_finite("start_x", start_x)
    values["start_x"] = float(start_x)
    start_y = values["lateral_offset"] if params.start_y is None else params.start_y
    require_finite("start_y", start_y)
    values["start_y"] = float(start_y)
    start_heading = 0.0 if params.start_heading is None else params.start_heading
    require_finite("start_heading", start_heading)
    values["start_heading"] = float(start_heading)

    if values["street_width"] <= values["lateral_offset"]:
        raise ValueError(
            f"street_width ({values['street_width']!r}) must exceed lateral_offset "
            f"({values['lateral_offset']!r})"
        )
    scene = Scene(vehicle=vehicle, **values)
    if scene.collides(np.array(scene.start_pose)):
        raise ValueError(
            f"the start pose (start_x={scene.start_x!r}, start_y={scene.start_y!r}, "
            f"start_heading={scene.start_heading!r}) overlaps an obstacle "
            f"(street_width={scene.street_width!r}, parked_width={scene.parked_width!r})"
        )
    return scene


def scene_from_dict(vehicle: VehicleParams, values: dict[str, Any]) -> Scene:
    """Rebuild a scene from a plan file's or log's ``scene`` object."""
    return build_scene(vehicle, SceneParams.from_dict(values))
