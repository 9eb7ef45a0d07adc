"""Train a stable-baselines3 policy on a park_env task from a YAML config.

    park-bench train --config configs/residual_ppo.yaml [--seed S] [--total-steps N] [--out DIR]
    python -m agents.train --config configs/residual_ppo.yaml ...

One run, top to bottom (:func:`train`):

1. Seeding. ``torch``, ``numpy`` and ``random`` from the run seed S (SB3's
   ``set_random_seed``); training scene i is ``reset(seed=train_seed(S · 10⁶ + i))``,
   behaviour-cloning scene i ``train_seed(S · 10⁶ + 500 000 + i)``, evaluation scene i
   ``validation_seed(i)`` — the same validation scenes at every evaluation and for every seed.
2. Envs. ``vectorised: batched`` steps the ``n_envs`` scenes in one
   :class:`park_env.envs.vector.ParkingVecEnv`; ``subproc`` / ``dummy`` make SB3 vector envs of
   single ``gym.make`` envs (needed for the goal-conditioned envs).
3. Model. PPO, SAC or TD3 (HER replay on the goal envs) with an MLP of ``policy.net_arch``.
   ``policy.zero_init_action`` zeroes the actor's last layer: the initial deterministic action
   is 0, which in the residual env is the expert.
4. Optional behaviour-cloning warm start from the expert (:mod:`agents.bc`).
   Optional reverse curriculum (``curriculum``): training episodes start on the expert's
   path near the goal, further back as the policy succeeds
   (:class:`agents.train_config.CurriculumConfig`). Optional reward curriculum
   (``reward_curriculum``): reward terms ramped in once a validation's success rate reaches a
   gate (:class:`agents.train_config.RewardCurriculumConfig`).
5. ``model.learn`` with a progress bar, TensorBoard logs (when ``tensorboard`` is installed)
   and, every ``eval_freq`` env steps and once before training, a deterministic evaluation
   on the validation scenes (SB3's ``EvalCallback``; best model by mean return).
6. Output in ``--out`` (default ``runs``), for run ``<name>_seed<S>``:
   ``<run>.zip`` (the best model this run evaluated, else the final one; shipped only when the
   run completes), ``<run>.json`` (the sidecar the evaluation reads: ``algo``, ``env_id``,
   ``env_config``), ``<run>.run.json`` (the run record: ``status`` running / completed /
   interrupted / failed, config, command line, git SHA, seed, versions, evaluations, wall
   time) and ``<run>/`` (final and best models, ``evaluations.npz``, TensorBoard logs and the
   checkpoint, :mod:`agents.checkpoint`).

A run starts in a fresh run folder: an earlier run's files are refused (``--overwrite``
removes them first), so a stale ``best_model.zip`` is never shipped. Every
``--checkpoint-every`` env steps the checkpoint is rewritten whole. Ctrl-C or SIGTERM stops the
run: the model, a checkpoint, the sidecar and the record (``interrupted: true``) are written
and nothing is shipped; ``--resume`` continues from the checkpoint to ``total_timesteps``.

Exit codes of the command: 0 done, 1 output error, 2 bad input (the message names it),
130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from importlib.util import find_spec
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import HerReplayBuffer
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.utils import LinearSchedule, set_random_seed
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecMonitor
from tqdm import tqdm

import park_env  # noqa: F401  (registers the env ids)
from agents.algorithms import ALGORITHM_CLASSES, ClippedActionPolicy, RegularisedPPO
from agents.checkpoint import read_state, restore_weights, write_checkpoint
from agents.command import run_standalone
from agents.policy_file import read_weights
from agents.provenance import git_sha, versions
from agents.train_config import (
    CurriculumConfig,
    RewardCurriculumConfig,
    TrainConfig,
    add_overrides_argument,
    load_config,
)
from park_env.envs.vector import ParkingVecEnv
from park_env.plan_bank import BankSpec, PlanBank, load_or_build
from park_env.task.suites import train_seed, validation_seed

ACTIVATIONS: dict[str, type[torch.nn.Module]] = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}
SEED_STRIDE = 1_000_000  # train seeds per run seed: scene i of seed S is S · stride + i
BC_SEED_OFFSET = 500_000  # behaviour-cloning scenes, disjoint from the RL scenes of a seed
DEFAULT_OUT = Path("runs")
DEFAULT_CHECKPOINT_EVERY = 100_000  # env steps between checkpoints
CLONE_WEIGHTS = "clone.pth"  # the clone regulariser's frozen policy, for a resume
FROZEN_LOG_STD = -20.0  # a frozen action's noise: e^-20 of the range, nothing in float32 terms
EXIT_OK, EXIT_OUTPUT_ERROR, EXIT_BAD_INPUT = 0, 1, 2
EXIT_INTERRUPTED = 130  # as a shell reports a command stopped by Ctrl-C


# -- seeds and envs ----------------------------------------------------------------------------
def run_name(config: TrainConfig) -> str:
    return f"{config.name}_seed{config.seed}"


def scene_seed_base(seed: int, offset: int = 0) -> int:
    """The ``reset`` seed of scene 0 of run seed ``seed`` (scene i adds i)."""
    if not 0 <= seed < 1000:
        raise ValueError(f"seed must be in [0, 1000), got {seed!r}")
    return train_seed(seed * SEED_STRIDE + offset)


def make_env(config: TrainConfig, n_envs: int, vectorised: str, training: bool = False) -> VecEnv:
    """The vector env of the config's task with a monitor (episode returns for the logs);
    ``training``: with the config's training-only overrides."""
    env_config = config.training_env_config() if training else config.task_env_config()
    if vectorised == "batched":
        return VecMonitor(ParkingVecEnv(config.env_id, n_envs, env_config))
    vec_cls = SubprocVecEnv if vectorised == "subproc" else DummyVecEnv
    return make_vec_env(
        config.env_id, n_envs=n_envs, env_kwargs={"config": env_config}, vec_env_cls=vec_cls
    )


