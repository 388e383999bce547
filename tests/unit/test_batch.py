"""spatial_designators.batch: job lines, the pool and Ray backends, RESULTS files, the command.

The batch tests run a few small jobs (tenths of a second each); every process pool costs a
worker start-up (~1 s), so the pool runs are few and shared through module fixtures. The
signal tests run the real command in a process of its own (its own session, as a terminal's
job) and wait for events (a result line, a process gone) within generous bounds; none asserts
a duration.
"""

from __future__ import annotations

import contextlib
import dataclasses
import errno
import hashlib
import io
import json
import multiprocessing
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from collections import Counter
from pathlib import Path

import pytest

import spatial_designators.batch as batch
from spatial_designators import __version__
from spatial_designators.batch import (
    ArrangementTask,
    DesignatorTask,
    InvalidRayAddressError,
    Job,
    JobLineError,
    JobResult,
    JobsFileError,
    RayConnectError,
    ResultsFile,
    ResultsFileError,
    SceneRef,
    StaleResultError,
    TableSettingTask,
    WorldCache,
    iter_results,
    parse_job,
    pool,
    ray_backend,
    read_jobs,
    run_batch,
    run_job,
)
from spatial_designators.batch import jobs as jobs_module
from spatial_designators.batch.cli import run_batch_file
from spatial_designators.batch.jobs import load_line
from spatial_designators.batch.progress import Progress
from spatial_designators.batch.run import MAX_WORKERS_PER_CPU, default_workers
from spatial_designators.batch.worker import CRASH_MESSAGE
from spatial_designators.cli import build_parser, main
from spatial_designators.errors import (
    DesignatorResolutionError,
    InvalidInputError,
    SpatialDesignatorError,
)

#: The test scene: the built-in kitchen with a plate and a mug (not the README's objects).
SCENE = {
    "environment": "kitchen",
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-0.9, 2.2]},
        {"name": "mug-1", "type": "mug", "position": [-1.1, 1.0]},
    ],
}
#: Another scene, inline in the job lines: a bowl and a cup on the island.
OTHER = {
    "environment": "kitchen",
    "objects": [
        {"name": "bowl-1", "type": "bowl", "position": [-0.95, 1.4]},
        {"name": "cup-1", "type": "cup", "position": [-1.1, 2.5]},
    ],
}
FORK = "((left-of plate-1) (near plate-1) (for fork-1))"
UNRESOLVABLE = "((right-of plate-1) (near plate-1) (for knife-1) (on sink_area_surface))"

JOBS = [
    {"scene": "scene.json", "designator": FORK, "seed": 3, "id": "fork"},
    {"scene": "scene.json", "designator": "((on kitchen_island_surface) (for bowl-2))", "n": 2},
    {"scene": "scene.json", "designator": UNRESOLVABLE, "seed": 1},
    {"scene": "scene.json", "designator": "((left-of plate-9) (for fork-1))"},
    {
        "scene": "scene.json",
        "arrangement": {
            "objects": {
                "cup-2": "((right-of plate-1) (behind plate-1) (near plate-1))",
                "fork-2": "((left-of plate-1) (near plate-1))",
            }
        },
        "seed": 2,
    },
    {"scene": "kitchen", "table_setting": {"sets": 1}, "seed": 7},
    {"scene": OTHER, "designator": "((right-of bowl-1) (near bowl-1) (for spoon-1))", "seed": 5},
    {"scene": "broken.json", "designator": FORK},
    {"scene": "scene.json", "designator": FORK, "seed": 3, "id": "fork"},  # line 1 again
    {"scene": "kitchen", "table_setting": {"sets": 2, "cup": "mug"}, "seed": 8},
    {"scene": "kitchen", "designator": "((on kitchen_island_surface) (for plate-1))", "n": 3},
]
#: The lines whose jobs fail: unresolvable, unknown reference, a scene file that is not JSON.
FAILING = {3, 4, 8}
#: The kitchen with the PR2, inline: the scene of the robot and signal tests.
ROBOT = {"environment": "kitchen", "robot": {"type": "pr2", "base": [0.45, 0.6, 0.0]}}


def write_jobs(folder: Path, jobs: list[dict] = JOBS, extra: str = "") -> Path:
    (folder / "scene.json").write_text(json.dumps(SCENE))
    (folder / "broken.json").write_text('{"environment": "kitchen", "objects": [')
    path = folder / "jobs.jsonl"
    path.write_text("".join(json.dumps(j) + "\n" for j in jobs) + extra)
    return path


def comparable(result: dict) -> str:
    """A result line without its timing, as canonical text."""
    return json.dumps({k: v for k, v in result.items() if k != "seconds"}, sort_keys=True)


def by_line(results) -> dict[int, str]:
    out = {}
    for r in results:
        data = r.to_json() if hasattr(r, "to_json") else r
        assert data["line"] not in out
        out[data["line"]] = comparable(data)
    return out


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("batch")
    write_jobs(folder)
    return folder


@pytest.fixture(scope="module")
def reference(folder) -> dict[int, str]:
    """Every job's result run inline (no worker process), by line."""
    with run_batch(read_jobs(folder / "jobs.jsonl"), backend="inline") as results:
        return by_line(results)


def run_command(*argv: str) -> int:
    """``spatial-designators -q batch ARGV`` in this process: the program's exit code."""
    return main(["-q", "batch", *argv])


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


# --- job lines -------------------------------------------------------------------------------


def test_a_job_line_becomes_a_job_with_its_defaults(folder):
    """Seed 0, n 1 and sampler auto by default; paths resolve against the JOBS folder."""
    job = parse_job({"scene": "scene.json", "designator": FORK}, line=4, base_dir=folder)
    assert job.line == 4 and job.seed == 0
    assert job.task == DesignatorTask(FORK, n=1, sampler="auto")
    scene_file = (folder / "scene.json").resolve()
    assert job.scene == SceneRef("file", str(scene_file), str(folder), sha256(scene_file))
    assert job.as_given() == {"scene": "scene.json", "designator": FORK}
    built_in = parse_job({"scene": "kitchen", "table_setting": {"sets": 2}}, line=1)
    assert built_in.scene.kind == "builtin"
    assert built_in.task == TableSettingTask(sets=2)
    inline = parse_job({"scene": OTHER, "designator": FORK, "seed": 9}, line=1)
    assert inline.scene.kind == "inline" and json.loads(inline.scene.value) == OTHER
    arranged = parse_job(JOBS[4], line=5, base_dir=folder)
    assert isinstance(arranged.task, ArrangementTask)
    assert [name for name, _ in arranged.task.objects] == ["cup-2", "fork-2"]


