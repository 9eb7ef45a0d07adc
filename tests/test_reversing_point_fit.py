"""The reversing-point fit (agents.reversing_point_fit) on real scenes and a real network."""

from __future__ import annotations

import numpy as np
import pytest

from agents.reversing_point_fit import fit_errors, markdown, sample
from park_env.envs.batch import SCENE_FEATURES


@pytest.fixture(scope="module")
def samples():
    return sample("romeo-4r", "standard", 240)


def test_samples_hold_the_scene_entries_the_parked_size_and_the_plans_point(samples):
    assert samples.inputs.shape == (240, SCENE_FEATURES + 2)
    # the reversing point lies ahead of the slot, in front of the goal pose
    assert (samples.target > 1.0).all() and samples.target.std() > 0.05
    assert len(np.unique(samples.inputs[:, SCENE_FEATURES])) == 240  # drawn per scene


def test_the_parked_size_makes_the_point_predictable(samples):
    _, plain = fit_errors(samples, SCENE_FEATURES, steps=600)
    _, parked = fit_errors(samples, SCENE_FEATURES + 2, steps=600)
    assert np.median(parked) < 0.6 * np.median(plain)


def test_the_fit_is_seeded(samples):
    a = fit_errors(samples, SCENE_FEATURES, steps=50, seed=3)
    b = fit_errors(samples, SCENE_FEATURES, steps=50, seed=3)
    np.testing.assert_array_equal(a[1], b[1])
    assert len(a[1]) == 40 and len(a[0]) == 200


def test_bad_values_are_named(samples):
    with pytest.raises(ValueError, match="held_out"):
        fit_errors(samples, 6, held_out=1.0)
    with pytest.raises(ValueError, match="scenes"):
        sample("romeo-4r", "standard", 1)


def test_the_report_has_both_rows():
    text = markdown(scenes=36, steps=20)
    assert "scene entries (the default observation)" in text and "observe_parked_size" in text
