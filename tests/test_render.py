"""Rendering: frames show the scene and the vehicle where they are, headless."""

from __future__ import annotations

import numpy as np
import pygame
import pytest

from park_env.core.scene import build_scene
from park_env.core.vehicle import vehicle_preset
from park_env.viz.render import (
    ASPHALT,
    EGO,
    FAR_SIDE,
    GOAL,
    PARKED,
    PAVEMENT,
    REFERENCE,
    TRACE,
    WHEEL,
    ParkingRenderer,
    draw_frame,
    save_png,
)

VEHICLE = vehicle_preset("romeo-4r")
SCENE = build_scene(VEHICLE)
W, H = 600, 300
# An explicit view with the frame's aspect ratio: pixel = (x − xmin) × 50 px/m.
VIEW = (-4.0, 8.0, -1.0, 5.0)
PX_PER_M = 50.0


def pixel(frame, x, y):
    col = int((x - VIEW[0]) * PX_PER_M)
    row = int(H - (y - VIEW[2]) * PX_PER_M)
    return tuple(int(c) for c in frame[row, col])


def footprint_centre(pose):
    x, y, h = pose
    mid = VEHICLE.length / 2 - VEHICLE.rear_overhang
    return x + mid * np.cos(h), y + mid * np.sin(h)


def colours(frame):
    return {tuple(int(c) for c in p) for p in frame.reshape(-1, 3)}


def test_frame_shows_scene_and_vehicle_where_expected():
    pose = np.array([1.0, SCENE.lateral_offset, 0.3])
    frame = draw_frame(SCENE, pose, 0.2, width=W, height=H, view=VIEW)
    assert frame.shape == (H, W, 3) and frame.dtype == np.uint8
    assert {ASPHALT, PAVEMENT, FAR_SIDE, PARKED, GOAL, EGO, WHEEL} <= colours(frame)
    assert pixel(frame, *footprint_centre(pose)) == EGO
    assert pixel(frame, *footprint_centre(pose + np.array([2.0, 0, 0]))) != EGO
    behind, ahead = SCENE.boxes
    assert pixel(frame, (behind[0] + behind[1]) / 2, 0.0) == PARKED
    assert pixel(frame, ahead[0] + 0.5, 0.0) == PARKED
    assert pixel(frame, 0.0, SCENE.kerb_y - 0.2) == PAVEMENT
    assert pixel(frame, 0.0, SCENE.far_y + 0.2) == FAR_SIDE
    assert pixel(frame, 0.0, 0.9) == ASPHALT  # in the free lane beside the slot


def test_moving_the_vehicle_moves_its_pixels():
    a = np.array([0.0, SCENE.lateral_offset, 0.0])
    b = a + np.array([1.5, 0.0, 0.0])
    fa = draw_frame(SCENE, a, 0.0, width=W, height=H, view=VIEW)
    fb = draw_frame(SCENE, b, 0.0, width=W, height=H, view=VIEW)
    ego_a = np.all(fa == EGO, axis=-1)
    ego_b = np.all(fb == EGO, axis=-1)
    cols_a, cols_b = np.nonzero(ego_a)[1], np.nonzero(ego_b)[1]
    assert cols_b.mean() - cols_a.mean() == pytest.approx(1.5 * PX_PER_M, abs=1.0)


def test_steering_turns_only_the_front_wheels():
    pose = np.array([0.0, SCENE.lateral_offset, 0.0])
    straight = draw_frame(SCENE, pose, 0.0, width=W, height=H, view=VIEW)
    turned = draw_frame(SCENE, pose, 0.5, width=W, height=H, view=VIEW)
    changed_cols = np.nonzero(np.any(straight != turned, axis=(0, 2)))[0]
    front_axle_col = (pose[0] + VEHICLE.wheelbase - VIEW[0]) * PX_PER_M
    assert len(changed_cols) > 0
    assert np.all(np.abs(changed_cols - front_axle_col) < 0.25 * VEHICLE.length * PX_PER_M)


def test_reference_and_trace_are_drawn():
    pose = np.array([0.0, 0.0, 0.0])
    xs = np.linspace(-1.0, 4.0, 50)
    reference = np.stack([xs, 0.5 + 0.2 * np.sin(xs)], axis=-1)
    trace = reference[:25] + np.array([0.0, 0.3])
    frame = draw_frame(SCENE, pose, 0.0, reference_xy=reference, trace_xy=trace, width=W, height=H)
    assert {REFERENCE, TRACE} <= colours(frame)
    plain = draw_frame(SCENE, pose, 0.0, width=W, height=H)
    assert not ({REFERENCE, TRACE} & colours(plain))


def test_default_view_shows_the_slot_and_start():
    frame = draw_frame(SCENE, np.array(SCENE.start_pose), 0.0, width=W, height=H)
    present = colours(frame)
    assert {GOAL, EGO, PARKED, PAVEMENT, FAR_SIDE} <= present


def test_save_png_round_trip(tmp_path):
    frame = draw_frame(SCENE, np.array(SCENE.start_pose), 0.1, width=W, height=H)
    path = save_png(frame, tmp_path / "frame.png")
    assert path.stat().st_size > 0
    loaded = pygame.surfarray.array3d(pygame.image.load(str(path))).transpose(1, 0, 2)
    np.testing.assert_array_equal(loaded, frame)


def test_renderer_modes(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    pose = np.array(SCENE.start_pose)
    frame = ParkingRenderer("rgb_array", 320, 160).render(SCENE, pose, 0.0)
    assert frame is not None and frame.shape == (160, 320, 3)
    human = ParkingRenderer("human", 320, 160)
    try:
        assert human.render(SCENE, pose, 0.0) is None
        assert pygame.display.get_surface().get_size() == (320, 160)
    finally:
        human.close()
    with pytest.raises(ValueError, match="render_mode"):
        ParkingRenderer("ansi")


def test_bad_input_raises():
    with pytest.raises(ValueError, match="pose"):
        draw_frame(SCENE, np.array([0.0, np.nan, 0.0]), 0.0)
    with pytest.raises(ValueError, match="width"):
        draw_frame(SCENE, np.zeros(3), 0.0, width=0)
    with pytest.raises(ValueError, match="view"):
        draw_frame(SCENE, np.zeros(3), 0.0, view=(1.0, 0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="uint8"):
        save_png(np.zeros((4, 4, 3)), "never.png")


def test_episode_gifs(tmp_path):
    from PIL import Image

    from agents.episode_gif import episode_frames, frame_ms, save_gif, side_by_side

    frames, dt, info = episode_frames("expert", "car", "standard", 0, 50)
    assert info["success"] and len(frames) > 2
    out = tmp_path / "episode.gif"
    save_gif(frames, out, frame_ms(dt, 50, 5.0))
    with Image.open(out) as gif:
        assert gif.size == (600, 300) and gif.n_frames == len(frames)
    replan, _, _ = episode_frames("replan", "car", "standard", 0, 50)
    both = side_by_side([frames, replan], ["expert", "replan"])
    assert len(both) == max(len(frames), len(replan))
    assert both[0].shape == (300, 1200, 3)  # the two agents side by side
    with pytest.raises(ValueError, match="nobody"):
        episode_frames("nobody", "car", "standard", 0, 50)


def test_gif_frame_times():
    from agents.episode_gif import frame_ms

    assert frame_ms(0.1, 4, 5.0) == 80
    assert frame_ms(0.1, 1, 100.0) == 20  # no faster than GIF viewers show
