"""The batched vector envs against the single envs they batch.

``ParkingVecEnv`` (SB3) and ``ParkingVectorEnv`` (gymnasium) step N scenes in one
``ParkingBatch``; scene i must replay exactly what a single env does after ``reset(seed=s_i)``
once and ``reset()`` after every episode: observations, rewards, episode ends, final
observations and end-of-episode metrics. Also: per-scene seeding, the infos, SB3 training and
its wrappers, rendering one chosen scene, and bad input.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from typing import Any, cast

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import park_env  # noqa: F401  (registers the env ids)
from park_env.envs.parallel_parking import ParallelParkingEnv
from park_env.envs.vector import ParkingVecEnv, ParkingVectorEnv
from park_env.viz.render import EGO, PARKED

FREE = "park_env/ParallelParking-v0"
TRACK = "park_env/ParallelParkingTrack-v0"
RESIDUAL = "park_env/ParallelParkingResidual-v0"
BATCHED_IDS = (FREE, TRACK, RESIDUAL)
SUITES = ("standard", "disturbed")
SEED = 100
CONTRACT_METRICS = (
    "success",
    "collision",
    "time",
    "stops",
    "dry_steer",
    "max_curv_rate",
    "steer_rate_sat",
    "track_err",
    "final_err",
    "path_length",
)
SB3_EXTRAS = {"terminal_observation", "TimeLimit.truncated"}


# -- actions -------------------------------------------------------------------------------------
def uniform_actions(rng: np.random.Generator, steps: int, n: int) -> np.ndarray:
    return rng.uniform(-1.0, 1.0, (steps, n, 2)).astype(np.float32)


def steady_actions(rng: np.random.Generator, steps: int, n: int) -> np.ndarray:
    """Random actions with a per-scene sign of speed and steering, so that the fast ``car``
    preset runs into obstacles at different steps in different scenes (staggered autoresets)."""
    speed_sign = np.where(np.arange(n) % 2 == 0, -1.0, 1.0)
    steer_sign = np.where(np.arange(n) % 3 == 0, -1.0, 1.0)
    a = np.empty((steps, n, 2))
    a[..., 0] = speed_sign * rng.uniform(0.6, 1.0, (steps, n))
    a[..., 1] = steer_sign * rng.uniform(0.0, 1.0, (steps, n))
    return a.astype(np.float32)


def zero_actions(rng: np.random.Generator, steps: int, n: int) -> np.ndarray:
    return np.zeros((steps, n, 2), dtype=np.float32)


ACTIONS: dict[str, Callable[[np.random.Generator, int, int], np.ndarray]] = {
    "uniform": uniform_actions,
    "steady": steady_actions,
    "zero": zero_actions,
}


@dataclass(frozen=True)
class Case:
    env_id: str
    config: tuple[tuple[str, Any], ...]
    actions: str
    n: int = 4
    steps: int = 90

    @property
    def cfg(self) -> dict[str, Any]:
        return dict(self.config)

    def action_array(self) -> np.ndarray:
        return ACTIONS[self.actions](np.random.default_rng(7), self.steps, self.n)

    def __str__(self) -> str:
        cfg = ",".join(f"{k}={v}" for k, v in self.config)
        return f"{self.env_id.split('/')[1]}[{cfg}]-{self.actions}"


def _cases() -> list[Case]:
    cases = []
    for env_id in BATCHED_IDS:
        for suite in SUITES:
            # The same episode limit everywhere: every scene ends together at steps 40 and 80.
            cases.append(Case(env_id, (("max_episode_steps", 40), ("suite", suite)), "uniform"))
            # The fast preset collides at staggered steps: scenes autoreset one by one. The
            # residual's full authority (2) lets it override the expert into the obstacles.
            cfg: tuple[tuple[str, Any], ...] = (
                ("max_episode_steps", 40),
                ("suite", suite),
                ("vehicle", "car"),
            )
            if env_id == RESIDUAL:
                cfg += (("residual_bound", 2.0),)
            cases.append(Case(env_id, cfg, "steady"))
    # The expert alone parks: successes at different steps, with their final errors.
    cases.append(Case(RESIDUAL, (("vehicle", "car"),), "zero", n=3, steps=290))
    return cases


CASES = _cases()


# -- the reference: N independent single envs ----------------------------------------------------
@dataclass
class Rollout:
    reset_obs: np.ndarray
    reset_episodes: list[dict[str, Any]]
    obs: list[np.ndarray] = field(default_factory=list)  # after autoreset, (N, D) per step
    reward: list[np.ndarray] = field(default_factory=list)
    terminated: list[np.ndarray] = field(default_factory=list)
    truncated: list[np.ndarray] = field(default_factory=list)
    infos: list[list[dict[str, Any]]] = field(default_factory=list)
    final_obs: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)  # (step, scene)

    @property
    def ends(self) -> list[tuple[int, int]]:
        return sorted(self.final_obs)


@cache
def single_rollout(case: Case) -> Rollout:
    envs = [gym.make(case.env_id, config=case.cfg) for _ in range(case.n)]
    resets = [env.reset(seed=SEED + i) for i, env in enumerate(envs)]
    out = Rollout(np.stack([o for o, _ in resets]), [info["episode_spec"] for _, info in resets])
    for t, actions in enumerate(case.action_array()):
        obs, rewards, terms, truncs, infos = [], [], [], [], []
        for i, (env, a) in enumerate(zip(envs, actions, strict=True)):
            o, r, term, trunc, info = env.step(a)
            if term or trunc:
                out.final_obs[(t, i)] = o
                o, _ = env.reset()
            obs.append(o)
            rewards.append(r)
            terms.append(term)
            truncs.append(trunc)
            infos.append(info)
        out.obs.append(np.stack(obs))
        out.reward.append(np.array(rewards))
        out.terminated.append(np.array(terms))
        out.truncated.append(np.array(truncs))
        out.infos.append(infos)
    for env in envs:
        env.close()
    return out


def assert_same_info(expected: dict[str, Any], got: dict[str, Any], where: str) -> None:
    assert set(expected) <= set(got), f"{where}: missing {set(expected) - set(got)}"
    for key, value in expected.items():
        if isinstance(value, dict):
            assert_same_info(value, got[key], f"{where}[{key!r}]")
        elif isinstance(value, np.ndarray):
            np.testing.assert_array_equal(got[key], value, err_msg=f"{where}[{key!r}]")
        else:
            assert got[key] == value, f"{where}[{key!r}]: {got[key]!r} != {value!r}"


def unbatched(infos: dict[str, Any], i: int) -> dict[str, Any]:
    """Scene i's entries of a gymnasium vector info dict (arrays with ``_key`` masks)."""
    out = {}
    for key, value in infos.items():
        if key.startswith("_"):
            continue
        mask = infos.get(f"_{key}")
        if mask is not None and not mask[i]:
            continue
        out[key] = unbatched(value, i) if isinstance(value, dict) else value[i]
    return out


