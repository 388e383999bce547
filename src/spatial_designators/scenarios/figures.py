"""Figures for notebooks: a top view, a costmap, poses, axes in metres and a caption.

:func:`figure` composes what the library draws already: the schematic top view of a world
(:func:`~spatial_designators.world.topview.top_view`: furniture, surfaces, objects by their
footprints, the robot), a costmap's values in opencv's INFERNO colours (transparent where zero)
with a vertical colour bar, poses as numbered arrows (position and yaw), ticks in metres along
the bottom and left edges and a caption above; opencv and numpy only. The ``_repr_png_`` of
:class:`~spatial_designators.world.World`, :class:`~spatial_designators.reasoner.Resolution`,
:class:`~spatial_designators.arrangements.Arrangement` and
:class:`~spatial_designators.costmaps.LocationCostmap` (Jupyter) use it.

Layout (+x right, +y up: the REP-103 world frame seen from above): the plot area shows the
rectangle ``bounds = (xmin, ymin, xmax, ymax)`` (m) at ``scale`` pixels per metre, so it is
``round((xmax - xmin) * scale)`` pixels wide and ``round((ymax - ymin) * scale)`` high. The
world point ``(x, y)`` is at image column ``MARGIN_LEFT_PX + (x - xmin) * scale`` and row
``caption_px + MARGIN_TOP_PX + (ymax - y) * scale``, where ``caption_px`` is the height of the
caption band (0 without a caption). Below the plot area are :data:`MARGIN_BOTTOM_PX` for the x
axis; right of it :data:`MARGIN_RIGHT_PX`, or :data:`COLOUR_BAR_PX` holding the colour bar
when a costmap is shown. Under everything, when the plot shows objects or the robot, is a legend
(:func:`legend_band`): a swatch and the name of each kind of object shown, in the colours and
shapes of :data:`~spatial_designators.world.topview.STYLES`, in rows of :data:`LEGEND_ROW_PX`.
Objects are drawn over the costmap in their own colours.
"""

from __future__ import annotations

import contextlib
import logging
import math
import weakref
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, TypeAlias

import numpy as np

from ..costmaps import Grid
from ..errors import InvalidInputError
from ..pose import Pose
from ..world.topview import ObjectStyle, draw_objects, draw_swatch, top_view
from .pictures import Bounds, surface_bounds

_log = logging.getLogger(__name__)

if TYPE_CHECKING:
    from ..costmaps import LocationCostmap
    from ..world import World

#: A pose to mark: a :class:`~spatial_designators.pose.Pose` or ``(x, y, yaw)`` (m, m, rad).
PoseLike: TypeAlias = "Pose | tuple[float, float, float]"

#: Pixels left of the plot area (y tick labels).
MARGIN_LEFT_PX = 56
#: Pixels above the plot area (below the caption band).
MARGIN_TOP_PX = 20
#: Pixels below the plot area (x tick labels and the axis name).
MARGIN_BOTTOM_PX = 40
#: Pixels right of the plot area without a costmap.
MARGIN_RIGHT_PX = 16
#: Pixels right of the plot area with a costmap: a gap, the colour bar and its labels.
COLOUR_BAR_PX = 92
#: The colour of the pose markers (BGR cyan: in neither the top view nor INFERNO).
POSE_COLOUR = (255, 255, 0)
#: The automatic scale aims the plot area's longer side at this many pixels.
AUTO_SIDE_PX = 640
#: The most pixels along a side of the plot area.
MAX_SIDE_PX = 4000

#: Pixels of each row of the legend below the x axis.
LEGEND_ROW_PX = 22

_LEGEND_SWATCH_PX = 26
_LEGEND_GAP_PX = 16
_BAR_GAP_PX = 12
_BAR_WIDTH_PX = 14
_MIN_SHORT_SIDE_PX = 240  # the automatic scale keeps the shorter side at least this long
_ARROW_PX = 22
_FLOOR = (235, 235, 235)  # the plot area without a world (as the top view's floor)
_WHITE = (255, 255, 255)
_INK = (40, 40, 40)
_BLACK = (0, 0, 0)
_FONT_SCALE = 0.4
_CAPTION_SCALE = 0.45
_CAPTION_LINE_PX = 18
_CAPTION_MAX_LINES = 12
_POINT_MARGIN_M = 0.1  # the default bounds hold every pose at least this far inside
_COSTMAP_MARGIN = 0.1  # of the window's longer side, around a costmap's window


