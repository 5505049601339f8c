"""Curated mutation testing: apply one-line mutations, run chosen tests, restore the file.

Run from the repository root (not in CI: it runs pytest once per mutant):

    python tools/mutate.py                      # every mutation in tools/mutations.toml
    python tools/mutate.py --only corr-verdict-undecided ident-possible-verdicts
    python tools/mutate.py --file pathval/motion/corrective.py --report /tmp/report.md
    python tools/mutate.py --list               # the mutations, without running

Each mutation in ``tools/mutations.toml`` names a file, a function (or class) in it, a
piece of source text that must occur exactly once inside that function, its replacement,
and the test files (or node ids) that should kill it. The runner

1. runs each distinct test selection once on the unmodified code (it must pass, or the
   results would mean nothing);
2. for each mutation: writes the mutated file (in a scratch copy of the repository, made
   at the start and deleted at the end, so the working tree is never touched and other
   work can go on in it; ``--in-place`` mutates the working tree itself), deletes its cached bytecode, runs
   ``pytest -x`` on the selection (a fresh interpreter), and restores the file in a
   ``finally`` block. SIGINT and SIGTERM restore too; a copy of the original is kept in
   ``<file>.mutate-orig`` while a mutant is live, and a later run restores any such copy
   it finds before doing anything else (a crash or ``kill -9`` leaves nothing broken for
   long);
3. prints a markdown table: mutation, place, outcome, the first failing test.

A mutant is *killed* when pytest fails (exit status 1) or errors (other non-zero status,
e.g. an exception at import); *survived* when the selection passes; *timeout* counts as
killed but is reported separately. Hypothesis runs in the deterministic 'quick' profile
(tests/conftest.py), so the outcome does not depend on a random seed.
"""

from __future__ import annotations

import argparse
import ast
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCE = ROOT  # the tree the spec's paths refer to; ROOT becomes the scratch copy
SPEC = ROOT / "tools" / "mutations.toml"
BACKUP_SUFFIX = ".mutate-orig"


class MutationError(Exception):
    """A mutation that cannot be applied as written (text not found, or not unique)."""


def scratch_copy() -> pathlib.Path:
    """A copy of the repository (sources, tests, proofs, examples; no .git, no caches)."""
    dest = pathlib.Path(tempfile.mkdtemp(prefix="pathval-mutate-")) / "repo"
    shutil.copytree(SOURCE, dest, ignore=shutil.ignore_patterns(
        ".git", "__pycache__", ".hypothesis", ".pytest_cache", "mutants", "*" + BACKUP_SUFFIX,
        "*.egg-info", "build", "dist"))
    return dest


def recover_backups() -> list[str]:
    """Restore every file a previous, interrupted run left mutated."""
    restored = []
    for orig in ROOT.rglob("*" + BACKUP_SUFFIX):
        target = orig.with_name(orig.name[: -len(BACKUP_SUFFIX)])
        shutil.copyfile(orig, target)
        _drop_bytecode(target)
        orig.unlink()
        restored.append(str(target.relative_to(ROOT)))
    return restored


def _drop_bytecode(path: pathlib.Path) -> None:
    cache = path.parent / "__pycache__"
    for pyc in cache.glob(path.stem + ".*.pyc"):
        pyc.unlink(missing_ok=True)


def _span(source: str, name: str) -> tuple[int, int]:
    """Character offsets of the definition ``name`` (``func`` or ``Class.method``)."""
    tree = ast.parse(source)
    parts = name.split(".")
    nodes = tree.body
    found = None
    for part in parts:
        found = next((n for n in nodes if isinstance(n, (ast.FunctionDef, ast.ClassDef,
                                                         ast.AsyncFunctionDef))
                      and n.name == part), None)
        if found is None:
            raise MutationError(f"no definition {name!r}")
        nodes = found.body
    lines = source.splitlines(keepends=True)
    start = sum(len(x) for x in lines[: found.lineno - 1])
    end = sum(len(x) for x in lines[: found.end_lineno])
    return start, end


def apply(source: str, m: dict) -> tuple[str, int]:
    """The mutated source and the 1-based line of the change."""
    if m.get("function"):
        lo, hi = _span(source, m["function"])
    else:
        lo, hi = 0, len(source)
    body = source[lo:hi]
    count = body.count(m["old"])
    if count != 1:
        raise MutationError(f"{m['id']}: {m['old']!r} occurs {count} times in "
                            f"{m.get('function') or m['file']}")
    at = lo + body.index(m["old"])
    mutated = source[:at] + m["new"] + source[at + len(m["old"]):]
    if mutated == source:
        raise MutationError(f"{m['id']}: the replacement changes nothing")
    return mutated, source.count("\n", 0, at) + 1


def load(spec=SPEC) -> tuple[list[dict], dict]:
    data = tomllib.loads(pathlib.Path(spec).read_text())
    groups = data.get("groups", {})
    muts = data["mutation"]
    ids = [m["id"] for m in muts]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise MutationError(f"duplicate mutation ids: {sorted(dup)}")
    for m in muts:
        sel = m.get("tests")
        if isinstance(sel, str):
            sel = groups[sel]
        m["selection"] = tuple(sel)
    return muts, groups


