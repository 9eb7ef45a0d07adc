"""Behaviour-cloning warm start of an SB3 policy from the expert tracker (with DAgger rounds).

A teacher (:mod:`agents.teachers`, chosen by ``BCConfig.teacher``) runs beside a batched env
of the training task (:class:`park_env.envs.vector.ParkingVecEnv`) and labels every state with
its action: the states of the expert's own rollouts (round 0) and, in the DAgger rounds, the
states that the cloned policy visits when it drives. The expert tracker follows the episode's
plan; in the free env the re-planning teacher also shows the way back from where the clone
left the plan; in the residual env the teacher is the privileged plant-wheelbase residual.

After each round the policy's deterministic action is fitted to the expert's by mean squared
error on everything collected so far (a short supervised loop with Adam; the states where the
expert stands still can weigh more), and, if asked, the round is scored on validation scenes
so that the best round is kept. For PPO the value net is then fitted to the discounted returns
of the collected episodes, so that RL fine-tuning starts with a critic of roughly the
warm-started policy.

:func:`warm_start` does all of it and returns a record of the rounds (samples, losses, the
driven episodes' success and collision rates) for the run record.
"""

from __future__ import annotations

import copy
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.vec_env import VecEnv

from agents.teachers import ReplanLabeller, labeller_for
from agents.train_config import BCConfig
from park_env.envs.vector import ParkingVecEnv
from park_env.sim.kinematics import SPEED


@dataclass
class Rollouts:
    """Labelled states of completed episodes."""

    observations: np.ndarray  # (T, D)
    expert_actions: np.ndarray  # (T, 2)
    speeds: np.ndarray  # (T,) m/s, the vehicle's speed in each state
    returns: np.ndarray  # (T,) discounted return from each state
    episodes: int
    success_rate: float
    collision_rate: float
    teacher_replans: int = 0  # the re-planning teacher's re-plans in these episodes


def collect(
    env: ParkingVecEnv,
    episodes: int,
    gamma: float,
    policy: Any | None = None,
    expert_share: float = 1.0,
    rng: np.random.Generator | None = None,
    speed_scale_min: float = 1.0,
    teacher: str = "tracker",
) -> Rollouts:
    """Run complete episodes in every scene until ``episodes`` have ended.

    Each step, each scene applies the expert's action with probability ``expert_share`` and
    otherwise the policy's deterministic one (the expert alone when ``policy`` is None); the
    expert (``teacher``, :func:`labeller_for`) labels every state either way. Episodes still
    running at the end are dropped.

    With ``speed_scale_min`` < 1 the applied speed command is multiplied by a factor drawn
    uniformly from [``speed_scale_min``, 1] for each episode (the labels stay the expert's):
    unperturbed, the expert is slow only where it brakes for a stop, and a clone that reads its
    own speed learns "slow → slower" and crawls (a noise-injected demonstration, as in DART).
    """
    if not 0 < speed_scale_min <= 1:
        raise ValueError(f"speed_scale_min must be in (0, 1], got {speed_scale_min!r}")
    if rng is None and (policy is not None or speed_scale_min < 1):
        raise ValueError("a mixed or speed-scaled collection needs a random generator")
    labeller = labeller_for(env, teacher)
    obs = env.reset()
    n = env.num_envs
    speed_scale = np.ones(n)

    def draw_scales(index: np.ndarray) -> None:
        if speed_scale_min < 1:
            assert rng is not None
            speed_scale[index] = rng.uniform(speed_scale_min, 1.0, len(index))

    draw_scales(np.arange(n))
    current: list[list[tuple[np.ndarray, np.ndarray, float, float]]] = [[] for _ in range(n)]
    done_obs: list[np.ndarray] = []
    done_act: list[np.ndarray] = []
    done_speed: list[np.ndarray] = []
    done_ret: list[np.ndarray] = []
    successes = collisions = ended = 0
    while ended < episodes:
        expert = labeller.actions()
        if policy is None:
            action = expert
        else:
            assert rng is not None
            learned, _ = policy.predict(obs, deterministic=True)
            learned = np.clip(np.asarray(learned, dtype=float), -1.0, 1.0)
            by_expert = rng.random(n) < expert_share
            action = np.where(by_expert[:, None], expert, learned)
        action = np.column_stack([action[:, 0] * speed_scale, action[:, 1]])
        speeds = env.scenes.batch.state.kin[:, SPEED].copy()
        next_obs, rewards, dones, infos = env.step(action)
        for i in range(n):
            current[i].append((obs[i], expert[i], float(rewards[i]), float(speeds[i])))
        finished = np.flatnonzero(dones)
        for i in finished.tolist():
            steps = current[i]
            ret = np.zeros(len(steps))
            g = 0.0
            for t in range(len(steps) - 1, -1, -1):
                g = steps[t][2] + gamma * g
                ret[t] = g
            done_obs.append(np.stack([s[0] for s in steps]))
            done_act.append(np.stack([s[1] for s in steps]))
            done_speed.append(np.array([s[3] for s in steps]))
            done_ret.append(ret)
            successes += bool(infos[i]["success"])
            collisions += bool(infos[i]["collision"])
            ended += 1
            current[i] = []
        labeller.restart(finished)
        draw_scales(finished)
        obs = np.asarray(next_obs)
    return Rollouts(
        np.concatenate(done_obs).astype(np.float32),
        np.concatenate(done_act).astype(np.float32),
        np.concatenate(done_speed),
        np.concatenate(done_ret).astype(np.float32),
        ended,
        successes / ended,
        collisions / ended,
        labeller.replans if isinstance(labeller, ReplanLabeller) else 0,
    )