def figure(
    world: World | None,
    *,
    bounds: Bounds | None = None,
    costmap: LocationCostmap | None = None,
    poses: Sequence[PoseLike] = (),
    labels: Sequence[str] | None = None,
    caption: str | None = None,
    scale_px_per_m: float | None = None,
) -> np.ndarray:
    """Draw a figure of a region of the world: an ``(H, W, 3)`` uint8 BGR image, +y up.

    The world is not changed (it is only read, holding its lock).

    Args:
        world: The scene drawn underneath (its top view), or None for a blank floor.
        bounds: The world rectangle ``(xmin, ymin, xmax, ymax)`` shown, m. Default: the
            union of the surfaces under the poses (plus 0.15 m); without one, the costmap's
            window plus a tenth of its longer side; without a costmap, every surface, object
            and the robot of the world. The default holds every pose.
        costmap: A costmap whose values are drawn over the top view (its matrix is computed
            if needed), with a colour bar from 0 to its largest value.
        poses: Poses to mark with an arrow along their yaw.
        labels: One label per pose (default: 1, 2, ...).
        caption: Text above the figure (wrapped to its width), e.g. the designator.
        scale_px_per_m: Pixels per metre (> 0). Default: the longer side of the plot area
            about :data:`AUTO_SIDE_PX` pixels (the shorter at least 240 where that fits).

    Raises:
        InvalidInputError: bad bounds, scale, poses or labels; a plot area over
            :data:`MAX_SIDE_PX`; or nothing to draw (no bounds, costmap, pose, nor anything
            in the world).
        WorldClosedError: the world is closed.
        CostmapError: the costmap's matrix cannot be computed.
    """
    points = [_as_point(p) for p in poses]
    names = [str(i + 1) for i in range(len(points))] if labels is None else list(labels)
    if len(names) != len(points):
        raise InvalidInputError(f"{len(names)} labels for {len(points)} poses")
    lock = contextlib.nullcontext() if world is None else world.lock
    with lock:
        if bounds is not None:
            box = _check_bounds(bounds)
        else:
            box = _default_bounds(world, costmap, points)
        scale = _scale(box, scale_px_per_m)
        xmin, ymin, xmax, ymax = box
        width, height = round((xmax - xmin) * scale), round((ymax - ymin) * scale)
        if max(width, height) > MAX_SIDE_PX:
            raise InvalidInputError(
                f"a figure of {width} x {height} px exceeds {MAX_SIDE_PX} px a side: "
                "give smaller bounds or a smaller scale"
            )
        width, height = max(1, width), max(1, height)
        grid = Grid((xmin, ymax - height / scale), 1.0 / scale, (height, width))
        if world is None:
            plot = np.empty((height, width, 3), dtype=np.uint8)
            plot[:] = _FLOOR
        else:
            plot = top_view(world, grid, objects=False)
        peak = 0.0
        if costmap is not None:
            peak = float(costmap.max_value)
            _overlay(plot, _sample(costmap, box, width, height, scale), peak)
        styles: list[ObjectStyle] = []
        if world is not None:  # over the costmap, in their own colours
            styles = draw_objects(plot, world, grid)
            _label_objects(plot, world, box, scale)
    _mark_poses(plot, points, names, box, scale)
    right = COLOUR_BAR_PX if costmap is not None else MARGIN_RIGHT_PX
    canvas = np.empty(
        (MARGIN_TOP_PX + height + MARGIN_BOTTOM_PX, MARGIN_LEFT_PX + width + right, 3),
        dtype=np.uint8,
    )
    canvas[:] = _WHITE
    canvas[MARGIN_TOP_PX : MARGIN_TOP_PX + height, MARGIN_LEFT_PX : MARGIN_LEFT_PX + width] = plot
    _axes(canvas, box, scale, width, height)
    if costmap is not None:
        _colour_bar(canvas, MARGIN_LEFT_PX + width + _BAR_GAP_PX, height, peak)
    if styles:
        canvas = np.vstack([canvas, legend_band(canvas.shape[1], styles)])
    if caption:
        canvas = np.vstack([_caption_band(canvas.shape[1], caption), canvas])
    return canvas


