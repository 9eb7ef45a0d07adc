"""Typed training configurations, read from YAML (rl-baselines3-zoo style, one run per file).

A config file holds one mapping::

    name: residual_ppo                 # run name: files are <out>/<name>_seed<S>.*
    algo: ppo                          # ppo, sac, td3 or tqc (sb3-contrib)
    env_id: park_env/ParallelParkingResidual-v0
    env_config: {suite: disturbed}     # EnvConfig overrides (validated by EnvConfig)
    level: null                        # a rung of park_env.task.ladder under env_config (training
                                       # and validation; the sidecar keeps env_config alone)
    train_env_config: {}               # EnvConfig overrides of the training episodes only
                                       # (e.g. track_error_limit: 0.3); not in the sidecar
    n_envs: 64
    vectorised: batched                # batched (ParkingVecEnv), subproc or dummy
    total_timesteps: 3000000
    seed: 0
    torch_threads: 1
    policy: {net_arch: [64, 64], activation: tanh, log_std_init: -3.0, zero_init_action: true}
    hyperparams: {learning_rate: 1.0e-4, n_steps: 128, ...}   # the algorithm's, see below
    her: null                          # {n_sampled_goal, goal_selection_strategy} (SAC/TD3)
    eval_freq: 200000                  # env steps between evaluations (0: none)
    eval_episodes: 32
    eval_envs: 16
    bc: null                           # behaviour-cloning warm start, see BCConfig
    clone_regulariser: null            # PPO after bc: steps back towards the clone
    action_bound: null                 # PPO: pull the Gaussian's mean back inside the action
                                       # box, see ActionBoundConfig
    action_smoothness: null            # PPO: hold consecutive actions close, see
                                       # ActionSmoothnessConfig
    init_policy: null                  # start from this model file's policy (instead of bc);
                                       # "{seed}" in it stands for the run's seed (a sweep's
                                       # second stage starts each seed from its own first)
    init_log_std: null                 # PPO after init_policy: reset its log-std per action
                                       # (exploration restarts), e.g. [-0.5, -1.5]
    curriculum: null                   # episode starts along the expert's path, see
                                       # CurriculumConfig
    select_by: mean_reward             # shipped checkpoint: best validation mean_reward, or
                                       # success (success rate minus collision rate)
    select_max_curv_rate: null         # with select_by: success, checkpoints whose validation
                                       # mean max_curv_rate is at most this come first
    reward_curriculum: null            # reward terms brought in once the policy parks, see
                                       # RewardCurriculumConfig
    plan_bank_episodes: 0              # batched: episodes per training scene planned ahead

``plan_bank_episodes`` (batched only): before training, the first this many episodes of every
training scene (and every validation episode) are planned into a plan bank
(:mod:`park_env.plan_bank`), in parallel and with a progress bar, cached on disk and read by
every later run with the same seeds, so resets read their plans instead of planning; the
episodes are the same. Episodes beyond the bank are planned at their reset. 0: plan every reset.

Every section is a frozen dataclass; :func:`load_config` reads a file with ``yaml.safe_load``
and builds them. An unknown key, algorithm, env id or vectorisation, or a value of the wrong
type raises ``ValueError`` naming it; nothing is coerced except an integer for a float field.
(YAML 1.1 reads ``1e-4`` as a string: write ``1.0e-4``.)
"""

from __future__ import annotations

import argparse
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Literal

import yaml

from agents.base import check_env_id
from park_env.core.fields import check_value
from park_env.envs.config import EnvConfig
from park_env.registration import BATCHED_IDS, FREE_ID, GOAL_IDS
from park_env.task.ladder import get_level, level_overrides

ALGORITHMS = ("ppo", "sac", "td3", "tqc")
ACTION_SIZE = 2  # every park_env env: (speed, steering rate)
VECTORISATIONS = ("batched", "subproc", "dummy")
GOAL_ENV_IDS = GOAL_IDS
BATCHED_ENV_IDS = BATCHED_IDS


# -- field checking ------------------------------------------------------------------------------
def _check_fields(obj: Any, section: str) -> None:
    hints = typing.get_type_hints(type(obj))
    for f in fields(obj):
        if f.name in ("env_config", "train_env_config", "weights"):
            continue  # EnvConfig checks these
        value = getattr(obj, f.name)
        if hasattr(type(value), "__dataclass_fields__"):
            continue  # nested sections check themselves
        object.__setattr__(obj, f.name, check_value(f"{section}.{f.name}", value, hints[f.name]))


