"""Training: typed configs and their errors, the residual's zero start, seeded determinism, a
smoke run of every config (slow) that trains, saves, reloads and evaluates."""

from __future__ import annotations

import argparse
import itertools
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO

from agents.algorithms import ALGORITHM_CLASSES
from agents.bc import Validation, action_weights, better_round, collect, validate
from agents.evaluate import evaluate
from agents.learned import LearnedAgent
from agents.train import (
    add_train_arguments,
    best_evaluation,
    build_model,
    make_env,
    run_train,
    scene_seed_base,
    selection_score,
    train,
)
from agents.train_config import (
    BCConfig,
    CurriculumConfig,
    RewardCurriculumConfig,
    TrainConfig,
    apply_overrides,
    config_from_dict,
    load_config,
    read_yaml,
    with_changes,
)
from park_env import plan_bank
from park_env.envs.vector import ParkingVecEnv
from park_env.task.suites import validation_seed

CONFIG_DIR = Path(__file__).resolve().parents[1] / "configs"
CONFIGS = sorted(CONFIG_DIR.glob("*.yaml")) + sorted((CONFIG_DIR / "baselines").glob("*.yaml"))
RESIDUAL = CONFIG_DIR / "residual_ppo.yaml"
TRACKING = CONFIG_DIR / "tracking_ppo_bc.yaml"

# A few hundred steps on the shortest vehicle: enough to run every part of a run.
TINY = (
    "env_config.vehicle=car",
    "n_envs=4",
    "eval_freq=128",
    "eval_episodes=2",
    "eval_envs=2",
)
TINY_BY_ALGO = {
    "ppo": ("hyperparams.n_steps=64", "hyperparams.batch_size=64", "hyperparams.n_epochs=1"),
    "sac": ("hyperparams.learning_starts=64", "hyperparams.gradient_steps=1"),
    "td3": ("hyperparams.learning_starts=64", "hyperparams.gradient_steps=1"),
    "tqc": ("hyperparams.learning_starts=64", "hyperparams.gradient_steps=1"),
}
TINY_BC = (
    "bc.n_envs=4",
    "bc.episodes=2",
    "bc.dagger_rounds=1",
    "bc.epochs=1",
    "bc.value_epochs=1",
    "bc.validation_episodes=2",
)


def tiny_config(path: Path, *extra: str, steps: int = 256) -> TrainConfig:
    algo = read_yaml(path)["algo"]
    overrides = [*TINY, *TINY_BY_ALGO[algo], *extra, f"total_timesteps={steps}"]
    if read_yaml(path).get("bc") is not None:
        overrides += TINY_BC
    if read_yaml(path).get("her") is not None:  # HER samples complete episodes only
        overrides += ["env_config.max_episode_steps=16", "hyperparams.learning_starts=128"]
    return load_config(path, overrides)


