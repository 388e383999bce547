"""Output files: atomic writes, no clobbering, one run per folder, deferred interrupts."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from spatial_designators import outputs
from spatial_designators.errors import InvalidInputError
from spatial_designators.outputs import (
    MANIFEST_NAME,
    TEMP_PREFIX,
    OutputConflictError,
    OutputFolder,
    check_new_file,
    deferred_interrupts,
    encode_image,
    write_atomic,
    write_new_file,
)

IMAGE = np.zeros((4, 6, 3), np.uint8)


def contents(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


# --- atomic writes -----------------------------------------------------------------------------


def test_write_atomic_writes_and_replaces(tmp_path):
    path = tmp_path / "a.txt"
    write_atomic(path, b"one")
    write_atomic(path, b"two")
    assert path.read_bytes() == b"two"
    assert os.listdir(tmp_path) == ["a.txt"]


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX permissions")
def test_write_atomic_gives_the_usual_permissions(tmp_path):
    """Not the 0600 of a temporary file: 0666 less the umask, like open()."""
    mask = os.umask(0o022)
    try:
        write_atomic(tmp_path / "a.txt", b"x")
    finally:
        os.umask(mask)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o644


def test_a_crash_mid_write_leaves_the_old_file_and_no_half_file(tmp_path, monkeypatch):
    """A failure after part of the data reached the disk: the old content, nothing beside."""
    path = tmp_path / "report.json"
    path.write_bytes(b"old and whole")

    def crash(fd):
        raise OSError("disk unplugged")

    monkeypatch.setattr(outputs.os, "fsync", crash)
    with pytest.raises(OSError, match="unplugged"):
        write_atomic(path, b"new" * 100_000)
    assert contents(tmp_path) == {"report.json": b"old and whole"}


def test_an_interrupt_mid_write_leaves_no_half_file(tmp_path, monkeypatch):
    path = tmp_path / "new.png"

    def interrupt(fd):
        raise KeyboardInterrupt

    monkeypatch.setattr(outputs.os, "fsync", interrupt)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(path, b"x" * 10_000)
    assert os.listdir(tmp_path) == []


CRASH_SCRIPT = """
import os, sys
from spatial_designators import outputs
outputs.os.fsync = lambda fd: os._exit(9)  # the process dies between data and rename
outputs.write_atomic(sys.argv[1], b"new" * 100_000)
"""


def test_a_killed_process_leaves_the_old_file_and_a_temp_file_the_folder_owns(tmp_path):
    """A hard crash cannot clean up: the temporary file is the library's own, never foreign."""
    folder = tmp_path / "out"
    OutputFolder(folder).write_bytes("report.json", b"old and whole")
    result = subprocess.run(
        [sys.executable, "-c", CRASH_SCRIPT, str(folder / "report.json")], timeout=600
    )
    assert result.returncode == 9
    assert (folder / "report.json").read_bytes() == b"old and whole"
    leftovers = [n for n in os.listdir(folder) if n.startswith(TEMP_PREFIX)]
    assert len(leftovers) == 1
    again = OutputFolder(folder)  # not refused: the temporary file is the library's
    again.write_bytes("report.json", b"new")
    assert set(os.listdir(folder)) == {MANIFEST_NAME, "report.json"}


def test_no_clobber_keeps_an_existing_file(tmp_path):
    path = tmp_path / "mine.png"
    path.write_bytes(b"mine")
    with pytest.raises(OutputConflictError, match="already exists"):
        write_atomic(path, b"theirs", replace=False)
    assert contents(tmp_path) == {"mine.png": b"mine"}


# --- single files ------------------------------------------------------------------------------


def test_check_new_file(tmp_path):
    (tmp_path / "old.png").write_bytes(b"old")
    (tmp_path / "dir.png").mkdir()
    with pytest.raises(OutputConflictError, match="already exists"):
        check_new_file(tmp_path / "old.png", suffixes=outputs.IMAGE_SUFFIXES)
    assert check_new_file(tmp_path / "old.png", force=True) == tmp_path / "old.png"
    with pytest.raises(OutputConflictError, match="is a folder"):
        check_new_file(tmp_path / "dir.png", force=True)
    with pytest.raises(InvalidInputError, match=r"'\.bmp'; known: \.png, \.jpg, \.jpeg"):
        check_new_file(tmp_path / "x.bmp", suffixes=outputs.IMAGE_SUFFIXES)
    with pytest.raises(InvalidInputError, match="extension none"):
        check_new_file(tmp_path / "x", suffixes=outputs.IMAGE_SUFFIXES)
    assert (tmp_path / "old.png").read_bytes() == b"old"


