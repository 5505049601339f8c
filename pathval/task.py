"""The task model and its loader.

A task (``docs/model.md``, "Task file format") is the manipulated object, the static
obstacles, the bounds of the uncertainty sources (a)-(e), the damping controller, the
friction coefficient and the nominal path. :func:`load_task` reads a TOML (or JSON) file,
:func:`parse_task` a dict of the same structure; both validate everything once and raise
:class:`~pathval.errors.TaskError` -- one line ``"<source>: <field>: <reason>"`` -- on the
first problem found. Everything downstream may rely on the invariants below without
checking them again.

Invariants of a :class:`Task` built by the loader (exact, no tolerance):

* every number is an exact ``fmpq`` (floats in the file are taken at their binary value);
* every polygon has >= 3 vertices, no two equal, is simple and counter-clockwise (a
  clockwise polygon is rejected, not reversed: reversing would renumber the vertices and
  edges that reports refer to); vertex i is ``vertices[i]``, edge j runs from vertex j to
  vertex j+1 (cyclically), interior on its left (``docs/conventions.md``);
* every uncertainty bound is >= 0; ``0 <= mu_lo <= mu_hi``; ``b > 0``, ``b_theta > 0``;
  ``step > 0``; at least one configuration; obstacle names are unique, non-empty strings.

The data classes are frozen; numbers given to their constructors are converted with
:func:`exactgeo.Q` (which refuses NaN, infinities and bools). The constructors do not
re-check the geometric invariants: build tasks with the loader (or round-trip through
``parse_task(task_to_dict(task))``, which re-validates).
"""

from __future__ import annotations

import dataclasses
import json
import tomllib
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any, Iterator

from exactgeo import Interval, Q, signed_area2
from exactgeo.polygons import simplicity_violation, simplicity_violation_under_tolerance
from exactgeo.errors import InvalidNumberError
from flint import fmpq

from .errors import TaskError, TaskFileNotFound, UnsupportedTaskError

__all__ = [
    "Point",
    "PoseBound",
    "ForceBound",
    "ObjectModel",
    "Obstacle",
    "Uncertainty",
    "Control",
    "Pose",
    "PathSpec",
    "Task",
    "load_task",
    "parse_task",
    "task_from_toml_string",
    "task_to_dict",
]

Point = tuple[fmpq, fmpq]

_ZERO = fmpq(0)


def _q_point(p) -> Point:
    x, y = p
    return (Q(x), Q(y))


def _q_points(ps) -> tuple[Point, ...]:
    return tuple(_q_point(p) for p in ps)


# --------------------------------------------------------------------------------------
# data model
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PoseBound:
    """Bounds on a pose error ``(dx, dy, dtheta)``: ``|dx| <= x``, ``|dy| <= y``,
    ``|dtheta| <= theta`` (lengths in the task unit, theta in radians). All >= 0."""

    x: fmpq
    y: fmpq
    theta: fmpq

    def __post_init__(self):
        for name in ("x", "y", "theta"):
            object.__setattr__(self, name, Q(getattr(self, name)))

    @classmethod
    def zero(cls) -> "PoseBound":
        """The bound of an error-free pose."""
        return cls(_ZERO, _ZERO, _ZERO)

    @property
    def is_zero(self) -> bool:
        return self.x == 0 and self.y == 0 and self.theta == 0

    def scaled(self, factor) -> "PoseBound":
        """Every bound multiplied by ``factor`` (exact)."""
        f = Q(factor)
        return PoseBound(self.x * f, self.y * f, self.theta * f)

    def swapped_xy(self) -> "PoseBound":
        """The same box with x and y exchanged (what a quarter turn does to it)."""
        return PoseBound(self.y, self.x, self.theta)