def test_a_jobs_identity_is_its_canonical_json():
    """Key order and spacing do not matter; any other difference does."""
    a = parse_job({"scene": "kitchen", "designator": FORK, "seed": 1}, line=1)
    text = '{ "seed": 1,  "designator": "DESIGNATOR", "scene": "kitchen"}'
    b = parse_job(json.loads(text.replace("DESIGNATOR", FORK)), line=2)
    c = parse_job({"scene": "kitchen", "designator": FORK, "seed": 2}, line=3)
    assert a.key == b.key != c.key
    assert a.given != b.given  # each keeps its own order for its result's "job"


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("[1, 2]", "a job is a JSON object"),
        ('{"scene": "kitchen", "designator": "((on x))", "sed": 1}', "unknown key 'sed'"),
        ('{"scene": "kitchen"}', "exactly one of designator, arrangement, table_setting"),
        (
            '{"scene": "kitchen", "designator": "((on x))", "table_setting": {}}',
            "got designator and table_setting",
        ),
        ('{"designator": "((on x))"}', 'missing key "scene"'),
        ('{"scene": "nowhere.json", "designator": "((on x))"}', "scene file 'nowhere.json'"),
        ('{"scene": 3, "designator": "((on x))"}', "scene must be"),
        ('{"scene": "kitchen", "designator": "((on x))", "seed": -1}', "seed must be"),
        ('{"scene": "kitchen", "designator": "((on x))", "seed": 1.5}', "seed must be"),
        ('{"scene": "kitchen", "designator": "((on x))", "seed": true}', "seed must be"),
        ('{"scene": "kitchen", "designator": "((on x)", "seed": 1}', "designator"),
        ('{"scene": "kitchen", "designator": "()"}', "designator is empty"),
        ('{"scene": "kitchen", "designator": 7}', "designator must be designator text"),
        ('{"scene": "kitchen", "designator": "((on x))", "n": 0}', "n must be"),
        ('{"scene": "kitchen", "designator": "((on x))", "sampler": "best"}', "sampler must"),
        ('{"scene": "kitchen", "designator": "((on x))", "id": [1]}', "id must be"),
        ('{"scene": "kitchen", "table_setting": {"sets": 9}}', "sets must be"),
        ('{"scene": "kitchen", "table_setting": {"set": 2}}', "unknown key 'set'"),
        ('{"scene": "kitchen", "table_setting": {"sets": 1}, "n": 2}', "for designator jobs"),
        ('{"scene": "kitchen", "table_setting": {"cup": "glass"}}', "cup_type must be"),
        ('{"scene": "kitchen", "arrangement": {"plate-1": "((on x))"}}', "unknown key 'plate-1'"),
        ('{"scene": "kitchen", "arrangement": {"objects": {}}}', "is empty"),
        ('{"scene": "kitchen", "arrangement": {"objects": {"a": 1}}}', "must be designator text"),
        ('{"scene": "kitchen", "designator": "((on x))", "seed": 1, "seed": 2}', "given twice"),
        ('{"scene": "kitchen", "designator": "((on x))", "seed": NaN}', "NaN"),
        ('{"scene": "kitchen", "designator": "((on x))", "seed": 1' + "0" * 200 + "}", "number"),
        ('{"scene": "kitchen", "designator": "((on x))"', "invalid JSON"),
        ('{"scene": ' + "[" * 30 + "]" * 30 + "}", "nested deeper"),
        ("[" * 200_000 + "]" * 200_000, "nested deeper than 20 levels"),
        # 400 KB of escaped quotes, never closed: linear to read (it was quadratic)
        ('{"id": "' + '\\"' * 200_000, "invalid JSON: Unterminated string starting at column 8"),
        ('{"scene": "kitchen", "designator": "((on x))", "\\u001b[31m": 1}', "unknown key"),
    ],
)
def test_a_bad_job_line_names_its_line_number(tmp_path, line, message):
    path = write_jobs(tmp_path, JOBS[:2], extra="\n" + line + "\n")  # two jobs, a blank line
    with pytest.raises(JobLineError) as info:
        read_jobs(path)
    assert info.value.line == 4
    assert str(info.value).startswith(f"{path} line 4: ")
    assert message in str(info.value)
    assert "at at" not in str(info.value) and "\x1b" not in str(info.value)
    assert len(str(info.value)) < 2500  # a huge line is not echoed whole


def test_reading_a_line_is_linear_in_its_length():
    """The depth is measured on the parsed value; 1 MB of escapes is read in one pass."""
    assert jobs_module.nesting({"a": [1, {"b": []}]}) == 4 and jobs_module.nesting(7) == 0
    with pytest.raises(ValueError, match=r"Unterminated string starting at column 8$"):
        load_line('{"id": "' + '\\"' * 500_000)
    assert load_line('{"a": [[[]]]}') == {"a": [[[]]]}


