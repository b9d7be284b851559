"""The CLI's bad-input table (tests/bad_input.rs), row for row, through the bindings: each raises
shapeplan.Error (a ValueError) whose message is the CLI's (after `error: ` and the file's
location, which a dict has not) and whose `field` names the field. Infeasible collocation
bounds are a status in the library and in Python (not converging is never an exception), so
those two rows check the status the CLI turns into its exit code."""

import math
import re

import numpy as np
import pytest

import shapeplan
from conftest import REPO

NAN, INF = math.nan, math.inf
S = shapeplan
ARMS_THIRDS = {"body": 0.3334, "left-arm": 0.3333, "right-arm": 0.3333}

# (what as in tests/bad_input.rs, call, text the message contains, field)
ROWS = [
    ("animate of the wrong type (file)", lambda: S.Problem({"output": {"animate": "yes"}}),
     'animate: invalid type: string "yes", expected a boolean', "animate"),
    ("non-finite parameter (flag)", lambda: S.System("ballbot", set={"m_b": NAN}),
     "m_b: value NaN is not finite", "m_b"),
    ("non-finite parameter (file)", lambda: S.Problem({"set": {"m_b": INF}}),
     "set.m_b: must be a finite number", "set.m_b"),
    ("non-finite target (flag)", lambda: S.Problem(trajectory=S.line([2.0, INF], 5.0)),
     "trajectory.to: inf is not a finite number", "trajectory.to"),
    ("non-finite target (file)", lambda: S.Problem(trajectory=S.line([2.0, NAN], 5.0)),
     "trajectory.to: NaN is not a finite number", "trajectory.to"),
    ("non-finite duration (flag)", lambda: S.Problem(trajectory=S.line([2.0], INF)),
     "trajectory: duration: value inf is not finite", "trajectory"),
    ("shape vector of the wrong length", lambda: S.System("ballbot").gamma([0.1, 0.2, 0.3]),
     "qs: expected 2 values, got 3", "qs"),
    ("point of the wrong length (flag)", lambda: S.Problem(trajectory=S.line([1.0, 2.0, 3.0], 5.0)),
     "trajectory.to: expected [x] or [x, y] (metres), got 3 values", "trajectory.to"),
    ("point of the wrong length (file)",
     lambda: S.Problem(trajectory={"kind": "line", "to": [1.0, 2.0, 3.0], "duration": 5.0}),
     "trajectory.to: expected [x] or [x, y] (metres), got 3 values", "trajectory.to"),
    ("2D motion on a planar system", lambda: S.plan(system="cart-pole", trajectory=S.line([1.0, 1.0], 5.0)),
     "moves along y (max |y| = 1 m) but cart-pole has one position variable", "trajectory"),
    ("unknown system (flag)", lambda: S.System("segway"), "unknown system `segway`; allowed:", "system"),
    ("unknown system (file)", lambda: S.Problem(system="segway"),
     "system: unknown system `segway`; allowed:", "system"),
    ("unknown preset", lambda: S.Problem(preset="ijrr2099"), "unknown preset `ijrr2099`", "preset"),
    ("unknown parameter (file)", lambda: S.Problem(set={"m_a": 1.0}),
     "set.m_a: unknown parameter `m_a`", "set.m_a"),
    ("unknown shape set", lambda: S.Problem(contributions={"legs": 1.0}),
     "unknown shape set `legs`", "contributions"),
    ("unknown constrained shape (flag)",
     lambda: S.Problem(constrain=[S.constrain("alpha_ly", S.shape_hold(5))]),
     "unknown shape `alpha_ly`; allowed: phi_x, phi_y", "constrain[0].shape"),
    ("unknown trajectory kind (file)", lambda: S.Problem(trajectory={"kind": "circle"}),
     "unknown variant `circle`", "kind"),
    ("unknown objective (flag)", lambda: S.Problem(planner={"objective": "speed"}),
     "objective: unknown variant `speed`", "objective"),
    ("ratios not summing to 1 (flag)",
     lambda: S.Problem(system="ballbot-arms", contributions={"body": 0.5, "left-arm": 0.2}),
     "sum to 0.7", "contributions"),
    ("ratios not summing to 1 (file)", lambda: S.Problem(system="ballbot-arms", contributions={"body": 0.4}),
     "contributions: ratios sum to 0.4, they must sum to 1", "contributions"),
    ("negative ratio (flag)",
     lambda: S.Problem(system="ballbot-arms", contributions={"body": 1.5, "left-arm": -0.5}),
     "`left-arm` is -0.5; ratios must be >= 0", "contributions"),
    ("sequence with a jump (file)",
     lambda: S.Problem(trajectory=S.sequence(S.line([1.0], 3.0), S.hold(1.0, at=[0.5]))),
     "join 0 (between segments 0 and 1) is not C4", "trajectory"),
    ("Bézier of too low a degree (file)",
     lambda: S.Problem(trajectory=S.bezier([[0.0], [1.0], [2.0]], 5.0)), "degree 2 < 10", "trajectory"),
    ("too fast for the body's linear region (flag)", lambda: S.plan(trajectory=S.line([2.0], 1.0)),
     "beyond its linear region of 10°", "trajectory"),
    ("too fast for the arms' linear region (file)",
     lambda: S.plan(system="ballbot-arms", contributions=ARMS_THIRDS), "beyond its linear region of 55°",
     "trajectory"),
    ("infeasible bounds (collocation, flags)",
     lambda: S.collocate(collocation={"points": 21, "rest_at_end": True, "torque_limit": 0.001}),
     "infeasible", None),
    ("infeasible bounds (collocation, file)",
     lambda: S.collocate(S.Problem.from_toml("[collocation]\npoints = 21\nrest_at_end = true\n"
                                             "torque_limit = 0.001\n")),
     "infeasible", None),
    ("unknown collocation setting (file)", lambda: S.Problem(collocation={"nodes": 21}),
     "nodes: unknown field `nodes`, expected one of", "nodes"),
    ("non-finite collocation weight (flag)", lambda: S.Problem(collocation={"epsilon": NAN}),
     "NaN must be finite and >= 0", "collocation.epsilon"),
    ("dt not dividing the duration", lambda: S.plan(planner={"dt": 0.03}),
     "does not divide the duration", "planner.dt"),
    ("zero iteration limit (file)", lambda: S.Problem(planner={"max_iters": 0}),
     "planner.max_iters: must be >= 1", "planner.max_iters"),
    ("malformed TOML", lambda: S.Problem.from_toml('system = "ballbot"\n[planner\n', "bad.toml"),
     "bad.toml:2:9: ]: unclosed table", "]"),
    ("unknown top-level field", lambda: S.Problem(system="ballbot", speed=3),
     "speed: unknown field `speed`, expected one of", "speed"),
    ("unknown field inside a trajectory",
     lambda: S.Problem(trajectory={"kind": "line", "to": [2.0], "duration": 5.0, "speed": 1.0}),
     "speed: unknown field `speed`, expected one of `from`, `to`, `duration`, `offset`", "speed"),
    ("wrong type", lambda: S.Problem(planner={"dt": "fast"}), "dt:", "dt"),
    ("missing file", lambda: S.Problem.from_file("/nonexistent/scenario.toml"),
     "/nonexistent/scenario.toml: cannot read", None),
]