def scene_final_info(infos: dict[str, Any], i: int) -> dict[str, Any]:
    return unbatched(infos["final_info"], i)


# -- equivalence -------------------------------------------------------------------------------
def test_cases_cover_staggered_and_simultaneous_ends_and_every_outcome():
    outcomes = set()
    for case in CASES:
        r = single_rollout(case)
        per_step = np.sum(np.array(r.terminated) | np.array(r.truncated), axis=1)
        if case.actions == "uniform":  # every scene ends at once, at the limit
            assert np.flatnonzero(per_step).tolist() == [39, 79], case
            assert set(per_step[per_step > 0].tolist()) == {case.n}, case
        else:  # some scenes autoreset while the others drive on
            assert np.any((per_step > 0) & (per_step < case.n)), case
        for t, i in r.ends:
            info = r.infos[t][i]
            outcomes.add("success" if info["success"] else "collision" if info["collision"] else "")
            outcomes.add("truncated" if r.truncated[t][i] else "terminated")
    assert outcomes == {"success", "collision", "", "truncated", "terminated"}


@pytest.mark.parametrize("case", CASES, ids=str)
def test_sb3_vec_env_replays_the_single_envs(case):
    expected = single_rollout(case)
    venv = ParkingVecEnv(case.env_id, case.n, case.cfg)
    assert venv.seed(SEED) == [SEED + i for i in range(case.n)]
    np.testing.assert_array_equal(venv.reset(), expected.reset_obs)
    assert [info["episode_spec"] for info in venv.reset_infos] == expected.reset_episodes
    for t, actions in enumerate(case.action_array()):
        obs, reward, done, infos = venv.step(actions)
        np.testing.assert_array_equal(obs, expected.obs[t], err_msg=f"step {t}")
        assert reward.dtype == np.float32 and done.dtype == np.bool_
        np.testing.assert_array_equal(reward, expected.reward[t].astype(np.float32))
        np.testing.assert_array_equal(done, expected.terminated[t] | expected.truncated[t])
        for i, info in enumerate(infos):
            assert_same_info(expected.infos[t][i], info, f"step {t} scene {i}")
            if done[i]:
                assert set(info) == set(expected.infos[t][i]) | SB3_EXTRAS
                np.testing.assert_array_equal(
                    info["terminal_observation"], expected.final_obs[(t, i)]
                )
                time_limit = expected.truncated[t][i] and not expected.terminated[t][i]
                assert info["TimeLimit.truncated"] == time_limit
            else:
                assert not SB3_EXTRAS & set(info)
    venv.close()


