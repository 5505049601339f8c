"""The progress line of the commands, on stderr (the one place of it).

A progress line is shown when stderr is a terminal or ``--progress`` is given, never with
``--quiet`` (:func:`progress_wanted`). :class:`ProgressLine` rewrites one line in place
(``\\r[pathval] 37/166 configurations (22%)``, or a text of its own, as ``pathval margin``'s
count of verifications); :class:`ProgressBar` is the tqdm bar of ``pathval simulate``
(tqdm is optional and imported only when a bar is shown). Both are callables
``progress(done, total)`` with a ``close()``.
"""

from __future__ import annotations

from typing import Callable

__all__ = ["isatty", "progress_wanted", "ProgressLine", "ProgressBar"]


def isatty(stream) -> bool:
    """``stream.isatty()``, False for a stream without one or a closed one."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def progress_wanted(args, err) -> bool:
    """Show progress: ``--progress`` or a terminal on stderr, and not ``--quiet``."""
    return (args.progress or isatty(err)) and not args.quiet


class ProgressLine:
    """A progress line on ``stream`` (stderr), rewritten in place; silent unless
    ``enabled``. By default ``[pathval] done/total unit (pct%)``, written when the
    percentage changes; with ``text``, ``[pathval] text(done, total)`` at every call.
    ``done`` is the last count reported (also when silent)."""

    def __init__(self, stream, enabled: bool, unit: str = "configurations", *,
                 text: Callable[[int, int], str] | None = None):
        self.stream = stream
        self.enabled = enabled
        self.unit = unit
        self.text = text
        self.shown = False
        self.last = -1
        self.done = 0

    def __call__(self, done: int, total: int) -> None:
        self.done = done
        if not self.enabled:
            return
        if self.text is not None:
            line = self.text(done, total)
        else:
            pct = int(100 * done / total) if total else 100
            if pct == self.last and done != total:
                return
            self.last = pct
            line = f"{done}/{total} {self.unit} ({pct}%)"
        self.stream.write(f"\r[pathval] {line}")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """End the line (a newline) if anything was shown."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False


class ProgressBar:
    """A tqdm bar of ``total`` items on ``stream`` when ``enabled`` (tqdm imported then)."""

    def __init__(self, stream, enabled: bool, total: int, unit: str):
        self.bar = None
        if enabled:
            from tqdm import tqdm  # optional dependency, only for a bar that is shown

            self.bar = tqdm(total=total, file=stream, unit=unit, leave=False)

    def __call__(self, done: int, total: int) -> None:
        if self.bar is not None:
            self.bar.n = done
            self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