def batched_env(env: VecEnv) -> ParkingVecEnv:
    """The :class:`ParkingVecEnv` inside SB3's wrappers (``ValueError`` if there is none)."""
    inner = env.unwrapped
    if not isinstance(inner, ParkingVecEnv):
        raise ValueError(f"expected a batched ParkingVecEnv, got {type(inner).__name__}")
    return inner


def use_plan_bank(
    env: VecEnv, first_seed: int, episodes: int, progress: bool, curriculum: bool = False
) -> PlanBank:
    """Read ``env``'s first ``episodes`` episodes per scene (seeds ``first_seed`` + i) from
    the plan bank, building it first if it is not cached (:mod:`park_env.plan_bank`);
    ``curriculum``: a start curriculum will set the env's start shares."""
    inner = batched_env(env)
    c = inner.scenes.config
    seeds = range(first_seed, first_seed + inner.num_envs)
    started_along = curriculum or c.start_share[1] > 0  # a stream with a draw per start
    spec = BankSpec(c.vehicle, c.suite, seeds, episodes, started_along)
    bank = load_or_build(spec, progress=progress)
    inner.use_plan_bank(bank)
    return bank


def make_eval_env(config: TrainConfig) -> VecEnv:
    """Evaluation scenes in one process: batched where the task allows it."""
    batched = "batched" if config.vectorised == "batched" else "dummy"
    return make_env(config, config.eval_envs, batched)


# -- the model ---------------------------------------------------------------------------------
def build_model(config: TrainConfig, env: VecEnv, tensorboard_dir: Path | None) -> BaseAlgorithm:
    """The SB3 model of the config (policy network, hyper-parameters, HER, initial action)."""
    p = config.policy
    policy_kwargs: dict[str, Any] = {
        "net_arch": list(p.net_arch),
        "activation_fn": ACTIVATIONS[p.activation],
    }
    kwargs: dict[str, Any] = dict(vars(config.hyperparams))
    if config.algo == "ppo":
        if kwargs.pop("learning_rate_schedule") == "linear":  # SB3: progress 1 → 0
            kwargs["learning_rate"] = LinearSchedule(kwargs["learning_rate"], 0.0, 1.0)
        kwargs["batch_size"] = min(kwargs["batch_size"], kwargs["n_steps"] * env.num_envs)
        if p.log_std_init is not None:
            policy_kwargs["log_std_init"] = p.log_std_init
    if config.algo == "td3":
        std = kwargs.pop("action_noise_std")
        if std > 0:
            kwargs["action_noise"] = NormalActionNoise(np.zeros(2), std * np.ones(2))
    if config.her is not None:
        kwargs["replay_buffer_class"] = HerReplayBuffer
        kwargs["replay_buffer_kwargs"] = {
            "n_sampled_goal": config.her.n_sampled_goal,
            "goal_selection_strategy": config.her.goal_selection_strategy,
            # The goal reward reads the step's info (collided, stopped, the pose before the
            # step): without the infos HER's relabelled rewards had no collision penalty and
            # never the stopped bonus.
            "copy_info_dict": True,
        }
    dict_obs = isinstance(env.observation_space, gym.spaces.Dict)
    cls = ALGORITHM_CLASSES[config.algo]
    regularised = (config.clone_regulariser, config.action_bound, config.action_smoothness)
    if any(r is not None for r in regularised):
        cls = RegularisedPPO
    policy: str | type = "MultiInputPolicy" if dict_obs else "MlpPolicy"
    if p.clipped_log_prob:
        policy = ClippedActionPolicy
    model = cls(
        policy,
        env,
        policy_kwargs=policy_kwargs,
        seed=config.seed,
        device="cpu",
        verbose=0,
        tensorboard_log=None if tensorboard_dir is None else str(tensorboard_dir),
        **kwargs,
    )
    if config.action_bound is not None:
        assert isinstance(model, RegularisedPPO)
        b = config.action_bound
        model.bound_action_mean(b.weight, b.limit, b.epochs)
    if config.action_smoothness is not None:
        assert isinstance(model, RegularisedPPO)
        sm = config.action_smoothness
        model.smooth_actions(sm.weight, sm.epochs)
    initialise_actor(model, config)
    return model