def legend_band(width: int, styles: Sequence[ObjectStyle]) -> np.ndarray:
    """A white band ``width`` pixels wide naming each style beside its swatch.

    The entries run left to right from :data:`MARGIN_LEFT_PX`, wrapping to more rows of
    :data:`LEGEND_ROW_PX` pixels; the band is ``LEGEND_ROW_PX`` times the rows high.
    """
    placed: list[tuple[int, int, ObjectStyle]] = []  # (row, left, style)
    row, left = 0, MARGIN_LEFT_PX
    for style in styles:
        w = _LEGEND_SWATCH_PX + 6 + _text_size(style.label)[0]
        if left > MARGIN_LEFT_PX and left + w > width - 4:
            row, left = row + 1, MARGIN_LEFT_PX
        placed.append((row, left, style))
        left += w + _LEGEND_GAP_PX
    band = np.empty((LEGEND_ROW_PX * (row + 1), width, 3), dtype=np.uint8)
    band[:] = _WHITE
    for r, u, style in placed:
        v = r * LEGEND_ROW_PX + LEGEND_ROW_PX // 2
        draw_swatch(band, style, (u + _LEGEND_SWATCH_PX // 2, v), _LEGEND_SWATCH_PX)
        _, h = _text_size(style.label)
        _text(band, style.label, (u + _LEGEND_SWATCH_PX + 6, v + h // 2))
    return band


def png_bytes(image: np.ndarray) -> bytes:
    """The PNG file contents of an ``(H, W, 3)`` uint8 BGR image.

    Raises:
        InvalidInputError: not such an image, or opencv cannot encode it.
    """
    from ..outputs import encode_image

    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8 or image.size == 0:
        raise InvalidInputError(
            f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}"
        )
    return encode_image(image, ".png")


def display_png(
    world: World | weakref.ref[World] | None, draw: Callable[[World | None], np.ndarray]
) -> bytes | None:
    """``draw``'s figure as PNG bytes for a ``_repr_png_``; None when it cannot be drawn.

    ``world`` (or a weak reference to it) is held locked while ``draw(world)`` runs; None
    when it is gone or closed. A display hook never raises: any error gives None (logged at
    DEBUG on this module's logger).
    """
    if isinstance(world, weakref.ref):
        world = world()
        if world is None:
            return None
    if world is not None and world.closed:
        return None
    try:
        with contextlib.nullcontext() if world is None else world.lock:
            return png_bytes(draw(world))
    except Exception:  # a display hook never raises
        _log.debug("no figure", exc_info=True)
        return None


# --- bounds and scale ----------------------------------------------------------------------------


def _as_point(pose: PoseLike) -> tuple[float, float, float | None, float]:
    """``(x, y, z or None, yaw)`` of a pose, checked finite."""
    if isinstance(pose, Pose):
        x, y, z, yaw = pose.x, pose.y, pose.z, pose.yaw
        values: tuple[float, float, float | None, float] = (x, y, z, yaw)
    else:
        try:
            x, y, yaw = (float(v) for v in pose)
        except (TypeError, ValueError) as e:
            raise InvalidInputError(f"a pose is a Pose or (x, y, yaw), got {pose!r}") from e
        values = (x, y, None, yaw)
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise InvalidInputError(f"a pose must be finite, got {pose!r}")
    return values


def _check_bounds(bounds: Bounds) -> Bounds:
    try:
        xmin, ymin, xmax, ymax = (float(v) for v in bounds)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"bounds are (xmin, ymin, xmax, ymax), got {bounds!r}") from e
    finite = all(math.isfinite(v) for v in (xmin, ymin, xmax, ymax))
    if not finite or xmin >= xmax or ymin >= ymax:
        raise InvalidInputError(
            f"bounds must be finite with xmin < xmax and ymin < ymax, got {bounds!r}"
        )
    return (xmin, ymin, xmax, ymax)


def _union(boxes: Iterable[Bounds]) -> Bounds | None:
    out: Bounds | None = None
    for b in boxes:
        if out is None:
            out = b
        else:
            out = (min(out[0], b[0]), min(out[1], b[1]), max(out[2], b[2]), max(out[3], b[3]))
    return out


def costmap_bounds(costmap: LocationCostmap) -> Bounds:
    """The rectangle around a costmap's window plus a tenth of its longer side (m)."""
    window = costmap.window if costmap.window.size else costmap.grid
    xmin, ymin, xmax, ymax = window.extent
    res = window.resolution_m
    margin = max(_COSTMAP_MARGIN * max(xmax - xmin, ymax - ymin), 2.0 * res)
    return (xmin - margin, ymin - margin, xmax + margin, ymax + margin)


def world_bounds(world: World) -> Bounds | None:
    """The rectangle around every surface (plus 0.15 m), object and the robot; None if empty."""
    boxes = [surface_bounds(s) for s in world.surfaces.values()]
    for name in world.object_names:
        corners = world.object(name).box_in_world.corners()
        lo, hi = corners[:, :2].min(axis=0) - 0.05, corners[:, :2].max(axis=0) + 0.05
        boxes.append((float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])))
    if world.robot is not None:
        x, y, _ = world.robot_base
        boxes.append((x - 0.5, y - 0.5, x + 0.5, y + 0.5))
    return _union(boxes)


