"""Type stubs of the Rust extension `shapeplan._core` (re-exported by `shapeplan`)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Vector = Union[Sequence[float], FloatArray]
Spec = Mapping[str, Any]

class Error(ValueError):
    """Bad input or a problem the library refuses; ``str(e)`` is the CLI's message."""

    field: Optional[str]
    """The field (dotted as in scenario files: ``set.m_b``, ``trajectory.to``), or None."""
    index: Optional[int]
    """For ``plan_many``: the position of the failing problem (None elsewhere)."""

def systems() -> List[Dict[str, Any]]:
    """Every registered system as ``shapeplan systems --json`` lists it."""

class System:
    """A system by registry name, with a preset and parameter overrides (``set``)."""

    def __init__(self, name: str, preset: Optional[str] = None,
                 set: Optional[Mapping[str, float]] = None) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def preset(self) -> str: ...
    @property
    def positions(self) -> List[str]: ...
    @property
    def shapes(self) -> List[str]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def shape_sets(self) -> List[str]: ...
    @property
    def parameters(self) -> Dict[str, float]: ...
    def k0_qs(self) -> FloatArray:
        """K⁰_qs (Eq. 16), shape (n_x, n_s)."""
    def k0_qx(self, contributions: Optional[Mapping[str, float]] = None) -> FloatArray:
        """K⁰_qx (Eqs. 19, 24), shape (n_s, n_x)."""
    def gamma(self, qs: Vector, qs_dot: Optional[Vector] = None,
              qs_ddot: Optional[Vector] = None) -> FloatArray:
        """Γ (Eq. 9), shape (n_x,)."""
    def gamma_static(self, qs: Vector) -> FloatArray:
        """Γ' (Eq. 15), shape (n_x,)."""
    def inspect(self, contributions: Optional[Mapping[str, float]] = None,
                qs: Optional[Vector] = None, qs_dot: Optional[Vector] = None,
                qs_ddot: Optional[Vector] = None) -> Dict[str, Any]:
        """What ``shapeplan inspect --json`` prints."""

