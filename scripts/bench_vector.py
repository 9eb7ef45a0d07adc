"""Batched vector env throughput: env steps per second and SB3 PPO training steps per second.

Env steps per second, all in this one process: highway-env's ``parking-v0``, the single env
``park_env/ParallelParking-v0`` and :class:`park_env.envs.vector.ParkingVecEnv` with N scenes
(``--sizes``, default 1, 64, 1024, 8192). Every env simulates 0.1 s per step: ours at
``policy_frequency`` 10 (the default), ``parking-v0`` configured to ``policy_frequency`` 10 and
``simulation_frequency`` 10. Actions are uniform in [-1, 1] from a seeded generator. Only the
step calls are timed: the reset at construction is excluded (and reported: a reset plans every
scene), the resets after an episode end (autoresets, inside the vector env's step) are
included. Each env is stepped in ``--repeats`` round-robin rounds of ``--seconds`` of stepping
each, so that load from other jobs on the machine spreads over all envs alike; the best round
is reported.

PPO training steps per second: SB3 ``PPO("MlpPolicy")`` (default network, two hidden layers of
64 for policy and value) on the single env under ``SubprocVecEnv`` (one worker process per env;
``--subproc-envs``, default 2 and 8) against PPO on ``ParkingVecEnv`` (``--ppo-vec-envs``,
default 64 scenes), with the same samples per update ``n_envs × n_steps`` (``--samples``,
default 2048), the same minibatch size (``--batch-sizes``, default SB3's 64 and the shipped
training configs' 2048) and epochs (SB3's 10), for ``--ppo-timesteps`` timesteps (default
20480, ten updates). The wall time of ``learn()`` is measured (construction excluded), and,
by a callback, the part spent collecting rollouts (env steps and policy inference); the rest is
the gradient updates, which are the same work for every set-up. Best of ``--ppo-repeats``
round-robin runs.

The measurements and the report are :mod:`agents.vector_bench`'s; this command runs them and
writes the files. Run from the repository root: ``python scripts/bench_vector.py`` (writes
``results/vector/``: ``bench.md``, ``env_steps.csv``, ``turnover.csv``, ``ppo.csv``); about
5-6 minutes with the defaults on two cores.
"""

from __future__ import annotations

import argparse
import csv
import os
import tempfile
from pathlib import Path
from typing import Any

import torch

from agents.provenance import git_sha
from agents.vector_bench.env_steps import (
    ENV_STEPS_HEADER,
    EnvBench,
    env_benches,
    env_steps_rows,
    measure_envs,
)
from agents.vector_bench.ppo import (
    PPO_HEADER,
    PPOBench,
    measure_ppo,
    ppo_benches,
    ppo_rows,
    short_episode_ppo_benches,
)
from agents.vector_bench.report import BenchSettings, report, with_make_vec_section
from agents.vector_bench.targets import BATCHED_IDS, TARGET_N
from agents.vector_bench.turnover import (
    TURNOVER_HEADER,
    TurnoverBench,
    measure_turnover,
    regenerated_section,
    replace_turnover,
    turnover_banks,
    turnover_rows,
    turnover_verdicts,
)
from park_env.plan_bank import PlanBank