@dataclass
class Validation:
    """A policy's validation episodes: success and collision rates, and the mean over the
    episodes of their ``max_curv_rate`` (m⁻², NaN-free mean; NaN if no episode moved)."""

    success_rate: float
    collision_rate: float
    max_curv_rate: float

    @property
    def score(self) -> float:
        return self.success_rate - self.collision_rate


def _as_batch(obs: Any) -> Any:
    """A vector env's observations as an array (a goal env's dict of arrays as it is)."""
    return obs if isinstance(obs, dict) else np.asarray(obs)


def episode_ends(
    env: ParkingVecEnv | VecEnv, act: Callable[[Any], np.ndarray], scene_seed: int
) -> list[dict[str, Any]]:
    """One episode in each of the env's scenes (scene i seeded with ``scene_seed + i``), the
    actions ``act(observations)`` ``(N, 2)`` every step; the end-of-episode info of each scene
    (later episodes of a scene that ended early are not waited for)."""
    env.seed(scene_seed)
    obs = _as_batch(env.reset())
    running = np.ones(env.num_envs, dtype=bool)
    ends: list[dict[str, Any]] = [{} for _ in range(env.num_envs)]
    while running.any():
        next_obs, _, dones, infos = env.step(act(obs))
        obs = _as_batch(next_obs)
        for i in np.flatnonzero(dones & running).tolist():
            ends[i] = infos[i]
            running[i] = False
    return ends


def validate(env: ParkingVecEnv, policy: Any, scene_seed: int) -> Validation:
    """``policy`` driving one episode in each of the env's scenes (scene i seeded with
    ``scene_seed + i``), deterministically."""

    def act(obs: np.ndarray) -> np.ndarray:
        action, _ = policy.predict(obs, deterministic=True)
        return np.clip(np.asarray(action, dtype=float), -1, 1)

    ends = episode_ends(env, act, scene_seed)
    curv_rate = np.array([info["max_curv_rate"] for info in ends], dtype=float)
    moved = curv_rate[np.isfinite(curv_rate)]
    return Validation(
        float(np.mean([bool(info["success"]) for info in ends])),
        float(np.mean([bool(info["collision"]) for info in ends])),
        float(moved.mean()) if len(moved) else float("nan"),
    )


