"""The RL baselines' parts: TQC and the clone-regularised PPO train deterministically, the
regulariser pulls towards the clone, checkpoints can be chosen by validation success, the
level key reaches the envs, and the table's helpers score drivers on a level."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch

from agents.algorithms import (
    ALGORITHM_CLASSES,
    ClippedActionPolicy,
    RegularisedPPO,
    clipped_log_prob,
    mean_excess,
)
from agents.baselines import curve_points, expert_driver, level_ends, policy_driver, table_row
from agents.train import best_evaluation, build_model, make_env, train
from agents.train_config import load_config, with_changes
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import validation_seed

BASELINES = Path(__file__).resolve().parents[1] / "configs" / "baselines"
TINY = ("env_config.vehicle=car", "n_envs=4", "eval_freq=0")
TINY_BC = (
    "bc.n_envs=4",
    "bc.episodes=2",
    "bc.dagger_rounds=0",
    "bc.epochs=1",
    "bc.value_epochs=1",
    "bc.validation_episodes=0",
)
PPO_TINY = ("hyperparams.n_steps=32", "hyperparams.batch_size=64", "hyperparams.n_epochs=1")


def _probe(config) -> np.ndarray:
    probe = ParkingVecEnv(config.env_id, 8, config.task_env_config())
    probe.seed(validation_seed(0))
    return probe.reset()


def test_tqc_same_seed_same_policy(tmp_path):
    config = load_config(
        BASELINES / "tracking_sac.yaml",
        [
            *TINY,
            "algo=tqc",
            "total_timesteps=192",
            "hyperparams.learning_starts=64",
            "hyperparams.gradient_steps=1",
            "hyperparams.batch_size=32",
            "policy.net_arch=[32, 32]",
        ],
    )
    obs = _probe(config)
    actions = []
    for run in ("a", "b", "c"):
        seeded = config if run != "c" else with_changes(config, seed=1)
        result = train(seeded, tmp_path / run, command=["test"], progress=False)
        model = ALGORITHM_CLASSES["tqc"].load(result.policy, device="cpu")
        actions.append(model.predict(obs, deterministic=True)[0])
    assert torch.get_num_threads() == 1
    assert np.array_equal(actions[0], actions[1])
    assert not np.array_equal(actions[0], actions[2])


def _clone_config(weight: float | None):
    extra = [] if weight is None else [f"clone_regulariser.weight={weight}"]
    if weight is None:
        extra = ["clone_regulariser=null"]
    return load_config(
        BASELINES / "free_bc_clone_ppo.yaml",
        [
            *TINY,
            *TINY_BC,
            *PPO_TINY,
            *extra,
            "total_timesteps=256",
            "hyperparams.learning_rate=1.0e-3",
            "hyperparams.target_kl=null",
            "policy.net_arch=[32, 32]",
        ],
    )


def test_clone_regulariser_is_deterministic_and_holds_the_policy_near_the_clone(tmp_path):
    config = _clone_config(10.0)
    obs = _probe(config)
    result_a = train(config, tmp_path / "a", command=["test"], progress=False)
    result_b = train(config, tmp_path / "b", command=["test"], progress=False)
    free = train(_clone_config(None), tmp_path / "free", command=["test"], progress=False)
    act = [
        ALGORITHM_CLASSES["ppo"].load(r.policy, device="cpu").predict(obs, deterministic=True)[0]
        for r in (result_a, result_b, free)
    ]
    assert np.array_equal(act[0], act[1])
    # the clone: the BC warm start alone (0 RL steps) with the same seed
    clone_only = train(
        with_changes(_clone_config(None), total_timesteps=0), tmp_path / "bc", progress=False
    )
    clone = ALGORITHM_CLASSES["ppo"].load(clone_only.policy, device="cpu")
    target = clone.predict(obs, deterministic=True)[0]
    held, unheld = np.abs(act[0] - target).mean(), np.abs(act[2] - target).mean()
    assert held < unheld


def test_clone_regulariser_needs_ppo_and_bc():
    with pytest.raises(ValueError, match="clone_regulariser needs algo: ppo and a bc"):
        load_config(BASELINES / "free_bc_clone_ppo.yaml", ["bc=null"])
    model_cls = ALGORITHM_CLASSES["ppo"]
    assert issubclass(RegularisedPPO, model_cls)


def test_best_evaluation_by_success_takes_the_first_best_score():
    history = [
        {"mean_reward": 5.0, "success_rate": 0.5, "collision_rate": 0.0},
        {"mean_reward": 1.0, "success_rate": 0.9, "collision_rate": 0.1},
        {"mean_reward": 2.0, "success_rate": 0.8, "collision_rate": 0.0},
    ]
    assert best_evaluation(history, "success") is history[1]
    assert best_evaluation(history, "mean_reward") is history[0]
    assert best_evaluation([], "success") is None


def test_level_reaches_training_and_validation_but_not_the_sidecar(tmp_path):
    config = load_config(
        BASELINES / "tracking_sac.yaml",
        [
            *TINY,
            "total_timesteps=64",
            "hyperparams.learning_starts=32",
            "eval_freq=32",
            "eval_episodes=2",
            "eval_envs=2",
            "hyperparams.gradient_steps=1",
        ],
    )
    assert config.task_env_config()["start_share"] == (0.9, 0.97)  # tracking_sac: near_goal
    result = train(config, tmp_path, command=["test"], progress=False)
    assert "start_share" not in json.loads(result.sidecar.read_text())["env_config"]
    assert tuple(result.run["resolved_env_config"]["start_share"]) == (0.9, 0.97)
    with pytest.raises(ValueError, match="unknown level 'easy'"):
        load_config(BASELINES / "tracking_sac.yaml", ["level=easy"])
    with pytest.raises(ValueError, match="curriculum both set"):
        load_config(BASELINES / "tracking_ppo_curriculum.yaml", ["level=near_goal"])


def test_table_helpers_score_the_expert_and_a_policy_on_a_level(tmp_path):
    env_id, env_config, act = expert_driver()
    ends = level_ends(env_id, "near_goal", {**env_config, "vehicle": "car"}, act, 4)
    row = table_row(ends)
    assert row["episodes"] == 4 and row["success"][0] == 1.0
    assert row["collision"][:2] == (0.0, 0.0)
    config = load_config(
        BASELINES / "tracking_ppo_curriculum.yaml",
        [*TINY, *PPO_TINY, "total_timesteps=128", "eval_freq=64", "eval_episodes=2", "eval_envs=2"],
    )
    result = train(config, tmp_path, command=["test"], progress=False)
    env_id, env_config, act = policy_driver(result.policy)
    assert env_id == config.env_id
    ends = level_ends(env_id, "near_goal", env_config, act, 2)
    assert len(ends) == 2 and all("max_curv_rate" in e for e in ends)
    points = curve_points(result.record)
    assert points[0]["env_steps"] == 0 and points[-1]["env_steps"] >= 128
    with pytest.raises(ValueError, match="episodes must be >= 1"):
        level_ends(env_id, "start", env_config, act, 0)


def test_init_policy_starts_from_a_model_file_and_excludes_bc(tmp_path):
    source = train(_clone_config(None), tmp_path / "source", command=["test"], progress=False)
    config = load_config(
        BASELINES / "free_bc_clone_ppo_continued.yaml",
        [
            *TINY,
            *PPO_TINY,
            f"init_policy={source.policy}",
            "total_timesteps=64",
            "hyperparams.learning_rate=1.0e-12",
            "policy.net_arch=[32, 32]",
        ],
    )
    result = train(config, tmp_path / "continued", command=["test"], progress=False)
    obs = _probe(config)
    ppo = ALGORITHM_CLASSES["ppo"]
    before = ppo.load(source.policy, device="cpu").predict(obs, deterministic=True)[0]
    after = ppo.load(result.policy, device="cpu").predict(obs, deterministic=True)[0]
    np.testing.assert_allclose(after, before, atol=1e-5)  # a learning rate of 1e-12: unchanged
    with pytest.raises(ValueError, match="init_policy and bc both"):
        load_config(BASELINES / "free_bc_clone_ppo.yaml", [f"init_policy={source.policy}"])
    # init_log_std resets the exploration noise and nothing else.
    reset = train(
        replace(config, init_log_std=(-0.5, -2.0), clone_regulariser=None, name="reset"),
        tmp_path / "reset",
        command=["test"],
        progress=False,
    )
    model = ppo.load(reset.policy, device="cpu")
    assert model.policy.log_std.detach().numpy() == pytest.approx([-0.5, -2.0], abs=1e-6)
    np.testing.assert_allclose(model.predict(obs, deterministic=True)[0], before, atol=1e-5)
    with pytest.raises(ValueError, match="init_log_std needs 2 entries"):
        replace(config, init_log_std=(-0.5,))


def test_init_policy_names_each_seeds_own_file_and_linear_lr_falls_to_zero(tmp_path):
    """A second stage of a sweep starts every seed from that seed's first stage: "{seed}" in
    init_policy; the linear schedule starts at learning_rate and ends at 0."""
    small = [*TINY, *PPO_TINY, "total_timesteps=64", "policy.net_arch=[32, 32]"]
    first = load_config(BASELINES / "tracking_ppo_curriculum.yaml", small)
    source = train(first, tmp_path / "first", command=["test"], progress=False)
    assert source.policy is not None
    template = str(source.policy).replace("_seed0", "_seed{seed}")
    config = load_config(
        BASELINES / "tracking_ppo_curriculum_continued.yaml", [*small, f"init_policy={template}"]
    )
    assert config.hyperparams.learning_rate_schedule == "linear"
    assert config.init_policy_path() == source.policy
    assert replace(config, seed=3).init_policy_path() == source.policy.with_name(
        source.policy.name.replace("_seed0", "_seed3")
    )
    with pytest.raises(FileNotFoundError, match="_seed3"):
        train(replace(config, seed=3), tmp_path / "missing", command=["test"], progress=False)
    result = train(config, tmp_path / "second", command=["test"], progress=False)
    model = ALGORITHM_CLASSES["ppo"].load(result.policy, device="cpu")
    assert model.lr_schedule(1.0) == pytest.approx(3e-4)
    assert model.lr_schedule(0.0) == 0.0
    first_model = ALGORITHM_CLASSES["ppo"].load(source.policy, device="cpu")
    assert first_model.lr_schedule(0.0) == pytest.approx(3e-4)  # constant by default


def test_her_relabels_with_the_step_infos():
    # The goal reward reads collided / stopped / the pose before the step from the infos, so
    # HER must keep them: relabelled transitions then pay the collision penalty.
    config = load_config(
        BASELINES / "goal_her_tqc_progress.yaml",
        [
            "total_timesteps=64",
            "hyperparams.learning_starts=40",
            "policy.net_arch=[16, 16]",
            "env_config.max_episode_steps=8",
        ],
    )
    env = make_env(config, config.n_envs, config.vectorised, training=True)
    model = build_model(config, env, None)
    model.learn(64)
    buffer = model.replay_buffer
    stored = [i for row in buffer.infos[: buffer.pos] for i in row]
    assert stored and all("previous_achieved_goal" in i and "collided" in i for i in stored)
    batch = buffer.sample(32, env=None)
    assert np.isfinite(batch.rewards.cpu().numpy()).all()
    env.close()


def test_action_bound_pulls_a_mean_outside_the_box_back_and_trains_deterministically(tmp_path):
    """A stage-1 tracking policy leaves its speed mean far outside [-1, 1], where clipping makes
    every sample the same action; ``action_bound`` pulls it back (rl_games' bounds loss)."""
    m = torch.tensor([[0.5, -0.9], [-3.0, 1.5], [1.0, -1.0]])
    assert mean_excess(m, 1.0).tolist() == pytest.approx([0.0, 4.25, 0.0])
    small = [*TINY, *PPO_TINY, "policy.net_arch=[32, 32]"]
    first = load_config(BASELINES / "tracking_ppo_curriculum.yaml", [*small, "total_timesteps=64"])
    source = train(first, tmp_path / "first", command=["test"], progress=False)
    ppo = ALGORITHM_CLASSES["ppo"]
    shifted = ppo.load(source.policy, device="cpu")
    with torch.no_grad():
        shifted.policy.action_net.bias[0] -= 3.0  # the speed mean, far below -1
    shifted.save(tmp_path / "shifted.zip")
    config = load_config(
        BASELINES / "tracking_ppo_curriculum_continued_bound.yaml",
        [
            *small,
            f"init_policy={tmp_path / 'shifted.zip'}",
            "total_timesteps=512",
            "hyperparams.learning_rate=1.0e-2",
            "action_bound.epochs=10",
            "action_bound.limit=1.0",
        ],
    )
    assert config.action_bound is not None and config.action_bound.limit == 1.0
    obs = torch.as_tensor(_probe(config))

    def speed_mean(result) -> float:
        model = ppo.load(result.policy, device="cpu")
        with torch.no_grad():
            return float(model.policy.get_distribution(obs).distribution.mean[:, 0].mean())

    bounded = [
        speed_mean(train(config, tmp_path / run, command=["test"], progress=False))
        for run in ("a", "b")
    ]
    unbounded = speed_mean(
        train(replace(config, action_bound=None), tmp_path / "c", command=["test"], progress=False)
    )
    assert bounded[0] == bounded[1]
    assert unbounded < -2.0 < -1.5 < bounded[0]
    with pytest.raises(ValueError, match="action_bound needs algo: ppo"):
        load_config(BASELINES / "tracking_sac.yaml", ["action_bound.weight=1.0"])
    with pytest.raises(ValueError, match=r"action_bound\.limit must be > 0"):
        load_config(BASELINES / "tracking_ppo_curriculum.yaml", ["action_bound.limit=0"])


def test_clipped_log_prob_scores_the_driven_action_and_trains_deterministically(tmp_path):
    mean, std = torch.tensor([[-2.5, 0.0]]), torch.tensor([[1.0, 0.5]])
    lp = [
        float(clipped_log_prob(mean, std, torch.tensor([a]), -1.0, 1.0))
        for a in ([-3.0, 0.2], [-4.0, 0.2], [-0.5, 2.0])
    ]
    steer = float(torch.distributions.Normal(0.0, 0.5).log_prob(torch.tensor(0.2)))
    below = math.log(0.5 * (1 + math.erf(1.5 / math.sqrt(2))))  # P(a <= -1) = Φ(1.5)
    assert lp[0] == pytest.approx(below + steer, abs=1e-5)
    assert lp[1] == lp[0]  # -3 and -4 both drive -1: one probability
    speed = float(torch.distributions.Normal(-2.5, 1.0).log_prob(torch.tensor(-0.5)))
    above = math.log(0.5 * (1 - math.erf(2.0 / math.sqrt(2))))  # P(a >= 1) = 1 - Φ(2)
    assert lp[2] == pytest.approx(speed + above, abs=1e-5)
    config = load_config(
        BASELINES / "tracking_ppo_curriculum.yaml",
        [
            *TINY,
            *PPO_TINY,
            "total_timesteps=128",
            "policy.net_arch=[32, 32]",
            "policy.clipped_log_prob=true",
        ],
    )
    obs = _probe(config)
    ppo = ALGORITHM_CLASSES["ppo"]
    runs = [train(config, tmp_path / run, command=["test"], progress=False) for run in "ab"]
    models = [ppo.load(r.policy, device="cpu") for r in runs]
    assert all(isinstance(m.policy, ClippedActionPolicy) for m in models)
    actions = [m.predict(obs, deterministic=True)[0] for m in models]
    np.testing.assert_array_equal(actions[0], actions[1])
    with pytest.raises(ValueError, match="clipped_log_prob needs algo: ppo"):
        load_config(BASELINES / "tracking_sac.yaml", ["policy.clipped_log_prob=true"])
