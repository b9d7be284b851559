"""Shared helpers: the CLI binary the bindings are compared with, and a JSON comparison."""

from __future__ import annotations

import json
import math
import os
import pathlib
import subprocess
import threading
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def _cli() -> pathlib.Path:
    """The `shapeplan` CLI: $SHAPEPLAN_BIN, else the release build of this checkout (built
    once if missing)."""
    if os.environ.get("SHAPEPLAN_BIN"):
        return pathlib.Path(os.environ["SHAPEPLAN_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    exe = target / "release" / "shapeplan"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "shapeplan"], cwd=REPO, check=True)
    return exe


@pytest.fixture(scope="session")
def cli():
    exe = _cli()

    def run(*args: str):
        out = subprocess.run([str(exe), *args], capture_output=True, text=True, check=True)
        return json.loads(out.stdout)

    return run


def assert_close(a, b, path="", tol=1e-12, skip=("wall_time_s",)):
    """Two JSON documents equal: same keys, same strings, numbers within `tol` (relative
    to max(1, |b|))."""
    if isinstance(b, dict):
        assert isinstance(a, dict), path
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in b:
            if k not in skip:
                assert_close(a[k], b[k], f"{path}.{k}", tol, skip)
    elif isinstance(b, list):
        assert isinstance(a, list) and len(a) == len(b), f"{path}: lengths"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{path}[{i}]", tol, skip)
    elif isinstance(b, (int, float)) and not isinstance(b, bool):
        assert isinstance(a, (int, float)), path
        assert math.isclose(a, b, rel_tol=tol, abs_tol=tol), f"{path}: {a} != {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def assert_python_runs_during(work):
    """Runs `work()` in a thread while this one keeps stamping the clock: with the GIL held
    during the call the loop would stop for all of it; the OS may still pause it for a time
    slice on a busy machine, far less than half the call."""
    done, span = threading.Event(), []

    def run():
        t = time.perf_counter()
        work()
        span.append(time.perf_counter() - t)
        done.set()

    stamps = [time.perf_counter()]
    th = threading.Thread(target=run)
    th.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
    th.join()
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    assert len(stamps) > 100 and max(gaps) < span[0] / 2, (len(stamps), max(gaps), span)
