"""The plan bank: banked episodes are the planner's, env rollouts are bit-identical with and
without a bank, keys change with what plans depend on, builds are atomic."""

from __future__ import annotations

import pickle
import types
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import park_env  # noqa: F401  (registers the env ids)
from park_env import plan_bank
from park_env.core.planner import Plan
from park_env.envs.turnover import FixedActionDriver
from park_env.envs.vector import ParkingVecEnv, ParkingVectorEnv, make_vector_env
from park_env.plan_bank import (
    BankedPlan,
    BankSpec,
    PlanBank,
    bank_key,
    load_or_build,
    seeded_generator,
    state_key,
)
from park_env.task.suites import EVAL_SEEDS, eval_seed, sample_episode, train_seed

SCENES = 4
FIRST_SEED = train_seed(40)
PATH_FIELDS = ("x", "y", "heading", "curvature", "s", "direction")


def small_bank(tmp_path: Path, suite: str = "standard", curriculum: bool = False) -> PlanBank:
    spec = BankSpec("romeo-4r", suite, range(FIRST_SEED, FIRST_SEED + SCENES), 3, curriculum)
    return load_or_build(spec, tmp_path, workers=1, progress=False)


def rollout(venv: ParkingVecEnv, steps: int = 90) -> list[Any]:
    """Everything a seeded rollout returns, under actions held per episode."""
    venv.seed(FIRST_SEED)
    driver = FixedActionDriver(SCENES, np.random.default_rng(3))
    record: list[Any] = [venv.reset(), [info["episode_spec"] for info in venv.reset_infos]]
    actions = driver.start()
    for _ in range(steps):
        obs, rewards, dones, infos = venv.step(actions)
        record += [obs, rewards, dones]
        for i in np.flatnonzero(dones).tolist():
            info = dict(infos[i])
            record += [info.pop("terminal_observation"), info, venv.reset_infos[i]["episode_spec"]]
            plan = venv.reset_infos[i]["plan"]
            record += [getattr(plan.path, f) for f in PATH_FIELDS] + [plan.speed]
        actions = driver.next(dones)
    return record