@torch.no_grad()
def initialise_actor(model: BaseAlgorithm, config: TrainConfig) -> None:
    """Zero the actor's output layer (``zero_init_action``) and set SAC's initial log-std."""
    p = config.policy
    policy: Any = model.policy
    if config.algo == "ppo":
        if p.zero_init_action:
            policy.action_net.weight.zero_()
            policy.action_net.bias.zero_()
        if p.frozen_actions:
            freeze_actions(policy, p.frozen_actions)
        return
    actor = policy.actor
    if config.algo in ("sac", "tqc"):
        if p.zero_init_action:
            actor.mu.weight.zero_()
            actor.mu.bias.zero_()
        if p.log_std_init is not None:  # SAC's log-std is a layer: a constant start
            actor.log_std.weight.zero_()
            actor.log_std.bias.fill_(p.log_std_init)
        return
    if p.zero_init_action:  # TD3: mu is Linear layers ending in Tanh
        last = [m for m in actor.mu if isinstance(m, torch.nn.Linear)][-1]
        last.weight.zero_()
        last.bias.zero_()
        policy.actor_target.load_state_dict(actor.state_dict())


def freeze_actions(policy: Any, dims: Sequence[int]) -> None:
    """Hold PPO's action components ``dims`` at exactly 0: zero output rows, no noise, no
    gradient (the rows stay zero in the saved model, so the loaded policy acts the same)."""
    mask = torch.ones(policy.action_net.bias.shape)
    mask[list(dims)] = 0.0
    with torch.no_grad():
        policy.action_net.weight[list(dims)] = 0.0
        policy.action_net.bias[list(dims)] = 0.0
        policy.log_std[list(dims)] = FROZEN_LOG_STD
    policy.action_net.weight.register_hook(lambda g: g * mask[:, None])
    policy.action_net.bias.register_hook(lambda g: g * mask)
    policy.log_std.register_hook(lambda g: g * mask)


# -- callbacks ---------------------------------------------------------------------------------
class ProgressBarCallback(BaseCallback):
    """A tqdm bar over env steps (SB3's own bar needs ``rich``)."""

    def __init__(self, total: int, enabled: bool = True) -> None:
        super().__init__()
        self.total = total
        self.enabled = enabled
        self.bar: Any = None

    def _on_training_start(self) -> None:
        interactive = sys.stderr.isatty()
        self.bar = tqdm(
            total=self.total,
            unit="step",
            unit_scale=True,
            disable=not self.enabled,
            mininterval=0.5 if interactive else 30.0,
        )

    def _on_step(self) -> bool:
        self.bar.update(self.training_env.num_envs)
        return True

    def _on_training_end(self) -> None:
        self.bar.close()