def test_write_new_file_creates_parents_and_refuses_to_clobber(tmp_path):
    path = tmp_path / "a" / "b" / "c.png"
    write_new_file(path, b"one")
    with pytest.raises(OutputConflictError):
        write_new_file(path, b"two")
    assert path.read_bytes() == b"one"
    write_new_file(path, b"two", force=True)
    assert path.read_bytes() == b"two"


def test_encode_image_follows_the_extension():
    assert encode_image(IMAGE, ".png").startswith(b"\x89PNG\r\n\x1a\n")
    for suffix in (".jpg", ".jpeg", ".JPG"):
        assert encode_image(IMAGE, suffix).startswith(b"\xff\xd8\xff")
    with pytest.raises(InvalidInputError, match=r"known: \.png, \.jpg, \.jpeg"):
        encode_image(IMAGE, ".tiff")


# --- folders -----------------------------------------------------------------------------------


def manifest(folder: Path) -> list[str]:
    return json.loads((folder / MANIFEST_NAME).read_text())["files"]


def test_a_new_folder_is_created_at_the_first_write_only(tmp_path):
    folder = tmp_path / "a" / "out"
    out = OutputFolder(folder)
    assert not folder.exists() and not out.started
    out.write_json("report.json", {"ok": True})
    out.write_image("pic.jpg", IMAGE)
    assert out.started and out.files == ("report.json", "pic.jpg")
    assert set(os.listdir(folder)) == {MANIFEST_NAME, "report.json", "pic.jpg"}
    assert manifest(folder) == ["report.json", "pic.jpg"]
    assert (folder / "pic.jpg").read_bytes().startswith(b"\xff\xd8\xff")


def test_a_foreign_folder_is_refused_and_untouched(tmp_path):
    (tmp_path / "report.json").write_text("the user's own")
    (tmp_path / "notes.txt").write_text("notes")
    before = contents(tmp_path)
    with pytest.raises(OutputConflictError, match="did not write") as info:
        OutputFolder(tmp_path)
    assert info.value.foreign == ("notes.txt", "report.json")
    assert "notes.txt, report.json" in str(info.value) and "--force" in str(info.value)
    assert contents(tmp_path) == before


def test_force_writes_beside_foreign_files_and_keeps_them(tmp_path):
    (tmp_path / "notes.txt").write_text("notes")
    (tmp_path / "report.json").write_text("the user's own")
    out = OutputFolder(tmp_path, force=True)
    out.write_text("report.json", "ours")
    assert (tmp_path / "notes.txt").read_text() == "notes"
    assert (tmp_path / "report.json").read_text() == "ours"
    assert manifest(tmp_path) == ["report.json"]


def test_a_second_run_removes_the_first_runs_files(tmp_path):
    """The folder holds exactly one run: 16 pictures then 4 leave 4."""
    first = OutputFolder(tmp_path)
    for i in range(16):
        first.write_bytes(f"costmap_{i:02d}.png", b"1")
    first.write_text("report.json", "first")
    second = OutputFolder(tmp_path)
    assert len(os.listdir(tmp_path)) == 18  # nothing removed before the first write
    for i in range(4):
        second.write_bytes(f"costmap_{i:02d}.png", b"2")
    second.write_text("report.json", "second")
    expected = {MANIFEST_NAME, "report.json", *(f"costmap_{i:02d}.png" for i in range(4))}
    assert set(os.listdir(tmp_path)) == expected
    assert set(manifest(tmp_path)) == expected - {MANIFEST_NAME}


def test_a_file_added_to_our_folder_is_foreign(tmp_path):
    OutputFolder(tmp_path).write_text("report.json", "ours")
    (tmp_path / "mine.txt").write_text("the user's")
    with pytest.raises(OutputConflictError, match=r"mine\.txt"):
        OutputFolder(tmp_path)
    assert (tmp_path / "report.json").read_text() == "ours"


def test_foreign_files_that_appear_after_the_check_are_refused_at_the_first_write(tmp_path):
    out = OutputFolder(tmp_path)
    (tmp_path / "late.txt").write_text("late")
    with pytest.raises(OutputConflictError, match=r"late\.txt"):
        out.write_text("report.json", "ours")
    assert contents(tmp_path) == {"late.txt": b"late"}


