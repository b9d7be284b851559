#!/usr/bin/env python3
"""A hostile user's attack on shapeplan's third-round surface (issue 22): the replanning
loop, the Monte Carlo study's files, `montecarlo merge`, `animate` and every reader.

Each case runs the release CLI as a process, with a 30 s timeout (a hang is a bad case), a
3 GiB address-space limit (an unbounded read or allocation aborts, a bad case) and stdin
closed. A case ends *cleanly* when:

- it did not hang, was not killed by a signal, and did not panic (no `panicked` on stderr);
- with an error (exit 1, or 2 for a usage error), stderr is one line starting `error: `, at
  most 400 characters, and it contains what the case expects (the key, file or bound named);
- with success (exit 0), it is a case where success is the right answer (e.g. a study where
  every trial falls writes its summary);
- its after-check holds (a device not replaced, an input shard not overwritten, no summary
  written by a refused merge, ...).

Usage: tools/hostile-attack.py [path/to/shapeplan]   (default target/release/shapeplan)
Prints the cases per class and the bad ones; exits 1 if any case is bad.
"""

from __future__ import annotations

import json
import os
import pathlib
import resource
import shutil
import stat
import subprocess
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[1]
BIN = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else REPO / "target/release/shapeplan")
TIMEOUT_S = 30
MEMORY = 3 << 30

ROOT = pathlib.Path(tempfile.mkdtemp(prefix="shapeplan-attack-"))
CASES: list[dict] = []


def case(klass, what, args, want=None, ok=False, setup=None, check=None, cwd=None):
    """One case: `args` to the CLI (`{D}` is the case's own folder); `want`: text the error
    must contain (or, with `ok`, None); `setup(d)` prepares the folder; `check(d)` returns
    None or what is wrong afterwards."""
    CASES.append(dict(klass=klass, what=what, args=args, want=want, ok=ok, setup=setup,
                      check=check, cwd=cwd))


def limit():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def run(args, cwd):
    return subprocess.run([str(BIN), *args], cwd=cwd, stdin=subprocess.DEVNULL,
                          capture_output=True, timeout=TIMEOUT_S, preexec_fn=limit)


def judge(c, i):
    d = ROOT / f"case{i:03}"
    d.mkdir()
    if c["setup"]:
        c["setup"](d)
    args = [a.replace("{D}", str(d)) for a in c["args"]]
    try:
        p = run(args, c["cwd"] or d)
    except subprocess.TimeoutExpired:
        return f"hung (> {TIMEOUT_S} s)"
    err = p.stderr.decode(errors="replace")
    if p.returncode < 0:
        return f"killed by signal {-p.returncode}: {err[-300:]}"
    if "panicked" in err:
        return f"panicked: {err[:300]}"
    if c["ok"]:
        if p.returncode != 0:
            return f"exit {p.returncode}, wanted success: {err[:300]}"
    else:
        if p.returncode not in (1, 2):
            return f"exit {p.returncode}, wanted an error; stderr `{err[:200]}`"
        lines = err.strip("\n").split("\n")
        if p.returncode == 2:
            # clap's usage errors (docs/reliability.md, exit 2): the first line is the error,
            # then the usage; the first line must still say it.
            lines = lines[:1]
        if len(lines) != 1 or not lines[0].startswith("error: "):
            return f"stderr is not one error line: {err[:400]!r}"
        if len(lines[0]) > 400:
            return f"error line of {len(lines[0])} characters"
        want = (c["want"] or "").replace("{D}", str(d))
        if want and want not in lines[0]:
            return f"`{lines[0]}` does not say `{want}`"
    if c["check"]:
        why = c["check"](d)
        if why:
            return why
    return None


# ---------------------------------------------------------------- fixtures

def write(path, text):
    pathlib.Path(path).write_text(text)


def fifo(path):
    os.mkfifo(path)


SMALL = ["--to", "0.5", "--duration", "2"]
STUDY = ["montecarlo", *SMALL, "--trials", "2"]


def base_shards():
    """Two shards of a 2-trial study, made once, copied into each merge case."""
    base = ROOT / "base"
    for k in (1, 2):
        p = run([*STUDY, "--push-max", "10", "--shard", f"{k}/2", "--out", str(base / f"s{k}")],
                ROOT)
        assert p.returncode == 0, p.stderr.decode()
    return base


def with_shards(edit=None):
    def setup(d):
        for k in (1, 2):
            shutil.copytree(BASE / f"s{k}", d / f"s{k}")
        if edit:
            edit(d)
    return setup


def edit_csv(shard, name, fn):
    def edit(d):
        p = d / shard / name
        rows = [line.split(",") for line in p.read_text().splitlines()]
        fn(rows)
        p.write_text("\n".join(",".join(r) for r in rows) + "\n")
    return edit


def edit_manifest(shard, fn, rehash=False):
    def edit(d):
        p = d / shard / "manifest.json"
        doc = json.loads(p.read_text())
        fn(doc)
        p.write_text(json.dumps(doc, indent=2))
    return edit


def col(name):
    header = "trial,architecture,mass,com_height,inertia,push_n,push_dir_deg,push_start_s," \
             "offset_x_m,offset_y_m,noise_seed,status,rmse_desired_m,rmse_plan_m," \
             "final_error_m,max_deviation_m,peak_lean_deg,shape_bound_share,peak_torque_nm,saturated,replans," \
             "replan_failures".split(",")
    return header.index(name)