def test_a_jobs_file_that_is_not_a_regular_file_is_refused_without_reading_it(tmp_path, capsys):
    """A folder, a FIFO (never waited on), a device (never read: /dev/zero is endless)."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    cases = {
        tmp_path / "missing.jsonl": "not found",
        tmp_path: "is a folder",
        fifo: "is not a regular file (a FIFO)",
        Path("/dev/zero"): "is not a regular file (a device)",
    }
    for path, message in cases.items():
        with pytest.raises(JobsFileError, match=re.escape(message)) as info:
            read_jobs(path)
        assert str(info.value).startswith(f"JOBS file '{path}' ")
    out = tmp_path / "results.jsonl"
    assert run_command("/dev/zero", "--out", str(out)) == 2
    assert "JOBS file '/dev/zero' is not a regular file" in capsys.readouterr().err
    assert not out.exists()


def test_a_line_longer_than_the_limit_is_refused_by_number(tmp_path, monkeypatch):
    monkeypatch.setattr(jobs_module, "MAX_LINE_BYTES", 1000)
    path = write_jobs(tmp_path, JOBS[:2], extra=json.dumps({"id": "x" * 2000}) + "\n")
    with pytest.raises(JobLineError, match="line 3: longer than 1000 bytes"):
        read_jobs(path)
    out = tmp_path / "results.jsonl"  # RESULTS: such a line is no result line of ours
    out.write_text("x" * 2000 + "\n")
    with pytest.raises(ResultsFileError, match="is not a results file"):
        ResultsFile.open(out)


def test_a_scene_path_that_cannot_be_used_is_its_lines_error(tmp_path, monkeypatch, capsys):
    """Too long, a folder, a NUL, unreadable: a JobLineError naming the line, never OSError."""
    (tmp_path / "afolder").mkdir()
    (tmp_path / "scene.json").write_text(json.dumps(SCENE))
    cases = {
        "x" * 5000 + ".json": "cannot be read: the path is too long",
        "afolder": "is a folder",
        "a\x00b.json": "the path holds a NUL character",
        "\x1b[2J.json": "not found",
    }
    for scene, message in cases.items():
        job = {"scene": scene, "designator": "((on kitchen_island_surface))"}
        with pytest.raises(JobLineError, match=message) as info:
            parse_job(job, line=3, base_dir=tmp_path)
        assert info.value.line == 3 and len(str(info.value)) < 1000
        assert "\x1b" not in str(info.value) and "\x00" not in str(info.value)
    path = tmp_path / "jobs.jsonl"
    path.write_text(json.dumps({"scene": "afolder", "designator": "((on x))"}) + "\n")
    assert run_command(str(path), "--out", str(tmp_path / "r.jsonl")) == 2
    assert "jobs.jsonl line 1: scene 'afolder' is a folder" in capsys.readouterr().err

    def unreadable(path):
        raise PermissionError(errno.EACCES, "Permission denied", str(path))

    monkeypatch.setattr(jobs_module, "file_sha256", unreadable)
    with pytest.raises(JobLineError, match=r"'scene\.json' cannot be read: Permission denied"):
        parse_job({"scene": "scene.json", "designator": FORK}, line=1, base_dir=tmp_path)


def test_control_characters_in_names_are_escaped_in_messages(tmp_path):
    path = tmp_path / "jobs\x1b[31m.jsonl"
    path.write_text('{"scene": "kitchen", "designator": "((on x))", "\\u0007bell": 1}\n')
    with pytest.raises(JobLineError) as info:
        read_jobs(path)
    text = str(info.value)
    assert "\x1b" not in text and "\x07" not in text
    assert "jobs\\x1b[31m.jsonl line 1: unknown key '\\x07bell'" in text


def test_a_jobs_file_that_is_not_utf8_names_the_line(tmp_path):
    path = tmp_path / "jobs.jsonl"
    path.write_bytes(b'{"scene": "kitchen", "designator": "((on x))"}\n{"scene": "k\xe9"}\n')
    with pytest.raises(JobLineError, match="line 2: not UTF-8"):
        read_jobs(path)


def test_a_bad_job_line_exits_2_before_anything_runs_or_is_written(tmp_path, capsys):
    path = write_jobs(tmp_path, JOBS[:3], extra='{"scene": "kitchen", "designatr": "((on x))"}\n')
    out = tmp_path / "results.jsonl"
    assert run_command(str(path), "--out", str(out)) == 2
    assert "jobs.jsonl line 4: unknown key 'designatr'" in capsys.readouterr().err
    assert not out.exists()


# --- workers ---------------------------------------------------------------------------------


def test_a_reused_world_gives_the_results_of_a_fresh_one(folder):
    """Job A, then B (a table setting, which changes its world), then A again in one cache."""
    jobs = read_jobs(folder / "jobs.jsonl")
    fork, table, plates = jobs[0], jobs[5], jobs[10]
    with WorldCache() as cache:
        first = [run_job(j, cache).outcome for j in (table, plates, fork)]
        again = [run_job(j, cache).outcome for j in (plates, table, fork, table)]
        assert cache.loads == 2  # the kitchen and scene.json, each loaded once
    assert len(cache) == 0  # closed
    assert again == [first[1], first[0], first[2], first[0]]
    assert first[0].error is None and len(first[0].solutions) == 4
    with WorldCache(max_worlds=1) as small:  # evicting and reloading changes nothing either
        assert [run_job(j, small).outcome for j in (fork, table, fork)] == [
            first[2],
            first[0],
            first[2],
        ]
        assert small.loads == 3 and len(small) == 1


def test_a_reused_robot_world_gives_the_results_of_fresh_ones():
    """With the PR2: a table setting (it moves the robot), a reach designator, the table again."""
    table = parse_job({"scene": ROBOT, "table_setting": {"sets": 1}, "seed": 4}, line=1)
    reach = "((on kitchen_island_surface) (for cup-1) (reachable-by pr2))"
    designator = parse_job({"scene": ROBOT, "designator": reach, "seed": 2}, line=2)
    fresh = []
    for job in (table, designator):
        with WorldCache() as cache:
            fresh.append(run_job(job, cache).outcome)
    with WorldCache() as cache:
        reused = [run_job(j, cache).outcome for j in (table, designator, table)]
        assert cache.loads == 1
    assert reused == [fresh[0], fresh[1], fresh[0]]
    assert fresh[0].error is None and len(fresh[0].solutions) == 4
    assert fresh[1].error is None and {"base", "arm"} <= set(fresh[1].solutions[0])


def test_results_are_the_same_for_any_worker_count(folder, reference):
    """Inline, one worker and two workers give the same results (all but the seconds)."""
    jobs = read_jobs(folder / "jobs.jsonl")
    before = set(multiprocessing.active_children())
    for workers in (1, 2):
        with run_batch(jobs, workers=workers, native_output="devnull") as results:
            assert results.workers == workers
            assert by_line(results) == reference
    assert set(reference) == set(range(1, len(JOBS) + 1))
    assert reference[1] == reference[9].replace('"line": 9', '"line": 1')  # identical lines
    assert set(multiprocessing.active_children()) <= before  # the workers are gone


def test_a_failing_job_is_a_result_line_and_the_batch_goes_on(reference, folder):
    results = {line: json.loads(text) for line, text in reference.items()}
    assert {line for line, r in results.items() if r["error"] is not None} == FAILING
    unresolvable, unknown, broken = results[3], results[4], results[8]
    assert unresolvable["diagnostics"]["error_type"] == "DesignatorResolutionError"
    assert "unable to resolve designator" in unresolvable["error"]
    assert "plate-9" in unknown["error"] and "plate-1" in unknown["error"]  # did you mean
    assert broken["error"].startswith("scene ") and "broken.json" in broken["error"]
    assert all(r["solutions"] == [] for r in (unresolvable, unknown, broken))
    fork = results[1]
    assert fork["job"] == JOBS[0] and fork["line"] == 1 and fork["version"] == "0.2.0"
    scene_file = (folder / "scene.json").resolve()
    assert fork["scene"] == {"kind": "file", "path": str(scene_file), "sha256": sha256(scene_file)}
    assert results[6]["scene"] == {"kind": "builtin", "name": "kitchen"}
    assert results[7]["scene"] == {"kind": "inline", "base_dir": str(folder.resolve())}
    (solution,) = fork["solutions"]
    assert set(solution) == {"position", "orientation", "yaw", "support"}
    assert solution["support"] == "kitchen_island_surface"
    assert fork["diagnostics"]["found"] == 1
    assert len(results[2]["solutions"]) == 2 and len(results[11]["solutions"]) == 3
    cup, fork2 = results[5]["solutions"]
    assert (cup["object"], fork2["object"]) == ("cup-2", "fork-2")
    laid = results[6]["solutions"]
    assert [s["object"] for s in laid] == ["plate-1", "cup-1", "fork-1", "knife-1"]
    assert all(s["stable"] and s["support"] == "kitchen_island_surface" for s in laid)
    assert len(results[10]["solutions"]) == 8 and results[10]["error"] is None


def test_every_number_is_rounded_as_in_report_json(reference):
    for text in reference.values():
        for s in json.loads(text)["solutions"]:
            assert all(round(v, 4) == v for v in s["position"])
            assert (
                all(round(v, 6) == v for v in s["orientation"]) and round(s["yaw"], 6) == s["yaw"]
            )


def test_more_workers_than_four_per_cpu_are_refused(tmp_path, capsys):
    too_many = MAX_WORKERS_PER_CPU * default_workers() + 1
    jobs = [{"scene": "kitchen", "designator": "((on kitchen_island_surface))"}]
    with pytest.raises(InvalidInputError, match=f"workers must be at most {too_many - 1} "):
        run_batch(jobs, workers=too_many)
    path = write_jobs(tmp_path, [JOBS[1]])
    out = tmp_path / "results.jsonl"
    assert run_command(str(path), "--out", str(out), "--workers", str(too_many)) == 2
    assert "per CPU" in capsys.readouterr().err and not out.exists()


# --- RESULTS ---------------------------------------------------------------------------------


def test_the_command_writes_one_line_per_job_and_resumes(folder, reference, tmp_path):
    """A RESULTS with the first k results (and a torn line): only the rest run, once each."""
    out = tmp_path / "results.jsonl"
    full = [json.loads(t) for _, t in sorted(reference.items())]
    full = [{"job": r.pop("job"), **r, "seconds": 0.5} for r in full]  # "job" first, as written
    k = 4
    torn = json.dumps(full[k])[:50]  # a crash mid-write
    out.write_text("".join(json.dumps(r) + "\n" for r in full[:k]) + torn)
    ran = []
    code = run_batch_file(
        folder / "jobs.jsonl", out, workers=2, quiet=True, on_result=lambda r: ran.append(r.job)
    )
    assert code == 3  # three jobs fail
    assert sorted(j.line for j in ran) == list(range(k + 1, len(JOBS) + 1))
    lines = out.read_text().splitlines()
    assert len(lines) == len(JOBS) and out.read_text().endswith("\n")
    assert by_line(json.loads(line) for line in lines) == reference
    # all done: nothing runs, the file is unchanged, the exit code still says jobs failed
    before = out.read_bytes()
    assert run_command(str(folder / "jobs.jsonl"), "--out", str(out)) == 3
    assert out.read_bytes() == before
    assert [r["line"] for r in iter_results(out)] == [json.loads(x)["line"] for x in lines]


def test_two_identical_job_lines_are_two_jobs(tmp_path):
    jobs = [JOBS[0], JOBS[0], JOBS[1]]
    path = write_jobs(tmp_path, jobs)
    out = tmp_path / "results.jsonl"
    first = next(iter_lines_of(path, out, limit=1))
    out.write_text(json.dumps(first) + "\n")  # one of the two identical jobs is done
    with ResultsFile.open(out) as results:
        claimed = [results.claim(j) for j in read_jobs(path)]
    assert claimed == [False, None, None]


def iter_lines_of(path: Path, out: Path, limit: int):
    with run_batch(read_jobs(path), backend="inline") as results:
        for i, r in enumerate(results):
            if i == limit:
                return
            yield r.to_json()


def test_a_file_that_is_not_a_results_file_is_never_clobbered(folder, tmp_path, capsys):
    jobs = write_jobs(tmp_path, [JOBS[1]])
    deep = "[" * 200_000 + "]" * 200_000 + "\n"  # deeper than Python's recursion limit
    for text in ("my notes\nabout the kitchen\n", "no newline at the end", '{"a": 1}\n', deep):
        out = tmp_path / "results.jsonl"
        out.write_text(text)
        assert run_command(str(jobs), "--out", str(out)) == 2
        assert "is not a results file" in capsys.readouterr().err
        assert out.read_text() == text
    assert run_command(str(jobs), "--out", str(jobs)) == 2  # the JOBS file itself
    assert "is the JOBS file itself" in capsys.readouterr().err
    assert run_command(str(jobs), "--out", str(out), "--force", "--workers", "1") == 0
    (line,) = out.read_text().splitlines()
    assert json.loads(line)["job"] == JOBS[1]


def test_an_out_that_is_not_a_regular_file_is_refused_before_anything_runs(tmp_path, capsys):
    jobs = write_jobs(tmp_path, [JOBS[1]])
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    cases = {
        "/dev/null": "'/dev/null' is not a regular file (a device)",
        str(fifo): "is not a regular file (a FIFO)",
        str(tmp_path): "is a folder",
        str(tmp_path / "nowhere" / "r.jsonl"): "does not exist",
    }
    for out, message in cases.items():
        assert run_command(str(jobs), "--out", out) == 2
        assert message in capsys.readouterr().err
        with pytest.raises(ResultsFileError, match=re.escape(message)):
            ResultsFile.open(out)


def result_lines(reference, lines=(1, 2, 3)) -> list[str]:
    """Result lines as the command writes them (compact, ``job`` first)."""
    out = []
    for n in lines:
        result = json.loads(reference[n])
        line = {"job": result.pop("job"), **result, "seconds": 0.5}
        out.append(json.dumps(line, separators=(",", ":")))
    return out


def test_a_torn_result_line_is_named_and_the_good_results_are_kept(reference, tmp_path):
    """A result line cut short inside RESULTS is named to delete; --force is never the remedy."""
    a, b, c = result_lines(reference)
    out = tmp_path / "results.jsonl"
    for text, bad in (
        (f"{a}\n{b[:40]}\n{c}\n", "line 2 is a broken result line"),
        (f"{a}\n{b[:3]}{c}\n", "line 2 is a broken result line"),  # files joined
        (f"{a[:30]}\n{b}\n{c[:9]}\n", "lines 1, 3 are broken"),
    ):
        out.write_text(text)
        with pytest.raises(ResultsFileError, match=bad) as info:
            ResultsFile.open(out)
        assert "sed -i '" in str(info.value) and "--force" not in str(info.value)
        assert out.read_text() == text  # never changed
    for tail in ('{"jo', "{", b[:7], b[:200]):  # a torn last line of any length is cut
        out.write_text(f"{a}\n{tail}")
        with ResultsFile.open(out) as results:
            assert results.repaired and results.recorded == 1
        assert out.read_text() == f"{a}\n"


def test_a_result_of_a_worker_that_died_does_not_count_as_done(folder, tmp_path):
    """Its job runs again; the new result then counts, the dead one stays skipped."""
    path = write_jobs(tmp_path, [JOBS[1]])
    (job,) = read_jobs(path)
    died = JobResult(job, (), CRASH_MESSAGE, {"error_type": "WorkerDied"}, 0.0, __version__)
    out = tmp_path / "results.jsonl"
    out.write_text(json.dumps(died.to_json()) + "\n")
    with ResultsFile.open(out) as results:
        assert results.recorded == 1 and results.died == 1
        assert results.claim(job) is None and results.unclaimed() == 0
        solution = {"position": [0.0, 0.0, 0.9], "orientation": [0, 0, 0, 1], "yaw": 0.0}
        results.append(JobResult(job, (solution,), None, {}, 0.1, __version__))
    with ResultsFile.open(out) as results:
        assert results.died == 1 and results.claim(job) is False


def test_resuming_never_reuses_a_result_computed_from_another_scene(tmp_path, capsys):
    """Same job line, but another folder's scene.json, an edited one, or another version."""
    a, b = tmp_path / "a", tmp_path / "b"
    line = {"scene": "scene.json", "designator": "((on kitchen_island_surface) (for cup-9))"}
    for folder, x in ((a, -0.9), (b, -1.1)):
        folder.mkdir()
        scene = {"environment": "kitchen", "objects": [{"name": "plate-1", "type": "plate"}]}
        scene["objects"][0]["position"] = [x, 1.5]
        (folder / "scene.json").write_text(json.dumps(scene))
        (folder / "jobs.jsonl").write_text(json.dumps(line) + "\n")
    (job_a,) = read_jobs(a / "jobs.jsonl")
    with run_batch([job_a], backend="inline") as results:
        (result,) = results
    record = result.to_json()
    scene_a = (a / "scene.json").resolve()
    assert record["scene"] == {"kind": "file", "path": str(scene_a), "sha256": sha256(scene_a)}
    out = tmp_path / "results.jsonl"
    out.write_text(json.dumps(record) + "\n")
    with ResultsFile.open(out) as results:  # the same scene: reused
        assert results.claim(job_a) is False
    before = out.read_bytes()
    assert run_command(str(b / "jobs.jsonl"), "--out", str(out)) == 2  # B's scene.json
    err = capsys.readouterr().err
    assert (
        f"line 1 holds a result of the job on line 1 computed from the scene file {scene_a}" in err
    )
    assert "another --out, or --force" in err and out.read_bytes() == before
    original = (a / "scene.json").read_text()
    (a / "scene.json").write_text(original.replace("-0.9", "-0.95"))  # edited since
    (job_edited,) = read_jobs(a / "jobs.jsonl")
    with ResultsFile.open(out) as results, pytest.raises(StaleResultError, match="changed since"):
        results.claim(job_edited)
    for changed, reason in (({"version": "0.1.0"}, "by spatial_designators 0.1.0"), ({}, "")):
        stale = {**record, **changed}
        if not changed:  # written before results recorded their scene
            del stale["scene"]
            reason = "without a record of its scene"
        out.write_text(json.dumps(stale) + "\n")
        with ResultsFile.open(out) as results, pytest.raises(StaleResultError) as info:
            results.claim(job_a)
        assert reason in str(info.value) and info.value.job_line == 1
        assert info.value.result_line == 1


