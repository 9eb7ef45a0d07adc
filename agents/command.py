"""The error handling every ``park-bench`` command shares: bad input (``ValueError``) exits 2
and an output that cannot be written (``OSError``) 1, each with one line on stderr."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")
EXIT_OK, EXIT_OUTPUT_ERROR, EXIT_BAD_INPUT = 0, 1, 2


def guarded(work: Callable[[], T]) -> tuple[int, T | None]:
    """``(0, work())``, or the exit code and None after printing why ``work`` failed."""
    try:
        return EXIT_OK, work()
    except ValueError as e:
        print(f"park-bench: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT, None
    except OSError as e:
        print(f"park-bench: error: cannot write output: {e}", file=sys.stderr)
        return EXIT_OUTPUT_ERROR, None
