"""Digests of the multi-move planner's plans, to show which plans a change of the planner keeps.

``python scripts/multi_move_digests.py --write before.json`` records them;
``python scripts/multi_move_digests.py --compare before.json`` reports every scene whose plan
differs and every narrow episode whose accepted scene differs
(:mod:`park_env.analysis.multi_move_digests`: the scenes, the digest and the report).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from park_env.analysis.multi_move_digests import comparison_lines, record


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=Path)
    group.add_argument("--compare", type=Path)
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be at least 1, got {args.episodes}")
    if args.compare is not None and not args.compare.is_file():
        parser.error(f"--compare: no such file {str(args.compare)!r}")
    now = record(args.episodes)
    if args.write:
        args.write.write_text(json.dumps(now, indent=1) + "\n")
        return 0
    print("\n".join(comparison_lines(json.loads(args.compare.read_text()), now)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
