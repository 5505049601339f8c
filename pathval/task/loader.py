"""The task loader: task files (TOML, JSON) and dicts to a validated Task, and back.

(The model is :mod:`pathval.task.model`, the checks :mod:`pathval.task.checks`.)

A task (``docs/model.md``, "Task file format") is the manipulated object, the static
obstacles, the bounds of the uncertainty sources (a)-(e), the damping controller, the
friction coefficient, the nominal path and (optional) the goal region.
:func:`load_task` reads a TOML (or JSON) file, :func:`parse_task` a dict of the same
structure; both validate everything once and raise :class:`~pathval.errors.TaskError` --
one line ``"<source>: <field>: <reason>"`` -- on the first problem found. Everything
downstream may rely on the invariants below without checking them again.

Invariants of a :class:`Task` built by the loader (exact, no tolerance):

* every number is an exact ``fmpq`` (floats in the file are taken at their binary value);
* every polygon has >= 3 vertices, no two equal, is simple and counter-clockwise (a
  clockwise polygon is rejected, not reversed: reversing would renumber the vertices and
  edges that reports refer to); vertex i is ``vertices[i]``, edge j runs from vertex j to
  vertex j+1 (cyclically), interior on its left (``docs/conventions.md``);
* every uncertainty bound and every goal bound is >= 0; ``0 <= mu_lo <= mu_hi``;
  ``b > 0``, ``b_theta > 0``; ``step > 0``; at least one configuration; obstacle names
  are unique, non-empty strings.

The data classes are frozen; numbers given to their constructors are converted with
:func:`exactgeo.Q` (which refuses NaN, infinities and bools). The constructors do not
re-check the geometric invariants: build tasks with the loader (or round-trip through
``parse_task(task_to_dict(task))``, which re-validates).
"""

from __future__ import annotations

import json
import os
import tomllib
from os import PathLike
from pathlib import Path
from flint import fmpq
from .. import limits
from ..errors import TaskError, TaskFileNotFound, UnsupportedTaskError
from .model import (
    Control,
    ForceBound,
    ObjectModel,
    Obstacle,
    PathSpec,
    Pose,
    PoseBound,
    Task,
    Uncertainty,
    _ZERO,
)
from .checks import _Checker, _fmt, _short

__all__ = [
    "load_task",
    "parse_task",
    "task_from_toml_string",
    "task_to_dict",
    "CORRECTIVE_CHOICES",
]


_TOP_KEYS = ("name", "object", "obstacle", "uncertainty", "control", "path", "method", "goal")

#: The values of ``[method] corrective`` (as :data:`pathval.motion.corrective.CORRECTIVE_METHODS`;
#: the task stage may not import the motion stage).
CORRECTIVE_CHOICES = ("constrained", "paper")


def parse_task(data: dict, source: str = "<dict>", *, default_name: str = "task") -> Task:
    """Validate a dict with the structure of a task file (``docs/model.md``) and build the
    :class:`Task`. Exact: numbers are converted with :func:`exactgeo.Q` (floats at their
    binary value). Raises :class:`TaskError` naming ``source``, the field and the reason
    for the first problem found. ``default_name`` is used when ``name`` is absent.
    """
    c = _Checker(source)
    top = c.table(data, "", _TOP_KEYS, ("object", "control", "path"))
    # one section after the other, in this order: the first problem found is reported
    name = c.string(top["name"], "name") if "name" in top else default_name
    obj = _parse_object(c, top["object"])
    obstacles = _parse_obstacles(c, top["obstacle"]) if "obstacle" in top else []
    unc = _parse_uncertainty(c, top["uncertainty"]) if "uncertainty" in top else Uncertainty()
    control = _parse_control(c, top["control"], source)
    path = _parse_path(c, top["path"])
    corrective = _parse_method(c, top["method"]) if "method" in top else "constrained"
    goal = _parse_goal(c, top["goal"]) if "goal" in top else None
    return Task(
        name=name,
        object=obj,
        obstacles=tuple(obstacles),
        uncertainty=unc,
        control=control,
        path=path,
        source=source,
        corrective=corrective,
        goal=goal,
    )


def _parse_object(c: _Checker, raw) -> ObjectModel:
    """The ``[object]`` table: its polygon and tolerance."""
    o = c.table(raw, "object", ("vertices", "tolerance"), ("vertices",))
    obj = ObjectModel(
        c.polygon(o["vertices"], "object.vertices"),
        c.nonneg(o["tolerance"], "object.tolerance", "tolerance") if "tolerance" in o else _ZERO,
    )
    c.check_tolerance(obj.vertices, obj.tolerance, "object.tolerance")
    return obj


