"""The record of a table-setting run: placements, failures, timings, JSON and a summary table.

``report.json`` (a contract that outside checks read)::

    {"success": bool, "seconds": float, "resolution_s": float, "sets": int,
     "placements": [{"object": "fork-2", "type": "fork", "designator": "((left-of ...))",
                     "position": [x, y, z], "orientation": [qx, qy, qz, qw], "yaw": float,
                     "support": "...", "base": [x, y, yaw] | null, "arm": "right" | null,
                     "candidates": int, "rejections": {...}, "ms": float,
                     "resolution_ms": float, "displacement_m": float, "stable": bool}],
     "failures": [{"object", "type", "designator", "stage", "message"}],
     "arrangements": [{"objects": ["plate-1", "cup-1", ...], "arranged": bool,
               "designators": {"plate-1": "((on ...))", ...}, "candidates": int,
               "backtracks": int, "ms": float, "failures": ["fork-1: ...", ...],
               "attempts": int}], "arrangement_s": float,
     "interrupted": bool, "files": ["costmap_01_plate-1.png", ...]}

``arrangements`` has one entry per set of several objects: whether it was solved as an arrangement
(``designators``: what each object was arranged with, e.g. the plate's shifted
``(object-count N)``), the search's candidates, backtracks and wall time, and when it was not,
why (then it was laid object by object). ``resolution_s`` is all designator resolution: the
objects' own (``placements[].resolution_ms``) and the arrangements' (``arrangement_s``). An
arranged object's ``candidates`` count its pick and 1 for the arranged put-down checked again;
the search's candidates are in its set's entry.

``success`` is true when every object of every set was placed and is stable (never for an
interrupted run). ``interrupted`` is true when the run was stopped (Ctrl-C) before its end: the
report then holds what was done until then. ``files`` lists the pictures written beside
report.json (names in its folder, in the order written; empty without an output folder).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import rounding

if TYPE_CHECKING:
    from ..reasoner import Placement
    from .items import TableSettingConfig


@dataclass(frozen=True)
class PlacementRecord:
    """One laid object.

    Attributes:
        object: Its name.
        type: Its type.
        designator: The put-down designator resolved.
        placement: The solution (pose, support, base, arm).
        candidates: Candidates generated (pick and put-down designators together; for an
            object laid at its set's arranged pose, the pick's and 1 for the arranged
            put-down checked again: the search's candidates are in its set's record).
        rejections: Per validator, candidates rejected.
        ms: Wall time of the whole placement (find, reach, pick, put down, check), ms; the
            set's arrangement search is in its :class:`SetRecord`.
        resolution_ms: Of which designator resolution, ms.
        displacement_m: How far it moved in the stability check, m.
        stable: ``displacement_m`` below 1 cm.
    """

    object: str
    type: str
    designator: str
    placement: Placement
    candidates: int
    rejections: dict[str, int]
    ms: float
    resolution_ms: float
    displacement_m: float
    stable: bool

    def to_json(self) -> dict[str, Any]:
        """The ``placements[]`` entry of report.json."""
        p = self.placement
        return {
            "object": self.object,
            "type": self.type,
            "designator": self.designator,
            "position": rounding.lengths(p.pose_in_world.position),
            "orientation": rounding.quaternion(p.pose_in_world.orientation),
            "yaw": rounding.radians(p.yaw),
            "support": p.support,
            "base": None if p.base is None else rounding.base_pose(p.base),
            "arm": p.arm,
            "candidates": self.candidates,
            "rejections": dict(self.rejections),
            "ms": rounding.ms(self.ms),
            "resolution_ms": rounding.ms(self.resolution_ms),
            "displacement_m": rounding.metres(self.displacement_m),
            "stable": self.stable,
        }


@dataclass(frozen=True)
class Failure:
    """An object that could not be laid (or set up), with the designator's diagnostics."""

    object: str
    type: str
    designator: str
    stage: str
    message: str

    def to_json(self) -> dict[str, Any]:
        """The ``failures[]`` entry of report.json."""
        return {
            "object": self.object,
            "type": self.type,
            "designator": self.designator,
            "stage": self.stage,
            "message": self.message,
        }