@dataclass(frozen=True)
class ForceBound:
    """Bounds on a force-sensor error: ``|each force component| <= force`` (N),
    ``|torque| <= torque`` (N times the length unit). Both >= 0."""

    force: fmpq
    torque: fmpq

    def __post_init__(self):
        object.__setattr__(self, "force", Q(self.force))
        object.__setattr__(self, "torque", Q(self.torque))

    @classmethod
    def zero(cls) -> "ForceBound":
        return cls(_ZERO, _ZERO)

    @property
    def is_zero(self) -> bool:
        return self.force == 0 and self.torque == 0

    def scaled(self, factor) -> "ForceBound":
        f = Q(factor)
        return ForceBound(self.force * f, self.torque * f)


@dataclass(frozen=True)
class ObjectModel:
    """The manipulated object: a CCW simple polygon in its body frame (the body origin is
    the reference point r) and the manufacturing tolerance (a) of its vertices."""

    vertices: tuple[Point, ...]
    tolerance: fmpq = _ZERO

    def __post_init__(self):
        object.__setattr__(self, "vertices", _q_points(self.vertices))
        object.__setattr__(self, "tolerance", Q(self.tolerance))

    def edge(self, j: int) -> tuple[Point, Point]:
        """Edge j: from vertex j to vertex j+1 (cyclically)."""
        n = len(self.vertices)
        return self.vertices[j % n], self.vertices[(j + 1) % n]


@dataclass(frozen=True)
class Obstacle:
    """A static object: a CCW simple polygon in the world frame, its manufacturing
    tolerance (a), the bound of its placement error (b) and the point ``origin`` (world
    frame) about which the placement's orientation error rotates."""

    name: str
    vertices: tuple[Point, ...]
    tolerance: fmpq = _ZERO
    placement: PoseBound = field(default_factory=PoseBound.zero)
    origin: Point = (_ZERO, _ZERO)

    def __post_init__(self):
        object.__setattr__(self, "vertices", _q_points(self.vertices))
        object.__setattr__(self, "tolerance", Q(self.tolerance))
        object.__setattr__(self, "origin", _q_point(self.origin))

    def edge(self, j: int) -> tuple[Point, Point]:
        """Edge j: from vertex j to vertex j+1 (cyclically)."""
        n = len(self.vertices)
        return self.vertices[j % n], self.vertices[(j + 1) % n]


@dataclass(frozen=True)
class Uncertainty:
    """Sources (c) gripper and (d) object-in-gripper pose errors (body frame) and (e) the
    force-sensor error. (a) and (b) live with the polygons they perturb."""

    gripper: PoseBound = field(default_factory=PoseBound.zero)
    object_in_gripper: PoseBound = field(default_factory=PoseBound.zero)
    force_sensor: ForceBound = field(default_factory=ForceBound.zero)

    @classmethod
    def none(cls) -> "Uncertainty":
        return cls()

    @property
    def is_zero(self) -> bool:
        return self.gripper.is_zero and self.object_in_gripper.is_zero and self.force_sensor.is_zero

    def scaled(self, factor) -> "Uncertainty":
        return Uncertainty(
            self.gripper.scaled(factor),
            self.object_in_gripper.scaled(factor),
            self.force_sensor.scaled(factor),
        )


@dataclass(frozen=True)
class Control:
    """Damping control ``B v_o = B v_c + w_R`` with ``B = diag(b, b, b_theta)`` and the
    friction coefficient, known to lie in ``[mu_lo, mu_hi]``."""

    b: fmpq
    b_theta: fmpq
    mu_lo: fmpq
    mu_hi: fmpq

    def __post_init__(self):
        for name in ("b", "b_theta", "mu_lo", "mu_hi"):
            object.__setattr__(self, name, Q(getattr(self, name)))

    @property
    def mu(self) -> Interval:
        """The friction coefficient as an exact interval ``[mu_lo, mu_hi]``."""
        return Interval(self.mu_lo, self.mu_hi)

    @property
    def length_scale_squared(self) -> fmpq:
        """``L**2 = b_theta / b`` (exact; L itself is usually irrational)."""
        return self.b_theta / self.b