def write_yaml(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "config.yaml"
    path.write_text(text)
    return path


MINIMAL = "name: t\nalgo: ppo\nenv_id: park_env/ParallelParkingTrack-v0\n"


# -- configs -------------------------------------------------------------------------------------
@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_every_shipped_config_loads(path):
    config = load_config(path)
    assert config.name == path.stem
    assert config.to_dict()["algo"] == config.algo
    assert config_from_dict(config.to_dict()) == config  # the record's form rebuilds the config


def test_minimal_config_takes_the_defaults(tmp_path):
    config = load_config(write_yaml(tmp_path, MINIMAL))
    assert config.algo == "ppo" and config.vectorised == "batched"
    assert config.policy.net_arch == (64, 64)


@pytest.mark.parametrize(
    "text, named",
    [
        (MINIMAL + "n_env: 8\n", "n_env"),
        (MINIMAL + "hyperparams: {learning_rat: 0.001}\n", "learning_rat"),
        (MINIMAL + "policy: {net: [64]}\n", "net"),
        (MINIMAL + "bc: {epoch: 3}\n", "epoch"),
        (MINIMAL + "env_config: {suit: standard}\n", "suit"),
        (MINIMAL.replace("ppo", "a2c"), "a2c"),
        (MINIMAL.replace("ParallelParkingTrack", "Parking"), "park_env/Parking-v0"),
        (MINIMAL + "vectorised: threads\n", "threads"),
        (MINIMAL + "hyperparams: {learning_rate: 1e-4}\n", "1e-4"),
        (MINIMAL + "n_envs: 0\n", "n_envs"),
        (MINIMAL + "n_envs: true\n", "n_envs"),
        (MINIMAL + "policy: {frozen_actions: [2]}\n", "frozen_actions"),
        (MINIMAL + "her: {n_sampled_goal: 4}\n", "her"),
        (MINIMAL + "env_config: {suite: rainy}\n", "rainy"),
        (MINIMAL + "bc: {speed_scale_min: 0}\n", "speed_scale_min"),
        (MINIMAL + "bc: {prefer: newest}\n", "newest"),
        (MINIMAL + "curriculum: {start: [0.5, 0.9]}\n", "start"),
        (MINIMAL + "curriculum: {start_share: [0.9, 0.5]}\n", "start_share"),
        (MINIMAL + "curriculum: {final_share: [0.5, 1.0]}\n", "final_share"),
        (MINIMAL + "curriculum: {anneal_fraction: 0}\n", "anneal_fraction"),
        (MINIMAL + "curriculum: {horizon: [300, 200]}\n", "curriculum.horizon"),
        (MINIMAL + "train_env_config: {track_error_limit: -1}\n", "track_error_limit"),
        (MINIMAL + "train_env_config: [1]\n", "train_env_config"),
        (MINIMAL + "init_log_std: [0.0, 0.0]\n", "init_log_std needs algo: ppo and an init"),
        (MINIMAL + "hyperparams: {learning_rate_schedule: cosine}\n", "cosine"),
        (MINIMAL + "init_policy: runs/{name}_seed{seed}.zip\n", "{name}"),
        (MINIMAL + "curriculum: {horizon: [200]}\n", "curriculum.horizon"),
        (
            MINIMAL + "curriculum: {start_share: [0.0, 0.9], horizon: [200, 900]}\n",
            "cannot grow",
        ),
        (MINIMAL + "vectorised: subproc\ncurriculum: {}\n", "batched"),
        (MINIMAL + "env_config: {start_share: [0.1, 0.2]}\ncurriculum: {}\n", "keep one"),
        (MINIMAL + "plan_bank_episodes: -1\n", "plan_bank_episodes"),
        (MINIMAL + "vectorised: subproc\nplan_bank_episodes: 2\n", "plan_bank_episodes needs"),
        ("name: t\nalgo: sac\nenv_id: park_env/ParallelParkingGoal-v0\n", "batched"),
        (
            "name: t\nalgo: sac\nenv_id: park_env/ParallelParkingGoal-v0\nvectorised: dummy\n"
            "bc: {}\n",
            "bc warm start needs the free, tracking or residual env",
        ),
        (
            "name: t\nalgo: sac\nenv_id: park_env/ParallelParkingTrack-v0\npolicy: "
            "{frozen_actions: [0]}\n",
            "frozen_actions",
        ),
    ],
)
def test_bad_config_raises_naming_the_culprit(tmp_path, text, named):
    with pytest.raises(ValueError, match=named.replace(".", r"\.").replace("[", r"\[")):
        load_config(write_yaml(tmp_path, text))


def test_zero_rl_steps_ship_the_warm_start_and_need_bc(tmp_path):
    with pytest.raises(ValueError, match="total_timesteps"):
        load_config(TRACKING, ["bc=null", "total_timesteps=0"])
    config = load_config(TRACKING, [*TINY, *TINY_BY_ALGO["ppo"], *TINY_BC, "total_timesteps=0"])
    result = train(config, tmp_path, command=["test"], progress=False)
    record = json.loads(result.record.read_text())
    assert record["env_steps"] == 0 and record["selected"] == "best"
    assert [e["timesteps"] for e in record["evaluations"]] == [0]  # the warm start, validated
    shipped = PPO.load(result.policy, device="cpu")
    final = PPO.load(tmp_path / "tracking_ppo_bc_seed0" / "final_model.zip", device="cpu")
    for a, b in zip(shipped.policy.parameters(), final.policy.parameters(), strict=True):
        assert torch.equal(a, b)  # no RL update happened


def test_curriculum_steps_back_to_the_start_pose_and_stops_there():
    curriculum = CurriculumConfig(start_share=(0.9, 0.95), step=0.4)
    assert curriculum.advanced(0.9) == 0.5
    assert curriculum.advanced(0.3) == 0.0
    assert curriculum.advanced(0.0) == 0.0


def test_curriculum_horizon_grows_from_first_to_last_as_the_starts_move_back():
    curriculum = CurriculumConfig(start_share=(0.8, 0.95), horizon=(200, 900))
    assert curriculum.episode_limit(0.8) == 200
    assert curriculum.episode_limit(0.4) == 550
    assert curriculum.episode_limit(0.0) == 900
    assert CurriculumConfig().episode_limit(0.5) is None


def test_episode_limit_truncates_the_running_and_later_episodes():
    env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 2, {"vehicle": "car"})
    env.reset()
    env.set_episode_limit(3)
    ends = [env.step(np.zeros((2, 2), np.float32))[2].tolist() for _ in range(6)]
    assert ends == [[False] * 2, [False] * 2, [True] * 2, [False] * 2, [False] * 2, [True] * 2]
    with pytest.raises(ValueError, match="max_episode_steps must be > 0, got 0"):
        env.set_episode_limit(0)


