"""Planning a nominal path with OMPL, pathval as the validator: :func:`plan`.

The configuration space is SE(2) as ``R² × R``: the position of the reference point and
the orientation θ *unwrapped* (a compound OMPL space of two real-vector spaces). pathval's
path is straight in ``(x, y, θ)`` with θ not wrapped (``docs/model.md``, "The path"), and
a turn of 2π is not an exact rational, so OMPL's SO(2) (which interpolates the short way
round) would hand the validator motions it cannot state exactly. The distance is
``|(dx, dy)| + ρ |dθ|`` with ρ the object's reach (:func:`pathval.evaluation.evaluate.object_reach`):
exactly pathval's motion bound, the largest motion of a point of the object.

Validity, certified:

* a **state** is valid unless pathval proves it colliding (the certified collision
  status of :func:`pathval.evaluation.evaluate.identify_samples` is not ``"colliding"``);
* a **motion** between two states is valid only when the straight motion between them is
  certified free or compliant: :func:`pathval.report.path_report.evaluate_path` of the
  two-configuration path (every sample and every piece of the continuous motion). A
  segment's samples and pieces, and its command, depend only on the segment, so a path
  whose every motion is valid is certified free or compliant as a whole; it is verified
  again as a whole at the end. Results are cached per motion.

Every state is rounded to 6 decimals (an exact decimal) before it is validated, and the
same rounding writes the path, so the certified motions are exactly the written ones; the
start (the task's first configuration) and the goal are kept exact.

The path is simplified with OMPL's ``PathSimplifier`` (shortcuts and vertex reduction):
each shortcut is a motion, re-certified by the motion validator. The default planner is
RRTConnect: bidirectional, so the goal tree grows out of a narrow opening (a hole) while
the start tree explores the free space, and it needs no tuning; ``planner`` chooses
another (:data:`PLANNERS`: RRT, PRM, RRT*).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

from exactgeo import Q

from ..errors import InputError
from ..interface.exits import feasibility_code
from ..evaluation.evaluate import identify_samples, object_reach
from ..report.path_report import evaluate_path
from ..simulation.engine import check_float_task
from ..task.model import PathSpec, Pose

__all__ = ["PlanResult", "plan", "PLANNERS", "DEFAULT_PLANNER", "PlannerUnavailable",
           "require_ompl", "canonical"]

DEFAULT_PLANNER = "RRTConnect"
#: Planners of ``ompl.geometric`` offered by ``--planner``. (The KPIECE family needs a
#: projection of the state space, and BIT*'s informed sampler supports no compound space,
#: so they are not offered.)
PLANNERS = ("RRTConnect", "RRT", "PRM", "RRTstar")
_MOTION_OK = ("free", "compliant")


class PlannerUnavailable(InputError):
    """The OMPL Python bindings are not installed (exit code 2)."""


def require_ompl():
    """Import ``ompl.base``, ``ompl.geometric`` and ``ompl.util`` (one-line error if
    missing)."""
    try:
        from ompl import base as ob, geometric as og, util as ou
    except ImportError:  # pragma: no cover - the test extra installs it
        raise PlannerUnavailable("pathval plan needs the OMPL Python bindings: pip install "
                                 "'pathval[plan]'") from None
    return ob, og, ou


def canonical(x: float):
    """The exact decimal a planner coordinate stands for: ``x`` rounded to 6 decimals."""
    return Q(f"{x:.6f}")


@dataclass
class PlanResult:
    """What :func:`plan` found. ``certified``: a path was found and verified free or
    compliant; ``task``: the task with the planned path (or the best path found);
    ``report``: its verification; ``blocking``: the pieces and samples of the best path
    that are not free or compliant; ``tree``: ``(vertices, edges)`` of the planner's
    data, floats; ``path_states``: the planner's path before rounding (floats)."""

    certified: bool
    task: object
    report: object
    planner: str
    time: float
    motions_checked: int
    motions_valid: int
    states_checked: int
    raw_states: int
    tree: tuple = ((), ())
    blocking: list = field(default_factory=list)
    message: str = ""

    @property
    def exit_code(self) -> int:
        """0 a certified path was found, 1 not."""
        return feasibility_code(self.certified)