def set_cell(row, name, value):
    def fn(rows):
        rows[row][col(name)] = value
    return fn


MERGE = ["montecarlo", "merge", "{D}/s1", "{D}/s2", "--out", "{D}/whole"]


def no_summary(d):
    return "a summary was written" if (d / "whole" / "summary.json").exists() else None


def plan_folder(d, system=None):
    args = ["plan", "--out", str(d / "p"), *SMALL]
    if system:
        args += ["--system", system]
    assert run(args, d).returncode == 0


def sim_folder(d):
    assert run(["simulate", "--scenario", "body-line", "--out", str(d / "s")], d).returncode == 0


def edit_json(path, fn):
    doc = json.loads(pathlib.Path(path).read_text())
    fn(doc)
    pathlib.Path(path).write_text(json.dumps(doc))


# ---------------------------------------------------------------- the cases

# 1. Crashes: every size derived from a user value capped before allocating.
K = "crash"
for flag, value, want in [
    ("--replan-horizon", "1e12", "simulation.replan.horizon: 100000000000001 exceeds the cap"),
    ("--replan-horizon", "1e300", "simulation.replan.horizon"),
    ("--replan-horizon", "inf", "horizon"),
    ("--replan-horizon", "-1", "horizon"),
    ("--replan-horizon", "nan", "horizon"),
    ("--replan-blend", "1e15", "simulation.replan.blend"),
    ("--replan-blend", "1e308", "simulation.replan.blend"),
    ("--replan-blend", "0", "blend"),
    ("--replan-shape-blend", "1e-300", "shape_blend"),
    ("--replan-shape-blend", "0", "--replan-shape-blend"),
    ("--replan-max-iters", "0", "--replan-max-iters"),
]:
    case(K, f"simulate --replan 50 {flag} {value}",
         ["simulate", "--scenario", "body-line", "--replan", "50", flag, value], want)
# An iteration cap beyond i64 is refused by the one grammar of the settings (issue 21: one
# format per setting), with the bound named, not wrapped.
case(K, "simulate --replan 50 --replan-max-iters 2^64-1",
     ["simulate", "--scenario", "body-line", "--replan", "50", "--replan-max-iters",
      "18446744073709551615"], "--replan-max-iters: `18446744073709551615` is too large")
for hz, want in [("1e9", "simulation.steps"), ("1e300", "simulation.steps"),
                 ("0", "--integration-hz"), ("-5", "--integration-hz")]:
    case(K, f"simulate --integration-hz {hz}",
         ["simulate", "--scenario", "body-line", "--integration-hz", hz], want)
for hz in ["0", "-1", "1e12", "nan"]:
    case(K, f"simulate --control-hz {hz}", ["simulate", "--scenario", "body-line",
                                            "--control-hz", hz],
         "control_hz" if hz == "1e12" else "--control-hz")
case(K, "replan rate beyond the control rate",
     ["simulate", "--scenario", "body-line", "--replan", "5000"], "--replan: the control rate")
case(K, "montecarlo trials 2^64-1", ["montecarlo", "--trials", "18446744073709551615",
                                     "--out", "{D}/mc"], "--trials: `18446744073709551615` is too large")
case(K, "montecarlo trials beyond a lowered cap",
     ["montecarlo", "--trials", "5", "--limit", "monte-carlo-trials=4", "--out", "{D}/mc"],
     "--trials: 5 exceeds the cap of 4")
case(K, "montecarlo shard 1/2^64-1 (an empty part)",
     ["montecarlo", "--shard", "1/18446744073709551615", "--trials", "2", "--out", "{D}/mc"],
     "holds none of the study's 2 trials")
case(K, "collocation points 99999999999 (flag)", ["collocate", "--points", "99999999999"],
     "collocation.points: 99999999999 exceeds the cap")
case(K, "collocation points 99999999999 (validate)", ["validate", "{D}/c.toml"],
     "collocation.points",
     setup=lambda d: write(d / "c.toml", "[collocation]\npoints = 99999999999\n"))
case(K, "replan horizon in a file (validate)", ["validate", "{D}/r.toml"],
     "simulation.replan.horizon",
     setup=lambda d: write(d / "r.toml", "[simulation]\nreplan = { hz = 50.0, horizon = 1e12 }\n"))
case(K, "replan blend in a file (validate)", ["validate", "{D}/r.toml"], "replan.blend",
     setup=lambda d: write(d / "r.toml", "[simulation]\nreplan = { hz = 50.0, blend = 1e15 }\n"))
case(K, "integration steps in a file (validate)", ["validate", "{D}/r.toml"], "simulation.steps",
     setup=lambda d: write(d / "r.toml", "[simulation]\nintegration_hz = 1e12\ncontrol_hz = 500.0\n"))
case(K, "plan dt 1e-300", ["plan", "--dt", "1e-300"], "planner.samples")
case(K, "sweep 2^64 points", ["sweep", "--vary", "duration=2:10:18446744073709551615",
                              "--out", "{D}/sw"], "exceeds the cap")
case(K, "--limit read-bytes=0", ["plan", "--limit", "read-bytes=0"], "at least 1")
case(K, "--limit huge value", ["plan", "--limit", "samples=99999999999999999999999"],
     "not a whole number")

