"""``gym.make_vec`` on every registered id: the batched vector env, its seeding against the class
built directly (batched ids) and against ``SyncVectorEnv`` of single envs (goal ids), and the
wrappers of ``gymnasium.wrappers.vector`` on it."""

from __future__ import annotations

import inspect
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from gymnasium.wrappers import vector as vector_wrappers

import park_env
from park_env.envs.vector import GOAL_BASES, ParkingGoalVectorEnv, ParkingVectorEnv

BATCHED_IDS = [i for i in park_env.ENV_IDS if i not in GOAL_BASES]
GOAL_IDS = list(GOAL_BASES)
SEED = 300
# The fast preset with a held action per scene: collisions at staggered steps, so scenes
# autoreset one by one while others drive on; the limit ends the rest.
CONFIG = {"vehicle": "car", "max_episode_steps": 40}
STEPS = 90


def config_of(env_id: str) -> dict[str, Any]:
    # The residual's full authority (2) lets the held actions override the expert.
    extra = {"residual_bound": 2.0} if "Residual" in env_id else {}
    return {**CONFIG, **extra}


def staggered_actions(n: int, steps: int = STEPS) -> np.ndarray:
    rng = np.random.default_rng(11)
    a = np.empty((steps, n, 2))
    a[..., 0] = np.where(np.arange(n) % 2 == 0, -1.0, 1.0) * rng.uniform(0.6, 1.0, (steps, n))
    a[..., 1] = np.where(np.arange(n) % 3 == 0, -1.0, 1.0) * rng.uniform(0.0, 1.0, (steps, n))
    return a.astype(np.float32)


def run(venv: gym.vector.VectorEnv, actions: np.ndarray) -> list[Any]:
    """Everything the env returns, reset included, step by step."""
    out: list[Any] = [venv.reset(seed=SEED)]
    for a in actions:
        out.append(venv.step(a))
    return out


def assert_same(expected: Any, got: Any, where: str) -> None:
    """Nested tuples, dicts and arrays equal entry by entry (plans: same scene, same path;
    vector infos: where their ``_key`` masks are set)."""
    if isinstance(expected, dict):
        assert set(got) == set(expected), f"{where}: {sorted(set(got) ^ set(expected))}"
        for key in expected:
            mask = expected.get(f"_{key}")
            if mask is None or isinstance(expected[key], dict):
                assert_same(expected[key], got[key], f"{where}[{key!r}]")
            else:  # a vector info entry: only where its mask is set has it a meaning
                assert_same(expected[key][mask], got[key][mask], f"{where}[{key!r}]")
    elif isinstance(expected, tuple | list):
        assert len(got) == len(expected), where
        for k, (e, g) in enumerate(zip(expected, got, strict=True)):
            assert_same(e, g, f"{where}[{k}]")
    elif isinstance(expected, np.ndarray) and expected.dtype == object:
        assert got.shape == expected.shape, where
        for k, (e, g) in enumerate(zip(expected, got, strict=True)):
            assert_same(e, g, f"{where}[{k}]")
    elif hasattr(expected, "scene") and hasattr(expected, "path"):  # a plan
        assert got.scene == expected.scene, where
        np.testing.assert_array_equal(got.path.x, expected.path.x, err_msg=where)
    else:
        np.testing.assert_array_equal(got, expected, err_msg=where)


def batched_and_sync(
    env_id: str, cfg: dict[str, Any], mode: Any, actions: np.ndarray
) -> tuple[list[Any], list[Any]]:
    """What the batched vector env and a SyncVectorEnv of single envs return for the actions."""
    n = actions.shape[1]
    batched = run(gym.make_vec(env_id, num_envs=n, config=cfg, autoreset_mode=mode), actions)
    sync = gym.make_vec(
        env_id,
        num_envs=n,
        vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": mode},
        config=cfg,
    )
    return batched, run(sync, actions)


def ends(steps: list[Any]) -> np.ndarray:
    return np.array([s[2] | s[3] for s in steps[1:]])