@pytest.mark.parametrize("case", CASES, ids=str)
def test_gymnasium_vector_env_replays_the_single_envs(case):
    expected = single_rollout(case)
    venv = ParkingVectorEnv(case.env_id, case.n, case.cfg)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    obs, _ = venv.reset(seed=SEED)
    np.testing.assert_array_equal(obs, expected.reset_obs)
    for t, actions in enumerate(case.action_array()):
        obs, reward, terminated, truncated, infos = venv.step(actions)
        assert venv.observation_space.contains(obs)
        np.testing.assert_array_equal(obs, expected.obs[t], err_msg=f"step {t}")
        np.testing.assert_array_equal(reward, expected.reward[t])
        np.testing.assert_array_equal(terminated, expected.terminated[t])
        np.testing.assert_array_equal(truncated, expected.truncated[t])
        ended = terminated | truncated
        if not ended.any():
            assert "final_obs" not in infos and "final_info" not in infos
            continue
        np.testing.assert_array_equal(infos["_final_obs"], ended)
        np.testing.assert_array_equal(infos["_final_info"], ended)
        for i in np.flatnonzero(ended).tolist():
            np.testing.assert_array_equal(infos["final_obs"][i], expected.final_obs[(t, i)])
            assert_same_info(expected.infos[t][i], scene_final_info(infos, i), f"step {t} {i}")
    venv.close()


def assert_same_vector_info(expected: dict[str, Any], got: dict[str, Any], where: str) -> None:
    """gymnasium vector infos: the same keys and masks, the same values where a mask is set
    (entries outside a mask carry no meaning)."""
    assert set(got) == set(expected), f"{where}: {sorted(set(got) ^ set(expected))}"
    for key, value in expected.items():
        if isinstance(value, dict):
            assert_same_vector_info(value, got[key], f"{where}[{key!r}]")
            continue
        want, have = np.asarray(value), np.asarray(got[key])
        assert have.shape == want.shape and have.dtype == want.dtype, f"{where}[{key!r}]"
        if key.startswith("_"):
            np.testing.assert_array_equal(have, want, err_msg=f"{where}[{key!r}]")
            continue
        mask = np.asarray(expected.get(f"_{key}", np.ones(len(want), dtype=bool)))
        for i in np.flatnonzero(mask).tolist():
            if key == "plan":  # a plan is a scene's: same scene, same path
                assert have[i].scene == want[i].scene, f"{where}[{key!r}][{i}]"
                np.testing.assert_array_equal(have[i].path.x, want[i].path.x)
            else:
                np.testing.assert_equal(have[i], want[i], err_msg=f"{where}[{key!r}][{i}]")


LAYOUT_CASES = [c for c in CASES if c.actions == "zero" or "steady" in c.actions][::3]