# 2. Hangs: FIFOs, devices and folders where a file is read.
K = "hang"
for cmd in (["validate"], ["plan", "--scenario"], ["collocate", "--scenario"],
            ["simulate", "--scenario"], ["montecarlo", "--out", "{D}/mc", "--scenario"],
            ["sweep", "--vary", "duration=4,5", "--out", "{D}/sw", "--scenario"]):
    case(K, f"{cmd[0]} of a FIFO scenario", [*cmd, "{D}/f.toml"], "a FIFO",
         setup=lambda d: fifo(d / "f.toml"))
for dev in ("/dev/zero", "/dev/null", "/dev/urandom", "/dev/stdin"):
    case(K, f"validate {dev}", ["validate", dev], "not a regular file")
case(K, "validate a folder", ["validate", "{D}"], "a folder")
case(K, "validate a symlink to /dev/zero", ["validate", "{D}/z.toml"], "character device",
     setup=lambda d: os.symlink("/dev/zero", d / "z.toml"))
for name in ("plan.json", "plan.csv", "signals.csv"):
    case(K, f"animate a FIFO {name}", ["animate", "{D}/" + name, "--system", "ballbot"],
         "a FIFO", setup=lambda d, n=name: fifo(d / n))
case(K, "animate a folder whose plan.json is a FIFO", ["animate", "{D}"], "a FIFO",
     setup=lambda d: fifo(d / "plan.json"))
case(K, "animate plan.csv beside a FIFO plan.json", ["animate", "{D}/p/plan.csv"], "a FIFO",
     setup=lambda d: (plan_folder(d), (d / "p/plan.json").unlink(), fifo(d / "p/plan.json")))
case(K, "animate signals.csv beside a FIFO summary.json", ["animate", "{D}/s/signals.csv"],
     "a FIFO", setup=lambda d: (sim_folder(d), (d / "s/summary.json").unlink(),
                                fifo(d / "s/summary.json")))
case(K, "animate /dev/zero", ["animate", "/dev/zero"], "")
case(K, "animate a symlinked /dev/zero plan.json", ["animate", "{D}/plan.json"],
     "character device", setup=lambda d: os.symlink("/dev/zero", d / "plan.json"))
for name in ("manifest.json", "trials.csv", "timing.csv"):
    def setup(d, n=name):
        with_shards()(d)
        (d / "s2" / n).unlink()
        fifo(d / "s2" / n)
    case(K, f"merge a shard whose {name} is a FIFO", MERGE, "a FIFO", setup=setup,
         check=no_summary)
    def setup_zero(d, n=name):
        with_shards()(d)
        (d / "s1" / n).unlink()
        os.symlink("/dev/zero", d / "s1" / n)
    case(K, f"merge a shard whose {name} links to /dev/zero", MERGE, "character device",
         setup=setup_zero, check=no_summary)
case(K, "merge a shard folder that is a file", ["montecarlo", "merge", "{D}/x", "--out",
                                                "{D}/whole"], "",
     setup=lambda d: write(d / "x", "x"))
case(K, "merge a shard whose trials.csv is a folder", MERGE, "a folder",
     setup=with_shards(lambda d: ((d / "s1/trials.csv").unlink(), (d / "s1/trials.csv").mkdir())),
     check=no_summary)

# 3. Unbounded reads: every reader under its kind's cap.
K = "unbounded read"


def big(path, size, head=b""):
    with open(path, "wb") as f:
        f.write(head)
        f.truncate(size)


case(K, "validate a sparse 2 GB scenario", ["validate", "{D}/big.toml"], "input cap",
     setup=lambda d: big(d / "big.toml", 2 << 30))
case(K, "animate a sparse 2 GB plan.json", ["animate", "{D}/plan.json"], "input cap",
     setup=lambda d: big(d / "plan.json", 2 << 30, b"{"))
case(K, "animate a sparse 2 GB signals.csv", ["animate", "{D}/signals.csv", "--system",
                                              "ballbot"], "input cap",
     setup=lambda d: big(d / "signals.csv", 2 << 30, b"t\n"))
case(K, "animate a sparse 2 GB plan.csv", ["animate", "{D}/plan.csv", "--system", "ballbot"],
     "input cap", setup=lambda d: big(d / "plan.csv", 2 << 30))
case(K, "animate a plan over a lowered read cap", ["animate", "{D}/p", "--limit",
                                                   "read-bytes=1000"], "read-bytes",
     setup=plan_folder)
case(K, "animate a summary.json of 2 GB", ["animate", "{D}/s/signals.csv"], "input cap",
     setup=lambda d: (sim_folder(d), big(d / "s/summary.json", 2 << 30)))
case(K, "merge a 2 GB trials.csv", MERGE, "input cap",
     setup=with_shards(lambda d: big(d / "s1/trials.csv", 2 << 30)), check=no_summary)
case(K, "merge a 2 GB manifest.json", MERGE, "input cap",
     setup=with_shards(lambda d: big(d / "s1/manifest.json", 2 << 30)), check=no_summary)
case(K, "merge a trials.csv padded past its row count", MERGE, "input cap",
     setup=with_shards(lambda d: open(d / "s1/trials.csv", "a").write("0" * 100_000)),
     check=no_summary)
case(K, "merge a 2 GB timing.csv", MERGE, "input cap",
     setup=with_shards(lambda d: big(d / "s2/timing.csv", 2 << 30)), check=no_summary)
case(K, "merge honours --limit monte-carlo-trials", [*MERGE, "--limit",
                                                     "monte-carlo-trials=1"],
     "exceeds the cap of 1", setup=with_shards(), check=no_summary)

# 4. Outputs checked before any work.
K = "outputs"