def _bounds(task, start, goal, bounds):
    reach = object_reach(task)
    if bounds is not None:
        x0, x1, y0, y1 = (float(b) for b in bounds)
        if not (x0 < x1 and y0 < y1):
            raise InputError(f"--bounds: expected xmin < xmax and ymin < ymax, got {bounds}")
        for c in (start, goal):
            if not (x0 <= float(c[0]) <= x1 and y0 <= float(c[1]) <= y1):
                raise InputError(f"--bounds: the start and the goal must lie inside, "
                                 f"{tuple(float(v) for v in c)} does not")
        return x0, x1, y0, y1
    xs = [float(start[0]), float(goal[0])]
    ys = [float(start[1]), float(goal[1])]
    pad = 0.25 * max(max(xs) - min(xs), max(ys) - min(ys)) + 0.1 * reach
    return min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad


def plan(task, goal, *, start=None, planner: str = DEFAULT_PLANNER, time_limit: float = 30.0,
         seed: int = 0, bounds=None, theta_range: float = 0.5,
         simplify: bool = True) -> PlanResult:
    """Plan a nominal path of ``task``'s object from ``start`` (default: the task's first
    configuration) to ``goal`` ``(x, y, θ)`` with OMPL, every motion certified by pathval
    (module docstring), within ``time_limit`` seconds of planning.

    ``bounds``: ``(xmin, xmax, ymin, ymax)`` of the reference point (default: the box of
    the start and the goal, padded by a quarter of its size and a tenth of the object's
    reach); ``theta_range``: θ is sampled in ``[min θ - r, max θ + r]`` of the start and
    goal; ``seed``: OMPL's random seed (set before the planner is built; single-threaded
    runs with the same seed repeat). Returns a :class:`PlanResult`; when no certified path
    is found in time, ``certified`` is False and ``task``/``blocking`` describe the best
    path found (the start tree's branch nearest the goal, then straight to the goal)."""
    ob, og, ou = require_ompl()
    goal, start = _checked_ends(task, goal, start, planner, time_limit)
    fstart, fgoal = tuple(float(v) for v in start), tuple(float(v) for v in goal)
    x0, x1, y0, y1 = _bounds(task, start, goal, bounds)
    th0 = min(fstart[2], fgoal[2]) - float(theta_range)
    th1 = max(fstart[2], fgoal[2]) + float(theta_range)
    reach = object_reach(task)
    step = task.path.step

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) + 1)  # OMPL refuses seed 0
    valid = _Validity(task, start, goal)

    t0 = time.perf_counter()
    colliding = [name for name, c in (("start", start), ("goal", goal)) if not valid.state_ok(c)]
    if colliding:
        raw, tree, solved = None, ((), ()), False
    else:
        raw, tree, solved = _run(ob, og, planner, (x0, x1, y0, y1, th0, th1), reach, fstart,
                                 fgoal, valid.ompl_state_ok, valid.ompl_motion_ok,
                                 time_limit, simplify)
    cleaned = _without_repeats([valid.exact(s) for s in raw] if raw else [start, goal])
    planned = task.replace(path=PathSpec(tuple(Pose(*c) for c in cleaned), step),
                           name=f"{task.name}-planned")
    report = evaluate_path(planned)
    certified = bool(solved) and report.feasible and report.path_class in _MOTION_OK
    elapsed = time.perf_counter() - t0
    blocking = [] if certified else _blocking(report)
    msg = _message(certified, colliding, solved, time_limit, len(cleaned), report, blocking)
    c = valid.counters
    return PlanResult(certified, planned, report, planner, elapsed, c["motions"],
                      c["valid"], c["states"], len(raw or ()), tree, blocking, msg)


