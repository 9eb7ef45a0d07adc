"""Batched vector environments: N parking scenes stepped by one call into the batch functions.

:class:`ParkingVecEnv` is an SB3 ``VecEnv`` and :class:`ParkingVectorEnv` a gymnasium
``VectorEnv``; both drive one :class:`park_env.envs.batch.ParkingBatch` of N scenes, the same
object a single env drives with N = 1, so the dynamics, sensors, rewards and metrics have one
implementation.

Seeding: scene i draws its episodes from its own generator, seeded like a single env's
``reset(seed=seed_i)`` (gymnasium's ``np_random(seed_i)``) and kept across its autoresets, so
scene i of a vector env replays exactly the episodes, observations and rewards of a single env
reset once with ``seed_i`` and then reset without a seed after each episode.

Resets: with a :class:`park_env.plan_bank.PlanBank` (``plan_bank=``), a reset reads its scene
and plan from the bank where the bank holds the scene's generator state (the same episode), and
plans otherwise. A reset does the work of the scenes it restarts only, whatever N.

Autoreset: *same step* (gymnasium's ``AutoresetMode.SAME_STEP``, stated in ``metadata``): when
a scene's episode ends, the observation returned for it is the first of its next episode; the
last one is in the info (SB3: ``infos[i]["terminal_observation"]``; gymnasium:
``infos["final_obs"][i]`` with ``infos["final_info"]``).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import Any, overload

import gymnasium as gym
import numpy as np
from gymnasium.envs.registration import EnvSpec
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from park_env.core.fields import from_dict
from park_env.envs.batch import (
    FREE,
    RESIDUAL,
    TRACK,
    BatchStep,
    EpisodeSlots,
    ParkingBatch,
    Variant,
)
from park_env.envs.config import RewardWeights
from park_env.envs.parallel_parking import check_action, draw_episode, with_episode_limit
from park_env.envs.parallel_parking_goal import (
    GOAL_SIZE,
    goal_observation,
    goal_observation_space,
    goal_reward,
    goal_reward_params,
    stopped,
)
from park_env.plan_bank import PlanBank
from park_env.registration import (
    FREE_ID,
    GOAL_BASES,
    GOAL_ID,
    RESIDUAL_ID,
    TRACK_GOAL_ID,
    TRACK_ID,
)
from park_env.sim.kinematics import HEADING, STEER, X, Y
from park_env.viz.render import ParkingRenderer

VARIANTS = {FREE_ID: FREE, TRACK_ID: TRACK, RESIDUAL_ID: RESIDUAL}


AUTORESET_MODES = (AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP)


def autoreset_mode_of(mode: AutoresetMode | str) -> AutoresetMode:
    """The gymnasium ``AutoresetMode`` named by ``mode`` (an enum member or its value)."""
    try:
        chosen = AutoresetMode(mode)
    except ValueError:
        chosen = None
    if chosen not in AUTORESET_MODES:
        names = [m.value for m in AUTORESET_MODES]
        raise ValueError(f"autoreset_mode must be one of {names}, got {mode!r}")
    return chosen


def variant_of(env_id: str) -> Variant:
    try:
        return VARIANTS[env_id]
    except KeyError:
        raise ValueError(
            f"no batched version of {env_id!r}; choose one of {sorted(VARIANTS)}"
        ) from None


class BatchedScenes:
    """N scenes with their own episode generators and autoreset, around a ParkingBatch."""

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        config: dict[str, Any] | None,
        render_mode: str | None = None,
        render_index: int = 0,
        plan_bank: PlanBank | None = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if not 0 <= render_index < num_envs:
            raise ValueError(f"render_index must be in [0, {num_envs}), got {render_index!r}")
        self.render_index = render_index
        self._renderer: ParkingRenderer | None = None
        self.env_id = env_id
        self.variant = variant_of(env_id)
        self.config = self.variant.config(config)
        self.batch = ParkingBatch(num_envs, self.variant, self.config)
        self.rngs: list[np.random.Generator | None] = [None] * num_envs
        self._started = False  # every scene has an episode (after the first reset)
        self.plan_bank: PlanBank | None = None
        self.use_plan_bank(plan_bank)
        self.reset_seconds = 0.0  # wall time spent starting episodes (drawing and resetting)
        self.dynamics_seconds = 0.0  # wall time of the batch's steps (dynamics and rewards)
        self.resets = 0  # episodes started
        self.table_resets = 0  # of those, started from a plan bank's tables in one call
        self.observation_space = gym.spaces.Box(*self.batch.observation_bounds(), dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    @property
    def n(self) -> int:
        return self.batch.n

    def use_plan_bank(self, bank: PlanBank | None) -> None:
        """Draw episodes from ``bank`` where it holds them (the same episodes: resets read their
        plans instead of planning, :mod:`park_env.plan_bank`); ``None``: plan every reset."""
        if bank is not None:
            if not isinstance(bank, PlanBank):
                raise ValueError(f"plan_bank must be a PlanBank or None, got {bank!r}")
            bank.check_matches(self.config.vehicle, self.config.suite)
        self.plan_bank = bank

    def set_start_share(self, low: float, high: float) -> None:
        """Episodes started from now on begin with a share in [low, high] of the expert's path
        driven (the config's ``start_share``, validated by it): a curriculum's step."""
        self.config = replace(self.config, start_share=(low, high))
        self.batch.config = self.config

    def set_episode_limit(self, steps: int) -> None:
        """Episodes end (truncated) after ``steps`` policy steps from now on, the running ones
        included (the config's ``max_episode_steps``, validated by it): a curriculum's
        horizon, which grows as its starts move back."""
        self.config = replace(self.config, max_episode_steps=steps)
        self.batch.config = self.config
        self.batch.task = replace(self.batch.task, max_episode_steps=steps)

    def set_reward_weights(self, weights: Mapping[str, float]) -> None:
        """The training reward's weights from the next step on (the config's ``reward``
        entries, validated by :class:`RewardWeights`): a reward curriculum's step."""
        reward = from_dict(RewardWeights, dict(weights), self.config.reward, "set_reward_weights")
        self.config = replace(self.config, reward=reward)
        self.batch.config = self.config
        self.batch.task = replace(self.batch.task, reward=reward)

    def reset(
        self, seeds: list[int | None], options: list[dict[str, Any]] | None = None
    ) -> np.ndarray:
        for i, seed in enumerate(seeds):
            if seed is not None or self.rngs[i] is None:
                self.rngs[i] = seeding.np_random(seed)[0]
        self._start(np.arange(self.n), options)
        self._started = True
        return self.batch.observe()

    @property
    def episodes(self) -> EpisodeSlots:
        """Each scene's current episode (``None`` before the first reset)."""
        return self.batch.state.episodes

    def _start(self, index: np.ndarray, options: list[dict[str, Any]] | None = None) -> None:
        start = time.perf_counter()
        rngs = []
        for i in index.tolist():
            rng = self.rngs[i]
            if rng is None:
                raise RuntimeError("reset the vector env before stepping it")
            rngs.append(rng)
        if not options and self._reads_bank_tables(index):
            self._start_from_bank(index, rngs)
        else:
            episodes = [
                draw_episode(rng, self.config, options[i] if options else None, self.plan_bank)
                for i, rng in zip(index.tolist(), rngs, strict=True)
            ]
            self.batch.reset(index, episodes)
        self.reset_seconds += time.perf_counter() - start
        self.resets += len(index)

    def _reads_bank_tables(self, index: np.ndarray) -> bool:
        """Whether the episodes of scenes ``index`` start from the bank's tables: scenes of a
        started batch, the suite's episodes as drawn (no curriculum start, no oversampling)."""
        c = self.config
        return (
            self.plan_bank is not None
            and self.batch.state.reference is not None
            and c.start_share[1] == 0
            and c.start_from == "start_pose"
            and c.oversample_share == 0
        )

    def _start_from_bank(self, index: np.ndarray, rngs: list[np.random.Generator]) -> None:
        """Start the next episodes of scenes ``index`` from the bank's tables where it holds
        their generators' states, and plan the others (the same episodes either way)."""
        assert self.plan_bank is not None
        rows = self.plan_bank.draw_rows(rngs)
        hit = rows >= 0
        if hit.any():
            self.batch.reset_banked(index[hit], self.plan_bank, rows[hit])
            self.table_resets += int(hit.sum())
        if not hit.all():
            missed = np.flatnonzero(~hit).tolist()
            episodes = [draw_episode(rngs[j], self.config, None) for j in missed]
            self.batch.reset(index[missed], episodes)

    def step(
        self, actions: Any, autoreset: bool = True
    ) -> tuple[np.ndarray, BatchStep, list[dict[str, Any]], np.ndarray]:
        """Step every scene and (``autoreset``) restart those whose episode ended.

        Returns the observations (after autoreset), the step output, the info of every scene
        (taken before the autoreset, so an ended episode's info has its metrics) and the
        final observations of the ended scenes, ``final[i]`` for scene i (zeros elsewhere).
        """
        if not self._started:
            raise RuntimeError("reset the vector env before stepping it")
        a = check_action(actions, (self.n, 2))
        start = time.perf_counter()
        out = self.batch.step(a)
        self.dynamics_seconds += time.perf_counter() - start
        obs = self.batch.observe()
        infos = self.batch.step_infos(out)
        done = np.flatnonzero(out.terminated | out.truncated)
        final = np.zeros_like(obs)
        if len(done) and autoreset:
            final[done] = obs[done]
            self.restart(done, obs)
        return obs, out, infos, final

    def restart(self, index: np.ndarray, obs: np.ndarray) -> None:
        """Start the next episode of scenes ``index`` and write their observations into
        ``obs`` (the other scenes' observations stand)."""
        self._start(index)
        obs[index] = self.batch.observe(index)

    def reset_info(self, i: int) -> dict[str, Any]:
        """What a single env's ``reset`` returns in its info for scene ``i``'s episode."""
        ep = self.episodes[i]
        if ep is None:
            raise RuntimeError("reset the vector env first")
        return {"episode_spec": ep.to_dict(), "plan": ep.plan}

    def frame(self) -> np.ndarray | None:
        """An rgb frame of scene ``render_index``."""
        ep = self.episodes[self.render_index]
        if ep is None:
            raise RuntimeError("reset the vector env before rendering")
        if self._renderer is None:
            c = self.config
            self._renderer = ParkingRenderer("rgb_array", c.render_width, c.render_height)
        k = self.batch.state.kin[self.render_index]
        path = ep.plan.path
        reference = None if path is None else np.stack([path.x, path.y], axis=1)
        return self._renderer.render(
            ep.scene,
            np.array([k[X], k[Y], k[HEADING]]),
            float(k[STEER]),
            reference_xy=reference,
            vehicle=ep.plant_vehicle,
        )

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class ResetInfos(Sequence[dict[str, Any]]):
    """SB3's ``VecEnv.reset_infos`` of batched scenes: entry i is what a single env's ``reset``
    returned in its info for scene i's current episode (``{}`` before its first reset), built
    when first read after each reset, so an autoreset builds no info nobody reads."""

    def __init__(self, scenes: BatchedScenes) -> None:
        self._scenes = scenes
        self._infos: list[dict[str, Any] | None] = [{} for _ in range(scenes.n)]

    def restarted(self, scenes: Iterable[int]) -> None:
        """Scenes ``scenes`` started new episodes: their infos are those of the new ones."""
        for i in scenes:
            self._infos[i] = None

    def __len__(self) -> int:
        return len(self._infos)

    @overload
    def __getitem__(self, i: int) -> dict[str, Any]: ...
    @overload
    def __getitem__(self, i: slice) -> list[dict[str, Any]]: ...
    def __getitem__(self, i: int | slice) -> dict[str, Any] | list[dict[str, Any]]:
        if isinstance(i, slice):
            return [self[j] for j in range(len(self))[i]]
        info = self._infos[i]
        if info is None:
            info = self._infos[i] = self._scenes.reset_info(range(len(self))[i])
        return info

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or isinstance(other, str):
            return NotImplemented
        return list(self) == list(other)

    __hash__ = None  # type: ignore[assignment]  # mutable, as the list it stands for

    def __repr__(self) -> str:
        return repr(list(self))


class ParkingVecEnv(VecEnv):
    """SB3 ``VecEnv`` over N batched scenes (see the module docstring).

    ``render_index`` picks the scene that ``render()`` draws.
    """

    def __init__(
        self,
        env_id: str = FREE_ID,
        num_envs: int = 64,
        config: dict[str, Any] | None = None,
        render_mode: str | None = None,
        render_index: int = 0,
        plan_bank: PlanBank | None = None,
    ) -> None:
        self.scenes = BatchedScenes(env_id, num_envs, config, render_mode, render_index, plan_bank)
        self.render_mode = render_mode
        self._actions: np.ndarray | None = None
        super().__init__(num_envs, self.scenes.observation_space, self.scenes.action_space)
        # SB3's list of each scene's last reset info, as a sequence that builds them when read
        self.reset_infos: ResetInfos = ResetInfos(self.scenes)  # type: ignore[assignment]
        self.metadata: dict[str, Any] = {
            "render_modes": ["rgb_array"],
            "autoreset_mode": AutoresetMode.SAME_STEP,
        }

    def reset(self) -> np.ndarray:
        options = self._options if any(self._options) else None
        obs = self.scenes.reset(list(self._seeds), options)
        self.reset_infos.restarted(range(self.num_envs))
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        if self._actions is None:
            raise RuntimeError("step_async must be called before step_wait")
        obs, out, infos, final = self.scenes.step(self._actions)
        dones = out.terminated | out.truncated
        ended = np.flatnonzero(dones).tolist()
        if ended:
            time_limit = (out.truncated & ~out.terminated).tolist()
            for i in ended:
                infos[i]["terminal_observation"] = final[i]
                infos[i]["TimeLimit.truncated"] = time_limit[i]
            self.reset_infos.restarted(ended)  # as DummyVecEnv after an autoreset
        return obs, out.reward.astype(np.float32), dones, infos

    @property
    def render_index(self) -> int:
        return self.scenes.render_index

    def close(self) -> None:
        self.scenes.close()

    def set_start_share(self, low: float, high: float) -> None:
        """See :meth:`BatchedScenes.set_start_share` (all scenes share one config)."""
        self.scenes.set_start_share(low, high)

    def set_episode_limit(self, steps: int) -> None:
        """See :meth:`BatchedScenes.set_episode_limit`."""
        self.scenes.set_episode_limit(steps)

    def set_reward_weights(self, weights: Mapping[str, float]) -> None:
        """See :meth:`BatchedScenes.set_reward_weights`."""
        self.scenes.set_reward_weights(weights)

    @property
    def reward_weights(self) -> RewardWeights:
        """The training reward's weights now."""
        return self.scenes.config.reward

    def use_plan_bank(self, bank: PlanBank | None) -> None:
        """See :meth:`BatchedScenes.use_plan_bank`."""
        self.scenes.use_plan_bank(bank)

    def get_images(self) -> list[np.ndarray | None]:
        """The frame of the chosen scene only (``render_index``): drawing every scene of a large
        batch would cost more than stepping it."""
        return [self.scenes.frame()]

    def render(self, mode: str | None = None) -> np.ndarray | None:
        return self.scenes.frame()

    # The scenes share one object: attributes are those of the batch, the same for all.
    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        if attr_name == "render_mode":
            return [self.render_mode] * len(list(self._get_indices(indices)))
        value = getattr(self.scenes, attr_name)
        return [value] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        raise AttributeError(f"attribute {attr_name!r} of batched scenes cannot be set per scene")

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **kwargs: Any
    ) -> list[Any]:
        raise AttributeError(f"batched scenes have no per-scene method {method_name!r}")

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False] * len(list(self._get_indices(indices)))