def _parse_obstacles(c: _Checker, raw_obs) -> list[Obstacle]:
    """The ``[[obstacle]]`` array: each with a unique name, a polygon, a tolerance and an
    optional placement bound."""
    obstacles: list[Obstacle] = []
    names: dict[str, int] = {}
    if isinstance(raw_obs, dict):
        c.fail("obstacle", "expected an array of tables ([[obstacle]] in TOML), got a single table")
    raw_obs = c.seq(raw_obs, "obstacle", "an array of tables ([[obstacle]] in TOML)")
    for i, rob in enumerate(raw_obs):
        f = f"obstacle[{i}]"
        t = c.table(rob, f, ("name", "vertices", "tolerance", "placement"), ("name", "vertices"))
        oname = c.string(t["name"], f"{f}.name")
        if oname in names:
            c.fail(f"{f}.name", f"duplicate obstacle name {oname!r} (also obstacle[{names[oname]}])")
        names[oname] = i
        verts = c.polygon(t["vertices"], f"{f}.vertices")
        tol = c.nonneg(t["tolerance"], f"{f}.tolerance", "tolerance") if "tolerance" in t else _ZERO
        placement, origin = PoseBound.zero(), (_ZERO, _ZERO)
        if "placement" in t:
            placement, pt = c.pose_bound(t["placement"], f"{f}.placement", ("origin",))
            if "origin" in pt:
                origin = c.point(pt["origin"], f"{f}.placement.origin")
        c.check_tolerance(verts, tol, f"{f}.tolerance")
        obstacles.append(Obstacle(oname, verts, tol, placement, origin))
    return obstacles


def _parse_uncertainty(c: _Checker, raw) -> Uncertainty:
    """The ``[uncertainty]`` table: gripper and object-in-gripper pose bounds, force-sensor
    bounds (each zero when absent)."""
    u = c.table(raw, "uncertainty", ("gripper", "object_in_gripper", "force_sensor"))
    gr = c.pose_bound(u["gripper"], "uncertainty.gripper")[0] if "gripper" in u else PoseBound.zero()
    og = (
        c.pose_bound(u["object_in_gripper"], "uncertainty.object_in_gripper")[0]
        if "object_in_gripper" in u
        else PoseBound.zero()
    )
    fs = ForceBound.zero()
    if "force_sensor" in u:
        ft = c.table(u["force_sensor"], "uncertainty.force_sensor", ("force", "torque"), ("force", "torque"))
        fs = ForceBound(
            c.nonneg(ft["force"], "uncertainty.force_sensor.force"),
            c.nonneg(ft["torque"], "uncertainty.force_sensor.torque"),
        )
    return Uncertainty(gr, og, fs)


def _parse_control(c: _Checker, raw, source: str) -> Control:
    """The ``[control]`` table: damping, then friction."""
    ct = c.table(raw, "control", ("damping", "friction"), ("damping", "friction"))
    b, b_theta = _parse_damping(c, ct["damping"], source)
    mu_lo, mu_hi = _parse_friction(c, ct["friction"])
    return Control(b, b_theta, mu_lo, mu_hi)


def _parse_damping(c: _Checker, raw, source: str):
    """``control.damping``: ``(b, b_theta)``; ``b`` given once, or as equal ``b_x`` and
    ``b_y`` (anisotropic translational damping is refused as unsupported)."""
    d = c.table(raw, "control.damping", ("b", "b_x", "b_y", "b_theta"), ("b_theta",))
    if "b" in d:
        for k in ("b_x", "b_y"):
            if k in d:
                c.fail(f"control.damping.{k}", "give either b or both b_x and b_y, not both")
        b = c.positive(d["b"], "control.damping.b", "damping b")
    else:
        for k in ("b_x", "b_y"):
            if k not in d:
                c.fail(f"control.damping.{k}", "required key is missing (give b, or both b_x and b_y)")
        bx = c.positive(d["b_x"], "control.damping.b_x", "damping b_x")
        by = c.positive(d["b_y"], "control.damping.b_y", "damping b_y")
        if bx != by:
            raise UnsupportedTaskError(
                source,
                "control.damping.b_y",
                f"anisotropic translational damping b_x != b_y is not supported "
                f"(b_x = {_fmt(bx)}, b_y = {_fmt(by)})",
            )
        b = bx
    b_theta = c.positive(d["b_theta"], "control.damping.b_theta", "damping b_theta")
    return b, b_theta


