"""The ``spatial-designators`` command line.

Subcommands import their layers lazily so ``--help`` and ``--version`` stay fast. Exit codes:
0 success, 2 bad input (message on stderr), 3 a designator could not be resolved.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any

from . import __version__
from .errors import DesignatorResolutionError, SpatialDesignatorError

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_UNRESOLVED = 3


def _cmd_inspect(args: argparse.Namespace) -> int:
    from .world import load_scene, scene_summary

    with load_scene(args.scene) as world:
        summary = scene_summary(world)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_summary(summary)
    return EXIT_OK


def _print_summary(summary: dict[str, Any]) -> None:
    print("surfaces:")
    for s in summary["surfaces"]:
        cx, cy = s["center"]
        sx, sy = s["size"]
        print(
            f"  {s['name']:<28} centre ({cx:+.3f}, {cy:+.3f}) m  size {sx:.3f} x {sy:.3f} m  "
            f"yaw {s['yaw']:+.3f} rad  top z {s['top_z']:.3f} m"
        )
    print("objects:")
    for o in summary["objects"]:
        x, y, z = o["position"]
        print(f"  {o['name']:<28} {o['type']:<10} ({x:+.3f}, {y:+.3f}, {z:+.3f}) m")
    robot = summary["robot"]
    if robot is not None:
        x, y, yaw = robot["base"]
        print(f"robot: {robot['type']} base ({x:+.3f}, {y:+.3f}) m yaw {yaw:+.3f} rad")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``spatial-designators`` command."""
    parser = argparse.ArgumentParser(
        prog="spatial-designators",
        description=(
            "Resolve qualitative spatial descriptions of locations (CRAM location designators) "
            "to poses in a pybullet projection world."
        ),
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    inspect = sub.add_parser(
        "inspect",
        help="load a scene file (or the built-in kitchen) and list its surfaces and objects",
    )
    inspect.add_argument(
        "scene", nargs="?", default="kitchen", help="scene JSON file, or 'kitchen' (built-in)"
    )
    inspect.add_argument("--json", action="store_true", help="print the scene as JSON")
    inspect.set_defaults(handler=_cmd_inspect)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "handler", None) is None:
        parser.print_help()
        return EXIT_OK
    try:
        return int(args.handler(args))
    except DesignatorResolutionError as e:
        print(f"spatial-designators: {e}", file=sys.stderr)
        return EXIT_UNRESOLVED
    except (SpatialDesignatorError, OSError) as e:
        print(f"spatial-designators: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
