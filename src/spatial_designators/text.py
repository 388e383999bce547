"""Text for messages and command-line arguments: escaped names, checked whole numbers.

Light on purpose (no numpy, no pybullet): the command line and the batch package import it
before anything else loads.
"""

from __future__ import annotations

import argparse


def printable(text: object, limit: int | None = None) -> str:
    r"""``text`` with control and other non-printable characters escaped (``\x1b``, ``\n``).

    With ``limit``: longer than ``limit`` characters, it is cut and ends with ``...``.
    """
    shown = "".join(
        c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in str(text)
    )
    if limit is None or len(shown) <= limit:
        return shown
    return shown[: max(0, limit - 3)] + "..."


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value