def _positive(obj: Any, section: str, names: Sequence[str], strict: bool = True) -> None:
    for name in names:
        value = getattr(obj, name)
        if value is None:
            continue
        if (value <= 0) if strict else (value < 0):
            raise ValueError(f"{section}.{name} must be {'>' if strict else '>='} 0, got {value!r}")


def _build(cls: type, values: Any, section: str) -> Any:
    """An instance of the dataclass ``cls`` from a mapping, rejecting unknown keys."""
    if values is None:
        values = {}
    if not isinstance(values, Mapping):
        raise ValueError(f"{section} must be a mapping, got {values!r}")
    known = [f.name for f in fields(cls)]
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in {section}; known: {known}")
    return cls(**dict(values))


# -- sections ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PolicyConfig:
    """The policy network.

    * ``net_arch``: hidden layer sizes, the same for the actor and the critic(s).
    * ``activation``: ``tanh`` or ``relu``.
    * ``log_std_init``: PPO: initial log standard deviation of the Gaussian; SAC: initial
      bias of the actor's log-std layer (weights zeroed); ``None``: the algorithm's default.
    * ``zero_init_action``: zero the actor's last layer so the initial deterministic action is
      0 (for the residual env: the initial policy is the expert).
    * ``frozen_actions``: PPO: action components held at exactly 0 for good (their output row
      zeroed and frozen, their exploration noise off). In the residual env ``[0]`` leaves the
      speed to the expert: its tracker waits at a stop until |v| < 1 mm/s, so any deterministic
      speed residual above about 1 % of the residual range stalls it there.
    * ``clipped_log_prob``: PPO: score each sampled action as the clipped action it drives
      (:class:`agents.algorithms.ClippedActionPolicy`), so that a mean beyond a bound of the
      action box does not random-walk there.
    """

    net_arch: tuple[int, ...] = (64, 64)
    activation: Literal["tanh", "relu"] = "tanh"
    log_std_init: float | None = None
    zero_init_action: bool = False
    frozen_actions: tuple[int, ...] = ()
    clipped_log_prob: bool = False

    def __post_init__(self) -> None:
        _check_fields(self, "policy")
        if not self.net_arch or any(n < 1 for n in self.net_arch):
            raise ValueError(f"policy.net_arch must be layer sizes >= 1, got {self.net_arch!r}")
        bad = [d for d in self.frozen_actions if not 0 <= d < ACTION_SIZE]
        if bad or len(set(self.frozen_actions)) != len(self.frozen_actions):
            raise ValueError(
                f"policy.frozen_actions must be distinct action indices in [0, {ACTION_SIZE}), "
                f"got {list(self.frozen_actions)}"
            )
        if len(self.frozen_actions) == ACTION_SIZE:
            raise ValueError("policy.frozen_actions must leave at least one action free")


LEARNING_RATE_SCHEDULES = ("constant", "linear")
SEED_FIELD = "{seed}"


@dataclass(frozen=True)
class PPOParams:
    """PPO's hyper-parameters (SB3 names and meanings)."""

    learning_rate: float = 3e-4
    n_steps: int = 128
    batch_size: int = 1024
    n_epochs: int = 10
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    target_kl: float | None = None
    # "linear": learning_rate falls linearly to 0 over the run (rl-zoo's ``lin_<lr>``)
    learning_rate_schedule: Literal["constant", "linear"] = "constant"

    def __post_init__(self) -> None:
        _check_fields(self, "hyperparams")
        if self.learning_rate_schedule not in LEARNING_RATE_SCHEDULES:
            raise ValueError(
                "hyperparams.learning_rate_schedule must be one of "
                f"{list(LEARNING_RATE_SCHEDULES)}, got {self.learning_rate_schedule!r}"
            )
        _positive(self, "hyperparams", ("learning_rate", "n_steps", "batch_size", "n_epochs"))
        _positive(self, "hyperparams", ("clip_range", "max_grad_norm", "target_kl"))
        _positive(self, "hyperparams", ("ent_coef", "vf_coef"), strict=False)
        _unit_interval(self, ("gamma", "gae_lambda"))


@dataclass(frozen=True)
class SACParams:
    """SAC's hyper-parameters; ``ent_coef`` is a number or ``auto`` / ``auto_<init>``."""

    learning_rate: float = 3e-4
    buffer_size: int = 300_000
    learning_starts: int = 5_000
    batch_size: int = 256
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 1
    gradient_steps: int = 1
    ent_coef: float | str = "auto"

    def __post_init__(self) -> None:
        _check_fields(self, "hyperparams")
        _positive(self, "hyperparams", ("learning_rate", "buffer_size", "batch_size"))
        _positive(self, "hyperparams", ("train_freq", "gradient_steps", "tau"))
        _positive(self, "hyperparams", ("learning_starts",), strict=False)
        _unit_interval(self, ("gamma", "tau"))
        e = self.ent_coef
        if isinstance(e, str) and not (e == "auto" or e.startswith("auto_")):
            raise ValueError(
                f"hyperparams.ent_coef must be a number, 'auto' or 'auto_<x>', got {e!r}"
            )


