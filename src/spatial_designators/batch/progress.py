"""The batch command's progress bar on stderr: ``batch: 37/240 jobs, 2 failed, 12.3 s``.

On a terminal one line is rewritten in place (carriage return), at most every
:data:`TTY_INTERVAL_S`; otherwise (a log file, CI) a new line is printed at most every
:data:`LOG_INTERVAL_S`, and at the end. Counts include the results found in RESULTS when
resuming. Not shareable between threads: the command's loop owns it.
"""

from __future__ import annotations

import time
from typing import TextIO

#: Seconds between two redraws on a terminal.
TTY_INTERVAL_S = 0.1
#: Seconds between two lines when stderr is not a terminal.
LOG_INTERVAL_S = 5.0


class Progress:
    """A progress line for ``total`` jobs of which ``done`` (``failed`` of them) are done.

    Args:
        stream: Where to write (stderr).
        total: The jobs of the batch.
        done: Jobs already done (their results were in RESULTS).
        failed: Of those, the failed ones.
    """

    def __init__(self, stream: TextIO, total: int, done: int = 0, failed: int = 0) -> None:
        self.stream = stream
        self.total = total
        self.done = done
        self.failed = failed
        self._resumed = done
        self._start = time.monotonic()
        self._shown = -float("inf")
        try:
            self._tty = stream.isatty()
        except (AttributeError, ValueError):
            self._tty = False
        self._width = 0

    def text(self) -> str:
        """The progress line: jobs done of total, failures, elapsed s, an estimate of the rest."""
        elapsed = time.monotonic() - self._start
        text = f"batch: {self.done}/{self.total} jobs, {self.failed} failed, {elapsed:.1f} s"
        ran = self.done - self._resumed
        left = self.total - self.done
        if ran > 0 and left > 0:
            text += f", ~{elapsed / ran * left:.0f} s left"
        return text

    def update(self, failed: bool) -> None:
        """Count one finished job; redraw when it is time."""
        self.done += 1
        self.failed += bool(failed)
        now = time.monotonic()
        if now - self._shown >= (TTY_INTERVAL_S if self._tty else LOG_INTERVAL_S):
            self._show()
            self._shown = now

    def _show(self) -> None:
        text = self.text()
        if self._tty:
            pad = " " * max(0, self._width - len(text))
            self.stream.write(f"\r{text}{pad}")
            self._width = len(text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def finish(self, note: str = "") -> None:
        """Show the final line (with ``note`` appended) and end it."""
        text = self.text() + (f"; {note}" if note else "")
        if self._tty:
            pad = " " * max(0, self._width - len(text))
            self.stream.write(f"\r{text}{pad}\n")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
