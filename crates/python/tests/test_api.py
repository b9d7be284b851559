"""The API: numpy shapes and dtypes, problems from dicts / keywords / TOML / files, the
trajectory and profile helpers, plan_many, collocate and simulate."""

import numpy as np
import pytest

import shapeplan
from conftest import REPO


@pytest.mark.parametrize("name", [s["name"] for s in shapeplan.systems()])
def test_numpy_shapes_and_dtypes(name):
    sysm = shapeplan.System(name)
    nx, ns = len(sysm.positions), len(sysm.shapes)
    plan = shapeplan.plan(system=name)
    n = len(plan.t)
    assert n == 501  # 5 s at dt = 0.01, both ends
    for attr, shape in [("t", (n,)), ("qs", (n, ns)), ("qs_dot", (n, ns)), ("qs_ddot", (n, ns)),
                        ("qx", (n, nx)), ("qx_desired", (n, nx)), ("qx_ddot", (n, nx)),
                        ("world", (n, nx)), ("world_desired", (n, nx)), ("k", (ns, nx)),
                        ("k0", (ns, nx)), ("peak_shape_deg", (ns,))]:
        a = getattr(plan, attr)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape, attr
    assert plan.j_history.shape == (plan.iterations + 1,) or len(plan.j_history) >= 1
    assert sysm.gamma(np.zeros(ns)).shape == (nx,)
    assert sysm.gamma(np.zeros(ns)).dtype == np.float64
    assert sysm.k0_qs().shape == (nx, ns) and sysm.k0_qx().shape == (ns, nx)
    assert plan.positions == sysm.positions and plan.shapes == sysm.shapes


def test_problem_forms_agree():
    spec = {"system": "cart-pole", "trajectory": shapeplan.line([1.0], 4.0),
            "planner": {"dt": 0.02}}
    toml = ('system = "cart-pole"\n[trajectory]\nkind = "line"\nto = [1.0]\nduration = 4.0\n'
            '[planner]\ndt = 0.02\n')
    plans = [shapeplan.plan(spec), shapeplan.plan(**spec), shapeplan.Problem(spec).plan(),
             shapeplan.plan(shapeplan.Problem.from_toml(toml))]
    for p in plans[1:]:
        np.testing.assert_array_equal(p.qs, plans[0].qs)
        assert p.j == plans[0].j
    assert len(plans[0].t) == 201
    # Keywords lay over the dict.
    assert len(shapeplan.plan(spec, planner={"dt": 0.04}).t) == 101
    # numpy values are accepted where the schema has numbers.
    assert shapeplan.plan(system="cart-pole", trajectory={"kind": "line", "to": np.array([1.0]),
                                                          "duration": np.float64(4.0)},
                          planner={"dt": np.float64(0.02)}).j == plans[0].j


def test_a_system_object_stands_for_name_preset_and_overrides():
    heavy = shapeplan.System("ballbot", set={"m_b": 60.0})
    a = shapeplan.plan(system=heavy)
    b = shapeplan.plan(system="ballbot", preset="ijrr2014", set={"m_b": 60.0})
    np.testing.assert_array_equal(a.qs, b.qs)
    assert a.j != shapeplan.plan().j


def test_default_problem_is_table2():
    p = shapeplan.plan()
    assert p.system == "ballbot" and p.status == "converged" and p.feasible
    assert abs(p.world_desired[-1, 0] - 2.0) < 1e-12
    assert shapeplan.Problem().duration == 5.0


