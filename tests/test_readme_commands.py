"""End-to-end: the README's two set-up commands, in a fresh virtual environment.

The first command (install, then `pathval verify` on the bundled example) is run exactly
as written, in a fresh copy of the repository. The second one installs the test extras
and runs the whole suite; running the whole suite from inside the suite would recurse,
so here its install step is run exactly and the test run is limited to one test file
(CI runs the full command through .ci/run). Set PATHVAL_SKIP_E2E=1 to skip locally.
"""

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.skipif(os.environ.get("PATHVAL_SKIP_E2E") == "1",
                                reason="PATHVAL_SKIP_E2E=1")


def readme_commands():
    text = (ROOT / "README.md").read_text()
    block = re.search(r"```sh\n(.*?)```", text, re.S).group(1)
    cmds = [line for line in block.splitlines() if line.strip()]
    assert len(cmds) == 2, cmds
    return cmds


def fresh_copy(tmp_path):
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    dst = tmp_path / "repo"
    if files.returncode != 0:  # not a git checkout: copy the tree
        shutil.copytree(ROOT, dst, ignore=shutil.ignore_patterns(".venv", ".ci-venv", "*.egg-info", "build"))
        return dst
    for name in files.stdout.splitlines():
        src = ROOT / name
        if src.is_file():
            (dst / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / name)
    return dst


def run(cmd, cwd):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("VIRTUAL_ENV", "PYTHONPATH"))}
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if ".ci-venv" not in p)
    return subprocess.run(["bash", "-c", cmd], cwd=cwd, capture_output=True, text=True,
                          timeout=900, env=env)


def test_first_command_installs_and_verifies_the_bundled_example(tmp_path):
    first, _ = readme_commands()
    repo = fresh_copy(tmp_path)
    r = run(first, repo)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert "path class: COMPLIANT" in r.stdout
    assert "Traceback" not in r.stderr


def test_second_command_installs_the_test_tools(tmp_path):
    _, second = readme_commands()
    install, _, test_cmd = second.rpartition("&&")
    assert "pytest" in test_cmd
    repo = fresh_copy(tmp_path)
    r = run(install + "&& python -m pytest -q tests/exactgeo/test_numbers_intervals.py -p no:cacheprovider", repo)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert " passed" in r.stdout