@pytest.mark.parametrize("env_id", list(park_env.ENV_IDS))
def test_every_id_has_a_vector_entry_point_that_make_vec_uses_by_default(env_id):
    assert gym.spec(env_id).vector_entry_point == park_env.VECTOR_ENTRY_POINTS[env_id]
    expected = ParkingGoalVectorEnv if env_id in GOAL_BASES else ParkingVectorEnv
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning, e.g. about missing autoreset metadata
        default = gym.make_vec(env_id, num_envs=3)
        explicit = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    for venv in (default, explicit):
        assert type(venv) is expected
        assert venv.num_envs == 3
        # gymnasium's default mode, as SyncVectorEnv's
        assert venv.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP
        assert venv.spec is not None and venv.spec.id == env_id
        assert venv.spec.kwargs["vectorization_mode"] == "vector_entry_point"
        single = gym.make(env_id)
        assert venv.single_observation_space == single.observation_space
        assert venv.single_action_space == single.action_space
        venv.close()
    sync = gym.make_vec(env_id, num_envs=2, vectorization_mode="sync")
    assert isinstance(sync, gym.vector.SyncVectorEnv)
    sync.close()


MODES = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)


@pytest.mark.parametrize("mode", MODES, ids=str)
@pytest.mark.parametrize("env_id", BATCHED_IDS)
def test_make_vec_replays_the_vector_class_built_directly(env_id, mode):
    n = 4
    actions = staggered_actions(n)
    cfg = config_of(env_id)
    made = run(gym.make_vec(env_id, num_envs=n, config=cfg, autoreset_mode=mode), actions)
    direct = run(ParkingVectorEnv(env_id, n, cfg, autoreset_mode=mode), actions)
    assert_same(direct, made, env_id)
    done = ends(made)
    assert np.any((done.sum(axis=1) > 0) & (done.sum(axis=1) < n))  # staggered autoresets


@pytest.mark.parametrize("mode", MODES, ids=str)
@pytest.mark.parametrize("env_id", list(park_env.ENV_IDS))
def test_make_vec_replays_sync_vector_env_of_single_envs(env_id, mode):
    n = 4
    actions = staggered_actions(n)
    batched, sync = batched_and_sync(env_id, config_of(env_id), mode, actions)
    # observations (goal ids: dicts), rewards (next step: 0 where a scene restarts; goal ids
    # in same-step mode: the goal reward of the last observation where a scene ended), episode
    # ends, and the infos (same step: final_obs and final_info; next step: the episode's
    # metrics at top level, then the reset info)
    assert_same(sync, batched, env_id)
    done = ends(batched)
    assert np.any((done.sum(axis=1) > 0) & (done.sum(axis=1) < n))


@pytest.mark.parametrize("mode", MODES, ids=str)
@pytest.mark.parametrize("env_id", list(park_env.ENV_IDS))
def test_record_episode_statistics_counts_every_episode(env_id, mode):
    n = 4
    venv = vector_wrappers.RecordEpisodeStatistics(
        gym.make_vec(env_id, num_envs=n, config=config_of(env_id), autoreset_mode=mode)
    )
    # Older wrappers count every episode as next-step autoreset does, whatever the metadata.
    wrapper_step = inspect.getsource(vector_wrappers.RecordEpisodeStatistics.step)
    counts_same_step = "SAME_STEP" in wrapper_step
    if mode is AutoresetMode.SAME_STEP and not counts_same_step:
        pytest.skip(
            f"gymnasium {gym.__version__}'s vector RecordEpisodeStatistics assumes next-step "
            "autoreset (same-step support came with Gymnasium PR #1624); make_vec's default "
            "is next step"
        )
    venv.reset(seed=SEED)
    returns, lengths = np.zeros(n), np.zeros(n, dtype=int)
    restarting = np.zeros(n, dtype=bool)  # next-step mode: a step that only restarts a scene
    recorded = 0
    for a in staggered_actions(n):
        _, reward, terminated, truncated, infos = venv.step(a)
        assert np.all(reward[restarting] == 0.0)
        returns[~restarting] += reward[~restarting]
        lengths[~restarting] += 1
        done = terminated | truncated
        if done.any():
            np.testing.assert_array_equal(infos["_episode"], done)
            np.testing.assert_allclose(infos["episode"]["r"][done], returns[done])
            np.testing.assert_array_equal(infos["episode"]["l"][done], lengths[done])
            recorded += int(done.sum())
        else:
            assert "episode" not in infos
        returns[done], lengths[done] = 0.0, 0
        restarting = done if mode is AutoresetMode.NEXT_STEP else np.zeros(n, dtype=bool)
    assert recorded == venv.episode_count >= n
    assert len(venv.length_queue) == recorded