def _default_bounds(
    world: World | None,
    costmap: LocationCostmap | None,
    points: Sequence[tuple[float, float, float | None, float]],
) -> Bounds:
    boxes: list[Bounds] = []
    if world is not None:
        for x, y, z, _ in points:
            surface = world.surface_below(x, y, math.inf if z is None else z + 0.02)
            if surface is not None:
                boxes.append(surface_bounds(surface))
    if not boxes and costmap is not None:
        boxes.append(costmap_bounds(costmap))
    if not boxes and world is not None:
        whole = world_bounds(world)
        if whole is not None:
            boxes.append(whole)
    m = _POINT_MARGIN_M
    boxes.extend((x - m, y - m, x + m, y + m) for x, y, _, _ in points)
    out = _union(boxes)
    if out is None:
        raise InvalidInputError("nothing to draw: no bounds, costmap, pose or world contents")
    return out


def _scale(bounds: Bounds, scale_px_per_m: float | None) -> float:
    width_m, height_m = bounds[2] - bounds[0], bounds[3] - bounds[1]
    if scale_px_per_m is not None:
        scale = float(scale_px_per_m)
        if not (math.isfinite(scale) and scale > 0.0):
            raise InvalidInputError(f"scale_px_per_m must be positive, got {scale_px_per_m!r}")
        return scale
    longer, shorter = max(width_m, height_m), min(width_m, height_m)
    scale = AUTO_SIDE_PX / longer
    if shorter * scale < _MIN_SHORT_SIDE_PX:  # a long, narrow region: not too thin either
        scale = min(_MIN_SHORT_SIDE_PX / shorter, 2.5 * AUTO_SIDE_PX / longer)
    return scale


# --- drawing ------------------------------------------------------------------------------------


def _sample(
    costmap: LocationCostmap, bounds: Bounds, width: int, height: int, scale: float
) -> np.ndarray:
    """The costmap's values at the centres of the plot's pixels (row 0 at the top)."""
    m = costmap.window_matrix
    wr, wc = costmap.window_offset
    ox, oy = costmap.grid.origin_xy_m
    res = costmap.grid.resolution_m
    out = np.zeros((height, width), dtype=np.float32)
    if m.size == 0:
        return out
    xs = bounds[0] + (np.arange(width) + 0.5) / scale
    ys = bounds[3] - (np.arange(height) + 0.5) / scale
    cols = np.floor((xs - ox) / res).astype(np.int64) - wc
    rows = np.floor((ys - oy) / res).astype(np.int64) - wr
    in_c = (cols >= 0) & (cols < m.shape[1])
    in_r = (rows >= 0) & (rows < m.shape[0])
    if in_c.any() and in_r.any():
        ri, ci = np.flatnonzero(in_r), np.flatnonzero(in_c)
        out[np.ix_(ri, ci)] = m[np.ix_(rows[ri], cols[ci])]
    return out


def _overlay(plot: np.ndarray, values: np.ndarray, peak: float) -> None:
    """Blend INFERNO colours of ``values / peak`` into ``plot`` where the values are > 0."""
    import cv2

    scale = 255.0 / peak if peak > 0.0 else 0.0
    level = cv2.convertScaleAbs(values, alpha=scale)  # rounded, saturated to 0..255
    heat = cv2.applyColorMap(level, cv2.COLORMAP_INFERNO)
    blend = cv2.addWeighted(plot, 0.35, heat, 0.65, 0.0)
    out = cv2.copyTo(blend, (values > 0.0).astype(np.uint8), plot)  # where non-zero
    if out is not plot:  # opencv wrote into a new array
        plot[:] = out


