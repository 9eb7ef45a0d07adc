"""The Ray backend of the evaluation: the same files as the local pool for the same seeds,
failed episodes named, and ``resume`` running only those again."""

from __future__ import annotations

import sys

import pytest

ray = pytest.importorskip("ray")

from agents.evaluate import (  # noqa: E402  (after the skip: Ray is an optional extra)
    PARTIAL,
    EpisodeFailures,
    add_evaluate_arguments,
    episode_spec,
    evaluate,
    log_path,
    run_evaluate,
)
from agents.expert import ExpertAgent  # noqa: E402

VEHICLE = "car"
EPISODES = 3


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray of two CPUs for the module (the backend uses a running Ray as it is)."""
    ray.init(num_cpus=2, include_dashboard=False)
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])  # FailingExpert
    yield
    ray.shutdown()


class FailingExpert(ExpertAgent):
    """The expert, raising in the scene whose slot is ``slot_length`` (wherever it runs)."""

    name = "expert"

    def __init__(self, slot_length: float) -> None:
        super().__init__(VEHICLE)
        self.slot_length = slot_length

    def reset(self, observation, info):
        if info["plan"].scene.slot_length == self.slot_length:
            raise RuntimeError("a failing episode")
        super().reset(observation, info)


def _evaluate(agents, out, **kwargs):
    return evaluate(agents, "standard", EPISODES, 0, out, VEHICLE, progress=False, **kwargs)


def _outputs(out):
    names = ["metrics.csv", "summary.md", "run.json"]
    files = {n: (out / n).read_bytes() for n in names}
    files.update({str(p.relative_to(out)): p.read_bytes() for p in (out / "logs").rglob("*.npz")})
    return files


def test_ray_writes_the_same_metrics_and_logs_as_the_local_pool(tmp_path, local_ray):
    agents = ["expert", "discontinuous"]
    _evaluate(agents, tmp_path / "local", workers=2)
    _evaluate(agents, tmp_path / "ray", workers=2, backend="ray")
    local, on_ray = _outputs(tmp_path / "local"), _outputs(tmp_path / "ray")
    assert len(local) == 3 + 2 * EPISODES
    assert on_ray == local


def test_failed_episodes_are_named_and_resume_runs_only_them(tmp_path, local_ray):
    out = tmp_path / "eval"
    _, spec = episode_spec(0, 1, VEHICLE, "standard")
    with pytest.raises(EpisodeFailures, match=r"expert episode 1: RuntimeError\('a failing") as e:
        _evaluate([FailingExpert(spec.scene.slot_length)], out, workers=2, backend="ray")
    assert [f[:2] for f in e.value.failures] == [("expert", 1)]
    partial = out / PARTIAL
    assert log_path(partial, "expert", 0).is_file() and log_path(partial, "expert", 2).is_file()
    assert not (out / "metrics.csv").exists()

    result = _evaluate([ExpertAgent(VEHICLE)], out, workers=2, backend="ray", resume=True)
    assert result.resumed == 2
    fresh = _evaluate([ExpertAgent(VEHICLE)], tmp_path / "fresh", workers=1)
    assert (out / "metrics.csv").read_bytes() == (tmp_path / "fresh" / "metrics.csv").read_bytes()
    assert fresh.rows == result.rows


def test_an_address_needs_the_ray_backend(tmp_path, capsys):
    import argparse

    parser = argparse.ArgumentParser()
    add_evaluate_arguments(parser)
    args = parser.parse_args(["--agents", "expert", "--out", str(tmp_path), "--address", "auto"])
    assert run_evaluate(args) == 2
    assert "an address ('auto') needs the ray backend" in capsys.readouterr().err