def unchanged(path, kind):
    def check(d):
        m = os.lstat(path.replace("{D}", str(d)))
        return None if kind(m.st_mode) else f"{path} was replaced"
    return check


for cmd in (["plan"], ["collocate"], ["simulate", "--scenario", "body-line"],
            [*STUDY], ["sweep", "--vary", "duration=4,5"]):
    case(K, f"{cmd[0]} --out /dev/full/x", [*cmd, "--out", "/dev/full/x"], "")
    case(K, f"{cmd[0]} --out a file", [*cmd, "--out", "{D}/file"], "",
         setup=lambda d: write(d / "file", "mine"),
         check=lambda d: None if (d / "file").read_text() == "mine" else "the file changed")
case(K, "plan --out in /proc", ["plan", "--out", "/proc/shapeplan-x"], "cannot be written")
case(K, "plan --out under /sys (read-only)", ["plan", "--out", "/sys/shapeplan-x"], "")
case(K, "plan --out where plan.csv is a FIFO", ["plan", "--out", "{D}"], "a FIFO",
     setup=lambda d: fifo(d / "plan.csv"))
case(K, "plan --out where plan.json is a folder", ["plan", "--out", "{D}"], "a folder",
     setup=lambda d: (d / "plan.json").mkdir())
case(K, "animate --out /dev/full", ["animate", "{D}/p", "--out", "/dev/full"],
     "a character device", setup=plan_folder,
     check=unchanged("/dev/full", stat.S_ISCHR))
case(K, "animate --out /dev/null", ["animate", "{D}/p", "--out", "/dev/null"],
     "a character device", setup=plan_folder, check=unchanged("/dev/null", stat.S_ISCHR))
case(K, "animate --out a FIFO", ["animate", "{D}/p", "--out", "{D}/page.html"], "a FIFO",
     setup=lambda d: (plan_folder(d), fifo(d / "page.html")),
     check=unchanged("{D}/page.html", stat.S_ISFIFO))
case(K, "animate --out a folder", ["animate", "{D}/p", "--out", "{D}/p"], "a folder",
     setup=plan_folder)
case(K, "animate --out a bare file name", ["animate", "{D}/p/plan.json", "--out", "page.html"],
     ok=True, setup=plan_folder,
     check=lambda d: None if (d / "page.html").is_file() else "page.html not written")
case(K, "merge --out the first shard", ["montecarlo", "merge", "{D}/s1", "{D}/s2", "--out",
                                        "{D}/s1"], "one of the shard folders",
     setup=with_shards(),
     check=lambda d: None if not (d / "s1/summary.json").exists() else "shard overwritten")
case(K, "merge --out the second shard via ./", ["montecarlo", "merge", "{D}/s1", "{D}/s2",
                                                "--out", "{D}/./s2/"],
     "one of the shard folders", setup=with_shards())
case(K, "merge --out /dev/full/x", ["montecarlo", "merge", "{D}/s1", "{D}/s2", "--out",
                                    "/dev/full/x"], "not a folder", setup=with_shards())
case(K, "montecarlo where every trial falls writes its summary",
     [*STUDY, "--push-max", "5000", "--out", "{D}/mc"], ok=True,
     check=lambda d: None if (d / "mc/summary.json").is_file() and
     (d / "mc/final_error_cdf.svg").is_file() else "no summary")
case(K, "plan --out ''", ["plan", "--out", ""], "--out: must name a folder")
case(K, "scenario [output] dir a file", ["plan", "--scenario", "{D}/o.toml"], "not a folder",
     setup=lambda d: (write(d / "f", "x"), write(d / "o.toml", f'[output]\ndir = "{d}/f"\n')))

# 5. Merge integrity: tampered shards refused naming the shard and the file.
K = "merge"
case(K, "a clean merge", MERGE, ok=True, setup=with_shards(),
     check=lambda d: None if (d / "whole/summary.json").is_file() else "nothing written")