def test_a_scene_file_changed_after_the_jobs_were_read_is_that_jobs_error(tmp_path):
    path = write_jobs(tmp_path, [JOBS[1]])
    (job,) = read_jobs(path)
    (tmp_path / "scene.json").write_text(json.dumps(OTHER))
    with WorldCache() as cache:
        outcome = run_job(job, cache).outcome
        assert cache.loads == 0
    assert "changed after the jobs were read" in outcome.error and outcome.solutions == []


def test_a_results_file_in_use_by_another_batch_is_refused(tmp_path):
    out = tmp_path / "results.jsonl"
    with ResultsFile.open(out), pytest.raises(ResultsFileError, match="another batch"):
        ResultsFile.open(out)
    with ResultsFile.open(out) as again:  # released when closed
        assert again.recorded == 0 and again.lock_warning is None


def test_a_file_system_without_locks_is_written_unlocked_with_a_warning(tmp_path, monkeypatch):
    import fcntl

    def no_locks(fd, operation):
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(fcntl, "flock", no_locks)
    out = tmp_path / "results.jsonl"
    with ResultsFile.open(out) as results:
        assert "does not support locks" in results.lock_warning
    jobs = tmp_path / "jobs.jsonl"
    jobs.write_text("\n")  # no job: nothing runs
    stream = io.StringIO()
    assert run_batch_file(jobs, out, stderr=stream) == 0
    assert stream.getvalue().startswith(
        f"spatial-designators: warning: cannot lock '{out}' (No locks available: the file "
        "system does not support locks); writing it unlocked"
    )