@dataclass(frozen=True)
class Pose:
    """A configuration ``(x, y, theta)`` of the object's reference point and orientation
    (radians, CCW). Unpacks like a tuple: ``x, y, theta = pose``."""

    x: fmpq
    y: fmpq
    theta: fmpq

    def __post_init__(self):
        for name in ("x", "y", "theta"):
            object.__setattr__(self, name, Q(getattr(self, name)))

    def __iter__(self) -> Iterator[fmpq]:
        return iter((self.x, self.y, self.theta))

    def __len__(self) -> int:
        return 3

    def __getitem__(self, i):
        return (self.x, self.y, self.theta)[i]


@dataclass(frozen=True)
class PathSpec:
    """The nominal path: the configurations in order and the sampling step, measured in
    the damping metric ``|(dx, dy, L dtheta)|`` with ``L = sqrt(b_theta / b)``."""

    configurations: tuple[Pose, ...]
    step: fmpq

    def __post_init__(self):
        object.__setattr__(
            self,
            "configurations",
            tuple(c if isinstance(c, Pose) else Pose(*c) for c in self.configurations),
        )
        object.__setattr__(self, "step", Q(self.step))


@dataclass(frozen=True)
class Task:
    """A whole task. ``source`` (the file it came from) takes no part in equality."""

    name: str
    object: ObjectModel
    obstacles: tuple[Obstacle, ...]
    uncertainty: Uncertainty
    control: Control
    path: PathSpec
    source: str | None = field(default=None, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "obstacles", tuple(self.obstacles))

    def obstacle(self, name: str) -> Obstacle:
        """The obstacle called ``name``; KeyError naming the known names otherwise."""
        for ob in self.obstacles:
            if ob.name == name:
                return ob
        raise KeyError(f"no obstacle named {name!r}; the task has {[o.name for o in self.obstacles]}")

    def has_uncertainty(self) -> bool:
        """True when any bound of the sources (a)-(e) is non-zero (exact). The friction
        interval is not one of them."""
        if self.object.tolerance != 0 or not self.uncertainty.is_zero:
            return True
        return any(ob.tolerance != 0 or not ob.placement.is_zero for ob in self.obstacles)

    def with_uncertainty_scaled(self, factor) -> "Task":
        """A copy with every bound of (a)-(e) multiplied by the non-negative rational
        ``factor`` (exact). Friction, damping, geometry and path are unchanged."""
        try:
            f = Q(factor)
        except InvalidNumberError as e:
            raise TaskError(self.source or "<task>", "factor", str(e)) from None
        if f < 0:
            raise TaskError(self.source or "<task>", "factor", f"expected a non-negative factor, got {f}")
        return dataclasses.replace(
            self,
            object=dataclasses.replace(self.object, tolerance=self.object.tolerance * f),
            obstacles=tuple(
                dataclasses.replace(ob, tolerance=ob.tolerance * f, placement=ob.placement.scaled(f))
                for ob in self.obstacles
            ),
            uncertainty=self.uncertainty.scaled(f),
        )

    def without_uncertainty(self) -> "Task":
        """The nominal task: every bound of (a)-(e) set to zero."""
        return self.with_uncertainty_scaled(0)

    def replace(self, **changes) -> "Task":
        """``dataclasses.replace`` (no re-validation; see the module docstring)."""
        return dataclasses.replace(self, **changes)


# --------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------


def _kind(value: Any) -> str:
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)}"
    if isinstance(value, bool):
        return f"a bool ({value!r})"
    if isinstance(value, str):
        return f"a string {_short(value)}"
    if isinstance(value, (int, float)):
        return f"the number {value!r}"
    return f"a {type(value).__name__} ({_short(value)})"


def _short(value: Any, limit: int = 60) -> str:
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def _fmt(q: fmpq) -> str:
    """A readable rendering of an exact number for messages."""
    s = str(q)
    return s if len(s) <= 24 else f"~{float(q):.17g}"


def _fmt_point(p: Point) -> str:
    return f"({_fmt(p[0])}, {_fmt(p[1])})"


def _join(prefix: str, key: str) -> str:
    return key if not prefix else f"{prefix}.{key}"