def _to_plot(x: float, y: float, bounds: Bounds, scale: float) -> tuple[int, int]:
    return round((x - bounds[0]) * scale), round((bounds[3] - y) * scale)


def _text(
    image: np.ndarray,
    text: str,
    org: tuple[int, int],
    *,
    size: float = _FONT_SCALE,
    colour: tuple[int, int, int] = _INK,
    halo: bool = False,
) -> None:
    """Write ``text`` with its baseline's left end at ``org`` (pixels).

    ``halo``: on a light box (white at 75 %, 2 px round the text) so it reads over any colour.
    A box, not a thick white outline: an outline's strokes stick out beyond the letters and
    read as a stray character after the last one.
    """
    import cv2

    if halo:
        (w, h), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, size, 1)
        x0, y0 = max(org[0] - 2, 0), max(org[1] - h - 2, 0)
        x1 = min(org[0] + w + 2, image.shape[1])
        y1 = min(org[1] + base + 1, image.shape[0])
        if x1 > x0 and y1 > y0:
            patch = image[y0:y1, x0:x1]
            light = np.full_like(patch, 255)
            image[y0:y1, x0:x1] = cv2.addWeighted(patch, 0.25, light, 0.75, 0.0)
    cv2.putText(image, text, org, cv2.FONT_HERSHEY_SIMPLEX, size, colour, 1, cv2.LINE_AA)


def _text_size(text: str, size: float = _FONT_SCALE) -> tuple[int, int]:
    import cv2

    (w, h), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, size, 1)
    return int(w), int(h)


def _label_objects(plot: np.ndarray, world: World, bounds: Bounds, scale: float) -> None:
    """Write each object's name beside its footprint (objects whose centre is shown)."""
    for name in world.object_names:
        box = world.object(name).box_in_world
        x, y = float(box.center.position[0]), float(box.center.position[1])
        if not (bounds[0] <= x <= bounds[2] and bounds[1] <= y <= bounds[3]):
            continue
        u, v = _to_plot(x, y, bounds, scale)
        r = round(max(box.half_extents_m[:2]) * scale)
        _text(plot, name, (u + r + 3, v + 4), size=0.35, halo=True)


def _mark_poses(
    plot: np.ndarray,
    points: Sequence[tuple[float, float, float | None, float]],
    labels: Sequence[str],
    bounds: Bounds,
    scale: float,
) -> None:
    """An arrow along each pose's yaw, a dot at its position, its label behind the arrow."""
    import cv2

    for x, y, _, yaw in points:
        c = _to_plot(x, y, bounds, scale)
        tip = (round(c[0] + _ARROW_PX * math.cos(yaw)), round(c[1] - _ARROW_PX * math.sin(yaw)))
        cv2.arrowedLine(plot, c, tip, _BLACK, 4, cv2.LINE_AA, 0, 0.4)
        cv2.arrowedLine(plot, c, tip, POSE_COLOUR, 2, cv2.LINE_AA, 0, 0.4)
        cv2.circle(plot, c, 6, _BLACK, -1, cv2.LINE_AA)
        cv2.circle(plot, c, 5, POSE_COLOUR, -1, cv2.LINE_AA)
    # poses on one pixel (a yaw tried at +-10 degrees: one position) share one label "1,2,3"
    groups: dict[tuple[int, int], tuple[float, list[str]]] = {}
    for (x, y, _, yaw), label in zip(points, labels, strict=True):
        groups.setdefault(_to_plot(x, y, bounds, scale), (yaw, []))[1].append(label)
    for c, (yaw, names) in groups.items():
        label = ",".join(names)
        w, h = _text_size(label)
        cos, sin = math.cos(yaw), math.sin(yaw)
        # centred behind the arrow, clear of the dot (radius 6): half the text's extent along
        # the arrow plus 9 px from the position
        d = 9.0 + abs(cos) * w / 2 + abs(sin) * h / 2
        u, v = c[0] - d * cos, c[1] + d * sin
        _text(plot, label, (round(u - w / 2), round(v + h / 2)), colour=_BLACK, halo=True)