@pytest.mark.parametrize("case", LAYOUT_CASES, ids=str)
def test_gymnasium_vector_env_infos_are_those_of_sync_vector_env(case):
    # gymnasium's own same-step vector env over the single envs gives the reference layout:
    # dict of arrays with `_key` masks, final_obs / final_info of the ended scenes, and at top
    # level the reset info of their new episodes.
    sync = SyncVectorEnv(
        [lambda: gym.make(case.env_id, config=case.cfg)] * case.n,
        autoreset_mode=AutoresetMode.SAME_STEP,
    )
    ours = ParkingVectorEnv(case.env_id, case.n, case.cfg)
    assert_same_vector_info(sync.reset(seed=SEED)[1], ours.reset(seed=SEED)[1], "reset")
    ended = 0
    for t, actions in enumerate(case.action_array()):
        expected, got = sync.step(actions)[-1], ours.step(actions)[-1]
        assert_same_vector_info(expected, got, f"step {t}")
        ended += int(np.sum(expected.get("_final_info", 0)))
    assert ended == len(single_rollout(case).ends)
    sync.close()


# -- seeding -------------------------------------------------------------------------------------
def rollout(venv: ParkingVecEnv, seed: int, steps: int = 30) -> list[np.ndarray]:
    venv.seed(seed)
    out = [np.asarray(venv.reset())]
    rng = np.random.default_rng(0)
    for actions in uniform_actions(rng, steps, venv.num_envs):
        obs, reward, done, _ = venv.step(actions)
        out += [np.asarray(obs), reward, done]
    return out


def test_different_seeds_give_different_scenes():
    venv = ParkingVecEnv(FREE, 4, {"max_episode_steps": 10})
    venv.seed(SEED)
    obs = venv.reset()
    scenes = [info["episode_spec"]["scene"] for info in venv.reset_infos]
    assert all(a != b for i, a in enumerate(scenes) for b in scenes[i + 1 :])
    assert len(np.unique(obs, axis=0)) == 4
    venv.seed(SEED + 4)  # seeds 104..107: none of the scenes above
    venv.reset()
    later = {str(i["episode_spec"]["scene"]) for i in venv.reset_infos}
    assert not {str(s) for s in scenes} & later


def test_same_seeds_give_identical_rollouts_twice():
    cfg = {"max_episode_steps": 10}  # three autoresets within the rollout
    first = rollout(ParkingVecEnv(FREE, 3, cfg), SEED)
    venv = ParkingVecEnv(FREE, 3, cfg)
    for again in (rollout(venv, SEED), rollout(venv, SEED)):  # a fresh env and a re-seeded one
        assert len(again) == len(first)
        for a, b in zip(first, again, strict=True):
            np.testing.assert_array_equal(a, b)
    other = rollout(venv, SEED + 1)
    assert not np.array_equal(other[0], first[0])


def test_unseeded_reset_continues_each_scenes_generator():
    # Like a single env: reset(seed=s) once, then reset() draws the next episode.
    venv = ParkingVecEnv(FREE, 2)
    venv.seed(SEED)
    venv.reset()
    venv.reset()
    for i in range(2):
        env = gym.make(FREE)
        env.reset(seed=SEED + i)
        assert venv.reset_infos[i]["episode_spec"] == env.reset()[1]["episode_spec"]


def test_gymnasium_seeds_int_list_and_none():
    venv = ParkingVectorEnv(FREE, 3)
    by_int, _ = venv.reset(seed=SEED)
    by_list, _ = venv.reset(seed=[SEED, SEED + 1, SEED + 2])
    np.testing.assert_array_equal(by_int, by_list)
    mixed, _ = venv.reset(seed=[None, SEED + 1, None])  # unseeded scenes draw on
    np.testing.assert_array_equal(mixed[1], by_list[1])
    assert not np.array_equal(mixed[0], by_list[0])
    with pytest.raises(ValueError, match="3 entries"):
        venv.reset(seed=[1, 2])


@pytest.mark.parametrize("cls", [ParkingVecEnv, ParkingVectorEnv])
def test_reset_options_replay_a_given_episode_in_every_scene(cls):
    single = gym.make(TRACK)
    expected, info = single.reset(seed=SEED)
    episode = cast(ParallelParkingEnv, single.unwrapped).episode
    venv = cls(TRACK, 3)
    if isinstance(venv, ParkingVecEnv):
        venv.seed(SEED + 50)
        venv.set_options({"episode": episode})
        obs = venv.reset()
        assert all(i["episode_spec"] == info["episode_spec"] for i in venv.reset_infos)
        again = venv.reset()  # options apply to one reset only
    else:
        obs, _ = venv.reset(seed=SEED + 50, options={"episode": episode})
        again, _ = venv.reset()
    np.testing.assert_array_equal(obs, np.stack([expected] * 3))
    assert not np.array_equal(again[0], expected)
    with pytest.raises(ValueError, match="bogus"):
        if isinstance(venv, ParkingVecEnv):
            venv.set_options({"bogus": 1})
            venv.reset()
        else:
            venv.reset(options={"bogus": 1})