def _parse_friction(c: _Checker, fr):
    """``control.friction``: ``(mu_lo, mu_hi)`` from a number or an interval ``[lo, hi]``."""
    if isinstance(fr, (list, tuple)):
        if len(fr) != 2:
            c.fail("control.friction", f"expected a number or an interval [lo, hi], got an array of {len(fr)}")
        mu_lo = c.nonneg(fr[0], "control.friction[0]", "friction coefficient")
        mu_hi = c.nonneg(fr[1], "control.friction[1]", "friction coefficient")
        if mu_lo > mu_hi:
            c.fail("control.friction", f"empty interval: lower bound {_fmt(mu_lo)} > upper bound {_fmt(mu_hi)}")
    else:
        mu_lo = mu_hi = c.nonneg(fr, "control.friction", "friction coefficient")
    return mu_lo, mu_hi


def _parse_path(c: _Checker, raw) -> PathSpec:
    """The ``[path]`` table: the configurations (at least one, at most the limit) and the
    step."""
    pt = c.table(raw, "path", ("configurations", "step"), ("configurations", "step"))
    raw_cfg = c.seq(pt["configurations"], "path.configurations", "an array of configurations [x, y, theta]")
    if not raw_cfg:
        c.fail("path.configurations", "at least one configuration is required, got none")
    if len(raw_cfg) > limits.MAX_CONFIGURATIONS:
        c.fail("path.configurations", f"the path has {len(raw_cfg)} configurations, more than "
                                      f"the limit of {limits.MAX_CONFIGURATIONS}")
    cfgs = []
    for i, rc in enumerate(raw_cfg):
        f = f"path.configurations[{i}]"
        v = c.seq(rc, f, "a configuration [x, y, theta]")
        if len(v) != 3:
            c.fail(f, f"expected a configuration [x, y, theta] of 3 numbers, got an array of {len(v)}")
        cfgs.append(Pose(*(c.number(v[k], f"{f}[{k}]") for k in range(3))))
    step = c.positive(pt["step"], "path.step", "step")
    return PathSpec(tuple(cfgs), step)


def _parse_method(c: _Checker, raw) -> str:
    """The ``[method]`` table: the corrective test (``"constrained"`` when not given)."""
    corrective = "constrained"
    mt = c.table(raw, "method", ("corrective",))
    if "corrective" in mt:
        corrective = c.string(mt["corrective"], "method.corrective")
        if corrective not in CORRECTIVE_CHOICES:
            c.fail("method.corrective", f"expected one of {', '.join(CORRECTIVE_CHOICES)}, "
                                        f"got {_short(corrective)}")
    return corrective


def _parse_goal(c: _Checker, raw) -> PoseBound:
    """The ``[goal]`` table: its one key ``tolerance``, a pose bound ``{x, y, theta}``
    (all required, each >= 0), the bounds on the deviation of the final configuration
    from where the zero-error realization ends."""
    gt = c.table(raw, "goal", ("tolerance",), ("tolerance",))
    return c.pose_bound(gt["tolerance"], "goal.tolerance")[0]


class _DuplicateKey(Exception):
    pass


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise _DuplicateKey(k)
        out[k] = v
    return out


class _ParseFailure(Exception):
    """A parser refused the text (message ready for TaskError)."""


def _parse_toml(text: str, source: str) -> dict:
    limits.scan_text(text, "toml", source)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise _ParseFailure(f"malformed TOML: {e}") from None
    except (RecursionError, MemoryError):  # scan_text should have refused it first
        raise _ParseFailure("malformed TOML: nested too deeply to parse") from None
    except ValueError as e:  # int() of a literal (scan_text bounds their length)
        raise _ParseFailure(f"malformed TOML: {' '.join(str(e).split())}") from None


def _parse_json(text: str, source: str):
    limits.scan_text(text, "json", source)
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates)
    except _DuplicateKey as e:
        raise _ParseFailure(f"malformed JSON: duplicate key {_short(e.args[0])}") from None
    except json.JSONDecodeError as e:
        raise _ParseFailure(f"malformed JSON: {e.msg} (at line {e.lineno}, column {e.colno})") from None
    except (RecursionError, MemoryError):
        raise _ParseFailure("malformed JSON: nested too deeply to parse") from None
    except ValueError as e:
        raise _ParseFailure(f"malformed JSON: {' '.join(str(e).split())}") from None


def _read_limited(p: Path, src: str) -> bytes:
    """The file's bytes, refusing a file larger than :data:`pathval.limits.MAX_FILE_BYTES`
    before reading it (and never reading more than the limit + 1 bytes)."""
    with open(p, "rb") as fh:
        try:
            size = os.fstat(fh.fileno()).st_size
        except OSError:
            size = 0
        limits.check_file_size(size, src)
        raw = fh.read(limits.MAX_FILE_BYTES + 1)
    limits.check_file_size(len(raw), src)  # a file that grew, or a pipe
    return raw


