"""Top-down rendering of a parking scene with pygame, as a pure function of the arrays passed in.

:func:`draw_frame` draws the street (pavement and kerb, the far side), the two parked cars, the
goal footprint, the reference path, the executed trace and the ego vehicle with its wheels (the
front wheels turned by the steering angle) and returns an ``(H, W, 3)`` ``uint8`` array. It
needs no window: without a display, :func:`use_dummy_video_if_headless` selects SDL's dummy
video driver before any window is opened. :class:`ParkingRenderer` adds the gymnasium render
modes (``rgb_array`` returns the frame, ``human`` shows it in a window).

The view (the world rectangle shown) depends only on the scene and the reference path, so the
frames of one episode share it; pass ``view`` to fix it explicitly.
"""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np
import pygame
from numpy.typing import ArrayLike, NDArray

from park_env.core.geometry import FloatArray, footprint_corners
from park_env.core.scene import Scene
from park_env.core.vehicle import VehicleParams

Colour = tuple[int, int, int]
View = tuple[float, float, float, float]  # world xmin, xmax, ymin, ymax (m)

ASPHALT: Colour = (58, 60, 66)
PAVEMENT: Colour = (150, 150, 146)
KERB: Colour = (235, 235, 225)
FAR_SIDE: Colour = (110, 84, 64)
PARKED: Colour = (62, 104, 178)
PARKED_EDGE: Colour = (28, 46, 84)
GOAL: Colour = (80, 200, 120)
REFERENCE: Colour = (240, 200, 40)
TRACE: Colour = (236, 96, 60)
EGO: Colour = (244, 244, 248)
EGO_EDGE: Colour = (200, 40, 40)
WHEEL: Colour = (16, 16, 16)

RENDER_MODES = ("human", "rgb_array")


def use_dummy_video_if_headless() -> None:
    """Select SDL's dummy video driver when there is no display (and none was chosen)."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


def scene_view(scene: Scene, reference_xy: ArrayLike | None = None) -> View:
    """The world rectangle to show: both parked cars' inner halves, the street, the start, and
    the reference path with room for the vehicle's front."""
    v = scene.vehicle
    boxes = scene.boxes
    xmin = min(boxes[0, 1] - 0.6 * v.length, scene.start_x - v.rear_overhang - 0.3 * v.length)
    xmax = max(boxes[1, 0] + 0.6 * v.length, scene.start_x + v.front_reach + 0.3 * v.length)
    if reference_xy is not None:
        ref = np.asarray(reference_xy, dtype=float).reshape(-1, 2)
        if len(ref):
            xmin = min(xmin, float(ref[:, 0].min()) - v.length)
            xmax = max(xmax, float(ref[:, 0].max()) + v.length)
    margin = 0.15 * v.width
    return (xmin, xmax, scene.kerb_y - margin, scene.far_y + margin)


class _Projection:
    """World (m) to pixel coordinates: uniform scale, view centred, y up on screen."""

    def __init__(self, view: View, width: int, height: int) -> None:
        xmin, xmax, ymin, ymax = view
        if not (xmax > xmin and ymax > ymin):
            raise ValueError(f"view must have xmin < xmax and ymin < ymax, got {view!r}")
        self.scale = min(width / (xmax - xmin), height / (ymax - ymin))  # px per metre
        self.x0 = 0.5 * (xmin + xmax) - 0.5 * width / self.scale
        self.y0 = 0.5 * (ymin + ymax) - 0.5 * height / self.scale
        self.height = height

    def __call__(self, xy: ArrayLike) -> list[tuple[float, float]]:
        p = np.asarray(xy, dtype=float).reshape(-1, 2)
        px = (p[:, 0] - self.x0) * self.scale
        py = self.height - (p[:, 1] - self.y0) * self.scale
        return list(zip(px.tolist(), py.tolist(), strict=True))

    def y(self, world_y: float) -> float:
        return self.height - (world_y - self.y0) * self.scale


def _rectangle(centre: FloatArray, heading: float, length: float, width: float) -> FloatArray:
    """Corners (4, 2) of a rectangle centred at ``centre`` along ``heading``."""
    c, s = np.cos(heading), np.sin(heading)
    along = np.array([-1, 1, 1, -1]) * length / 2
    side = np.array([-1, -1, 1, 1]) * width / 2
    return np.stack([centre[0] + along * c - side * s, centre[1] + along * s + side * c], axis=-1)


def _polyline(
    surface: pygame.Surface, project: _Projection, xy: ArrayLike | None, colour: Colour, px: int
) -> None:
    if xy is None:
        return
    points = project(xy)
    if len(points) >= 2:
        pygame.draw.lines(surface, colour, False, points, px)