@dataclass(frozen=True)
class TQCParams(SACParams):
    """TQC's hyper-parameters (sb3-contrib): SAC's, and the quantiles dropped per critic."""

    top_quantiles_to_drop_per_net: int = 2

    def __post_init__(self) -> None:
        super().__post_init__()
        _positive(self, "hyperparams", ("top_quantiles_to_drop_per_net",), strict=False)


@dataclass(frozen=True)
class TD3Params:
    """TD3's hyper-parameters; ``action_noise_std`` is Gaussian exploration noise (× range)."""

    learning_rate: float = 1e-3
    buffer_size: int = 300_000
    learning_starts: int = 5_000
    batch_size: int = 256
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 1
    gradient_steps: int = 1
    policy_delay: int = 2
    target_policy_noise: float = 0.2
    target_noise_clip: float = 0.5
    action_noise_std: float = 0.1

    def __post_init__(self) -> None:
        _check_fields(self, "hyperparams")
        _positive(self, "hyperparams", ("learning_rate", "buffer_size", "batch_size"))
        _positive(self, "hyperparams", ("train_freq", "gradient_steps", "tau", "policy_delay"))
        _positive(self, "hyperparams", ("learning_starts", "action_noise_std"), strict=False)
        _positive(self, "hyperparams", ("target_policy_noise", "target_noise_clip"), strict=False)
        _unit_interval(self, ("gamma", "tau"))


def _unit_interval(obj: Any, names: Sequence[str]) -> None:
    for name in names:
        value = getattr(obj, name)
        if not 0 < value <= 1:
            raise ValueError(f"hyperparams.{name} must be in (0, 1], got {value!r}")


HYPERPARAMS: dict[str, type] = {
    "ppo": PPOParams,
    "sac": SACParams,
    "td3": TD3Params,
    "tqc": TQCParams,
}
Hyperparams = PPOParams | SACParams | TD3Params | TQCParams


@dataclass(frozen=True)
class HERConfig:
    """Hindsight experience replay (SAC/TD3 on a goal-conditioned env)."""

    n_sampled_goal: int = 4
    goal_selection_strategy: Literal["future", "final", "episode"] = "future"

    def __post_init__(self) -> None:
        _check_fields(self, "her")
        _positive(self, "her", ("n_sampled_goal",))


@dataclass(frozen=True)
class BCConfig:
    """Behaviour-cloning warm start from the expert tracker (:mod:`agents.bc`).

    * ``n_envs``: scenes collected in parallel (a batched env of the training env's task).
    * ``episodes``: episodes collected per round, at least.
    * ``dagger_rounds``: further rounds in which the cloned policy drives and the expert labels
      the states it visits (DAgger); 0: expert rollouts only.
    * ``expert_share_decay``: β; in DAgger round k each step applies the expert's action with
      probability β^k and the cloned policy's otherwise (β = 0: the policy alone).
    * ``epochs``, ``batch_size``, ``learning_rate``: the supervised fit after each round (MSE
      between the policy's deterministic action and the expert's).
    * ``stop_weight``: weight, in the action fit, of the samples where the expert commands a
      stop (speed 0) against 1 for the others.
    * ``slow_steer_weight``, ``slow_speed``: the steering error of samples moving (at least the
      stopped speed) slower than ``slow_speed`` m/s weighs ``slow_steer_weight`` times more.
    * ``speed_scale_min``: in (0, 1]; below 1 each collected episode's applied speed command is
      scaled by a factor drawn from [``speed_scale_min``, 1] while the labels stay the
      expert's, so the data holds slow driving away from the stops (see :func:`agents.bc.collect`).
    * ``value_epochs``: PPO: epochs fitting the value net to the collected discounted returns
      (so that fine-tuning does not start from an untrained critic); 0: none.
    * ``validation_episodes``: after each round the cloned policy drives this many validation
      episodes alone, and the warm start keeps the round with the highest success rate minus
      collision rate; 0: keep the last round.
    * ``prefer``: among rounds of equal validation score, keep the ``latest`` or the
      ``smoothest`` (the lowest mean ``max_curv_rate`` of its validation episodes).
    * ``teacher``: who labels the states: the expert ``tracker`` on the episode's plan, or, in
      the free env only, ``replan``: the tracker while the vehicle keeps to the plan, and the
      closed-loop expert, re-planning from where the vehicle stands, once it leaves the plan
      or stands beside the goal outside the tolerance (:mod:`agents.teachers`).
    """

    n_envs: int = 64
    episodes: int = 128
    dagger_rounds: int = 2
    expert_share_decay: float = 0.5
    epochs: int = 10
    batch_size: int = 256
    learning_rate: float = 1e-3
    stop_weight: float = 1.0
    slow_steer_weight: float = 1.0
    slow_speed: float = 0.1
    speed_scale_min: float = 1.0
    value_epochs: int = 5
    validation_episodes: int = 0
    prefer: Literal["latest", "smoothest"] = "latest"
    teacher: Literal["tracker", "replan"] = "tracker"

    def __post_init__(self) -> None:
        _check_fields(self, "bc")
        _positive(
            self,
            "bc",
            (
                "n_envs",
                "episodes",
                "epochs",
                "batch_size",
                "learning_rate",
                "stop_weight",
                "slow_steer_weight",
                "slow_speed",
            ),
        )
        _positive(
            self, "bc", ("dagger_rounds", "value_epochs", "validation_episodes"), strict=False
        )
        if not 0 <= self.expert_share_decay <= 1:
            raise ValueError(
                f"bc.expert_share_decay must be in [0, 1], got {self.expert_share_decay!r}"
            )
        if not 0 < self.speed_scale_min <= 1:
            raise ValueError(f"bc.speed_scale_min must be in (0, 1], got {self.speed_scale_min!r}")


