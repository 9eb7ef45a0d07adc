"""The curvature-gain observation (``observe_curvature_gain``) and the residual env's
privileged teacher (:class:`agents.teachers.PlantWheelbaseTeacher`), on the real envs."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import park_env  # noqa: F401  (registers the ids)
from agents.teachers import PlantWheelbaseTeacher, labeller_for
from park_env.envs.batch import CURVATURE_GAIN_SCALE
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import eval_seed

FREE, TRACK, RESIDUAL = (
    "park_env/ParallelParking-v0",
    "park_env/ParallelParkingTrack-v0",
    "park_env/ParallelParkingResidual-v0",
)
GAIN = {"observe_curvature_gain": True}


@pytest.mark.parametrize(
    ("env_id", "size", "column"), [(FREE, 22, -1), (TRACK, 46, -1), (RESIDUAL, 48, -3)]
)
def test_the_entry_is_appended_only_when_asked(env_id, size, column):
    plain = gym.make(env_id, config={"suite": "disturbed"})
    with_gain = gym.make(env_id, config={"suite": "disturbed", **GAIN})
    assert plain.observation_space.shape == (size,)
    assert with_gain.observation_space.shape == (size + 1,)
    gain_index = size + 1 + column
    a, _ = plain.reset(seed=eval_seed(3))
    b, _ = with_gain.reset(seed=eval_seed(3))
    assert b[gain_index] == 0.0  # the prior ĝ = 1
    np.testing.assert_array_equal(np.delete(b, gain_index), a)
    action = np.array([-0.5, 0.3], np.float32)  # reverse while turning: the estimate moves
    for _ in range(30):
        a, *_ = plain.step(action)
        b, *_ = with_gain.step(action)
    assert b[gain_index] != 0.0
    np.testing.assert_array_equal(np.delete(b, gain_index), a)


@pytest.mark.parametrize("env_id", [RESIDUAL, "park_env/ParallelParkingTrackGoal-v0", FREE])
@pytest.mark.parametrize("parked_size", [False, True])  # with the other opt-in entries too
def test_checkers_pass_with_the_entry(env_id, parked_size):
    env = gym.make(env_id, config={**GAIN, "observe_parked_size": parked_size})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    unexpected = [str(w.message) for w in caught if "infinity" not in str(w.message)]
    assert unexpected == []


def residual_episode(suite: str, i: int):
    """The expert's episode (zero residual) in the residual env with the entry; its gains."""
    env = gym.make(RESIDUAL, config={"suite": suite, **GAIN})
    obs, _ = env.reset(seed=eval_seed(i))
    gains = [1 + obs[-3] / CURVATURE_GAIN_SCALE]
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        gains.append(1 + obs[-3] / CURVATURE_GAIN_SCALE)
        done = terminated or truncated
    return np.array(gains), env.unwrapped.state.episodes[0]


@pytest.mark.parametrize("i", [0, 1, 2])
def test_the_estimate_finds_the_wheelbase_ratio(i):
    gains, episode = residual_episode("disturbed", i)
    assert gains[-1] == pytest.approx(1 / episode.disturbance.wheelbase_scale, rel=2e-3)


def test_the_estimate_stays_at_one_without_a_mismatch():
    gains, _ = residual_episode("standard", 0)
    # Δs · tan φ̄ / l is exact for constant steering; while the steering turns during a step
    # (continuous-curvature plans) the first turning steps carry a transient of a few 1e-3.
    np.testing.assert_allclose(gains, 1.0, atol=5e-3)
    np.testing.assert_allclose(gains[-20:], 1.0, atol=1e-4)


def test_teacher_is_zero_without_a_mismatch_and_at_rest():
    env = ParkingVecEnv(RESIDUAL, 8, {"suite": "standard", **GAIN})
    env.seed(eval_seed(0))
    env.reset()
    teacher = labeller_for(env)
    assert isinstance(teacher, PlantWheelbaseTeacher)
    for _ in range(200):
        assert not teacher.actions().any()
        env.step(np.zeros((8, 2)))
    disturbed = ParkingVecEnv(RESIDUAL, 8, {"suite": "disturbed", **GAIN})
    disturbed.seed(eval_seed(0))
    disturbed.reset()
    teacher = PlantWheelbaseTeacher(disturbed)
    labels = []
    for _ in range(400):
        label = teacher.actions()
        moving = np.abs(disturbed.scenes.batch.state.kin[:, 3]) >= 0.01
        assert not label[:, 0].any() and not label[~moving, 1].any()
        assert np.all(np.abs(label) <= 1)
        labels.append(label[:, 1])
        disturbed.step(label)
    assert np.count_nonzero(labels) > 100  # it does correct the mismatch
    env.close()
    disturbed.close()


