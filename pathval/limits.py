"""Resource limits on the input, checked before any large allocation (``docs/model.md``,
"Limits").

A task file or a command line can ask for arbitrarily much work: a step of ``1e-9``, a
number with a million digits, arrays nested a million deep. pathval refuses such input
with one line naming the field, the size of the value and the limit (a
:class:`~pathval.errors.TaskError`, exit code 2), before it parses, allocates or samples
anything of that size:

================================  =====================================  ==================
limit                              where it is checked                    default
================================  =====================================  ==================
file size                          :func:`check_file_size` (before read)   :data:`MAX_FILE_BYTES`
unquoted token length              :func:`scan_text` (before parsing)      :data:`MAX_TOKEN_CHARS`
nesting depth (arrays, tables,     :func:`scan_text` (before parsing)      :data:`MAX_NESTING_DEPTH`
dotted keys)
digits per number                  :func:`exactgeo.numbers.Q` (strings)    :data:`MAX_NUMBER_DIGITS`
order of magnitude of a decimal    :func:`exactgeo.numbers.Q` (strings)    :data:`MAX_EXPONENT`
vertices per polygon               the loader (:mod:`pathval.task`)        :data:`MAX_POLYGON_VERTICES`
configurations per path            the loader                              :data:`MAX_CONFIGURATIONS`
characters per name                the loader                              :data:`MAX_NAME_CHARS`
rotation error bounds (theta)      the loader                              :data:`MAX_ROTATION_BOUND`
magnitude (but configurations)     the loader                              :data:`MAX_MAGNITUDE`
samples per path                   :func:`check_sample_count` (exact       :data:`MAX_SAMPLES`
                                   count from the lengths and the step,   (``--max-samples``)
                                   before sampling)
================================  =====================================  ==================

Each check costs time linear in the size of what it measures and allocates nothing of
the size it refuses.
"""

from __future__ import annotations

import math
import re

from exactgeo.numbers import MAX_DIGITS as MAX_NUMBER_DIGITS
from exactgeo.numbers import MAX_EXPONENT, format_number
from flint import fmpq

from .errors import TaskError

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_TOKEN_CHARS",
    "MAX_NESTING_DEPTH",
    "MAX_NUMBER_DIGITS",
    "MAX_EXPONENT",
    "MAX_POLYGON_VERTICES",
    "MAX_CONFIGURATIONS",
    "MAX_NAME_CHARS",
    "MAX_ROTATION_BOUND",
    "MAX_MAGNITUDE",
    "MAX_SAMPLES",
    "check_file_size",
    "scan_text",
    "segment_sample_count",
    "path_sample_count",
    "check_sample_count",
]

#: Largest task file read (bytes).
MAX_FILE_BYTES = 8 * 1024 * 1024
#: Longest unquoted token in a TOML/JSON text (an integer literal, a bare key, a dotted
#: key written without spaces): characters. Also bounds integer literals' digits.
MAX_TOKEN_CHARS = MAX_NUMBER_DIGITS
#: Deepest nesting of arrays, tables and inline tables (dotted keys and table headers
#: count one level per component). A task file needs 6.
MAX_NESTING_DEPTH = 32
#: Most vertices of one polygon (object or obstacle).
MAX_POLYGON_VERTICES = 50_000
#: Largest magnitude of a task number other than the path's configurations (geometry,
#: bounds, damping, friction, step): 10^100. Configurations may go beyond (they are
#: evaluated exactly); every other number that large only makes the evaluation slow.
MAX_MAGNITUDE_EXPONENT = 100
MAX_MAGNITUDE = 10**MAX_MAGNITUDE_EXPONENT
#: Largest rotation error bound (gripper, object in gripper, placement): pi rounded up.
#: A larger bound allows every orientation, and its evaluation would only be slower.
MAX_ROTATION_BOUND = fmpq(31416, 10000)
#: Longest name (task or obstacle), characters.
MAX_NAME_CHARS = 10_000
#: Most configurations given in ``path.configurations``.
MAX_CONFIGURATIONS = 1_000_000
#: Most samples of the discretized path (default of ``pathval verify --max-samples``).
MAX_SAMPLES = 2_000_000


