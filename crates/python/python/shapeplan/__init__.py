"""shapeplan: the shape-space planner for shape-accelerated balancing robots
(Nagarajan & Hollis, IJRR 2013), over its Rust core.

Quick start::

    import shapeplan
    plan = shapeplan.plan()                    # Table II: 2 m in 5 s on the ballbot
    plan.status, plan.iterations, plan.rmse_world, plan.k
    plan.t, plan.qs, plan.world                # numpy arrays, one row per sample

    bb = shapeplan.System("ballbot", preset="ijrr2014", set={"m_b": 60.0})
    bb.gamma([0.05, 0.1]), bb.k0_qs(), bb.k0_qx()

    p = shapeplan.Problem(system="ballbot-arms",
                          trajectory=shapeplan.hold(duration=8.0),
                          constrain=[shapeplan.constrain("alpha_ly", shapeplan.pulse(-90, 1, 2, 2, 2))])
    shapeplan.plan(p)

A problem is the scenario-file schema (docs/scenarios.md) as a dict or keyword arguments; a
dict goes down the file's path, so its checks and error messages are the file's. Bad input
raises :class:`Error` (a ``ValueError``) whose ``field`` attribute names the field. Every
solve releases the GIL and can be interrupted with Ctrl-C; :func:`plan_many` plans a list of
problems in parallel in Rust.

A Monte Carlo robustness study (docs/montecarlo.md), with the settings of ``shapeplan
montecarlo``::

    mc = shapeplan.montecarlo(p, trials=20, seed=1, push_max=30.0, out="out/mc")
    mc.summary[1]["success_rate"]              # fig4; per metric median / p95 / max
    cols = mc.columns("fig4")                  # numpy arrays, one entry per trial
    cols["push_n"], cols["final_error_m"], cols["status"]

A sweep (docs/sweeps.md), as ``shapeplan sweep``::

    sw = shapeplan.sweep(p, vary=["duration=4:8:5"], out="out/sweep")
    sw.columns()["rmse_world_m"]               # numpy, one entry per grid point

A navigation on a map (docs/navigation.md), as ``shapeplan navigate``::

    nav = shapeplan.navigate("examples/maps/room.toml", out="out/room")
    nav.route, nav.t, nav.clearance            # numpy: vertices, sample times, clearance
    nav.scale, nav.min_clearance, nav.duration
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

from . import _core
from ._core import (
    Collocation,
    Error,
    MonteCarlo,
    Navigation,
    Plan,
    Problem,
    Simulation,
    Sweep,
    System,
    collocate,
    montecarlo,
    montecarlo_merge,
    navigate,
    plan,
    plan_many,
    simulate,
    sweep,
    systems,
)

Error.__module__ = "shapeplan"
# Class-level defaults: an Error raised by Python code (or by plan_many's checks) still has both.
Error.field = None
Error.index = None

__all__ = [
    "Collocation",
    "Error",
    "MonteCarlo",
    "Navigation",
    "Plan",
    "Problem",
    "Simulation",
    "Sweep",
    "System",
    "bezier",
    "bezier43",
    "collocate",
    "constrain",
    "goals",
    "hold",
    "line",
    "montecarlo",
    "montecarlo_merge",
    "navigate",
    "plan",
    "plan_many",
    "pulse",
    "ramp",
    "sequence",
    "shape_hold",
    "simulate",
    "sweep",
    "systems",
]


def _point(p: Optional[Sequence[float]]) -> Optional[List[float]]:
    return None if p is None else [float(v) for v in p]


def _with_offset(d: Dict[str, Any], offset: Optional[float]) -> Dict[str, Any]:
    if offset is not None:
        d["offset"] = float(offset)
    return d


# Desired trajectories (the `trajectory` table of a scenario file).


def line(to: Sequence[float], duration: float, start: Optional[Sequence[float]] = None,
         offset: Optional[float] = None) -> Dict[str, Any]:
    """A rest-to-rest nonic line from ``start`` (default the origin) to ``to`` ([x] or
    [x, y], m) in ``duration`` s; ``offset`` s of hold before it."""
    d: Dict[str, Any] = {"kind": "line", "to": _point(to), "duration": float(duration)}
    if start is not None:
        d["from"] = _point(start)
    return _with_offset(d, offset)


def bezier(points: Sequence[Sequence[float]], duration: float,
           offset: Optional[float] = None) -> Dict[str, Any]:
    """A Bézier curve (Eq. 37) through control ``points`` (degree = len - 1 >= 10) in
    ``duration`` s."""
    d = {"kind": "bezier", "points": [_point(p) for p in points], "duration": float(duration)}
    return _with_offset(d, offset)


def bezier43(offset: Optional[float] = None) -> Dict[str, Any]:
    """The paper's degree-43 Bézier curve (Sec. V-A), t_f = 10 s."""
    return _with_offset({"kind": "bezier43"}, offset)


def hold(duration: float, at: Optional[Sequence[float]] = None,
         offset: Optional[float] = None) -> Dict[str, Any]:
    """Standing still at ``at`` (default the origin) for ``duration`` s."""
    d: Dict[str, Any] = {"kind": "hold", "duration": float(duration)}
    if at is not None:
        d["at"] = _point(at)
    return _with_offset(d, offset)


def sequence(*segments: Dict[str, Any], offset: Optional[float] = None) -> Dict[str, Any]:
    """Segments (``line``, ``bezier``, ``hold``; without offsets) joined with C⁴
    continuity, which is checked. A segment's start defaults to the previous one's end."""
    segs = []
    for s in segments:
        s = dict(s)
        s.pop("offset", None)
        segs.append(s)
    return _with_offset({"kind": "sequence", "segments": segs}, offset)


# Constrained-shape profiles (degrees; the `profile` of a `constrain` entry).


def shape_hold(deg: float) -> Dict[str, Any]:
    """A shape held at ``deg`` degrees throughout."""
    return {"kind": "hold", "deg": float(deg)}


def ramp(deg: float, start: float, rise: float) -> Dict[str, Any]:
    """From 0 to ``deg`` degrees, starting at ``start`` s over ``rise`` s, then held."""
    return {"kind": "ramp", "deg": float(deg), "start": float(start), "rise": float(rise)}


def pulse(deg: float, start: float, rise: float, hold: float, fall: float) -> Dict[str, Any]:
    """From 0 to ``deg`` degrees and back: start, rise, hold and fall times in s."""
    return {"kind": "pulse", "deg": float(deg), "start": float(start), "rise": float(rise),
            "hold": float(hold), "fall": float(fall)}


def goals(*points: Sequence[float]) -> Dict[str, Any]:
    """Through ``(t_s, deg)`` goals, at rest at each, by nonic steps."""
    return {"kind": "goals", "goals": [[float(t), float(d)] for t, d in points]}


def constrain(shape: str, profile: Dict[str, Any]) -> Dict[str, Any]:
    """A constrained shape (Sec. IV-C): coordinate ``shape`` follows ``profile``."""
    return {"shape": shape, "profile": profile}