def test_track_error_limit_ends_an_episode_that_leaves_the_reference_path():
    env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 1, {"vehicle": "car"})
    limited = ParkingVecEnv(
        "park_env/ParallelParkingTrack-v0", 1, {"vehicle": "car", "track_error_limit": 0.05}
    )
    for e in (env, limited):
        e.seed(3)
        e.reset()
    full_lock = np.ones((1, 2), np.float32)  # forward at full left steering: off the path
    for _ in range(40):
        _, reward, done, infos = limited.step(full_lock)
        _, free_reward, free_done, _ = env.step(full_lock)
        if done[0]:
            break
    assert done[0] and not free_done[0] and not infos[0]["is_success"]
    assert infos[0]["metrics"]["track_err_max"] > 0.05
    assert reward[0] == pytest.approx(free_reward[0] - 10.0)  # the collision penalty
    # Reversing along the forward straight stays on the path but behind its progress point.
    for e in (env, limited):
        e.seed(3)
        e.reset()
    backwards = np.array([[-1.0, 0.0]], np.float32)
    limited_ends = [bool(limited.step(backwards)[2][0]) for _ in range(30)]
    free_ends = [bool(env.step(backwards)[2][0]) for _ in range(30)]
    assert any(limited_ends) and not any(free_ends)
    # track_error_along: false counts the lateral error alone: reversing on the path goes on.
    lateral = ParkingVecEnv(
        "park_env/ParallelParkingTrack-v0",
        1,
        {"vehicle": "car", "track_error_limit": 0.05, "track_error_along": False},
    )
    lateral.seed(3)
    lateral.reset()
    assert not any(bool(lateral.step(backwards)[2][0]) for _ in range(30))
    lateral.seed(3)
    lateral.reset()
    assert any(bool(lateral.step(full_lock)[2][0]) for _ in range(40))  # off the path still ends


def test_config_must_be_plain_yaml_data(tmp_path):
    # safe_load refuses Python objects: the text is never executed.
    path = write_yaml(tmp_path, MINIMAL + "seed: !!python/object/apply:os.getpid []\n")
    with pytest.raises(ValueError, match="not valid YAML"):
        load_config(path)


def test_overrides_reach_nested_sections(tmp_path):
    values = apply_overrides(read_yaml(RESIDUAL), ["hyperparams.n_steps=32", "seed=3"])
    assert values["hyperparams"]["n_steps"] == 32 and values["seed"] == 3
    with pytest.raises(ValueError, match="key=value"):
        apply_overrides({}, ["n_steps"])