def better_round(new: Validation, best: Validation | None, prefer: str) -> bool:
    """Whether a round validated as ``new`` replaces the best so far: a higher success rate
    minus collision rate, or an equal one and (``prefer``) ``"latest"`` always, ``"smoothest"``
    with a lower mean largest curvature rate."""
    if best is None or new.score > best.score:
        return True
    if new.score < best.score:
        return False
    if prefer == "latest":
        return True
    return bool(np.nan_to_num(new.max_curv_rate, nan=np.inf) <= best.max_curv_rate)


def _batches(rng: np.random.Generator, size: int, batch_size: int) -> list[np.ndarray]:
    order = rng.permutation(size)
    return [order[i : i + batch_size] for i in range(0, size, batch_size)]


def _fit_mse(
    policy: Any,
    predict: Any,
    inputs: np.ndarray,
    targets: np.ndarray,
    epochs: int,
    config: BCConfig,
    rng: np.random.Generator,
    weights: np.ndarray | None = None,
) -> list[float]:
    """Minimise the weighted mean squared error of ``predict(policy, inputs)`` to ``targets``
    (``weights`` of the targets' shape, default 1); the loss of each epoch."""
    x = torch.as_tensor(inputs, device=policy.device)
    y = torch.as_tensor(targets, device=policy.device)
    w = torch.as_tensor(
        np.ones(targets.shape) if weights is None else weights, dtype=y.dtype, device=policy.device
    )
    optimiser = torch.optim.Adam(policy.parameters(), lr=config.learning_rate)
    policy.set_training_mode(True)
    losses = []
    for _ in range(epochs):
        total = 0.0
        for idx in _batches(rng, len(x), config.batch_size):
            index = torch.as_tensor(idx, device=policy.device)
            error = (predict(policy, x[index]) - y[index]) ** 2
            loss = (w[index] * error).sum() / w[index].sum()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += float(loss.detach()) * len(idx)
        losses.append(total / len(x))
    policy.set_training_mode(False)
    return losses


def action_weights(
    actions: np.ndarray, speeds: np.ndarray, stopped_speed: float, config: BCConfig
) -> np.ndarray:
    """``(T, 2)`` weights of the action fit's errors.

    Samples where the expert commands a stop (speed exactly 0) weigh ``config.stop_weight``:
    at rest the clone's speed must stay below the stopped speed (a few per cent of the command
    range), or it creeps while it steers. The steering error of samples moving slower than
    ``config.slow_speed`` weighs ``config.slow_steer_weight`` more: a steering-rate error makes a
    curvature rate per metre that grows as 1/speed.
    """
    weights = np.repeat(np.where(actions[:, 0] == 0.0, config.stop_weight, 1.0)[:, None], 2, 1)
    slow = (np.abs(speeds) >= stopped_speed) & (np.abs(speeds) < config.slow_speed)
    weights[slow, 1] *= config.slow_steer_weight
    return weights


def fit_actions(
    policy: Any,
    observations: np.ndarray,
    actions: np.ndarray,
    speeds: np.ndarray,
    stopped_speed: float,
    config: BCConfig,
    rng: np.random.Generator,
) -> list[float]:
    """Fit the policy's deterministic action to ``actions`` by weighted MSE
    (:func:`action_weights`); the loss of each epoch."""
    weights = action_weights(actions, speeds, stopped_speed, config)
    return _fit_mse(
        policy,
        lambda p, obs: p._predict(obs, deterministic=True),
        observations,
        actions,
        config.epochs,
        config,
        rng,
        weights,
    )


def fit_values(
    policy: Any,
    observations: np.ndarray,
    returns: np.ndarray,
    config: BCConfig,
    rng: np.random.Generator,
) -> list[float]:
    """Fit an actor-critic policy's value net to ``returns`` by MSE; the loss of each epoch."""
    return _fit_mse(
        policy,
        lambda p, obs: p.predict_values(obs).flatten(),
        observations,
        returns,
        config.value_epochs,
        config,
        rng,
    )