def test_sb3_reset_infos_follow_autoresets_as_in_dummy_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    cfg = {"max_episode_steps": 3}
    dummy = DummyVecEnv([lambda: gym.make(FREE, config=cfg)] * 2)
    ours = ParkingVecEnv(FREE, 2, cfg)
    for venv in (dummy, ours):
        venv.seed(SEED)
        venv.reset()
    first = dummy.reset_infos[0]["episode_spec"]
    for actions in np.zeros((3, 2, 2)):
        dummy.step(actions)
        ours.step(actions)
    assert dummy.reset_infos[0]["episode_spec"] != first  # every scene autoreset at step 3
    for i in range(2):
        assert ours.reset_infos[i]["episode_spec"] == dummy.reset_infos[i]["episode_spec"], i


# -- infos ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("env_id", BATCHED_IDS)
def test_info_at_episode_end_has_the_single_envs_metric_keys(env_id):
    # Scene 0 reverses on full lock into the car behind (collision), scene 1 stands still until
    # the episode limit (truncation).
    cfg = {"max_episode_steps": 40, "vehicle": "car"}
    if env_id == RESIDUAL:
        cfg["residual_bound"] = 2.0
    venv = ParkingVecEnv(env_id, 2, cfg)
    venv.seed(SEED)
    venv.reset()
    single = gym.make(env_id, config=cfg)
    single.reset(seed=SEED + 1)
    seen: dict[int, dict[str, Any]] = {}
    for _ in range(40):
        stand_still = np.zeros(2)
        if env_id == RESIDUAL:  # cancel the expert's command: r = -a_expert / residual_bound
            stand_still = -venv.scenes.batch.expert_action[1] / 2.0
        _, _, done, infos = venv.step(np.array([[-1.0, -1.0], stand_still]))
        _, _, term, trunc, single_info = single.step(stand_still)
        for i in np.flatnonzero(done).tolist():
            seen.setdefault(i, infos[i])
    assert (term, trunc) == (False, True)
    assert set(seen) == {0, 1}
    for info in seen.values():
        assert set(CONTRACT_METRICS) <= set(info)
        assert set(info) == set(single_info) | SB3_EXTRAS
    assert seen[0]["collision"] and seen[0]["TimeLimit.truncated"] is False
    assert not seen[1]["collision"] and seen[1]["TimeLimit.truncated"] is True
    assert set(seen[0]["track_err"]) == {"max", "rms"}
    assert set(seen[0]["final_err"]) == {"long", "lat", "heading"}


# -- SB3 -----------------------------------------------------------------------------------------
def test_sb3_ppo_trains_on_it_directly_and_under_vec_monitor_and_vec_normalize():
    from stable_baselines3 import PPO
    from stable_baselines3.common.running_mean_std import RunningMeanStd
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    cfg = {"max_episode_steps": 16}
    model = PPO("MlpPolicy", ParkingVecEnv(FREE, 8, cfg), n_steps=32, batch_size=64, seed=0)
    model.learn(256)
    assert model.num_timesteps == 256

    venv = ParkingVecEnv(FREE, 8, cfg)
    venv.seed(SEED)
    wrapped = VecNormalize(VecMonitor(venv))
    model = PPO("MlpPolicy", wrapped, n_steps=32, batch_size=64, seed=0)
    model.learn(256)
    assert model.num_timesteps == 256
    # VecMonitor saw the 16-step episodes end (2 per scene per rollout of 32 steps).
    assert model.ep_info_buffer is not None
    lengths = [ep["l"] for ep in model.ep_info_buffer]
    assert len(lengths) == 16 and set(lengths) == {16}
    assert isinstance(wrapped.obs_rms, RunningMeanStd) and wrapped.obs_rms.count > 256
    obs = np.asarray(wrapped.reset())
    assert abs(float(obs.mean())) < 5.0 and np.all(np.isfinite(obs))