def test_seed_ranges_of_runs_are_disjoint():
    assert scene_seed_base(1) - scene_seed_base(0) >= 1_000_000
    with pytest.raises(ValueError, match="seed"):
        scene_seed_base(1000)


def test_cli_reports_bad_config_with_exit_code_2(tmp_path, capsys):
    parser = argparse.ArgumentParser()
    add_train_arguments(parser)
    args = parser.parse_args(["--config", str(write_yaml(tmp_path, MINIMAL + "n_env: 8\n"))])
    assert run_train(args) == 2
    assert "n_env" in capsys.readouterr().err


# -- the residual starts at the expert ---------------------------------------------------------
def test_untrained_residual_policy_is_the_expert():
    config = load_config(RESIDUAL, ["n_envs=4"])
    env = make_env(config, 4, "batched")
    model = build_model(config, env, None)
    probe = ParkingVecEnv(config.env_id, 8, dict(config.env_config))
    probe.seed(validation_seed(0))
    obs = probe.reset()
    for _ in range(20):  # states along the expert's episodes, not only the first
        action, _ = model.predict(obs, deterministic=True)
        assert np.array_equal(action, np.zeros_like(action))
        obs, *_ = probe.step(action)
    std = model.policy.log_std.exp().detach().numpy()
    assert std[1] == pytest.approx(np.exp(config.policy.log_std_init))
    assert std[0] < 1e-8  # the frozen speed residual has no noise either


def test_frozen_speed_residual_stays_zero_through_training(tmp_path):
    config = tiny_config(RESIDUAL, "eval_freq=0")
    result = train(config, tmp_path, command=["test"], progress=False)
    model = PPO.load(result.policy, device="cpu")
    weight = model.policy.action_net.weight.detach().numpy()
    bias = model.policy.action_net.bias.detach().numpy()
    assert np.all(weight[0] == 0) and bias[0] == 0
    assert np.any(weight[1] != 0)  # the steering row did learn


# -- behaviour cloning ---------------------------------------------------------------------------
def test_expert_labeller_parks_when_it_drives():
    env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 4, {"vehicle": "car"})
    env.seed(validation_seed(0))
    data = collect(env, 4, gamma=0.99)
    assert data.episodes >= 4 and data.success_rate == 1.0 and data.collision_rate == 0.0
    assert data.observations.shape == (len(data.expert_actions), env.observation_space.shape[0])
    assert np.all(np.abs(data.expert_actions) <= 1.0)
    # Returns are discounted sums to each episode's end: the last state of every episode earns
    # the goal bonus (10) less at most a step's penalties.
    assert np.sum(data.returns > 9.0) >= data.episodes


def test_policy_driven_collection_needs_a_generator():
    env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 2, {"vehicle": "car"})
    with pytest.raises(ValueError, match="random generator"):
        collect(env, 1, 0.99, policy=object(), expert_share=0.5)


def test_action_weights_favour_stops_and_the_steering_of_slow_motion():
    bc = BCConfig(stop_weight=100.0, slow_steer_weight=30.0, slow_speed=0.1)
    actions = np.array([[0.0, 0.5], [-1.0, 0.1], [-1.0, 0.1], [0.5, 0.0]])
    speeds = np.array([0.0, -0.05, 0.005, 0.2])  # at rest, slow, below the stopped speed, fast
    weights = action_weights(actions, speeds, 0.01, bc)
    np.testing.assert_array_equal(weights, [[100, 100], [1, 30], [1, 1], [1, 1]])


def test_round_selection_by_score_then_latest_or_smoothest():
    best = Validation(1.0, 0.0, 1.2)
    assert better_round(best, None, "latest")
    assert better_round(Validation(0.9, 0.0, 0.1), best, "smoothest") is False  # score first
    assert better_round(Validation(1.0, 0.0, 1.5), best, "latest")
    assert better_round(Validation(1.0, 0.0, 1.5), best, "smoothest") is False
    assert better_round(Validation(1.0, 0.0, 0.9), best, "smoothest")
    assert better_round(Validation(1.0, 0.0, float("nan")), best, "smoothest") is False


