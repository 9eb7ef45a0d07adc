"""End-to-end tests of ``park-bench`` (in process) and of the named outcome scenes."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import pytest

from park_env.cli import AgentsCommand, main
from park_env.core.path import MAX_SAMPLE_SPACING, PathSamples
from park_env.core.plan_file import scene_of_plan_file
from park_env.core.planner import PlannerConfig, plan_parking
from park_env.core.scene import SceneParams
from park_env.core.vehicle import vehicle_preset
from park_env.task.named_scenes import NAMED_SCENES

SCENE_KEYS = {
    "slot_length",
    "goal_rear_gap",
    "kerb_gap",
    "parked_width",
    "parked_length",
    "street_width",
    "lateral_offset",
    "start_x",
}
VEHICLE_KEYS = {
    "name",
    "length",
    "width",
    "wheelbase",
    "rear_overhang",
    "max_steer",
    "max_steer_rate",
}
BOUND_KEYS = {f"delta{i}" for i in range(1, 8)} | {"delta_col", "delta_vel"}
PATH_KEYS = {"x", "y", "heading", "curvature", "s", "direction"}


def run_plan(tmp_path: Path, *options: str) -> tuple[int, dict]:
    out = tmp_path / "plan.json"
    code = main(["plan", *options, "--json", str(out)])
    return code, json.loads(out.read_text()) if out.exists() else {}


def test_plan_file_meets_the_contract(tmp_path: Path) -> None:
    code, data = run_plan(tmp_path, "--vehicle", "romeo-4r")
    assert code == 0
    assert SCENE_KEYS <= set(data["scene"])
    assert VEHICLE_KEYS <= set(data["vehicle"])
    for key in ("feasible", "continuous", "R1", "R2", "Lp", "delta", "speed", "delta_bounds"):
        assert key in data
    assert BOUND_KEYS <= set(data["delta_bounds"])
    assert data["feasible"] is True and data["continuous"] is True
    assert isinstance(data["delta"], float)
    assert all(set(p) >= PATH_KEYS for p in data["path"])

    path = PathSamples.from_records(data["path"])
    assert np.max(np.diff(path.s)) <= MAX_SAMPLE_SPACING
    assert np.all(np.isin(path.direction, (-1.0, 1.0)))
    scene = scene_of_plan_file(data)
    assert (path.x[0], path.y[0], path.heading[0]) == pytest.approx(scene.start_pose, abs=1e-9)
    assert (path.x[-1], path.y[-1], path.heading[-1]) == pytest.approx((0, 0, 0), abs=1e-6)
    # Rebuilt from the file alone, the scene confirms the path is collision-free and admissible.
    assert not scene.path_collides(path.poses)
    assert np.max(np.abs(path.curvature)) <= scene.vehicle.max_curvature + 1e-9


def test_scene_options_and_speed_reach_the_plan_file(tmp_path: Path) -> None:
    code, data = run_plan(
        tmp_path,
        "--vehicle",
        "romeo-3r",
        "--slot-length",
        "2.6",
        "--kerb-gap",
        "0.05",
        "--speed",
        "0.15",
        "--selector",
        "clearance",
    )
    assert code == 0
    assert data["scene"]["slot_length"] == 2.6
    assert data["scene"]["kerb_gap"] == 0.05
    assert data["vehicle"]["cruise_speed"] == 0.15
    assert data["selector"] == "clearance"
    assert data["outcome"] == "continuous" and data["speed"] == pytest.approx(0.15)


def test_json_to_stdout_and_summary_to_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "--vehicle", "car", "--json", "-"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["vehicle"]["name"] == "car"
    assert "car" in captured.err and "continuous" in captured.err
    assert len(captured.err.strip().splitlines()) == 1


def test_plot_writes_a_png(tmp_path: Path) -> None:
    png = tmp_path / "plan.png"
    assert main(["plan", "--vehicle", "romeo-3r", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000


def test_infeasible_scene_is_written_not_an_error(tmp_path: Path) -> None:
    # 1.14 L: below the one-shot limit and the multi-move planner's reach (1.18 L)
    code, data = run_plan(tmp_path, "--vehicle", "romeo-4r", "--slot-length", "2.4")
    assert code == 0
    assert data["feasible"] is False
    assert data["reason"]
    assert data["path"] == []


@pytest.mark.parametrize(
    ("options", "named"),
    [
        (["--slot-length", "-1"], "-1"),
        (["--slot-length", "0"], "0"),
        (["--street-width", "nan"], "nan"),
        (["--parked-length", "-2.5"], "-2.5"),
        (["--goal-rear-gap", "-0.1"], "-0.1"),
        (["--lateral-offset", "0.5", "--start-x", "3"], "start_x=3.0"),
        (["--speed", "0.05"], "0.05"),
        (["--speed", "nan"], "nan"),
    ],
)
def test_bad_input_exits_2_naming_the_value(
    options: list[str], named: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["plan", "--vehicle", "romeo-3r", *options]) == 2
    err = capsys.readouterr().err
    assert "error" in err
    assert named in err


@pytest.mark.parametrize("command", ["", "plan", "evaluate", "train", "dataset", "sweep"])
def test_help_shows_no_doubled_percent_sign(
    command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # argparse %-formats help= strings (where "%%" is a "%") but not descriptions.
    assert main([command, "--help"] if command else ["--help"]) == 0
    out = capsys.readouterr().out
    assert "usage: park-bench" in out and "%%" not in out


def test_a_command_without_its_extra_says_what_to_install(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # As in a base install (pip install . without [train]): the module cannot be imported.
    parser = argparse.ArgumentParser(prog="park-bench")
    subparsers = parser.add_subparsers(dest="command")
    AgentsCommand("evaluate", "no_such_package_for_park_env", "score agents", "Score.").add(
        subparsers
    )
    assert "(needs pip install 'park_env[train]')" in parser.format_help()
    args = parser.parse_args(["evaluate", "--agents", "expert", "--help"])
    assert args.func(args) == 2
    err = capsys.readouterr().err
    assert "no_such_package_for_park_env" in err and "pip install 'park_env[train]'" in err


def test_unknown_preset_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "--vehicle", "bus"]) == 2
    assert "'bus'" in capsys.readouterr().err


def test_missing_command_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    assert "command" in capsys.readouterr().err


@pytest.mark.parametrize("name", sorted(NAMED_SCENES))
def test_named_scene_gives_its_outcome(name: str) -> None:
    named = NAMED_SCENES[name]
    for selector in ("fuzzy", "clearance"):
        plan = plan_parking(named.scene(), PlannerConfig(selector=selector))
        assert plan.feasible, plan.reason
        assert plan.outcome is named.outcome, (selector, plan.reason)
        v = named.scene().vehicle
        assert plan.speed is not None
        if named.outcome.value == "reduced_speed":
            assert v.min_speed < plan.speed < v.cruise_speed
        else:
            assert plan.speed == v.cruise_speed
        assert (len(plan.stop_points) > 1) is (named.outcome.value == "discontinuous")


def test_named_scenes_are_romeo_scenes_covering_every_outcome() -> None:
    assert {s.vehicle for s in NAMED_SCENES.values()} <= {"romeo-3r", "romeo-4r"}
    assert {s.outcome.value for s in NAMED_SCENES.values()} == {
        "continuous",
        "reduced_speed",
        "discontinuous",
    }
    romeo = vehicle_preset("romeo-4r")
    assert math.isclose(NAMED_SCENES["romeo4r_continuous"].scene().slot_length, 2 * romeo.length)
    assert NAMED_SCENES["romeo4r_continuous"].params == SceneParams()


def test_unwritable_output_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "no-such-dir" / "plan.json"
    assert main(["plan", "--vehicle", "romeo-3r", "--json", str(missing)]) == 1
    assert "cannot write" in capsys.readouterr().err


def test_start_off_the_driving_line_gets_a_multi_move_plan(tmp_path: Path) -> None:
    options = ["--vehicle", "romeo-4r", "--start-x", "1", "--start-y", "1.0"]
    code, data = run_plan(tmp_path, *options, "--start-heading", "0.3")
    assert code == 0 and data["feasible"] is True
    assert (data["scene"]["start_y"], data["scene"]["start_heading"]) == (1.0, 0.3)
    assert data["outcome"] == "multi_move" and data["moves"] >= 2
    assert 0 < data["max_rate_ratio"] <= 1
    scene = scene_of_plan_file(data)
    path = PathSamples.from_records(data["path"])
    assert (path.x[0], path.y[0], path.heading[0]) == pytest.approx(scene.start_pose, abs=1e-9)
    assert not scene.path_collides(path.poses)


def test_below_the_one_shot_limit_the_multi_move_plan_is_written(tmp_path: Path) -> None:
    png = tmp_path / "mm.png"
    code, data = run_plan(tmp_path, "--vehicle", "car", "--slot-length", "6.1", "--plot", str(png))
    assert code == 0 and data["feasible"] is True and data["moves"] > 2
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