# -- rendering -----------------------------------------------------------------------------------
@pytest.mark.parametrize("cls", [ParkingVecEnv, ParkingVectorEnv])
def test_render_draws_the_chosen_scene(cls):
    venv = cls(FREE, 3, render_mode="rgb_array", render_index=2)
    if isinstance(venv, ParkingVecEnv):
        venv.seed(SEED)
        venv.reset()
    else:
        venv.reset(seed=SEED)
    frame = venv.render()
    assert frame is not None and frame.shape == (300, 600, 3) and frame.dtype == np.uint8
    for colour in (EGO, PARKED):
        assert np.all(frame == colour, axis=2).sum() > 1000, colour
    single = gym.make(FREE, render_mode="rgb_array")
    single.reset(seed=SEED + 2)  # scene 2; at reset the single env's trace is one point
    np.testing.assert_array_equal(frame, np.asarray(single.render()))
    single.reset(seed=SEED)
    assert not np.array_equal(frame, np.asarray(single.render()))
    venv.close()


# -- bad input -----------------------------------------------------------------------------------
def _reset(venv: ParkingVecEnv | ParkingVectorEnv) -> None:
    if isinstance(venv, ParkingVecEnv):
        venv.seed(SEED)
        venv.reset()
    else:
        venv.reset(seed=SEED)


VEC_CLASSES = [ParkingVecEnv, ParkingVectorEnv]


@pytest.mark.parametrize("cls", VEC_CLASSES)
@pytest.mark.parametrize(
    ("actions", "match"),
    [
        (np.zeros((2, 3)), r"shape \(2, 2\), got \(2, 3\)"),
        (np.zeros(2), r"shape \(2, 2\), got \(2,\)"),
        (np.zeros((3, 2)), r"shape \(2, 2\), got \(3, 2\)"),
        (np.array([[0.0, np.nan], [0.0, 0.0]]), "finite"),
        (np.array([[0.0, 0.0], [1.5, 0.0]]), r"\[-1, 1\]"),
    ],
    ids=["cols", "flat", "rows", "nan", "range"],
)
def test_bad_actions_raise_naming_them(cls, actions, match):
    venv = cls(FREE, 2)
    _reset(venv)
    with pytest.raises(ValueError, match=match):
        venv.step(actions)


@pytest.mark.parametrize("cls", VEC_CLASSES)
@pytest.mark.parametrize("num_envs", [0, -3, 2.0, True])
def test_bad_num_envs_raises_naming_it(cls, num_envs):
    with pytest.raises(ValueError, match=f"num_envs.*got {num_envs!r}"):
        cls(FREE, num_envs)


@pytest.mark.parametrize("cls", VEC_CLASSES)
@pytest.mark.parametrize(
    "env_id", ["park_env/Nope-v0", "parking-v0", "park_env/ParallelParkingGoal-v0"]
)
def test_unknown_env_id_raises_naming_it(cls, env_id):
    with pytest.raises(ValueError, match=f"'{env_id}'"):
        cls(env_id, 2)


@pytest.mark.parametrize("cls", VEC_CLASSES)
def test_bad_config_raises_naming_the_key(cls):
    with pytest.raises(ValueError, match="bogus"):
        cls(FREE, 2, {"bogus": 1})


@pytest.mark.parametrize("cls", VEC_CLASSES)
@pytest.mark.parametrize("render_index", [-1, 2])
def test_render_index_outside_the_batch_raises(cls, render_index):
    with pytest.raises(ValueError, match="render_index"):
        cls(FREE, 2, render_mode="rgb_array", render_index=render_index)


@pytest.mark.parametrize(
    "cls",
    [
        ParkingVecEnv,
        ParkingVectorEnv,
    ],
)
def test_unsupported_render_mode_raises(cls):
    with pytest.raises(ValueError, match="render_mode"):
        cls(FREE, 2, render_mode="human")


@pytest.mark.parametrize("cls", VEC_CLASSES)
def test_step_before_reset_raises_a_clear_error(cls):
    venv = cls(FREE, 2)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step(np.zeros((2, 2)))
