"""PPO from RLlib (new API stack: EnvRunners, RLModule, Learner) on park_env.

Each EnvRunner steps one batched park_env vector env (``gym.make_vec``: N scenes per call,
next-step autoreset, what RLlib's EnvRunner expects) instead of N single envs: RLlib calls the
registered creator with ``num_envs`` (``gym_env_vectorize_mode="vector_entry_point"``). The
creator imports park_env itself, so remote EnvRunner processes register the ids too.

Seeds: ``--seed`` seeds RLlib (torch, numpy, random) and the envs' first reset; scene i of an
EnvRunner draws its episodes from training seeds of ``park_env.task.suites`` only.

RLlib pins its own gymnasium (ray 2.61: gymnasium 1.2.x); park_env supports gymnasium >= 1.2
(pyproject.toml), so install both in one environment:

    pip install -e . "ray[rllib]"
    python examples/rllib_ppo.py --iterations 50
"""

from __future__ import annotations

import argparse
from typing import Any

ENV_NAME = "park_env-batched"  # the name the creator is registered under with RLlib


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--env-id", default="park_env/ParallelParkingTrack-v0")
    p.add_argument("--seed", type=int, default=1, help="training seed index (park_env.task.suites)")
    p.add_argument("--iterations", type=int, default=20, help="algo.train() calls")
    p.add_argument("--num-env-runners", type=int, default=0, help="0: sample in this process")
    p.add_argument("--num-envs-per-env-runner", type=int, default=64, help="scenes per runner")
    p.add_argument("--train-batch-size", type=int, default=4096, help="env steps per iteration")
    p.add_argument("--minibatch-size", type=int, default=512)
    p.add_argument("--num-epochs", type=int, default=10)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument(
        "--max-episode-steps", type=int, default=None, help="episode limit (default: the env's)"
    )
    p.add_argument("--num-cpus", type=int, default=2, help="CPUs ray may use")
    args = p.parse_args(argv)
    for name in ("iterations", "num_envs_per_env_runner", "train_batch_size", "minibatch_size"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(args, name)}")
    if args.num_env_runners < 0:
        p.error(f"--num-env-runners must be >= 0, got {args.num_env_runners}")
    return args


def make_env(context: dict[str, Any]) -> Any:
    """RLlib's env creator: a single env, or with ``num_envs`` the batched vector env."""
    import gymnasium as gym

    import park_env  # noqa: F401  (registers the ids in this process)

    config = context.get("config") or {}
    if context.get("num_envs") is None:
        return gym.make(context["env_id"], config=config)
    return gym.make_vec(context["env_id"], num_envs=context["num_envs"], config=config)


def main(argv: list[str] | None = None) -> dict[str, Any]:
    args = parse_args(argv)
    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.tune.registry import register_env

    from park_env.task.suites import train_seed

    ray.init(num_cpus=args.num_cpus, include_dashboard=False, log_to_driver=False)
    register_env(ENV_NAME, make_env)
    config = {} if args.max_episode_steps is None else {"max_episode_steps": args.max_episode_steps}
    algo_config = (
        PPOConfig()
        .environment(ENV_NAME, env_config={"env_id": args.env_id, "config": config})
        .env_runners(
            num_env_runners=args.num_env_runners,
            num_envs_per_env_runner=args.num_envs_per_env_runner,
            gym_env_vectorize_mode="vector_entry_point",
        )
        .training(
            train_batch_size_per_learner=args.train_batch_size,
            minibatch_size=args.minibatch_size,
            num_epochs=args.num_epochs,
            lr=args.lr,
            gamma=args.gamma,
        )
        .debugging(seed=train_seed(args.seed))
    )
    algo = algo_config.build_algo()
    local_runner = getattr(algo, "env_runner", None)  # None with remote EnvRunners only
    env = None if local_runner is None else getattr(local_runner, "env", None)
    env_class = "" if env is None else type(env.unwrapped).__name__
    summary: dict[str, Any] = {}
    try:
        for iteration in range(1, args.iterations + 1):
            result = algo.train()
            runners = result.get("env_runners", {})
            summary = {
                "iteration": iteration,
                "env_steps": float(runners.get("num_env_steps_sampled_lifetime", 0)),
                "episodes": float(runners.get("num_episodes_lifetime", 0)),
                "episode_return_mean": float(runners.get("episode_return_mean", float("nan"))),
                "env_class": env_class,
            }
            print(
                f"iteration {iteration}/{args.iterations} env steps {summary['env_steps']:.0f} "
                f"episodes {summary['episodes']:.0f} "
                f"return {summary['episode_return_mean']:.2f}"
            )
    finally:
        algo.stop()
        ray.shutdown()
    return summary


if __name__ == "__main__":
    main()