for what, edit, want in [
    ("a negative final error", edit_csv("s1", "trials.csv", set_cell(1, "final_error_m", "-0.5")),
     "final_error_m"),
    ("a NaN rmse", edit_csv("s1", "trials.csv", set_cell(2, "rmse_plan_m", "NaN")), "rmse_plan_m"),
    ("a 750 % mismatch", edit_csv("s2", "trials.csv", set_cell(1, "mass", "7.5")), "draw"),
    ("a moved push", edit_csv("s2", "trials.csv", set_cell(3, "push_n", "9.0")), "draw"),
    ("another noise seed", edit_csv("s1", "trials.csv", set_cell(1, "noise_seed", "7")), "draw"),
    ("more saturated ticks than ticks", edit_csv("s1", "trials.csv",
                                                 set_cell(1, "saturated", "1.5")), "saturated"),
    ("more replan failures than replans", edit_csv("s1", "trials.csv",
                                                   set_cell(3, "replan_failures", "999")),
     "replan_failures"),
    ("replans under fig4", edit_csv("s1", "trials.csv", set_cell(2, "replans", "5")), "replans"),
    ("an unknown status", edit_csv("s1", "trials.csv", set_cell(1, "status", "great")), "status"),
    ("an unknown architecture", edit_csv("s1", "trials.csv",
                                         set_cell(1, "architecture", "magic")), "architecture"),
    ("a lean of 1000 degrees", edit_csv("s1", "trials.csv", set_cell(1, "peak_lean_deg", "1000")),
     "peak_lean_deg"),
    ("two rows swapped", edit_csv("s1", "trials.csv", lambda r: r.__setitem__(
        slice(1, 3), [r[2], r[1]])), "rows out of order"),
    ("a duplicated column", edit_csv("s1", "trials.csv", lambda r: [x.append(x[0]) for x in r]),
     "given twice"),
    ("a missing row", edit_csv("s2", "trials.csv", lambda r: r.pop()), "expected 4 rows"),
    ("an extra row", edit_csv("s2", "trials.csv", lambda r: r.append(r[-1])), "expected 4 rows"),
    ("a renamed column", edit_csv("s2", "trials.csv", lambda r: r[0].__setitem__(0, "trail")),
     "header differs"),
    ("an edit that keeps ranges (hash)", edit_csv("s1", "trials.csv",
                                                  set_cell(1, "final_error_m", "0.001")),
     "hash"),
    ("NaN timings", edit_csv("s1", "timing.csv", set_cell(3, "trial", "NaN") if False else
                             (lambda r: r[3].__setitem__(3, "NaN"))), "replan_max_ms"),
    ("negative timings", edit_csv("s1", "timing.csv", lambda r: r[3].__setitem__(2, "-1")),
     "replan_median_ms"),
    ("a max below the median", edit_csv("s1", "timing.csv",
                                        lambda r: (r[3].__setitem__(2, "5"),
                                                   r[3].__setitem__(3, "1"))), "median"),
    ("more misses than replans", edit_csv("s1", "timing.csv", lambda r: r[1].__setitem__(4, "3")),
     "deadline_misses"),
    ("timing rows of another trial", edit_csv("s1", "timing.csv",
                                              lambda r: r[1].__setitem__(0, "9")), "timing.csv"),
    ("another system's name", edit_manifest("s2", lambda m: m.update(system="cart-pole")),
     "system"),
    ("an unknown system", edit_manifest("s2", lambda m: m.update(system="x" * 100_000)),
     "system"),
    ("changed settings", edit_manifest("s2", lambda m: m.update(
        settings=m["settings"].replace("trials=2", "trials=3"))), "settings"),
    ("a changed settings hash", edit_manifest("s1", lambda m: m.update(settings_hash="0" * 16)),
     "settings"),
    ("a zero-trial study", edit_manifest("s1", lambda m: m.update(trials=0)), "trials"),
    ("a trial count beyond the cap", edit_manifest("s1", lambda m: m.update(trials=10**9)),
     "trials"),
    ("a seed that is no number", edit_manifest("s1", lambda m: m.update(seed="-1")), "seed"),
    ("another seed", edit_manifest("s2", lambda m: m.update(seed="2")), ""),
    ("an edited range", edit_manifest("s1", lambda m: m.update(range=[0, 2])), "range"),
    ("an edited shard", edit_manifest("s1", lambda m: m.update(shard="2/2")), "shard"),
    ("a 750 % mismatch range", edit_manifest("s1", lambda m: m["ranges"].update(mismatch=7.5)),
     "ranges"),
    ("a NaN-like duration", edit_manifest("s1", lambda m: m.update(duration_s=-1)),
     "duration_s"),
    ("an unknown manifest field", edit_manifest("s1", lambda m: m.update(extra=1)),
     "unknown field"),
    ("a missing hash", edit_manifest("s1", lambda m: m.update(files={})), "hash"),
    ("a manifest that is a list", lambda d: write(d / "s1/manifest.json", "[]"), "manifest"),
    ("a manifest cut short", lambda d: write(d / "s1/manifest.json", '{"version": "0.1'),
     "manifest"),
    ("an unfinished commit (finished first)", lambda d: (
        (d / "s1/.shapeplan-commit").mkdir(),
        shutil.copy(d / "s1/trials.csv", d / "s1/.shapeplan-commit/trials.csv")), None),
    ("an unfinished commit of another seed", lambda d: (
        (d / "s2/.shapeplan-commit").mkdir(),
        write(d / "s2/.shapeplan-commit/trials.csv", "trial\n1\n")), "trials.csv"),
]:
    case(K, what, MERGE, want, ok=want is None, setup=with_shards(edit),
         check=None if want is None else no_summary)
case(K, "the same shard twice", ["montecarlo", "merge", "{D}/s1", "{D}/s1", "--out",
                                 "{D}/whole"], "given 2 times", setup=with_shards(),
     check=no_summary)
case(K, "no shard folder at all", ["montecarlo", "merge", "{D}/none", "--out", "{D}/whole"],
     "cannot read")

# 6. No silent nonsense in the loop.
K = "loop"
case(K, "replan period longer than the run", ["simulate", "--scenario", "body-line",
                                              "--replan", "0.05"], "no replan would happen")
case(K, "a 1 ms horizon", ["simulate", "--scenario", "body-line", "--replan", "50",
                           "--replan-horizon", "0.001"], "a replan needs at least 11")
case(K, "a 2-sample horizon", ["simulate", "--scenario", "body-line", "--replan", "50",
                               "--replan-horizon", "0.01"], "at least 11")
case(K, "a 1e-300 blend", ["simulate", "--scenario", "body-line", "--replan", "50",
                           "--replan-blend", "1e-300"], "replan.blend")
case(K, "predict under measured timing (file)", ["validate", "{D}/p.toml"], "predict",
     setup=lambda d: write(d / "p.toml", "[simulation]\nreplan = { hz = 50.0, predict = true }\n"))
case(K, "a shape held at 1e6 degrees", ["plan", "--constrain", "phi_x=hold:1e6"],
     "beyond a shape's range")