def draw_frame(
    scene: Scene,
    pose: ArrayLike,
    steer: float,
    *,
    reference_xy: ArrayLike | None = None,
    trace_xy: ArrayLike | None = None,
    width: int = 600,
    height: int = 300,
    view: View | None = None,
    vehicle: VehicleParams | None = None,
) -> NDArray[np.uint8]:
    """An ``(height, width, 3)`` uint8 image of the scene with the ego at ``pose`` (x, y, heading).

    ``steer`` (rad) turns the front wheels; ``reference_xy`` and ``trace_xy`` are ``(M, 2)``
    polylines (m); ``vehicle`` (default: the scene's) sets the drawn wheelbase, e.g. a plant
    with a disturbed wheelbase.
    """
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"{name} must be a positive integer (px), got {value!r}")
    p = np.asarray(pose, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"pose must be three finite numbers (x, y, heading), got {pose!r}")
    if not np.isfinite(steer):
        raise ValueError(f"steer must be finite, got {steer!r}")
    v = vehicle or scene.vehicle
    project = _Projection(view or scene_view(scene, reference_xy), width, height)
    line_px = max(1, round(0.02 * project.scale))

    surface = pygame.Surface((width, height))
    surface.fill(ASPHALT)
    kerb_px = project.y(scene.kerb_y)
    far_px = project.y(scene.far_y)
    surface.fill(PAVEMENT, pygame.Rect(0, round(kerb_px), width, height))
    surface.fill(FAR_SIDE, pygame.Rect(0, 0, width, max(0, round(far_px))))
    pygame.draw.line(surface, KERB, (0, kerb_px), (width, kerb_px), max(2, line_px))

    for xmin, xmax, ymin, ymax in scene.boxes:
        corners = project([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]])
        pygame.draw.polygon(surface, PARKED, corners)
        pygame.draw.polygon(surface, PARKED_EDGE, corners, line_px)

    goal = footprint_corners(np.array(scene.goal_pose), v.length, v.width, v.rear_overhang)
    pygame.draw.polygon(surface, GOAL, project(goal), line_px)
    _polyline(surface, project, reference_xy, REFERENCE, max(2, line_px))
    _polyline(surface, project, trace_xy, TRACE, max(2, line_px))

    body = footprint_corners(p, v.length, v.width, v.rear_overhang)
    pygame.draw.polygon(surface, EGO, project(body))
    pygame.draw.polygon(surface, EGO_EDGE, project(body), line_px)
    x, y, heading = p
    c, s = np.cos(heading), np.sin(heading)
    half_track = 0.4 * v.width
    wheel_length = min(0.25 * v.wheelbase, 0.15 * v.length)
    wheel_width = 0.12 * v.width
    for along, angle in ((0.0, heading), (v.wheelbase, heading + float(steer))):
        for side in (-half_track, half_track):
            centre = np.array([x + along * c - side * s, y + along * s + side * c])
            wheel = _rectangle(centre, angle, wheel_length, wheel_width)
            pygame.draw.polygon(surface, WHEEL, project(wheel))

    # surfarray indexes (x, y); images are (row, column).
    return np.ascontiguousarray(pygame.surfarray.array3d(surface).transpose(1, 0, 2))


def save_png(frame: ArrayLike, path: str | Path) -> Path:
    """Write an ``(H, W, 3)`` uint8 frame as a PNG file; returns the path."""
    image = np.asarray(frame)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"frame must be an (H, W, 3) uint8 array, got {image.dtype} {image.shape}")
    out = Path(path)
    pygame.image.save(pygame.surfarray.make_surface(image.transpose(1, 0, 2)), str(out))
    return out


class ParkingRenderer:
    """Gymnasium-style rendering: ``rgb_array`` returns frames, ``human`` shows a window."""

    def __init__(self, render_mode: str, width: int = 600, height: int = 300) -> None:
        if render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode must be one of {list(RENDER_MODES)}, got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.width = width
        self.height = height
        self._window: pygame.Surface | None = None

    def render(
        self,
        scene: Scene,
        pose: ArrayLike,
        steer: float,
        *,
        reference_xy: ArrayLike | None = None,
        trace_xy: ArrayLike | None = None,
        vehicle: VehicleParams | None = None,
    ) -> NDArray[np.uint8] | None:
        """The frame (``rgb_array``), or ``None`` after showing it (``human``)."""
        frame = draw_frame(
            scene,
            pose,
            steer,
            reference_xy=reference_xy,
            trace_xy=trace_xy,
            width=self.width,
            height=self.height,
            vehicle=vehicle,
        )
        if self.render_mode == "rgb_array":
            return frame
        self.show(frame)
        return None

    def show(self, frame: NDArray[np.uint8]) -> None:
        """Show ``frame`` in the window, opening it on first use."""
        if self._window is None:
            use_dummy_video_if_headless()
            pygame.display.init()
            pygame.display.set_caption("park_env")
            self._window = pygame.display.set_mode((self.width, self.height))
        self._window.blit(pygame.surfarray.make_surface(frame.transpose(1, 0, 2)), (0, 0))
        pygame.event.pump()  # keep the window responsive
        pygame.display.flip()

    def close(self) -> None:
        if self._window is not None:
            pygame.display.quit()
            self._window = None
