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

from agents.episode_gif import episode_frames, frame_ms, outcome_of, save_gif, side_by_side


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
    save_gif(frames, args.out, frame_ms(dt, args.every, args.speedup))
    print(f"wrote {args.out}: {len(frames)} frames, " + "; ".join(outcomes), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