def check_file_size(size: int, source: str, limit: int = MAX_FILE_BYTES) -> None:
    """Refuse a file of ``size`` bytes above ``limit`` (TaskError on field ``(file)``)."""
    if size > limit:
        raise TaskError(source, "(file)", f"the file has {size} bytes, more than the limit "
                                          f"of {limit} bytes")


# ------------------------------------------------------------------ text scanner

# One token per match: strings (which may hold anything), comments, structure, words.
_TOML_TOKENS = re.compile(r'''
    (?P<mlb>"""(?:\\[\s\S]|[^\\])*?"""(?!"))
  | (?P<mll>\'\'\'[\s\S]*?\'\'\'(?!'))
  | (?P<str>"(?:\\.|[^"\\\n])*"|'[^'\n]*')
  | (?P<com>\#[^\n]*)
  | (?P<nl>\n)
  | (?P<ws>[ \t\r]+)
  | (?P<p>[\[\]{}=,.])
  | (?P<word>[^\s\[\]{}=,."'\#]+)
  | (?P<bad>["'])
''', re.VERBOSE)

_JSON_TOKENS = re.compile(r'''
    (?P<str>"(?:\\.|[^"\\])*")
  | (?P<ws>\s+)
  | (?P<p>[\[\]{},:])
  | (?P<word>[^\s\[\]{},:"]+)
  | (?P<bad>")
''', re.VERBOSE)


def _line_of(text: str, pos: int) -> int:
    return text.count("\n", 0, pos) + 1


def _refuse(source: str, text: str, pos: int, what: str) -> None:
    raise TaskError(source, "(file)", f"line {_line_of(text, pos)}: {what}")


def scan_text(text: str, syntax: str, source: str, *, max_depth: int = MAX_NESTING_DEPTH,
              max_token: int = MAX_TOKEN_CHARS) -> None:
    """Refuse a TOML (``syntax="toml"``) or JSON (``"json"``) text whose nesting is deeper
    than ``max_depth`` or that holds an unquoted token (an integer literal, a bare or dotted
    key) longer than ``max_token`` characters, before the text reaches tomllib or json
    (whose parsers recurse, and convert integer literals of any length). One linear pass
    over the text; the depth is an upper bound of the parser's nesting (it may count a
    malformed text deeper than the parser would). Malformed text that passes is left to
    the parser to report."""
    if syntax == "json":
        _scan_json(text, source, max_depth, max_token)
    else:
        _scan_toml(text, source, max_depth, max_token)


def _too_deep(source, text, pos, depth, max_depth):
    _refuse(source, text, pos, f"nesting deeper than the limit of {max_depth} levels "
                               "(arrays, tables, inline tables and dotted keys)")


def _too_long(source, text, m, max_token):
    n = m.end() - m.start()
    _refuse(source, text, m.start(), f"an unquoted value or key of {n} characters exceeds "
                                     f"the limit of {max_token} characters (quote long numbers "
                                     f"as strings: at most {MAX_NUMBER_DIGITS} digits each)")


def _scan_json(text, source, max_depth, max_token):
    depth = 0
    for m in _JSON_TOKENS.finditer(text):
        kind = m.lastgroup
        if kind == "p":
            ch = m.group()
            if ch in "[{":
                depth += 1
                if depth > max_depth:
                    _too_deep(source, text, m.start(), depth + 1, max_depth)
            elif ch in "]}":
                depth -= 1
        elif kind == "word" and m.end() - m.start() > max_token:
            _too_long(source, text, m, max_token)