def load_task(path: str | PathLike) -> Task:
    """Read and validate a task file (see :func:`parse_task`). ``.toml`` files are parsed as
    TOML, ``.json`` as JSON; any other suffix is tried as TOML, then as JSON. The file is
    only read, never written. The task's ``name`` defaults to the file's stem. Raises
    :class:`TaskFileNotFound` for a missing file and :class:`TaskError` for every other
    problem (one line: file, field, reason), including a file, a nesting depth or a token
    beyond the limits of :mod:`pathval.limits` (checked before parsing).
    """
    src = str(path)
    p = Path(path)
    try:
        raw = _read_limited(p, src)
    except FileNotFoundError:
        raise TaskFileNotFound(src, "(file)", "no such file") from None
    except IsADirectoryError:
        raise TaskError(src, "(file)", "is a directory, expected a task file") from None
    except OSError as e:
        raise TaskError(src, "(file)", f"cannot read the file: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise TaskError(src, "(file)", f"not UTF-8 text (invalid byte at offset {e.start})") from None

    suffix = p.suffix.lower()
    try:
        if suffix == ".toml":
            data = _parse_toml(text, src)
        elif suffix == ".json":
            data = _parse_json(text, src)
        else:
            try:
                data = _parse_toml(text, src)
            except (_ParseFailure, TaskError) as te:
                try:
                    data = _parse_json(text, src)
                except (_ParseFailure, TaskError) as je:
                    tmsg = te.reason if isinstance(te, TaskError) else str(te)
                    jmsg = je.reason if isinstance(je, TaskError) else str(je)
                    raise _ParseFailure(f"neither valid TOML ({tmsg}) nor valid JSON ({jmsg})") from None
    except _ParseFailure as e:
        raise TaskError(src, "(file)", str(e)) from None
    return parse_task(data, src, default_name=p.stem or "task")


def task_from_toml_string(text: str, source: str = "<string>") -> Task:
    """Parse and validate a task given as TOML text (see :func:`parse_task`)."""
    if len(text) > limits.MAX_FILE_BYTES:
        limits.check_file_size(len(text.encode("utf-8", "surrogatepass")), source)
    try:
        data = _parse_toml(text, source)
    except _ParseFailure as e:
        raise TaskError(source, "(file)", str(e)) from None
    return parse_task(data, source)


def _s(q: fmpq) -> str:
    return str(q)  # "p/q" or "p": parsed back exactly by Q


def _pb_dict(pb: PoseBound) -> dict:
    return {"x": _s(pb.x), "y": _s(pb.y), "theta": _s(pb.theta)}


def task_to_dict(task: Task) -> dict:
    """The task as a plain dict (JSON-serialisable; every number an exact string such as
    ``"-26/5"``) with the structure of a task file: ``parse_task(task_to_dict(t)) == t``.
    Every optional key is written out (zero bounds, origin, the name), except ``goal``:
    written only when the task states one (None, the default, has no table)."""
    mu = (
        _s(task.control.mu_lo)
        if task.control.mu_lo == task.control.mu_hi
        else [_s(task.control.mu_lo), _s(task.control.mu_hi)]
    )
    out = {
        "name": task.name,
        "object": {
            "vertices": [[_s(x), _s(y)] for x, y in task.object.vertices],
            "tolerance": _s(task.object.tolerance),
        },
        "obstacle": [
            {
                "name": ob.name,
                "vertices": [[_s(x), _s(y)] for x, y in ob.vertices],
                "tolerance": _s(ob.tolerance),
                "placement": {**_pb_dict(ob.placement), "origin": [_s(ob.origin[0]), _s(ob.origin[1])]},
            }
            for ob in task.obstacles
        ],
        "uncertainty": {
            "gripper": _pb_dict(task.uncertainty.gripper),
            "object_in_gripper": _pb_dict(task.uncertainty.object_in_gripper),
            "force_sensor": {
                "force": _s(task.uncertainty.force_sensor.force),
                "torque": _s(task.uncertainty.force_sensor.torque),
            },
        },
        "control": {
            "damping": {"b": _s(task.control.b), "b_theta": _s(task.control.b_theta)},
            "friction": mu,
        },
        "path": {
            "configurations": [[_s(c.x), _s(c.y), _s(c.theta)] for c in task.path.configurations],
            "step": _s(task.path.step),
        },
        "method": {"corrective": task.corrective},
    }
    if task.goal is not None:
        out["goal"] = {"tolerance": _pb_dict(task.goal)}
    return out
