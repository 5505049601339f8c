"""The checks of a task description: one clear typed error per bad field.

The validator used by :func:`pathval.task.loader.parse_task` (kinds, ranges,
polygon simplicity). Split from the former ``pathval/task/``.
"""

from __future__ import annotations

import math
from typing import Any
from exactgeo import Q, signed_area2
from exactgeo.polygons import simplicity_violation, simplicity_violation_under_tolerance
from exactgeo.errors import InvalidNumberError
from exactgeo.numbers import format_number
from flint import fmpq
from .. import limits
from ..errors import TaskError
from .model import Point, PoseBound

__all__ = [
]


def _kind(value: Any) -> str:
    """What a value is, in the words of a task file (TOML/JSON), never a Python type."""
    if value is None:
        return "null"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (list, tuple)):
        return f"an array of {len(value)}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f"a string {_short(value)}"
    if isinstance(value, float):
        return f"the number {value!r}" if value == value and abs(value) != float("inf") \
            else f"the non-finite number {value!r}"
    if isinstance(value, int):
        return f"the number {format_number(value, exact_up_to=24)}"
    name = type(value).__name__
    if name in ("datetime", "date", "time"):
        return f"a {'date-time' if name == 'datetime' else name} ({value})"
    return f"a value that is not a number, string, array or table ({_short(value)})"


def _short(value: Any, limit: int = 60) -> str:
    if isinstance(value, str) and len(value) > 4 * limit:
        value = value[: 2 * limit]  # repr of the head only: no copy of a huge string
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def _fmt(q: fmpq) -> str:
    """A readable rendering of an exact number for messages (any size: exact when short,
    else scientific text; never a float overflow)."""
    return format_number(q, digits=17, exact_up_to=24)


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
        """The exact value of a number field: an integer, a float (its binary value) or a
        string in the grammar of :func:`exactgeo.Q` (the one parser of numbers for TOML,
        JSON and the command line)."""
        if value is None or isinstance(value, (bool, dict, list, tuple)) or \
                type(value).__name__ in ("datetime", "date", "time"):
            self.fail(fld, f"expected a number, got {_kind(value)}")
        if isinstance(value, float) and not math.isfinite(value):
            self.fail(fld, f"expected a finite number, got {_kind(value)} (a literal beyond "
                           "the float range becomes infinite: write it as a string such as "
                           "\"1e400\")")
        try:
            q = Q(value)
        except InvalidNumberError as e:
            self.fail(fld, f"invalid number: {e}")
        if abs(q) > limits.MAX_MAGNITUDE and not fld.startswith("path.configurations"):
            self.fail(fld, f"the number {_fmt(q)} is larger in magnitude than the limit of "
                           f"10^{limits.MAX_MAGNITUDE_EXPONENT}")
        return q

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
        try:
            value.encode("utf-8")
        except UnicodeEncodeError as e:
            self.fail(fld, f"the name is not valid Unicode text: it holds a lone surrogate "
                           f"{value[e.start]!a} at character {e.start}")
        if len(value) > limits.MAX_NAME_CHARS:
            self.fail(fld, f"the name has {len(value)} characters, more than the limit of "
                           f"{limits.MAX_NAME_CHARS}")
        return value

    def point(self, value, fld: str) -> Point:
        v = self.seq(value, fld, "a point [x, y]")
        if len(v) != 2:
            self.fail(fld, f"expected a point [x, y] of 2 numbers, got an array of {len(v)}")
        return (self.number(v[0], f"{fld}[0]"), self.number(v[1], f"{fld}[1]"))

    def polygon(self, value, fld: str) -> tuple[Point, ...]:
        v = self.seq(value, fld, "an array of vertices [[x, y], ...]")
        if len(v) < 3:
            self.fail(fld, f"a polygon needs at least 3 vertices, got {len(v)}")
        if len(v) > limits.MAX_POLYGON_VERTICES:
            self.fail(fld, f"the polygon has {len(v)} vertices, more than the limit of "
                           f"{limits.MAX_POLYGON_VERTICES}")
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
        if pb.theta > limits.MAX_ROTATION_BOUND:
            self.fail(f"{fld}.theta", f"a rotation error bound of {_fmt(pb.theta)} rad is more "
                                      f"than the limit of {limits.MAX_ROTATION_BOUND} rad (pi, "
                                      "rounded up): every orientation is possible")
        return pb, t
