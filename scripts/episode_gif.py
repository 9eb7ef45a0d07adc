"""An animated GIF of one evaluation episode, rendered by the env (``render_mode="rgb_array"``).

The agent (``expert``, ``discontinuous``, ``adaptive``, ``replan`` or a policy ``.zip``, as for
``park-bench evaluate``) drives evaluation episode ``--episode`` of ``--suite`` in its own env;
every ``--every``-th step is a frame, shown ``--speedup`` times faster than simulated time, and
the last frame is held for a second. Several agents (``--agent expert,replan``) drive the same
episode side by side, each panel labelled with the agent and its outcome; an episode that ends
first holds its last frame.

    python scripts/episode_gif.py [--agent expert] [--vehicle romeo-4r] [--suite standard] \\
        [--episode 0] [--every 4] [--speedup 5] [--out results/env/expert_episode.gif]
"""

from __future__ import annotations

import argparse
import sys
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


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--agent", default="expert")
    parser.add_argument("--vehicle", default="romeo-4r")
    parser.add_argument("--suite", default="standard")
    parser.add_argument("--episode", type=int, default=0)
    parser.add_argument("--every", type=int, default=4, help="policy steps per frame")
    parser.add_argument("--speedup", type=float, default=5.0, help="× simulated time")
    parser.add_argument("--out", type=Path, default=Path("results/env/expert_episode.gif"))
    args = parser.parse_args(argv)
    for name, low in (("episode", 0), ("every", 1)):
        if getattr(args, name) < low:
            print(f"--{name} must be at least {low}, got {getattr(args, name)}", file=sys.stderr)
            return 2
    if not args.speedup > 0:
        print(f"--speedup must be > 0, got {args.speedup}", file=sys.stderr)
        return 2
    specs = [a.strip() for a in args.agent.split(",")]
    if not all(specs):
        print(
            f"--agent must be a comma-separated list of agents, got {args.agent!r}", file=sys.stderr
        )
        return 2
    try:
        runs = [
            episode_frames(a, args.vehicle, args.suite, args.episode, args.every) for a in specs
        ]
    except ValueError as e:  # an unknown agent, suite or vehicle: named by the error
        print(e, file=sys.stderr)
        return 2
    dt = runs[0][1]
    outcomes = [f"{outcome_of(info)} after {info['time']:.1f} s" for _, _, info in runs]
    if len(runs) == 1:
        frames = runs[0][0]
    else:
        labels = [f"{Path(a).stem}: {o}" for a, o in zip(specs, outcomes, strict=True)]
        frames = side_by_side([r[0] for r in runs], labels)
    save_gif(frames, args.out, max(20, round(1000 * dt * args.every / args.speedup)))
    print(f"wrote {args.out}: {len(frames)} frames, " + "; ".join(outcomes), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