@dataclass(frozen=True)
class CloneRegulariserConfig:
    """PPO fine-tuning of a behaviour-cloned start held near the clone.

    After each PPO update (SB3's clipped surrogate, unchanged), ``epochs`` passes over the
    rollout's observations in minibatches of PPO's ``batch_size`` take Adam steps (PPO's
    optimiser and learning rate) on ``weight`` × the mean squared difference between the
    policy's deterministic action and the frozen clone's on the same observations: a proximal
    step back towards the clone on the states the policy now visits.
    """

    weight: float = 1.0
    epochs: int = 1

    def __post_init__(self) -> None:
        _check_fields(self, "clone_regulariser")
        _positive(self, "clone_regulariser", ("weight", "epochs"))


@dataclass(frozen=True)
class ActionBoundConfig:
    """PPO with its Gaussian's mean held inside the action box (rl_games' bounds loss).

    After each PPO update, ``epochs`` passes over the rollout's observations in minibatches of
    PPO's ``batch_size`` take Adam steps on ``weight`` × the mean over the batch of
    ``Σ max(0, |μ| − limit)²`` (μ: the policy's unclipped mean action). Inside ``±limit`` the
    term is zero and PPO's update is untouched; outside it the mean is pulled back, so that the
    exploration noise still reaches both signs of an action (:mod:`agents.algorithms`).
    """

    weight: float = 1.0
    limit: float = 1.0
    epochs: int = 1

    def __post_init__(self) -> None:
        _check_fields(self, "action_bound")
        _positive(self, "action_bound", ("weight", "limit", "epochs"))


@dataclass(frozen=True)
class ActionSmoothnessConfig:
    """PPO with the deterministic actions of consecutive steps held close (CAPS' temporal term).

    After each PPO update, ``epochs`` passes over the rollout's pairs of consecutive steps of
    one episode, in minibatches of PPO's ``batch_size``, take Adam steps on ``weight`` × the
    mean over the batch of ``|μ(s_{t+1}) − μ(s_t)|²`` (μ: the policy's unclipped mean action;
    :mod:`agents.algorithms`).
    """

    weight: float = 1.0
    epochs: int = 1

    def __post_init__(self) -> None:
        _check_fields(self, "action_smoothness")
        _positive(self, "action_smoothness", ("weight", "epochs"))