class ParkingVectorEnv(VectorEnv):
    """Gymnasium ``VectorEnv`` over N batched scenes (see the module docstring)."""

    def __init__(
        self,
        env_id: str = FREE_ID,
        num_envs: int = 64,
        config: dict[str, Any] | None = None,
        render_mode: str | None = None,
        render_index: int = 0,
        plan_bank: PlanBank | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
    ) -> None:
        self.autoreset_mode = autoreset_mode_of(autoreset_mode)
        self.scenes = BatchedScenes(env_id, num_envs, config, render_mode, render_index, plan_bank)
        self.num_envs = num_envs
        # next-step mode: the scenes whose episode ended at the last step, restarted at this one
        self._pending = np.zeros(num_envs, dtype=bool)
        self.single_observation_space = self.scenes.observation_space
        self.single_action_space = self.scenes.action_space
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.metadata = {"render_modes": ["rgb_array"], "autoreset_mode": self.autoreset_mode}
        self.render_mode = render_mode

    @property
    def spec(self) -> EnvSpec | None:
        """The spec ``gym.make_vec`` set, with ``max_episode_steps`` the scenes' episode limit
        (a curriculum's :meth:`BatchedScenes.set_episode_limit` included)."""
        limit = self.scenes.batch.task.max_episode_steps
        return with_episode_limit(self.__dict__.get("_spec"), limit)

    @spec.setter
    def spec(self, spec: EnvSpec | None) -> None:
        self.__dict__["_spec"] = spec

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        seeds: list[int | None]
        if isinstance(seed, list):
            seeds = list(seed)
        elif seed is None:
            seeds = [None] * self.num_envs
        else:
            seeds = [seed + i for i in range(self.num_envs)]
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed list must have {self.num_envs} entries, got {len(seeds)}")
        per_scene = [dict(options)] * self.num_envs if options else None
        obs = self.scenes.reset(seeds, per_scene)
        self._pending[:] = False
        infos: dict[str, Any] = {}
        for i in range(self.num_envs):
            infos = self._add_info(infos, {"is_success": False, **self.scenes.reset_info(i)}, i)
        return obs, infos

    def step(self, actions: Any) -> tuple[np.ndarray, Any, Any, Any, dict[str, Any]]:
        """One step of every scene; infos in gymnasium's layout (dict of arrays with ``_key``
        masks), as ``SyncVectorEnv`` in the same autoreset mode gives them. Same step: a scene
        whose episode ended has ``final_obs`` and ``final_info`` and, at top level, its new
        episode's reset info. Next step: an ended scene has its episode's info at top level;
        at the next step it ignores its action, restarts (reward 0, not terminated or
        truncated) and has the reset info."""
        obs, out, infos, _ = self._step(actions)
        return obs, out.reward, out.terminated, out.truncated, infos

    def _final_observation(self, row: np.ndarray) -> Any:
        """What ``infos["final_obs"][i]`` holds for an ended scene's last observation row."""
        return row

    def _step_flags(self, last: np.ndarray) -> dict[str, np.ndarray]:
        """Per-scene flags of this id's step infos from each scene's last observation rows
        (none here; the goal ids: ``stopped``)."""
        return {}

    def _step(self, actions: Any) -> tuple[np.ndarray, BatchStep, dict[str, Any], np.ndarray]:
        """The scenes' step in the autoreset mode (restarted scenes: reward 0, not ended) with
        the infos in gymnasium's layout, and each scene's last observation of the step (same
        step mode: an ended scene's final observation, not its next episode's first)."""
        same_step = self.autoreset_mode is AutoresetMode.SAME_STEP
        obs, out, scene_infos, final = self.scenes.step(actions, autoreset=same_step)
        done = out.terminated | out.truncated
        if same_step:
            restarted = done
        else:
            # The pending scenes took a step past their episode's end: drop it, restart them.
            restarted = self._pending.copy()
            if restarted.any():
                self.scenes.restart(np.flatnonzero(restarted), obs)
                out = replace(
                    out,
                    reward=np.where(restarted, 0.0, out.reward),
                    terminated=out.terminated & ~restarted,
                    truncated=out.truncated & ~restarted,
                )
                done = done & ~restarted
            self._pending = done.copy()
        everyone = ~restarted
        infos: dict[str, Any] = {
            "is_success": out.success & everyone,
            "_is_success": np.ones(self.num_envs, dtype=bool),
            "collided": out.collided.copy(),
            "_collided": everyone.copy(),
        }
        last = np.where(done[:, None], final, obs) if same_step and done.any() else obs
        flags = self._step_flags(last)
        for key, values in flags.items():
            infos[key], infos[f"_{key}"] = values, everyone.copy()
            per_scene = values.tolist() if values.ndim == 1 else list(values.copy())
            for info, value in zip(scene_infos, per_scene, strict=True):
                info[key] = value
        if out.expert_action is not None and out.residual_clipped is not None:
            infos.update(
                expert_action=out.expert_action.copy(),
                _expert_action=everyone.copy(),
                residual_clipped=out.residual_clipped.copy(),
                _residual_clipped=everyone.copy(),
            )
        for i in np.flatnonzero(done).tolist():
            if same_step:
                ended = {
                    "final_obs": self._final_observation(final[i]),
                    "final_info": scene_infos[i],
                }
            else:
                ended = scene_infos[i]  # the episode's metrics at top level
            infos = self._add_info(infos, ended, i)
        for i in np.flatnonzero(restarted).tolist():
            infos = self._add_info(infos, self.scenes.reset_info(i), i)
        if not everyone.any():  # no scene stepped on: no step entries (as SyncVectorEnv)
            for key in ("collided", "expert_action", "residual_clipped", *flags):
                infos.pop(key, None)
                infos.pop(f"_{key}", None)
        return obs, out, infos, last

    @property
    def render_index(self) -> int:
        return self.scenes.render_index

    def render(self) -> Any:
        return None if self.render_mode is None else self.scenes.frame()

    def close_extras(self, **kwargs: Any) -> None:
        # gymnasium's __del__ closes an env whose construction raised: it may have no scenes
        scenes = self.__dict__.get("scenes")
        if scenes is not None:
            scenes.close()


