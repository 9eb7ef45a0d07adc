"""The RL algorithms a training config names, and PPO held near a behaviour-cloned start.

``ALGORITHM_CLASSES`` maps a config's ``algo`` to its class: SB3's PPO, SAC and TD3 and
sb3-contrib's TQC (truncated quantile critics). One table for training and for loading a model
(:mod:`agents.learned`).

:class:`ClonePPO` is PPO whose every update is followed by a proximal step back towards a frozen
copy of the behaviour-cloned policy (``clone_regulariser`` in a config,
:class:`agents.train_config.CloneRegulariserConfig`): RL may change what the clone does where
it pays, while the squared distance to the clone's deterministic action on the states the
policy visits is pulled down. Its files are PPO files (``PPO.load`` reads them).
"""

from __future__ import annotations

import copy
from typing import Any

import torch
from sb3_contrib import TQC
from stable_baselines3 import PPO, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm

ALGORITHM_CLASSES: dict[str, type[BaseAlgorithm]] = {"ppo": PPO, "sac": SAC, "td3": TD3, "tqc": TQC}
OFF_POLICY = ("sac", "td3", "tqc")


class ClonePPO(PPO):
    """PPO with a regulariser towards a frozen clone (see the module docstring)."""

    clone: Any = None
    clone_weight: float = 0.0
    clone_epochs: int = 0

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
        self.clone_epochs = epochs

    def train(self) -> None:
        super().train()
        if self.clone is None:
            return
        self.policy.set_training_mode(True)
        losses = []
        for _ in range(self.clone_epochs):
            for batch in self.rollout_buffer.get(self.batch_size):
                obs = batch.observations
                with torch.no_grad():
                    target = self.clone._predict(obs, deterministic=True)
                error = (self.policy._predict(obs, deterministic=True) - target) ** 2
                loss = self.clone_weight * error.mean()
                self.policy.optimizer.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()
                losses.append(float(loss.detach()))
        self.policy.set_training_mode(False)
        self.logger.record("train/clone_loss", sum(losses) / max(1, len(losses)))

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "clone"]
