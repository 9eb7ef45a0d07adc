"""Rendered frames of an expert episode, for the env benchmark's report.

:func:`save_frames` saves a frame of the free env (``car`` preset) and the tracking env
(``romeo-4r``) at 80 % of an expert episode (the path tracker of :mod:`park_env.task.tracking`
driving through the env's actions; evaluation seed 0 of the ``standard`` suite) to
``frame_free.png`` and ``frame_track.png``. The command is ``scripts/bench_env.py --frames``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, cast

import gymnasium as gym
import numpy as np

from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.sim.kinematics import ActuatorParams
from park_env.task.suites import eval_seed
from park_env.task.tracking import ReferenceBatch, TrackerParams, TrackerState, track
from park_env.viz.render import save_png


def expert_action(env: ParallelParkingEnv, ref: ReferenceBatch, tracker: TrackerState) -> Any:
    """The path tracker's command for the env's state as a normalised action, and its state."""
    v = env.task.vehicle
    accel = ActuatorParams.from_vehicle(v).max_accel
    params = TrackerParams()
    speed, rate, tracker, _ = track(
        env.state.kin, ref, tracker, v.wheelbase, v.max_steer, v.max_steer_rate, accel, params
    )
    # The tracker's commands stay within the actuator's range; the env rejects them otherwise.
    return np.array([speed[0] / env.task.max_speed, rate[0] / v.max_steer_rate]), tracker


def expert_steps(env_id: str, vehicle: str, stop_at: int | None) -> tuple[int, Any]:
    """Drive ``env_id`` with the expert for ``stop_at`` steps (None: to the end); the step count
    and the frame rendered there."""
    env = gym.make(env_id, config={"vehicle": vehicle}, render_mode="rgb_array")
    u = cast(ParallelParkingEnv, env.unwrapped)
    _, info = env.reset(seed=eval_seed(0))
    plan = info["plan"]
    ref = ReferenceBatch.from_paths([plan.path], [plan.speed])
    tracker = TrackerState.start(1)
    steps = 0
    while stop_at is None or steps < stop_at:
        action, tracker = expert_action(u, ref, tracker)
        _, _, terminated, truncated, _ = env.step(action)
        steps += 1
        if terminated or truncated:
            break
    frame = env.render()
    env.close()
    return steps, frame


def save_frames(out: Path, fraction: float = 0.8) -> list[Path]:
    paths = []
    for name, env_id, vehicle in (
        ("free", "park_env/ParallelParking-v0", "car"),
        ("track", "park_env/ParallelParkingTrack-v0", "romeo-4r"),
    ):
        total, _ = expert_steps(env_id, vehicle, None)
        _, frame = expert_steps(env_id, vehicle, round(fraction * total))
        paths.append(save_png(frame, out / f"frame_{name}.png"))
    return paths