def test_ctrl_c_in_the_loop_stops_the_workers_and_leaves_whole_lines(folder, reference, tmp_path):
    out = tmp_path / "results.jsonl"
    seen = []

    def interrupt(result):
        seen.append(result)
        if len(seen) == 2:
            raise KeyboardInterrupt

    before = set(multiprocessing.active_children())
    with pytest.raises(KeyboardInterrupt):
        run_batch_file(folder / "jobs.jsonl", out, workers=2, quiet=True, on_result=interrupt)
    assert set(multiprocessing.active_children()) <= before  # the workers are gone
    data = out.read_bytes()
    assert data.endswith(b"\n") and len(data.splitlines()) == 2
    done = by_line(json.loads(line) for line in data.splitlines())
    assert all(reference[line] == text for line, text in done.items())
    assert run_batch_file(folder / "jobs.jsonl", out, workers=2, quiet=True) == 3
    assert by_line(iter_results(out)) == reference


# --- the command in a process of its own: signals ---------------------------------------------

needs_proc = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")


def start_command(path: Path, out: Path) -> subprocess.Popen[str]:
    """``python -m spatial_designators -q batch`` on 2 workers, in a session of its own."""
    command = [sys.executable, "-m", "spatial_designators", "-q", "batch", str(path)]
    command += ["--out", str(out), "--workers", "2"]
    return subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )


