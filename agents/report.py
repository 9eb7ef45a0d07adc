"""Tables of an evaluation: means with 95 % confidence intervals, as markdown.

* Proportions (``success``, ``collision``): the share of episodes, with the Wilson score
  interval (:func:`wilson_interval`).
* Every other metric: the mean over the episodes where it is defined (NaN entries are left
  out; the count is shown where it is smaller), with the Student-t interval
  (:func:`t_interval`).
* Paired differences between an agent and the baseline on the same episodes: the mean
  difference with the paired t-interval.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from park_env.task.metrics import METRIC_NAMES

CONFIDENCE = 0.95
PROPORTIONS = ("success", "collision")
UNITS = {
    "success": "share",
    "collision": "share",
    "time": "s",
    "path_length": "m",
    "stops": "count",
    "dry_steer": "rad",
    "max_curv_rate": "m⁻²",
    "steer_rate_sat": "fraction",
    "track_err_max": "m",
    "track_err_rms": "m",
    "final_err_long": "m",
    "final_err_lat": "m",
    "final_err_heading": "rad",
}
# Metrics compared pairwise (lower is better for every one of them).
PAIRED_METRICS = (
    "time",
    "path_length",
    "stops",
    "dry_steer",
    "max_curv_rate",
    "steer_rate_sat",
    "final_err_long",
    "final_err_lat",
    "final_err_heading",
)
Row = Mapping[str, Any]


@dataclass(frozen=True)
class Estimate:
    """A mean (or proportion) with its confidence interval over ``n`` values."""

    mean: float
    low: float
    high: float
    n: int

    def cell(self, digits: int = 3, total: int | None = None) -> str:
        if self.n == 0:
            return "—"
        width = "" if math.isnan(self.low) else f" [{self.low:.{digits}f}, {self.high:.{digits}f}]"
        count = f" (n={self.n})" if total is not None and self.n < total else ""
        return f"{self.mean:.{digits}f}{width}{count}"


def t_interval(values: Sequence[float] | np.ndarray, confidence: float = CONFIDENCE) -> Estimate:
    """Mean of the finite ``values`` and its Student-t interval (NaN bounds for n < 2)."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    mean = float(np.mean(x))
    if n == 1:
        return Estimate(mean, math.nan, math.nan, 1)
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1)) * float(np.std(x, ddof=1)) / n**0.5
    return Estimate(mean, mean - half, mean + half, n)


def wilson_interval(successes: int, n: int, confidence: float = CONFIDENCE) -> Estimate:
    """The share ``successes / n`` and its Wilson score interval."""
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be in [0, n={n}], got {successes!r}")
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z / denominator * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # Clamped so that rounding never puts a bound on the wrong side of the share (0/n, n/n).
    return Estimate(p, min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half)), n)


def estimate(metric: str, values: Sequence[float] | np.ndarray) -> Estimate:
    """The table's estimate of ``metric``: Wilson for proportions, else the t-interval."""
    if metric in PROPORTIONS:
        x = np.asarray(values, dtype=float)
        return wilson_interval(int(np.sum(x > 0.5)), len(x))
    return t_interval(values)


def _values(rows: Sequence[Row], agent: str, metric: str) -> np.ndarray:
    return np.array([float(r[metric]) for r in rows if r["agent"] == agent], dtype=float)


def agents_of(rows: Sequence[Row]) -> list[str]:
    """Agent names in order of first appearance."""
    return list(dict.fromkeys(str(r["agent"]) for r in rows))


def means_table(rows: Sequence[Row], agents: Sequence[str] | None = None) -> str:
    """Every metric of the contract (rows) for every agent (columns): mean [95 % CI]."""
    names = list(agents or agents_of(rows))
    counts = {a: sum(1 for r in rows if r["agent"] == a) for a in names}
    head = "| metric | unit | " + " | ".join(f"{a} (n={counts[a]})" for a in names) + " |"
    lines = [head, "|---|---|" + "---|" * len(names)]
    for metric in METRIC_NAMES:
        cells = [estimate(metric, _values(rows, a, metric)).cell(total=counts[a]) for a in names]
        lines.append(f"| `{metric}` | {UNITS[metric]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def paired_differences(rows: Sequence[Row], agent: str, baseline: str, metric: str) -> Estimate:
    """Mean of ``agent − baseline`` over episodes where both values are finite."""
    a = {int(r["episode"]): float(r[metric]) for r in rows if r["agent"] == agent}
    b = {int(r["episode"]): float(r[metric]) for r in rows if r["agent"] == baseline}
    diffs = [a[e] - b[e] for e in sorted(set(a) & set(b))]
    return t_interval(diffs)


def paired_table(rows: Sequence[Row], baseline: str, agents: Sequence[str] | None = None) -> str:
    """Per metric, each agent's paired mean difference to ``baseline`` [95 % CI].

    Success and collision are compared as counts of episodes where exactly one of the two
    succeeded (collided)."""
    names = [a for a in (agents or agents_of(rows)) if a != baseline]
    if not names:
        return ""
    lines = [
        "| metric | unit | " + " | ".join(f"{a} − {baseline}" for a in names) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    for metric in PROPORTIONS:
        cells = []
        for a in names:
            x = {int(r["episode"]): bool(r[metric]) for r in rows if r["agent"] == a}
            y = {int(r["episode"]): bool(r[metric]) for r in rows if r["agent"] == baseline}
            common = sorted(set(x) & set(y))
            only_a = sum(x[e] and not y[e] for e in common)
            only_b = sum(y[e] and not x[e] for e in common)
            cells.append(f"{only_a} only {a}, {only_b} only {baseline}")
        lines.append(f"| `{metric}` | episodes | " + " | ".join(cells) + " |")
    for metric in PAIRED_METRICS:
        cells = [paired_differences(rows, a, baseline, metric).cell() for a in names]
        lines.append(f"| `{metric}` | {UNITS[metric]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def by_outcome_table(rows: Sequence[Row], agents: Sequence[str] | None = None) -> str:
    """Per agent and expert-plan outcome: episodes, success, time, stops and dry steering."""
    names = list(agents or agents_of(rows))
    outcomes = list(dict.fromkeys(str(r["plan_outcome"]) for r in rows))
    lines = [
        "| agent | plan outcome | episodes | `success` | `time` (s) | `stops` "
        "| `dry_steer` (rad) |",
        "|---|---|---|---|---|---|---|",
    ]
    for a in names:
        for outcome in outcomes:
            sub = [r for r in rows if r["agent"] == a and r["plan_outcome"] == outcome]
            if not sub:
                continue
            cells = [
                estimate(m, _values(sub, a, m)).cell(digits=2 if m != "success" else 3)
                for m in ("success", "time", "stops", "dry_steer")
            ]
            lines.append(f"| {a} | {outcome} | {len(sub)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