def write_csv(path: Path, header: list[str], rows: list[list[Any]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def write_csvs(
    out: Path,
    envs: list[EnvBench],
    ppo: list[PPOBench],
    turnover: list[TurnoverBench],
    env_steps: bool = True,
) -> None:
    """The rounds of every measurement, a CSV per section (``env_steps``: also the env steps
    section's, which a turnover-only run leaves as it was)."""
    if env_steps:
        write_csv(out / "env_steps.csv", ENV_STEPS_HEADER, env_steps_rows(envs))
    if turnover:
        write_csv(out / "turnover.csv", TURNOVER_HEADER, turnover_rows(turnover))
    if ppo:
        write_csv(out / "ppo.csv", PPO_HEADER, ppo_rows(ppo))


def settings_of(args: argparse.Namespace) -> BenchSettings:
    return BenchSettings(
        args.repeats,
        args.seconds,
        args.turnover_repeats,
        args.samples,
        args.ppo_timesteps,
        args.torch_threads,
        args.ppo_repeats,
    )


def turnover_only(
    args: argparse.Namespace, command: str, load_start: tuple[float, ...], commit: str
) -> None:
    """Measure the turnover section alone and put it, with its target lines, into the report
    in place of the old ones (the other sections stand as they were measured)."""
    report_path = args.out / "bench.md"
    if not report_path.exists():
        raise SystemExit(f"--turnover-only replaces a section of {report_path}, which is missing")
    with tempfile.TemporaryDirectory(prefix="park_env_bank_") as cache:
        banks = turnover_banks(args.turnover_sizes, Path(cache), args.bank_workers)
        items = measure_turnover(
            args.turnover_envs, args.turnover_sizes, banks, args.turnover_repeats
        )
        load = (load_start, os.getloadavg())
        section = regenerated_section(items, banks, args.turnover_repeats, command, commit, load)
    try:
        text = replace_turnover(report_path.read_text(), section, turnover_verdicts(items))
    except ValueError as e:
        raise SystemExit(str(e)) from None
    report_path.write_text(text)
    write_csvs(args.out, [], [], items, env_steps=False)
    print("\n".join(section))
    print("\n".join(turnover_verdicts(items)))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/vector"))
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 64, 1024, 8192])
    parser.add_argument("--seconds", type=float, default=1.5, help="stepping per env per round")
    parser.add_argument("--repeats", type=int, default=3, help="env rounds (best kept)")
    parser.add_argument("--ppo-timesteps", type=int, default=20480)
    parser.add_argument("--ppo-repeats", type=int, default=2, help="PPO runs (best kept)")
    parser.add_argument("--subproc-envs", type=int, nargs="+", default=[2, 8])
    parser.add_argument("--ppo-vec-envs", type=int, nargs="+", default=[64])
    parser.add_argument("--samples", type=int, default=2048, help="n_envs × n_steps per update")
    parser.add_argument("--batch-sizes", type=int, nargs="+", default=[64, 2048])
    parser.add_argument("--torch-threads", type=int, default=1)
    parser.add_argument("--no-ppo", action="store_true", help="env steps only")
    parser.add_argument("--turnover-envs", nargs="+", default=list(BATCHED_IDS))
    parser.add_argument("--turnover-sizes", type=int, nargs="+", default=[1, 64, TARGET_N])
    parser.add_argument("--turnover-repeats", type=int, default=2, help="rounds (best kept)")
    parser.add_argument("--bank-workers", type=int, default=None, help="default: one per core")
    parser.add_argument("--ppo-short-limit", type=int, default=50, help="short episodes, steps")
    parser.add_argument("--no-turnover", action="store_true", help="no turnover section")
    parser.add_argument(
        "--turnover-only",
        action="store_true",
        help="measure the turnover section only and replace it (and its target lines) in the "
        "existing report, keeping the other sections",
    )
    args = parser.parse_args(argv)
    positive = ("seconds", "repeats", "ppo_timesteps", "ppo_repeats", "samples", "torch_threads")
    for name in (*positive, "turnover_repeats", "ppo_short_limit"):
        if getattr(args, name) <= 0:
            parser.error(f"--{name.replace('_', '-')} must be > 0, got {getattr(args, name)}")
    if args.turnover_only and args.no_turnover:
        parser.error("--turnover-only and --no-turnover exclude each other")
    torch.set_num_threads(args.torch_threads)
    args.out.mkdir(parents=True, exist_ok=True)
    command = " ".join(["python scripts/bench_vector.py", *(argv or [])])
    load_start = os.getloadavg()
    commit = git_sha(short=True) or "unknown"
    if args.turnover_only:
        turnover_only(args, command, load_start, commit)
        return

    envs = env_benches(args.sizes)
    measure_envs(envs, args.seconds, args.repeats)
    for b in envs:
        b.release()
    with tempfile.TemporaryDirectory(prefix="park_env_bank_") as cache:
        root = Path(cache)  # a cold cache: the report gives what a first run pays
        turnover: list[TurnoverBench] = []
        banks: dict[int, tuple[PlanBank, float, float]] = {}
        if not args.no_turnover:
            banks = turnover_banks(args.turnover_sizes, root, args.bank_workers)
            turnover = measure_turnover(
                args.turnover_envs, args.turnover_sizes, banks, args.turnover_repeats
            )
        ppo: list[PPOBench] = []
        if not args.no_ppo:
            ppo = ppo_benches(args.subproc_envs, args.ppo_vec_envs, args.samples, args.batch_sizes)
            for n in args.ppo_vec_envs:
                ppo += short_episode_ppo_benches(
                    n,
                    args.samples,
                    max(args.batch_sizes),
                    args.ppo_short_limit,
                    args.ppo_timesteps,
                    args.ppo_repeats,
                    root,
                )
            measure_ppo(ppo, args.ppo_timesteps, args.ppo_repeats)

        load = (load_start, os.getloadavg())
        text = report(envs, ppo, turnover, banks, settings_of(args), load, command, commit)
    report_path = args.out / "bench.md"
    # keep the gym.make_vec section that scripts/bench_make_vec.py writes at the end
    old = report_path.read_text() if report_path.exists() else ""
    report_path.write_text(with_make_vec_section(text, old))
    write_csvs(args.out, envs, ppo, turnover)
    print(text)


if __name__ == "__main__":
    import sys

    main(sys.argv[1:])