class Problem:
    """The typed problem: the scenario-file schema as a dict or keyword arguments."""

    def __init__(self, spec: Optional[Spec] = None, **kwargs: Any) -> None: ...
    @staticmethod
    def from_toml(text: str, name: str = "<toml>") -> "Problem": ...
    @staticmethod
    def from_file(path: Union[str, "PathLike[str]"]) -> "Problem": ...
    @property
    def system(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def planner(self) -> Dict[str, Any]: ...
    def desired(self, dt: Optional[float] = None) -> Dict[str, FloatArray]:
        """``t`` (samples,) and ``position`` … ``snap`` (samples, 2)."""
    def profiles(self, dt: Optional[float] = None) -> Dict[str, FloatArray]:
        """Constrained shapes' profiles in radians, (samples,) each."""
    def plan(self) -> "Plan": ...
    def collocate(self) -> "Collocation": ...
    def simulate(self) -> "Simulation": ...

ProblemLike = Union[Problem, Spec, str, "PathLike[str]", None]

class Plan:
    """A plan (Algorithm 1); arrays have one row per sample."""

    status: str
    status_detail: str
    iterations: int
    j: float
    j_history: FloatArray
    rmse_world: float
    rmse_theta: float
    wall_time_s: float
    k: FloatArray
    k0: FloatArray
    feasible: bool
    warnings: List[str]
    peak_shape_deg: FloatArray
    system: str
    positions: List[str]
    shapes: List[str]
    t: FloatArray
    qs: FloatArray
    qs_dot: FloatArray
    qs_ddot: FloatArray
    qx: FloatArray
    qx_desired: FloatArray
    qx_ddot: FloatArray
    world: FloatArray
    world_desired: FloatArray
    def to_dict(self) -> Dict[str, Any]:
        """What ``shapeplan plan --json`` prints."""

class Collocation:
    """A direct-collocation solve; arrays have one row per collocation point."""

    status: str
    iterations: int
    objective: float
    rmse_world: float
    violation: float
    t: FloatArray
    q: FloatArray
    qd: FloatArray
    tau: FloatArray
    world: FloatArray
    def to_dict(self) -> Dict[str, Any]:
        """What ``shapeplan collocate --json`` prints."""

class Simulation:
    """A closed-loop simulation; arrays have one row per control tick."""

    status: str
    rmse_world: float
    max_lean_deg: float
    t: FloatArray
    world: FloatArray
    world_planned: FloatArray
    world_desired: FloatArray
    q: FloatArray
    qd: FloatArray
    tau: FloatArray
    def to_dict(self) -> Dict[str, Any]:
        """What ``shapeplan simulate --scenario FILE --json`` prints."""

def plan(problem: ProblemLike = None, **kwargs: Any) -> Plan: ...
def collocate(problem: ProblemLike = None, **kwargs: Any) -> Collocation: ...
def simulate(problem: ProblemLike = None, **kwargs: Any) -> Simulation: ...
def plan_many(problems: Sequence[Union[Problem, Spec]]) -> List[Plan]: ...

class MonteCarlo:
    """A Monte Carlo study's result (whole, a shard, or shards merged)."""

    system: str
    seed: int
    trials: int
    shard: str
    range: Tuple[int, int]
    whole: bool
    settings_hash: str
    settings: str
    manifest: Dict[str, Any]
    summary: List[Dict[str, Any]]
    """Per architecture: survival and per metric ``{median, p95, max}`` (summary.json's list)."""
    def columns(self, architecture: Optional[str] = None) -> Dict[str, npt.NDArray[Any]]:
        """trials.csv's columns as numpy arrays, one entry per row (trial, architecture)."""
    def timing(self, architecture: Optional[str] = None) -> Dict[str, npt.NDArray[Any]]:
        """timing.csv's columns (measured replan times) as numpy arrays."""
    def to_dict(self) -> Dict[str, Any]:
        """What ``shapeplan montecarlo --json`` prints."""
    def write(self, out: Union[str, "PathLike[str]"]) -> None:
        """Writes the CLI's files into folder ``out`` (one atomic set)."""
    def __len__(self) -> int: ...

def montecarlo(problem: Union[Problem, Spec, str, "PathLike[str]", None] = None, *,
               trials: Optional[int] = None, seed: Optional[int] = None,
               shard: Optional[str] = None, mismatch_max: Optional[float] = None,
               push_max: Optional[float] = None, push_duration: Optional[float] = None,
               noise: Union[Mapping[str, float], str, None] = None,
               friction: Optional[str] = None, offset_max: Optional[float] = None,
               out: Union[str, "PathLike[str]", None] = None) -> MonteCarlo:
    """A Monte Carlo study; the keywords are the document's ``[montecarlo]`` keys (defaults:
    100 trials, seed 1, mismatch bound 0.2, pushes up to 10 % of the robot's balancing weight
    for 0.5 s, noise {angle_deg: 0.05, rate_deg_s: 2.5 lambda x 0.05}, friction "own", offsets
    up to 3 % of its pendulum length g/lambda^2, lambda the rate at which its lean grows
    unbalanced; docs/montecarlo.md); ``out`` is ``output.dir``."""
def montecarlo_merge(dirs: Sequence[Union[str, "PathLike[str]"]],
                     out: Union[str, "PathLike[str]", None] = None) -> MonteCarlo:
    """Shard folders of one study merged, as ``shapeplan montecarlo merge``."""

class Sweep:
    """A sweep's result: one row per grid point (grid order)."""

    vary: List[str]
    def columns(self) -> Dict[str, npt.NDArray[Any]]:
        """sweep.csv's columns as numpy arrays (NaN where a point has no value)."""
    def csv(self) -> str:
        """sweep.csv, as text."""
    def to_dict(self) -> Dict[str, Any]:
        """What ``shapeplan sweep --json`` prints."""
    def write(self, out: Union[str, "PathLike[str]"]) -> None:
        """Writes sweep.csv (and sweep.svg) into folder ``out`` (one atomic set)."""
    def __len__(self) -> int: ...

def sweep(problem: Union[Problem, Spec, str, "PathLike[str]", None] = None, *,
          vary: Union[str, Sequence[str], None] = None,
          out: Union[str, "PathLike[str]", None] = None) -> Sweep:
    """A sweep, as ``shapeplan sweep``; ``vary`` is the document's ``sweep.vary`` (one or two
    ``"SETTING=A:B:N"`` or ``"SETTING=v1,v2,.."``), ``out`` is ``output.dir``."""

class Navigation:
    """A navigation (docs/navigation.md): the route, the fastest timing that holds, its plan
    and the planned footprint's clearance along time."""

    system: str
    route: FloatArray
    """The route's vertices, world x, y, m, (vertices, 2): the start first, the goal last."""
    route_length: float
    inflation: float
    """The clearance the route was searched for (footprint + margin + the map's slack), m."""
    footprint_radius: float
    margin: float
    acceleration_bound: float
    scale: float
    """The timing found, a factor on the durations at ``acceleration_bound``."""
    duration: float
    """The motion's duration, s."""
    t: FloatArray
    """The plan's sample times, s."""
    clearance: FloatArray
    """The planned footprint's clearance at each sample of ``t``, m."""
    ground_clearance: FloatArray
    """The ball's (the ground body's) own clearance at each sample of ``t``, m."""
    min_clearance: float
    plan: Plan
    tries: List[Dict[str, Any]]
    simulation: Optional[Simulation]
    """The closed-loop run (``simulate=True``); None otherwise."""
    simulated_clearance: Optional[FloatArray]
    """The simulated footprint's clearance to the map at every control tick, m
    (``simulate=True``); None otherwise."""
    def to_dict(self) -> Dict[str, Any]:
        """navigation.json, as ``shapeplan navigate --json`` prints it; with ``simulate=True``,
        drive.json, as ``shapeplan navigate --simulate --json`` prints it."""
    def write(self, out: Union[str, "PathLike[str]"]) -> None:
        """Writes the CLI's files (plan.csv, plan.json, route.csv, clearance.csv, map.svg,
        map.json, navigation.json; with ``simulate=True`` the run's too) into folder ``out``
        (one atomic set)."""

def navigate(path: Union[str, "PathLike[str]"], *,
             out: Union[str, "PathLike[str]", None] = None,
             simulate: bool = False) -> Navigation:
    """A navigation file navigated, as ``shapeplan navigate FILE [--out DIR] [--simulate]``;
    ``simulate`` runs it closed loop among the file's movers, replanning; a bad map, an
    unreachable goal or a planar system raise ``Error`` naming the field."""
