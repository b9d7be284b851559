"""The Python twins of the hostile table's issue-21 rows (tests/bad_input.rs, `issue 21: …`):
one description of a run, nothing given dropped without a word. Each row is the same refusal
through the bindings (a dict or keyword is the document's key, the message the CLI's after
the flag or the file's place), or says why the CLI's case has no Python form."""

import re

import pytest

import shapeplan as S
from conftest import REPO

SHORT = {"system": "cart-pole", "trajectory": {"kind": "line", "to": [0.5], "duration": 2.0}}


def sim(**table):
    return {**SHORT, "simulation": table}


PUSH = {"force": [20.0], "start": 1.0, "duration": 0.5}

# what (as in tests/bad_input.rs) -> (call, text the message contains, field) or a reason the
# case is the command line's own.
TWINS = {
    "issue 21: montecarlo refuses the file's [simulation] push":
        (lambda: S.montecarlo(sim(push=PUSH), trials=2),
         "simulation.push: not used by `shapeplan montecarlo`", "simulation.push"),
    "issue 21: montecarlo refuses the file's [simulation] mismatch":
        (lambda: S.montecarlo(sim(mismatch={"mass": 0.1}), trials=2),
         "simulation.mismatch: not used by `shapeplan montecarlo`", "simulation.mismatch"),
    "issue 21: montecarlo refuses the file's [simulation] noise":
        (lambda: S.montecarlo(sim(noise={}), trials=2),
         "simulation.noise: not used by `shapeplan montecarlo`", "simulation.noise"),
    "issue 21: montecarlo refuses the file's [simulation] offset":
        (lambda: S.montecarlo(sim(offset=[0.05]), trials=2),
         "simulation.offset: not used by `shapeplan montecarlo`", "simulation.offset"),
    "issue 21: montecarlo refuses the file's [simulation] open_loop":
        (lambda: S.montecarlo(sim(open_loop=True), trials=2),
         "simulation.open_loop: not used by `shapeplan montecarlo`", "simulation.open_loop"),
    "issue 21: montecarlo refuses measured replan timing":
        (lambda: S.montecarlo(sim(replan={"hz": 10.0, "timing": "measured"}), trials=2),
         "simulation.replan.timing: montecarlo charges every replan the budget",
         "simulation.replan.timing"),
    "issue 21: montecarlo refuses an output it does not write":
        (lambda: S.montecarlo({**SHORT, "output": {"animate": True}}, trials=2),
         "output.animate: not used by `shapeplan montecarlo` (it writes no animation)",
         "output.animate"),
    "issue 21: the phased scenario is no document":
        (lambda: S.montecarlo("arms-lateral", trials=2),
         "arms-lateral: is planned in two phases", None),
    "issue 21: simulate's noise in the old SEED form":
        (lambda: S.simulate(sim(noise=1)),
         "noise: invalid type: integer `1`, expected \"off\" or { angle_deg, rate_deg_s }",
         "noise"),
    "issue 21: friction is a value, not a switch":
        (lambda: S.montecarlo(SHORT, trials=2, friction=True),
         "friction: invalid type: boolean `true`, expected \"own\", \"off\"", "friction"),
    "issue 21: a seed that is no u64":
        (lambda: S.montecarlo(SHORT, trials=2, seed=2**64), "seed: integer out of range", "seed"),
    "issue 21: a seed without noise":
        (lambda: S.simulate(sim(seed=3)),
         "simulation.seed: seeds the sensor noise, which is off: give noise too",
         "simulation.seed"),
    "issue 21: a y offset on a planar system (file)":
        (lambda: S.Problem(sim(offset=[0.0, 5.0])),
         "simulation.offset: cart-pole has one position coordinate (x): the offset along y is 5",
         "simulation.offset"),
    "issue 21: a y push on a planar system (flag)":
        (lambda: S.simulate(sim(push={"force": [0.0, 20.0], "start": 1.0, "duration": 0.5})),
         "simulation.push: cart-pole has one position coordinate (x): the force along y is 20",
         "simulation.push"),
    "issue 21: animate --preset without --system": "animate is the command line's own",
    "issue 21: animate checks the system it is given": "animate is the command line's own",
    "issue 21: table2 --out with --no-write": "table2 is the command line's own",
    "issue 21: a parameter set twice":
        "a dict holds each key once (a keyword over a dict replaces its value, as a flag over a "
        "file does)",
    "issue 21: a limit raised twice": "the resource caps are the command line's own (`--limit`)",
    "issue 21: a one-value flag given twice":
        "Python refuses a keyword given twice itself (a SyntaxError or TypeError)",
    "issue 21: the mismatch bound in the user's units":
        (lambda: S.montecarlo(SHORT, trials=2, mismatch_max=90),
         "mismatch_max: must be in [0, 0.9), got 90", "mismatch_max"),
    "issue 21: the noise in the user's degrees":
        (lambda: S.simulate(sim(noise={"angle_deg": 1.0, "rate_deg_s": -1.0})),
         "simulation.noise.rate_deg_s: must be non-negative and finite, got -1",
         "simulation.noise.rate_deg_s"),
}


def test_every_issue21_row_of_the_cli_table_has_a_twin():
    text = (REPO / "tests" / "bad_input.rs").read_text()
    rows = re.findall(r'"(issue 21: [^"]*)"', text)
    assert sorted(rows) == sorted(TWINS), set(rows) ^ set(TWINS)


ROWS = [(w, t) for w, t in TWINS.items() if not isinstance(t, str)]


@pytest.mark.parametrize("what,twin", ROWS, ids=[w for w, _ in ROWS])
def test_each_twin_is_the_same_refusal(what, twin):
    call, want, field = twin
    with pytest.raises(S.Error) as e:
        call()
    assert want in str(e.value), str(e.value)
    assert e.value.field == field, (str(e.value), e.value.field)


def test_what_the_document_says_is_honoured(tmp_path):
    # The study replans as the problem's `simulation.replan` says, and writes where its
    # `output.dir` says.
    mc = S.montecarlo({**SHORT, "simulation": {"replan": {"hz": 10.0}},
                       "output": {"dir": str(tmp_path / "mine")}}, trials=2, push_max=5.0)
    assert "replan_hz=10 " in mc.settings
    assert (tmp_path / "mine" / "manifest.json").is_file()
    # A built-in scenario by name, as `--scenario body-line`, with keywords laid over it.
    p = S.Problem.from_file("body-line")
    assert p.system == "ballbot" and p.duration == 4.0
    plan = S.plan("body-line", planner={"dt": 0.02})
    assert plan.system == "ballbot" and len(plan.t) == 201
