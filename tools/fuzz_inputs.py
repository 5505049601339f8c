"""Fuzz the command line with hostile and huge input (issue 13).

Each case is a task file (mutated from ``examples/`` and ``tests/pathval/data/``) and a
command line. The properties checked for every case:

* the exit code is 0, 1 or 2 (never a crash, a signal, an internal failure or a hang);
* no traceback on stderr; on exit 2 exactly one non-empty stderr line, with no Python
  type names in it (``NoneType``, ``fmpq``, ...);
* a case marked ``bad`` (malformed, or beyond a documented limit) exits 2: a malformed
  input is never accepted; a case marked ``valid`` exits 0 or 1;
* the input file is unchanged (same bytes, same modification time);
* with ``--subprocess`` (the default of the script) each case runs as its own process
  under ``ulimit -v 4000000`` (4 GB of address space) and a 60 s timeout.

Kinds of case (the names printed in the summary): ``number-string`` (hostile number
strings: non-ASCII digits, 5,000 digits, 1e99999, 1/0, ...), ``number-extreme`` (valid but
beyond the float range: 1e400, 1e-400), ``literal`` (TOML/JSON literals: 1e400, nan, a
5,000-digit integer, dates, booleans), ``nesting`` (arrays, inline tables and dotted keys
40 .. 100,000 deep, TOML and JSON), ``json-digits`` (5,000-digit JSON literals),
``sampling`` (step 1e-9, a configuration at 1e6, theta 1e9, --max-samples), ``huge-value``
(tolerance 1e400, a configuration at 1e400 with --format json, explain --velocity 1e400),
``surrogate`` (lone surrogates in names and keys), ``type`` (null, true, arrays, tables,
strings where numbers go), ``structure`` (missing, unknown and duplicate keys),
``bytes`` (random truncations, byte flips, line deletions and swaps), ``file-size``
(9 MB), ``polygon`` (10^4 and 6·10^4 vertices), ``encoding`` (UTF-16, Latin-1, BOM),
``cli`` (malformed --at/--velocity/--max-samples/--plot, explain exit codes).

Usage::

    python tools/fuzz_inputs.py [--count 1000] [--seed 13] [--jobs 2] [--in-process]
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

__all__ = ["Case", "make_cases", "run_case", "KINDS"]

#: Python's words for types, which a message must not use (it speaks TOML/JSON).
PYTHON_TYPE_NAMES = re.compile(r"\b(NoneType|fmpq|fmpz|Fraction)\b|"
                               r"\b(got|expected) (a |an )?(int|str|dict|list|tuple|bool|float)\b")

EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
JSON_EXAMPLE = ROOT / "tests" / "pathval" / "data" / "peg_in_hole.json"
SMALL = ROOT / "examples" / "guarded_wedge_on_floor.toml"

_QUOTED_NUMBER = re.compile(r'"(-?[0-9][0-9./e+-]*)"')


@dataclass
class Case:
    """One fuzz case. ``files``: name -> bytes written to a fresh directory; ``argv``:
    the command line, where ``{f}`` stands for the path of the first file and ``{d}`` for
    the directory. ``expect``: "bad" (must exit 2), "valid" (must exit 0 or 1) or "any"."""

    kind: str
    expect: str
    files: dict
    argv: list
    note: str = ""


@dataclass
class Outcome:
    case: Case
    code: object
    seconds: float
    problems: list = field(default_factory=list)


def _text(p: Path) -> str:
    return p.read_text()


def _replace_nth_number(rng, text: str, new: str, quote: bool = True) -> str:
    ms = list(_QUOTED_NUMBER.finditer(text))
    m = ms[rng.randrange(len(ms))]
    rep = json.dumps(new) if quote else new
    return text[: m.start()] + rep + text[m.end():]


# ---------------------------------------------------------------- case makers

BAD_NUMBER_STRINGS = [
    "1/0", "\u0661", "\uff11", "\uff11.\uff15", "\u0661\u0662", "0x10", "nan", "inf", "-inf",
    "1" * 5000, "1e99999", "", " ", "1.2.3", "--1", "1/3/4", "+-1", "1e4001", "1_000",
    "\u00bd", "1,5", "0b101", "1e", "e5", ".", "1/" + "3" * 2000, "9" * 1001 + "/7",
    "1\u30000", "\u20061", "1 2", "0.5.", "1e+-3", "٣/٤",
]
EXTREME_NUMBER_STRINGS = ["1e400", "-1e400", "1e-400", "1e4000", "-0", "1/3", "0.0", "7" * 900]


def _number_string(rng):
    base = rng.choice(EXAMPLES)
    s = rng.choice(BAD_NUMBER_STRINGS)
    t = _replace_nth_number(rng, _text(base), s)
    return Case("number-string", "bad", {"t.toml": t.encode("utf-8", "surrogatepass")},
                ["verify", "{f}"], f"{base.name}: {s[:20]!r}")


def _number_extreme(rng):
    base = rng.choice(EXAMPLES)
    s = rng.choice(EXTREME_NUMBER_STRINGS)
    t = _replace_nth_number(rng, _text(base), s)
    fmt = rng.choice(["text", "json"])
    return Case("number-extreme", "any", {"t.toml": t.encode()},
                ["verify", "{f}", "--format", fmt], f"{base.name}: {s[:20]!r}")


BAD_TOML_LITERALS = ["1e400", "-1e400", "nan", "+inf", "-inf", "1" + "0" * 5000,
                     "0x" + "f" * 5000, "1979-05-27", "1979-05-27T07:32:00Z", "07:32:00",
                     "true", "false", "[]", "{}", '""', "'x'", "[1, 2]", "{ a = 1 }",
                     "1__0", "01", "0o" + "7" * 3000]


def _literal(rng):
    base = rng.choice(EXAMPLES)
    lit = rng.choice(BAD_TOML_LITERALS)
    t = _replace_nth_number(rng, _text(base), lit, quote=False)
    return Case("literal", "bad", {"t.toml": t.encode()}, ["verify", "{f}"],
                f"{base.name}: {lit[:20]}")


def _nesting(rng):
    depth = rng.choice([40, 500, 5000, 100_000])
    form = rng.choice(["array", "inline", "dotted", "header", "json-array", "json-object"])
    if form.startswith("json"):
        d = json.loads(_text(JSON_EXAMPLE))
        inner = "[" * depth + "1" + "]" * depth if form == "json-array" else \
            '{"a":' * depth + "1" + "}" * depth
        text = json.dumps(d)
        text = text.replace('"step": "0.5"', f'"step": {inner}', 1) if '"step": "0.5"' in text \
            else text[:-1] + f', "x": {inner}}}'
        return Case("nesting", "bad", {"t.json": text.encode()}, ["verify", "{f}"],
                    f"{form} {depth}")
    t = _text(rng.choice(EXAMPLES))
    if form == "array":
        t = _replace_nth_number(rng, t, "[" * depth + "1" + "]" * depth, quote=False)
    elif form == "inline":
        t = _replace_nth_number(rng, t, "{a = " * depth + "1" + "}" * depth, quote=False)
    elif form == "dotted":
        t = ".".join(["a"] * depth) + " = 1\n" + t
    else:
        t = t + "\n[" + ".".join(["a"] * depth) + "]\n"
    return Case("nesting", "bad", {"t.toml": t.encode()}, ["verify", "{f}"], f"{form} {depth}")


def _json_digits(rng):
    d = json.loads(_text(JSON_EXAMPLE))
    text = json.dumps(d)
    lit = rng.choice(["1" * 5000, "1." + "1" * 5000, "1e" + "9" * 5000, "-" + "2" * 4400,
                      '"' + "3" * 5000 + '"', "1" * 100_000])
    text = text.replace('"0.5"', lit, 1)
    return Case("json-digits", "bad", {"t.json": text.encode()}, ["verify", "{f}"], lit[:12])


def _sampling(rng):
    base = rng.choice(EXAMPLES)
    t = _text(base)
    form = rng.choice(["step", "far", "theta", "max-samples", "max-samples-bad", "step-tiny"])
    argv = ["verify", "{f}"]
    if form == "step":
        t = re.sub(r'step = "[^"]*"', 'step = "1e-9"', t)
    elif form == "step-tiny":
        t = re.sub(r'step = "[^"]*"', 'step = "1e-400"', t)
    elif form == "far":
        t = re.sub(r"configurations = \[\[", 'configurations = [["1e6", "0", "0"], [', t, 1)
        t = re.sub(r'step = "[^"]*"', 'step = "0.05"', t)
    elif form == "theta":
        t = re.sub(r"configurations = \[\[", 'configurations = [["0", "0", "1e9"], [', t, 1)
    elif form == "max-samples":
        argv += ["--max-samples", "1"]  # every example path has at least 2 samples
    else:
        argv += ["--max-samples", rng.choice(["0", "-5", "abc", "1e3", "\u0661\u0660", "9" * 30])]
    return Case("sampling", "bad", {"t.toml": t.encode()}, argv, f"{base.name}: {form}")


def _huge_value(rng):
    form = rng.choice(["tolerance", "config-json", "velocity", "at", "config-text"])
    t = _text(SMALL)
    if form == "tolerance":
        t = re.sub(r'tolerance = "[^"]*"', 'tolerance = "1e400"', t, 1)
        return Case("huge-value", "bad", {"t.toml": t.encode()}, ["verify", "{f}"], form)
    if form.startswith("config"):
        t = re.sub(r"configurations = \[[^\n]*\]\]", 'configurations = [["1e400", 0, 0]]', t)
        fmt = "json" if form == "config-json" else "text"
        return Case("huge-value", "valid", {"t.toml": t.encode()},
                    ["verify", "{f}", "--format", fmt], form)
    if form == "velocity":
        return Case("huge-value", "valid", {"t.toml": t.encode()},
                    ["explain", "{f}", "--at", "0,5,0", "--velocity",
                     rng.choice(["1e400,0,0", "0,-1e400,0", "1e-400,0,1e400"]),
                     "--format", rng.choice(["text", "json"])], form)
    return Case("huge-value", "valid", {"t.toml": t.encode()},
                ["explain", "{f}", "--at", rng.choice(["1e400,0,0", "0,1e400,1e400"]),
                 "--velocity", "0,-1,0", "--format", rng.choice(["text", "json"])], form)


def _surrogate(rng):
    d = json.loads(_text(JSON_EXAMPLE))
    form = rng.choice(["name", "obstacle-name", "key", "toml-bytes"])
    if form == "toml-bytes":
        t = _text(SMALL).replace('name = "', 'name = "\udcff', 1)
        return Case("surrogate", "bad", {"t.toml": t.encode("utf-8", "surrogateescape")},
                    ["verify", "{f}"], form)
    if form == "name":
        d["name"] = rng.choice(["\ud800", "a\udfffb", "\udbff"])
    elif form == "obstacle-name":
        d["obstacle"][0]["name"] = "\ud83d"
    else:
        d["\ud800"] = 1
    text = json.dumps(d)  # ASCII escapes \\ud800: a valid JSON text
    return Case("surrogate", "bad", {"t.json": text.encode()},
                ["verify", "{f}", "--format", rng.choice(["text", "json"])], form)


def _type(rng):
    d = json.loads(_text(JSON_EXAMPLE))
    val = rng.choice([None, True, False, [], {}, "text", [1, 2], {"a": 1}])
    path = rng.choice([("path", "step"), ("control", "friction"), ("object", "tolerance"),
                       ("uncertainty", "gripper", "x"), ("control", "damping", "b"),
                       ("object", "vertices"), ("path", "configurations")])
    node = d
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = val
    expect = "any" if path == ("control", "friction") and val == [1, 2] else "bad"  # an interval
    return Case("type", expect, {"t.json": json.dumps(d).encode()}, ["verify", "{f}"],
                f"{'.'.join(path)} = {json.dumps(val)}")


def _structure(rng):
    t = _text(rng.choice(EXAMPLES))
    form = rng.choice(["missing-step", "unknown-key", "duplicate-key", "missing-control",
                       "json-duplicate"])
    if form == "missing-step":
        t = re.sub(r"\nstep = [^\n]*", "\n", t)
    elif form == "unknown-key":
        t = t.replace("[control]", "[control]\ncolour = 1", 1)
    elif form == "duplicate-key":
        t = t.replace("[control]", "[control]\nfriction = 1\nfriction = 2", 1)
    elif form == "missing-control":
        t = re.sub(r"\[control\][^\[]*", "", t)
    else:
        s = json.dumps(json.loads(_text(JSON_EXAMPLE)))
        s = s[:-1] + ', "name": "a", "name": "b"}'
        return Case("structure", "bad", {"t.json": s.encode()}, ["verify", "{f}"], form)
    return Case("structure", "bad", {"t.toml": t.encode()}, ["verify", "{f}"], form)


def _bytes(rng):
    base = rng.choice(EXAMPLES + [JSON_EXAMPLE])
    b = bytearray(base.read_bytes())
    form = rng.choice(["truncate", "flip", "delete-line", "swap-lines", "insert"])
    if form == "truncate":
        b = b[: rng.randrange(len(b))]
    elif form == "flip":
        for _ in range(rng.randint(1, 5)):
            k = rng.randrange(len(b))
            b[k] = rng.randrange(256)
    elif form == "insert":
        k = rng.randrange(len(b))
        b[k:k] = rng.choice([b"[", b"]", b"{", b'"', b"=", b"\x00", b"\xff", b"9" * 50, b"\n"])
    else:
        lines = bytes(b).split(b"\n")
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        if form == "delete-line":
            del lines[i]
        else:
            lines[i], lines[j] = lines[j], lines[i]
        b = bytearray(b"\n".join(lines))
    return Case("bytes", "any", {"t" + base.suffix: bytes(b)},
                ["verify", "{f}", "--format", rng.choice(["text", "json"])], f"{base.name}: {form}")


def _file_size(rng):
    t = _text(SMALL) + ("# padding " + "x" * 100 + "\n") * 90_000
    return Case("file-size", "bad", {"t.toml": t.encode()}, ["verify", "{f}"], f"{len(t)} bytes")


def _polygon(rng):
    n = rng.choice([10_000, 60_000])
    pts = []
    for k in range(n):
        a = 2 * math.pi * k / n
        pts.append([f"{5 * math.cos(a):.9f}", f"{5 * math.sin(a):.9f}"])
    d = {"object": {"vertices": pts},
         "obstacle": [{"name": "floor", "vertices": [["-50", "-20"], ["50", "-20"], ["50", "-10"],
                                                     ["-50", "-10"]]}],
         "control": {"damping": {"b": "1", "b_theta": "1"}, "friction": "0.3"},
         "path": {"configurations": [["0", "0", "0"], ["0", "-1", "0"]], "step": "0.5"}}
    return Case("polygon", "valid" if n <= 50_000 else "bad", {"t.json": json.dumps(d).encode()},
                ["verify", "{f}"], f"{n} vertices")


def _encoding(rng):
    t = _text(SMALL)
    form = rng.choice(["utf-16", "latin-1", "bom"])
    if form == "utf-16":
        return Case("encoding", "bad", {"t.toml": t.encode("utf-16")}, ["verify", "{f}"], form)
    if form == "latin-1":
        t = t.replace('name = "', 'name = "caf\u00e9', 1)
        return Case("encoding", "bad", {"t.toml": t.encode("latin-1")}, ["verify", "{f}"], form)
    return Case("encoding", "valid", {"t.toml": b"\xef\xbb\xbf" + t.encode()},
                ["verify", "{f}"], form)


def _cli(rng):
    t = _text(SMALL).encode()
    form = rng.choice(["at-digits", "at-arabic", "at-arity", "velocity-text", "plot-dir",
                       "plot-suffix", "explain-ambiguous", "explain-free", "at-fullwidth",
                       "at-long"])
    f = {"t.toml": t}
    if form == "explain-ambiguous":
        amb = (ROOT / "examples" / "peg_in_hole_ambiguous.toml").read_bytes()
        return Case("cli", "valid", {"t.toml": amb},
                    ["explain", "{f}", "--at", "0,-14/5,0", "--velocity", "0,-1/20,0"], form)
    if form == "explain-free":
        return Case("cli", "valid", f, ["explain", "{f}", "--at", "0,100,0", "--velocity",
                                        "0,-1,0"], form)
    at, vel, extra = "0,5,0", "0,-1,0", []
    if form == "at-digits":
        at = "1" * 5000 + ",0,0"
    elif form == "at-long":
        at = ",".join(["1" * 999] * 3) + "0" * 100_000
    elif form == "at-arabic":
        at = "\u0661,0,0"
    elif form == "at-fullwidth":
        at = "\uff10,\uff15,0"
    elif form == "at-arity":
        at = rng.choice(["1,2", "1,2,3,4", ",,", "", "1;2;3"])
    elif form == "velocity-text":
        vel = rng.choice(["a,b,c", "nan,0,0", "inf,0,0", "1/0,0,0"])
    elif form == "plot-dir":
        extra = ["--plot", "{d}/no/such/dir/p.png"]
    else:
        extra = ["--plot", "{d}/p.txt"]
    return Case("cli", "bad", f, ["explain", "{f}", "--at", at, "--velocity", vel] + extra, form)


KINDS = {
    "number-string": _number_string, "number-extreme": _number_extreme, "literal": _literal,
    "nesting": _nesting, "json-digits": _json_digits, "sampling": _sampling,
    "huge-value": _huge_value, "surrogate": _surrogate, "type": _type,
    "structure": _structure, "bytes": _bytes, "file-size": _file_size,
    "polygon": _polygon, "encoding": _encoding, "cli": _cli,
}
# relative frequencies (the heavy kinds are rarer)
WEIGHTS = {"file-size": 1, "polygon": 1, "nesting": 4, "json-digits": 2}


def make_cases(seed: int, count: int) -> list[Case]:
    """``count`` cases, deterministic in ``seed``; every kind appears (count >= 15)."""
    rng = random.Random(seed)
    names = list(KINDS)
    pool = [k for k in names for _ in range(WEIGHTS.get(k, 6))]
    out = [KINDS[k](rng) for k in names[:count]]
    while len(out) < count:
        out.append(KINDS[rng.choice(pool)](rng))
    return out


# ---------------------------------------------------------------- running


def _digest(p: Path):
    st = p.stat()
    return hashlib.sha256(p.read_bytes()).hexdigest(), st.st_mtime_ns


def _prepare(case: Case, directory: Path):
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, data in case.files.items():
        p = directory / name
        p.write_bytes(data)
        paths.append(p)
    argv = [a.replace("{f}", str(paths[0])).replace("{d}", str(directory)) for a in case.argv]
    return paths, argv


def _check(case: Case, code, err: str, seconds: float, digests_ok: bool) -> list[str]:
    problems = []
    if code == "timeout":
        problems.append("hang (timeout)")
    elif code not in (0, 1, 2):
        problems.append(f"crash: exit {code}")
    if "Traceback" in err:
        problems.append("traceback")
    lines = [ln for ln in err.splitlines() if ln.strip()]
    if code == 2:
        if len(lines) != 1:
            problems.append(f"{len(lines)} stderr lines on exit 2")
        elif PYTHON_TYPE_NAMES.search(lines[0]):
            problems.append(f"Python type name in: {lines[0][:200]}")
    if case.expect == "bad" and code in (0, 1):
        problems.append("malformed input accepted")
    if case.expect == "valid" and code == 2:
        problems.append(f"valid input refused: {lines[-1][:200] if lines else ''}")
    if not digests_ok:
        problems.append("input file changed")
    return problems


def run_case(case: Case, directory: Path, *, subprocess_mode: bool = True,
             timeout: float = 60.0, vmem_kb: int = 4_000_000) -> Outcome:
    """Run one case (a subprocess under ``ulimit -v vmem_kb`` and ``timeout``, or
    in-process through :func:`pathval.cli.main`) and check the properties."""
    paths, argv = _prepare(case, directory)
    before = [_digest(p) for p in paths]
    t0 = time.perf_counter()
    if subprocess_mode:
        cmd = ["bash", "-c", f'ulimit -v {int(vmem_kb)} && exec "$0" "$@"', sys.executable,
               "-m", "pathval.cli", *argv]
        try:
            r = subprocess.run(cmd, cwd=ROOT, capture_output=True, timeout=timeout,
                               env={**os.environ, "PYTHONPATH": str(ROOT)})
            code, err = r.returncode, r.stderr.decode("utf-8", "backslashreplace")
        except subprocess.TimeoutExpired:
            code, err = "timeout", ""
    else:
        from pathval.cli import main

        out, errb = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(errb):
            try:
                code = main(argv)
            except BaseException as e:  # noqa: BLE001 -- counted as a crash
                code = f"raised {type(e).__name__}"
                errb.write("Traceback (in-process exception)\n")
        err = errb.getvalue()
    seconds = time.perf_counter() - t0
    ok = [_digest(p) for p in paths] == before
    return Outcome(case, code, seconds, _check(case, code, err, seconds, ok))


def _main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--kinds", default=None,
                    help="comma-separated kinds: run only those cases of the same stream")
    ap.add_argument("--in-process", action="store_true",
                    help="run through pathval.cli.main in this process (no memory limit)")
    a = ap.parse_args(argv)
    cases = make_cases(a.seed, a.count)
    if a.kinds:
        cases = [c for c in cases if c.kind in a.kinds.split(",")]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        def one(k):
            return run_case(cases[k], Path(tmp) / f"c{k}", subprocess_mode=not a.in_process)

        done = []
        with ThreadPoolExecutor(max_workers=max(1, a.jobs if not a.in_process else 1)) as ex:
            for k, o in enumerate(ex.map(one, range(len(cases)))):
                done.append(o)
                if (k + 1) % 100 == 0:
                    print(f"  {k + 1}/{len(cases)} ({time.perf_counter() - t0:.0f} s)",
                          file=sys.stderr)
    kinds = Counter(o.case.kind for o in done)
    codes = defaultdict(Counter)
    for o in done:
        codes[o.case.kind][o.code] += 1
    probs = Counter(p.split(":")[0] for o in done for p in o.problems)
    slowest = max(done, key=lambda o: o.seconds)
    mode = "in-process" if a.in_process else "subprocesses under ulimit -v 4000000, timeout 60 s"
    print(f"{len(done)} fuzz cases, seed {a.seed}, {mode}, {time.perf_counter() - t0:.0f} s")
    print(f"{'kind':16s} {'cases':>5s}  exit codes")
    for k in KINDS:
        print(f"{k:16s} {kinds[k]:5d}  {dict(sorted(codes[k].items(), key=str))}")
    for name in ("traceback", "crash", "hang (timeout)", "malformed input accepted",
                 "valid input refused", "input file changed"):
        print(f"{name}: {probs.get(name, 0)}")
    multi = sum(v for k, v in probs.items() if "stderr lines" in k)
    print(f"exit 2 with other than one stderr line: {multi}")
    print(f"Python type name in a message: {probs.get('Python type name in', 0)}")
    print(f"slowest case: {slowest.seconds:.1f} s ({slowest.case.kind}: {slowest.case.note})")
    bad = [o for o in done if o.problems]
    for o in bad[:30]:
        print("  PROBLEM", o.case.kind, o.case.note[:60], o.code, o.problems)
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(_main())
