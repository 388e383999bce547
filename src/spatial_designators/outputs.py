"""Output files that are never half-written and never clobber files the library did not write.

* :func:`write_atomic` writes a file through a temporary file in the same folder and a rename,
  so a reader (or a run that is interrupted or crashes) sees the old file or the new one,
  never a part of one.
* :func:`check_new_file` / :func:`write_new_file`: one file a user named (``costmap --out``);
  an existing file is refused unless ``force``, the format follows the extension.
* :class:`OutputFolder`: a folder that holds the files of one run. It keeps a manifest
  (:data:`MANIFEST_NAME`) listing the files it wrote; a non-empty folder without one (or with
  files the manifest does not list) is refused unless ``force``; in a folder it wrote before it
  first removes its own earlier files, so the folder holds exactly one run.
* :func:`deferred_interrupts`: a Ctrl-C (SIGINT) that arrives inside the block is delivered
  when the block ends, so a file and the manifest that lists it are written together.
* :func:`native_output_to_stderr`: a program's stdout free of what native code prints
  (:func:`native_output_to_devnull`: and that output dropped).
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import sys
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InvalidInputError
from .interrupts import deferred_interrupts as deferred_interrupts

#: The manifest an :class:`OutputFolder` keeps: ``{"written_by", "files": [names]}``.
MANIFEST_NAME = ".spatial-designators-manifest.json"
#: Temporary files of :func:`write_atomic` start with this (a crash may leave one behind).
TEMP_PREFIX = ".spatial-designators-tmp-"
#: Image formats by file extension (lower case), for :func:`encode_image`.
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
_WRITTEN_BY = "spatial-designators"


class OutputConflictError(InvalidInputError):
    """An output path holds files the library did not write (or is the wrong kind of entry).

    Attributes:
        path: The file or folder.
        foreign: Names of the entries that would be lost or mixed (empty for a single file).
    """

    def __init__(self, path: str | os.PathLike[str], message: str, foreign: Iterable[str] = ()):
        self.path = Path(path)
        self.foreign = tuple(foreign)
        super().__init__(message)


@contextlib.contextmanager
def native_output_to_stderr() -> Iterator[None]:
    """Point descriptor 1 at stderr and ``sys.stdout`` at a copy of the real stdout.

    For a program (the command line, a script printing JSON) that must keep what native code
    (pybullet's warnings) prints off its standard output: inside the block, Python's prints
    reach the real stdout, C's go to stderr; nothing is lost, other threads' included. It
    changes the whole process, so a program uses it around its main work; the library itself
    never redirects anything. Thread-safe: blocks that overlap (nested, or in other threads)
    share the first one's redirection and the last one to end restores it. Only when
    ``sys.stdout`` writes to descriptor 1 (a caller that captured ``sys.stdout`` already keeps
    native output out of it). Restored at the end, C's buffers flushed first so that nothing
    native printed meanwhile reaches stdout later.
    """
    with _native_output_to(discard=False):
        yield


@contextlib.contextmanager
def native_output_to_devnull(*, stderr: bool = False) -> Iterator[None]:
    """Like :func:`native_output_to_stderr`, but what native code prints is dropped.

    Descriptor 1 points at :data:`os.devnull` inside the block (pybullet's ``b3Warning`` lines
    while URDFs load); ``sys.stdout`` still reaches the real stdout. With ``stderr``, descriptor
    2 too, ``sys.stderr`` then a copy of the real stderr: Python's messages are kept, native
    ones (pybullet's ``pybullet build time`` banner, printed on stderr when the module is first
    imported) dropped; meant for short blocks (a fatal native error inside one is not seen).
    Restored as :func:`native_output_to_stderr` restores. When ``sys.stdout`` (``sys.stderr``)
    is not on its descriptor (a Jupyter kernel's streams), the descriptor still points at the
    null device and the Python stream is left alone. When the null device cannot be opened,
    native output goes to stderr instead (or stays where it was).
    """
    with contextlib.ExitStack() as stack:
        stack.enter_context(_native_output_to(discard=True))
        if stderr:
            stack.enter_context(_native_output_to(discard=True, fd=2))
        yield


#: File descriptors are the process's, not a thread's: one lock and one count per descriptor
#: make overlapping blocks (other threads, nesting) share the outermost redirection, which the
#: last block to end restores (restoring per block could leave 1 on /dev/null for good).
_REDIRECT_LOCK = threading.Lock()
_REDIRECTS: dict[int, list[Any]] = {}  # fd -> [open blocks, restore callable or None]


@contextlib.contextmanager
def _native_output_to(*, discard: bool, fd: int = 1) -> Iterator[None]:
    """Point descriptor ``fd`` (1 or 2) away, its Python stream at a copy of the real one.

    Descriptor 1 goes to stderr, or to the null device with ``discard``; descriptor 2 only
    to the null device (``discard`` required). Blocks that overlap (nested, or in other
    threads) share the first one's redirection; the last one to end restores it.
    """
    with _REDIRECT_LOCK:
        entry = _REDIRECTS.get(fd)
        if entry is None:
            with deferred_interrupts():  # a Ctrl-C cannot leave it half done
                entry = _REDIRECTS[fd] = [0, _redirect(fd, discard)]
        entry[0] += 1
    try:
        yield
    finally:
        with _REDIRECT_LOCK:
            entry[0] -= 1
            if entry[0] == 0:
                del _REDIRECTS[fd]
                if entry[1] is not None:
                    with deferred_interrupts():
                        entry[1]()


def _redirect(fd: int, discard: bool) -> Callable[[], None] | None:
    """Redirect descriptor ``fd`` now; return what restores it (None: nothing was changed)."""
    name = "stdout" if fd == 1 else "stderr"
    stream = getattr(sys, name)
    try:
        on_fd = stream.fileno() == fd
    except (AttributeError, OSError, ValueError):
        on_fd = False
    if not on_fd:
        # e.g. a Jupyter kernel: Python's stream is not the descriptor; only drop native output
        return _descriptor_to_null(fd) if discard else None
    try:
        stream.flush()
        real = os.dup(fd)
    except (OSError, ValueError):
        return None
    try:
        copy = open(  # noqa: SIM115 - closed by the restore below
            real,
            "w",
            encoding=getattr(stream, "encoding", None),
            errors=getattr(stream, "errors", None),
            buffering=1 if getattr(stream, "line_buffering", False) else -1,
            closefd=False,
        )
        _flush_c_stdio()
        _point_away(fd, discard)
    except (OSError, ValueError, LookupError):  # no stderr to point at: leave things as they are
        os.close(real)
        return None
    setattr(sys, name, copy)

    def restore() -> None:
        setattr(sys, name, stream)
        with contextlib.suppress(OSError, ValueError):
            copy.close()  # flushes what Python printed to the real stream
        _flush_c_stdio()  # C's buffered prints still go where they were pointed
        os.dup2(real, fd)
        os.close(real)

    return restore


def _descriptor_to_null(fd: int) -> Callable[[], None] | None:
    """Point descriptor ``fd`` at the null device (Python's streams untouched); the restore."""
    try:
        real = os.dup(fd)
    except OSError:
        return None
    try:
        _flush_c_stdio()
        _point_away(fd, discard=True)
    except OSError:
        os.close(real)
        return None

    def restore() -> None:
        _flush_c_stdio()
        os.dup2(real, fd)
        os.close(real)

    return restore


def _point_away(fd: int, discard: bool) -> None:
    """Point ``fd`` at the null device (``discard``, when it opens) or ``1`` at stderr."""
    if discard:
        try:
            null = os.open(os.devnull, os.O_WRONLY)
        except OSError:
            pass
        else:
            try:
                os.dup2(null, fd)
            finally:
                os.close(null)
            return
    if fd == 1:
        os.dup2(2, 1)


def _flush_c_stdio() -> None:
    """Flush the C library's stdio buffers (what native code printed), where possible."""
    with contextlib.suppress(Exception):
        import ctypes

        ctypes.CDLL(None).fflush(None)


# --- single files ----------------------------------------------------------------------------


def write_atomic(path: str | os.PathLike[str], data: bytes, *, replace: bool = True) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    The folder must exist. The file gets the usual permissions (``0o666`` less the umask).

    Args:
        path: The file.
        data: Its whole content.
        replace: Replace an existing file (default); if False an existing file is kept and
            :class:`OutputConflictError` raised (checked atomically, by a hard link, where the
            file system supports it).

    Raises:
        OutputConflictError: ``replace`` is False and ``path`` exists.
        OSError: the file cannot be written (nothing is left at ``path`` or beside it).
    """
    path = Path(path)
    temp = path.with_name(f"{TEMP_PREFIX}{secrets.token_hex(6)}-{path.name}")
    fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if replace:
            os.replace(temp, path)
        else:
            _rename_no_clobber(temp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temp)
    return path


def _rename_no_clobber(temp: Path, path: Path) -> None:
    try:
        os.link(temp, path)
    except FileExistsError:
        raise OutputConflictError(path, _exists_message(path)) from None
    except OSError:  # no hard links on this file system: check, then rename
        if path.exists():
            raise OutputConflictError(path, _exists_message(path)) from None
        os.replace(temp, path)


def _exists_message(path: Path) -> str:
    return f"'{path}' already exists; choose another file or force (--force) to replace it"


def encode_image(image: np.ndarray, suffix: str) -> bytes:
    """Encode a BGR (or grey) uint8 image in the format of a file extension.

    Args:
        image: ``(H, W, 3)`` or ``(H, W)`` uint8 array.
        suffix: ``.png``, ``.jpg`` or ``.jpeg`` (any case).

    Raises:
        InvalidInputError: another extension, or an image opencv cannot encode.
    """
    ext = image_suffix(suffix)
    import cv2

    ok, buffer = cv2.imencode(".jpg" if ext == ".jpeg" else ext, np.ascontiguousarray(image))
    if not ok:  # pragma: no cover - opencv failure
        raise InvalidInputError(f"opencv could not encode the image as {ext}")
    return buffer.tobytes()


def image_suffix(suffix: str) -> str:
    """The lower-case image extension of ``suffix``.

    Raises:
        InvalidInputError: not one of :data:`IMAGE_SUFFIXES`.
    """
    ext = suffix.lower()
    if ext not in IMAGE_SUFFIXES:
        shown = f"'{suffix}'" if suffix else "none"
        raise InvalidInputError(
            f"unsupported image file extension {shown}; known: {', '.join(IMAGE_SUFFIXES)}"
        )
    return ext


def check_new_file(
    path: str | os.PathLike[str], *, force: bool = False, suffixes: Sequence[str] | None = None
) -> Path:
    """Check, before any work, that ``path`` may be written; change nothing.

    Args:
        path: The file to write.
        force: Allow replacing an existing file.
        suffixes: If given, the allowed extensions (lower case, e.g. :data:`IMAGE_SUFFIXES`).

    Raises:
        InvalidInputError: the extension is not one of ``suffixes``.
        OutputConflictError: ``path`` is a folder, or exists and ``force`` is False.
    """
    path = Path(path)
    if suffixes is not None and path.suffix.lower() not in suffixes:
        shown = f"'{path.suffix}'" if path.suffix else "none"
        raise InvalidInputError(
            f"'{path}': unsupported file extension {shown}; known: {', '.join(suffixes)}"
        )
    if path.is_dir():
        raise OutputConflictError(path, f"'{path}' is a folder, not a file")
    if path.exists() and not force:
        raise OutputConflictError(path, _exists_message(path))
    return path


def write_new_file(path: str | os.PathLike[str], data: bytes, *, force: bool = False) -> Path:
    """Write one file atomically, creating missing parent folders.

    Raises:
        OutputConflictError: ``path`` is a folder, or exists and ``force`` is False (the
            existing file is kept, even if it appeared after :func:`check_new_file`).
    """
    path = check_new_file(path, force=force)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_atomic(path, data, replace=force)


# --- folders ---------------------------------------------------------------------------------


def _is_plain_name(name: object) -> bool:
    return (
        isinstance(name, str)
        and name not in ("", ".", "..")
        and "/" not in name
        and "\\" not in name
        and "\0" not in name
        and not name.startswith((MANIFEST_NAME, TEMP_PREFIX))
    )


class OutputFolder:
    """A folder that holds exactly the files of one run (see the module docstring).

    Nothing on disk changes until the first :meth:`write_bytes`: then the folder is created
    (with its parents), the library's files of an earlier run are removed, and each file is
    written atomically together with the manifest that lists it (a Ctrl-C in between is
    deferred).

    Args:
        path: The folder.
        force: Write into a folder that holds files the library did not write (they are kept;
            files of the same names are replaced).

    Raises:
        OutputConflictError: ``path`` is not a folder, or holds files the library did not
            write and ``force`` is False (checked here, before any work, and again at the first
            write).
    """

    def __init__(self, path: str | os.PathLike[str], *, force: bool = False) -> None:
        self.path = Path(path)
        self.force = force
        self._files: list[str] = []
        self._started = False
        self._survey()

    @property
    def files(self) -> tuple[str, ...]:
        """Names of the files written in this run, in order."""
        return tuple(self._files)

    @property
    def started(self) -> bool:
        """Whether this run has written anything (and removed the earlier run's files)."""
        return self._started

    def _listed(self) -> set[str]:
        """The names the manifest lists (none if it is missing or unreadable)."""
        try:
            data = json.loads((self.path / MANIFEST_NAME).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return set()
        files = data.get("files") if isinstance(data, dict) else None
        return {n for n in files if _is_plain_name(n)} if isinstance(files, list) else set()

    def _survey(self) -> list[Path]:
        """The library's entries to remove; raises if foreign ones forbid writing."""
        if not self.path.exists():
            return []
        if not self.path.is_dir():
            raise OutputConflictError(self.path, f"'{self.path}' is not a folder")
        listed = self._listed()
        ours, foreign = [], []
        for name in sorted(os.listdir(self.path)):
            entry = self.path / name
            mine = name == MANIFEST_NAME or name.startswith(TEMP_PREFIX) or name in listed
            if mine and not entry.is_dir():
                ours.append(entry)
            else:
                foreign.append(name)
        if foreign and not self.force:
            shown = ", ".join(foreign[:5]) + (", ..." if len(foreign) > 5 else "")
            raise OutputConflictError(
                self.path,
                f"output folder '{self.path}' holds {len(foreign)} file(s) that "
                f"spatial-designators did not write ({shown}); choose a new or empty folder, "
                "or force (--force) to write into it anyway",
                foreign,
            )
        return ours

    def _start(self) -> None:
        ours = self._survey()
        self.path.mkdir(parents=True, exist_ok=True)
        manifest = self.path / MANIFEST_NAME
        # the files first, the manifest that lists them last: a crash in between leaves
        # a manifest that still covers whatever is left
        for entry in sorted(ours, key=lambda p: p == manifest):
            with contextlib.suppress(FileNotFoundError):
                entry.unlink()
        self._started = True

    def _write_manifest(self) -> None:
        text = json.dumps({"written_by": _WRITTEN_BY, "files": self._files}, indent=2) + "\n"
        write_atomic(self.path / MANIFEST_NAME, text.encode("utf-8"))

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Write the file ``name`` of this run (atomically, listed in the manifest first).

        Raises:
            InvalidInputError: ``name`` is not a plain file name (or is a reserved one).
            OutputConflictError: foreign files appeared since the folder was checked.
        """
        if not _is_plain_name(name):
            raise InvalidInputError(f"not a plain file name for an output folder: {name!r}")
        with deferred_interrupts():
            if not self._started:
                self._start()
            if name not in self._files:
                self._files.append(name)
                self._write_manifest()
            return write_atomic(self.path / name, data)

    def write_text(self, name: str, text: str) -> Path:
        """Write a UTF-8 text file (see :meth:`write_bytes`)."""
        return self.write_bytes(name, text.encode("utf-8"))

    def write_json(self, name: str, value: Any) -> Path:
        """Write ``value`` as indented JSON (see :meth:`write_bytes`)."""
        return self.write_text(name, json.dumps(value, indent=2) + "\n")

    def write_image(self, name: str, image: np.ndarray) -> Path:
        """Write an image in the format of the name's extension (see :func:`encode_image`)."""
        return self.write_bytes(name, encode_image(image, Path(name).suffix))
