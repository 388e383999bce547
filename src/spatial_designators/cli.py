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


def _load_scene(scene: str):
    """A scene file, or the built-in kitchen for the word ``kitchen`` (when no such file)."""
    from pathlib import Path

    from .world import load_scene

    if scene == "kitchen" and not Path(scene).exists():
        return load_scene({"environment": "kitchen"})
    return load_scene(scene)


def _cmd_inspect(args: argparse.Namespace) -> int:
    from .world import scene_summary

    with _load_scene(args.scene) as world:
        summary = scene_summary(world)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_summary(summary)
    return EXIT_OK


def _reasoner(args: argparse.Namespace):
    from .reasoner import SpatialReasoner

    world = _load_scene(args.scene)
    try:
        reasoner = SpatialReasoner(world, seed=args.seed)
    except BaseException:
        world.close()
        raise
    if args.sampler != "auto":
        reasoner.resolver.costmaps.choose_sampler = lambda d: args.sampler
    return world, reasoner


def _cmd_resolve(args: argparse.Namespace) -> int:
    world, reasoner = _reasoner(args)
    with world:
        result = reasoner.resolve(args.designator, n=args.n)
    if len(result.solutions) < args.n:
        print(
            f"spatial-designators: only {len(result.solutions)} of {args.n} solutions exist",
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(result.to_json(), indent=2))
        return EXIT_OK
    print(f"{result.designator.description_text()}")
    for i, p in enumerate(result.solutions, 1):
        x, y, z = p.pose_in_world.position
        print(f"  {i}: ({x:+.3f}, {y:+.3f}, {z:+.3f}) m  yaw {p.yaw:+.3f} rad  on {p.support}")
    rejected = ", ".join(f"{k} {v}" for k, v in sorted(result.rejections.items())) or "none"
    print(
        f"  {result.candidates} candidate(s), rejected: {rejected}, {1000 * result.seconds:.1f} ms"
    )
    return EXIT_OK


def _cmd_costmap(args: argparse.Namespace) -> int:
    from .costmaps import render_png
    from .world.topview import top_view

    world, reasoner = _reasoner(args)
    with world:
        cm = reasoner.costmap(args.designator)
        background = top_view(world, cm.grid)
        render_png(cm, args.out, background=background)
    print(f"wrote {args.out}")
    return EXIT_OK


def _cmd_table_setting(args: argparse.Namespace) -> int:
    from .scenarios.table_setting import (
        TableSetting,
        TableSettingConfig,
        kitchen_scene,
        write_outputs,
    )
    from .world import load_scene

    config = TableSettingConfig(
        sets=args.sets,
        seed=args.seed,
        sampler=args.sampler,
        clutter=args.clutter,
        table=args.table,
        counter=args.counter,
        cup_type=args.cup,
        stop_on_failure=args.stop_on_failure,
    )
    world = load_scene(args.scene) if args.scene else load_scene(kitchen_scene())
    with world:
        run = TableSetting(
            world,
            config,
            progress=lambda line: print(line, file=sys.stderr, flush=True),
            pictures_dir=args.out,
        )
        report = run.run()
        if args.out:
            written = write_outputs(run, report, args.out)
            print(f"wrote {len(written)} files to {args.out}", file=sys.stderr)
    if args.json:
        print(json.dumps(report.to_json(), indent=2))
    else:
        print(report.summary())
    return EXIT_OK if report.success else EXIT_UNRESOLVED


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


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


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

    for name, handler, text in (
        ("resolve", _cmd_resolve, "resolve a location designator against a scene"),
        ("costmap", _cmd_costmap, "draw a designator's costmap over a top view of the scene"),
    ):
        cmd = sub.add_parser(name, help=text)
        cmd.add_argument("scene", help="scene JSON file, or 'kitchen' (built-in)")
        cmd.add_argument(
            "designator", help="the description, e.g. '((left-of plate-1) (for fork-1))'"
        )
        cmd.add_argument("--seed", type=int, default=0, help="seed of every random choice")
        cmd.add_argument(
            "--sampler",
            choices=("auto", "random", "priority"),
            default="auto",
            help="costmap sampler (auto: priority for directional relations and table setting)",
        )
        cmd.set_defaults(handler=handler)
        if name == "resolve":
            cmd.add_argument("--n", type=_positive_int, default=1, help="number of solutions")
            cmd.add_argument("--json", action="store_true", help="print the result as JSON")
        else:
            cmd.add_argument("--out", required=True, help="PNG file to write")
    ts = sub.add_parser(
        "table-setting",
        help="set a table for N in projection (the thesis scenario) and report every placement",
    )
    ts.add_argument("--scene", help="scene file (default: the built-in kitchen with the PR2)")
    ts.add_argument("--sets", type=_positive_int, default=4, help="place settings (1-8)")
    ts.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    ts.add_argument("--sampler", choices=("auto", "random", "priority"), default="auto")
    ts.add_argument("--clutter", type=int, default=0, help="objects put on the table first")
    ts.add_argument("--table", default="kitchen_island_surface", help="the surface to set")
    ts.add_argument("--counter", default="sink_area_surface", help="where tableware starts")
    ts.add_argument("--cup", choices=("cup", "mug"), default="cup", help="cups or mugs")
    ts.add_argument("--stop-on-failure", action="store_true", help="stop at the first failure")
    ts.add_argument("--out", help="folder for report.json and the pictures")
    ts.add_argument("--json", action="store_true", help="print report.json on stdout")
    ts.set_defaults(handler=_cmd_table_setting)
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
