"""Collision queries: which bodies a part of the world touches or penetrates.

A query takes the part's world AABB grown by ``touch_distance_m``, asks pybullet's broadphase
which (body, link) pairs overlap it (``getOverlappingObjects``) and runs the narrow phase
(``getClosestPoints``) only on those. Each (other body, other link) gives one :class:`Contact`
with the smallest signed distance ``distance_m`` between the two collision shapes (negative:
penetration depth; pybullet's mesh shapes are convex hulls).

Semantics, with ``t = penetration_tolerance_m`` (default 1 mm) and ``d = touch_distance_m``
(default 1 mm):

- **penetrating**: ``distance_m < -t``: the shapes overlap by more than the tolerance.
- **touching**: ``-t <= distance_m <= d``: in contact, resting on it, or nearly so.

An object resting on a counter is therefore *touching* the counter and not *penetrating* it;
placed 5 mm into it, it penetrates. Contacts are grouped by what the other body is:
``"object"`` (household objects), ``"environment"`` (furniture, walls, floor) and ``"robot"``,
so a validator can ignore the support or the robot.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import pybullet

from ..typing import ContactCategory as ContactCategory

CATEGORIES: tuple[ContactCategory, ...] = ("object", "environment", "robot")

ContactPoint = tuple[Any, ...]
"""One of pybullet's ``getClosestPoints`` results (index 6: point on B, 8: distance, m)."""

DEFAULT_PENETRATION_TOLERANCE_M = 1e-3
DEFAULT_TOUCH_DISTANCE_M = 1e-3


@dataclass(frozen=True)
class BodyEntry:
    """What a pybullet body is: its category, its name, its link names (index + 1)."""

    category: ContactCategory
    name: str
    link_names: tuple[str, ...]


@dataclass(frozen=True)
class Contact:
    """The closest approach of a queried part to one link of another body.

    Attributes:
        part: The queried part: an object name, or a robot link / attached object name.
        category: What the other body is: ``"object"``, ``"environment"`` or ``"robot"``.
        body: The other body's name (object, environment or robot name).
        link: The other body's link (its base link name for a one-link object).
        distance_m: Signed distance between the shapes, m; negative = penetration depth.
        point_in_world: The closest point on the other body, world frame, m.
        penetrating: ``distance_m < -penetration_tolerance_m`` of the query.
    """

    part: str
    category: ContactCategory
    body: str
    link: str
    distance_m: float
    point_in_world: tuple[float, float, float]
    penetrating: bool

    @property
    def touching(self) -> bool:
        """In contact within the tolerances (every contact that is not penetrating)."""
        return not self.penetrating


@dataclass(frozen=True)
class ContactReport:
    """The contacts of one query, sorted by ``distance_m`` (deepest first)."""

    subject: str
    contacts: tuple[Contact, ...]
    penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M
    touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M

    def of(self, *categories: ContactCategory) -> tuple[Contact, ...]:
        """Return the contacts with bodies of the given categories (all when none given)."""
        if not categories:
            return self.contacts
        return tuple(c for c in self.contacts if c.category in categories)

    @property
    def objects(self) -> tuple[Contact, ...]:
        """Contacts with household objects."""
        return self.of("object")

    @property
    def environment(self) -> tuple[Contact, ...]:
        """Contacts with the environment (furniture, walls, floor)."""
        return self.of("environment")

    @property
    def robot(self) -> tuple[Contact, ...]:
        """Contacts with the robot."""
        return self.of("robot")

    def penetrating(self, *categories: ContactCategory) -> tuple[Contact, ...]:
        """Penetrating contacts with the given categories (all when none given)."""
        return tuple(c for c in self.of(*categories) if c.penetrating)

    def touching(self, *categories: ContactCategory) -> tuple[Contact, ...]:
        """Touching (not penetrating) contacts with the given categories (all when none)."""
        return tuple(c for c in self.of(*categories) if not c.penetrating)

    def collides(self, *categories: ContactCategory) -> bool:
        """Whether anything of the given categories (all when none given) is penetrated."""
        return any(c.penetrating for c in self.of(*categories))

    @property
    def is_free(self) -> bool:
        """No penetration at all (touching is allowed)."""
        return not self.collides()

    def names(self, *categories: ContactCategory) -> tuple[str, ...]:
        """Distinct names of the other bodies, in order of first contact."""
        return tuple(dict.fromkeys(c.body for c in self.of(*categories)))


def narrow_phase(
    client: int,
    body: int,
    link: int,
    part: str,
    bodies: Mapping[int, BodyEntry],
    skip: Iterable[int],
    penetration_tolerance_m: float,
    touch_distance_m: float,
    out: list[Contact],
) -> None:
    """Append to ``out`` the contacts of one ``link`` of ``body`` (-1: base) with other bodies.

    Bodies not in ``bodies`` (parked or unknown) and those in ``skip`` are ignored.
    """
    cid = client
    lo, hi = pybullet.getAABB(body, link, physicsClientId=cid)
    d = touch_distance_m
    hits = pybullet.getOverlappingObjects(
        (lo[0] - d, lo[1] - d, lo[2] - d), (hi[0] + d, hi[1] + d, hi[2] + d), physicsClientId=cid
    )
    if not hits:
        return
    for other, other_link in hits:
        entry = bodies.get(other)
        if entry is None or other == body or other in skip:
            continue
        points = pybullet.getClosestPoints(
            body, other, d, linkIndexA=link, linkIndexB=other_link, physicsClientId=cid
        )
        if points:
            out.append(closest_contact(part, entry, other_link, points, penetration_tolerance_m))


def parts_contacts(
    client: int,
    parts: Iterable[tuple[int, int, str]],
    bodies: Mapping[int, BodyEntry],
    skip: Iterable[int],
    penetration_tolerance_m: float,
    touch_distance_m: float,
) -> list[Contact]:
    """The contacts of several parts, each ``(body, link, part name)`` (:func:`narrow_phase`)."""
    skip = frozenset(skip)
    out: list[Contact] = []
    for body, link, part in parts:
        narrow_phase(
            client,
            body,
            link,
            part,
            bodies,
            skip,
            penetration_tolerance_m,
            touch_distance_m,
            out,
        )
    return out


def closest_contact(
    part: str,
    entry: BodyEntry,
    other_link: int,
    points: Iterable[ContactPoint],
    penetration_tolerance_m: float,
) -> Contact:
    """The :class:`Contact` of the closest of pybullet's ``getClosestPoints`` results."""
    best = min(points, key=_distance)
    distance = float(best[8])
    return Contact(
        part,
        entry.category,
        entry.name,
        entry.link_names[other_link + 1],
        distance,
        best[6],
        distance < -penetration_tolerance_m,
    )


def _distance(point: ContactPoint) -> float:
    return float(point[8])


def report(
    subject: str,
    contacts: list[Contact],
    penetration_tolerance_m: float,
    touch_distance_m: float,
) -> ContactReport:
    """Sort and freeze the contacts of one query (one contact per part and other link)."""
    if len(contacts) > 1:
        contacts.sort(key=lambda c: c.distance_m)
        seen: set[tuple[str, str, str]] = set()
        unique = []
        for c in contacts:
            key = (c.part, c.body, c.link)
            if key not in seen:
                seen.add(key)
                unique.append(c)
        contacts = unique
    return ContactReport(subject, tuple(contacts), penetration_tolerance_m, touch_distance_m)
