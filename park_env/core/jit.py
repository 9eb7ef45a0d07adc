"""The one place that configures numba for the array kernels.

Every kernel is compiled ahead of its first call and cached on disk (``cache=True``: next to
the module in ``__pycache__``, or numba's user-wide cache directory when that is not
writable), so only the first run after a change pays the compile time (a few seconds in all).
No ``fastmath``: the kernels compute exactly what the numpy expressions they replaced did, in
the same order, so results agree to rounding of the transcendental functions.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])


def kernel(func: F) -> F:
    """Compile ``func`` with numba's nopython mode, cached on disk."""
    return cast(F, numba.njit(cache=True, nogil=True)(func))