class _Checker:
    """Walks the raw dict, converting and checking; every failure names source and field."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, fld: str, reason: str):
        raise TaskError(self.source, fld, reason)

    def table(self, value, fld: str, allowed: tuple[str, ...], required: tuple[str, ...] = ()) -> dict:
        if not isinstance(value, dict):
            self.fail(fld or "(top level)", f"expected a table, got {_kind(value)}")
        where = f"table '{fld}'" if fld else "the top level"
        for key in value:
            if key not in allowed:
                self.fail(
                    _join(fld, str(key)),
                    f"unknown key {str(key)!r} in {where}; expected one of: {', '.join(allowed)}",
                )
        for key in required:
            if key not in value:
                self.fail(_join(fld, key), f"required key is missing in {where}")
        return value

    def seq(self, value, fld: str, what: str) -> list:
        if not isinstance(value, (list, tuple)):
            self.fail(fld, f"expected {what}, got {_kind(value)}")
        return list(value)

    def number(self, value, fld: str) -> fmpq:
        if isinstance(value, (dict, list, tuple)):
            self.fail(fld, f"expected a number, got {_kind(value)}")
        try:
            return Q(value)
        except InvalidNumberError as e:
            self.fail(fld, f"invalid number: {e}")

    def nonneg(self, value, fld: str, what: str = "bound") -> fmpq:
        q = self.number(value, fld)
        if q < 0:
            self.fail(fld, f"negative {what} {_fmt(q)}: must be >= 0")
        return q

    def positive(self, value, fld: str, what: str) -> fmpq:
        q = self.number(value, fld)
        if q <= 0:
            self.fail(fld, f"{what} must be > 0, got {_fmt(q)}")
        return q

    def string(self, value, fld: str) -> str:
        if not isinstance(value, str):
            self.fail(fld, f"expected a string, got {_kind(value)}")
        if not value.strip():
            self.fail(fld, "expected a non-empty name")
        return value

    def point(self, value, fld: str) -> Point:
        v = self.seq(value, fld, "a point [x, y]")
        if len(v) != 2:
            self.fail(fld, f"expected a point [x, y] of 2 numbers, got a list of {len(v)}")
        return (self.number(v[0], f"{fld}[0]"), self.number(v[1], f"{fld}[1]"))

    def polygon(self, value, fld: str) -> tuple[Point, ...]:
        v = self.seq(value, fld, "a list of vertices [[x, y], ...]")
        if len(v) < 3:
            self.fail(fld, f"a polygon needs at least 3 vertices, got {len(v)}")
        pts = tuple(self.point(p, f"{fld}[{i}]") for i, p in enumerate(v))
        self.check_polygon(pts, fld)
        return pts

    def check_polygon(self, pts: tuple[Point, ...], fld: str) -> None:
        n = len(pts)
        for j in range(n):
            k = (j + 1) % n
            if pts[j] == pts[k]:
                a, b = min(j, k), max(j, k)
                self.fail(
                    f"{fld}[{b}]",
                    f"zero-length edge {j}: vertex {a} and vertex {b} are both {_fmt_point(pts[j])}",
                )
        seen: dict[Point, int] = {}
        for i, p in enumerate(pts):
            if p in seen:
                self.fail(f"{fld}[{i}]", f"repeated vertex: vertex {i} equals vertex {seen[p]} {_fmt_point(p)}")
            seen[p] = i
        bad = simplicity_violation(pts)
        if bad is not None:
            i, j, how = bad
            self.fail(fld, f"polygon is not simple: edge {i} {how} edge {j}")
        area2 = signed_area2(pts)
        if area2 < 0:
            self.fail(
                fld,
                "polygon is clockwise (signed area "
                f"{_fmt(area2 / 2)}); list its vertices counter-clockwise (it is not "
                "reversed automatically because that would renumber its vertices and edges)",
            )
        if area2 == 0:  # impossible for a simple polygon; kept as a guard
            self.fail(fld, "polygon has zero area")

    def check_tolerance(self, pts: tuple[Point, ...], tol: fmpq, fld: str) -> None:
        bad = simplicity_violation_under_tolerance(pts, tol)
        if bad is not None:
            i, j, how = bad
            self.fail(fld, f"a tolerance of {_fmt(tol)} can make the polygon non-simple: "
                           f"edges {i} and {j} {how}")

    def pose_bound(self, value, fld: str, extra: tuple[str, ...] = ()) -> tuple[PoseBound, dict]:
        t = self.table(value, fld, ("x", "y", "theta") + extra, ("x", "y", "theta"))
        pb = PoseBound(
            self.nonneg(t["x"], f"{fld}.x"),
            self.nonneg(t["y"], f"{fld}.y"),
            self.nonneg(t["theta"], f"{fld}.theta"),
        )
        return pb, t


# --------------------------------------------------------------------------------------
# exact polygon tests
# --------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------
# parsing
# --------------------------------------------------------------------------------------

_TOP_KEYS = ("name", "object", "obstacle", "uncertainty", "control", "path")


def parse_task(data: dict, source: str = "<dict>", *, default_name: str = "task") -> Task:
    """Validate a dict with the structure of a task file (``docs/model.md``) and build the
    :class:`Task`. Exact: numbers are converted with :func:`exactgeo.Q` (floats at their
    binary value). Raises :class:`TaskError` naming ``source``, the field and the reason
    for the first problem found. ``default_name`` is used when ``name`` is absent.
    """
    c = _Checker(source)
    top = c.table(data, "", _TOP_KEYS, ("object", "control", "path"))

    name = c.string(top["name"], "name") if "name" in top else default_name

    # object -------------------------------------------------------------------------
    o = c.table(top["object"], "object", ("vertices", "tolerance"), ("vertices",))
    obj = ObjectModel(
        c.polygon(o["vertices"], "object.vertices"),
        c.nonneg(o["tolerance"], "object.tolerance", "tolerance") if "tolerance" in o else _ZERO,
    )
    c.check_tolerance(obj.vertices, obj.tolerance, "object.tolerance")

    # obstacles ------------------------------------------------------------------------
    obstacles: list[Obstacle] = []
    names: dict[str, int] = {}
    if "obstacle" in top:
        raw_obs = top["obstacle"]
        if isinstance(raw_obs, dict):
            c.fail("obstacle", "expected a list of tables ([[obstacle]] in TOML), got a single table")
        raw_obs = c.seq(raw_obs, "obstacle", "a list of tables ([[obstacle]] in TOML)")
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

    # uncertainty ----------------------------------------------------------------------
    unc = Uncertainty()
    if "uncertainty" in top:
        u = c.table(top["uncertainty"], "uncertainty", ("gripper", "object_in_gripper", "force_sensor"))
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
        unc = Uncertainty(gr, og, fs)

    # control --------------------------------------------------------------------------
    ct = c.table(top["control"], "control", ("damping", "friction"), ("damping", "friction"))
    d = c.table(ct["damping"], "control.damping", ("b", "b_x", "b_y", "b_theta"), ("b_theta",))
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
    fr = ct["friction"]
    if isinstance(fr, (list, tuple)):
        if len(fr) != 2:
            c.fail("control.friction", f"expected a number or an interval [lo, hi], got a list of {len(fr)}")
        mu_lo = c.nonneg(fr[0], "control.friction[0]", "friction coefficient")
        mu_hi = c.nonneg(fr[1], "control.friction[1]", "friction coefficient")
        if mu_lo > mu_hi:
            c.fail("control.friction", f"empty interval: lower bound {_fmt(mu_lo)} > upper bound {_fmt(mu_hi)}")
    else:
        mu_lo = mu_hi = c.nonneg(fr, "control.friction", "friction coefficient")
    control = Control(b, b_theta, mu_lo, mu_hi)

    # path -----------------------------------------------------------------------------
    pt = c.table(top["path"], "path", ("configurations", "step"), ("configurations", "step"))
    raw_cfg = c.seq(pt["configurations"], "path.configurations", "a list of configurations [x, y, theta]")
    if not raw_cfg:
        c.fail("path.configurations", "at least one configuration is required, got none")
    cfgs = []
    for i, rc in enumerate(raw_cfg):
        f = f"path.configurations[{i}]"
        v = c.seq(rc, f, "a configuration [x, y, theta]")
        if len(v) != 3:
            c.fail(f, f"expected a configuration [x, y, theta] of 3 numbers, got a list of {len(v)}")
        cfgs.append(Pose(*(c.number(v[k], f"{f}[{k}]") for k in range(3))))
    step = c.positive(pt["step"], "path.step", "step")

    return Task(
        name=name,
        object=obj,
        obstacles=tuple(obstacles),
        uncertainty=unc,
        control=control,
        path=PathSpec(tuple(cfgs), step),
        source=source,
    )


class _DuplicateKey(Exception):
    pass


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise _DuplicateKey(k)
        out[k] = v
    return out


def _parse_toml(text: str) -> dict:
    return tomllib.loads(text)


def _parse_json(text: str):
    return json.loads(text, object_pairs_hook=_no_duplicates)


def _toml_error(e: tomllib.TOMLDecodeError) -> str:
    return f"malformed TOML: {e}"


def _json_error(e: Exception) -> str:
    if isinstance(e, _DuplicateKey):
        return f"malformed JSON: duplicate key {e.args[0]!r}"
    if isinstance(e, json.JSONDecodeError):
        return f"malformed JSON: {e.msg} (at line {e.lineno}, column {e.colno})"
    return f"malformed JSON: {e}"


def load_task(path: str | PathLike) -> Task:
    """Read and validate a task file (see :func:`parse_task`). ``.toml`` files are parsed as
    TOML, ``.json`` as JSON; any other suffix is tried as TOML, then as JSON. The file is
    only read, never written. The task's ``name`` defaults to the file's stem. Raises
    :class:`TaskFileNotFound` for a missing file and :class:`TaskError` for every other
    problem (one line: file, field, reason).
    """
    src = str(path)
    p = Path(path)
    try:
        raw = p.read_bytes()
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
    if suffix == ".toml":
        try:
            data = _parse_toml(text)
        except tomllib.TOMLDecodeError as e:
            raise TaskError(src, "(file)", _toml_error(e)) from None
    elif suffix == ".json":
        try:
            data = _parse_json(text)
        except (json.JSONDecodeError, _DuplicateKey) as e:
            raise TaskError(src, "(file)", _json_error(e)) from None
    else:
        try:
            data = _parse_toml(text)
        except tomllib.TOMLDecodeError as te:
            try:
                data = _parse_json(text)
            except (json.JSONDecodeError, _DuplicateKey) as je:
                raise TaskError(
                    src,
                    "(file)",
                    f"neither valid TOML ({_toml_error(te)}) nor valid JSON ({_json_error(je)})",
                ) from None
    return parse_task(data, src, default_name=p.stem or "task")


def task_from_toml_string(text: str, source: str = "<string>") -> Task:
    """Parse and validate a task given as TOML text (see :func:`parse_task`)."""
    try:
        data = _parse_toml(text)
    except tomllib.TOMLDecodeError as e:
        raise TaskError(source, "(file)", _toml_error(e)) from None
    return parse_task(data, source)


def _s(q: fmpq) -> str:
    return str(q)  # "p/q" or "p": parsed back exactly by Q


def _pb_dict(pb: PoseBound) -> dict:
    return {"x": _s(pb.x), "y": _s(pb.y), "theta": _s(pb.theta)}


def task_to_dict(task: Task) -> dict:
    """The task as a plain dict (JSON-serialisable; every number an exact string such as
    ``"-26/5"``) with the structure of a task file: ``parse_task(task_to_dict(t)) == t``.
    Every optional key is written out (zero bounds, origin, the name)."""
    mu = (
        _s(task.control.mu_lo)
        if task.control.mu_lo == task.control.mu_hi
        else [_s(task.control.mu_lo), _s(task.control.mu_hi)]
    )
    return {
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
    }
