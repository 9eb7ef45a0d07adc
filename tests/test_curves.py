"""Learning-curve figures (agents.curves) from the committed run records."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agents.baselines import curve_points
from agents.curves import chain_offsets, save_curves

SWEEP = Path(__file__).resolve().parents[1] / "results/baselines/sweeps/free_bc_clone_ppo_parked"
RECORDS = [SWEEP / f"free_bc_clone_ppo_parked_seed{k}.run.json" for k in range(3)]


def test_one_line_per_run_from_the_origin(tmp_path):
    rows = save_curves(RECORDS, tmp_path / "c.png", "t")
    assert (tmp_path / "c.png").stat().st_size > 0 and (tmp_path / "c.csv").exists()
    assert {r["run"] for r in rows} == {f"free_bc_clone_ppo_parked_seed{k}" for k in range(3)}
    assert min(r["env_steps"] for r in rows) == 0


def test_chains_restart_at_the_origin():
    last = [curve_points(r)[-1]["env_steps"] for r in RECORDS]
    seconds = [json.loads(r.read_text())["wall_time_s"]["total"] for r in RECORDS]
    assert chain_offsets(RECORDS, 0) == [(0.0, 0.0)] * 3
    assert chain_offsets(RECORDS, 1) == [(0.0, 0.0)] * 3
    assert chain_offsets(RECORDS, 3) == [
        (0.0, 0.0),
        (last[0], seconds[0]),
        (last[0] + last[1], seconds[0] + seconds[1]),
    ]
    with pytest.raises(ValueError, match="chain_length"):
        chain_offsets(RECORDS, 2)
