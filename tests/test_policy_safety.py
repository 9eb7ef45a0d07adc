"""Loading a policy runs no code from it: weights only, manifest hashes, confined sidecars."""

from __future__ import annotations

import base64
import io
import json
import os
import pickle
import shutil
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import park_env  # noqa: F401
from agents.evaluate import default_agent_specs, evaluate
from agents.learned import LearnedAgent, sidecar_path
from agents.manifest import SHIPPED_MANIFEST, read_manifest, sha256, write_manifest
from agents.policy_file import read_normalizer, save_normalizer

VEHICLE = "car"


class _Touch:
    """A pickle payload: unpickling it creates ``path`` (as a shell command would)."""

    def __init__(self, path: Path) -> None:
        self.path = str(path)

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (Path.touch, (Path(self.path),))


@pytest.fixture(scope="module")
def tiny_policy(tmp_path_factory):
    from stable_baselines3 import PPO

    env = gym.make("park_env/ParallelParking-v0", config={"vehicle": VEHICLE})
    model = PPO("MlpPolicy", env, n_steps=16, batch_size=16, n_epochs=1, seed=0, device="cpu")
    model.learn(16)
    path = tmp_path_factory.mktemp("policies") / "tiny.zip"
    model.save(path)
    return path


def _rewrite(source: Path, target: Path, replace: dict[str, bytes]) -> Path:
    with zipfile.ZipFile(source) as zin, zipfile.ZipFile(target, "w") as zout:
        for item in zin.infolist():
            zout.writestr(item, replace.get(item.filename, zin.read(item.filename)))
    return target


def _malicious_weights(tiny: Path, folder: Path, marker: Path) -> Path:
    import torch

    weights = io.BytesIO()
    torch.save({"mlp_extractor.bias": _Touch(marker)}, weights)  # a torch file with a payload
    return _rewrite(tiny, folder / "evil.zip", {"policy.pth": weights.getvalue()})


def _malicious_data(tiny: Path, folder: Path, marker: Path) -> Path:
    with zipfile.ZipFile(tiny) as z:
        data = json.loads(z.read("data"))
    payload = base64.b64encode(pickle.dumps(_Touch(marker))).decode()
    data["policy_class"][":serialized:"] = payload  # SB3's load unpickles this entry
    return _rewrite(tiny, folder / "evil_data.zip", {"data": json.dumps(data).encode()})


def test_the_payloads_are_live(tiny_policy, tmp_path):
    """Without the safe loader, both crafted files run their payload: the tests below can fail."""
    import torch
    from stable_baselines3 import PPO

    marker = tmp_path / "ran_weights"
    evil = _malicious_weights(tiny_policy, tmp_path, marker)
    with zipfile.ZipFile(evil) as z:
        torch.load(io.BytesIO(z.read("policy.pth")), weights_only=False)
    assert marker.exists()
    marker = tmp_path / "ran_data"
    evil = _malicious_data(tiny_policy, tmp_path, marker)
    try:
        PPO.load(evil, device="cpu")
    except Exception:
        pass  # the payload's return value is no policy class; it has run by then
    assert marker.exists()


def test_a_malicious_weights_file_does_not_run(tiny_policy, tmp_path):
    marker = tmp_path / "ran"
    evil = _malicious_weights(tiny_policy, tmp_path, marker)
    agent = LearnedAgent(evil, VEHICLE)
    with pytest.raises(ValueError, match=r"evil\.zip.*not a plain state dict"):
        agent.check()
    with pytest.raises(ValueError, match="not a plain state dict"):
        evaluate([str(evil)], episodes=1, vehicle=VEHICLE, out_dir=tmp_path / "out", workers=1)
    assert not marker.exists()


def test_a_malicious_data_entry_is_never_decoded(tiny_policy, tmp_path):
    marker = tmp_path / "ran"
    evil = _malicious_data(tiny_policy, tmp_path, marker)
    out = tmp_path / "out"
    result = evaluate([str(evil)], episodes=1, vehicle=VEHICLE, out_dir=out, workers=1)
    assert [r["agent"] for r in result.rows] == ["evil_data"]  # it loads, and acts
    assert not marker.exists()


def test_the_safe_loader_acts_as_sb3_does(tiny_policy):
    from stable_baselines3 import PPO

    agent = LearnedAgent(tiny_policy, VEHICLE)
    env = gym.make(agent.env_id, config={"vehicle": VEHICLE})
    obs, info = env.reset(seed=2)
    agent.reset(obs, info)
    model = PPO.load(tiny_policy, device="cpu")
    expected = np.clip(model.predict(obs, deterministic=True)[0], -1, 1)
    assert np.array_equal(agent.act(obs), expected)