def test_a_manifest_cannot_make_the_folder_delete_other_files(tmp_path):
    """Names in a (tampered) manifest that are not plain file names are ignored."""
    outside = tmp_path / "precious.txt"
    outside.write_text("precious")
    folder = tmp_path / "out"
    folder.mkdir()
    entries = ["../precious.txt", str(outside), "sub", ".."]
    (folder / MANIFEST_NAME).write_text(json.dumps({"files": entries}))
    (folder / "sub").mkdir()
    with pytest.raises(OutputConflictError, match="sub"):
        OutputFolder(folder)  # a folder is never the library's file
    OutputFolder(folder, force=True).write_text("report.json", "ours")
    assert outside.read_text() == "precious" and (folder / "sub").is_dir()


def test_a_corrupt_manifest_owns_nothing(tmp_path):
    (tmp_path / MANIFEST_NAME).write_text("{not json")
    OutputFolder(tmp_path).write_text("report.json", "ours")  # only the manifest: ours
    assert manifest(tmp_path) == ["report.json"]
    (tmp_path / MANIFEST_NAME).write_text("[1, 2")
    with pytest.raises(OutputConflictError, match=r"report\.json"):
        OutputFolder(tmp_path)


def test_bad_names_and_paths(tmp_path):
    out = OutputFolder(tmp_path / "out")
    for name in ("a/b.png", "..", "", MANIFEST_NAME, TEMP_PREFIX + "x"):
        with pytest.raises(InvalidInputError, match="plain file name"):
            out.write_bytes(name, b"x")
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputConflictError, match="not a folder"):
        OutputFolder(tmp_path / "file")


# --- interrupts --------------------------------------------------------------------------------


def test_an_interrupt_inside_the_block_is_delivered_at_its_end():
    done = []
    with pytest.raises(KeyboardInterrupt), deferred_interrupts():
        signal.raise_signal(signal.SIGINT)
        done.append("the rest of the block ran")
    assert done == ["the rest of the block ran"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_interrupt_while_writing_keeps_file_and_manifest_together(tmp_path, monkeypatch):
    """Ctrl-C between the manifest and the file: both are written, then the interrupt."""
    out = OutputFolder(tmp_path)
    out.write_text("report.json", "ours")
    real_write = outputs.write_atomic

    def interrupted_write(path, data, **kwargs):
        if Path(path).name == MANIFEST_NAME:
            signal.raise_signal(signal.SIGINT)
        return real_write(path, data, **kwargs)

    monkeypatch.setattr(outputs, "write_atomic", interrupted_write)
    with pytest.raises(KeyboardInterrupt):
        out.write_bytes("picture.png", b"png")
    assert set(os.listdir(tmp_path)) == {MANIFEST_NAME, "report.json", "picture.png"}
    assert manifest(tmp_path) == ["report.json", "picture.png"]


def test_native_output_is_dropped_when_python_stdout_is_not_descriptor_1(capfd, monkeypatch):
    """A Jupyter kernel's sys.stdout is no descriptor: native writes to 1 are still dropped."""
    import io
    import os

    from spatial_designators.outputs import native_output_to_devnull

    python_side = io.StringIO()
    monkeypatch.setattr("sys.stdout", python_side)
    with native_output_to_devnull():
        os.write(1, b"native line\n")
        print("python line")
    os.write(1, b"after the block\n")
    monkeypatch.undo()
    out = capfd.readouterr().out
    assert "native line" not in out
    assert "after the block" in out
    assert python_side.getvalue() == "python line\n"


def test_overlapping_blocks_in_threads_restore_descriptor_1():
    """A enters, B enters, A leaves, B leaves: descriptor 1 is the real one again (a review
    found it left on /dev/null when each block restored what it had saved)."""
    import os
    import threading

    from spatial_designators.outputs import native_output_to_devnull

    before = os.fstat(1)
    a_in, b_in, a_out = threading.Event(), threading.Event(), threading.Event()

    def a() -> None:
        with native_output_to_devnull():
            a_in.set()
            b_in.wait(5)
        a_out.set()

    def b() -> None:
        a_in.wait(5)
        with native_output_to_devnull():
            b_in.set()
            a_out.wait(5)

    threads = [threading.Thread(target=a), threading.Thread(target=b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(10)
    after = os.fstat(1)
    assert (after.st_dev, after.st_ino) == (before.st_dev, before.st_ino)
