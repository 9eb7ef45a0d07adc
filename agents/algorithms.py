"""The RL algorithms a training config names, and PPO with proximal regularisers.

``ALGORITHM_CLASSES`` maps a config's ``algo`` to its class: SB3's PPO, SAC and TD3 and
sb3-contrib's TQC (truncated quantile critics). One table for training and for loading a model
(:mod:`agents.learned`).

:class:`RegularisedPPO` is PPO whose every update (SB3's, unchanged) is followed by a few passes
over the rollout's observations that pull down up to two terms:

* **towards a clone** (``clone_regulariser`` in a config,
  :class:`agents.train_config.CloneRegulariserConfig`): the squared distance from the policy's
  deterministic action to a frozen copy of the behaviour-cloned policy's. RL may change what
  the clone does where it pays; elsewhere the policy stays near it.
* **the action mean inside its bounds** (``action_bound``,
  :class:`agents.train_config.ActionBoundConfig`): ``Σ max(0, |μ| − limit)²`` over the action
  entries of the Gaussian's mean μ (the bounds loss of rl_games). PPO's Gaussian is clipped to
  the action box only when acting, so nothing stops its mean from drifting far outside it: a
  tracking policy that has only ever reversed holds its speed mean near −2.5, and even with its
  exploration noise reset to σ = 1 it tries a forward step once in a hundred (P(N(−2.5, 1) > 0)).
  Pulled back to the bound, its noise reaches the other gear again (for that task it did not
  make the gear change seed-robust: results/baselines/README.md).
* **consecutive actions close** (``action_smoothness``,
  :class:`agents.train_config.ActionSmoothnessConfig`): the squared distance between the
  policy's deterministic actions at consecutive steps of one episode in the rollout (the
  temporal term of CAPS, Mysore et al. 2021). A deterministic free-task policy whose speed
  command mirrors the measured speed near rest (a[0] ≈ −v / v_max) alternates ±0.05 v_max on
  the spot for the rest of an episode; sampled actions break that cycle, so PPO's own loss
  hardly sees it, while this term charges every sign flip of the mean between two steps.

Its files are PPO files (``PPO.load`` reads them).

:class:`ClippedActionPolicy` is SB3's PPO policy whose log-probabilities are those of the
*clipped* action (clipped action policy gradient, Fujita & Maeda 2018): a sample beyond a bound
of the action box has the probability of everything beyond it, ``Φ((low − μ)/σ)`` or
``1 − Φ((high − μ)/σ)``, instead of the Gaussian's density there. With the density, samples of
−3 and −4 that both drive as −1 carry different log-probabilities, so PPO moves a saturated mean
towards whichever had the better (noisy) advantage: a random walk beyond the bound. Rollouts
and updates both use it (the ratio stays consistent).
"""

from __future__ import annotations

import copy
from typing import Any

import torch
from sb3_contrib import TQC
from stable_baselines3 import PPO, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.distributions import DiagGaussianDistribution
from stable_baselines3.common.policies import ActorCriticPolicy

ALGORITHM_CLASSES: dict[str, type[BaseAlgorithm]] = {"ppo": PPO, "sac": SAC, "td3": TD3, "tqc": TQC}
OFF_POLICY = ("sac", "td3", "tqc")


def mean_excess(mean: torch.Tensor, limit: float) -> torch.Tensor:
    """``Σ max(0, |μ| − limit)²`` per row: how far an action mean sits outside ±limit."""
    return (torch.relu(mean.abs() - limit) ** 2).sum(dim=-1)


