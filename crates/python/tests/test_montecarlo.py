"""The Monte Carlo study from Python (shapeplan.montecarlo, montecarlo_merge) against the CLI's
`shapeplan montecarlo`: the same settings write the same bytes, the per-trial columns are
trials.csv's, shards merge into one run, every bad setting of the CLI's hostile-case table is
a shapeplan.Error naming the field, and the study releases the GIL and stops at Ctrl-C."""

import _thread
import csv
import json
import re
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import shapeplan
from conftest import REPO, _cli, assert_close, assert_python_runs_during

# A short study (a 0.5 m line in 2 s on the cart-pole, replanning at 25 Hz): 5 trials take a
# fraction of a second.
SCENARIO = {"system": "cart-pole", "trajectory": {"kind": "line", "to": [0.5], "duration": 2.0},
            "simulation": {"replan": {"hz": 25.0}}}
TOML = ('system = "cart-pole"\n[trajectory]\nkind = "line"\nto = [0.5]\nduration = 2.0\n'
        '[simulation]\nreplan = { hz = 25.0 }\n')
# Every setting away from its default, as keywords (the document's [montecarlo] keys) and as
# the CLI's flags.
SETTINGS = dict(trials=5, seed=3, mismatch_max=0.1, push_max=20.0, push_duration=0.3,
                noise={"angle_deg": 0.1, "rate_deg_s": 1.0}, friction="off", offset_max=0.01)
FLAGS = ["--trials", "5", "--seed", "3", "--mismatch-max", "0.1", "--push-max", "20",
         "--push-duration", "0.3", "--noise", "0.1,1", "--friction", "off", "--offset-max",
         "0.01"]
# The files that are the same bytes whoever wrote them (timing.csv holds measured times).
SAME = ["manifest.json", "trials.csv", "summary.json", "summary.md", "final_error_cdf.svg",
        "survival.svg"]