def test_validation_reports_the_episodes_curvature_rate():
    env = ParkingVecEnv("park_env/ParallelParkingResidual-v0", 3, {"vehicle": "car"})

    class Zero:  # the residual env's zero action is the expert
        def predict(self, obs, deterministic=True):
            return np.zeros((len(obs), 2)), None

    checked = validate(env, Zero(), validation_seed(0))
    assert checked.success_rate == 1.0 and checked.collision_rate == 0.0
    assert np.isfinite(checked.max_curv_rate) and checked.max_curv_rate >= 0.0


def test_speed_scaled_collection_drives_slower_with_the_experts_labels():
    def run(**kwargs):
        env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 4, {"vehicle": "car"})
        env.seed(validation_seed(0))
        return collect(env, 4, 0.99, rng=np.random.default_rng(0), **kwargs)

    plain, scaled = run(), run(speed_scale_min=0.5)
    assert len(scaled.observations) > 1.3 * len(plain.observations)  # slower: more steps
    assert np.max(np.abs(scaled.expert_actions[:, 0])) == 1.0  # the labels are not scaled
    with pytest.raises(ValueError, match=r"speed_scale_min must be in \(0, 1\], got 1.5"):
        run(speed_scale_min=1.5)
    env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 2, {"vehicle": "car"})
    with pytest.raises(ValueError, match="random generator"):
        collect(env, 1, 0.99, speed_scale_min=0.5)


# A short run on the car's standard scenes: four scenes, one PPO epoch per update.
SHORT_RUN = (
    "env_config.vehicle=car",
    "env_config.suite=standard",
    "n_envs=4",
    "hyperparams.n_steps=64",
    "hyperparams.batch_size=64",
    "hyperparams.n_epochs=1",
)


def _curriculum_run(tmp_path, path, curriculum):
    overrides = [*SHORT_RUN, "total_timesteps=1024", "eval_freq=0", f"curriculum={curriculum}"]
    config = load_config(path, overrides)
    record = train(config, tmp_path, command=["test"], progress=False).record
    return json.loads(record.read_text())["curriculum"]


def test_curriculum_moves_the_starts_back_as_the_policy_parks(tmp_path):
    # The residual policy starts as the expert, which parks: every rollout moves lo back.
    history = _curriculum_run(
        tmp_path,
        RESIDUAL,
        "{start_share: [0.9, 0.95], step: 0.3, advance_at: 0.5, min_episodes: 2}",
    )
    lows = [h["start_share"][0] for h in history]
    assert lows[0] == 0.9 and len(lows) >= 2
    assert all(b == pytest.approx(max(0.0, a - 0.3)) for a, b in itertools.pairwise(lows))
    assert all(h["start_share"][1] == 0.95 for h in history)
    assert all("max_episode_steps" not in h for h in history)


def test_train_env_config_reaches_training_alone(tmp_path):
    config = load_config(
        TRACKING,
        [
            "env_config.vehicle=car",
            "train_env_config={track_error_limit: 0.2}",
            "n_envs=2",
            "hyperparams.n_steps=32",
            "hyperparams.batch_size=32",
            "hyperparams.n_epochs=1",
            "total_timesteps=64",
            "eval_freq=0",
        ],
    )
    assert (
        make_env(config, 1, "batched", training=True).unwrapped.scenes.config.track_error_limit
        == 0.2
    )
    assert make_env(config, 1, "batched").unwrapped.scenes.config.track_error_limit is None
    result = train(config, tmp_path, command=["test"], progress=False)
    assert "track_error_limit" not in json.loads(result.sidecar.read_text())["env_config"]
    assert result.run["config"]["train_env_config"] == {"track_error_limit": 0.2}


