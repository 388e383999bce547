"""The ``spatial-designators`` command line.

Subcommands import their layers lazily so ``--help`` and ``--version`` stay fast. Exit codes:
0 success, 2 bad input (message on stderr), 3 a designator could not be resolved (``arrange``:
the arrangement cannot be met; ``batch``: some job failed), 130 interrupted (Ctrl-C: one line on
stderr, no traceback; ``view`` ends with Ctrl-C and exits 0), 143 ``batch`` stopped by
SIGTERM (as by Ctrl-C: whole result lines, workers stopped).

While a command runs, file descriptor 1 points away from the real standard output and
``sys.stdout`` at a copy of it, so stdout holds only what the command prints (``--json`` output
is pure JSON). What native code prints (pybullet's ``b3Warning`` lines while URDFs and meshes
load) goes to stderr (:func:`~spatial_designators.outputs.native_output_to_stderr`); pybullet's
``pybullet build time`` banner is dropped (pybullet is first imported with both descriptors on
``/dev/null``) unless ``-v``.

Global flags, before the command: ``-q/--quiet`` hides the table-setting command's progress
lines and drops native output (:func:`~spatial_designators.outputs.native_output_to_devnull`);
``-v/--verbose`` shows the banner too and the ``spatial_designators`` logger's records from
DEBUG up on stderr. Only the command line configures logging; the library only logs.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import logging
import signal
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from . import __version__
from .errors import DesignatorResolutionError, SpatialDesignatorError
from .text import positive_int
from .text import printable as printable

if TYPE_CHECKING:
    from .reasoner import SpatialReasoner
    from .world import World

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_UNRESOLVED = 3
EXIT_INTERRUPTED = 130


#: The format of log records on stderr with ``-v``.
LOG_FORMAT = "%(levelname)s %(name)s: %(message)s"


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``--help`` with ``(default: ...)`` after every option that has a default worth showing.

    Not for flags (their default is False) or options without a default (None): "(default:
    False)" and "(default: None)" say nothing.
    """

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if action.default is None or action.default is False:
            return action.help
        return super()._get_help_string(action)


class _Interrupted(KeyboardInterrupt):
    """A Ctrl-C with a note on what the command left behind."""


def _load_scene(scene: str) -> World:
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


def _reasoner(args: argparse.Namespace) -> tuple[World, SpatialReasoner]:
    from .reasoner import SpatialReasoner

    world = _load_scene(args.scene)
    try:
        reasoner = SpatialReasoner(world, seed=args.seed, sampler=args.sampler)
    except BaseException:
        world.close()
        raise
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
    print(printable(result.designator.description_text()))
    for i, p in enumerate(result.solutions, 1):
        x, y, z = p.pose_in_world.position
        on = printable(p.support)
        print(f"  {i}: ({x:+.3f}, {y:+.3f}, {z:+.3f}) m  yaw {p.yaw:+.3f} rad  on {on}")
    rejected = ", ".join(f"{k} {v}" for k, v in sorted(result.rejections.items())) or "none"
    print(
        f"  {result.candidates} candidate(s), rejected: {rejected}, {1000 * result.seconds:.1f} ms"
    )
    return EXIT_OK