def assert_identical(a: list[Any], b: list[Any]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype
            np.testing.assert_array_equal(x, y)  # exact: no tolerance
        else:
            assert repr(x) == repr(y)  # infos hold arrays: compare them digit for digit


CASES = [
    ("park_env/ParallelParking-v0", "standard", {}),
    ("park_env/ParallelParkingTrack-v0", "standard", {}),
    ("park_env/ParallelParkingResidual-v0", "disturbed", {"observe_curvature_gain": True}),
    ("park_env/ParallelParkingTrack-v0", "disturbed", {"start_share": (0.3, 0.6)}),
    ("park_env/ParallelParking-v0", "standard", {"observe_parked_size": True}),
]


@pytest.mark.parametrize(("env_id", "suite", "extra"), CASES)
def test_banked_and_planned_rollouts_are_bit_identical(tmp_path, env_id, suite, extra):
    curriculum = extra.get("start_share", (0, 0))[1] > 0
    bank = small_bank(tmp_path, suite, curriculum)
    config = {"suite": suite, "max_episode_steps": 25, **extra}
    planned = rollout(ParkingVecEnv(env_id, SCENES, config))
    banked = rollout(ParkingVecEnv(env_id, SCENES, config, plan_bank=bank))
    assert_identical(planned, banked)
    # Both paths ran: episodes read from the bank, and past its 3 per scene, planned.
    assert bank.hits == 3 * SCENES and bank.misses > 0


def test_gymnasium_vector_env_draws_from_the_bank_too(tmp_path):
    bank = small_bank(tmp_path)
    seeds = list(range(FIRST_SEED, FIRST_SEED + SCENES))
    a = ParkingVectorEnv("park_env/ParallelParking-v0", SCENES)
    b = ParkingVectorEnv("park_env/ParallelParking-v0", SCENES, plan_bank=bank)
    np.testing.assert_array_equal(a.reset(seed=seeds)[0], b.reset(seed=seeds)[0])
    assert bank.hits == SCENES


def test_a_banked_plan_is_the_planners_plan_field_for_field(tmp_path):
    bank = small_bank(tmp_path)
    rng, reference = seeded_generator(FIRST_SEED), seeded_generator(FIRST_SEED)
    for _ in range(3):
        banked, planned = bank.draw(rng), sample_episode(reference, "romeo-4r", "standard")
        assert banked is not None
        assert state_key(rng) == state_key(reference)  # the generator moved on alike
        assert banked == planned  # scene, disturbance, start pose
        assert isinstance(banked.plan, BankedPlan) and isinstance(banked.plan, Plan)
        for name in (f.name for f in fields(Plan) if f.name != "timings"):
            a, b = getattr(banked.plan, name), getattr(planned.plan, name)
            assert pickle.dumps(a) == pickle.dumps(b), name  # timings are wall clock
        copied = pickle.loads(pickle.dumps(banked.plan))
        assert type(copied) is Plan and copied.delta == planned.plan.delta


def test_seeded_generator_is_gymnasiums():
    from gymnasium.utils import seeding

    for seed in (0, 7, FIRST_SEED, eval_seed(3)):
        assert state_key(seeded_generator(seed)) == state_key(seeding.np_random(seed)[0])


def test_the_bank_holds_exactly_its_seeds_streams_and_no_evaluation_scene(tmp_path):
    bank = small_bank(tmp_path)
    starts = {state_key(seeded_generator(s)) for s in bank.spec.seeds}
    assert starts <= bank.states() and len(bank) == 3 * SCENES
    rng = seeded_generator(FIRST_SEED)
    chain = set()
    for _ in range(3):
        chain.add(state_key(rng))
        sample_episode(rng, "romeo-4r", "standard")
    assert chain <= bank.states()
    # An env seeded with evaluation seeds reads nothing from a training bank: it plans its own.
    venv = ParkingVecEnv("park_env/ParallelParking-v0", SCENES, plan_bank=bank)
    venv.seed(EVAL_SEEDS[0])
    venv.reset()
    assert bank.hits == 0 and bank.misses == SCENES
    assert not {state_key(seeded_generator(eval_seed(i))) for i in range(100)} & bank.states()


def test_a_second_run_reads_the_bank_a_cold_one_builds_it(tmp_path, monkeypatch):
    spec = BankSpec("romeo-4r", "standard", range(FIRST_SEED, FIRST_SEED + 2), 2)
    first = load_or_build(spec, tmp_path, workers=2, progress=False)  # in two processes
    assert len(first) == 4

    def no_build(*args: Any, **kwargs: Any) -> None:
        raise AssertionError("a cached bank was planned again")

    monkeypatch.setattr(plan_bank, "build", no_build)
    again = load_or_build(spec, tmp_path)
    assert again.states() == first.states()


def test_a_changed_planner_or_code_gets_a_new_bank(tmp_path, monkeypatch):
    spec = BankSpec("romeo-4r", "standard", range(FIRST_SEED, FIRST_SEED + 1), 1)
    path = spec.path(tmp_path)
    load_or_build(spec, tmp_path, workers=1, progress=False)
    assert path.exists()
    keys = {bank_key("romeo-4r", "standard"), bank_key("romeo-3r", "standard")}
    keys |= {bank_key("romeo-4r", "tight"), bank_key("romeo-4r", "standard", code="other")}
    assert len(keys) == 4
    from park_env.core import planner

    monkeypatch.setattr(planner.PlannerConfig, "__repr__", lambda self: "another config")
    assert spec.path(tmp_path) != path
    monkeypatch.undo()
    monkeypatch.setattr(plan_bank, "code_fingerprint", lambda: "a rewritten planner")
    assert spec.path(tmp_path) != path
    rebuilt = load_or_build(spec, tmp_path, workers=1, progress=False)
    assert rebuilt.path != path and rebuilt.path.exists()


def test_the_code_fingerprint_covers_every_planner_module():
    root = Path(plan_bank.__file__).parent
    core = sorted((root / "core").rglob("*.py"))
    assert {"planner.py", "delta.py", "bspline.py", "two_arc.py", "path.py", "scene.py"} <= {
        p.name for p in core
    }
    assert len(plan_bank.code_fingerprint()) == 64


def test_an_interrupted_build_leaves_no_file(tmp_path, monkeypatch):
    spec = BankSpec("romeo-4r", "standard", range(FIRST_SEED, FIRST_SEED + 2), 1)
    real = plan_bank.seed_stream
    calls = []

    def failing(*args: Any) -> Any:
        calls.append(args)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(plan_bank, "seed_stream", failing)
    with pytest.raises(KeyboardInterrupt):
        load_or_build(spec, tmp_path, workers=1, progress=False)
    assert not [p for p in tmp_path.rglob("*") if p.is_file()]


def test_cache_dir_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("PARK_ENV_CACHE_DIR", str(tmp_path / "banks"))
    assert plan_bank.cache_dir() == tmp_path / "banks"
    monkeypatch.delenv("PARK_ENV_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert plan_bank.cache_dir() == tmp_path / "xdg" / "park_env"


def test_a_bank_of_another_vehicle_or_suite_is_refused(tmp_path):
    bank = small_bank(tmp_path)
    with pytest.raises(ValueError, match="'tight'"):
        ParkingVecEnv("park_env/ParallelParking-v0", 2, {"suite": "tight"}, plan_bank=bank)
    with pytest.raises(ValueError, match="plan_bank must be a PlanBank"):
        ParkingVecEnv("park_env/ParallelParking-v0", 2, plan_bank="bank")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"vehicle": "bus"}, "bus"),
        ({"suite": "easy"}, "easy"),
        ({"seeds": range(3, 3)}, "non-empty range"),
        ({"seeds": range(0, 10, 2)}, "step 1"),
        ({"episodes": 0}, "episodes"),
        ({"episodes": 2.5}, "episodes"),
    ],
)
def test_bad_bank_specs_raise_naming_the_value(kwargs, match):
    values: dict[str, Any] = {"vehicle": "romeo-4r", "suite": "standard", "seeds": range(2)}
    values["episodes"] = 1
    with pytest.raises(ValueError, match=match):
        BankSpec(**{**values, **kwargs})


