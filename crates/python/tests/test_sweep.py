"""shapeplan.sweep against the CLI's `shapeplan sweep`: the same rows (sweep.csv's bytes but
the measured planning times, the same figure), numpy columns that are the CSV's, the document's
checks and messages, and the GIL released while it plans."""

import csv
import io
import subprocess

import numpy as np
import pytest

import shapeplan
from conftest import _cli, assert_python_runs_during

VARY = ["duration=3:5:3", "system=cart-pole,ballbot"]


def rows_without_times(text):
    rows = list(csv.reader(io.StringIO(text)))
    j = rows[0].index("wall_time_s")
    return [r[:j] + r[j + 1:] for r in rows]


def test_a_python_sweep_writes_the_cli_files(tmp_path):
    out = subprocess.run([str(_cli()), "sweep", *[a for v in VARY for a in ("--vary", v)],
                          "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert out.returncode == 1, out.stderr      # a refused grid point (3 s on the ballbot)
    sw = shapeplan.sweep(vary=VARY, out=tmp_path / "py")
    cli_csv = (tmp_path / "cli" / "sweep.csv").read_text()
    assert rows_without_times((tmp_path / "py" / "sweep.csv").read_text()) == \
        rows_without_times(cli_csv)
    assert (tmp_path / "py" / "sweep.svg").read_bytes() == \
        (tmp_path / "cli" / "sweep.svg").read_bytes()
    assert rows_without_times(sw.csv()) == rows_without_times(cli_csv)
    assert sw.vary == ["duration", "system"] and len(sw) == 6


def test_columns_are_the_csv(tmp_path):
    sw = shapeplan.sweep(vary="duration=4,5", out=tmp_path)
    rows = list(csv.reader(open(tmp_path / "sweep.csv")))
    header, rows = rows[0], rows[1:]
    cols = sw.columns()
    assert list(cols) == header
    for j, name in enumerate(header):
        got = cols[name]
        if got.dtype.kind == "U":
            assert list(got) == [r[j] for r in rows], name
        elif got.dtype == np.bool_:
            assert [str(v).lower() for v in got] == [r[j] for r in rows], name
        elif name != "wall_time_s":
            want = [float(r[j]) if r[j] else np.nan for r in rows]
            np.testing.assert_array_equal(got, want, err_msg=name)
    assert sw.to_dict()["vary"] == ["duration"]
    # A refused point: NaN numbers, status `error`, the reason in `error`.
    c = shapeplan.sweep(vary="duration=2,5").columns()
    assert list(c["status"][:1]) == ["error"] and np.isnan(c["rmse_world_m"][0])
    assert "linear region" in c["error"][0] and not c["feasible"][0]


def test_bad_specs_are_the_documents_errors():
    for vary, want in [("speed=1,2", "unknown setting `speed`"),
                       ("duration=2,2", "`2` is given more than once"),
                       (["duration=2,3", "duration=4"], "`duration` varied twice")]:
        with pytest.raises(shapeplan.Error) as e:
            shapeplan.sweep(vary=vary)
        assert want in str(e.value), str(e.value)
        assert e.value.field.startswith("vary"), e.value.field
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.sweep({"trajectory": shapeplan.bezier43()}, vary="duration=5,10")
    assert "cannot be varied on a `bezier43` trajectory" in str(e.value)
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.sweep({"output": {"plot": True}}, vary="duration=5")
    assert "output.plot: not used by `shapeplan sweep`" in str(e.value)


def test_python_runs_while_a_sweep_plans():
    # 153 plans: long enough that a held GIL would show.
    assert_python_runs_during(lambda: shapeplan.sweep(vary=["duration=4:8:17", "m_b=40:80:9"]))