def test_curriculum_horizon_reaches_the_training_env(tmp_path):
    history = _curriculum_run(
        tmp_path,
        RESIDUAL,
        "{start_share: [0.9, 0.95], step: 0.3, advance_at: 0.5, min_episodes: 2, "
        "horizon: [100, 400]}",
    )
    assert history[0]["max_episode_steps"] == 100 and len(history) >= 2
    assert [h["max_episode_steps"] for h in history[1:3]] == [200, 300][: len(history) - 1]


def test_curriculum_holds_the_starts_while_the_policy_fails(tmp_path):
    history = _curriculum_run(
        tmp_path,
        CONFIG_DIR / "shaping_on_ppo.yaml",
        "{start_share: [0.5, 0.6], advance_at: 1.0, min_episodes: 1}",
    )
    assert history == [{"timesteps": 0, "start_share": [0.5, 0.6]}]


# -- reward curriculum and curvature-rate selection ---------------------------------------------
def _reward_curriculum_run(tmp_path, path, curriculum):
    overrides = [
        *SHORT_RUN,
        "total_timesteps=512",
        "eval_freq=256",
        "eval_episodes=2",
        "eval_envs=2",
        f"reward_curriculum={curriculum}",
    ]
    return train(load_config(path, overrides), tmp_path, command=["test"], progress=False).run


def test_reward_curriculum_switches_on_at_the_first_validation_that_parks(tmp_path):
    # The residual policy starts as the expert, which parks: the initial validation opens it.
    run = _reward_curriculum_run(
        tmp_path,
        RESIDUAL,
        "{weights: {curvature_rate_steps: 0.5}, after_success: 0.5, ramp_steps: 0}",
    )
    assert run["evaluations"][0]["success_rate"] >= 0.5
    assert run["reward_curriculum"] == {
        "switched_on_at": 0,
        "from": {"curvature_rate_steps": 0.0},
        "to": {"curvature_rate_steps": 0.5},
    }
    assert run["evaluations"][0]["mean_max_curv_rate"] > 0


def test_reward_curriculum_waits_while_the_policy_fails(tmp_path):
    run = _reward_curriculum_run(
        tmp_path,
        CONFIG_DIR / "shaping_on_ppo.yaml",
        "{weights: {curvature_rate_steps: 0.5}, after_success: 1.0}",
    )
    assert all(e["success_rate"] < 1.0 for e in run["evaluations"])
    assert run["reward_curriculum"]["switched_on_at"] is None


def test_reward_curriculum_ramps_linearly_from_the_switch():
    c = RewardCurriculumConfig(weights={"curvature_rate_steps": 1.0}, ramp_steps=100)
    start = {"curvature_rate_steps": 0.2}
    assert c.weights_at(500, None, start) == {"curvature_rate_steps": 0.2}
    assert c.weights_at(40, 50, start) == {"curvature_rate_steps": 0.2}
    assert c.weights_at(100, 50, start)["curvature_rate_steps"] == pytest.approx(0.6)
    assert c.weights_at(10**6, 50, start) == {"curvature_rate_steps": 1.0}


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"weights": {"no_such_term": 1.0}}, "no_such_term"),
        ({"weights": {"curvature_rate_steps": -1.0}}, "-1.0"),
        ({"weights": {}}, "non-empty"),
        ({"after_success": 0.0}, r"after_success must be in \(0, 1\], got 0.0"),
        ({"ramp_steps": -5}, "ramp_steps must be >= 0, got -5"),
    ],
)
def test_reward_curriculum_rejects_bad_values_by_name(changes, message):
    with pytest.raises(ValueError, match=message):
        RewardCurriculumConfig(**{"weights": {"curvature_rate_steps": 1.0}, **changes})


def test_reward_curriculum_and_curvature_selection_need_their_parts():
    base = {"name": "x", "algo": "ppo", "env_id": "park_env/ParallelParkingTrack-v0"}
    with pytest.raises(ValueError, match="select_max_curv_rate needs select_by: success"):
        config_from_dict({**base, "select_max_curv_rate": 0.8})
    with pytest.raises(ValueError, match="reward_curriculum needs validations"):
        config_from_dict(
            {**base, "eval_freq": 0, "reward_curriculum": {"weights": {"wrong_way": 1.0}}}
        )
    with pytest.raises(ValueError, match="reward_curriculum needs vectorised: batched"):
        config_from_dict(
            {**base, "vectorised": "dummy", "reward_curriculum": {"weights": {"wrong_way": 1.0}}}
        )


