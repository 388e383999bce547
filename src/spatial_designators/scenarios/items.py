"""The options and the objects of a table-setting run: what is laid, by which designator.

:class:`TableSettingConfig` holds the options; :func:`set_items` gives the objects of N place
settings (plate, cup or mug, fork, knife) with the thesis's put-down designators,
:func:`cutlery_items` the forks-and-knives variant (thesis Figure 11.1).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InvalidInputError
from ..typing import CupType
from ..typing import SamplerPolicy as SamplerChoice

TABLE = "kitchen_island_surface"
COUNTER = "sink_area_surface"


@dataclass(frozen=True)
class TableSettingConfig:
    """Options of a table-setting run.

    Attributes:
        sets: Place settings to lay (1 to 8): each a plate, a cup (or mug), a fork, a knife.
        seed: Seed of every random choice.
        sampler: ``auto`` (the library's rule), ``random`` or ``priority`` for every designator.
        clutter: Non-tableware objects (cereal boxes, bottles) put on the table first.
        table: The surface to set.
        counter: The surface the tableware starts on.
        cup_type: ``"cup"`` or ``"mug"``.
        stop_on_failure: Stop at the first failed placement instead of going on.
        stability_duration_s: Simulated time of each stability check, s.
    """

    sets: int = 4
    seed: int = 0
    sampler: SamplerChoice = "auto"
    clutter: int = 0
    table: str = TABLE
    counter: str = COUNTER
    cup_type: CupType = "cup"
    stop_on_failure: bool = False
    stability_duration_s: float = 0.1

    def __post_init__(self) -> None:
        if isinstance(self.sets, bool) or not isinstance(self.sets, int) or not 1 <= self.sets <= 8:
            raise InvalidInputError(f"sets must be a whole number from 1 to 8, got {self.sets!r}")
        if (
            isinstance(self.clutter, bool)
            or not isinstance(self.clutter, int)
            or not 0 <= self.clutter <= 50
        ):
            raise InvalidInputError(
                f"clutter must be a whole number from 0 to 50, got {self.clutter!r}"
            )
        if self.sampler not in ("auto", "random", "priority"):
            raise InvalidInputError(
                f"sampler must be auto, random or priority, got {self.sampler!r}"
            )
        if self.cup_type not in ("cup", "mug"):
            raise InvalidInputError(f"cup_type must be cup or mug, got {self.cup_type!r}")


@dataclass
class TableItem:
    """One object to lay: its name, type, put-down designator and the plate it goes with."""

    name: str
    type: str
    designator: str
    plate: str | None = None


def put_down_designator(item_type: str, name: str, k: int, sets: int, table: str) -> str:
    """The thesis's put-down designator of object ``name`` of set ``k``."""
    plate = f"plate-{k}"
    if item_type == "plate":
        return f"((on {table}) (context table-setting) (object-count {sets}) (for {name}))"
    if item_type in ("cup", "mug"):
        return f"((right-of {plate}) (behind {plate}) (near {plate}) (for {name}) (on {table}))"
    if item_type == "fork":
        return f"((left-of {plate}) (near {plate}) (for {name}) (on {table}))"
    if item_type == "knife":
        return f"((right-of {plate}) (near {plate}) (for {name}) (on {table}))"
    raise InvalidInputError(f"no put-down designator for type '{item_type}'")


def cutlery_items(config: TableSettingConfig, forks: int = 3, knives: int = 3) -> list[TableItem]:
    """One plate with several forks and knives around it (thesis Figure 11.1)."""
    items = [
        TableItem("plate-1", "plate", put_down_designator("plate", "plate-1", 1, 1, config.table))
    ]
    for kind, count in (("fork", forks), ("knife", knives)):
        for i in range(1, count + 1):
            name = f"{kind}-{i}"
            items.append(
                TableItem(
                    name, kind, put_down_designator(kind, name, 1, 1, config.table), "plate-1"
                )
            )
    return items


def set_items(config: TableSettingConfig) -> list[TableItem]:
    """The objects of ``config.sets`` place settings, in the order they are laid."""
    items = []
    for k in range(1, config.sets + 1):
        for item_type in ("plate", config.cup_type, "fork", "knife"):
            name = f"{item_type}-{k}"
            d = put_down_designator(item_type, name, k, config.sets, config.table)
            items.append(
                TableItem(name, item_type, d, None if item_type == "plate" else f"plate-{k}")
            )
    return items
