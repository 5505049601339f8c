"""Run every proofs/*.py script: each exits non-zero when its claim fails."""
import pathlib
import subprocess
import sys

import pytest

PROOFS = sorted(p for p in (pathlib.Path(__file__).resolve().parent.parent / "proofs").glob("*.py")
                if not p.name.startswith("_"))


def test_there_are_proofs():
    assert len(PROOFS) >= 5, [p.name for p in PROOFS]


@pytest.mark.parametrize("script", PROOFS, ids=lambda p: p.name)
def test_proof_script(script):
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"{script.name} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