def test_policies_in_the_working_directory_are_not_loaded_by_default(tmp_path, monkeypatch):
    folder = tmp_path / "results" / "policies"
    folder.mkdir(parents=True)
    (folder / "planted.zip").write_bytes(b"PK")
    monkeypatch.chdir(tmp_path)
    specs = default_agent_specs()
    assert not any("planted" in s for s in specs)
    assert specs[:2] == ["expert", "discontinuous"]
    shipped = [Path(s) for s in specs[2:]]
    assert shipped == [e.path for e in read_manifest(SHIPPED_MANIFEST)]
    assert all(p.is_absolute() and p.parent == SHIPPED_MANIFEST.parent for p in shipped)


def test_the_shipped_manifest_matches_the_committed_files():
    entries = read_manifest(SHIPPED_MANIFEST)
    assert entries  # the shipped policies are listed
    listed = {e.path.name for e in entries}
    assert listed == {p.name for p in SHIPPED_MANIFEST.parent.glob("*.zip")}
    for e in entries:
        assert sha256(e.path.read_bytes()) == e.sha256
        assert sha256(sidecar_path(e.path).read_bytes()) == e.sidecar_sha256


def test_a_changed_policy_or_sidecar_is_refused(tiny_policy, tmp_path):
    policy = tmp_path / "tiny.zip"
    shutil.copyfile(tiny_policy, policy)
    sidecar_path(policy).write_text(json.dumps({"algo": "ppo"}))
    write_manifest(tmp_path)
    good = sha256(policy.read_bytes())
    LearnedAgent(policy, VEHICLE).check()  # as listed: loads

    content = bytearray(policy.read_bytes())
    content[-30] ^= 0xFF  # one byte in the zip's directory
    policy.write_bytes(bytes(content))
    changed = sha256(bytes(content))
    with pytest.raises(ValueError) as e:
        LearnedAgent(policy, VEHICLE).check()
    message = str(e.value)
    assert str(policy) in message and good in message and changed in message

    shutil.copyfile(tiny_policy, policy)
    sidecar_path(policy).write_text(json.dumps({"algo": "ppo", "env_config": {"dt": 0.2}}))
    with pytest.raises(ValueError, match=r"tiny\.json.*does not match the policy manifest"):
        LearnedAgent(policy, VEHICLE)


@pytest.mark.parametrize(
    ("name", "why"),
    [
        ("../stats.npz", "outside the policy's folder"),
        ("/tmp/stats.npz", "outside the policy's folder"),
        ("stats.pkl", "pickled VecNormalize files are not loaded"),
        ("missing.npz", "do not exist"),
    ],
)
def test_vec_normalize_is_confined_to_the_policy_folder(tiny_policy, tmp_path, name, why):
    folder = tmp_path / "p"
    folder.mkdir()
    policy = folder / "tiny.zip"
    shutil.copyfile(tiny_policy, policy)
    (tmp_path / "stats.npz").write_bytes(b"")
    (folder / "stats.pkl").write_bytes(pickle.dumps(_Touch(tmp_path / "ran")))
    sidecar_path(policy).write_text(json.dumps({"vec_normalize": name}))
    with pytest.raises(ValueError, match=why):
        LearnedAgent(policy, VEHICLE)
    assert not (tmp_path / "ran").exists()


def test_vec_normalize_statistics_round_trip_without_pickle(tiny_policy, tmp_path):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    def make():
        return gym.make("park_env/ParallelParking-v0", config={"vehicle": VEHICLE})

    normalizer = VecNormalize(DummyVecEnv([make]))
    normalizer.obs_rms.mean[:] = 0.5  # statistics that change the observation
    normalizer.obs_rms.var[:] = 4.0
    policy = tmp_path / "tiny.zip"
    shutil.copyfile(tiny_policy, policy)
    save_normalizer(normalizer, tmp_path / "tiny_stats.npz")
    sidecar_path(policy).write_text(json.dumps({"vec_normalize": "tiny_stats.npz"}))
    obs, info = make().reset(seed=1)
    stats = read_normalizer(tmp_path / "tiny_stats.npz")
    np.testing.assert_array_equal(stats.normalize_obs(obs), normalizer.normalize_obs(obs))
    agent = LearnedAgent(policy, VEHICLE)
    agent.reset(obs, info)
    model = PPO.load(str(policy), device="cpu")
    expected, _ = model.predict(normalizer.normalize_obs(obs), deterministic=True)
    raw, _ = model.predict(obs, deterministic=True)
    assert not np.allclose(raw, expected)  # the statistics matter for this observation
    np.testing.assert_allclose(agent.act(obs), np.clip(expected, -1, 1))


def test_a_policy_name_must_stay_inside_logs(tiny_policy, tmp_path):
    odd = tmp_path / "...zip"
    shutil.copyfile(tiny_policy, odd)
    with pytest.raises(ValueError, match=r"agent name '\.\.' cannot name its log folder"):
        evaluate([str(odd)], episodes=1, vehicle=VEHICLE, out_dir=tmp_path / "out", workers=1)
    assert sorted(os.listdir(tmp_path)) == ["...zip"]  # nothing written, inside or out
