"""Golden reference rollouts (park_env.envs.golden): seeded rollouts of every env id must
match the committed tests/golden/rollouts.npz; a change of observations or dynamics needs a
version bump of the env id, as in Gymnasium."""

from __future__ import annotations

import numpy as np
import pytest

import park_env
from park_env.envs.golden import CASES, GOLDEN_FILE, REGENERATE, first_difference, golden_arrays

RTOL, ATOL = 1e-5, 1e-6  # float32 observations; rounding across platforms, not behaviour


def test_every_env_id_has_a_golden_rollout():
    assert {case.env_id for case in CASES} == set(park_env.ENV_IDS)


def test_seeded_rollouts_match_the_golden_file():
    with np.load(GOLDEN_FILE) as f:
        golden = {k: f[k] for k in f.files}
    difference = first_difference(golden, golden_arrays(), RTOL, ATOL)
    assert difference is None, (
        f"a seeded rollout differs from {GOLDEN_FILE.name}: {difference}. The env's observations "
        "or dynamics changed. If that is intended, bump the version of every env id it changes "
        "(e.g. -v0 -> -v1, with a note in the env docstring's version history) and regenerate "
        f"the file with `{REGENERATE}`; if not, it is a regression."
    )


def test_the_comparison_catches_a_changed_observation_reward_or_flag():
    golden = golden_arrays(CASES[:1])
    assert first_difference(golden, golden, RTOL, ATOL) is None
    key = CASES[0].key
    for name, change in (("obs", 1e-3), ("reward", 1e-4), ("terminated", None)):
        changed = {k: v.copy() for k, v in golden.items()}
        array = changed[f"{key}/{name}"]
        if change is None:
            array[5] = ~array[5]
        else:
            array.flat[7] += change
        difference = first_difference(golden, changed, RTOL, ATOL)
        assert difference is not None and difference.startswith(f"{key}/{name}")


@pytest.mark.parametrize("case", CASES[:1], ids=lambda c: c.key)
def test_a_rollout_is_reproducible(case):
    from park_env.envs.golden import rollout

    first, second = rollout(case, steps=60), rollout(case, steps=60)
    assert all(np.array_equal(first[k], second[k]) for k in first)
