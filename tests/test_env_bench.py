"""The env step benchmark (agents.env_bench) and its frames (agents.env_bench_frames) on two
envs and a few steps (the whole benchmark is ``scripts/bench_env.py``)."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from agents import env_bench as eb
from agents.env_bench_frames import expert_steps

OURS = "park_env/ParallelParking-v0"


@pytest.fixture(scope="module")
def two() -> Iterator[list[eb.Bench]]:
    items = [eb.Bench(eb.BASELINE, eb.parking_v0(10)), eb.Bench(OURS, eb.ours(OURS))]
    eb.measure(items, 0.1, 2)
    yield items
    for b in items:
        b.env.close()


def test_step_timing_of_ours_and_of_parking_v0(two: list[eb.Bench]) -> None:
    base, ours = two
    assert (base.dt, base.substeps) == (0.1, 1)
    assert ours.dt == pytest.approx(0.1) and ours.substeps >= 1
    fast = eb.Bench("parking-v0 (sim 50 Hz)", eb.parking_v0(50))
    assert fast.substeps == 5
    fast.env.close()


def test_measure_records_a_rate_per_round_and_times_the_resets(two: list[eb.Bench]) -> None:
    for b in two:
        assert len(b.rates) == 2 and all(r > 0 for r in b.rates)
        assert b.steps > 0


def test_the_benches_are_the_baselines_and_every_env_id() -> None:
    import park_env

    names = [eb.BASELINE, "parking-v0 (sim 50 Hz)", *park_env.ENV_IDS]
    names.append("park_env/ParallelParkingResidual-v0 + observe_curvature_gain")
    items = eb.benches()
    assert [b.name for b in items] == names
    assert all(len(b.reset_times) == 1 and b.rates == [] for b in items)
    for b in items:
        b.env.close()


def test_the_report_compares_ours_with_the_baseline(two: list[eb.Bench]) -> None:
    base, ours = two
    ratio = np.median(ours.rates) / np.median(base.rates)
    text = eb.report(two, 0.1, 2)
    assert text.startswith("# Env step speed\n")
    assert f"| `{OURS}` | 0.10 | {ours.substeps} |" in text
    assert f"{ratio:.1f}×" in text
    verdict = "meets" if ratio >= eb.TARGET_RATIO else "does not meet"
    assert f"it {verdict} the" in text
    assert eb.table(two).count("\n") == 3


def test_an_expert_episode_is_driven_and_rendered() -> None:
    steps, frame = expert_steps("park_env/ParallelParkingTrack-v0", "romeo-4r", 3)
    assert steps == 3
    assert frame.ndim == 3 and frame.shape[2] == 3
