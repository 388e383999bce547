"""Outputs seen from outside, in real processes: stdout, native messages, threads and Ctrl-C.

* pybullet prints warnings from C to file descriptor 1. The library redirects nothing (a
  redirection of descriptor 1 is process-wide and swallowed other threads' output); the command
  line points descriptor 1 at stderr while a command runs, so ``--json`` output is pure JSON.
* Ctrl-C (SIGINT) during ``table-setting --out DIR`` ends with exit 130, one line on stderr and
  no traceback; the folder then holds a complete report.json marked interrupted beside exactly
  the pictures it lists, and the manifest lists exactly the files there.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import trimesh

from spatial_designators.outputs import MANIFEST_NAME

CLI = [sys.executable, "-m", "spatial_designators.cli"]
KITCHEN_WITH_PR2 = {"environment": "kitchen", "robot": {"type": "pr2", "base": [0.45, 0.6, 0.0]}}


def run(args, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, timeout=300, **kwargs)


@pytest.fixture(scope="module")
def stl_scene(tmp_path_factory) -> Path:
    """A scene with an object type from an ASCII STL file (pybullet prints a mesh warning)."""
    folder = tmp_path_factory.mktemp("stl")
    box = trimesh.creation.box((0.1, 0.1, 0.1))
    box.apply_translation((0.0, 0.0, 0.05))
    (folder / "box.stl").write_text(trimesh.exchange.stl.export_stl_ascii(box))
    scene = {
        "environment": "kitchen",
        "object_types": {"abox": {"mesh": "box.stl"}},
        "objects": [
            {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
            {"name": "abox-1", "type": "abox", "position": [-1.2, 2.2]},
        ],
    }
    path = folder / "scene.json"
    path.write_text(json.dumps(scene))
    return path


THREAD_SCRIPT = f"""
import threading
from spatial_designators.world import load_scene

stop = threading.Event()
total = []

def chatter():
    i = 0
    while not stop.is_set():
        print(f"chatter-{{i}};", flush=True)
        i += 1
    total.append(i)

thread = threading.Thread(target=chatter)
thread.start()
for _ in range(3):
    load_scene({KITCHEN_WITH_PR2!r}).close()
stop.set()
thread.join()
print(f"total {{total[0]}}", flush=True)
"""


def test_a_thread_printing_while_worlds_load_loses_no_lines():
    """Loading worlds redirects nothing: every line another thread prints reaches stdout."""
    result = run([sys.executable, "-c", THREAD_SCRIPT])
    assert result.returncode == 0, result.stderr[-2000:]
    total = int(re.search(r"^total (\d+)$", result.stdout, flags=re.M)[1])
    printed = {int(n) for n in re.findall(r"chatter-(\d+);", result.stdout)}
    assert total > 0
    assert printed == set(range(total)), f"{total - len(printed)} of {total} lines lost"


def test_resolve_json_is_pure_json_with_an_ascii_stl_type(stl_scene):
    """pybullet's mesh warning goes to stderr; stdout parses as JSON."""
    result = run([*CLI, "resolve", str(stl_scene), "((near plate-1) (for fork-1))", "--json"])
    assert result.returncode == 0, result.stderr[-2000:]
    assert "b3Warning" not in result.stdout
    assert json.loads(result.stdout)["solutions"]
    assert "box.stl" in result.stderr  # the warning is kept, on stderr


def test_every_command_keeps_native_messages_off_stdout(stl_scene, tmp_path):
    result = run([*CLI, "inspect", str(stl_scene), "--json"])
    assert result.returncode == 0, result.stderr[-2000:]
    assert {o["name"] for o in json.loads(result.stdout)["objects"]} == {"plate-1", "abox-1"}
    out = tmp_path / "near.png"
    result = run([*CLI, "costmap", str(stl_scene), "((near plate-1) (for fork-1))", "--out", out])
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout == f"wrote {out}\n"
    result = run([*CLI, "table-setting", "--sets", "1", "--json"])  # the PR2 warns a lot
    assert result.returncode == 0, result.stderr[-2000:]
    assert "b3Warning" in result.stderr
    assert json.loads(result.stdout)["success"] is True


NATIVE_SCRIPT = """
import ctypes, os, sys
from spatial_designators.outputs import native_output_to_stderr

libc = ctypes.CDLL(None)
with native_output_to_stderr():
    print("python line")
    libc.printf(b"buffered native line\\n")  # C stdio, buffered: flushed to stderr at the end
    os.write(1, b"raw native line\\n")
print("after the block")
"""


def test_native_output_to_stderr_splits_the_streams():
    result = run([sys.executable, "-c", NATIVE_SCRIPT])
    assert result.returncode == 0, result.stderr
    assert result.stdout == "python line\nafter the block\n"
    assert "buffered native line" in result.stderr and "raw native line" in result.stderr


def costmap_pictures(folder: Path) -> list[str]:
    if not folder.is_dir():
        return []
    return [n for n in os.listdir(folder) if n.startswith("costmap_") and n.endswith(".png")]


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_during_table_setting_leaves_a_consistent_folder(tmp_path):
    """SIGINT after some pictures appear: exit 130, one line, no traceback, a whole folder."""
    out = tmp_path / "out"
    child = subprocess.Popen(
        [*CLI, "table-setting", "--sets", "4", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    early: list[str] = []
    try:
        # each "[ k/16]" progress line comes after that object's stage picture was written:
        # read them (no polling, no sleeps) until three objects are done, then interrupt
        assert child.stderr is not None
        for line in child.stderr:
            early.append(line)
            if sum(1 for n in early if n.startswith("[")) >= 3:
                break
        assert child.poll() is None, "the run ended before it could be interrupted"
        assert len(costmap_pictures(out)) >= 3
        child.send_signal(signal.SIGINT)
        stdout, rest = child.communicate(timeout=300)
        stderr = "".join(early) + rest
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr
    assert stdout == ""
    lines = stderr.splitlines()
    assert [n for n in lines if "interrupted" in n] == [lines[-1]]
    assert lines[-1].startswith("spatial-designators: interrupted")
    report = json.loads((out / "report.json").read_text())
    assert report["interrupted"] is True and report["success"] is False
    assert len(report["files"]) >= 3
    assert set(os.listdir(out)) == {MANIFEST_NAME, "report.json", *report["files"]}
    manifest = json.loads((out / MANIFEST_NAME).read_text())
    assert set(manifest["files"]) == {"report.json", *report["files"]}
    assert len(report["placements"]) <= len(report["files"])
    for name in report["files"]:
        assert (out / name).read_bytes().startswith(b"\x89PNG")