def warm_start(
    model: Any,
    config: BCConfig,
    env_id: str,
    env_config: dict[str, Any],
    scene_seed: int,
    gamma: float,
    rng: np.random.Generator,
    validation_scene_seed: int | None = None,
    validation_env_config: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Clone the expert into ``model.policy`` (see the module docstring); the round record.

    ``scene_seed``: scene i of the collection env (config ``env_config``: the training
    episodes') is seeded with ``scene_seed + i``, once (its episodes then follow from its own
    generator across the rounds). With ``config.validation_episodes``, every round is scored
    on the validation scenes ``validation_scene_seed + i`` (config ``validation_env_config``,
    default ``env_config``: the task's) and the best round's policy is kept.
    """
    if config.validation_episodes and validation_scene_seed is None:
        raise ValueError("bc.validation_episodes needs the validation scenes' seed")
    env = ParkingVecEnv(env_id, config.n_envs, env_config)
    env.seed(scene_seed)
    stopped = env.scenes.batch.task.success.stopped_speed
    task_config = env_config if validation_env_config is None else validation_env_config
    validation_env = (
        ParkingVecEnv(env_id, config.validation_episodes, task_config)
        if config.validation_episodes
        else None
    )
    best: tuple[Validation, int, dict[str, Any]] | None = None  # validation, round, weights
    observations: list[np.ndarray] = []
    actions: list[np.ndarray] = []
    speeds: list[np.ndarray] = []
    returns: list[np.ndarray] = []
    rounds = []
    try:
        for r in range(config.dagger_rounds + 1):
            driver = None if r == 0 else model.policy
            share = config.expert_share_decay**r
            data = collect(
                env,
                config.episodes,
                gamma,
                driver,
                share,
                rng,
                config.speed_scale_min,
                config.teacher,
            )
            observations.append(data.observations)
            actions.append(data.expert_actions)
            speeds.append(data.speeds)
            returns.append(data.returns)
            obs_all, act_all = np.concatenate(observations), np.concatenate(actions)
            action_losses = fit_actions(
                model.policy, obs_all, act_all, np.concatenate(speeds), stopped, config, rng
            )
            rounds.append(
                {
                    "round": r,
                    "expert_share": share,
                    "episodes": data.episodes,
                    "samples": len(data.observations),
                    "driver_success_rate": data.success_rate,
                    "driver_collision_rate": data.collision_rate,
                    "teacher_replans": data.teacher_replans,
                    "dataset_size": len(obs_all),
                    "action_mse": action_losses,
                }
            )
            validation = ""
            if validation_env is not None:
                assert validation_scene_seed is not None
                checked = validate(validation_env, model.policy, validation_scene_seed)
                rounds[-1]["validation_success_rate"] = checked.success_rate
                rounds[-1]["validation_collision_rate"] = checked.collision_rate
                rounds[-1]["validation_max_curv_rate"] = checked.max_curv_rate
                validation = (
                    f"; validation success {checked.success_rate:.2f}, collision "
                    f"{checked.collision_rate:.2f}, max_curv_rate {checked.max_curv_rate:.3f}"
                )
                if better_round(checked, None if best is None else best[0], config.prefer):
                    best = (checked, r, copy.deepcopy(model.policy.state_dict()))
            print(
                f"bc round {r}: expert share {share:.3f}, {data.episodes} episodes "
                f"(success {data.success_rate:.2f}, collision {data.collision_rate:.2f}), "
                f"{len(obs_all)} samples, action MSE {action_losses[-1]:.5f}{validation}",
                file=sys.stderr,
            )
        if best is not None:
            model.policy.load_state_dict(best[2])
        value_losses: list[float] = []
        if config.value_epochs and hasattr(model.policy, "predict_values"):
            value_losses = fit_values(
                model.policy, np.concatenate(observations), np.concatenate(returns), config, rng
            )
    finally:
        env.close()
        if validation_env is not None:
            validation_env.close()
    return {
        "rounds": rounds,
        "kept_round": best[1] if best is not None else len(rounds) - 1,
        "value_mse": value_losses,
        "env_steps": int(sum(len(o) for o in observations)),
    }
