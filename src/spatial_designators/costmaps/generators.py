"""Height and orientation generators: the z and the orientations of a sampled cell.

* Heights (reference 3.4, HEAD semantics): the candidates of all generators are united and
  one is chosen at random; 0.0 when there is no generator or no candidate.
* Orientations (reference 3.5): the generators are folded newest-registered first, each
  seeing the previous result, so the **earliest-registered generator has the last word**;
  an empty final result becomes the identity.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from ..errors import InvalidInputError
from ..pose import IDENTITY_QUATERNION, Quaternion, quaternion_from_yaw
from ..typing import DirectionFunction, HeightGenerator, OrientationGenerator


def union_heights(generators: Iterable[HeightGenerator], x_m: float, y_m: float) -> list[float]:
    """Return the union of the generators' candidate heights (m) at ``(x_m, y_m)``.

    Order: generators in registration order, each's candidates in its order; repeated values
    are listed once.
    """
    out: list[float] = []
    seen: set[float] = set()
    for h in generators:
        for z in h(x_m, y_m):
            zf = float(z)
            if not math.isfinite(zf):
                raise InvalidInputError(f"height generator {h!r} returned a non-finite z {z!r}")
            if zf not in seen:
                seen.add(zf)
                out.append(zf)
    return out


def choose_height(candidates: Sequence[float], rng: np.random.Generator) -> float:
    """A uniformly random candidate (m), or 0.0 when there is none."""
    if not candidates:
        return 0.0
    return float(candidates[int(rng.integers(len(candidates)))])


def _quaternion(q: Sequence[float]) -> Quaternion:
    """An orientation generator's quaternion ``(x, y, z, w)`` as floats."""
    try:
        x, y, z, w = (float(v) for v in q)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(
            f"an orientation generator returned {q!r}, not a quaternion (x, y, z, w)"
        ) from e
    return (x, y, z, w)


def fold_orientations(
    generators_newest_first: Iterable[OrientationGenerator], x_m: float, y_m: float
) -> list[Quaternion]:
    """Fold the generators (newest first) into the orientations at ``(x_m, y_m)``.

    Returns:
        Quaternions ``(x, y, z, w)``; ``[identity]`` when the fold yields nothing.
    """
    previous: list[Quaternion] = []
    for o in generators_newest_first:
        previous = [_quaternion(q) for q in o(x_m, y_m, previous)]
    return previous or [IDENTITY_QUATERNION]


def yaw_offsets(samples: int = 1, step_rad: float | None = None) -> list[float]:
    """Return the yaw offsets ``[0, +s, -s, +2s, -2s, ...]`` (radians) of reference 3.5.

    The positive offsets are ``k * s`` for ``k = 1 .. ceil(samples / 2) - 1``, so the counts are
    samples 1 -> 1, 2 -> 1, 3 -> 3, 4 -> 3, 5 -> 5 (always odd). Without ``step_rad`` or with
    ``samples <= 1`` the only offset is 0. Computed with integer multiples (no accumulated
    round-off, unlike the original).
    """
    if isinstance(samples, bool) or int(samples) != samples or samples < 1:
        raise InvalidInputError(f"samples must be an integer >= 1, got {samples!r}")
    if step_rad is None or samples <= 1:
        return [0.0]
    s = float(step_rad)
    if not math.isfinite(s):
        raise InvalidInputError(f"step_rad must be finite, got {step_rad!r}")
    out = [0.0]
    for k in range(1, math.ceil(int(samples) / 2)):
        out += [k * s, -k * s]
    return out


def make_orientation_generator(
    direction_fn: DirectionFunction, samples: int = 1, step_rad: float | None = None
) -> OrientationGenerator:
    """An orientation generator facing ``direction_fn(x, y)`` with yaw offsets.

    The generator returns ``previous`` unchanged when it is non-empty; otherwise the
    orientations of yaw ``direction_fn(x, y) + offset`` for each offset of
    :func:`yaw_offsets`.
    """
    offsets = yaw_offsets(samples, step_rad)

    def generate(x_m: float, y_m: float, previous: list[Quaternion]) -> list[Quaternion]:
        if previous:
            return previous
        yaw0 = float(direction_fn(x_m, y_m))
        return [quaternion_from_yaw(yaw0 + d) for d in offsets]

    return generate


def angle_to_point(point_xy_m: Sequence[float]) -> DirectionFunction:
    """The direction function ``atan2(P.y - y, P.x - x)``: face the point ``P`` (m)."""
    px, py = float(point_xy_m[0]), float(point_xy_m[1])
    if not (math.isfinite(px) and math.isfinite(py)):
        raise InvalidInputError(f"point_xy_m must be finite, got {point_xy_m!r}")
    return lambda x_m, y_m: math.atan2(py - y_m, px - x_m)


def angle_to_point_generator(
    point_xy_m: Sequence[float], samples: int = 1, step_rad: float | None = None
) -> OrientationGenerator:
    """An orientation generator facing the point ``point_xy_m`` (m), with yaw offsets."""
    return make_orientation_generator(angle_to_point(point_xy_m), samples, step_rad)


def constant_height_generator(z_m: float) -> HeightGenerator:
    """The height generator ``h(x, y) = [z_m]``."""
    z = float(z_m)
    if not math.isfinite(z):
        raise InvalidInputError(f"z_m must be finite, got {z_m!r}")
    return lambda x_m, y_m: [z]