def _scan_toml(text, source, max_depth, max_token):
    # depth model: a header [a.b.c] opens 3 tables (4 for [[a.b.c]]); a statement's key
    # adds one level per dot; each [ or { of a value adds one; inside { keys add dots again
    header = 1
    stack: list[tuple[str, int]] = []  # open brackets: (char, level at opening)
    level = header
    in_key = True  # at a statement start
    in_header = False
    line_start = True
    for m in _TOML_TOKENS.finditer(text):
        kind = m.lastgroup
        if kind in ("ws", "com"):
            continue
        if kind == "nl":
            if not stack:
                line_start, in_key, in_header, level = True, True, False, header
            continue
        if kind == "word":
            if m.end() - m.start() > max_token:
                _too_long(source, text, m, max_token)
            line_start = False
            continue
        if kind != "p":
            line_start = False
            continue
        ch = m.group()
        if line_start and not stack and ch == "[":  # a table header [a.b] or [[a.b]]
            in_header, line_start = True, False
            level = 1
            header = 1
            continue
        line_start = False
        if in_header:
            if ch == "[":
                level += 1
            elif ch == ".":
                level += 1
            elif ch == "]":
                header = level + 1
                in_header = False
                in_key = True
            if level > max_depth:
                _too_deep(source, text, m.start(), level + 1, max_depth)
            continue
        if ch == "." and in_key:
            level += 1
        elif ch == "=":
            in_key = False
        elif ch in "[{":
            stack.append((ch, level))
            level += 1
            in_key = ch == "{"
        elif ch in "]}":
            if stack:
                _, level = stack.pop()
            in_key = False
        elif ch == "," and stack and stack[-1][0] == "{":
            level = stack[-1][1] + 1
            in_key = True
        if level > max_depth:
            _too_deep(source, text, m.start(), level + 1, max_depth)


# ------------------------------------------------------------------ path samples


def segment_sample_count(length2: fmpq, step: fmpq) -> int:
    """The smallest n >= 1 with ``n * step >= sqrt(length2)`` (exact; ``step > 0``,
    ``length2 >= 0``): the number of parts of one path segment. A few big-integer
    operations whatever the size of n."""
    r = length2 / (step * step)  # need n^2 >= r
    p, q = int(r.p), int(r.q)
    if p <= 0:
        return 1
    n = math.isqrt(p // q)
    while n * n * q < p:
        n += 1
    return max(1, n)


def path_sample_count(task, *, stop_above: int | None = None) -> int:
    """The number of samples of :func:`pathval.evaluation.evaluate.discretize_path` for ``task``
    (one per part of every segment, plus the final configuration), computed exactly from
    the segment lengths in the damping metric and the step, without sampling. With
    ``stop_above``, counting stops as soon as the total exceeds it."""
    cs = task.path.configurations
    step = task.path.step
    L2 = task.control.b_theta / task.control.b
    total = 1
    for a, b in zip(cs, cs[1:]):
        dx, dy, dt = b[0] - a[0], b[1] - a[1], b[2] - a[2]
        total += segment_sample_count(dx * dx + dy * dy + L2 * dt * dt, step)
        if stop_above is not None and total > stop_above:
            return total
    return total


def check_sample_count(task, limit: int = MAX_SAMPLES, *, option: str = "--max-samples") -> int:
    """The number of samples of ``task``'s path; raises :class:`TaskError` on field
    ``path.step`` when it exceeds ``limit`` (naming the count, the limit and ``option``,
    the way to raise it). Runs before any sample is made."""
    n = path_sample_count(task, stop_above=limit)
    if n > limit:
        exact = path_sample_count(task, stop_above=None)
        raise TaskError(task.source or "<task>", "path.step",
                        f"the path would need {_count(exact)} samples at step "
                        f"{_short_q(task.path.step)}, more than the limit of {limit} "
                        f"(use a larger step, or raise the limit with {option})")
    return n


def _count(n: int) -> str:
    """``n`` in digits, or ``about 10^k`` for a huge n (no decimal conversion of it)."""
    if n < 10**15:
        return str(n)
    return f"about 10^{int((n.bit_length() - 1) * 0.30102999566398120)}"


def _short_q(q: fmpq) -> str:
    return format_number(q)
