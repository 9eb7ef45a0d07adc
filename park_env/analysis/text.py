"""Number formatting shared by the analyses' Markdown tables."""

from __future__ import annotations

import math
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