def test_cleanrl_wrapper_stack_runs_on_it():
    # The wrappers a CleanRL-style continuous-control script puts on its vector env.
    venv: gym.vector.VectorEnv = gym.make_vec(
        "park_env/ParallelParking-v0", num_envs=3, config=CONFIG
    )
    venv = vector_wrappers.RecordEpisodeStatistics(venv)
    venv = vector_wrappers.ClipAction(venv)
    venv = vector_wrappers.NormalizeObservation(venv)
    venv = vector_wrappers.NormalizeReward(venv, gamma=0.99)
    obs, _ = venv.reset(seed=SEED)
    episodes = 0
    for a in staggered_actions(3):
        obs, reward, terminated, truncated, _ = venv.step(2.0 * a)  # ClipAction clips
        assert venv.observation_space.contains(obs.astype(np.float32))
        assert np.all(np.isfinite(reward))
        episodes += int(np.sum(terminated | truncated))
    assert episodes >= 3


def test_make_vec_passes_keyword_arguments_and_rejects_unknown_ones():
    venv = gym.make_vec(
        "park_env/ParallelParkingTrack-v0",
        num_envs=2,
        config={"suite": "disturbed"},
        render_mode="rgb_array",
    )
    venv.reset(seed=0)
    assert venv.unwrapped.scenes.config.suite == "disturbed"
    frame = venv.render()
    assert frame is not None and frame.ndim == 3
    with pytest.raises(TypeError, match="speed_limit"):
        gym.make_vec("park_env/ParallelParking-v0", num_envs=2, speed_limit=3)
    with pytest.raises(ValueError, match="num_envs"):
        gym.make_vec("park_env/ParallelParkingGoal-v0", num_envs=0)
    with pytest.raises(ValueError, match="'final'"):
        gym.make_vec("park_env/ParallelParking-v0", num_envs=2, autoreset_mode="final")
    with pytest.raises(ValueError, match="Disabled"):
        gym.make_vec("park_env/ParallelParking-v0", num_envs=2, autoreset_mode="Disabled")
    with pytest.raises(ValueError, match="no goal-conditioned"):
        ParkingGoalVectorEnv("park_env/ParallelParking-v0", 2)


@pytest.mark.parametrize("mode", MODES, ids=str)
def test_the_goal_vector_env_pays_goal_needs_stop_as_the_single_envs(mode):
    """The batched goal env's ``stopped`` infos and its goal_needs_stop rewards are those of the
    single envs, in both autoreset modes."""
    env_id, n = "park_env/ParallelParkingGoal-v0", 4
    cfg = {**config_of(env_id), "goal_needs_stop": True}
    actions = staggered_actions(n)
    actions[:, 1, 0] = 0.0  # scene 1 stands still and steers
    batched, sync = batched_and_sync(env_id, cfg, mode, actions)
    assert_same(sync, batched, env_id)
    assert any(step[4]["stopped"].any() for step in batched[1:])


@pytest.mark.parametrize("mode", MODES, ids=str)
def test_the_goal_vector_env_pays_the_progress_reward_as_the_single_envs(mode):
    """With ``goal_reward: progress`` the batched goal env's rewards and its
    ``previous_achieved_goal`` infos are those of the single envs, in both autoreset modes."""
    env_id, n = "park_env/ParallelParkingTrackGoal-v0", 4
    cfg = {**config_of(env_id), "goal_reward": "progress"}
    batched, sync = batched_and_sync(env_id, cfg, mode, staggered_actions(n))
    assert_same(sync, batched, env_id)
    assert any(np.any(step[1] > 0) for step in batched[1:])  # some steps close the distance