def test_trajectories_and_profiles():
    cases = {
        "line": (shapeplan.line([1.0, 0.5], 4.0, start=[0.5, 0.0]), 4.0),
        "hold": (shapeplan.hold(3.0, at=[1.0]), 3.0),
        "bezier43": (shapeplan.bezier43(), 10.0),
        "bezier": (shapeplan.bezier([[0.1 * min(i, 8)] for i in range(11)], 5.0), 5.0),
        "sequence": (shapeplan.sequence(shapeplan.line([1.0], 3.0), shapeplan.hold(1.0),
                                        shapeplan.line([0.0], 3.0)), 7.0),
        "offset": (shapeplan.line([1.0], 3.0, offset=1.0), 4.0),
    }
    for what, (traj, duration) in cases.items():
        prob = shapeplan.Problem(trajectory=traj)
        assert prob.duration == pytest.approx(duration), what
        d = prob.desired(dt=0.01)
        assert d["t"].shape == (round(duration / 0.01) + 1,)
        assert d["position"].shape == (len(d["t"]), 2) and d["snap"].shape == (len(d["t"]), 2)
    line = shapeplan.Problem(trajectory=shapeplan.line([1.0, 0.5], 4.0, start=[0.5, 0.0])).desired()
    np.testing.assert_allclose(line["position"][0], [0.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(line["position"][-1], [1.0, 0.5], atol=1e-12)
    np.testing.assert_allclose(line["velocity"][[0, -1]], 0.0, atol=1e-12)
    # Constrained shapes follow their profiles in the plan.
    prob = shapeplan.Problem(system="ballbot-arms", trajectory=shapeplan.hold(8.0),
                             constrain=[shapeplan.constrain("alpha_ly", shapeplan.pulse(-90, 1, 2, 2, 2)),
                                        shapeplan.constrain("alpha_ry", shapeplan.ramp(-45, 1, 2))])
    prof = prob.profiles()
    assert prof["alpha_ly"].min() == pytest.approx(-np.pi / 2)
    assert prof["alpha_ry"][-1] == pytest.approx(-np.pi / 4)
    plan = prob.plan()
    col = plan.shapes.index("alpha_ly")
    np.testing.assert_allclose(plan.qs[:, col], prof["alpha_ly"], atol=1e-9)
    held = shapeplan.Problem(system="ballbot-arms",
                             constrain=[shapeplan.constrain("alpha_lx", shapeplan.shape_hold(10)),
                                        shapeplan.constrain("alpha_ly", shapeplan.goals((1, 20), (3, 0)))])
    assert held.profiles()["alpha_lx"][0] == pytest.approx(np.radians(10))


def test_plan_many_equals_plans_in_order():
    problems = [{"system": "cart-pole", "trajectory": shapeplan.line([d], 5.0)}
                for d in (0.5, 1.0, 1.5, 2.0)]
    many = shapeplan.plan_many(problems)
    assert len(many) == 4
    for p, one in zip(many, problems):
        q = shapeplan.plan(one)
        np.testing.assert_array_equal(p.qs, q.qs)
        assert p.j == q.j
    assert many[0].rmse_world < many[-1].rmse_world
    with pytest.raises(shapeplan.Error) as e:
        shapeplan.plan_many([{}, {"planner": {"dt": 0.03}}])
    assert e.value.index == 1 and "does not divide" in str(e.value)


def test_collocate_and_simulate_settings():
    c = shapeplan.collocate(system="cart-pole", collocation={"points": 21, "transcription": "hermite-simpson"})
    assert c.to_dict()["transcription"] == "hermite-simpson"
    assert c.q.shape[0] == len(c.t) and c.q.dtype == np.float64
    s = shapeplan.simulate(system="cart-pole", simulation={"push": {"force": [5.0, 0.0], "start": 1.0,
                                                                    "duration": 0.2}})
    calm = shapeplan.simulate(system="cart-pole")
    assert s.status == "completed" and s.rmse_world > calm.rmse_world
    assert s.world.shape == (len(s.t), 1) and s.q.shape[1] == 2
    assert s.to_dict()["system"] == "cart-pole"


def test_every_example_scenario_loads():
    files = sorted((REPO / "examples" / "scenarios").glob("*.toml"))
    assert files
    for f in files:
        shapeplan.Problem.from_file(str(f))


def test_help_is_useful():
    assert "Table II" in shapeplan.plan.__doc__
    assert "GIL" in shapeplan.plan.__doc__
    assert shapeplan.System.gamma.__doc__ and shapeplan.Plan.to_dict.__doc__
    assert issubclass(shapeplan.Error, ValueError)