@dataclass(frozen=True)
class CurriculumConfig:
    """A reverse curriculum along the expert's path, for the batched envs.

    Each training episode starts stopped on the expert's planned path with a share drawn from
    [lo, hi] of it already driven (the env config's ``start_share``); share 0 is the scene's
    start pose, the benchmark's task, which the validation episodes always have. ``lo`` moves
    back along the path as the policy masters the starts it has:

    * ``start_share``: [lo, hi] at the start of training; ``0 <= lo <= hi < 1``.
    * ``advance_at``: after a rollout in which at least ``min_episodes`` training episodes
      ended and at least this share of them succeeded, ``lo`` decreases by ``step`` (down to 0,
      where the starts cover the whole path up to ``hi``).
    * ``horizon``: ``[first, last]`` policy steps, or ``None`` (the env's limit throughout).
      The training episodes' limit grows linearly from ``first`` at the first ``lo`` to
      ``last`` at ``lo = 0``, so that an episode from a start the policy cannot finish yet
      costs about what the rest of the manoeuvre needs, not the full task's limit (which would
      fill the rollouts with failures). Validation keeps the env's limit.
    """

    start_share: tuple[float, ...] = (0.9, 0.97)
    step: float = 0.05
    advance_at: float = 0.5
    min_episodes: int = 32
    horizon: tuple[int, ...] | None = None

    def __post_init__(self) -> None:
        _check_fields(self, "curriculum")
        try:  # the env config's own check of the value it will take
            EnvConfig.from_overrides(None, {"start_share": self.start_share})
        except ValueError as e:
            raise ValueError(f"curriculum.start_share: {e}") from None
        _positive(self, "curriculum", ("step", "min_episodes"))
        if not 0 < self.advance_at <= 1:
            raise ValueError(f"curriculum.advance_at must be in (0, 1], got {self.advance_at!r}")
        if self.horizon is not None:
            if len(self.horizon) != 2 or not 0 < self.horizon[0] <= self.horizon[1]:
                raise ValueError(
                    f"curriculum.horizon must be [first, last] with 0 < first <= last, "
                    f"got {list(self.horizon)!r}"
                )
            if self.start_share[0] == 0 and self.horizon[0] != self.horizon[1]:
                raise ValueError(
                    "curriculum.horizon: with start_share starting at 0 the horizon cannot "
                    f"grow, so first must equal last, got {list(self.horizon)!r}"
                )

    def advanced(self, low: float) -> float:
        """The next ``lo`` after ``low``."""
        return max(0.0, round(low - self.step, 9))

    def episode_limit(self, low: float) -> int | None:
        """The training episodes' limit while the starts begin at ``low`` (``None``: the
        env's own)."""
        if self.horizon is None:
            return None
        first, last = self.horizon
        top = self.start_share[0]
        share = 1.0 if top == 0 else (top - low) / top  # 0 at the first lo, 1 at lo = 0
        return round(first + (last - first) * share)


@dataclass(frozen=True)
class RewardCurriculumConfig:
    """Reward terms switched on once the policy parks, for the batched envs.

    A term that a policy can avoid by standing still (a charge per moving step, say) stops an
    RL run from scratch from ever learning to park; brought in after it parks, it shapes the
    policy it has. The weights move from the training env's to ``weights``:

    * ``weights``: reward term → its weight at the end of the ramp (names and values as in the
      env config's ``reward``).
    * ``after_success``: the ramp begins at the first validation (``eval_freq``) whose success
      rate reaches this share, the initial policy's included.
    * ``ramp_steps``: env steps over which the weights move linearly to ``weights`` (0: at
      once). They change between rollouts.
    """

    weights: Mapping[str, float] = field(default_factory=dict)
    after_success: float = 0.8
    ramp_steps: int = 1_000_000

    def __post_init__(self) -> None:
        _check_fields(self, "reward_curriculum")
        if not isinstance(self.weights, Mapping) or not self.weights:
            raise ValueError(
                f"reward_curriculum.weights must be a non-empty mapping of reward terms to "
                f"weights, got {self.weights!r}"
            )
        try:  # the env config's own check of the terms and values
            EnvConfig.from_overrides(None, {"reward": dict(self.weights)})
        except ValueError as e:
            raise ValueError(f"reward_curriculum.weights: {e}") from None
        object.__setattr__(
            self, "weights", types.MappingProxyType({k: float(v) for k, v in self.weights.items()})
        )
        if not 0 < self.after_success <= 1:
            raise ValueError(
                f"reward_curriculum.after_success must be in (0, 1], got {self.after_success!r}"
            )
        _positive(self, "reward_curriculum", ("ramp_steps",), strict=False)

    def weights_at(
        self, steps: int, switched_on_at: int | None, start: Mapping[str, float]
    ) -> dict[str, float]:
        """The curriculum's terms' weights after ``steps`` env steps, the ramp having begun at
        ``switched_on_at`` (``None``: not yet) from the ``start`` weights."""
        if switched_on_at is None:
            return {k: start[k] for k in self.weights}
        done = (
            1.0
            if self.ramp_steps == 0
            else min(1.0, max(0.0, (steps - switched_on_at) / self.ramp_steps))
        )
        return {k: start[k] + (w - start[k]) * done for k, w in self.weights.items()}


