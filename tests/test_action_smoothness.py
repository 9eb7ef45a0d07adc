"""The action-smoothness term of :class:`agents.algorithms.RegularisedPPO` (CAPS' temporal
term): it pairs only consecutive steps of one episode, pulls consecutive deterministic actions
together, trains the same twice, and its config is validated."""

from __future__ import annotations

import gymnasium as gym
import pytest
import torch
from stable_baselines3.common.env_util import make_vec_env

from agents.algorithms import RegularisedPPO
from agents.train_config import load_config

STEPS, ENVS = 16, 2


def trained(weight: float, seed: int = 0) -> RegularisedPPO:
    env = make_vec_env(lambda: gym.make("Pendulum-v1", max_episode_steps=10), ENVS, seed=seed)
    model = RegularisedPPO(
        "MlpPolicy",
        env,
        n_steps=STEPS,
        batch_size=16,
        n_epochs=1,
        seed=seed,
        device="cpu",
        policy_kwargs={"net_arch": [16]},
        learning_rate=3e-3,
    )
    if weight > 0:
        model.smooth_actions(weight, epochs=20)
    model.learn(total_timesteps=STEPS * ENVS * 4)
    return model


def step_change(model: RegularisedPPO, obs: torch.Tensor, rows: torch.Tensor) -> float:
    """Mean |μ(s_{i+1}) − μ(s_i)|² of ``model`` over the consecutive rows ``rows`` of ``obs``."""
    with torch.no_grad():
        now = model.policy._predict(obs[rows], deterministic=True)
        then = model.policy._predict(obs[rows + 1], deterministic=True)
    return float(((then - now) ** 2).sum(dim=-1).mean())


def test_pairs_are_consecutive_steps_of_one_episode():
    model = trained(1.0)
    starts = model.rollout_buffer.episode_starts.reshape(-1)
    expected = [i for i in range(STEPS * ENVS - 1) if (i + 1) % STEPS != 0 and starts[i + 1] == 0]
    assert model.consecutive_pairs().tolist() == expected
    assert len(expected) < STEPS * ENVS - ENVS  # episodes of 10 steps end inside a rollout


def test_it_pulls_consecutive_actions_together_and_trains_the_same_twice():
    smooth, again, plain = trained(50.0), trained(50.0), trained(0.0)
    for a, b in zip(smooth.policy.parameters(), again.policy.parameters(), strict=True):
        assert torch.equal(a, b)
    rows = plain.consecutive_pairs()  # one rollout's steps, the same for both policies
    obs = torch.as_tensor(plain.rollout_buffer.observations)
    assert len(rows) > 0
    assert step_change(smooth, obs, rows) < 0.5 * step_change(plain, obs, rows)
    with torch.no_grad():  # the loss the update takes steps on is that mean, weighted
        loss = smooth.smoothness_loss(smooth.consecutive_pairs())
    own = step_change(
        smooth, torch.as_tensor(smooth.rollout_buffer.observations), smooth.consecutive_pairs()
    )
    assert float(loss) == pytest.approx(50.0 * own, rel=1e-5)


def test_the_config_is_validated():
    path = "configs/baselines/free_bc_clone_ppo_parked_smooth.yaml"
    config = load_config(path)
    assert config.action_smoothness is not None and config.action_smoothness.weight > 0
    with pytest.raises(ValueError, match=r"action_smoothness\.weight must be > 0, got -1"):
        load_config(path, ["action_smoothness.weight=-1"])
    with pytest.raises(ValueError, match="action_smoothness needs algo: ppo"):
        load_config("configs/baselines/tracking_sac.yaml", ["action_smoothness.weight=1.0"])