case(K, "a shape held at 1e6 degrees (file)", ["validate", "{D}/s.toml"], "beyond",
     setup=lambda d: write(d / "s.toml", '[[constrain]]\nshape = "phi_x"\n'
                           'profile = { kind = "hold", deg = 1e6 }\n'))
case(K, "goals beyond the range", ["plan", "--system", "ballbot-arms", "--constrain",
                                   "alpha_ly=goals:1@400"], "beyond")
case(K, "study offsets of 1000 km", [*STUDY, "--offset-max", "1e6", "--out", "{D}/mc"],
     "--offset-max")
case(K, "study pushes of 1e9 N", [*STUDY, "--push-max", "1e9", "--out", "{D}/mc"],
     "--push-max: must be at most")
case(K, "a ramp with rise = 0", ["plan", "--system", "ballbot-arms", "--constrain",
                                 "alpha_ly=ramp:10:0:0"], "rise")
case(K, "a pulse with fall = 0", ["plan", "--system", "ballbot-arms", "--constrain",
                                  "alpha_ly=pulse:10:0:1:1:0"], "fall")
case(K, "replanning on every system at defaults stays honest",
     ["simulate", "--scenario", "{D}/cp.toml", "--replan", "50", "--json"], ok=True,
     setup=lambda d: write(d / "cp.toml", 'system = "cart-pole"\n[trajectory]\nkind = "line"\n'
                           'to = [0.5]\nduration = 3.0\n'))

# 7. Readers: every file's numbers checked, duplicates refused, every error names its file.
K = "readers"


def plan_edit(fn, system=None):
    def setup(d):
        plan_folder(d, system)
        edit_json(d / "p/plan.json", fn)
    return setup


def samples(key, fn):
    return lambda doc: doc["samples"].__setitem__(key, fn(doc["samples"][key]))


for what, fn, want in [
    ("huge positions", samples("world", lambda w: [[1e300, 0.0] for _ in w]), "beyond the page's range"),
    ("huge angles", samples("qs", lambda w: [[1e200, 0.0] for _ in w]), "beyond the page's range"),
    ("huge times", samples("t", lambda t: [x * 1e300 for x in t]), "beyond the page's range"),
    ("nearly equal times", samples("t", lambda t: [i * 1e-9 for i in range(len(t))]),
     "within the page's time step"),
    ("decreasing times", samples("t", lambda t: list(reversed(t))), "times must increase"),
    ("empty times", samples("t", lambda t: []), "no samples"),
    ("a row too short", samples("qx", lambda q: [q[0][:1]] + q[1:]), "samples.qx"),
    ("rows missing", samples("qs", lambda q: q[:-1]), "samples.qs"),
    ("a string for a number", samples("qx", lambda q: [["x", 0]] + q[1:]), "plan.json"),
    ("null for a number", samples("qx", lambda q: [[None, 0]] + q[1:]), "plan.json"),
    ("another system", lambda doc: doc.update(system="ballbot-arms"), "plan.json"),
    ("an unknown system", lambda doc: doc.update(system="segway"), "unknown system"),
    ("a 100 000-character system", lambda doc: doc.update(system="y" * 100_000), "characters"),
    ("no samples", lambda doc: doc.pop("samples"), "samples"),
    ("a number 1e400", None, "plan.json"),
]:
    def setup(d, fn=fn):
        plan_folder(d)
        if fn is None:
            text = (d / "p/plan.json").read_text().replace('"j": ', '"j": 1e400, "x": ', 1)
            (d / "p/plan.json").write_text(text)
        else:
            edit_json(d / "p/plan.json", fn)
    case(K, f"plan.json with {what}", ["animate", "{D}/p"], want, setup=setup)


def csv_edit(name, fn, folder):
    def setup(d):
        (plan_folder if folder == "p" else sim_folder)(d)
        p = d / folder / name
        lines = p.read_text().splitlines()
        p.write_text("".join(line + "\n" for line in fn(lines)))
    return setup


for name, folder in [("plan.csv", "p"), ("signals.csv", "s")]:
    path = "{D}/" + folder + "/" + name
    for what, fn, want in [
        ("a duplicated column", lambda l: [x + "," + x.split(",")[1] for x in l], "given twice"),
        ("a NaN", lambda l: [l[0], ",".join(["NaN"] * len(l[1].split(",")))] + l[2:],
         "not a finite number"),
        ("decreasing t", lambda l: [l[0]] + list(reversed(l[1:])), "times must increase"),
        ("equal t", lambda l: [l[0], l[1], l[1]] + l[3:], "times must increase"),
        ("a short row", lambda l: [l[0], l[1][: l[1].rfind(",")]] + l[2:], "fields"),
        ("no rows", lambda l: l[:1], "no rows"),
        ("only a header of garbage", lambda l: ["\x00\x01"], ""),
        ("a missing column", lambda l: [",".join(x.split(",")[:1] + x.split(",")[2:]) for x in l],
         "missing"),
        ("huge values", lambda l: [l[0]] + [",".join([x.split(",")[0]] + ["1e300"] *
                                                     (len(x.split(",")) - 1)) for x in l[1:]],
         "beyond the page's range"),
    ]:
        case(K, f"{name} with {what}", ["animate", path], want,
             setup=csv_edit(name, fn, folder))
    case(K, f"{name} cut off mid-line", ["animate", path], "cut off",
         setup=lambda d, n=name, f=folder: ((plan_folder if f == "p" else sim_folder)(d),
                                            (d / f / n).write_text((d / f / n).read_text()[:-3])))