def _ticks(lo: float, hi: float, scale: float, min_px: float) -> tuple[float, list[float]]:
    """A step of 1, 2 or 5 times a power of ten giving at most 10 ticks ``min_px`` apart."""
    for exponent in range(-3, 6):
        for mantissa in (1, 2, 5):
            step = mantissa * 10.0**exponent
            if step * scale < min_px:
                continue
            first, last = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
            if last - first + 1 <= 10:
                return step, [k * step + 0.0 for k in range(first, last + 1)]
    return hi - lo, [lo]


def _axes(canvas: np.ndarray, bounds: Bounds, scale: float, width: int, height: int) -> None:
    """The plot area's frame, ticks with labels in metres along the bottom and left edges."""
    import cv2

    left, top = MARGIN_LEFT_PX, MARGIN_TOP_PX
    bottom, right = top + height, left + width
    cv2.rectangle(canvas, (left - 1, top - 1), (right, bottom), _INK, 1)
    xmin, ymin, xmax, ymax = bounds
    step, ticks = _ticks(xmin, xmax, scale, 44.0)
    digits = max(0, -math.floor(math.log10(step) + 1e-9))
    for t in ticks:
        u = left + round((t - xmin) * scale)
        cv2.line(canvas, (u, bottom), (u, bottom + 4), _INK, 1)
        text = f"{t:.{digits}f}"
        w, h = _text_size(text)
        _text(canvas, text, (u - w // 2, bottom + 8 + h))
    w, _ = _text_size("x [m]")
    _text(canvas, "x [m]", (left + (width - w) // 2, bottom + MARGIN_BOTTOM_PX - 6))
    step, ticks = _ticks(ymin, ymax, scale, 20.0)
    digits = max(0, -math.floor(math.log10(step) + 1e-9))
    for t in ticks:
        v = top + round((ymax - t) * scale)
        cv2.line(canvas, (left - 5, v), (left - 1, v), _INK, 1)
        text = f"{t:.{digits}f}"
        w, h = _text_size(text)
        _text(canvas, text, (left - 8 - w, v + h // 2))
    _text(canvas, "y [m]", (4, top - 7))


def _colour_bar(canvas: np.ndarray, left: int, height: int, peak: float) -> None:
    """INFERNO from 0 (bottom) to ``peak`` (top) beside the plot area, labelled."""
    import cv2

    top = MARGIN_TOP_PX
    ramp = np.linspace(255.0, 0.0, height) if height > 1 else np.array([255.0])
    level = np.round(ramp).astype(np.uint8).reshape(height, 1)
    bar = cv2.applyColorMap(level, cv2.COLORMAP_INFERNO)
    canvas[top : top + height, left : left + _BAR_WIDTH_PX] = bar  # broadcast along x
    cv2.rectangle(canvas, (left - 1, top - 1), (left + _BAR_WIDTH_PX, top + height), _INK, 1)
    x = left + _BAR_WIDTH_PX + 4
    _, h = _text_size("0")
    _text(canvas, f"{peak:.2g}", (x, top + h))
    _text(canvas, "0", (x, top + height))
    _text(canvas, "value", (left - 4, top - 7))


def _wrap(text: str, width_px: int, size: float) -> list[str]:
    """Greedy line breaking at spaces to ``width_px``; longer words are cut."""
    lines: list[str] = []
    line = ""
    for word in text.split():
        candidate = f"{line} {word}" if line else word
        if _text_size(candidate, size)[0] <= width_px:
            line = candidate
            continue
        if line:
            lines.append(line)
        line = word
        while len(line) > 1 and _text_size(line, size)[0] > width_px:
            cut = len(line) - 1
            while cut > 1 and _text_size(line[:cut], size)[0] > width_px:
                cut -= 1
            lines.append(line[:cut])
            line = line[cut:]
    if line:
        lines.append(line)
    if len(lines) > _CAPTION_MAX_LINES:
        lines = [*lines[: _CAPTION_MAX_LINES - 1], "..."]
    return lines


def _caption_band(width: int, text: str) -> np.ndarray:
    """White band of ``width`` pixels with ``text`` wrapped to it."""
    lines = _wrap(text, width - 8, _CAPTION_SCALE)
    band = np.empty((8 + _CAPTION_LINE_PX * len(lines), width, 3), dtype=np.uint8)
    band[:] = _WHITE
    for i, line in enumerate(lines):
        _text(band, line, (4, 17 + _CAPTION_LINE_PX * i), size=_CAPTION_SCALE, colour=_BLACK)
    return band
