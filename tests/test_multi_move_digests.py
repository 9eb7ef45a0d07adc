"""The multi-move digests (park_env.analysis.multi_move_digests) on real plans."""

from __future__ import annotations

import copy

import pytest

from park_env.analysis.multi_move_digests import (
    comparison_lines,
    digest,
    narrow_digests,
    record,
)
from park_env.core.planner import plan_parking
from park_env.core.scene import build_scene
from park_env.core.vehicle import vehicle_preset


def test_a_digest_names_the_path_the_moves_and_the_speed():
    plan = plan_parking(build_scene(vehicle_preset("romeo-4r")))
    assert plan.path is not None
    d = digest(plan.path, plan.moves, plan.speed)
    assert len(d) == 16 and d == digest(plan.path, plan.moves, plan.speed)
    assert digest(plan.path, plan.moves + 1, plan.speed) != d
    assert digest(plan.path.shifted(0.01), plan.moves, plan.speed) != d
    assert digest(None, 0, None) == "-"


def test_the_comparison_counts_what_changed():
    before = {
        "bench": {"a": "1", "b": "-", "c": "3"},
        "narrow": narrow_digests(2),
    }
    assert comparison_lines(before, before)[0].endswith("plans changed: 0 []; new plans: 0 []")
    now = copy.deepcopy(before)
    now["bench"].update(a="9", b="7")
    key = next(k for k in now["narrow"] if k.startswith("car "))
    now["narrow"][key][-1][1] = "other"  # the same scene, another plan
    lines = comparison_lines(before, now)
    assert "plans changed: 1 ['a']; new plans: 1 ['b']" in lines[0]
    car = next(line for line in lines if line.startswith("narrow car"))
    assert car == (
        "narrow car: 2 episodes; unchanged 1, same scene with a different plan 1, "
        "a different scene accepted 0"
    )


def test_bad_episodes_are_named():
    with pytest.raises(ValueError, match="episodes"):
        record(0)