def processes() -> dict[int, tuple[int, int, str]]:
    """Every live process: pid -> (parent pid, process group, state letter)."""
    found = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                text = Path("/proc", entry, "stat").read_text()
            except OSError:
                continue
            fields = text[text.rindex(")") + 2 :].split()
            if fields[0] != "Z":  # a zombie has ended
                found[int(entry)] = (int(fields[1]), int(fields[2]), fields[0])
    return found


def cmdline(pid: int) -> str:
    try:
        return Path("/proc", str(pid), "cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def wait_for(condition, process: subprocess.Popen[str], what: str):
    """Poll ``condition`` until true; the command ending first fails (its jobs are finite, so
    the wait is bounded by their work, not by a clock)."""
    while not condition():
        assert process.poll() is None, f"the command ended before {what}"
        time.sleep(0.01)


def still_alive(pids, bound_s: float = 30.0) -> set[int]:
    """The processes of ``pids`` that are still alive after waiting up to ``bound_s``."""
    deadline = time.monotonic() + bound_s
    while True:
        left = set(pids) & set(processes())
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.05)


def stop(process: subprocess.Popen[str], others=()) -> None:
    """Kill what a failed test left running (the command's group and ``others``)."""
    for pid in set(others) & set(processes()):
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
    if process.poll() is None:
        with contextlib.suppress(OSError):
            os.killpg(process.pid, signal.SIGKILL)
        process.communicate()


def slow_jobs(folder: Path, sets: int, count: int = 10) -> Path:
    """Table settings with the PR2: long enough that a signal finds the batch running."""
    jobs = [{"scene": ROBOT, "table_setting": {"sets": sets}, "seed": s} for s in range(count)]
    return write_jobs(folder, jobs)


@needs_proc
def test_ctrl_c_at_a_terminal_stops_the_command_cleanly_and_it_resumes(tmp_path):
    """SIGINT to the process group, as a terminal sends it, once results are written."""
    path = slow_jobs(tmp_path, sets=2)
    out = tmp_path / "results.jsonl"
    process = start_command(path, out)
    try:
        wait_for(lambda: out.exists() and out.stat().st_size > 0, process, "first result")
        os.killpg(process.pid, signal.SIGINT)
        stdout, stderr = process.communicate(timeout=120)
        left = still_alive(p for p, (_, group, _) in processes().items() if group == process.pid)
    finally:
        stop(process)
    assert process.returncode == 130, stderr
    assert stdout == "" and "Traceback" not in stderr, stderr
    assert "spatial-designators: interrupted" in stderr
    assert not left, [cmdline(p) for p in left]  # no worker left behind
    data = out.read_bytes()
    assert data.endswith(b"\n")
    written = [json.loads(line) for line in data.splitlines()]
    assert 1 <= len(written) < 10
    assert run_batch_file(path, out, workers=2, quiet=True) == 0
    assert Counter(r["line"] for r in iter_results(out)) == Counter(range(1, 11))


@needs_proc
def test_sigterm_stops_the_command_as_ctrl_c_does(tmp_path):
    """SIGTERM to the command alone (``kill PID``): exit 143, whole lines, no worker left."""
    path = slow_jobs(tmp_path, sets=4)
    out = tmp_path / "results.jsonl"
    process = start_command(path, out)
    try:
        wait_for(lambda: out.exists() and out.stat().st_size > 0, process, "first result")
        workers = [p for p, (parent, _, _) in processes().items() if parent == process.pid]
        process.send_signal(signal.SIGTERM)
        stdout, stderr = process.communicate(timeout=120)
        left = still_alive(workers)
    finally:
        stop(process)
    assert process.returncode == 143, stderr
    assert stdout == "" and "Traceback" not in stderr, stderr
    assert "spatial-designators: terminated (SIGTERM)" in stderr
    assert workers and not left
    data = out.read_bytes()
    assert data.endswith(b"\n") and all(json.loads(line) for line in data.splitlines())


