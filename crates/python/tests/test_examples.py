"""The examples under examples/python run (the plot one with or without matplotlib), and the
stubs declare everything the extension exports."""

import ast
import pathlib
import subprocess
import sys

import pytest

import shapeplan
from shapeplan import _core
from conftest import REPO

EXAMPLES = sorted((REPO / "examples" / "python").glob("*.py"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(path, tmp_path):
    args = [sys.executable, str(path)]
    if path.name == "overhead.py":
        args.append("1")
    if path.name == "plot_plan.py":
        args.append(str(tmp_path / "plan.png"))
    out = subprocess.run(args, capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip()


def test_table2_example_gives_table2_rmse():
    out = subprocess.run([sys.executable, str(REPO / "examples" / "python" / "table2_planner.py")],
                         capture_output=True, text=True, check=True).stdout
    rows = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    for name in ("cart-pole", "ballbot", "ballbot-arms"):
        assert float(rows[name][2]) == pytest.approx(shapeplan.plan(system=name).rmse_world, abs=1e-4)


def test_stubs_cover_the_extension():
    stub = pathlib.Path(shapeplan.__file__).with_name("_core.pyi")
    assert pathlib.Path(shapeplan.__file__).with_name("py.typed").exists()
    tree = ast.parse(stub.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(_core) if not n.startswith("_")}
    assert public <= declared, public - declared
    for cls in ("System", "Problem", "Plan", "Collocation", "Simulation", "MonteCarlo", "Sweep"):
        node = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls)
        members = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
        members |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        real = {n for n in dir(getattr(_core, cls)) if not n.startswith("_")}
        assert real <= members, (cls, real - members)


def test_the_crate_doc_example_runs():
    """The Python example at the top of crates/python/src/lib.rs (rustdoc does not run it)."""
    text = (REPO / "crates" / "python" / "src" / "lib.rs").read_text()
    doc = [line[4:] if line.startswith("//! ") else line[3:] for line in text.splitlines()
           if line.startswith("//!")]
    start = doc.index("```python") + 1
    code = "\n".join(doc[start:doc.index("```", start)])
    exec(compile(code, "lib.rs doc example", "exec"), {})
