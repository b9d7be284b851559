"""The bindings give the CLI's numbers: every system's plan against `plan --json`, Γ and K⁰
against `inspect --json` (to 1e-12; in fact the same documents)."""

import numpy as np
import pytest

import shapeplan
from conftest import assert_close

SYSTEMS = [s["name"] for s in shapeplan.systems()]


def test_systems_match_cli(cli):
    assert_close(shapeplan.systems(), cli("systems", "--json")["systems"])
    assert len(SYSTEMS) >= 5


@pytest.mark.parametrize("name", SYSTEMS)
def test_plan_matches_cli(cli, name):
    plan = shapeplan.plan(system=name)
    want = cli("plan", "--system", name, "--json")
    got = plan.to_dict()
    assert_close(got, want)
    # The numpy arrays hold the same numbers as the document.
    s = want["samples"]
    np.testing.assert_allclose(plan.t, s["t"], rtol=1e-12, atol=1e-12)
    for attr, key in [("qs", "qs"), ("qs_dot", "qs_dot"), ("qs_ddot", "qs_ddot"), ("qx", "qx"),
                      ("qx_desired", "qx_desired"), ("qx_ddot", "qx_ddot"), ("world", "world"),
                      ("world_desired", "world_desired")]:
        np.testing.assert_allclose(getattr(plan, attr), np.array(s[key]), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(plan.k, np.array(want["k"]), rtol=1e-12, atol=1e-12)
    assert plan.status == want["status"] and plan.iterations == want["iterations"]
    assert plan.feasible == want["feasible"] and plan.warnings == want["warnings"]
    assert abs(plan.j - want["j"]) <= 1e-12 * max(1.0, abs(want["j"]))
    assert abs(plan.rmse_world - want["rmse_world"]) <= 1e-12
    assert abs(plan.rmse_theta - want["rmse_theta"]) <= 1e-12


def test_plan_of_a_scenario_file_matches_cli(cli):
    path = str(shapeplan_root() / "examples" / "scenarios" / "arms-raised.toml")
    got = shapeplan.Problem.from_file(path).plan().to_dict()
    assert_close(got, cli("plan", "--scenario", path, "--json"))


def shapeplan_root():
    from conftest import REPO
    return REPO


@pytest.mark.parametrize("name", SYSTEMS)
def test_inspect_matches_cli(cli, name):
    sysm = shapeplan.System(name)
    ns = len(sysm.shapes)
    qs = [0.05 * (i + 1) * (-1) ** i for i in range(ns)]
    qs_dot = [0.1 * (i + 1) for i in range(ns)]
    qs_ddot = [-0.2 + 0.05 * i for i in range(ns)]
    fmt = lambda v: ",".join(repr(x) for x in v)  # noqa: E731
    want = cli("inspect", "--system", name, "--qs", fmt(qs), "--qs-dot", fmt(qs_dot),
               "--qs-ddot", fmt(qs_ddot), "--json")
    assert_close(sysm.inspect(qs=qs, qs_dot=qs_dot, qs_ddot=np.array(qs_ddot)), want)
    np.testing.assert_allclose(sysm.gamma(np.array(qs), qs_dot, qs_ddot), want["gamma"],
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(sysm.gamma_static(qs), want["gamma_static"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(sysm.k0_qs(), np.array(want["k0_qs"]), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(sysm.k0_qx(), np.array(want["k0_qx"]), rtol=1e-12, atol=1e-12)


def test_inspect_with_preset_overrides_and_contributions_matches_cli(cli):
    arms = shapeplan.System("ballbot-arms", set={"m_b": 60.0})
    c = {"body": 0.5, "left-arm": 0.25, "right-arm": 0.25}
    want = cli("inspect", "--system", "ballbot-arms", "--set", "m_b=60",
               "--contributions", "body=0.5,left-arm=0.25,right-arm=0.25", "--json")
    assert_close(arms.inspect(contributions=c), want)
    np.testing.assert_allclose(arms.k0_qx(c), np.array(want["k0_qx"]), rtol=1e-12, atol=1e-12)
    assert arms.parameters["m_b"] == 60.0
    planar = shapeplan.System("planar-ballbot", preset="ijrr2013")
    assert_close(planar.inspect(), cli("inspect", "--system", "planar-ballbot", "--preset",
                                       "ijrr2013", "--json"))


def test_collocate_matches_cli(cli):
    got = shapeplan.collocate(system="cart-pole", collocation={"points": 21}).to_dict()
    want = cli("collocate", "--system", "cart-pole", "--points", "21", "--json")
    assert_close(got, want, skip=("wall_time_s", "qp_seconds"))


def test_simulate_of_a_scenario_file_matches_cli(cli):
    path = str(shapeplan_root() / "examples" / "scenarios" / "cart-pole-pushed.toml")
    got = shapeplan.simulate(shapeplan.Problem.from_file(path)).to_dict()
    assert_close(got, cli("simulate", "--scenario", path, "--json"))