class ParkingGoalVectorEnv(ParkingVectorEnv):
    """Gymnasium ``VectorEnv`` of a goal-conditioned id (``Dict`` observations and the goal
    reward of :mod:`park_env.envs.parallel_parking_goal`) over the batched scenes of its
    underlying id: scene i replays the single goal env as :class:`ParkingVectorEnv` does."""

    def __init__(
        self,
        env_id: str = GOAL_ID,
        num_envs: int = 64,
        config: dict[str, Any] | None = None,
        render_mode: str | None = None,
        render_index: int = 0,
        plan_bank: PlanBank | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
    ) -> None:
        if env_id not in GOAL_BASES:
            raise ValueError(f"no goal-conditioned {env_id!r}; choose one of {sorted(GOAL_BASES)}")
        super().__init__(
            GOAL_BASES[env_id],
            num_envs,
            config,
            render_mode,
            render_index,
            plan_bank,
            autoreset_mode,
        )
        self.env_id = env_id
        self.single_observation_space = goal_observation_space(self.scenes.observation_space)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self._reward_params = goal_reward_params(self.scenes.batch.task)
        self._achieved = np.zeros((num_envs, GOAL_SIZE))  # each scene's pose before the step

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        obs, infos = super().reset(seed=seed, options=options)
        goal_obs = goal_observation(obs)
        self._achieved = goal_obs["achieved_goal"].astype(float)
        return goal_obs, infos

    def step(self, actions: Any) -> tuple[Any, Any, Any, Any, dict[str, Any]]:
        restarting = self._pending.copy()  # next-step mode: the scenes this step restarts
        previous = self._achieved
        obs, out, infos, last = self._step(actions)
        # An ended scene's reward is that of its last observation, not its next episode's.
        goal = goal_observation(last)
        reward = goal_reward(
            goal["achieved_goal"],
            goal["desired_goal"],
            out.collided,
            stopped(last, self.scenes.batch.task),
            self._reward_params,
            previous,
        )
        reward = np.where(restarting, 0.0, reward)
        goal_obs = goal_observation(obs)
        self._achieved = goal_obs["achieved_goal"].astype(float)
        return goal_obs, reward, out.terminated, out.truncated, infos

    def _final_observation(self, row: np.ndarray) -> Any:
        return goal_observation(row)

    def _step_flags(self, last: np.ndarray) -> dict[str, np.ndarray]:
        return {
            "stopped": stopped(last, self.scenes.batch.task),
            "previous_achieved_goal": self._achieved.copy(),
        }