@needs_proc
def test_workers_do_not_outlive_a_killed_command(tmp_path):
    """SIGKILL leaves the parent no clean-up: its workers still end (they watch it)."""
    path = slow_jobs(tmp_path, sets=4)
    out = tmp_path / "results.jsonl"
    process = start_command(path, out)
    workers: list[int] = []
    try:
        wait_for(lambda: out.exists() and out.stat().st_size > 0, process, "first result")
        workers = [p for p, (parent, _, _) in processes().items() if parent == process.pid]
        assert any("spawn_main" in cmdline(p) for p in workers)
        process.kill()
        process.communicate(timeout=60)
        left = still_alive(workers)
    finally:
        stop(process, others=workers)
    assert not left, [cmdline(p) for p in left]


@needs_proc
def test_ctrl_c_while_the_workers_start_prints_no_fatal_error(tmp_path):
    """SIGINT to the group as soon as a worker process exists, before it got ready, and again."""
    path = slow_jobs(tmp_path, sets=1)
    out = tmp_path / "results.jsonl"
    process = start_command(path, out)

    def a_worker_starts() -> bool:
        kids = [p for p, (parent, _, _) in processes().items() if parent == process.pid]
        return any("spawn_main" in cmdline(p) for p in kids)

    try:
        wait_for(a_worker_starts, process, "worker process")
        time.sleep(0.15)  # into its imports (a SIGINT there used to print a traceback)
        for _ in range(6):  # a few, while the workers start: the parent ignores all but one
            os.killpg(process.pid, signal.SIGINT)
            time.sleep(0.08)
        stdout, stderr = process.communicate(timeout=120)
    finally:
        stop(process)
    # 130, or (a later SIGINT after the command had finished and restored Python's handler)
    # ended by SIGINT itself: what a shell shows as 130 as well
    assert process.returncode in (130, -signal.SIGINT), stderr
    assert "spatial-designators: interrupted" in stderr
    assert "Fatal Python error" not in stderr and "Traceback" not in stderr, stderr
    assert stdout == ""


@dataclasses.dataclass(frozen=True)
class StuckTask:
    """A task stuck in a long step that no SIGINT interrupts (as native code can be)."""

    folder: str
    kind = "table_setting"  # submitted first

    def run(self, world, seed):
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        Path(self.folder, "started").touch()
        time.sleep(20)
        Path(self.folder, "finished").touch()


def test_a_worker_stuck_in_a_long_step_is_killed_after_the_grace_period(
    folder, tmp_path, monkeypatch
):
    """Closing the results (as Ctrl-C does) waits STOP_GRACE_S for it, then kills it."""
    monkeypatch.setattr(pool, "STOP_GRACE_S", 0.5)
    jobs = read_jobs(folder / "jobs.jsonl")
    stuck = Job(98, '{"stuck": 1}', '{"stuck":1}', jobs[0].scene, StuckTask(str(tmp_path)), 0)
    before = set(multiprocessing.active_children())
    with run_batch([stuck, jobs[0]], workers=2, native_output="devnull") as results:
        first = next(results)
        deadline = time.monotonic() + 60
        while not (tmp_path / "started").exists():
            assert time.monotonic() < deadline, "the stuck job never started"
            time.sleep(0.01)
    assert first.job.line == 1
    assert set(multiprocessing.active_children()) <= before  # the stuck worker is gone
    assert not (tmp_path / "finished").exists()  # killed, not waited for


# --- a worker that dies ----------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class CrashTask:
    """A task that kills its worker process (a crash in native code, say)."""

    kind = "designator"

    def run(self, world, seed):
        os._exit(3)


def crash_jobs(folder: Path) -> list[Job]:
    """Jobs 1, 2, 7 of JOBS and one on line 99 that kills its worker, submitted early."""
    jobs = read_jobs(folder / "jobs.jsonl")
    crash = Job(99, '{"crash": 1}', '{"crash":1}', jobs[0].scene, CrashTask(), 0)
    return [crash, jobs[0], jobs[1], jobs[6]]


def check_crash_results(got: dict[int, JobResult], reference: dict[int, str]) -> None:
    assert set(got) == {1, 99, 2, 7}
    assert got[99].error == CRASH_MESSAGE
    assert got[99].diagnostics == {"error_type": "WorkerDied"}
    assert all(comparable(got[line].to_json()) == reference[line] for line in (1, 2, 7))


def test_a_job_that_kills_its_worker_is_its_own_error(folder, reference):
    with run_batch(crash_jobs(folder), workers=2, native_output="devnull") as results:
        check_crash_results({r.job.line: r for r in results}, reference)


# --- Ray -------------------------------------------------------------------------------------


def test_the_ray_backend_gives_the_same_results(folder, reference, tmp_path):
    """Ray actors on this machine (``ray.init(num_cpus=2)``): the pool's results, crashes too."""
    ray = pytest.importorskip("ray")
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])  # CrashTask in the actors
    start = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        with run_batch(read_jobs(folder / "jobs.jsonl"), workers=2, backend="ray") as results:
            assert by_line(results) == reference
        # the crash job and the job queued behind it on its actor: only the crash job fails
        with run_batch(crash_jobs(folder), workers=2, backend="ray") as results:
            check_crash_results({r.job.line: r for r in results}, reference)
        out = tmp_path / "results.jsonl"  # the command's --ray, in the session started above
        assert run_batch_file(folder / "jobs.jsonl", out, ray="auto", quiet=True) == 3
        assert by_line(iter_results(out)) == reference
    finally:
        ray.shutdown()
        ray.cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    print(f"ray backend: {time.perf_counter() - start:.1f} s")


def test_without_ray_the_ray_backend_says_how_to_install_it(monkeypatch, folder):
    import builtins

    from spatial_designators.batch import RayNotInstalledError

    real_import = builtins.__import__

    def no_ray(name, *args, **kwargs):
        if name == "ray" or name.startswith("ray."):
            raise ImportError("No module named 'ray'")
        return real_import(name, *args, **kwargs)

    monkeypatch.delitem(sys.modules, "ray", raising=False)
    monkeypatch.setattr(builtins, "__import__", no_ray)
    with pytest.raises(RayNotInstalledError, match=r"pip install \"spatial_designators\[ray\]\""):
        run_batch(read_jobs(folder / "jobs.jsonl"), backend="ray")
    assert issubclass(RayNotInstalledError, SpatialDesignatorError)


