"""The gym.make_vec bench (agents.vector_bench.make_vec) on a tiny real run."""

from __future__ import annotations

import csv

from agents.vector_bench.make_vec import BEGIN, END, time_make_vec, write_outputs


def test_a_tiny_run_writes_every_round_and_the_marked_section(tmp_path):
    rows = time_make_vec(["park_env/ParallelParking-v0"], [2], calls=3, repeats=2, seed=0)
    assert len(rows) == 1 and rows[0].num_envs == 2
    assert len(rows[0].batched.rates) == 2 and len(rows[0].sync.rates) == 2
    report = tmp_path / "bench.md"
    report.write_text(f"# report\n\nbefore\n\n{BEGIN}\nold section\n{END}\nafter\n")
    write_outputs(tmp_path, rows, 3, 2)
    text = report.read_text()
    assert text.startswith("# report\n\nbefore\n\n" + BEGIN) and text.endswith(END + "\nafter\n")
    assert "old section" not in text and "| park_env/ParallelParking-v0 | 2 |" in text
    with open(tmp_path / "make_vec.csv") as f:
        records = list(csv.reader(f))
    assert records[0] == ["env_id", "num_envs", "env", "round", "env_steps_per_s"]
    assert [r[2] for r in records[1:]] == ["make_vec", "make_vec", "sync", "sync"]


def test_the_section_is_appended_where_there_is_none(tmp_path):
    rows = time_make_vec(["park_env/ParallelParking-v0"], [1], calls=2, repeats=1, seed=0)
    (tmp_path / "bench.md").write_text("# report\n")
    write_outputs(tmp_path, rows, 2, 1)
    text = (tmp_path / "bench.md").read_text()
    assert text.startswith("# report\n\n" + BEGIN) and text.endswith(END + "\n")