def test_every_row_of_the_cli_table_is_here():
    text = (REPO / "tests" / "bad_input.rs").read_text()
    cli_rows = re.findall(r'what: "((?:[^"\\]|\\.)*)"', text)
    assert [r[0] for r in ROWS] == cli_rows


@pytest.mark.parametrize("what,call,want,field", ROWS, ids=[r[0] for r in ROWS])
def test_bad_input_raises_error_naming_the_field(what, call, want, field):
    if what.startswith("infeasible bounds"):
        # A status, as in the library; the CLI exits 1 on it.
        assert call().status == want
        return
    with pytest.raises(shapeplan.Error) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert want in str(e.value), str(e.value)
    assert e.value.field == field, (str(e.value), e.value.field)


def test_a_file_error_keeps_file_line_and_column():
    with pytest.raises(shapeplan.Error) as e:
        S.Problem.from_toml("[set]\nm_b = inf\n", "mine.toml")
    assert str(e.value) == "mine.toml:2:7: set.m_b: must be a finite number"
    assert e.value.field == "set.m_b"


def test_bad_python_values_are_errors_not_crashes():
    for call, field in [
        (lambda: S.Problem(planner={"dt": object()}), "planner.dt"),
        (lambda: S.Problem({1: 2}), "(dict)"),
        (lambda: S.Problem(set={"m_b": 10 ** 30}), "set.m_b"),
        (lambda: S.System("ballbot").gamma("abc"), "qs"),
        (lambda: S.System("ballbot").gamma([0.0, NAN]), "qs[1]"),
        (lambda: S.System("ballbot").k0_qx({"body": "x"}), "contributions.body"),
        (lambda: S.Problem(42), "(problem)"),
        (lambda: S.System("ballbot").gamma(np.zeros((2, 2))), "qs"),
        (lambda: S.Problem().desired(dt=0.03), "dt"),
    ]:
        with pytest.raises(shapeplan.Error) as e:
            call()
        assert e.value.field == field, (str(e.value), e.value.field)
        assert str(e.value).startswith(field + ": "), str(e.value)
    deep: dict = {}
    deep["planner"] = deep
    with pytest.raises(shapeplan.Error):
        S.Problem(deep)