case(K, "signals.csv of another system than its summary", ["animate", "{D}/s/signals.csv"],
     "signals.csv", setup=lambda d: (sim_folder(d), edit_json(d / "s/summary.json",
                                                              lambda s: s.update(system="cart-pole"))))
case(K, "the documented animate of a signals.csv with a bare --out",
     ["animate", "sim/signals.csv", "--out", "carry.html"], ok=True,
     setup=lambda d: assert_ok(run(["simulate", "--scenario", "carry", "--out", str(d / "sim")], d)),
     check=lambda d: None if (d / "carry.html").is_file() else "carry.html not written")
case(K, "animate a folder mid-commit is finished first", ["animate", "{D}/p"], ok=True,
     setup=lambda d: (plan_folder(d), (d / "p/.shapeplan-commit").mkdir(),
                      shutil.copy(d / "p/plan.json", d / "p/.shapeplan-commit/plan.json")),
     check=lambda d: None if not (d / "p/.shapeplan-commit").exists() else "journal left")
case(K, "animate a plan.csv alone without --system", ["animate", "{D}/plan.csv"], "--system",
     setup=lambda d: (plan_folder(d), shutil.copy(d / "p/plan.csv", d / "plan.csv")))
case(K, "animate a text file", ["animate", "{D}/notes.txt"], "not a plan.json",
     setup=lambda d: write(d / "notes.txt", "hello\n"))


def assert_ok(p):
    assert p.returncode == 0, p.stderr.decode()


# 8. Errors a user can act on: one line, echoed input cut, numbers readable, key named.
K = "errors"
case(K, "a 100 000-character system name", ["plan", "--system", "z" * 100_000], "")
case(K, "a 100 000-character preset", ["plan", "--preset", "p" * 100_000], "")
case(K, "a number of 300 digits in a message", ["simulate", "--scenario", "body-line",
                                               "--replan", "50", "--replan-horizon", "1e300"],
     "")
case(K, "--out a file says so", ["plan", "--out", "{D}/f"], "is a file, not a folder",
     setup=lambda d: write(d / "f", "x"))
case(K, "control rate 0.001 Hz names control_hz", ["simulate", "--scenario", "body-line",
                                                  "--control-hz", "0.001",
                                                  "--integration-hz", "2"], "--control-hz")
case(K, "a ramp with rise = 0 names the rise", ["plan", "--system", "ballbot-arms",
                                                "--constrain", "alpha_ly=ramp:10:0:0"],
     "rise = 0 s")
case(K, "swapped rows say so", MERGE, "rows out of order",
     setup=with_shards(edit_csv("s2", "trials.csv",
                                lambda r: r.__setitem__(slice(1, 3), [r[2], r[1]]))))
case(K, "a newline in a system name stays one line", ["plan", "--system", "a\nb"], "")
case(K, "a 1e-300 blend is printed readably", ["simulate", "--scenario", "body-line",
                                               "--replan", "50", "--replan-horizon", "2",
                                               "--replan-blend", "1e-300"], "1e-300 s")


# 9. Navigation (issue 25): the navigation file, its map (shapes and a ROS map_server map) and
# its outputs, as hostile as the rest.
K = "navigate"
ROOM = (REPO / "examples/maps/room.toml").read_text()


def nav_file(text, name="n.toml"):
    return lambda d: write(d / name, text)


def ros_map(yaml, pgm: bytes | None = None):
    def setup(d):
        write(d / "m.yaml", yaml)
        if pgm is not None:
            (d / "m.pgm").write_bytes(pgm)
        write(d / "n.toml", '[map]\nfile = "m.yaml"\n[navigation]\nstart = [0.5, 0.5]\n'
                            'goal = [1.5, 1.5]\n')
    return setup


PGM_20 = b"P5\n40 40\n255\n" + bytes([254]) * 1600
YAML_OK = "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\noccupied_thresh: 0.65\n" \
          "free_thresh: 0.196\nnegate: 0\n"
NAV = ["navigate", "{D}/n.toml", "--out", "{D}/o"]
case(K, "the example room", ["navigate", str(REPO / "examples/maps/room.toml"), "--out",
                             "{D}/o"], ok=True,
     check=lambda d: None if (d / "o/route.csv").is_file() else "route.csv not written")
case(K, "a FIFO as the navigation file", NAV, "n.toml", setup=lambda d: fifo(d / "n.toml"))
case(K, "a folder as the navigation file", NAV, "n.toml", setup=lambda d: (d / "n.toml").mkdir())
case(K, "/dev/zero as the navigation file", ["navigate", "/dev/zero"], "/dev/zero")
case(K, "a FIFO as the ROS map", NAV, "m.yaml",
     setup=lambda d: (ros_map(YAML_OK, PGM_20)(d), (d / "m.yaml").unlink(), fifo(d / "m.yaml")))
case(K, "a FIFO as the map's image", NAV, "m.pgm",
     setup=lambda d: (ros_map(YAML_OK)(d), fifo(d / "m.pgm")))
case(K, "a 1 GB map image", NAV, "m.pgm",
     setup=lambda d: (ros_map(YAML_OK)(d), big(d / "m.pgm", 1 << 30, b"P5\n40000 25000\n255\n")))
case(K, "a PGM header claiming 10^10 pixels", NAV, "",
     setup=ros_map(YAML_OK, b"P5\n100000 100000\n255\n" + bytes(100)))
