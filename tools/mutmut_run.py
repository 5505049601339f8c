"""Run mutmut (3.x) on one module with a chosen subset of fast tests, in a scratch copy.

Run once so far (mutmut 3.10, exactgeo/polygons.py, 948 mutants in 26 min: docs/testing.md).

    python tools/mutmut_run.py exactgeo/intervals.py tests/exactgeo/test_numbers_intervals.py
    python tools/mutmut_run.py pathval/motion/corrective.py tests/pathval/motion/test_corrective.py \
        tests/pathval/evaluation/test_soundness_oracles.py --max-children 1

mutmut mutates every expression of the module (operators, constants, comparisons,
arguments...), so it reaches far more places than the curated list of tools/mutate.py,
and much of what it reports surviving is equivalent or irrelevant (messages, defaults,
caches). The repository is copied to a temporary directory, the ``[tool.mutmut]``
configuration is appended to the copy's pyproject.toml (the real one is never touched),
``mutmut run`` runs there, and the counts of ``mutmut results`` are printed with the
surviving mutants' names (``--show`` prints their diffs). Not in CI: minutes per module.
"""

from __future__ import annotations

import argparse
import collections
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("module", help="the file to mutate, e.g. exactgeo/intervals.py")
    ap.add_argument("tests", nargs="+", help="pytest selections that should kill its mutants")
    ap.add_argument("--max-children", type=int, default=1, help="parallel mutants (default 1)")
    ap.add_argument("--show", action="store_true", help="print the diff of every survivor")
    ap.add_argument("--keep", action="store_true", help="keep the scratch copy (path printed)")
    args = ap.parse_args(argv)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="pathval-mutmut-"))
    work = tmp / "repo"
    shutil.copytree(ROOT, work, ignore=shutil.ignore_patterns(
        ".git", "__pycache__", ".hypothesis", ".pytest_cache", "mutants", "*.egg-info"))
    package = args.module.split("/")[0]
    others = [p for p in ("exactgeo", "pathval") if p != package]
    cfg = "\n[tool.mutmut]\n" + "\n".join([
        f'source_paths = ["{package}"]',
        f'only_mutate = ["{args.module}"]',
        f"also_copy = {others + ['proofs', 'examples']!r}".replace("'", '"'),
        f"pytest_add_cli_args_test_selection = {list(args.tests)!r}".replace("'", '"'),
        'pytest_add_cli_args = ["-p", "no:cacheprovider", "-x", "-q"]',
    ]) + "\n"
    with open(work / "pyproject.toml", "a") as f:
        f.write(cfg)
    env = dict(os.environ, HYPOTHESIS_PROFILE="quick")
    mutmut = [sys.executable, "-m", "mutmut"]
    try:
        r = subprocess.run(mutmut + ["run", "--max-children", str(args.max_children)], cwd=work,
                           env=env, capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout[-3000:], r.stderr[-3000:], sep="\n")
            return r.returncode
        res = subprocess.run(mutmut + ["results", "--all", "true"], cwd=work, env=env,
                             capture_output=True, text=True).stdout
        status = collections.Counter()
        survivors = []
        for line in res.splitlines():
            if ":" not in line:
                continue
            name, st = line.rsplit(":", 1)
            st = st.strip()
            status[st] += 1
            if st == "survived":
                survivors.append(name.strip())
        total = sum(status.values())
        killed = status.get("killed", 0) + status.get("timeout", 0)
        print(f"mutmut on {args.module} with {' '.join(args.tests)}")
        print(", ".join(f"{k}: {v}" for k, v in sorted(status.items())))
        if total:
            print(f"score: {killed} of {total} killed ({100 * killed / total:.0f} %)")
        for s in survivors:
            print("survived", s)
            if args.show:
                print(subprocess.run(mutmut + ["show", s], cwd=work, env=env,
                                     capture_output=True, text=True).stdout)
        return 0
    finally:
        if args.keep:
            print(f"scratch copy kept at {work}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