def run_tests(selection, timeout: float) -> tuple[str, str | None, float]:
    """('pass' | 'fail' | 'error' | 'timeout', first failing test, seconds)."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", HYPOTHESIS_PROFILE="quick")
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
           "--tb=line", "-rfE", *selection]
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return "timeout", None, time.monotonic() - t0
    except BaseException:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        raise
    dt = time.monotonic() - t0
    if p.returncode == 0:
        return "pass", None, dt
    first = None
    for line in out.splitlines():
        mm = re.match(r"(FAILED|ERROR) (\S+)", line)
        if mm:
            first = mm.group(2)
            break
    if first is None:
        tail = [x for x in out.splitlines() if x.strip()][-1:]
        first = tail[0][:120] if tail else f"exit status {p.returncode}"
    return ("fail" if p.returncode == 1 else "error"), first, dt


def _on_signal(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def mutate_one(m: dict, timeout: float) -> dict:
    path = ROOT / m["file"]
    original = path.read_text()
    mutated, line = apply(original, m)
    backup = path.with_name(path.name + BACKUP_SUFFIX)
    shutil.copyfile(path, backup)
    try:
        path.write_text(mutated)
        _drop_bytecode(path)
        outcome, killer, dt = run_tests(m["selection"], timeout)
    finally:
        path.write_text(original)
        _drop_bytecode(path)
        backup.unlink(missing_ok=True)
    return dict(id=m["id"], place=f"{m['file']}:{line} ({m.get('function', '')})",
                old=m["old"], new=m["new"], outcome=outcome, killer=killer, seconds=dt,
                note=m.get("note", ""))


def table(rows) -> str:
    def cell(s):
        return str(s).replace("|", "\\|")

    out = ["| id | where | mutation | outcome | first failing test | s |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['id']} | {cell(r['place'])} | `{cell(r['old'])}` → `{cell(r['new'])}` | "
                   f"{r['outcome']} | {cell(r['killer'] or '')} | {r['seconds']:.0f} |")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spec", default=str(SPEC))
    ap.add_argument("--only", nargs="*", help="mutation ids to run")
    ap.add_argument("--file", help="only the mutations of this file")
    ap.add_argument("--list", action="store_true", help="list and check the mutations")
    ap.add_argument("--timeout", type=float, default=600, help="seconds per test run")
    ap.add_argument("--no-baseline", action="store_true",
                    help="skip the unmutated runs (only when you just ran them)")
    ap.add_argument("--report", help="also write the markdown table to this file")
    ap.add_argument("--in-place", action="store_true",
                    help="mutate the working tree itself instead of a scratch copy")
    args = ap.parse_args(argv)
    restored = recover_backups()
    if restored:
        print(f"restored files left mutated by an interrupted run: {restored}")
    global ROOT
    scratch = None
    if not args.in_place and not args.list:
        scratch = ROOT = scratch_copy()
    try:
        return _run(args)
    finally:
        if scratch is not None:
            shutil.rmtree(scratch.parent, ignore_errors=True)


def _run(args) -> int:
    muts, _ = load(args.spec)
    if args.only:
        unknown = set(args.only) - {m["id"] for m in muts}
        if unknown:
            print(f"unknown mutation ids: {sorted(unknown)}", file=sys.stderr)
            return 2
        muts = [m for m in muts if m["id"] in args.only]
    if args.file:
        muts = [m for m in muts if m["file"] == args.file]
    broken = []  # every mutation must apply before anything runs
    for m in muts:
        try:
            apply((ROOT / m["file"]).read_text(), m)
        except (MutationError, OSError) as e:
            broken.append(f"{m['id']} ({m['file']}): {e}")
    if broken:
        print(f"{len(broken)} mutations do not apply:", *broken, sep="\n  ", file=sys.stderr)
        return 2
    if args.list:
        for m in muts:
            print(f"{m['id']:32s} {m['file']}:{apply((ROOT / m['file']).read_text(), m)[1]}"
                  f"  {m['old']!r} -> {m['new']!r}")
        print(f"{len(muts)} mutations apply cleanly")
        return 0
    signal.signal(signal.SIGTERM, _on_signal)
    if not args.no_baseline:
        for sel in sorted({m["selection"] for m in muts}):
            outcome, killer, dt = run_tests(sel, args.timeout)
            print(f"baseline {' '.join(sel)}: {outcome} ({dt:.0f} s)", flush=True)
            if outcome != "pass":
                print(f"the unmutated code fails {killer}: fix that first", file=sys.stderr)
                return 1
    rows = []
    try:
        for m in muts:
            r = mutate_one(m, args.timeout)
            rows.append(r)
            print(f"{r['outcome']:8s} {r['id']:32s} {r['seconds']:5.0f} s  {r['killer'] or ''}",
                  flush=True)
    except KeyboardInterrupt:
        print("interrupted: every file restored", file=sys.stderr)
    killed = sum(r["outcome"] != "pass" for r in rows)
    summary = (f"\n{killed} of {len(rows)} mutants killed"
               f" ({100 * killed / max(1, len(rows)):.0f} %)")
    text = table(rows) + "\n" + summary + "\n"
    print()
    print(text)
    if args.report:
        pathlib.Path(args.report).write_text(text)  # relative to the current directory
    return 0 if killed == len(rows) else 3


if __name__ == "__main__":
    sys.exit(main())