case(K, "a PGM shorter than its header", NAV, "", setup=ros_map(YAML_OK, b"P5\n40 40\n255\n" +
                                                              bytes(10)))
case(K, "a missing image", NAV, "m.pgm", setup=ros_map(YAML_OK))
case(K, "resolution 0", NAV, "resolution", setup=ros_map(YAML_OK.replace("0.05", "0"), PGM_20))
case(K, "resolution NaN", NAV, "resolution", setup=ros_map(YAML_OK.replace("0.05", ".nan"), PGM_20))
case(K, "resolution -1", NAV, "resolution", setup=ros_map(YAML_OK.replace("0.05", "-1"), PGM_20))
case(K, "free above occupied", NAV, "thresh",
     setup=ros_map(YAML_OK.replace("0.196", "0.9"), PGM_20))
case(K, "negate 7", NAV, "negate", setup=ros_map(YAML_OK.replace("negate: 0", "negate: 7"), PGM_20))
case(K, "a YAML of 10^5 nested lists", NAV, "", setup=ros_map("image: " + "[" * 100_000, PGM_20))
case(K, "an image path to /dev/zero", NAV, "/dev/zero",
     setup=ros_map(YAML_OK.replace("m.pgm", "/dev/zero"), PGM_20))
case(K, "a shapes map of 10^18 cells", NAV, "",
     setup=nav_file("[map]\nbounds = [[0.0, 0.0], [1000000.0, 1000000.0]]\nresolution = 0.001\n"
                    "[navigation]\nstart = [1.0, 1.0]\ngoal = [2.0, 2.0]\n"))
case(K, "bounds NaN", NAV, "", setup=nav_file(ROOM.replace("[8.0, 6.0]", "[nan, 6.0]")))
case(K, "bounds inverted", NAV, "", setup=nav_file(ROOM.replace("[[0.0, 0.0], [8.0, 6.0]]",
                                                               "[[8.0, 6.0], [0.0, 0.0]]")))
case(K, "a circle of radius -1", NAV, "radius", setup=nav_file(ROOM.replace("radius = 0.3",
                                                                           "radius = -1.0")))
case(K, "a polygon of two points", NAV, "", setup=nav_file(
    ROOM.replace("[[5.2, 5.2], [7.6, 5.2], [7.6, 6.0], [5.2, 6.0]]", "[[5.2, 5.2], [7.6, 5.2]]")))
case(K, "a polygon of 10^6 points", NAV, "", setup=nav_file(ROOM.replace(
    "[[5.2, 5.2], [7.6, 5.2], [7.6, 6.0], [5.2, 6.0]]",
    "[" + ", ".join(f"[{5.2 + (i % 7) * 0.1}, 5.5]" for i in range(1_000_000)) + "]")))
case(K, "a start inside the pillar", NAV, "start",
     setup=nav_file(ROOM.replace("start = [1.0, 1.0]", "start = [1.8, 3.4]")))
case(K, "a goal off the map", NAV, "goal",
     setup=nav_file(ROOM.replace("goal = [7.0, 1.0]", "goal = [70.0, 1.0]")))
case(K, "a goal walled in", NAV, "goal", setup=nav_file(
    ROOM.replace("circles = [", "circles = [{ center = [7.0, 1.0], radius = 2.0 }, ")))
case(K, "a goal behind a closed partition", NAV, "cannot be reached", setup=nav_file(
    ROOM.replace("max = [3.2, 4.2]", "max = [3.2, 6.0]")))
case(K, "margin -1", NAV, "margin", setup=nav_file(ROOM.replace("margin = 0.05", "margin = -1.0")))
case(K, "margin 1e300", NAV, "needs 1e300 m", setup=nav_file(ROOM.replace("margin = 0.05", "margin = 1e300")))
case(K, "an unknown key", NAV, "sneaky", setup=nav_file(ROOM + "sneaky = 1\n"))
case(K, "a planar system", NAV, "planar-ballbot",
     setup=nav_file('system = "planar-ballbot"\n' + ROOM))
case(K, "an unknown system", NAV, "", setup=nav_file('system = "hovercraft"\n' + ROOM))
case(K, "--out /dev/full/x", ["navigate", str(REPO / "examples/maps/room.toml"), "--out",
                              "/dev/full/x"], "/dev/full")
case(K, "--out a file", ["navigate", str(REPO / "examples/maps/room.toml"), "--out", "{D}/f"],
     "is a file", setup=lambda d: write(d / "f", "x"))


def main():
    global BASE
    if not BIN.exists():
        sys.exit(f"{BIN}: build it first (cargo build --release)")
    BASE = base_shards()
    classes: dict[str, list[int]] = {}
    bad = []
    for i, c in enumerate(CASES):
        why = judge(c, i)
        tried, failed = classes.setdefault(c["klass"], [0, 0])
        classes[c["klass"]] = [tried + 1, failed + (why is not None)]
        if why:
            bad.append(f"[{c['klass']}] {c['what']}: {why}")
    print("| class | cases tried | ended cleanly | bad |")
    print("|---|---|---|---|")
    for k, (n, f) in classes.items():
        print(f"| {k} | {n} | {n - f} | {f} |")
    total = sum(n for n, _ in classes.values())
    print(f"| all | {total} | {total - len(bad)} | {len(bad)} |")
    for b in bad:
        print("BAD", b)
    shutil.rmtree(ROOT, ignore_errors=True)
    print(f"{total - len(bad)} passed, {len(bad)} failed")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