class RegularisedPPO(PPO):
    """PPO with a regulariser towards a frozen clone and one on the action mean (see above)."""

    clone: Any = None
    clone_weight: float = 0.0
    bound_weight: float = 0.0
    bound_limit: float = 1.0
    smoothness_weight: float = 0.0
    regulariser_epochs: int = 0

    def hold_to_clone(self, weight: float, epochs: int) -> None:
        """Freeze a copy of the current policy (the clone) and regularise towards it."""
        self.clone = self.policy_class(
            self.observation_space, self.action_space, self.lr_schedule, **self.policy_kwargs
        )
        self.clone.load_state_dict(copy.deepcopy(self.policy.state_dict()))
        self.clone.set_training_mode(False)
        for p in self.clone.parameters():
            p.requires_grad_(False)
        self.clone_weight = weight
        self.regulariser_epochs = max(self.regulariser_epochs, epochs)

    def bound_action_mean(self, weight: float, limit: float, epochs: int) -> None:
        """Pull the Gaussian's mean back inside ``±limit`` after every update."""
        self.bound_weight = weight
        self.bound_limit = limit
        self.regulariser_epochs = max(self.regulariser_epochs, epochs)

    def smooth_actions(self, weight: float, epochs: int) -> None:
        """Hold the deterministic actions of consecutive steps close after every update."""
        self.smoothness_weight = weight
        self.regulariser_epochs = max(self.regulariser_epochs, epochs)

    def consecutive_pairs(self) -> torch.Tensor:
        """Rows ``i`` of the flattened rollout whose row ``i + 1`` is the next step of the same
        episode. SB3 flattens the ``(steps, envs)`` rollout env by env, so row ``e · steps + t``
        is step ``t`` of env ``e``."""
        buffer = self.rollout_buffer
        steps = buffer.buffer_size
        starts = torch.as_tensor(buffer.episode_starts.reshape(-1))  # flattened by the update
        rows = torch.arange(len(starts) - 1)
        same_episode = ((rows + 1) % steps != 0) & (starts[1:] == 0)
        return rows[same_episode]

    def smoothness_loss(self, rows: torch.Tensor) -> torch.Tensor:
        """``smoothness_weight`` × mean over ``rows`` of ``|μ(s_{i+1}) − μ(s_i)|²``."""
        obs = torch.as_tensor(self.rollout_buffer.observations, device=self.device)
        now = self.policy._predict(obs[rows], deterministic=True)
        then = self.policy._predict(obs[rows + 1], deterministic=True)
        return self.smoothness_weight * ((then - now) ** 2).sum(dim=-1).mean()

    def train(self) -> None:
        super().train()
        if self.regulariser_epochs == 0:
            return
        self.policy.set_training_mode(True)
        clone_losses, bound_losses, smooth_losses = [], [], []
        pairs = self.consecutive_pairs() if self.smoothness_weight > 0 else None
        for _ in range(self.regulariser_epochs):
            if pairs is not None:
                shuffled = pairs[torch.randperm(len(pairs))]
                for chunk in torch.split(shuffled, self.batch_size):
                    smooth_loss = self.smoothness_loss(chunk)
                    smooth_losses.append(float(smooth_loss.detach()))
                    self.policy.optimizer.zero_grad()
                    smooth_loss.backward()
                    torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                    self.policy.optimizer.step()
            if self.clone is None and self.bound_weight == 0:
                continue
            for batch in self.rollout_buffer.get(self.batch_size):
                obs = batch.observations
                mean = self.policy._predict(obs, deterministic=True)  # the unclipped mean
                loss = torch.zeros(())
                if self.clone is not None:
                    with torch.no_grad():
                        target = self.clone._predict(obs, deterministic=True)
                    clone_loss = self.clone_weight * ((mean - target) ** 2).mean()
                    clone_losses.append(float(clone_loss.detach()))
                    loss = loss + clone_loss
                if self.bound_weight > 0:
                    bound_loss = self.bound_weight * mean_excess(mean, self.bound_limit).mean()
                    bound_losses.append(float(bound_loss.detach()))
                    loss = loss + bound_loss
                self.policy.optimizer.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()
        self.policy.set_training_mode(False)
        if clone_losses:
            self.logger.record("train/clone_loss", sum(clone_losses) / len(clone_losses))
        if bound_losses:
            self.logger.record("train/action_bound_loss", sum(bound_losses) / len(bound_losses))
        if smooth_losses:
            self.logger.record("train/smoothness_loss", sum(smooth_losses) / len(smooth_losses))

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "clone"]


def clipped_log_prob(
    mean: torch.Tensor, std: torch.Tensor, actions: torch.Tensor, low: float, high: float
) -> torch.Tensor:
    """Log-probability per row of ``actions`` clipped to [low, high] under independent
    Gaussians: the density inside, the tail mass at and beyond each bound."""
    inside = torch.distributions.Normal(mean, std).log_prob(actions.clamp(low, high))
    below = torch.special.log_ndtr((low - mean) / std)
    above = torch.special.log_ndtr((mean - high) / std)
    per_entry = torch.where(actions <= low, below, torch.where(actions >= high, above, inside))
    return per_entry.sum(dim=-1)


class ClippedDiagGaussian(DiagGaussianDistribution):
    """A diagonal Gaussian scored as the action it drives: clipped to [−1, 1]."""

    LOW, HIGH = -1.0, 1.0

    def log_prob(self, actions: torch.Tensor) -> torch.Tensor:
        d = self.distribution
        return clipped_log_prob(d.mean, d.stddev, actions, self.LOW, self.HIGH)


class ClippedActionPolicy(ActorCriticPolicy):
    """SB3's ``MlpPolicy`` with :class:`ClippedDiagGaussian` (see the module docstring)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ValueError("ClippedActionPolicy needs a Box action space without gSDE")
        low, high = self.action_space.low, self.action_space.high  # type: ignore[attr-defined]
        box = ClippedDiagGaussian.LOW, ClippedDiagGaussian.HIGH
        if not ((low == box[0]).all() and (high == box[1]).all()):
            raise ValueError(f"ClippedActionPolicy needs actions in [-1, 1], got {low}..{high}")
        self.action_dist = ClippedDiagGaussian(self.action_dist.action_dim)