def _cmd_arrange(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .arrangements import read_arrangement_file

    objects = read_arrangement_file(Path(args.file))  # bad input before the scene loads
    world, reasoner = _reasoner(args)
    with world:
        result = reasoner.arrange(objects, seed=args.seed)
    if args.json:
        print(json.dumps(result.to_json(), indent=2))
        return EXIT_OK if result.success else EXIT_UNRESOLVED
    failures: dict[str, list[str]] = {}
    for f in result.failures:
        failures.setdefault(f.object, []).append(f.message)
    for name in objects:
        placement = result.placements.get(name)
        if placement is not None:
            x, y, z = placement.pose_in_world.position
            on = printable(placement.support)
            print(
                f"{printable(name)}: ({x:+.3f}, {y:+.3f}, {z:+.3f}) m  "
                f"yaw {placement.yaw:+.3f} rad  on {on}"
            )
        else:
            why = "; ".join(failures.get(name, ())) or "the arrangement failed"
            print(f"{printable(name)}: not placed: {printable(why)}")
    state = "placed" if result.success else f"FAILED: {printable(result.reason)}"
    print(
        f"{state}; {result.candidates} candidate(s), {result.backtracks} backtrack(s), "
        f"{1000 * result.seconds:.1f} ms"
    )
    return EXIT_OK if result.success else EXIT_UNRESOLVED


def _cmd_costmap(args: argparse.Namespace) -> int:
    import contextlib

    from .errors import DesignatorResolutionError
    from .outputs import IMAGE_SUFFIXES, check_new_file, encode_image, write_new_file
    from .pose import Pose
    from .scenarios.figures import figure

    out = check_new_file(args.out, force=args.force, suffixes=IMAGE_SUFFIXES)  # before any work
    world, reasoner = _reasoner(args)
    with world:
        cm = reasoner.costmap(args.designator)
        poses: list[Pose] = []
        with contextlib.suppress(DesignatorResolutionError):  # the chosen pose, if there is one
            poses = [reasoner.resolve(args.designator).solutions[0].pose_in_world]
        # the caption, axes in metres, the colour bar, the objects' legend and the chosen pose
        image = figure(world, costmap=cm, poses=poses, caption=args.designator)
    write_new_file(out, encode_image(image, out.suffix), force=args.force)
    print(f"wrote {printable(out)}")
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
    output = None
    if args.out:  # refuse a folder of someone else's files before any work
        from .outputs import OutputFolder

        output = OutputFolder(args.out, force=args.force)
    if args.scene and args.robot:
        from .errors import InvalidInputError

        raise InvalidInputError(
            "--robot sets the robot of the built-in kitchen; a scene file names its own "
            '("robot": {"type": ...})'
        )
    scene = args.scene or kitchen_scene(robot_type=args.robot or "pr2")
    world = load_scene(scene)
    quiet = getattr(args, "quiet", False)
    with world:
        run = TableSetting(
            world,
            config,
            progress=None if quiet else _progress_line,
            pictures_dir=output,
        )
        try:
            report = run.run()
            if output is not None:
                written = write_outputs(run, report, output)
                if not quiet:
                    print(f"wrote {len(written)} files to {printable(args.out)}", file=sys.stderr)
        except KeyboardInterrupt:
            if output is None or not output.started:
                raise _Interrupted("nothing written") from None
            pictures = len(output.files) - ("report.json" in output.files)
            raise _Interrupted(
                f"{printable(output.path / 'report.json')} marks the run interrupted and lists "
                f"the {pictures} picture(s) written"
            ) from None
    if args.json:
        print(json.dumps(report.to_json(), indent=2))
    else:
        print(report.summary())
    return EXIT_OK if report.success else EXIT_UNRESOLVED


def _cmd_view(args: argparse.Namespace) -> int:
    from .viewer import Viewer, import_viser, viewer_scene

    import_viser()  # a missing extra is bad input before the scene loads
    world, reasoner = _reasoner(args)
    with world:  # the viewer keeps what it read: the world closes before serving
        scene = viewer_scene(world, args.designator, n=args.n, reasoner=reasoner)
    if scene.note:
        print(f"spatial-designators: {printable(scene.note)}", file=sys.stderr)
    with Viewer(scene, host=args.host, port=args.port) as viewer:
        seconds = "" if args.seconds is None else f" for {args.seconds:g} s"
        print(f"viewer at {viewer.url}{seconds} (Ctrl-C to stop)", flush=True)
        try:
            viewer.wait(args.seconds)
        except KeyboardInterrupt:  # the way to stop a viewer: not an interruption of work
            print("spatial-designators: viewer stopped", file=sys.stderr, flush=True)
    return EXIT_OK


def _progress_line(line: str) -> None:
    """Print one progress line of a command on stderr (not with ``-q``)."""
    print(printable(line), file=sys.stderr, flush=True)


def _print_summary(summary: dict[str, Any]) -> None:
    print("surfaces:")
    for s in summary["surfaces"]:
        cx, cy = s["center"]
        sx, sy = s["size"]
        name = printable(s["name"])
        print(
            f"  {name:<28} centre ({cx:+.3f}, {cy:+.3f}) m  size {sx:.3f} x {sy:.3f} m  "
            f"yaw {s['yaw']:+.3f} rad  top z {s['top_z']:.3f} m"
        )
    print("objects:")
    for o in summary["objects"]:
        x, y, z = o["position"]
        name, kind = printable(o["name"]), printable(o["type"])
        print(f"  {name:<28} {kind:<10} ({x:+.3f}, {y:+.3f}, {z:+.3f}) m")
    robot = summary["robot"]
    if robot is not None:
        x, y, yaw = robot["base"]
        print(f"robot: {printable(robot['type'])} base ({x:+.3f}, {y:+.3f}) m yaw {yaw:+.3f} rad")


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is 0..65535, got {value}")
    return value


def _positive_float(text: str) -> float:
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def _add_sampler(parser: argparse.ArgumentParser, what: str) -> None:
    """The ``--sampler`` option of a command; ``what`` starts its help."""
    parser.add_argument(
        "--sampler",
        choices=("auto", "random", "priority"),
        default="auto",
        help=f"{what}; auto: priority for directional relations and table settings, else random",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``spatial-designators`` command."""
    parser = argparse.ArgumentParser(
        prog="spatial-designators",
        description=(
            "Resolve qualitative spatial descriptions of locations (CRAM location designators) "
            "to poses in a pybullet projection world."
        ),
        formatter_class=_HelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    chatter = parser.add_mutually_exclusive_group()
    chatter.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        help="no progress lines and no pybullet output on stderr (only errors)",
    )
    chatter.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        help="also pybullet's build banner and the library's DEBUG log records on stderr",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    inspect = sub.add_parser(
        "inspect",
        help="load a scene file (or the built-in kitchen) and list its surfaces and objects",
        formatter_class=_HelpFormatter,
    )
    inspect.add_argument(
        "scene",
        nargs="?",
        default="kitchen",
        help="scene JSON file, or 'kitchen' for the built-in one",
    )
    inspect.add_argument("--json", action="store_true", help="print the scene as JSON")
    inspect.set_defaults(handler=_cmd_inspect)

    for name, handler, text in (
        ("resolve", _cmd_resolve, "resolve a location designator against a scene"),
        ("costmap", _cmd_costmap, "draw a designator's costmap over a top view of the scene"),
    ):
        cmd = sub.add_parser(name, help=text, formatter_class=_HelpFormatter)
        cmd.add_argument("scene", help="scene JSON file, or 'kitchen' (built-in)")
        cmd.add_argument(
            "designator", help="the description, e.g. '((left-of plate-1) (for fork-1))'"
        )
        cmd.add_argument("--seed", type=int, default=0, help="seed of every random choice")
        _add_sampler(cmd, "costmap sampler")
        cmd.set_defaults(handler=handler)
        if name == "resolve":
            cmd.add_argument("--n", type=positive_int, default=1, help="number of solutions")
            cmd.add_argument("--json", action="store_true", help="print the result as JSON")
        else:
            cmd.add_argument(
                "--out", required=True, help="picture to write: .png, .jpg or .jpeg (by extension)"
            )
            cmd.add_argument("--force", action="store_true", help="replace an existing file")
    arrange = sub.add_parser(
        "arrange",
        help="place several objects jointly; their designators may refer to each other",
        formatter_class=_HelpFormatter,
    )
    arrange.add_argument("scene", help="scene JSON file, or 'kitchen' (built-in)")
    arrange.add_argument(
        "file",
        metavar="FILE.json",
        help='the objects: {"objects": {"plate-1": "((on kitchen_island_surface))", ...}}',
    )
    arrange.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    arrange.add_argument("--json", action="store_true", help="print the result as JSON")
    arrange.set_defaults(handler=_cmd_arrange, sampler="auto")
    view = sub.add_parser(
        "view",
        help="show a scene (and a designator's costmap and solutions) in a 3D browser viewer",
        description=(
            "Serve an interactive 3D viewer (viser; pip install 'spatial_designators[viewer]'): "
            "the scene's bodies, the designator's costmap as a coloured height field, its "
            "solutions as frames and a slider through them. Runs until Ctrl-C (exit 0)."
        ),
        formatter_class=_HelpFormatter,
    )
    view.add_argument("scene", help="scene JSON file, or 'kitchen' (built-in)")
    view.add_argument(
        "designator",
        nargs="?",
        help="a designator to show, e.g. '((left-of plate-1) (for fork-1))'",
    )
    view.add_argument(
        "--port", type=_port, default=8080, help="TCP port (0: a free one; taken: the next free)"
    )
    view.add_argument("--host", default="127.0.0.1", help="interface to listen on")
    view.add_argument("--n", type=positive_int, default=10, help="solutions to show")
    view.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    view.add_argument(
        "--seconds", type=_positive_float, help="serve this long, then exit (default: until Ctrl-C)"
    )
    view.set_defaults(handler=_cmd_view, sampler="auto")
    from .batch.cli import add_batch_command  # light: the batch layers load when it runs

    add_batch_command(sub, _HelpFormatter)
    ts = sub.add_parser(
        "table-setting",
        help="set a table for N in projection (the thesis scenario) and report every placement",
        formatter_class=_HelpFormatter,
    )
    ts.add_argument("--scene", help="scene file (default: the built-in kitchen with the PR2)")
    ts.add_argument(
        "--robot",
        choices=("pr2", "tiago"),
        help="the robot in the built-in kitchen, not with --scene (default: pr2)",
    )
    ts.add_argument("--sets", type=positive_int, default=4, help="number of place settings, 1 to 8")
    ts.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    _add_sampler(ts, "costmap sampler of every designator")
    ts.add_argument("--clutter", type=int, default=0, help="objects put on the table first")
    ts.add_argument("--table", default="kitchen_island_surface", help="the surface to set")
    ts.add_argument(
        "--counter", default="sink_area_surface", help="the surface the tableware starts on"
    )
    ts.add_argument("--cup", choices=("cup", "mug"), default="cup", help="cups or mugs")
    ts.add_argument("--stop-on-failure", action="store_true", help="stop at the first failure")
    ts.add_argument("--out", help="folder for report.json and the pictures (new or empty)")
    ts.add_argument(
        "--force",
        action="store_true",
        help="write into a folder that holds files spatial-designators did not write",
    )
    ts.add_argument("--json", action="store_true", help="print report.json on stdout")
    ts.set_defaults(handler=_cmd_table_setting)
    return parser


def _interrupt_once() -> Callable[[], None]:
    """Make the first Ctrl-C a KeyboardInterrupt and ignore later ones; return the undo.

    A command that is stopping (writing an interrupted report, closing the world) is not
    broken off half-way by a second Ctrl-C. Only in the main thread, and only when SIGINT has
    Python's default handler.
    """
    if threading.current_thread() is not threading.main_thread():
        return lambda: None
    previous = signal.getsignal(signal.SIGINT)
    if previous is not signal.default_int_handler:
        return lambda: None

    def first_interrupt(signum: int, frame: Any) -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, first_interrupt)

    def undo() -> None:
        signal.signal(signal.SIGINT, previous)

    return undo


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.handler(args))
    except DesignatorResolutionError as e:
        print(f"spatial-designators: {e}", file=sys.stderr)
        return EXIT_UNRESOLVED
    except (SpatialDesignatorError, OSError) as e:
        print(f"spatial-designators: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _native_output(quiet: bool) -> contextlib.AbstractContextManager[None]:
    """Where native output goes while a command runs: nowhere with ``-q``, else stderr.

    pybullet's warnings about a user's own files (a mesh it cannot read well) stay visible by
    default; only its build banner is dropped (:func:`_import_pybullet_quietly`).
    """
    from .outputs import native_output_to_devnull, native_output_to_stderr

    return native_output_to_devnull() if quiet else native_output_to_stderr()


def _import_pybullet_quietly() -> None:
    """Import pybullet with its ``pybullet build time`` banner dropped.

    pybullet's C code prints the banner on stderr when the module is first imported; nothing
    happens if it is imported already.
    """
    if "pybullet" in sys.modules:
        return
    from .outputs import native_output_to_devnull

    with native_output_to_devnull(stderr=True), contextlib.suppress(ImportError):
        importlib.import_module("pybullet")  # a missing pybullet fails where it is used


@contextlib.contextmanager
def _debug_log(verbose: bool) -> Iterator[None]:
    """With ``-v``: the ``spatial_designators`` logger's records from DEBUG up on stderr.

    Undone at the end (an in-process caller of :func:`main` keeps its logging as it was).
    """
    if not verbose:
        yield
        return
    logger = logging.getLogger("spatial_designators")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    level = logger.level
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)
        handler.close()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "handler", None) is None:
        parser.print_help()
        return EXIT_OK
    undo = _interrupt_once()
    try:
        try:
            with _debug_log(args.verbose), _native_output(args.quiet):
                if not args.verbose:
                    _import_pybullet_quietly()
                return _run(args)
        except KeyboardInterrupt as e:
            note = f"; {e}" if isinstance(e, _Interrupted) and str(e) else ""
            print(f"spatial-designators: interrupted{note}", file=sys.stderr, flush=True)
            return EXIT_INTERRUPTED
    finally:
        undo()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
