"""Evaluations written whole: an interruption leaves the output as it was, ``--resume`` keeps
the finished episodes, and a reused ``--out`` keeps no stale logs."""

from __future__ import annotations

import json

import pytest

from agents.evaluate import (
    COMPLETE_MARKER,
    PARTIAL,
    add_evaluate_arguments,
    evaluate,
    is_complete,
    log_path,
    run_evaluate,
)
from agents.expert import ExpertAgent

VEHICLE = "car"


class InterruptedExpert(ExpertAgent):
    """The expert, with Ctrl-C pressed as its episode ``at`` (counting from 0) starts."""

    def __init__(self, at: int) -> None:
        super().__init__(VEHICLE)
        self.at = at
        self.started = 0

    def reset(self, observation, info):
        if self.started == self.at:
            raise KeyboardInterrupt
        self.started += 1
        super().reset(observation, info)


def _evaluate(agents, out, episodes=3, **kwargs):
    return evaluate(
        agents, "standard", episodes, 0, out, VEHICLE, workers=1, progress=False, **kwargs
    )


def test_an_interrupted_evaluation_leaves_no_misleading_summary(tmp_path):
    out = tmp_path / "eval"
    before = _evaluate(["expert", "discontinuous"], out, episodes=2)
    old = {p: p.read_bytes() for p in before.files}
    assert is_complete(out)

    with pytest.raises(KeyboardInterrupt):
        _evaluate([InterruptedExpert(at=2)], out)
    # The output is the earlier, complete evaluation, untouched; the new logs are apart.
    assert is_complete(out) and {p: p.read_bytes() for p in before.files} == old
    assert not log_path(out, "expert", 2).exists()
    partial = out / PARTIAL
    assert sorted(p.name for p in (partial / "logs" / "expert").iterdir()) == [
        "episode_0000.npz",
        "episode_0001.npz",
    ]
    assert not (partial / "summary.md").exists() and not (partial / "metrics.csv").exists()

    # --resume keeps the two finished episodes and runs the third; the result is the same as
    # an evaluation run in one go, and the stale discontinuous logs are gone.
    kept = {p: p.stat().st_mtime_ns for p in (partial / "logs" / "expert").iterdir()}
    resumed = _evaluate(["expert"], out, resume=True)
    assert resumed.resumed == 2 and is_complete(out) and not partial.exists()
    assert {p: (out / "logs" / "expert" / p.name).stat().st_mtime_ns for p in kept} == {
        p: t for p, t in kept.items()
    }
    assert not (out / "logs" / "discontinuous").exists()
    fresh = _evaluate(["expert"], tmp_path / "fresh")
    assert (out / "metrics.csv").read_bytes() == (fresh.out_dir / "metrics.csv").read_bytes()
    marker = json.loads((out / COMPLETE_MARKER).read_text())
    assert marker["resumed_episodes"] == 2 and marker["run"]["episodes"] == 3


def test_resume_refuses_another_evaluation_and_a_fresh_run_drops_the_partial(tmp_path):
    out = tmp_path / "eval"
    with pytest.raises(KeyboardInterrupt):
        _evaluate([InterruptedExpert(at=1)], out)
    with pytest.raises(ValueError, match=r"differs in \['agents'\]"):
        _evaluate(["discontinuous"], out, resume=True)
    result = _evaluate(["expert"], out, episodes=1)  # no --resume: starts afresh
    assert result.resumed == 0 and not (out / PARTIAL).exists()


def test_files_that_are_not_outputs_are_kept(tmp_path):
    out = tmp_path / "eval"
    out.mkdir()
    (out / "README.md").write_text("notes")
    _evaluate(["expert"], out, episodes=1)
    assert (out / "README.md").read_text() == "notes"


def test_cli_interruption_exits_130_and_names_the_partial(tmp_path, capsys, monkeypatch):
    import argparse

    import agents.evaluate as evaluate_module

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    parser = argparse.ArgumentParser()
    add_evaluate_arguments(parser)
    args = parser.parse_args(["--agents", "expert", "--out", str(tmp_path), "--workers", "1"])
    monkeypatch.setattr(evaluate_module, "evaluate", interrupted)
    assert run_evaluate(args) == 130
    assert PARTIAL in capsys.readouterr().err


@pytest.mark.parametrize("workers", [0, 65])
def test_workers_are_bounded(tmp_path, workers):
    with pytest.raises(ValueError, match="workers must be"):
        evaluate(["expert"], episodes=1, vehicle=VEHICLE, out_dir=tmp_path, workers=workers)