def _checked_ends(task, goal, start, planner, time_limit):
    """The exact goal and start (default: the task's first configuration), after checking
    the planner, the time limit and that the floats of OMPL can hold them."""
    if planner not in PLANNERS:
        raise InputError(f"--planner: expected one of {', '.join(PLANNERS)}, got {planner!r}")
    if not (isinstance(time_limit, (int, float)) and math.isfinite(time_limit) and time_limit > 0):
        raise InputError(f"--time: expected a positive number of seconds, got {time_limit!r}")
    check_float_task(task, "plan")
    goal = tuple(Q(v) for v in goal)
    start = tuple(task.path.configurations[0]) if start is None else tuple(Q(v) for v in start)
    for name, c in (("--goal", goal), ("--start", start)):
        if any(abs(v) > 10 ** 9 for v in c):
            raise InputError(f"{name}: pathval plan computes in floats: expected coordinates "
                             f"within 1e9 in magnitude, got {tuple(str(v) for v in c)}")
    return goal, start


def _floats(s):
    """An OMPL SE(2) state as ``(x, y, θ)`` floats."""
    return (s[0][0], s[0][1], s[1][0])


class _Validity:
    """pathval as OMPL's state and motion validator (module docstring): a state is valid
    unless certainly colliding; a motion when its path is certified free or compliant.
    Both cached; ``counters`` counts the states and motions checked and the valid
    motions."""

    def __init__(self, task, start, goal):
        self.task, self.start, self.goal = task, start, goal
        self.fstart = tuple(float(v) for v in start)
        self.fgoal = tuple(float(v) for v in goal)
        self.counters = {"states": 0, "motions": 0, "valid": 0}
        self.state_cache: dict = {}
        self.motion_cache: dict = {}

    def exact(self, state_floats):
        """The exact configuration of a state: the start or goal itself, else the
        canonical rationals of its floats."""
        if state_floats == self.fstart:
            return self.start
        if state_floats == self.fgoal:
            return self.goal
        return tuple(canonical(v) for v in state_floats)

    def state_ok(self, c) -> bool:
        if c not in self.state_cache:
            self.counters["states"] += 1
            ident = identify_samples(self.task, [c])[0]
            self.state_cache[c] = ident.collision != "colliding"
        return self.state_cache[c]

    def motion_ok(self, a, b) -> bool:
        key = (a, b)
        if key not in self.motion_cache:
            self.counters["motions"] += 1
            ok = False
            if a != b and self.state_ok(a) and self.state_ok(b):
                sub = self.task.replace(path=PathSpec((Pose(*a), Pose(*b)), self.task.path.step))
                rep = evaluate_path(sub, stop_at_first_ambiguous=True)
                ok = rep.feasible and rep.path_class in _MOTION_OK
            self.motion_cache[key] = ok
            self.counters["valid"] += ok
        return self.motion_cache[key]

    def ompl_state_ok(self, s) -> bool:
        return self.state_ok(self.exact(_floats(s)))

    def ompl_motion_ok(self, s1, s2) -> bool:
        return self.motion_ok(self.exact(_floats(s1)), self.exact(_floats(s2)))


def _without_repeats(path):
    """``path`` without repeated consecutive states (a shortcut may leave two equal ones)."""
    cleaned = [path[0]]
    for c in path[1:]:
        if c != cleaned[-1]:
            cleaned.append(c)
    return cleaned


def _message(certified, colliding, solved, time_limit, n, report, blocking) -> str:
    if certified:
        return f"certified path found: {n} configurations, verified {report.path_class}"
    if colliding:
        return (f"no certified path: the {' and the '.join(colliding)} "
                f"{'is' if len(colliding) == 1 else 'are'} certainly colliding")
    if solved:
        return ("the planner's path did not verify free or compliant as a whole (a defect: "
                "every motion of it was certified)")
    return (f"no certified path found in {time_limit:g} s; the best path found reaches "
            f"toward the goal and is blocked at {len(blocking)} pieces or samples")


