"""The expert's demonstrations as a Minari dataset (the optional extra ``park_env[dataset]``).

    park-bench dataset --agent expert --suite standard --episodes N --out DIR [--noise SIGMA]
                       [--task free|tracking]

The agent drives the free env ``park_env/ParallelParking-v0`` (``--task tracking``: the
tracking env ``park_env/ParallelParkingTrack-v0``, whose observation adds the expert's
reference; configured with the vehicle and suite alone) as the evaluation drives it: the
expert (:class:`agents.expert.ExpertAgent`) takes the episode's plan from the reset ``info``
and tracks it from the observation. Episode i is ``reset(seed=train_seed(S + i))`` — a
*training* scene, never a held-out one — and that seed is stored with the episode, so the
recovered env (``dataset.recover_environment()``, from the env spec stored in the dataset)
resets to the same scene.

``--noise SIGMA`` makes the noisy-expert variant for offline RL: the action stored and applied
is ``clip(expert + N(0, SIGMA² I), -1, 1)``, clipped here to the action box, so the dataset's
actions are exactly the actions the env received; the expert sees the states the noise led to
and corrects them. The noise comes from ``default_rng([S, NOISE_STREAM])``.

The dataset goes to ``DIR/<dataset id>`` with the id ``park_env/<suite>/<name>-v0`` (name
``expert``, or ``noisy-expert-<SIGMA>`` with ``p`` for the decimal point; ``tracking-`` before
it for the tracking env); load it with
``MINARI_DATASETS_PATH=DIR`` and ``minari.load_dataset(id)``. A summary
(``DIR/<id>.summary.json``: episodes, steps, success and collision shares, returns) is written
beside it.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import park_env  # noqa: F401  (registers the env ids)
from agents.base import DEFAULT_VEHICLE, FREE_ENV_ID, Agent
from agents.command import EXIT_OK, guarded
from agents.evaluate import BUILTIN_AGENTS, check_action, make_agent
from park_env.core.vehicle import vehicle_preset
from park_env.registration import FREE_ID, TRACK_ID
from park_env.task.suites import TRAIN_SEEDS, get_suite, train_seed

NOISE_STREAM = 17  # the second word of the noise generator's seed
DATA_FORMAT = "arrow"  # pyarrow comes with minari; HDF5 would need h5py (minari[hdf5])
# Episodes are recorded into Minari's episode buffers directly: its DataCollector wrapper
# would need jax (minari[create]) to append steps.
MAX_NOISE = 2.0  # the action box is [-1, 1]: more noise is a random policy
TASK_ENV_IDS = {"free": FREE_ID, "tracking": TRACK_ID}


@dataclass(frozen=True)
class DatasetSpec:
    """What to record: ``episodes`` episodes of ``agent`` on ``suite`` from train seed
    ``seed``, with action noise of std ``noise``."""

    agent: str = "expert"
    suite: str = "standard"
    episodes: int = 300
    seed: int = 0
    noise: float = 0.0
    vehicle: str = DEFAULT_VEHICLE
    task: str = "free"

    def __post_init__(self) -> None:
        if self.task not in TASK_ENV_IDS:
            raise ValueError(f"task must be one of {list(TASK_ENV_IDS)}, got {self.task!r}")
        if self.agent not in BUILTIN_AGENTS:
            raise ValueError(f"agent must be one of {sorted(BUILTIN_AGENTS)}, got {self.agent!r}")
        get_suite(self.suite)
        vehicle_preset(self.vehicle)
        for name, value, low in (("episodes", self.episodes, 1), ("seed", self.seed, 0)):
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        if self.seed + self.episodes > len(TRAIN_SEEDS):
            raise ValueError(f"seed + episodes must be at most {len(TRAIN_SEEDS)}")
        if not (isinstance(self.noise, (int, float)) and 0 <= self.noise <= MAX_NOISE):
            raise ValueError(f"noise must be a number in [0, {MAX_NOISE}], got {self.noise!r}")

    @property
    def env_id(self) -> str:
        return TASK_ENV_IDS[self.task]

    @property
    def name(self) -> str:
        name = self.agent if self.noise == 0 else f"noisy-{self.agent}-{self.noise:g}"
        name = name.replace(".", "p")
        return name if self.task == "free" else f"{self.task}-{name}"

    @property
    def dataset_id(self) -> str:
        return f"park_env/{self.suite}/{self.name}-v0"

    def env_config(self) -> dict[str, Any]:
        return {"vehicle": self.vehicle, "suite": self.suite}


@contextmanager
def datasets_root(path: Path) -> Iterator[None]:
    """Minari reads and writes datasets under ``MINARI_DATASETS_PATH``: ``path`` meanwhile."""
    before = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(path.resolve())
    try:
        yield
    finally:
        if before is None:
            del os.environ["MINARI_DATASETS_PATH"]
        else:
            os.environ["MINARI_DATASETS_PATH"] = before


def _agent(spec: DatasetSpec) -> Agent:
    agent = make_agent(spec.agent, spec.vehicle)
    # The built-in agents of the free env act from the plan in the reset info and the base
    # observation's leading entries, which the tracking env's observation begins with too.
    if agent.env_id != FREE_ENV_ID or agent.env_config:
        raise ValueError(
            f"agent {spec.agent!r} acts in {agent.env_id} with {agent.env_config}; the dataset "
            f"records {spec.env_id} with the suite's config alone"
        )
    return agent


def record_episodes(
    env: gym.Env[Any, Any], spec: DatasetSpec
) -> tuple[list[Any], list[dict[str, Any]]]:
    """Drive ``spec.episodes`` episodes in ``env``: Minari episode buffers and end facts."""
    from minari.data_collector import EpisodeBuffer

    agent = _agent(spec)
    noise = np.random.default_rng([spec.seed, NOISE_STREAM])
    buffers, ends = [], []
    for i in range(spec.episodes):
        seed = train_seed(spec.seed + i)
        obs, info = env.reset(seed=seed)
        agent.reset(obs, info)
        observations, actions, rewards, terminations, truncations = [obs], [], [], [], []
        done = False
        while not done:
            action = check_action(agent, agent.act(obs))
            if spec.noise > 0:
                action = np.clip(action + noise.normal(0.0, spec.noise, 2), -1.0, 1.0)
            action = action.astype(np.float32)  # the action space's dtype, as stored
            obs, reward, terminated, truncated, info = env.step(action)
            observations.append(obs)
            actions.append(action)
            rewards.append(float(reward))
            terminations.append(bool(terminated))
            truncations.append(bool(truncated))
            done = terminated or truncated
        buffers.append(
            EpisodeBuffer(
                id=i,
                seed=seed,
                observations=observations,
                actions=actions,
                rewards=rewards,
                terminations=terminations,
                truncations=truncations,
            )
        )
        metrics = info["metrics"]
        ends.append(
            {
                "success": bool(metrics["success"]),
                "collision": bool(metrics["collision"]),
                "return": float(np.sum(rewards)),
            }
        )
    return buffers, ends


def summary(spec: DatasetSpec, dataset: Any, ends: Sequence[dict[str, Any]]) -> dict[str, Any]:
    returns = np.array([e["return"] for e in ends])
    return {
        "dataset_id": spec.dataset_id,
        "env_id": spec.env_id,
        "env_config": spec.env_config(),
        "agent": spec.agent,
        "noise_std": spec.noise,
        "episode_seeds": f"train_seed({spec.seed} + i), i = 0 … {spec.episodes - 1}",
        "episodes": int(dataset.total_episodes),
        "steps": int(dataset.total_steps),
        "success_share": float(np.mean([e["success"] for e in ends])),
        "collision_share": float(np.mean([e["collision"] for e in ends])),
        "return_mean": float(returns.mean()),
        "return_min": float(returns.min()),
        "return_max": float(returns.max()),
    }


def write_dataset(spec: DatasetSpec, out_dir: str | Path) -> tuple[Any, dict[str, Any]]:
    """Record ``spec`` as a Minari dataset under ``out_dir``; (the dataset, its summary).
    An existing dataset of the same id is refused (``ValueError`` naming it)."""
    try:
        from minari import create_dataset_from_buffers
    except ImportError:
        raise ValueError(
            "park-bench dataset needs Minari: pip install 'park_env[dataset]'"
        ) from None
    out = Path(out_dir)
    target = out / spec.dataset_id
    if target.exists():
        raise ValueError(f"{str(target)!r} exists: remove it or choose another --out")
    out.mkdir(parents=True, exist_ok=True)
    env = gym.make(spec.env_id, config=spec.env_config())
    try:
        buffers, ends = record_episodes(env, spec)
        noise = f" plus N(0, {spec.noise}²) noise, clipped to [-1, 1]" if spec.noise else ""
        with datasets_root(out), warnings.catch_warnings():
            # Minari advises a permalink and an email; the dataset's provenance is its summary.
            warnings.filterwarnings("ignore", message="`(code_permalink|author_email)`")
            dataset = create_dataset_from_buffers(
                spec.dataset_id,
                buffers,
                env=env,
                eval_env=env.spec,  # the same env: episodes are scored where they were recorded
                algorithm_name=f"park_env {spec.agent}{noise}",
                author="park_env",
                description=f"{spec.episodes} episodes of the park_env {spec.agent} in "
                f"{spec.env_id} ({spec.vehicle}, suite {spec.suite}){noise}; episode i is "
                f"reset(seed=train_seed({spec.seed} + i)).",
                data_format=DATA_FORMAT,
                requirements=["park_env"],
            )
    finally:
        env.close()
    facts = summary(spec, dataset, ends)
    (out / f"{spec.dataset_id}.summary.json").write_text(json.dumps(facts, indent=1) + "\n")
    return dataset, facts


# -- the command -------------------------------------------------------------------------------
def add_dataset_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``park-bench dataset`` (pair with :func:`run_dataset`)."""
    parser.add_argument(
        "--agent", default="expert", help=f"one of {sorted(BUILTIN_AGENTS)} (default expert)"
    )
    parser.add_argument("--suite", default="standard", help="scene suite (default standard)")
    parser.add_argument("--episodes", type=int, default=300, metavar="N", help="(default 300)")
    parser.add_argument(
        "--seed", type=int, default=0, metavar="S", help="episode i: train_seed(S + i)"
    )
    parser.add_argument(
        "--vehicle", default=DEFAULT_VEHICLE, help=f"vehicle preset (default {DEFAULT_VEHICLE})"
    )
    parser.add_argument(
        "--noise",
        type=float,
        default=0.0,
        metavar="SIGMA",
        help="std of Gaussian noise added to the agent's actions, which are then clipped to "
        "[-1, 1] (the stored actions are the clipped ones; default 0)",
    )
    parser.add_argument(
        "--task",
        default="free",
        choices=list(TASK_ENV_IDS),
        help="record the free env or the tracking env (its observation adds the expert's "
        "reference; default free)",
    )
    parser.add_argument(
        "--out", type=Path, required=True, metavar="DIR", help="Minari datasets root"
    )


def run_dataset(args: argparse.Namespace) -> int:
    """Run ``park-bench dataset``; returns the exit code (0 ok, 1 output error, 2 bad input)."""

    def work() -> tuple[DatasetSpec, dict[str, Any]]:
        spec = DatasetSpec(
            args.agent, args.suite, args.episodes, args.seed, args.noise, args.vehicle, args.task
        )
        return spec, write_dataset(spec, args.out)[1]

    code, done = guarded(work)
    if done is None:
        return code
    spec, facts = done
    print(
        f"wrote {args.out / spec.dataset_id}: {facts['episodes']} episodes, {facts['steps']} "
        f"steps, success {facts['success_share']:.3f}; load it with "
        f"MINARI_DATASETS_PATH={args.out} and minari.load_dataset({spec.dataset_id!r})",
        file=sys.stderr,
    )
    return EXIT_OK