@dataclass(frozen=True)
class SetRecord:
    """One set's arrangement search (see :mod:`.table_setting`).

    Attributes:
        objects: The set's staged objects, in the order they are laid.
        arranged: Whether an arrangement was found (the set was then laid at its poses, as
            long as each object could be put down at its own).
        designators: Per object, the designator it was arranged with (empty when not).
        candidates: Candidates judged by the searches, all attempts together.
        backtracks: Alternatives tried after failures, all attempts together.
        ms: Wall time of all attempts, ms.
        failures: When not arranged: the last attempt's diagnosis, ``"object: message"``.
        attempts: Arrangement searches run (the designators as they are, then the plate's
            shifted layouts and the others sampled at random).
    """

    objects: tuple[str, ...]
    arranged: bool
    designators: dict[str, str]
    candidates: int
    backtracks: int
    ms: float
    failures: tuple[str, ...] = ()
    attempts: int = 1

    def to_json(self) -> dict[str, Any]:
        """The ``arrangements[]`` entry of report.json."""
        return {
            "objects": list(self.objects),
            "arranged": self.arranged,
            "designators": dict(self.designators),
            "candidates": self.candidates,
            "backtracks": self.backtracks,
            "ms": rounding.ms(self.ms),
            "failures": list(self.failures),
            "attempts": self.attempts,
        }


@dataclass
class TableSettingReport:
    """Everything a run did.

    Attributes:
        config: The options of the run.
        expected: How many objects were to be laid.
        placements: The laid objects, in order.
        failures: What could not be set up or laid, with diagnostics.
        arrangements: Each set's arrangement search, in order (``arrangements`` in
            report.json; ``sets`` there is the number of sets).
        seconds: Wall time of the whole run, s.
        interrupted: The run was stopped (KeyboardInterrupt) before its end.
        files: The pictures written beside report.json (names in its folder).
    """

    config: TableSettingConfig
    expected: int = 0
    placements: list[PlacementRecord] = field(default_factory=list)
    failures: list[Failure] = field(default_factory=list)
    arrangements: list[SetRecord] = field(default_factory=list)
    seconds: float = 0.0
    interrupted: bool = False
    files: list[str] = field(default_factory=list)

    @property
    def success(self) -> bool:
        """Every object of every set placed and stable, nothing failed."""
        return (
            not self.interrupted
            and not self.failures
            and len(self.placements) == self.expected
            and all(p.stable for p in self.placements)
        )

    @property
    def resolution_s(self) -> float:
        """Time spent resolving designators and arranging sets, s."""
        return sum(p.resolution_ms for p in self.placements) / 1000.0 + self.arrangement_s

    @property
    def arrangement_s(self) -> float:
        """Time spent arranging sets (all attempts), s."""
        return sum(s.ms for s in self.arrangements) / 1000.0

    def to_json(self) -> dict[str, Any]:
        """The content of report.json."""
        return {
            "success": self.success,
            "seconds": rounding.seconds(self.seconds),
            "resolution_s": rounding.seconds(self.resolution_s),
            "sets": self.config.sets,
            "expected": self.expected,
            "seed": self.config.seed,
            "placements": [p.to_json() for p in self.placements],
            "failures": [f.to_json() for f in self.failures],
            "arrangements": [s.to_json() for s in self.arrangements],
            "arrangement_s": rounding.seconds(self.arrangement_s),
            "interrupted": self.interrupted,
            "files": list(self.files),
        }

    def write_json(self, path: str | Path) -> Path:
        """Write report.json (atomically: the old file or the new one, never a part); return it."""
        from ..outputs import write_atomic

        return write_atomic(path, (json.dumps(self.to_json(), indent=2) + "\n").encode("utf-8"))

    def summary(self) -> str:
        """A plain-text table: object, designator, pose, candidates, milliseconds."""
        lines = [
            f"{'object':10} {'pose (x, y, z) m / yaw rad':36} {'cand':>5} {'ms':>7}  designator",
        ]
        for p in self.placements:
            x, y, z = p.placement.pose_in_world.position
            pose = f"({x:+.3f}, {y:+.3f}, {z:.3f}) {p.placement.yaw:+.2f}"
            lines.append(f"{p.object:10} {pose:36} {p.candidates:5} {p.ms:7.1f}  {p.designator}")
        for f in self.failures:
            lines.append(f"{f.object:10} FAILED ({f.stage}): {f.message}")
        state = "INTERRUPTED" if self.interrupted else "succeeded" if self.success else "FAILED"
        lines.append(
            f"table setting {state}: {len(self.placements)}/{self.expected} placed in "
            f"{self.seconds:.2f} s ({self.resolution_s:.2f} s resolving designators)"
        )
        return "\n".join(lines)
