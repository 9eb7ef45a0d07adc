"""The ``park-bench`` command line.

Subcommands are registered in :func:`build_parser`, one ``add_<name>_parser`` and one
``cmd_<name>`` function each; ``cmd_<name>(args) -> int`` returns the exit code.

``park-bench evaluate`` scores agents on a suite (:mod:`agents.evaluate`); ``park-bench train``
trains an SB3 policy from a YAML config (:mod:`agents.train`); ``park-bench sweep`` trains one
over seeds and a grid, locally or on Ray (:mod:`agents.sweep`); ``park-bench dataset`` records
the expert's episodes as a Minari dataset (:mod:`agents.dataset`).

``park-bench plan`` plans a parallel-parking manoeuvre for one scene and writes the plan file
of the benchmark contract (``--json PATH``, ``-`` for stdout) and, with ``--plot``, a figure:
the one-shot planner for a start on the driving line, the multi-move planner
(:mod:`park_env.core.multi_move`) for a start off it or where no one-shot plan exists (both
:func:`park_env.core.planner.plan_parking`). A one-line summary goes to stderr. Exit codes:
0 for a plan (also an infeasible one, which is written with ``feasible: false``), 1 when an
output file cannot be written, 2 for bad input (the message names the bad value).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

from agents.command import EXIT_BAD_INPUT, EXIT_OK, EXIT_OUTPUT_ERROR, parse_or_exit_code
from park_env.core.delta import Outcome
from park_env.core.plan_file import plan_to_dict
from park_env.core.planner import SPLINES, Plan, PlannerConfig, plan_parking
from park_env.core.scene import SceneParams, build_scene
from park_env.core.selector import SELECTORS
from park_env.core.vehicle import PRESETS, VehicleParams, vehicle_preset

PROG = "park-bench"

# Scene options of ``plan``: flag → SceneParams field (metres).
SCENE_OPTIONS = {
    "--slot-length": "slot_length",
    "--street-width": "street_width",
    "--lateral-offset": "lateral_offset",
    "--start-x": "start_x",
    "--start-y": "start_y",
    "--goal-rear-gap": "goal_rear_gap",
    "--kerb-gap": "kerb_gap",
    "--parked-width": "parked_width",
    "--parked-length": "parked_length",
}


def _error(message: str) -> None:
    print(f"{PROG}: error: {message}", file=sys.stderr)


def add_plan_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "plan",
        help="plan a one-shot parking manoeuvre and write the plan file",
        description="Plan a one-shot continuous-curvature parallel-parking manoeuvre for one "
        "scene. Scene options default to the contract's vehicle-dependent defaults.",
    )
    p.add_argument("--vehicle", required=True, choices=sorted(PRESETS), help="vehicle preset")
    for flag, field in SCENE_OPTIONS.items():
        p.add_argument(flag, dest=field, type=float, default=None, metavar="M", help=f"{field} (m)")
    p.add_argument(
        "--start-heading",
        dest="start_heading",
        type=float,
        default=None,
        metavar="RAD",
        help="start_heading (rad, default 0)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=None,
        metavar="M/S",
        help="cruise speed v_ini, overriding the preset's; must be above its min_speed",
    )
    p.add_argument(
        "--selector", choices=sorted(SELECTORS), default="fuzzy", help="how Lp is chosen"
    )
    p.add_argument(
        "--spline",
        choices=list(SPLINES),
        default="clothoid",
        help="β-spline construction: clothoid target (default) or the seed's vertices on arcs",
    )
    p.add_argument("--json", metavar="PATH", help="write the plan file here ('-': stdout)")
    p.add_argument("--plot", metavar="PNG", help="write a figure of the plan here")
    p.set_defaults(func=cmd_plan)


def _vehicle(args: argparse.Namespace) -> VehicleParams:
    vehicle = vehicle_preset(args.vehicle)
    if args.speed is None:
        return vehicle
    try:
        return vehicle.with_changes(cruise_speed=args.speed)
    except ValueError as e:
        raise ValueError(
            f"--speed {args.speed!r} is not a valid cruise speed for {vehicle.name} "
            f"(min_speed {vehicle.min_speed} m/s): {e}"
        ) from None


def plan_summary_line(plan: Plan) -> str:
    """One human-readable line about a plan."""
    v = plan.scene.vehicle
    head = f"{v.name}, slot {plan.scene.slot_length:.3f} m"
    if not plan.feasible:
        return f"{head}: infeasible: {plan.reason}"
    assert plan.path is not None and plan.outcome is not None and plan.speed is not None
    tail = (
        f"path {plan.path.length:.2f} m, {len(plan.path)} samples, {plan.moves} move(s), "
        f"{len(plan.stop_points)} stop(s) before the goal, "
        f"max steering-rate ratio {plan.max_rate_ratio:.3f}"
    )
    if plan.design is None:
        return f"{head}: {plan.outcome.value} at {plan.speed:.3f} m/s; {tail}"
    r1, r2, lp = plan.design
    delta = f" delta={plan.delta:.3f} m" if plan.delta is not None else ""
    return (
        f"{head}: {plan.outcome.value} at {plan.speed:.3f} m/s; R1={r1:.3f} R2={r2:.3f} "
        f"Lp={lp:.3f} m{delta}; {tail}"
    )


PLOT_SUFFIXES = (".png", ".pdf", ".svg")  # what matplotlib writes as named


def check_output_paths(args: argparse.Namespace) -> None:
    """``ValueError`` naming a ``--json`` or ``--plot`` path that cannot be written as asked,
    before any work (so nothing is written halfway)."""
    if args.json is not None and not args.json.strip():
        raise ValueError("--json needs a file path or '-' for stdout, got ''")
    if args.plot is None:
        return
    plot = Path(args.plot)
    if not args.plot.strip() or plot.is_dir():
        raise ValueError(f"--plot must name an image file, got the folder {args.plot!r}")
    if plot.suffix.lower() not in PLOT_SUFFIXES:
        raise ValueError(
            f"--plot {args.plot!r}: the file name must end in one of {list(PLOT_SUFFIXES)}"
        )


def cmd_plan(args: argparse.Namespace) -> int:
    try:
        check_output_paths(args)
        vehicle = _vehicle(args)
        fields = [*SCENE_OPTIONS.values(), "start_heading"]
        params = SceneParams(**{field: getattr(args, field) for field in fields})
        scene = build_scene(vehicle, params)
        plan = plan_parking(scene, PlannerConfig(selector=args.selector, spline=args.spline))
    except ValueError as e:
        _error(str(e))
        return EXIT_BAD_INPUT
    try:
        text = json.dumps(plan_to_dict(plan), indent=1) + "\n"
        if args.json == "-":
            sys.stdout.write(text)
        elif args.json:
            Path(args.json).write_text(text)
        if args.plot:
            # matplotlib only when asked for
            from park_env.viz.plotting import save_multi_move_figure, save_plan_figure

            if plan.outcome is Outcome.MULTI_MOVE:
                save_multi_move_figure(plan, args.plot)
            else:
                save_plan_figure(plan, args.plot)
    except OSError as e:
        _error(f"cannot write output: {e}")
        return EXIT_OUTPUT_ERROR
    print(plan_summary_line(plan), file=sys.stderr)
    return EXIT_OK


@dataclass(frozen=True)
class AgentsCommand:
    """A subcommand implemented in ``agents/``, imported only when it is chosen or described
    (agents pull in gymnasium, torch and SB3): the module has ``add_<name>_arguments(parser)``
    and ``run_<name>(args) -> int``."""

    name: str
    module: str
    help: str
    description: str
    extras: str = "train"  # the install extras its imports come from (pyproject.toml)

    def add(self, subparsers: argparse._SubParsersAction) -> None:
        try:
            module = import_module(self.module)
        except ModuleNotFoundError as e:
            if (e.name or "").split(".")[0] in ("park_env", "agents"):
                raise  # a bug here, not a missing extra
            self._add_unavailable(subparsers, e.name or str(e))
            return
        p = subparsers.add_parser(self.name, help=self.help, description=self.description)
        getattr(module, f"add_{self.name}_arguments")(p)
        p.set_defaults(func=getattr(module, f"run_{self.name}"))

    def _add_unavailable(self, subparsers: argparse._SubParsersAction, missing: str) -> None:
        """The command without its extras installed (``pip install .`` alone): it is listed, and
        running it says what to install."""
        install = f"pip install 'park_env[{self.extras}]'"
        # No options (not even -h): whatever follows the command name is taken as is, and the
        # command only says what to install.
        p = subparsers.add_parser(
            self.name, help=f"{self.help} (needs {install})", add_help=False, prefix_chars="\0"
        )
        p.add_argument("ignored", nargs=argparse.REMAINDER)

        def unavailable(args: argparse.Namespace) -> int:
            _error(f"{self.name} needs {missing}, which is not installed: {install}")
            return EXIT_BAD_INPUT

        p.set_defaults(func=unavailable)


AGENTS_COMMANDS = (
    AgentsCommand(
        "evaluate",
        "agents.evaluate",
        "score agents on a suite: trajectory logs, metrics CSV, tables and figures",
        "Run each agent on the same seeded scenes of a suite and write trajectory logs, "
        "per-episode metrics, a table of means with 95% confidence intervals and figures.",
    ),
    AgentsCommand(
        "train",
        "agents.train",
        "train an SB3 policy from a YAML config, with evaluations and a run record",
        "Train a Stable-Baselines3 policy on a park_env environment from a YAML config "
        "(configs/), with periodic evaluation on held-out scenes and a run record.",
    ),
    AgentsCommand(
        "dataset",
        "agents.dataset",
        "record an agent's episodes in the free env as a Minari dataset",
        "Record the expert's (or another built-in agent's) episodes in "
        "park_env/ParallelParking-v0 as a Minari dataset, optionally with action noise.",
        extras="train,dataset",
    ),
    AgentsCommand(
        "sweep",
        "agents.sweep",
        "train a config over seeds and a grid, locally or on Ray, with a table and curves",
        "Train one YAML config over seeds and a grid of overrides, one after another or as "
        "Ray tasks; a table across seeds (95% intervals) and learning curves.",
    ),
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="park_env: continuous-curvature parallel-parking benchmark tools",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    add_plan_parser(subparsers)
    for command in AGENTS_COMMANDS:
        command.add(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``park-bench`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    args = parse_or_exit_code(parser, argv)
    if isinstance(args, int):
        return args
    if args.command is None:
        parser.print_usage(sys.stderr)
        _error("a command is required")
        return EXIT_BAD_INPUT
    code: int = args.func(args)
    return code


if __name__ == "__main__":
    sys.exit(main())
