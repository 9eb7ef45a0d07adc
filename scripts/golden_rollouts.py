"""Regenerate tests/golden/rollouts.npz, the golden reference rollouts of every env id
(park_env.envs.golden). Run it only after bumping the version of each env id whose
observations or dynamics changed."""

from __future__ import annotations

import argparse
from pathlib import Path

from park_env.envs.golden import GOLDEN_FILE, write_golden


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=GOLDEN_FILE, help="the .npz to write")
    path = write_golden(parser.parse_args().out)
    print(f"wrote {path} ({path.stat().st_size:,} bytes)")


if __name__ == "__main__":
    main()