def test_set_reward_weights_changes_the_training_reward_from_the_next_step():
    def rewards(weights):
        env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 2, {"vehicle": "car"})
        env.seed(3)
        env.reset()
        if weights:
            env.set_reward_weights(weights)
        _, reward, _, _ = env.step(np.zeros((2, 2)))
        env.close()
        return reward

    plain = rewards({})
    charged = rewards({"time_penalty": 0.05 + 1.0})
    np.testing.assert_allclose(plain - charged, 0.1)  # 1 per second over a 0.1 s step
    env = ParkingVecEnv("park_env/ParallelParkingTrack-v0", 1, {"vehicle": "car"})
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['bogus'\] in set_reward_weights"):
        env.set_reward_weights({"bogus": 1.0})
    with pytest.raises(ValueError, match="wrong_way"):
        env.set_reward_weights({"wrong_way": -1.0})


def test_curvature_bound_ranks_checkpoints_within_it_first():
    smooth = {"success_rate": 0.9, "collision_rate": 0.0, "mean_max_curv_rate": 0.7}
    rough = {"success_rate": 1.0, "collision_rate": 0.0, "mean_max_curv_rate": 1.5}
    assert selection_score(rough) > selection_score(smooth)
    assert selection_score(smooth, 0.8) > selection_score(rough, 0.8)
    assert best_evaluation([rough, smooth], "success", 0.8) is smooth
    assert best_evaluation([rough, smooth], "success") is rough
    assert best_evaluation([rough], "success", 0.8) is rough  # none within: the best outside


# -- determinism -------------------------------------------------------------------------------
def test_same_seed_same_policy(tmp_path):
    config = load_config(
        TRACKING,
        [
            "env_config.vehicle=car",
            "n_envs=4",
            "hyperparams.n_steps=32",
            "hyperparams.batch_size=64",
            "hyperparams.n_epochs=2",
            "total_timesteps=256",
            "eval_freq=0",
            "bc=null",
            "policy.log_std_init=-0.5",
        ],
    )
    probe = ParkingVecEnv(config.env_id, 8, dict(config.env_config))
    probe.seed(validation_seed(0))
    obs = probe.reset()
    actions = []
    for run in ("a", "b"):
        result = train(config, tmp_path / run, command=["test"], progress=False)
        model = PPO.load(result.policy, device="cpu")
        actions.append(model.predict(obs, deterministic=True)[0])
    assert torch.get_num_threads() == 1
    assert np.array_equal(actions[0], actions[1])
    # A different seed trains a different policy (the comparison above can fail).
    other = train(with_changes(config, seed=1), tmp_path / "c", progress=False)
    different = PPO.load(other.policy, device="cpu").predict(obs, deterministic=True)[0]
    assert not np.array_equal(actions[0], different)


def test_a_plan_bank_trains_the_same_policy_built_once_then_read(tmp_path, monkeypatch):
    monkeypatch.setenv("PARK_ENV_CACHE_DIR", str(tmp_path / "cache"))
    overrides = ["n_envs=4", "hyperparams.n_steps=32", "hyperparams.batch_size=64"]
    overrides += ["hyperparams.n_epochs=1", "total_timesteps=256", "eval_freq=128", "bc=null"]
    overrides += ["eval_envs=2", "eval_episodes=2", "env_config.max_episode_steps=20"]
    config = load_config(TRACKING, overrides)
    probe = ParkingVecEnv(config.env_id, 8, dict(config.env_config))
    probe.seed(validation_seed(0))
    obs = probe.reset()
    banked = with_changes(config, plan_bank_episodes=3)
    runs = {"planned": train(config, tmp_path / "planned", progress=False)}
    runs["cold"] = train(banked, tmp_path / "cold", progress=False)
    files = sorted((tmp_path / "cache").rglob("*.bank"))
    assert len(files) == 2  # the training scenes' and the validation scenes'

    def no_build(*args: object, **kwargs: object) -> None:
        raise AssertionError("a cached bank was planned again")

    monkeypatch.setattr(plan_bank, "build", no_build)
    runs["warm"] = train(banked, tmp_path / "warm", progress=False)
    actions = {
        name: PPO.load(r.policy, device="cpu").predict(obs, deterministic=True)[0]
        for name, r in runs.items()
    }
    assert np.array_equal(actions["planned"], actions["cold"])
    assert np.array_equal(actions["planned"], actions["warm"])
    record = runs["warm"].run["plan_bank"]
    assert record["train"]["read"] == 4 * 3 and record["train"]["episodes"] == 4 * 3
    assert record["validation"]["read"] > 0
    assert runs["planned"].run["plan_bank"] == {}