def make_vector_env(
    env_id: str,
    num_envs: int = 1,
    autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
    max_episode_steps: int | None = None,
    **kwargs: Any,
) -> ParkingVectorEnv:
    """The batched gymnasium vector env of any registered id, what ``gym.make_vec`` builds:
    by default in gymnasium's default autoreset mode (next step, as ``SyncVectorEnv``), which
    every wrapper of ``gymnasium.wrappers.vector`` accepts; ``kwargs`` are those of
    :class:`ParkingVectorEnv` (``config``, ``render_mode``, ``render_index``, ``plan_bank``).
    ``max_episode_steps`` (what ``gym.make_vec`` passes from a spec that has it, e.g. an env's
    own ``spec``) is the config's, which must not say otherwise."""
    if max_episode_steps is not None:
        config = dict(kwargs.get("config") or {})
        given = config.setdefault("max_episode_steps", max_episode_steps)
        if given != max_episode_steps:
            raise ValueError(
                f"max_episode_steps={max_episode_steps!r} disagrees with "
                f"config['max_episode_steps']={given!r}"
            )
        kwargs["config"] = config
    cls = ParkingGoalVectorEnv if env_id in GOAL_BASES else ParkingVectorEnv
    return cls(env_id, num_envs, autoreset_mode=autoreset_mode, **kwargs)


# The ids' vector entry points (``park_env.VECTOR_ENTRY_POINTS``): gymnasium calls them with
# ``num_envs`` and make_vec's keyword arguments.
def free_vector_env(num_envs: int = 1, **kwargs: Any) -> ParkingVectorEnv:
    return make_vector_env(FREE_ID, num_envs, **kwargs)


def track_vector_env(num_envs: int = 1, **kwargs: Any) -> ParkingVectorEnv:
    return make_vector_env(TRACK_ID, num_envs, **kwargs)


def residual_vector_env(num_envs: int = 1, **kwargs: Any) -> ParkingVectorEnv:
    return make_vector_env(RESIDUAL_ID, num_envs, **kwargs)


def goal_vector_env(num_envs: int = 1, **kwargs: Any) -> ParkingVectorEnv:
    return make_vector_env(GOAL_ID, num_envs, **kwargs)


def track_goal_vector_env(num_envs: int = 1, **kwargs: Any) -> ParkingVectorEnv:
    return make_vector_env(TRACK_GOAL_ID, num_envs, **kwargs)
