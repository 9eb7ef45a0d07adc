"""Animated GIFs of evaluation episodes, rendered by the env (``render_mode="rgb_array"``).

:func:`episode_frames` has an agent (``expert``, ``discontinuous``, ``adaptive``, ``replan`` or
a policy ``.zip``, as for ``park-bench evaluate``) drive one evaluation episode in its own env
and keeps every ``every``-th step as a frame; :func:`side_by_side` puts several agents' frames of
the same episode next to each other, each panel labelled (an episode that ends first holds its
last frame); :func:`save_gif` writes them, the last frame held for a second. The command is
``scripts/episode_gif.py``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import gymnasium as gym
import numpy as np
from PIL import Image, ImageDraw

import park_env  # noqa: F401  (registers the ids)
from agents.evaluate import check_action, env_overrides, episode_spec, make_agent

HOLD_LAST_S = 1.0  # s of wall-clock time the final frame stays


def episode_frames(
    agent_spec: str, vehicle: str, suite: str, episode: int, every: int
) -> tuple[list[np.ndarray], float, dict]:
    """Frames of the episode (every ``every``-th step and the last), the env's step in s, and
    the episode's end-of-episode info."""
    agent = make_agent(agent_spec, vehicle)
    _, spec = episode_spec(0, episode, vehicle, suite)
    env = gym.make(agent.env_id, config=env_overrides(agent, suite), render_mode="rgb_array")
    try:
        obs, info = env.reset(options={"episode": spec})
        agent.reset(obs, info)
        frames = [env.render()]
        steps, done = 0, False
        while not done:
            obs, _, terminated, truncated, info = env.step(check_action(agent, agent.act(obs)))
            steps += 1
            done = terminated or truncated
            if done or steps % every == 0:
                frames.append(env.render())
        dt = 1.0 / env.unwrapped.config.policy_frequency  # type: ignore[attr-defined]
    finally:
        env.close()
    return [np.asarray(f) for f in frames], dt, info


def outcome_of(info: dict) -> str:
    return "parked" if info["success"] else ("collided" if info["collision"] else "not parked")


def side_by_side(panels: Sequence[Sequence[np.ndarray]], labels: Sequence[str]) -> list[np.ndarray]:
    """One frame per step of the longest panel: the panels' frames next to each other (a panel
    that has ended holds its last frame), each with its label drawn at the top left."""
    out = []
    for k in range(max(len(p) for p in panels)):
        row = []
        for frames, label in zip(panels, labels, strict=True):
            image = Image.fromarray(frames[min(k, len(frames) - 1)]).convert("RGB")
            ImageDraw.Draw(image).text((8, 6), label, fill=(0, 0, 0))
            row.append(np.asarray(image))
        out.append(np.concatenate(row, axis=1))
    return out


def save_gif(frames: Sequence[np.ndarray], path: Path, frame_ms: int) -> None:
    images = [Image.fromarray(f).convert("P", palette=Image.Palette.ADAPTIVE) for f in frames]
    durations = [frame_ms] * (len(images) - 1) + [max(frame_ms, int(1000 * HOLD_LAST_S))]
    path.parent.mkdir(parents=True, exist_ok=True)
    images[0].save(
        path, save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=True
    )


def frame_ms(dt: float, every: int, speedup: float) -> int:
    """ms a frame is shown: ``every`` steps of ``dt`` s, ``speedup`` × faster than simulated
    time, at least 20 ms (what GIF viewers show)."""
    return max(20, round(1000 * dt * every / speedup))
