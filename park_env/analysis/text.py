"""Text shared by the analyses' and benches' Markdown reports: number formatting and the
name of the machine a timing was taken on."""

from __future__ import annotations

import math
import platform
from typing import Any

import numpy as np

MISSING = "—"


def fmt(x: Any, digits: int = 3) -> str:
    """A table cell: a float (numpy's too) with ``digits`` decimals, :data:`MISSING` for
    ``None``, an empty string or NaN, anything else as ``str``."""
    if x is None or (isinstance(x, str) and x == ""):
        return MISSING
    if isinstance(x, (float, np.floating)):
        return MISSING if math.isnan(x) else f"{x:.{digits}f}"
    return str(x)


def processor_name() -> str:
    """The processor's name as the platform reports it, else the machine type (``platform``
    gives an empty processor name on many Linux systems)."""
    return platform.processor() or platform.machine()