# -- policies and their envs -------------------------------------------------------------------
def test_policy_for_another_envs_spaces_is_refused_naming_it(tmp_path):
    config = load_config(
        TRACKING, ["env_config.vehicle=car", "n_envs=2", "bc=null", "total_timesteps=256"]
    )
    model = build_model(config, make_env(config, 2, "batched"), None)
    policy = tmp_path / "tracking.zip"
    model.save(policy)
    sidecar = {"algo": "ppo", "env_id": "park_env/ParallelParkingResidual-v0", "env_config": {}}
    policy.with_suffix(".json").write_text(json.dumps(sidecar))
    agent = LearnedAgent(policy, "car")
    with pytest.raises(ValueError, match=r"ParallelParkingResidual-v0.*observation space"):
        agent.check()


# -- smoke runs of every config ----------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_config_trains_saves_reloads_and_evaluates(tmp_path, path):
    config = tiny_config(path)
    start = config.init_policy
    if start is not None and str(start).startswith("runs/"):
        if not Path(str(start).format(seed=config.seed)).exists():
            pytest.skip(f"init_policy {start} is a training run's output, not in the repository")
    result = train(config, tmp_path, command=["test"], progress=False)
    record = json.loads(result.record.read_text())
    assert record["env_steps"] >= config.total_timesteps
    assert record["evaluations"] and record["evaluations"][0]["timesteps"] == 0
    assert record["versions"]["stable_baselines3"]
    assert json.loads(result.sidecar.read_text())["env_id"] == config.env_id
    if config.bc is not None:
        if config.env_id != "park_env/ParallelParkingResidual-v0":  # there the teacher drives
            assert record["bc"]["rounds"][0]["driver_success_rate"] == 1.0  # the expert parks
        scores = np.array(
            [
                r["validation_success_rate"] - r["validation_collision_rate"]
                for r in record["bc"]["rounds"]
            ]
        )
        # the best round on the validation scenes is kept: the latest of equals, or with
        # prefer: smoothest the one of lowest mean max_curv_rate
        best = np.flatnonzero(scores == scores.max())
        if config.bc.prefer == "smoothest":
            curv = [record["bc"]["rounds"][i]["validation_max_curv_rate"] for i in best]
            assert record["bc"]["kept_round"] == best[int(np.argmin(curv))]
        else:
            assert record["bc"]["kept_round"] == best[-1]
    if config.her is not None:  # SB3 loads a HER model with an env (agents/learned.py too)
        cls = ALGORITHM_CLASSES[config.algo]
        model = cls.load(result.policy, env=make_env(config, 1, "dummy"), device="cpu")
        assert model.policy is not None
    summary = evaluate(
        ["expert", str(result.policy)], "standard", 1, 0, tmp_path / "eval", "car", 1, False
    )
    assert {r["agent"] for r in summary.rows} == {"expert", result.policy.stem}


@pytest.mark.slow
def test_her_policy_loads_for_the_evaluation(tmp_path):
    config = tiny_config(CONFIG_DIR / "goal_her_sac.yaml", "eval_freq=0")
    result = train(config, tmp_path, command=["test"], progress=False)
    LearnedAgent(result.policy, "car").check()
