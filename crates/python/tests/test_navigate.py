"""`shapeplan.navigate` is the CLI's `shapeplan navigate` (docs/navigation.md): the same
summary, the same files, the same errors with the field they name."""

import csv
import json
import subprocess

import numpy as np
import pytest

import shapeplan
from conftest import REPO, _cli, assert_close, assert_python_runs_during

ROOM = str(REPO / "examples" / "maps" / "room.toml")

# A 6 m × 4 m room with a wall at x = 3 (docs/navigation.md's navigation file).
WALL = """[map]
bounds = [[0.0, 0.0], [6.0, 4.0]]
resolution = 0.05
boxes = [{{ min = [2.8, 0.0], max = [3.2, {top}] }}]
[navigation]
start = [1.0, 1.0]
goal = [5.0, 1.0]
"""


def cli_error(*args):
    """The CLI's one error line, without `error: `."""
    out = subprocess.run([str(_cli()), *args], capture_output=True, text=True)
    assert out.returncode != 0, out.stdout
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), out.stderr
    return lines[0][len("error: "):]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def test_room_is_the_clis(cli, tmp_path):
    py_out, cli_out = tmp_path / "py", tmp_path / "cli"
    nav = shapeplan.navigate(ROOM, out=str(py_out))
    want = cli("navigate", ROOM, "--json", "--out", str(cli_out))
    assert_close(nav.to_dict(), want)
    # The same files; plan.json differs only by the measured wall time.
    names = sorted(p.name for p in cli_out.iterdir())
    assert names == sorted(p.name for p in py_out.iterdir())
    assert {"plan.csv", "plan.json", "route.csv", "clearance.csv", "navigation.json"} <= set(names)
    for name in names:
        if name == "plan.json":
            assert_close(json.loads((py_out / name).read_text()),
                         json.loads((cli_out / name).read_text()))
        else:
            assert (py_out / name).read_bytes() == (cli_out / name).read_bytes(), name
    # The getters hold the files' numbers.
    np.testing.assert_array_equal(nav.route, np.array(want["route"]))
    assert nav.route.shape == (len(want["route"]), 2) and len(want["route"]) > 2
    head, clear = read_csv(cli_out / "clearance.csv")
    assert head == ["t_s", "x_m", "y_m", "clearance_m", "ground_clearance_m"]
    np.testing.assert_allclose(nav.t, clear[:, 0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(nav.clearance, clear[:, 3], rtol=1e-15, atol=0)
    np.testing.assert_allclose(nav.ground_clearance, clear[:, 4], rtol=1e-15, atol=0)
    # Every part is at least as near as the ball alone.
    assert (nav.clearance <= nav.ground_clearance).all()
    np.testing.assert_allclose(nav.plan.world[:, :2], clear[:, 1:3], rtol=1e-15, atol=0)
    assert nav.min_clearance == want["min_clearance_m"] == nav.clearance.min()
    assert nav.min_clearance >= nav.margin == want["margin_m"]
    assert nav.scale == want["scale"] and nav.duration == want["duration_s"]
    assert nav.system == want["system"] == "ballbot"
    assert nav.tries == want["tries"] and any(not t["holds"] for t in nav.tries)
    assert nav.plan.feasible and nav.t[-1] == pytest.approx(nav.duration)


def test_navigate_releases_the_gil():
    assert_python_runs_during(lambda: shapeplan.navigate(ROOM))


def test_a_planar_system_is_refused(tmp_path):
    path = tmp_path / "planar.toml"
    path.write_text('system = "planar-ballbot"\n' + WALL.format(top=3.0))
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(str(path))
    assert e.value.field == "map"
    assert "a 2D map needs a system with x and y" in str(e.value)
    assert str(e.value) == cli_error("navigate", str(path))


def test_an_unreachable_goal_names_the_field(tmp_path):
    path = tmp_path / "closed.toml"
    path.write_text(WALL.format(top=4.0))  # the wall closes the room
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(path)  # a PathLike too
    assert e.value.field == "navigation.goal"
    assert "(5, 1) cannot be reached" in str(e.value) and "\n" not in str(e.value)
    assert str(e.value) == cli_error("navigate", str(path))


def test_bad_files_name_the_file_and_the_field(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(WALL.format(top=3.0).replace("max = [3.2", "max = [2.0"))
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(str(path))
    assert e.value.field == "map.boxes[0].max"
    assert str(e.value) == cli_error("navigate", str(path))
    path.write_text('system = "no-such"\n' + WALL.format(top=3.0))
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(str(path))
    assert e.value.field == "system"
    assert str(e.value) == cli_error("navigate", str(path))
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(str(tmp_path / "missing.toml"))
    assert e.value.field is None and "missing.toml" in str(e.value)


def test_out_is_checked_before_the_work(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    with pytest.raises(shapeplan.Error) as e:
        # The file would not even parse: the output is refused first, as the CLI's.
        shapeplan.navigate(str(tmp_path / "missing.toml"), out=str(blocker / "x"))
    assert e.value.field == "out"


DOOR = str(REPO / "examples" / "maps" / "door.toml")
SURVEILLANCE = str(REPO / "examples" / "maps" / "surveillance.toml")


def test_a_line_map_and_a_surveillance_loop_are_the_clis(cli, tmp_path):
    # The planar ballbot on the door's line map, the ballbot round the surveillance loop:
    # the same summary and the same files (map.svg, map.json among them) as the CLI's.
    for name, path in [("door", DOOR), ("surveillance", SURVEILLANCE)]:
        py_out, cli_out = tmp_path / name / "py", tmp_path / name / "cli"
        nav = shapeplan.navigate(path, out=str(py_out))
        want = cli("navigate", path, "--json", "--out", str(cli_out))
        assert_close(nav.to_dict(), want)
        names = sorted(p.name for p in cli_out.iterdir())
        assert names == sorted(p.name for p in py_out.iterdir())
        assert {"map.svg", "map.json"} <= set(names)
        for f in ["map.svg", "map.json", "route.csv", "clearance.csv"]:
            assert (py_out / f).read_bytes() == (cli_out / f).read_bytes(), (name, f)
        assert nav.min_clearance >= nav.margin
    door = shapeplan.navigate(DOOR)
    assert door.system == "planar-ballbot"
    # A line map's route: the straight leg along x, at y = 0.
    assert door.route.shape == (2, 2) and np.all(door.route[:, 1] == 0.0)
    loop = shapeplan.navigate(SURVEILLANCE)
    # Round and back to the start, twice.
    assert np.array_equal(loop.route[0], loop.route[-1])
    half = (len(loop.route) - 1) // 2
    np.testing.assert_array_equal(loop.route[: half + 1], loop.route[half:])


def test_a_line_map_on_a_3d_system_and_a_bad_waypoint_name_their_field(tmp_path):
    path = tmp_path / "line.toml"
    path.write_text("[map]\nline = { bounds = [0.0, 6.0] }\n[navigation]\nstart = 1.0\ngoal = 5.0\n")
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(str(path))
    assert e.value.field == "map.line"
    assert str(e.value) == cli_error("navigate", str(path))
    path.write_text(WALL.format(top=3.0).replace("goal =", "waypoints = [[3.0, 1.0]]\ngoal ="))
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.navigate(str(path))
    assert e.value.field == "navigation.waypoints[0]"
    assert "inside an obstacle" in str(e.value)
    assert str(e.value) == cli_error("navigate", str(path))


CROSSING = str(REPO / "examples" / "maps" / "crossing.toml")


def test_simulate_is_the_clis_navigate_simulate(cli, tmp_path):
    # The closed loop among the crossing's mover, replanning: the CLI's `--simulate` twin.
    py_out, cli_out = tmp_path / "py", tmp_path / "cli"
    nav = shapeplan.navigate(CROSSING, out=str(py_out), simulate=True)
    want = cli("navigate", CROSSING, "--simulate", "--json", "--out", str(cli_out))
    # Each replan's wall time is measured, not computed.
    assert_close(nav.to_dict(), want,
                 skip=("wall_time_s", "time_s", "replan_time_max_s", "replan_time_median_s"))
    names = sorted(p.name for p in cli_out.iterdir())
    assert names == sorted(p.name for p in py_out.iterdir())
    assert {"signals.csv", "sim_clearance.csv", "drive.json", "navigation.json"} <= set(names)
    for name in ("signals.csv", "sim_clearance.csv", "route.csv", "clearance.csv"):
        assert (py_out / name).read_bytes() == (cli_out / name).read_bytes(), name
    assert nav.simulation is not None and len(nav.simulated_clearance) == len(nav.simulation.t)
    assert nav.simulated_clearance.min() == pytest.approx(want["min_static_clearance_m"])
    # Without `simulate`, no run.
    plain = shapeplan.navigate(ROOM)
    assert plain.simulation is None and plain.simulated_clearance is None


def test_navigation_json_records_the_task(cli):
    want = cli("navigate", ROOM, "--json")
    assert shapeplan.navigate(ROOM).to_dict()["task"] == want["task"]
    assert want["task"]["task"] == "goto" and want["task"]["loops"] == 1


def test_a_problem_from_a_navigation_file_is_its_route(cli, tmp_path):
    # `Problem.from_file` navigates a navigation document as `simulate --scenario` does: the
    # problem's desired trajectory is the route's, not the default line with the map dropped.
    problem = shapeplan.Problem.from_file(ROOM)
    plain = shapeplan.navigate(ROOM).to_dict()
    desired = problem.desired()
    np.testing.assert_allclose(desired["position"][0], plain["route"][0], atol=1e-12)
    np.testing.assert_allclose(desired["position"][-1], plain["route"][-1], atol=1e-12)
    assert problem.duration != shapeplan.Problem().duration
    # Its closed loop is the CLI's; the CLI's summary adds the navigation's clearances.
    want = cli("simulate", "--scenario", ROOM, "--json")
    assert set(want.pop("navigation")) >= {"route", "planned_min_clearance_m"}
    assert_close(shapeplan.simulate(problem).to_dict(), want)
    # The study of a navigation file runs the route too, as the CLI's.
    want = cli("montecarlo", "--scenario", ROOM, "--trials", "2", "--json")
    assert_close(shapeplan.montecarlo(ROOM, trials=2).to_dict(), want,
                 skip=("wall_time_s", "time_s"))


def test_a_problem_refuses_what_only_navigate_runs(tmp_path):
    # Moving obstacles are `navigate(path, simulate=True)`'s; a [trajectory] beside a map,
    # or a map without a [navigation], is refused at its key, as under the CLI.
    movers = tmp_path / "movers.toml"
    movers.write_text(WALL.format(top=3.0)
                      + "[[movers]]\nradius = 0.3\npath = [[3.5, 3.0, 0.0], [3.5, 0.0, 3.0]]\n")
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.Problem.from_file(movers)
    assert e.value.field == "movers" and "movers.toml:" in str(e.value)
    assert "navigate FILE --simulate" in str(e.value)
    both = tmp_path / "both.toml"
    both.write_text(WALL.format(top=3.0)
                    + '[trajectory]\nkind = "line"\nto = [1.0, 0.0]\nduration = 4.0\n')
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.Problem.from_file(both)
    assert e.value.field == "trajectory"
    lone = tmp_path / "lone.toml"
    lone.write_text(WALL.format(top=3.0).split("[navigation]")[0])
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.Problem.from_file(lone)
    assert e.value.field == "map" and "needs a [navigation]" in str(e.value)


def test_a_problem_s_navigation_errors_give_the_key_s_line_and_column(tmp_path):
    # As under `simulate --scenario` (tests/navigation.rs): the document's own keys are placed.
    path = tmp_path / "n.toml"
    text = WALL.format(top=3.0).replace("goal = [5.0, 1.0]", "goal = [7.0, 1.0]")
    path.write_text(text)
    line = text[:text.index("goal")].count("\n") + 1
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.Problem.from_file(path)
    assert f"n.toml:{line}:1: navigation.goal: (7, 1) is off the map" in str(e.value)
    assert e.value.field == "navigation.goal"