def test_error_attributes_default_to_none():
    e = shapeplan.Error("raised by hand")
    assert e.field is None and e.index is None
    with pytest.raises(shapeplan.Error) as caught:
        S.System("segway")
    assert caught.value.index is None


def test_issue_22_twins_refuse_at_once_and_name_the_keyword(tmp_path):
    """Issue 22's hostile classes through the bindings (helper `safe`): no hang, no crash, no
    work before a bad `out`, the keyword named, numpy integers taken as Python's."""
    import os
    import time

    fifo = tmp_path / "f.toml"
    os.mkfifo(fifo)
    start = time.monotonic()
    with pytest.raises(shapeplan.Error) as e:
        S.Problem.from_file(str(fifo))
    assert time.monotonic() - start < 10
    assert "a FIFO (named pipe), not a regular file" in str(e.value)
    with pytest.raises(shapeplan.Error) as e:
        S.Problem.from_file("/dev/zero")
    assert "a character device, not a regular file" in str(e.value)
    # Caps on sizes derived from a user's value, as the CLI's.
    with pytest.raises(shapeplan.Error) as e:
        S.simulate(S.Problem(simulation={"replan": {"hz": 50.0, "horizon": 1e12}}))
    assert "simulation.replan.horizon: 100000000000001 exceeds the cap" in str(e.value)
    # An unusable out is found before any trial runs (an hour-long study would fail fast).
    start = time.monotonic()
    for out, field in [("", "out"), ("/dev/full/x", "out")]:
        with pytest.raises(shapeplan.Error) as e:
            S.montecarlo(trials=100_000, out=out)
        assert e.value.field == field, str(e.value)
    assert time.monotonic() - start < 30
    # The sweep's out too, before the first of its 400 plans.
    start = time.monotonic()
    with pytest.raises(shapeplan.Error) as e:
        S.sweep(vary=["duration=2:10:400"], out="/dev/full/x")
    assert e.value.field == "out", str(e.value)
    assert "character device" in str(e.value), str(e.value)
    assert time.monotonic() - start < 30
    # numpy integers where Python's are taken.
    small = S.Problem(trajectory=S.line([0.5], 2.0), system="cart-pole")
    mc = S.montecarlo(small, trials=np.int64(1), seed=np.uint64(3), push_max=np.float32(5.0))
    assert (mc.trials, mc.seed) == (1, 3)
    # merge: a bare string, and its own input as out.
    with pytest.raises(shapeplan.Error) as e:
        S.montecarlo_merge("shards")
    assert e.value.field == "dirs", str(e.value)
    mc.write(str(tmp_path / "whole"))
    with pytest.raises(shapeplan.Error) as e:
        S.montecarlo_merge([str(tmp_path / "whole")], out=str(tmp_path / "whole"))
    assert "one of the shard folders" in str(e.value)


def test_issue_22_a_huge_array_is_refused_before_it_is_converted():
    import time

    big = np.zeros(50_000_000)
    start = time.monotonic()
    with pytest.raises(shapeplan.Error) as e:
        S.System("ballbot").gamma(big)
    assert e.value.field == "qs", str(e.value)
    assert "50000000 values" in str(e.value)
    with pytest.raises(shapeplan.Error) as e:
        S.Problem(trajectory={"kind": "bezier", "points": big, "duration": 10.0})
    assert "50000000 values" in str(e.value)
    assert time.monotonic() - start < 2


def test_a_state_estimate_too_slow_for_the_plant_is_refused_naming_the_key():
    """A replan-start estimate whose time constant the plant's unstable mode outruns is refused
    before any work, naming the key as the CLI does (`--replan-estimate` there)."""
    with pytest.raises(shapeplan.Error) as e:
        S.simulate(S.Problem(simulation={"replan": {"hz": 50.0, "estimate": 5.0}}))
    assert "simulation.replan.estimate" in str(e.value), str(e.value)
    assert "5 s is too slow for this system" in str(e.value), str(e.value)