def test_tracking_env_still_labels_with_the_expert():
    env = ParkingVecEnv(TRACK, 2, {"suite": "standard"})
    env.seed(eval_seed(0))
    env.reset()
    assert not isinstance(labeller_for(env), PlantWheelbaseTeacher)
    env.close()


def test_the_estimated_teacher_needs_the_gain_entry():
    env = ParkingVecEnv(RESIDUAL, 1, {"suite": "disturbed"})
    with pytest.raises(ValueError, match="observe_curvature_gain"):
        PlantWheelbaseTeacher(env, estimated=True)
    env.close()


def test_the_teacher_table():
    from agents import residual_teacher as rt

    lines = rt.table_head(3)
    for suite in ("standard", "disturbed"):
        for plan in rt.PLANS:
            for tracker in rt.TRACKERS:
                lines.append(
                    rt.table_row(suite, plan, tracker, rt.drive(suite, plan, tracker, 3), 3)
                )
    standard = [line.split(" | ") for line in lines if line.startswith("| `standard`")]
    combinations = [(plan, tracker) for plan in rt.PLANS for tracker in rt.TRACKERS]
    assert [(row[1], row[2]) for row in standard] == combinations
    # Without a mismatch the teacher's residual is 0 and every plan is the scene's own: every
    # combination drives the expert's episodes.
    assert len({tuple(row[3:]) for row in standard}) == 1
    disturbed = [line.split(" | ") for line in lines if line.startswith("| `disturbed`")]
    for row in disturbed:  # the quarters hold every episode
        assert sum(int(q.split("/")[1]) for q in row[6].split(", ")) == 3
    with pytest.raises(ValueError, match="episodes must be at least 1, got 0"):
        rt.drive("standard", rt.OWN, rt.EXPERT, 0)
    with pytest.raises(ValueError, match="'nowhere'"):
        rt.drive("standard", "nowhere", rt.EXPERT, 1)


def test_outcomes_by_wheelbase(tmp_path):
    import json

    from agents.evaluate import evaluate, read_csv
    from agents.wheelbase_outcomes import (
        bin_of,
        episode_plants,
        markdown,
        outcomes_by_bin,
        save_figure,
        wheelbase_edges,
    )

    evaluate(["expert"], "disturbed", 4, 0, tmp_path / "disturbed", "romeo-4r", 1, False)
    run = json.loads((tmp_path / "disturbed" / "run.json").read_text())
    rows = read_csv(tmp_path / "disturbed" / "metrics.csv")
    edges = wheelbase_edges(run["suite"], 2)
    scales, beyond = episode_plants(run)
    bins = bin_of(scales, edges)
    table = outcomes_by_bin(rows, bins, 2)
    text = markdown(table, edges, tmp_path / "disturbed", rows, bins, beyond)
    expert_row = next(line for line in text.splitlines() if line.startswith("| expert |"))
    counted = [cell.split("(")[-1].split(")")[0] for cell in expert_row.split("|")[2:-1]]
    assert sum(int(c.split("/")[1]) for c in counted) == 4  # every episode in one bin
    save_figure(table, edges, tmp_path / "by_wheelbase.png")
    assert (tmp_path / "by_wheelbase.png").stat().st_size > 0
    with pytest.raises(ValueError, match="no wheelbase mismatch"):
        wheelbase_edges("standard", 4)
    with pytest.raises(ValueError, match="bins must be at least 1, got 0"):
        wheelbase_edges("disturbed", 0)
    np.testing.assert_array_equal(bin_of([0.9, 1.0, 1.2], np.array([0.9, 1.0, 1.2])), [0, 1, 1])