@dataclass(frozen=True)
class TrainConfig:
    """One training run (see the module docstring)."""

    name: str
    algo: Literal["ppo", "sac", "td3", "tqc"]
    env_id: str
    env_config: Mapping[str, Any] = field(default_factory=dict)
    level: str | None = None
    train_env_config: Mapping[str, Any] = field(default_factory=dict)
    n_envs: int = 64
    vectorised: Literal["batched", "subproc", "dummy"] = "batched"
    total_timesteps: int = 1_000_000
    seed: int = 0
    torch_threads: int = 1
    policy: PolicyConfig = field(default_factory=PolicyConfig)
    hyperparams: Hyperparams = field(default_factory=PPOParams)
    her: HERConfig | None = None
    eval_freq: int = 100_000
    eval_episodes: int = 32
    eval_envs: int = 16
    bc: BCConfig | None = None
    clone_regulariser: CloneRegulariserConfig | None = None
    action_bound: ActionBoundConfig | None = None
    action_smoothness: ActionSmoothnessConfig | None = None
    init_policy: str | None = None
    init_log_std: tuple[float, ...] | None = None
    curriculum: CurriculumConfig | None = None
    select_by: Literal["mean_reward", "success"] = "mean_reward"
    select_max_curv_rate: float | None = None
    reward_curriculum: RewardCurriculumConfig | None = None
    plan_bank_episodes: int = 0

    def __post_init__(self) -> None:
        if self.algo not in ALGORITHMS:
            raise ValueError(f"unknown algorithm {self.algo!r}; choose one of {list(ALGORITHMS)}")
        if self.vectorised not in VECTORISATIONS:
            raise ValueError(
                f"unknown vectorisation {self.vectorised!r}; choose one of {list(VECTORISATIONS)}"
            )
        _check_fields(self, "config")
        if not self.name or "/" in self.name or self.name.startswith("."):
            raise ValueError(f"config.name must be a plain file name, got {self.name!r}")
        check_env_id(self.env_id)
        if not isinstance(self.env_config, Mapping):
            raise ValueError(f"config.env_config must be a mapping, got {self.env_config!r}")
        EnvConfig.from_overrides(None, dict(self.env_config))  # names an unknown key or value
        object.__setattr__(self, "env_config", types.MappingProxyType(dict(self.env_config)))
        if self.level is not None:
            get_level(self.level)  # names an unknown level
            EnvConfig.from_overrides(None, self.task_env_config())
        if not isinstance(self.train_env_config, Mapping):
            raise ValueError(
                f"config.train_env_config must be a mapping, got {self.train_env_config!r}"
            )
        EnvConfig.from_overrides(None, self.training_env_config())
        object.__setattr__(
            self, "train_env_config", types.MappingProxyType(dict(self.train_env_config))
        )
        _positive(self, "config", ("n_envs", "torch_threads"))
        _positive(self, "config", ("total_timesteps",), strict=self.bc is None)
        _positive(self, "config", ("eval_episodes", "eval_envs"))
        _positive(self, "config", ("seed", "eval_freq", "plan_bank_episodes"), strict=False)
        if self.plan_bank_episodes and self.vectorised != "batched":
            raise ValueError(
                f"plan_bank_episodes needs vectorised: batched, got {self.vectorised!r}"
            )
        oversampled = self.training_env_config().get("oversample_share", 0)
        if self.plan_bank_episodes and oversampled:
            raise ValueError(
                "plan_bank_episodes: a plan bank holds the suite's episodes as drawn, not "
                f"those of oversample_share {oversampled!r}; drop one of the two"
            )
        expected = HYPERPARAMS[self.algo]
        if not isinstance(self.hyperparams, expected):
            raise ValueError(
                f"hyperparams must be {expected.__name__} for {self.algo}, "
                f"got {type(self.hyperparams).__name__}"
            )
        if self.vectorised == "batched" and self.env_id not in BATCHED_ENV_IDS:
            raise ValueError(
                f"vectorised: batched needs one of {list(BATCHED_ENV_IDS)}, got {self.env_id!r}; "
                "use subproc or dummy"
            )
        if self.her is not None:
            if self.algo == "ppo":
                raise ValueError("her needs an off-policy algorithm (sac or td3), got ppo")
            if self.env_id not in GOAL_ENV_IDS:
                raise ValueError(
                    f"her needs a goal-conditioned env ({list(GOAL_ENV_IDS)}), got {self.env_id!r}"
                )
        elif self.env_id in GOAL_ENV_IDS and self.algo == "ppo":
            pass  # PPO on a Dict observation: MultiInputPolicy, fine
        if self.bc is not None and self.env_id not in BATCHED_ENV_IDS:
            raise ValueError(
                f"bc warm start needs the free, tracking or residual env, got {self.env_id!r}"
            )
        if self.bc is not None and self.bc.teacher == "replan" and self.env_id != FREE_ID:
            raise ValueError(f"bc.teacher: replan labels the free env only, got {self.env_id!r}")
        if self.curriculum is not None:
            if self.vectorised != "batched":
                raise ValueError(f"curriculum needs vectorised: batched, got {self.vectorised!r}")
            if "start_share" in self.task_env_config():
                raise ValueError(
                    "env_config.start_share (or the level's) and curriculum both set the "
                    "episode starts; keep one"
                )
        if self.select_max_curv_rate is not None:
            _positive(self, "config", ("select_max_curv_rate",))
            if self.select_by != "success" or self.eval_freq == 0:
                raise ValueError(
                    "select_max_curv_rate needs select_by: success and eval_freq > 0, got "
                    f"select_by {self.select_by!r}, eval_freq {self.eval_freq!r}"
                )
        if self.reward_curriculum is not None:
            if self.vectorised != "batched":
                raise ValueError(
                    f"reward_curriculum needs vectorised: batched, got {self.vectorised!r}"
                )
            if self.eval_freq == 0:
                raise ValueError("reward_curriculum needs validations (eval_freq > 0), got 0")
        start = self.bc is not None or self.init_policy is not None
        if self.clone_regulariser is not None and (not start or self.algo != "ppo"):
            raise ValueError(
                "clone_regulariser needs algo: ppo and a bc warm start or init_policy to hold to"
            )
        if self.policy.clipped_log_prob and (self.algo != "ppo" or self.env_id in GOAL_ENV_IDS):
            raise ValueError(
                f"policy.clipped_log_prob needs algo: ppo on a Box-observation env, "
                f"got {self.algo!r} on {self.env_id!r}"
            )
        if self.action_bound is not None and self.algo != "ppo":
            raise ValueError(f"action_bound needs algo: ppo, got algo {self.algo!r}")
        if self.action_smoothness is not None and self.algo != "ppo":
            raise ValueError(f"action_smoothness needs algo: ppo, got algo {self.algo!r}")
        if self.init_policy is not None and self.bc is not None:
            raise ValueError("init_policy and bc both set the starting policy; keep one")
        if self.init_policy is not None:
            rest = self.init_policy.replace(SEED_FIELD, "")
            if "{" in rest or "}" in rest:
                raise ValueError(
                    f"config.init_policy may hold {SEED_FIELD} and no other braces, "
                    f"got {self.init_policy!r}"
                )
        if self.init_log_std is not None:
            if self.init_policy is None or self.algo != "ppo":
                raise ValueError("init_log_std needs algo: ppo and an init_policy to reset")
            if len(self.init_log_std) != ACTION_SIZE:
                raise ValueError(
                    f"init_log_std needs {ACTION_SIZE} entries (speed, steering rate), "
                    f"got {list(self.init_log_std)!r}"
                )
        if self.algo == "td3" and self.policy.log_std_init is not None:
            raise ValueError("policy.log_std_init does not apply to td3 (a deterministic actor)")
        if self.policy.frozen_actions and self.algo != "ppo":
            raise ValueError(f"policy.frozen_actions is implemented for ppo only, not {self.algo}")

    def init_policy_path(self) -> Path | None:
        """``init_policy`` with ``{seed}`` replaced by this run's seed."""
        if self.init_policy is None:
            return None
        return Path(self.init_policy.replace(SEED_FIELD, str(self.seed)))

    def task_env_config(self) -> dict[str, Any]:
        """The env overrides of training and validation: the level's, then ``env_config``."""
        if self.level is None:
            return _plain(self.env_config)
        return level_overrides(self.level, _plain(self.env_config))

    def training_env_config(self) -> dict[str, Any]:
        """The env overrides of the training episodes: :meth:`task_env_config`, then
        ``train_env_config`` (training aids such as ``track_error_limit``; validation, the
        shipped sidecar and every evaluation use the task's config alone), nested entries
        (``reward``, ``success``) merged key by key: ``reward: {collision_penalty: 30}`` keeps
        the task's other reward weights."""
        merged = self.task_env_config()
        for key, value in _plain(self.train_env_config).items():
            base = merged.get(key)
            if isinstance(base, Mapping) and isinstance(value, Mapping):
                value = {**base, **value}
            merged[key] = value
        return merged

    def to_dict(self) -> dict[str, Any]:
        """Plain-dict form, the same keys as the YAML file (for run records)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, RewardCurriculumConfig):  # asdict cannot copy its mapping
                value = {g.name: _plain(getattr(value, g.name)) for g in fields(value)}
            out[f.name] = asdict(value) if hasattr(value, "__dataclass_fields__") else value
        out["env_config"] = _plain(self.env_config)
        out["train_env_config"] = _plain(self.train_env_config)
        out["policy"]["net_arch"] = list(self.policy.net_arch)
        return out


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


TOP_LEVEL_KEYS = tuple(f.name for f in fields(TrainConfig))


def config_from_dict(values: Any, where: str = "config") -> TrainConfig:
    """A :class:`TrainConfig` from the mapping of a YAML file."""
    if not isinstance(values, Mapping):
        raise ValueError(f"{where} must hold a mapping, got {values!r}")
    unknown = sorted(set(values) - set(TOP_LEVEL_KEYS))
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in {where}; known: {list(TOP_LEVEL_KEYS)}")
    for required in ("name", "algo", "env_id"):
        if required not in values:
            raise ValueError(f"{where} needs the key {required!r}")
    algo = values["algo"]
    if not isinstance(algo, str) or algo.lower() not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {algo!r} in {where}; choose one of {list(ALGORITHMS)}")
    algo = algo.lower()
    kwargs = dict(values)
    kwargs["algo"] = algo
    kwargs["policy"] = _build(PolicyConfig, values.get("policy"), "policy")
    kwargs["hyperparams"] = _build(HYPERPARAMS[algo], values.get("hyperparams"), "hyperparams")
    sections: tuple[tuple[str, type], ...] = (
        ("her", HERConfig),
        ("bc", BCConfig),
        ("clone_regulariser", CloneRegulariserConfig),
        ("action_bound", ActionBoundConfig),
        ("action_smoothness", ActionSmoothnessConfig),
        ("curriculum", CurriculumConfig),
        ("reward_curriculum", RewardCurriculumConfig),
    )
    for key, cls in sections:
        if values.get(key) is not None:
            kwargs[key] = _build(cls, values[key], key)
    for key in ("env_config", "train_env_config"):
        if kwargs.get(key) is None:
            kwargs[key] = {}
    return TrainConfig(**kwargs)


def parse_override(text: str) -> tuple[list[str], Any]:
    """``section.key=value`` (value read as YAML) as a key path and a value."""
    key, sep, raw = text.partition("=")
    if not sep or not key.strip():
        raise ValueError(f"an override must look like key=value or section.key=value, got {text!r}")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as e:
        raise ValueError(f"override {text!r}: the value is not valid YAML: {e}") from None
    return key.strip().split("."), value


def add_overrides_argument(parser: argparse.ArgumentParser, help: str) -> None:
    """``--set KEY=VALUE`` (repeatable) into ``args.overrides``, for :func:`load_config`."""
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE", help=help
    )


def apply_overrides(values: Mapping[str, Any], overrides: Sequence[str]) -> dict[str, Any]:
    """The YAML mapping with ``section.key=value`` overrides applied (keys checked later)."""
    out = _plain(values)
    for text in overrides:
        path, value = parse_override(text)
        target = out
        for part in path[:-1]:
            if target.get(part) is None:
                target[part] = {}
            if not isinstance(target[part], dict):
                raise ValueError(f"override {text!r}: {part!r} is not a section")
            target = target[part]
        target[path[-1]] = value
    return dict(out)


def read_yaml(path: str | Path) -> dict[str, Any]:
    """The mapping in a YAML config file (``yaml.safe_load``: plain data only)."""
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise ValueError(f"cannot read the config {str(path)!r}: {e}") from None
    try:
        values = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ValueError(f"config {str(path)!r} is not valid YAML: {e}") from None
    if not isinstance(values, dict):
        raise ValueError(f"config {str(path)!r} must hold a mapping, got {values!r}")
    return values


def load_config(path: str | Path, overrides: Sequence[str] = ()) -> TrainConfig:
    """The :class:`TrainConfig` of a YAML file, with ``section.key=value`` overrides."""
    values = apply_overrides(read_yaml(path), overrides)
    return config_from_dict(values, f"config {str(path)!r}")


def with_changes(config: TrainConfig, **changes: Any) -> TrainConfig:
    """A copy with top-level fields replaced (re-validated)."""
    return replace(config, **changes)
