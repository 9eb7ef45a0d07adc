"""The planner timing report (park_env.analysis.planner_timing) on a tiny real run."""

from __future__ import annotations

import re

import numpy as np
import pytest

from park_env.analysis.planner_timing import CONFIGS, PRESETS, measure, report, sample_scenes


def test_measure_splits_the_time_into_phases_and_tallies_outcomes():
    scenes, _ = sample_scenes("romeo-4r", 3, np.random.default_rng(0))
    r = measure(scenes, CONFIGS["clothoid"], 1)
    assert sum(r["outcomes"].values()) == 3
    assert 0 < r["median"] <= r["p90"] <= r["max"]
    assert r["design"] + r["spline"] + r["exact_check"] <= r["max"]


def test_the_report_has_a_row_per_preset_and_planner():
    text = report(2, 1)
    rows = [line for line in text.splitlines() if re.match(r"\| (romeo|car)", line)]
    assert [tuple(r.split(" | ")[:2]) for r in rows] == [
        (f"| {p}", c) for p in PRESETS for c in CONFIGS
    ]
    assert "--scenes 2 --repeats 1" in text and "load average" in text


def test_bad_counts_are_named():
    with pytest.raises(ValueError, match="scenes and repeats"):
        report(0, 1)