def run_cli(*args):
    out = subprocess.run([str(_cli()), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.fixture(scope="module")
def cli_study(tmp_path_factory):
    """The CLI's study of SCENARIO with SETTINGS: its folder and its `--json` document."""
    root = tmp_path_factory.mktemp("cli")
    (root / "s.toml").write_text(TOML)
    doc = json.loads(run_cli("montecarlo", "--scenario", str(root / "s.toml"), *FLAGS,
                             "--out", str(root / "out"), "--json"))
    return root, doc


def same_files(a, b, names=SAME):
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


@pytest.mark.parametrize("form", ["dict", "Problem", "file"])
def test_a_python_study_writes_the_cli_files_byte_for_byte(cli_study, tmp_path, form):
    root, doc = cli_study
    problem = {"dict": SCENARIO, "Problem": shapeplan.Problem(SCENARIO),
               "file": str(root / "s.toml")}[form]
    mc = shapeplan.montecarlo(problem, **SETTINGS, out=tmp_path / "py")
    same_files(root / "out", tmp_path / "py")
    assert (tmp_path / "py" / "timing.csv").exists()
    # `to_dict()` is what `--json` printed, number for number.
    assert_close(mc.to_dict(), doc, tol=0.0)
    assert mc.whole and mc.shard == "1/1" and mc.range == (0, 5) and len(mc) == 5 * 4
    assert (mc.system, mc.seed, mc.trials) == ("cart-pole", 3, 5)
    assert mc.manifest == json.loads((root / "out" / "manifest.json").read_text())
    assert mc.settings_hash == doc["settings_hash"]


def test_the_default_settings_are_the_cli_defaults(tmp_path):
    (tmp_path / "s.toml").write_text(TOML)
    run_cli("montecarlo", "--scenario", str(tmp_path / "s.toml"), "--trials", "2",
            "--out", str(tmp_path / "cli"))
    shapeplan.montecarlo(SCENARIO, trials=2, out=tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    # The defaults, as the CLI's help gives them and the docstring.
    usage = run_cli("montecarlo", "--help").replace("\n", " ")
    doc = shapeplan.montecarlo.__doc__.replace("\n", " ")
    for name, flag in [("trials", "--trials"), ("seed", "--seed"),
                       ("mismatch_max", "--mismatch-max"), ("push_duration", "--push-duration")]:
        default = re.search(rf"{flag} <\w+>.*?Default: ([0-9]+(?:\.[0-9]+)?)", usage).group(1)
        assert re.search(rf"`{name}` \([^)]*?{re.escape(default)}\)", doc), name
    # Defaults that scale with the robot (docs/montecarlo.md): the same rule in both.
    for name, flag, rule in [("push_max", "--push-max", "10 % of the robot's balancing weight"),
                             ("offset_max", "--offset-max", "3 % of")]:
        assert re.search(rf"{flag} <\w+>.*?Default: {re.escape(rule)}", usage), flag
        assert re.search(rf"`{name}` \([^)]*?{re.escape(rule)}", doc), name


def test_columns_are_the_rows_of_trials_csv(tmp_path):
    mc = shapeplan.montecarlo(SCENARIO, **SETTINGS, out=tmp_path)
    with open(tmp_path / "trials.csv") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    cols = mc.columns()
    assert list(cols) == header
    assert all(len(v) == len(rows) == 20 for v in cols.values())
    for j, name in enumerate(header):
        file_values = [r[j] for r in rows]
        got = cols[name]
        if got.dtype.kind == "U":
            assert list(got) == file_values, name
        elif got.dtype == np.uint64:
            assert got.tolist() == [int(v) for v in file_values], name
        else:
            assert got.dtype == np.float64, name
            # Shortest round-trip text: the same doubles, bit for bit.
            assert got.tolist() == [float(v) for v in file_values], name
    # One architecture's rows: the trials in order.
    fig4 = mc.columns("fig4")
    assert fig4["trial"].tolist() == list(range(5))
    assert set(fig4["architecture"]) == {"fig4"}
    np.testing.assert_array_equal(fig4["final_error_m"],
                                  cols["final_error_m"][cols["architecture"] == "fig4"])
    # The measured times: timing.csv's columns.
    timing = mc.timing()
    with open(tmp_path / "timing.csv") as f:
        t_rows = list(csv.reader(f))
    assert list(timing) == t_rows[0]
    assert timing["replan_max_ms"].tolist() == [float(r[3]) for r in t_rows[1:]]
    assert mc.timing("open-loop")["replan_max_ms"].tolist() == [0.0] * 5


def test_summary_is_summary_json_and_agrees_with_the_columns(tmp_path):
    mc = shapeplan.montecarlo(SCENARIO, **SETTINGS, out=tmp_path)
    want = json.loads((tmp_path / "summary.json").read_text())["architectures"]
    assert mc.summary == want
    assert [s["architecture"] for s in mc.summary] == ["open-loop", "fig4", "replan",
                                                       "replan-open-loop"]
    # Recomputed from the columns: survival and nearest-rank quantiles of the survivors.
    for s in mc.summary:
        c = mc.columns(s["architecture"])
        # A degraded trial (most replans failed) did not fall: it survived, but is no success.
        ok = np.isin(c["status"], ["completed", "degraded"])
        success = c["status"] == "completed"
        assert s["survived"] == ok.sum() and s["success_rate"] == success.mean()
        assert s["degraded"] == (c["status"] == "degraded").sum()
        e = np.sort(c["final_error_m"][ok])
        if len(e):
            assert s["metrics"]["final_error_m"]["median"] == e[round(0.5 * (len(e) - 1))]
            assert s["metrics"]["final_error_m"]["max"] == e[-1]


def test_shards_from_python_and_the_cli_merge_into_one_run(cli_study, tmp_path):
    root, doc = cli_study
    whole = shapeplan.montecarlo(SCENARIO, **SETTINGS)
    dirs = [tmp_path / f"s{k}" for k in (1, 2, 3)]
    part = shapeplan.montecarlo(SCENARIO, **SETTINGS, shard="1/3", out=dirs[0])
    assert not part.whole and part.shard == "1/3" and part.range == (0, 1)
    # A shard's `to_dict()` is its manifest, as the CLI's `--json` prints it.
    assert part.to_dict() == json.loads((dirs[0] / "manifest.json").read_text())
    assert not (dirs[0] / "summary.json").exists()
    shapeplan.montecarlo(SCENARIO, **SETTINGS, shard="2/3", out=dirs[1])
    # The third by the CLI: one study, whoever ran its parts.
    run_cli("montecarlo", "--scenario", str(root / "s.toml"), *FLAGS, "--shard", "3/3",
            "--out", str(dirs[2]))
    merged = shapeplan.montecarlo_merge([dirs[2], dirs[0], dirs[1]], out=tmp_path / "all")
    same_files(root / "out", tmp_path / "all")
    assert merged.whole and merged.to_dict() == whole.to_dict()
    for name, values in whole.columns().items():
        np.testing.assert_array_equal(merged.columns()[name], values)
    # And the CLI merges the Python shards.
    run_cli("montecarlo", "merge", *map(str, dirs), "--out", str(tmp_path / "cli-all"))
    same_files(tmp_path / "all", tmp_path / "cli-all")


def mc(**kw):
    """A row's settings (over two trials)."""
    return {"trials": 2, **kw}


# The CLI's hostile-case rows for the study (tests/bad_input.rs): (what, call, message, field).
# A flag's name in a message is the keyword's in Python (`--push-max` there, `push_max` here);
# the field the keyword; `{OUT}` is the folder given.
HOSTILE = [
    ("montecarlo shard 0/4", mc(shard="0/4"), "shard: K must be in 1..=4, got 0",
     "shard"),
    ("montecarlo shard 5/4", mc(shard="5/4"), "shard: K must be in 1..=4, got 5",
     "shard"),
    ("montecarlo shard of non-numbers", mc(shard="a/b"),
     "shard: expected K/N with whole numbers 1 ≤ K ≤ N, got `a/b`", "shard"),
    ("montecarlo shard N = 0", mc(shard="1/0"), "shard: N must be at least 1, got 0",
     "shard"),
    ("montecarlo with no trials", mc(trials=0), "trials: must be at least 1, got 0",
     "trials"),
    ("montecarlo trials beyond the cap", mc(trials=1000000),
     "trials: 1000000 exceeds the cap of 100000; raise it with "
     "`--limit monte-carlo-trials=N`", "trials"),
    ("montecarlo negative push magnitude", mc(push_max=-5),
     "push_max: must be non-negative and finite, got -5", "push_max"),
    ("montecarlo non-finite mismatch", mc(mismatch_max=float("nan")),
     "mismatch_max: must be in [0, 0.9), got NaN", "mismatch_max"),
    ("montecarlo negative noise", mc(noise={"angle_deg": 0.05, "rate_deg_s": -1}),
     "noise: rate_deg_s: must be non-negative and finite, got -1",
     "noise.rate_deg_s"),
    ("montecarlo merge of a folder that is no shard", "merge",
     "{OUT}/manifest.json: cannot read", "{OUT}/manifest.json"),
]


def cli_hostile_rows():
    """(what, message) of the study's rows of tests/bad_input.rs's hostile-case table."""
    text = (REPO / "tests" / "bad_input.rs").read_text()
    rows = re.findall(r'hostile\(\s*"(montecarlo[^"]*)",\s*&\[[^\]]*\],\s*None,\s*"([^"]*)"',
                      text)
    return [(what, want.removeprefix("error: ")) for what, want in rows]


def test_every_montecarlo_row_of_the_cli_table_is_here():
    cli = cli_hostile_rows()
    assert [w for w, _ in cli] == [h[0] for h in HOSTILE]
    for (what, want), (_, _, mine, _) in zip(cli, HOSTILE):
        # The same message, but for a flag's name.
        assert re.sub(r"--([a-z-]+): ", lambda m: m.group(1).replace("-", "_") + ": ",
                      want) == mine, what


@pytest.mark.parametrize("what,settings,want,field", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_bad_study_settings_raise_error_naming_the_field(tmp_path, what, settings, want, field):
    out = tmp_path / "out"
    with pytest.raises(shapeplan.Error) as e:
        if settings == "merge":
            shapeplan.montecarlo_merge([tmp_path], out=out)
        else:
            shapeplan.montecarlo(SCENARIO, **settings, out=out)
    want, field = want.replace("{OUT}", str(tmp_path)), field.replace("{OUT}", str(tmp_path))
    assert want in str(e.value), str(e.value)
    assert e.value.field == field, (str(e.value), e.value.field)
    assert isinstance(e.value, ValueError)
    # Checked before anything runs: nothing written.
    assert not out.exists()


def test_python_values_of_the_wrong_kind_are_errors_naming_the_keyword(tmp_path):
    # (keywords, the keyword the message starts with, the field)
    for kw, name, field in [
            ({"trials": -1}, "trials", "trials"),
            ({"trials": 2.5}, "trials", "trials"),
            ({"trials": True}, "trials", "trials"),
            ({"seed": "x"}, "seed", "seed"),
            ({"seed": -1}, "seed", "seed"),
            ({"shard": (1, 4)}, "shard", "shard"), ({"shard": 5}, "shard", "shard"),
            ({"noise": (1.0, 2.0)}, "noise", "noise"),
            ({"noise": "loud"}, "noise", "noise"),
            ({"friction": "maybe"}, "friction", "friction"),
            ({"friction": False}, "friction", "friction"),
            ({"mismatch_max": "x"}, "mismatch_max", "mismatch_max"),
            ({"offset_max": -0.1}, "offset_max", "offset_max"),
            ({"mismatch_max": 0.95}, "mismatch_max", "mismatch_max"),
            ({"push_duration": 0.0}, "push_duration", "push_duration")]:
        with pytest.raises(shapeplan.Error) as e:
            shapeplan.montecarlo(SCENARIO, **{"trials": 2, **kw}, out=tmp_path / "out")
        assert e.value.field == field, (kw, str(e.value), e.value.field)
        assert str(e.value).startswith(name + ": "), str(e.value)
    # The seed is a u64 end to end.
    assert shapeplan.montecarlo(SCENARIO, trials=1, seed=2**64 - 1).seed == 2**64 - 1
    assert not (tmp_path / "out").exists()
    # The problem's own errors are the scenario file's.
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.montecarlo({"system": "cart-pole", "planner": {"max_iters": 0}})
    assert e.value.field == "planner.max_iters"
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.montecarlo(str(tmp_path / "missing.toml"))
    assert "missing.toml: cannot read" in str(e.value)
    # A result's architecture filter is checked.
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.montecarlo(SCENARIO, trials=1).columns("closed-loop")
    assert e.value.field == "architecture" and "allowed: open-loop, fig4" in str(e.value)


def test_python_runs_while_a_study_runs():
    assert_python_runs_during(lambda: shapeplan.montecarlo(SCENARIO, trials=8))


def test_ctrl_c_stops_a_long_study():
    # Table II's ballbot line, 2000 trials: tens of minutes.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            shapeplan.montecarlo(None, trials=2000)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert time.perf_counter() - t < 1.5
    # The study stopped (its trials no longer hold the worker threads): a short one, which
    # would queue behind it for minutes, runs at once (in a thread, so that the test fails
    # rather than hangs if it does not).
    short = []
    th = threading.Thread(target=lambda: short.append(shapeplan.montecarlo(SCENARIO, trials=2)),
                          daemon=True)
    th.start()
    th.join(timeout=10.0)
    assert short and short[0].whole, "a short study did not finish in 10 s after Ctrl-C"


def test_help_describes_the_settings():
    doc = shapeplan.montecarlo.__doc__
    for word in ("trials", "seed", "mismatch_max", "push_max", "push_duration", "noise",
                 "friction", "offset_max", "shard", "out", "open-loop", "fig4", "Ctrl-C"):
        assert word in doc, word
    assert "shard" in shapeplan.montecarlo_merge.__doc__
