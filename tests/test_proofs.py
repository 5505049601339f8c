"""Run every proofs/*.py script: each exits non-zero when its claim fails.

Each script runs in its own subprocess (``python proofs/<name>.py``, as documented), its
exit status checked by its own test. The subprocesses are background jobs (tests/conftest.py):
they start once the session's tests are selected and run on the cores the test process
does not use, so a full run hardly waits for them; selected alone, they run on every core.
"""
import pathlib
import sys

import pytest

PROOFS = sorted(p for p in (pathlib.Path(__file__).resolve().parent.parent / "proofs").glob("*.py")
                if not p.name.startswith("_"))

pytestmark = pytest.mark.slow


def _run(script):
    def job(background):
        return background.run([sys.executable, str(script)], timeout=300)
    return job


def background_job(item):
    """The proof subprocess of ``item`` (conftest.py starts it at collection)."""
    script = getattr(getattr(item, "callspec", None), "params", {}).get("script")
    if script is None:
        return None
    # a rough guess of each script's duration, for the longest-first order
    return ("proof", script.name), _run(script), script.stat().st_size / 1000


def test_there_are_proofs():
    assert len(PROOFS) >= 5, [p.name for p in PROOFS]


@pytest.mark.parametrize("script", PROOFS, ids=lambda p: p.name)
def test_proof_script(script, background_result):
    r = background_result
    assert r.returncode == 0, f"{script.name} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