class FakeRay:
    """Just what :func:`ray_backend.connect` calls of ray, with ``init`` given."""

    def __init__(self, init) -> None:
        self._init = init
        self.shutdowns = 0

    def is_initialized(self) -> bool:
        return False

    def init(self, **options) -> None:
        self._init(options)

    def shutdown(self) -> None:
        self.shutdowns += 1


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_bad_ray_address_is_refused_before_anything_starts(tmp_path, capsys, monkeypatch):
    path = write_jobs(tmp_path, [JOBS[1]])
    out = tmp_path / "results.jsonl"
    for address in ("nonsense", "host:0", "host:70000", "http://host:80", ""):
        with pytest.raises(InvalidRayAddressError):
            ray_backend.check_address(address)
    assert run_command(str(path), "--out", str(out), "--ray", "nonsense") == 2
    assert "--ray must be auto, local, HOST:PORT or ray://HOST:PORT" in capsys.readouterr().err
    for good in ("auto", "local", "10.0.0.1:6379", "head-node:6379", "ray://head:10001", "[::1]:1"):
        assert ray_backend.check_address(good) == good
    # nothing listens there: refused at once, before RESULTS is created or a line printed
    calls = []
    monkeypatch.setattr(ray_backend, "import_ray", lambda: FakeRay(calls.append))
    stream = io.StringIO()
    port = free_port()
    with pytest.raises(RayConnectError, match=f"'127.0.0.1:{port}' \\(--ray\\): nothing answers"):
        run_batch_file(path, out, ray=f"127.0.0.1:{port}", stderr=stream)
    assert not out.exists() and stream.getvalue() == "" and calls == []
    assert run_command(str(path), "--out", str(out), "--ray", f"127.0.0.1:{port}") == 2


def test_connecting_to_ray_is_bounded_and_says_so_in_our_words(monkeypatch):
    """A port that listens but never answers as Ray does; "auto" without any cluster."""
    release = threading.Event()
    fake = FakeRay(lambda options: release.wait(60))
    monkeypatch.setattr(ray_backend, "import_ray", lambda: fake)
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()
        address = f"127.0.0.1:{server.getsockname()[1]}"
        try:
            with pytest.raises(RayConnectError, match=r"no connection within 0\.2 s"):
                ray_backend.connect(address, timeout_s=0.2)
        finally:
            release.set()

    def no_cluster(options):
        raise ConnectionError(
            "Could not find any running Ray instance. Please specify the one to connect to by "
            "setting `--address` flag or `RAY_ADDRESS` environment variable."
        )

    monkeypatch.setattr(ray_backend, "import_ray", lambda: FakeRay(no_cluster))
    with pytest.raises(RayConnectError) as info:
        ray_backend.connect("auto")
    assert "at 'auto' (--ray): no running Ray cluster found" in str(info.value)
    assert "--address" not in str(info.value)


# --- the command's pieces --------------------------------------------------------------------


def test_the_progress_line_counts_jobs_and_failures():
    stream = io.StringIO()
    progress = Progress(stream, total=5, done=2, failed=1)
    progress.update(failed=True)
    progress.finish("results in out.jsonl")
    first, last = stream.getvalue().splitlines()
    assert first.startswith("batch: 3/5 jobs, 2 failed, ")
    assert last.startswith("batch: 3/5 jobs, 2 failed, ") and last.endswith(
        "; results in out.jsonl"
    )


def test_the_progress_line_is_redrawn_in_place_on_a_terminal():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    stream = Tty()
    progress = Progress(stream, total=2)
    progress.update(failed=False)
    progress.finish()
    assert stream.getvalue().startswith("\rbatch: 1/2 jobs, 0 failed")
    assert stream.getvalue().count("\n") == 1


def test_the_batch_command_parses_its_options():
    parser = build_parser()
    args = parser.parse_args(["batch", "jobs.jsonl", "--out", "r.jsonl"])
    assert (args.jobs, args.out, args.workers, args.ray, args.force) == (
        "jobs.jsonl",
        "r.jsonl",
        None,
        None,
        False,
    )
    args = parser.parse_args(
        ["batch", "j", "--out", "r", "--workers", "3", "--ray", "auto", "--force"]
    )
    assert (args.workers, args.ray, args.force) == (3, "auto", True)
    with pytest.raises(SystemExit):
        parser.parse_args(["batch", "j", "--out", "r", "--workers", "0"])
    with pytest.raises(SystemExit):
        parser.parse_args(["batch", "j"])  # --out is required


def test_importing_the_batch_package_starts_nothing_heavy():
    """Neither the package nor the parser of every command loads the simulator or the pool."""
    code = (
        "import sys, spatial_designators.batch, spatial_designators.batch.cli; "
        "import spatial_designators.cli as cli; cli.build_parser(); "
        "heavy = ('pybullet', 'ray', 'pinocchio', 'multiprocessing', 'concurrent.futures', "
        "'spatial_designators.batch.pool'); "
        "print(sorted(m for m in heavy if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout == "[]\n" and result.stderr == ""


def test_every_public_name_of_the_package_imports():
    for name in batch.__all__:
        assert getattr(batch, name) is not None, name
    assert set(batch.__all__) <= set(dir(batch))
    with pytest.raises(AttributeError):
        batch.no_such_name  # noqa: B018


def test_run_batch_checks_its_arguments(folder):
    jobs = [{"scene": "kitchen", "designator": "((on kitchen_island_surface))"}]
    for bad in ({"workers": 0}, {"workers": True}, {"backend": "threads"}, {"max_worlds": 0}):
        with pytest.raises(InvalidInputError):
            run_batch(jobs, **bad)
    with pytest.raises(InvalidInputError, match="--ray must be"):
        run_batch(jobs, backend="ray", ray_address="nonsense")
    with pytest.raises(JobLineError, match="job line 2: unknown key 'x'"):
        run_batch([*jobs, {"scene": "kitchen", "x": 1}])
    assert list(run_batch([], workers=2)) == []


def test_designator_failures_keep_their_diagnostics(folder):
    (job,) = [parse_job(JOBS[2], line=1, base_dir=folder)]
    with WorldCache() as cache:
        outcome = run_job(job, cache).outcome
    assert outcome.diagnostics["error_type"] == DesignatorResolutionError.__name__
    assert {"candidates", "rejections", "reason", "notes"} <= set(outcome.diagnostics)