def test_a_reset_reads_the_banks_tables_and_unpickles_nothing(tmp_path, monkeypatch):
    bank = small_bank(tmp_path)
    config = {"max_episode_steps": 25}
    venv = ParkingVecEnv("park_env/ParallelParkingTrack-v0", SCENES, config, plan_bank=bank)

    def no_unpickling(*args: Any, **kwargs: Any) -> None:
        raise AssertionError("a reset unpickled a banked episode")

    # The bank module's own pickle only: numba unpickles its kernel cache where a kernel is
    # first used in this process, which is not the bank's doing.
    module = types.SimpleNamespace(loads=no_unpickling, dumps=pickle.dumps)
    module.HIGHEST_PROTOCOL = pickle.HIGHEST_PROTOCOL
    monkeypatch.setattr(plan_bank, "pickle", module)
    venv.seed(FIRST_SEED)
    venv.reset()
    for _ in range(60):  # every episode truncated at 25 steps: three per scene
        venv.step(np.zeros((SCENES, 2), dtype=np.float32))
    assert bank.hits == 3 * SCENES and bank.misses == 0
    monkeypatch.undo()
    plan = venv.reset_infos[0]["plan"]  # a field a reset does not need: the full plan, read now
    assert isinstance(plan, BankedPlan) and plan.design is not None


def test_a_bank_of_another_format_has_another_key_and_is_refused(tmp_path, monkeypatch):
    bank = small_bank(tmp_path)
    key = bank_key("romeo-4r", "standard")
    monkeypatch.setattr(plan_bank, "FORMAT_VERSION", 2)
    assert bank_key("romeo-4r", "standard") != key  # an old cache is never read: rebuilt
    with pytest.raises(ValueError, match="format 2"):
        PlanBank.open(bank.path)


def scene_rollout(venv: Any, steps: int = 90) -> list[Any]:
    """Everything a seeded gymnasium vector env returns, under actions held per episode."""
    seeds = list(range(FIRST_SEED, FIRST_SEED + SCENES))
    driver = FixedActionDriver(SCENES, np.random.default_rng(3))
    obs, info = venv.reset(seed=seeds)
    record: list[Any] = [repr(obs), *infos_record(info)]
    actions = driver.start()
    for _ in range(steps):
        obs, reward, terminated, truncated, info = venv.step(actions)
        record += [repr(obs), reward, terminated, truncated, *infos_record(info)]
        actions = driver.next(terminated | truncated)
    return record


def infos_record(info: dict[str, Any]) -> list[Any]:
    """A vector env's infos with the reset infos' plans as their paths and speeds (a banked
    plan is the planner's field for field, not by repr)."""
    info = dict(info)
    plans = info.pop("plan", [])
    info.pop("_plan", None)
    record: list[Any] = [repr(info)]
    for plan in plans:
        if plan is not None:
            record += [getattr(plan.path, f) for f in PATH_FIELDS] + [plan.speed]
    return record


