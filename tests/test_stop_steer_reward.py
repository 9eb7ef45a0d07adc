"""Steering at a stop under two rewards (agents.stop_steer_reward): the manoeuvres and their
table (the file is ``scripts/reward_stop_steer.py``'s)."""

from __future__ import annotations

import pytest

from agents import stop_steer_reward as ssr


@pytest.fixture(scope="module")
def results() -> dict[str, ssr.Manoeuvre]:
    return ssr.manoeuvres()


def test_creeping_steers_on_the_move_and_stopping_does_not(
    results: dict[str, ssr.Manoeuvre],
) -> None:
    assert list(results) == ["stopped", "creep"]
    stopped, creep = results["stopped"][2], results["creep"][2]
    assert creep["dry_steer"] < stopped["dry_steer"]
    assert creep["max_curv_rate"] > stopped["max_curv_rate"]


def test_the_term_widens_the_gap_between_stopping_and_creeping(
    results: dict[str, ssr.Manoeuvre],
) -> None:
    gap_default = results["stopped"][0] - results["creep"][0]
    gap_shaped = results["stopped"][1] - results["creep"][1]
    assert gap_shaped > gap_default


def test_an_episode_matches_its_manoeuvre(results: dict[str, ssr.Manoeuvre]) -> None:
    total, metrics = ssr.episode(0.0, {})
    assert total == results["stopped"][0] and metrics == results["stopped"][2]


def test_the_table_has_a_line_per_manoeuvre_and_the_gaps(
    results: dict[str, ssr.Manoeuvre],
) -> None:
    text = ssr.markdown(results)
    default, shaped, m = results["creep"]
    assert f"| creep | {default:.3f} | {shaped:.3f} | {m['max_curv_rate']:.2f} |" in text
    gap = results["stopped"][0] - results["creep"][0]
    assert f"Return of stopping minus creeping: {gap:+.3f} under the default reward" in text
