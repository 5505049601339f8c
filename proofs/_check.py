"""Tiny helper for the proof scripts: record claims, exit non-zero if any failed."""
import sys

_failed = []


def claim(name: str, ok: bool) -> None:
    print(("PASS  " if ok else "FAIL  ") + name)
    if not ok:
        _failed.append(name)


def finish() -> None:
    if _failed:
        print(f"{len(_failed)} claim(s) failed")
        sys.exit(1)
    print("all claims hold")