# Episodes that end out of step (a tracking error limit ends some early), so autoresets
# restart some scenes only; and together (the limit ends all): every autoreset reads the
# bank's tables.
OUT_OF_STEP = {"max_episode_steps": 25, "track_error_limit": 0.1}
DISTURBED = {"suite": "disturbed", "max_episode_steps": 25, "track_error_limit": 0.02}
TABLE_CASES = [
    ("park_env/ParallelParking-v0", AutoresetMode.SAME_STEP, OUT_OF_STEP),
    ("park_env/ParallelParkingTrack-v0", AutoresetMode.NEXT_STEP, OUT_OF_STEP),
    ("park_env/ParallelParkingResidual-v0", AutoresetMode.SAME_STEP, DISTURBED),
    (
        "park_env/ParallelParkingResidual-v0",
        AutoresetMode.NEXT_STEP,
        {**DISTURBED, "observe_curvature_gain": True},
    ),
    ("park_env/ParallelParkingGoal-v0", AutoresetMode.SAME_STEP, OUT_OF_STEP),
    ("park_env/ParallelParkingGoal-v0", AutoresetMode.NEXT_STEP, OUT_OF_STEP),
    ("park_env/ParallelParkingTrack-v0", AutoresetMode.SAME_STEP, {"max_episode_steps": 25}),
]


@pytest.mark.parametrize(("env_id", "mode", "config"), TABLE_CASES)
def test_resets_from_the_banks_tables_start_the_planners_episodes(tmp_path, env_id, mode, config):
    # The autoresets that restart some scenes read the bank's tables in one call; everything
    # the env returns (observations, rewards, flags, infos with the metrics, the reset infos
    # with their episode specs and plans) is that of planning every reset.
    bank = small_bank(tmp_path, config.get("suite", "standard"))
    planned = make_vector_env(env_id, SCENES, mode, config=config)
    banked = make_vector_env(env_id, SCENES, mode, config=config, plan_bank=bank)
    assert_identical(scene_rollout(planned), scene_rollout(banked))
    assert banked.scenes.table_resets > 0
    assert planned.scenes.table_resets == 0


def test_sb3_resets_from_the_tables_read_the_episodes_only_when_asked(tmp_path):
    bank = small_bank(tmp_path)
    planned = ParkingVecEnv("park_env/ParallelParkingTrack-v0", SCENES, OUT_OF_STEP)
    banked = ParkingVecEnv("park_env/ParallelParkingTrack-v0", SCENES, OUT_OF_STEP, plan_bank=bank)
    assert_identical(rollout(planned, 60), rollout(banked, 60))
    assert banked.scenes.table_resets > 0
    # The reset infos read after the run are those of each scene's last episode, in either.
    specs = [info["episode_spec"] for info in banked.reset_infos]
    assert specs == [info["episode_spec"] for info in planned.reset_infos[:]]
    assert len(set(map(repr, specs))) == SCENES
    assert banked.reset_infos[-1] is banked.reset_infos[SCENES - 1]  # built once
    assert banked.reset_infos == list(banked.reset_infos)
    episodes = banked.scenes.episodes
    assert episodes[-1] == episodes[SCENES - 1] == planned.scenes.episodes[SCENES - 1]
    with pytest.raises(IndexError):
        episodes[SCENES]


def test_a_reset_from_the_tables_refuses_bad_rows(tmp_path):
    bank = small_bank(tmp_path)
    venv = ParkingVecEnv("park_env/ParallelParking-v0", SCENES, {}, plan_bank=bank)
    batch = venv.scenes.batch
    with pytest.raises(ValueError, match="of a started batch"):
        batch.reset_banked(np.arange(SCENES), bank, np.arange(SCENES))
    venv.seed(FIRST_SEED)
    venv.reset()
    with pytest.raises(IndexError, match="episodes must lie in"):
        batch.reset_banked(np.array([0]), bank, np.array([len(bank) + 5]))
    with pytest.raises(IndexError, match="index must lie in"):
        batch.reset_banked(np.array([SCENES]), bank, np.array([0]))
    with pytest.raises(IndexError, match="int64"):
        batch.reset_banked(np.array([0], dtype=np.int32), bank, np.array([0]))