class ValidationCallback(EvalCallback):
    """SB3's ``EvalCallback`` on fixed validation scenes, also once before training.

    Every evaluation re-seeds the eval env with ``scene_seed`` (scene i: ``scene_seed + i``),
    so every checkpoint is scored on the same episodes; besides SB3's success rate it records
    the collision rate and the mean episode time of the contract's metrics.
    """

    def __init__(
        self,
        eval_env: VecEnv,
        scene_seed: int,
        select_by_success: Path | None = None,
        max_curv_rate: float | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(eval_env, **kwargs)
        self.scene_seed = scene_seed
        self.select_by_success = select_by_success  # save the best success − collision here
        self.max_curv_rate = max_curv_rate  # checkpoints within it come first (selection_score)
        self.best_score = -np.inf
        self.history: list[dict[str, Any]] = []
        self._ended: list[dict[str, Any]] = []
        self.resumed = False

    def _due(self) -> bool:
        return self.eval_freq > 0 and self.n_calls % self.eval_freq == 0

    def _on_training_start(self) -> None:
        if self.resumed:  # the initial policy was evaluated before the interruption
            return
        calls, self.n_calls = self.n_calls, 0  # 0 % freq == 0: evaluate the initial policy
        self._on_step()
        self.n_calls = calls

    def saved_best(self) -> bool:
        """Whether this run saved a best model (never one an earlier run left)."""
        return bool(np.isfinite(self.best_score) or np.isfinite(self.best_mean_reward))

    def state(self) -> dict[str, Any]:
        """What a resumed run needs: the validations so far and the best score."""
        return {
            "history": self.history,
            "best_score": None if not np.isfinite(self.best_score) else self.best_score,
            "best_mean_reward": (
                None if not np.isfinite(self.best_mean_reward) else float(self.best_mean_reward)
            ),
            "n_calls": int(self.n_calls),
        }

    def restore(self, state: dict[str, Any], run_dir: Path) -> None:
        self.resumed = True
        self.history = list(state["history"])
        self.best_score = -np.inf if state["best_score"] is None else state["best_score"]
        best = state["best_mean_reward"]
        self.best_mean_reward = -np.inf if best is None else best
        self.n_calls = int(state["n_calls"])  # evaluations keep their spacing
        saved = run_dir / "evaluations.npz"
        if saved.is_file():  # SB3's record of the evaluations so far
            with np.load(saved, allow_pickle=False) as f:
                self.evaluations_timesteps = list(f["timesteps"])
                self.evaluations_results = [list(r) for r in f["results"]]
                self.evaluations_length = [list(r) for r in f["ep_lengths"]]
                if "successes" in f.files:
                    self._is_success_buffer = []
                    self.evaluations_successes = [list(r) for r in f["successes"]]

    def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
        super()._log_success_callback(locals_, globals_)
        if locals_["done"]:
            info = locals_["info"]
            self._ended.append(
                {k: info.get(k) for k in ("success", "collision", "time", "max_curv_rate")}
            )

    def _on_step(self) -> bool:
        if not self._due():
            return True
        self.eval_env.seed(self.scene_seed)
        self._ended = []
        keep_going = super()._on_step()
        rewards = self.evaluations_results[-1] if self.evaluations_results else []
        ended = self._ended
        record = {
            "timesteps": int(self.num_timesteps),
            "mean_reward": float(np.mean(rewards)) if len(rewards) else None,
            "episodes": len(ended),
            "success_rate": _share(ended, "success"),
            "collision_rate": _share(ended, "collision"),
            "mean_time": _mean(ended, "time"),
            "mean_max_curv_rate": _mean(ended, "max_curv_rate"),
            "wall_time_s": None,
        }
        self.history.append(record)
        self.logger.record("eval/collision_rate", record["collision_rate"])
        if record["mean_max_curv_rate"] is not None:
            self.logger.record("eval/mean_max_curv_rate", record["mean_max_curv_rate"])
        if self.select_by_success is not None:
            score = selection_score(record, self.max_curv_rate)
            if score > self.best_score:  # the first of equals: the earliest checkpoint
                self.best_score = score
                self.model.save(self.select_by_success)
        return keep_going


def _share(rows: list[dict[str, Any]], key: str) -> float | None:
    values = [bool(r[key]) for r in rows if r.get(key) is not None]
    return float(np.mean(values)) if values else None


def _mean(rows: list[dict[str, Any]], key: str) -> float | None:
    values = [float(r[key]) for r in rows if r.get(key) is not None and np.isfinite(r[key])]
    return float(np.mean(values)) if values else None


def selection_score(record: dict[str, Any], max_curv_rate: float | None = None) -> float:
    """A validation's score under ``select_by: success``: success rate minus collision rate,
    plus 2 (more than the score's range) where the mean ``max_curv_rate`` is within
    ``max_curv_rate``, so that any checkpoint within the bound beats every one outside it."""
    score = (record["success_rate"] or 0.0) - (record["collision_rate"] or 0.0)
    rate = record.get("mean_max_curv_rate")
    if max_curv_rate is not None and rate is not None and rate <= max_curv_rate:
        score += 2.0
    return float(score)


class StartCurriculum(BaseCallback):
    """Moves the training episodes' starts back along the expert's path as the policy succeeds
    from them (:class:`agents.train_config.CurriculumConfig`), between rollouts."""

    def __init__(self, curriculum: CurriculumConfig, env: ParkingVecEnv) -> None:
        super().__init__()
        self.curriculum = curriculum
        self.env = env
        self.low, self.high = curriculum.start_share
        self.ended = self.succeeded = 0
        self.history: list[dict[str, Any]] = []  # every change, for the run record

    def _set(self) -> None:
        self.env.set_start_share(self.low, self.high)
        change: dict[str, Any] = {
            "timesteps": int(self.num_timesteps),
            "start_share": [self.low, self.high],
        }
        limit = self.curriculum.episode_limit(self.low)
        if limit is not None:
            self.env.set_episode_limit(limit)
            change["max_episode_steps"] = limit
        self.history.append(change)

    def _on_training_start(self) -> None:
        self._set()

    def state(self) -> dict[str, Any]:
        return {"start_share": [self.low, self.high], "history": self.history}

    def restore(self, state: dict[str, Any]) -> None:
        self.low, self.high = state["start_share"]
        self.history = list(state["history"])

    def _on_step(self) -> bool:
        for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
            if done:
                self.ended += 1
                self.succeeded += bool(info.get("is_success"))
        return True

    def _on_rollout_end(self) -> None:
        c = self.curriculum
        rate = self.succeeded / self.ended if self.ended else 0.0
        self.logger.record("curriculum/start_share_low", self.low)
        self.logger.record("curriculum/train_success_rate", rate)
        if self.ended >= c.min_episodes and rate >= c.advance_at and self.low > 0:
            self.low = c.advanced(self.low)
            self._set()
        if self.ended >= c.min_episodes:
            self.ended = self.succeeded = 0


class RewardCurriculum(BaseCallback):
    """Brings the reward curriculum's terms in once a validation's success rate reaches its
    gate (:class:`agents.train_config.RewardCurriculumConfig`), between rollouts. The ramp's
    start is read from the validation history, so a resumed run continues it."""

    def __init__(
        self, curriculum: RewardCurriculumConfig, env: ParkingVecEnv, validation: ValidationCallback
    ) -> None:
        super().__init__()
        self.curriculum = curriculum
        self.env = env
        self.validation = validation
        reward = env.reward_weights
        self.start = {k: float(getattr(reward, k)) for k in curriculum.weights}

    def switched_on_at(self) -> int | None:
        """Env steps at the first validation that reached the gate (``None``: none yet)."""
        for record in self.validation.history:
            if (record["success_rate"] or 0.0) >= self.curriculum.after_success:
                return int(record["timesteps"])
        return None

    def _on_rollout_start(self) -> None:
        weights = self.curriculum.weights_at(
            self.model.num_timesteps, self.switched_on_at(), self.start
        )
        self.env.set_reward_weights(weights)
        for name, weight in weights.items():
            self.logger.record(f"reward/{name}", weight)

    def _on_step(self) -> bool:
        return True

    def summary(self) -> dict[str, Any]:
        """For the run record: when the ramp began and the weights it moves between."""
        return {
            "switched_on_at": self.switched_on_at(),
            "from": self.start,
            "to": dict(self.curriculum.weights),
        }


class WallClock(BaseCallback):
    """Stamps each validation record with the wall time since the run started."""

    def __init__(self, validation: ValidationCallback, start: float) -> None:
        super().__init__()
        self.validation = validation
        self.start = start

    def _stamp(self) -> None:
        for record in self.validation.history:
            if record["wall_time_s"] is None:
                record["wall_time_s"] = round(time.monotonic() - self.start, 1)

    def _on_training_start(self) -> None:
        self._stamp()

    def _on_step(self) -> bool:
        self._stamp()
        return True


# -- the run record ----------------------------------------------------------------------------
def resolved_env_config(config: TrainConfig) -> dict[str, Any]:
    env = gym.make(config.env_id, config=config.task_env_config())
    try:
        return dict(env.unwrapped.config.resolved().to_dict())  # type: ignore[attr-defined]
    finally:
        env.close()


def sidecar(config: TrainConfig) -> dict[str, Any]:
    """What the evaluation needs to rebuild the policy's env (``docs/evaluation.md``)."""
    return {
        "algo": config.algo,
        "env_id": config.env_id,
        "env_config": json.loads(json.dumps(dict(config.env_config))),
    }


def best_evaluation(
    history: list[dict[str, Any]], select_by: str, max_curv_rate: float | None = None
) -> dict[str, Any] | None:
    """The validation the shipped checkpoint comes from: the highest mean return, or
    (``success``) the first with the highest :func:`selection_score`."""
    if not history:
        return None
    if select_by == "success":
        return max(history, key=lambda r: selection_score(r, max_curv_rate))
    return max(history, key=lambda r: r["mean_reward"])


def _interrupt(signum: int, frame: Any) -> None:
    """SIGTERM during training: stop as Ctrl-C does, so the run still writes its files."""
    raise KeyboardInterrupt


# -- one run -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrainResult:
    policy: Path | None  # the shipped model (best on validation, else final); None: interrupted
    sidecar: Path
    record: Path
    run_dir: Path
    run: dict[str, Any]  # the run record's content


class PeriodicCheckpoint(BaseCallback):
    """Writes the run's checkpoint (:mod:`agents.checkpoint`) every ``every`` env steps."""

    def __init__(self, run_dir: Path, every: int, state: Any) -> None:
        super().__init__()
        self.run_dir = run_dir
        self.every = every
        self.state = state  # () -> the checkpoint's state dict
        self.written: list[int] = []

    def _on_step(self) -> bool:
        due = self.num_timesteps // self.every
        if self.every > 0 and due > (self.written[-1] // self.every if self.written else 0):
            self.save()
        return True

    def save(self) -> None:
        write_checkpoint(self.run_dir, self.model, self.state())
        self.written.append(int(self.model.num_timesteps))


def run_files(config: TrainConfig, out: Path) -> tuple[Path, Path, Path, Path]:
    """(run folder, shipped model, sidecar, run record) of ``config``'s run in ``out``."""
    name = run_name(config)
    return out / name, out / f"{name}.zip", out / f"{name}.json", out / f"{name}.run.json"


def prepare_run(
    config: TrainConfig, out: Path, resume: bool, overwrite: bool
) -> dict[str, Any] | None:
    """A fresh run folder (refusing or, with ``overwrite``, removing an earlier run's files),
    or with ``resume`` the checkpoint state to continue from. ``ValueError`` names the files."""
    run_dir, policy, sidecar_file, record = run_files(config, out)
    if resume:
        if policy.exists():
            raise ValueError(f"{str(policy)!r} exists: the run finished; nothing to resume")
        state = read_state(run_dir)
        before, now = dict(state["config"]), json.loads(json.dumps(config.to_dict()))
        before.pop("total_timesteps", None)
        now.pop("total_timesteps", None)
        changed = sorted(k for k in set(before) | set(now) if before.get(k) != now.get(k))
        if changed:
            raise ValueError(
                f"--resume needs the config of the interrupted run in {str(run_dir)!r}; "
                f"these entries differ: {changed}"
            )
        if state["env_steps"] >= config.total_timesteps:
            raise ValueError(
                f"the checkpoint in {str(run_dir)!r} is at {state['env_steps']} env steps, "
                f"total_timesteps is {config.total_timesteps}: nothing to resume"
            )
        return state
    earlier = [str(p) for p in (run_dir, policy, sidecar_file, record) if p.exists()]
    if earlier and not overwrite:
        raise ValueError(
            f"run {run_name(config)!r} already has files in {str(out)!r}: {earlier}; pass "
            "--resume to continue it, --overwrite to start it afresh, or another --out"
        )
    shutil.rmtree(run_dir, ignore_errors=True)
    for path in (policy, sidecar_file, record):
        path.unlink(missing_ok=True)
    return None


def write_json(path: Path, content: Any) -> None:
    """Write JSON whole: to a temporary file, then renamed over ``path``."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(content, indent=1) + "\n")
    os.replace(tmp, path)


def train(
    config: TrainConfig,
    out_dir: str | Path = DEFAULT_OUT,
    command: Sequence[str] | None = None,
    progress: bool = True,
    resume: bool = False,
    overwrite: bool = False,
    checkpoint_every: int = DEFAULT_CHECKPOINT_EVERY,
) -> TrainResult:
    """Train one run of ``config`` and write its files (see the module docstring).

    A new run needs a fresh run folder (``overwrite`` removes an earlier run's files first);
    ``resume`` continues from the run's checkpoint. Ctrl-C or SIGTERM stops the run: its
    model, checkpoint, sidecar and a record saying ``interrupted`` are written, and no model
    is shipped (``TrainResult.policy`` is None)."""
    start = time.monotonic()
    sha = git_sha()  # the code the run starts with
    name = run_name(config)
    out = Path(out_dir)
    run_dir, policy, sidecar_file, record = run_files(config, out)
    if checkpoint_every < 0:
        raise ValueError(f"checkpoint_every must be >= 0 env steps, got {checkpoint_every!r}")
    previous = prepare_run(config, out, resume, overwrite)
    run_dir.mkdir(parents=True, exist_ok=True)
    write_json(sidecar_file, sidecar(config))
    if previous is not None:
        start -= float(previous["wall_time_s"])  # wall time counts the earlier part too
    run: dict[str, Any] = {
        "name": name,
        "status": "running",
        "config": config.to_dict(),
        "command": list(command) if command is not None else list(sys.argv),
        "git_sha": sha,
        "seed": config.seed,
        "resumed_from": None if previous is None else previous["env_steps"],
    }
    write_json(record, run)  # a record exists from the start, saying the run is not done
    torch.set_num_threads(config.torch_threads)
    set_random_seed(config.seed)
    if find_spec("tensorboard") is not None:
        tensorboard_dir: Path | None = run_dir / "tensorboard"
    else:
        tensorboard_dir = None
        print("tensorboard is not installed: no TensorBoard logs", file=sys.stderr)

    train_base = scene_seed_base(config.seed)
    phase = "setup"
    interrupted = False
    model: BaseAlgorithm | None = None
    banks: dict[str, PlanBank] = {}
    bc_record = None if previous is None else previous.get("bc")
    bc_time = 0.0 if previous is None else float(previous.get("bc_time_s", 0.0))
    rl_time = 0.0
    validation: ValidationCallback | None = None
    curriculum: StartCurriculum | None = None
    reward_curriculum: RewardCurriculum | None = None
    checkpoints: PeriodicCheckpoint | None = None
    env: VecEnv | None = None

    def state_now() -> dict[str, Any]:
        assert model is not None
        return {
            "config": config.to_dict(),
            "env_steps": int(model.num_timesteps),
            "validation": None if validation is None else validation.state(),
            "curriculum": None if curriculum is None else curriculum.state(),
            "bc": bc_record,
            "bc_time_s": round(bc_time, 1),
            "wall_time_s": round(time.monotonic() - start, 1),
        }

    previous_handler = signal.signal(signal.SIGTERM, _interrupt)
    try:
        env = make_env(config, config.n_envs, config.vectorised, training=True)
        model = build_model(config, env, tensorboard_dir)
        env.seed(train_base)  # the model's seeding reseeded the env with the bare run seed
        if config.plan_bank_episodes:
            phase = "plan bank"
            starts_along = config.curriculum is not None
            banks["train"] = use_plan_bank(
                env, train_base, config.plan_bank_episodes, progress, starts_along
            )
        phase = "warm start"
        if previous is not None:
            restore_start(config, model, run_dir)
        else:
            bc_record, bc_time = warm_start_model(config, model, run_dir)

        callbacks: list[BaseCallback] = [ProgressBarCallback(config.total_timesteps, progress)]
        if config.eval_freq > 0:
            eval_env = make_eval_env(config)
            validation = ValidationCallback(
                eval_env,
                validation_seed(0),
                n_eval_episodes=config.eval_episodes,
                eval_freq=max(1, config.eval_freq // config.n_envs),
                log_path=str(run_dir),
                best_model_save_path=str(run_dir) if config.select_by == "mean_reward" else None,
                select_by_success=run_dir / "best_model" if config.select_by == "success" else None,
                max_curv_rate=config.select_max_curv_rate,
                deterministic=True,
                warn=False,
            )
            callbacks += [validation, WallClock(validation, start)]
            if config.plan_bank_episodes:  # every evaluation replays the same validation episodes
                per_scene = (
                    -(-config.eval_episodes // config.eval_envs) + 1
                )  # + the one begun after
                banks["validation"] = use_plan_bank(
                    eval_env, validation_seed(0), per_scene, progress
                )
        if config.curriculum is not None:
            curriculum = StartCurriculum(config.curriculum, batched_env(env))
            callbacks.append(curriculum)
        if config.reward_curriculum is not None:
            assert validation is not None  # the config requires validations
            reward_curriculum = RewardCurriculum(
                config.reward_curriculum, batched_env(env), validation
            )
            callbacks.append(reward_curriculum)
        if previous is not None:
            if validation is not None and previous.get("validation") is not None:
                validation.restore(previous["validation"], run_dir)
            if curriculum is not None and previous.get("curriculum") is not None:
                curriculum.restore(previous["curriculum"])
        checkpoints = PeriodicCheckpoint(run_dir, checkpoint_every, state_now)
        callbacks.append(checkpoints)
        phase = "rl"
        t0 = time.monotonic()
        remaining = config.total_timesteps - model.num_timesteps
        try:
            model.learn(
                remaining,
                callback=CallbackList(callbacks),
                tb_log_name=name,
                reset_num_timesteps=previous is None,
            )
        finally:
            rl_time = time.monotonic() - t0
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: keep what was learnt, say so in the record
        interrupted = True
        steps = 0 if model is None else model.num_timesteps
        print(f"interrupted during {phase} at {steps} env steps", file=sys.stderr)
    except Exception as e:  # the record says the run failed, and where
        write_json(record, {**run, "status": "failed", "failed_during": phase, "error": repr(e)})
        raise
    finally:
        signal.signal(signal.SIGTERM, previous_handler)
        if env is not None:
            env.close()
    if previous is not None:
        rl_time += float(previous.get("rl_time_s", 0.0))
    if model is not None:
        model.save(run_dir / "final_model.zip")
        if interrupted and checkpoints is not None and phase == "rl":
            checkpoints.save()  # --resume continues from here

    best = run_dir / "best_model.zip"
    best_saved = validation is not None and validation.saved_best()
    chosen = best if best_saved and best.is_file() else run_dir / "final_model.zip"
    shipped = None
    if not interrupted:
        shipped = policy
        tmp = policy.with_name(policy.name + ".tmp")
        shutil.copyfile(chosen, tmp)
        os.replace(tmp, policy)
    history = validation.history if validation is not None else []
    best_eval = best_evaluation(history, config.select_by, config.select_max_curv_rate)
    run.update(
        {
            "status": "interrupted" if interrupted else "completed",
            "scene_seeds": {
                "train": f"train_seed({config.seed} * {SEED_STRIDE} + i) = {train_base} + i",
                "bc": (
                    f"{scene_seed_base(config.seed, BC_SEED_OFFSET)} + i"
                    if config.bc is not None
                    else None
                ),
                "validation": f"validation_seed(i) = {validation_seed(0)} + i",
            },
            "versions": versions(),
            "resolved_env_config": resolved_env_config(config),
            "torch_threads": config.torch_threads,
            "env_steps": 0 if model is None else int(model.num_timesteps),
            "interrupted": interrupted,
            "interrupted_during": phase if interrupted else None,
            "checkpoints": [] if checkpoints is None else checkpoints.written,
            "bc": bc_record,
            "curriculum": None if curriculum is None else curriculum.history,
            "reward_curriculum": None if reward_curriculum is None else reward_curriculum.summary(),
            "plan_bank": {
                name: {"file": str(b.path), "episodes": len(b), "read": b.hits, "planned": b.misses}
                for name, b in banks.items()
            },
            "evaluations": history,
            "best_evaluation": best_eval,
            "policy": None if shipped is None else shipped.name,
            "selected": None if shipped is None else ("best" if chosen == best else "final"),
            "tensorboard": None if tensorboard_dir is None else str(tensorboard_dir),
            "wall_time_s": {
                "bc": round(bc_time, 1),
                "rl": round(rl_time, 1),
                "total": round(time.monotonic() - start, 1),
            },
        }
    )
    write_json(record, run)
    return TrainResult(shipped, sidecar_file, record, run_dir, run)


def warm_start_model(
    config: TrainConfig, model: BaseAlgorithm, run_dir: Path
) -> tuple[dict[str, Any] | None, float]:
    """The run's starting policy: behaviour cloning or ``init_policy``, then the clone
    regulariser's frozen copy (kept in ``<run>/clone.pth`` for a resume). (BC record, time.)"""
    bc_record = None
    t0 = time.monotonic()
    if config.bc is not None:
        from agents.bc import warm_start

        gamma = float(getattr(config.hyperparams, "gamma", 0.99))
        bc_record = warm_start(
            model,
            config.bc,
            config.env_id,
            config.training_env_config(),
            scene_seed_base(config.seed, BC_SEED_OFFSET),
            gamma,
            np.random.default_rng(config.seed),
            validation_seed(0),
            config.task_env_config(),
        )
    bc_time = time.monotonic() - t0 if config.bc is not None else 0.0
    start_from = config.init_policy_path()
    if start_from is not None:  # weights only, no unpickling
        model.policy.load_state_dict(read_weights(start_from.read_bytes(), str(start_from)))
        if config.init_log_std is not None:  # exploration restarts from these
            log_std = model.policy.log_std
            assert isinstance(log_std, torch.nn.Parameter)  # PPO's Gaussian policy
            with torch.no_grad():
                log_std.copy_(torch.tensor(config.init_log_std))
    if config.clone_regulariser is not None:
        assert isinstance(model, RegularisedPPO)
        model.hold_to_clone(config.clone_regulariser.weight, config.clone_regulariser.epochs)
        torch.save(model.policy.state_dict(), run_dir / CLONE_WEIGHTS)
    return bc_record, bc_time


def restore_start(config: TrainConfig, model: BaseAlgorithm, run_dir: Path) -> None:
    """A resumed run's model: the clone regulariser's copy, then the checkpoint's weights."""
    if config.clone_regulariser is not None:
        assert isinstance(model, RegularisedPPO)
        clone = torch.load(run_dir / CLONE_WEIGHTS, map_location="cpu", weights_only=True)
        model.policy.load_state_dict(clone)
        model.hold_to_clone(config.clone_regulariser.weight, config.clone_regulariser.epochs)
    restore_weights(run_dir, model)
    model.num_timesteps = int(read_state(run_dir)["env_steps"])


# -- the command -------------------------------------------------------------------------------
def add_train_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``park-bench train`` (pair with :func:`run_train`)."""
    parser.add_argument("--config", required=True, type=Path, help="YAML training config")
    parser.add_argument("--seed", type=int, default=None, help="run seed (default: the config's)")
    parser.add_argument(
        "--total-steps",
        type=int,
        default=None,
        metavar="N",
        help="env steps of RL training (default: the config's total_timesteps)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=DEFAULT_OUT,
        metavar="DIR",
        help=f"output directory (default {DEFAULT_OUT})",
    )
    add_overrides_argument(
        parser, "override a config entry, e.g. --set hyperparams.n_steps=64 (value read as YAML)"
    )
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue the interrupted run of this config and seed in --out from its checkpoint",
    )
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="remove an earlier run's files of this config and seed in --out, then start afresh "
        "(without it an existing run is refused)",
    )
    parser.add_argument(
        "--checkpoint-every",
        type=int,
        default=DEFAULT_CHECKPOINT_EVERY,
        metavar="N",
        help=f"env steps between checkpoints (default {DEFAULT_CHECKPOINT_EVERY}; 0: only at an "
        "interruption)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def config_from_args(args: argparse.Namespace) -> TrainConfig:
    config = load_config(args.config, args.overrides)
    changes: dict[str, Any] = {}
    if args.seed is not None:
        changes["seed"] = args.seed
    if args.total_steps is not None:
        changes["total_timesteps"] = args.total_steps
    return replace(config, **changes) if changes else config


def run_train(args: argparse.Namespace) -> int:
    """Run ``park-bench train``; returns the exit code (0 ok, 1 output error, 2 bad input)."""
    try:
        config = config_from_args(args)
        scene_seed_base(config.seed)  # checks the seed range before any work
        if args.resume and args.overwrite:
            raise ValueError("--resume and --overwrite exclude each other")
        result = train(
            config,
            args.out,
            command=sys.argv,
            progress=not args.no_progress,
            resume=args.resume,
            overwrite=args.overwrite,
            checkpoint_every=args.checkpoint_every,
        )
    except ValueError as e:
        print(f"park-bench: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:
        print(f"park-bench: error: cannot write output: {e}", file=sys.stderr)
        return EXIT_OUTPUT_ERROR
    if result.policy is None:
        print(
            f"interrupted: no policy shipped; {result.record.name} says so and "
            f"{result.run_dir} holds the model and a checkpoint (--resume continues)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    best = result.run["best_evaluation"]
    summary = f"wrote {result.policy}, {result.sidecar.name}, {result.record.name}"
    if best is not None:
        summary += (
            f"; best validation at {best['timesteps']} steps: success "
            f"{best['success_rate']}, collision {best['collision_rate']}"
        )
    print(summary, file=sys.stderr)
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.train``: the same options as ``park-bench train``."""
    return run_standalone("park-bench train", __doc__, add_train_arguments, run_train, argv)


if __name__ == "__main__":
    sys.exit(main())