def _blocking(report) -> list:
    out = []
    for s in getattr(report, "segments", None) or ():
        if s.cls not in _MOTION_OK:
            out.append({"kind": "piece", "class": s.cls,
                        "start": [float(v) for v in s.start], "end": [float(v) for v in s.end],
                        "reasons": list(s.result.reasons)[:3]})
    for r in report.configurations:
        if r.cls not in _MOTION_OK:
            out.append({"kind": "sample", "class": r.cls,
                        "configuration": [float(v) for v in r.configuration],
                        "reasons": list(r.reasons)[:3]})
    return out


def _run(ob, og, planner, box, reach, fstart, fgoal, is_valid, check_motion, time_limit,
         simplify):
    """Build the OMPL problem, solve, simplify; every OMPL object stays local (the
    bindings report leaked instances at exit otherwise). Returns ``(states, tree,
    solved)``: the path as float triples (None when not solved: then the best branch),
    the planner data as float vertices and index edges, and whether an exact solution
    was found."""
    x0, x1, y0, y1, th0, th1 = box
    space = ob.CompoundStateSpace()
    r2, r1 = ob.RealVectorStateSpace(2), ob.RealVectorStateSpace(1)
    b2 = ob.RealVectorBounds(2)
    b2.setLow(0, x0)
    b2.setHigh(0, x1)
    b2.setLow(1, y0)
    b2.setHigh(1, y1)
    r2.setBounds(b2)
    b1 = ob.RealVectorBounds(1)
    b1.setLow(th0)
    b1.setHigh(th1)
    r1.setBounds(b1)
    space.addSubspace(r2, 1.0)
    space.addSubspace(r1, float(reach))
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(is_valid)

    class Motion(ob.MotionValidator):
        def checkMotion(self, s1, s2, *rest):
            return check_motion(s1, s2)

    si.setMotionValidator(Motion(si))
    si.setup()

    def state(c):
        s = space.allocState()
        s[0][0], s[0][1], s[1][0] = c
        return s

    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(state(fstart), state(fgoal), 1e-9)
    pl = getattr(og, planner)(si)
    pl.setProblemDefinition(pdef)
    pl.setup()
    status = pl.solve(float(time_limit))
    solved = bool(status) and pdef.hasExactSolution()
    states = None
    if solved:
        path = pdef.getSolutionPath()
        if simplify:
            og.PathSimplifier(si).simplifyMax(path)
        states = [_floats(path.getState(i)) for i in range(path.getStateCount())]
    data = ob.PlannerData(si)
    pl.getPlannerData(data)
    n = data.numVertices()
    verts = [_floats(data.getVertex(i).getState()) for i in range(n)]
    edges = [(i, j) for i in range(n) for j in data.getEdges(i)]
    if not solved:
        states = _best_branch(data, verts, edges, fgoal, reach)
    pl.clear()
    return states, (tuple(verts), tuple(edges)), solved


def _best_branch(data, verts, edges, goal, reach):
    """The start tree's vertex nearest the goal (in the motion bound), the branch to it,
    then the goal: the best path found when none reached the goal."""
    if not verts or data.numStartVertices() == 0:
        return None
    adj: dict = {}
    for i, j in edges:
        adj.setdefault(i, []).append(j)
        adj.setdefault(j, []).append(i)
    s = data.getStartIndex(0)
    parent = {s: None}
    order = [s]
    for u in order:
        for w in adj.get(u, ()):
            if w not in parent:
                parent[w] = u
                order.append(w)

    def dist(c):
        return math.hypot(c[0] - goal[0], c[1] - goal[1]) + reach * abs(c[2] - goal[2])

    best = min(order, key=lambda k: dist(verts[k]))
    branch = []
    while best is not None:
        branch.append(verts[best])
        best = parent[best]
    return branch[::-1] + [goal]
