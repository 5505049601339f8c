"""End-to-end: the README's two set-up commands, in a fresh copy of the repository.

What is run exactly as the README writes it: the first command (create ``.venv``, ``pip
install .``, ``pathval verify`` on the bundled example), then, in the same copy, the install
part of the second command (``python3 -m venv .venv && . .venv/bin/activate && pip install -e
'.[test]'``), each by bash at the copy's root, with this run's environment minus any active
virtual environment and PYTHONPATH. The two run one after the other in one copy, as a user
following the README does: the second command re-uses the ``.venv`` of the first (``venv``
keeps an existing environment's packages), so pip finds the runtime dependencies installed.

What is not: the test part of the second command runs one test file instead of the whole
suite (the suite from inside the suite would recurse), and the second command on a machine
where the first never ran is not run here: .ci/run does exactly that (a fresh virtual
environment, ``pip install -e '.[test]'``, ``python -m pytest -q``).

The commands are one background job (tests/conftest.py): they run while the other tests
do. Set PATHVAL_SKIP_E2E=1 to skip locally.
"""

import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(os.environ.get("PATHVAL_SKIP_E2E") == "1", reason="PATHVAL_SKIP_E2E=1")]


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


def run(background, cmd, cwd):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("VIRTUAL_ENV", "PYTHONPATH"))}
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if ".ci-venv" not in p)
    return background.run(["bash", "-c", cmd], cwd=cwd, timeout=900, env=env)


def limited(second):
    """The second command with its test run limited to one file."""
    install, _, _ = second.rpartition("&&")
    return install + "&& python -m pytest -q tests/exactgeo/test_numbers_intervals.py -p no:cacheprovider"


def both_commands(background):
    """The first command, then the (limited) second one, in one fresh copy."""
    first, second = readme_commands()
    with tempfile.TemporaryDirectory(prefix="pathval-readme-") as tmp:
        repo = fresh_copy(Path(tmp))
        return run(background, first, repo), run(background, limited(second), repo)


def background_job(item):
    if os.environ.get("PATHVAL_SKIP_E2E") == "1":
        return None
    return "readme commands", both_commands, 60.0


def test_first_command_installs_and_verifies_the_bundled_example(background_result):
    r, _ = background_result
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert "path class: COMPLIANT" in r.stdout
    assert "Traceback" not in r.stderr


def test_second_command_installs_the_test_tools(background_result):
    _, second = readme_commands()
    install, _, test_cmd = second.rpartition("&&")
    assert "pytest" in test_cmd
    _, r = background_result
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert " passed" in r.stdout
