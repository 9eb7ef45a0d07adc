"""What every ``park-bench`` command shares: the exit codes, the error handling (bad input,
``ValueError``, exits 2 and an output that cannot be written, ``OSError``, 1, each with one line
on stderr) and running one subcommand as its own program (``python -m agents.evaluate``).

It sits below both the library (``agents/``) and the application (:mod:`park_env.cli`), so
neither imports the other's entry point."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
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


def parse_or_exit_code(
    parser: argparse.ArgumentParser, argv: Sequence[str] | None
) -> argparse.Namespace | int:
    """The parsed arguments, or the exit code argparse chose (2 on bad usage, 0 after --help)."""
    try:
        return parser.parse_args(argv)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else EXIT_BAD_INPUT


def run_standalone(
    prog: str,
    description: str | None,
    add_arguments: Callable[[argparse.ArgumentParser], None],
    run: Callable[[argparse.Namespace], int],
    argv: Sequence[str] | None,
) -> int:
    """One subcommand as its own program (``python -m agents.evaluate`` etc.)."""
    parser = argparse.ArgumentParser(prog=prog, description=description)
    add_arguments(parser)
    args = parse_or_exit_code(parser, argv)
    return args if isinstance(args, int) else run(args)
