"""spatial_designators.batch: job lines, the pool and Ray backends, RESULTS files, the command.

The batch tests run a few small jobs (tenths of a second each); every process pool costs a
worker start-up (~1 s), so the pool runs are few and shared through module fixtures.
"""

from __future__ import annotations

import argparse
import dataclasses
import io
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import time
from collections import Counter
from pathlib import Path

import pytest

from spatial_designators.batch import (
    ArrangementTask,
    DesignatorTask,
    Job,
    JobLineError,
    ResultsFile,
    ResultsFileError,
    SceneRef,
    TableSettingTask,
    WorldCache,
    iter_results,
    parse_job,
    read_jobs,
    run_batch,
    run_job,
)
from spatial_designators.batch.cli import add_batch_command, run_batch_file
from spatial_designators.batch.progress import Progress
from spatial_designators.errors import DesignatorResolutionError, SpatialDesignatorError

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


def batch_parser() -> argparse.ArgumentParser:
    """A parser like the program's, with only the batch command."""
    parser = argparse.ArgumentParser(prog="spatial-designators")
    parser.add_argument("-q", "--quiet", action="store_true")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    add_batch_command(sub, argparse.ArgumentDefaultsHelpFormatter)
    return parser


def cli_has_batch() -> bool:
    from spatial_designators import cli

    parser = cli.build_parser()
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return any("batch" in a.choices for a in subs)


def run_command(*argv: str) -> int:
    """``spatial-designators -q batch ARGV``: the program's main once it has the command."""
    if cli_has_batch():
        from spatial_designators.cli import main

        return main(["-q", "batch", *argv])
    args = batch_parser().parse_args(["-q", "batch", *argv])
    try:
        return args.handler(args)
    except SpatialDesignatorError as e:
        print(f"spatial-designators: error: {e}", file=sys.stderr)
        return 2


# --- job lines -------------------------------------------------------------------------------


def test_a_job_line_becomes_a_job_with_its_defaults(folder):
    """Seed 0, n 1 and sampler auto by default; paths resolve against the JOBS folder."""
    job = parse_job({"scene": "scene.json", "designator": FORK}, line=4, base_dir=folder)
    assert job.line == 4 and job.seed == 0
    assert job.task == DesignatorTask(FORK, n=1, sampler="auto")
    assert job.scene == SceneRef("file", str((folder / "scene.json").resolve()), str(folder))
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
    ],
)
def test_a_bad_job_line_names_its_line_number(tmp_path, line, message):
    path = write_jobs(tmp_path, JOBS[:2], extra="\n" + line + "\n")  # two jobs, a blank line
    with pytest.raises(JobLineError) as info:
        read_jobs(path)
    assert info.value.line == 4
    assert str(info.value).startswith(f"{path} line 4: ")
    assert message in str(info.value)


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


def test_a_failing_job_is_a_result_line_and_the_batch_goes_on(reference):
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
    results = ResultsFile.open(out)
    try:
        claimed = [results.claim(j) for j in read_jobs(path)]
    finally:
        results.close()
    assert claimed == [False, None, None]


def iter_lines_of(path: Path, out: Path, limit: int):
    with run_batch(read_jobs(path), backend="inline") as results:
        for i, r in enumerate(results):
            if i == limit:
                return
            yield r.to_json()


def test_a_file_that_is_not_a_results_file_is_never_clobbered(folder, tmp_path, capsys):
    jobs = write_jobs(tmp_path, [JOBS[1]])
    for text in ("my notes\nabout the kitchen\n", "no newline at the end", '{"a": 1}\n'):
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


def test_a_results_file_in_use_by_another_batch_is_refused(tmp_path):
    out = tmp_path / "results.jsonl"
    with ResultsFile.open(out), pytest.raises(ResultsFileError, match="another batch"):
        ResultsFile.open(out)
    with ResultsFile.open(out) as again:  # released when closed
        assert again.recorded == 0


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


SIGINT_SCRIPT = textwrap.dedent(
    """
    import argparse, sys
    from spatial_designators.batch.cli import add_batch_command
    parser = argparse.ArgumentParser()
    parser.add_argument("-q", "--quiet", action="store_true")
    add_batch_command(parser.add_subparsers(), argparse.HelpFormatter)
    args = parser.parse_args(sys.argv[1:])
    try:
        sys.exit(args.handler(args))
    except KeyboardInterrupt:
        sys.exit(130)
    """
)


def test_sigint_to_the_command_leaves_a_valid_results_file(tmp_path):
    """A real SIGINT once the first results are written: exit 130, whole lines, resumable."""
    robot = {"environment": "kitchen", "robot": {"type": "pr2", "base": [0.45, 0.6, 0.0]}}
    jobs = [{"scene": robot, "table_setting": {"sets": 1}, "seed": s} for s in range(10)]
    path = write_jobs(tmp_path, jobs)
    out = tmp_path / "results.jsonl"
    program = ["-m", "spatial_designators"] if cli_has_batch() else ["-c", SIGINT_SCRIPT]
    command = [sys.executable, *program, "-q", "batch", str(path), "--out", str(out)]
    command += ["--workers", "2"]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not (out.exists() and out.stat().st_size) and process.poll() is None:
            assert time.monotonic() < deadline, "no result within 120 s"
            time.sleep(0.02)
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:  # pragma: no cover - only on a failure above
            process.kill()
    assert process.returncode in (130, 0), err  # 0: it had finished anyway
    data = out.read_bytes()
    assert data.endswith(b"\n")
    written = [json.loads(line) for line in data.splitlines()]
    assert 1 <= len(written) <= len(jobs)
    assert run_batch_file(path, out, workers=2, quiet=True) == 0
    lines = Counter(r["line"] for r in iter_results(out))
    assert lines == Counter(range(1, len(jobs) + 1))


# --- a worker that dies ----------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class CrashTask:
    """A task that kills its worker process (a crash in native code, say)."""

    kind = "designator"

    def run(self, world, seed):
        os._exit(3)


def test_a_job_that_kills_its_worker_is_its_own_error(folder, reference):
    jobs = read_jobs(folder / "jobs.jsonl")
    crash = Job(99, '{"crash": 1}', '{"crash":1}', jobs[0].scene, CrashTask(), 0)
    chosen = [jobs[0], crash, jobs[1], jobs[6]]
    with run_batch(chosen, workers=2, native_output="devnull") as results:
        got = {r.job.line: r for r in results}
    assert set(got) == {1, 99, 2, 7}
    assert "worker process died" in got[99].error
    assert got[99].diagnostics == {"error_type": "WorkerDied"}
    assert all(comparable(got[line].to_json()) == reference[line] for line in (1, 2, 7))


# --- Ray -------------------------------------------------------------------------------------


def test_the_ray_backend_gives_the_same_results(folder, reference, tmp_path):
    """Ray actors on this machine (``ray.init(num_cpus=2)``): the pool's results."""
    ray = pytest.importorskip("ray")
    start = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        with run_batch(read_jobs(folder / "jobs.jsonl"), workers=2, backend="ray") as results:
            assert by_line(results) == reference
        out = tmp_path / "results.jsonl"  # the command's --ray, in the session started above
        assert run_batch_file(folder / "jobs.jsonl", out, ray="auto", quiet=True) == 3
        assert by_line(iter_results(out)) == reference
    finally:
        ray.shutdown()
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
    args = batch_parser().parse_args(["batch", "jobs.jsonl", "--out", "r.jsonl"])
    assert (args.jobs, args.out, args.workers, args.ray, args.force) == (
        "jobs.jsonl",
        "r.jsonl",
        None,
        None,
        False,
    )
    args = batch_parser().parse_args(
        ["batch", "j", "--out", "r", "--workers", "3", "--ray", "auto", "--force"]
    )
    assert (args.workers, args.ray, args.force) == (3, "auto", True)
    with pytest.raises(SystemExit):
        batch_parser().parse_args(["batch", "j", "--out", "r", "--workers", "0"])
    with pytest.raises(SystemExit):
        batch_parser().parse_args(["batch", "j"])  # --out is required


def test_importing_the_batch_package_starts_nothing_heavy():
    code = (
        "import sys, spatial_designators.batch, spatial_designators.batch.cli; "
        "print(sorted(m for m in ('pybullet', 'ray', 'pinocchio') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout == "[]\n" and result.stderr == ""


def test_run_batch_checks_its_arguments(folder):
    from spatial_designators.errors import InvalidInputError

    jobs = [{"scene": "kitchen", "designator": "((on kitchen_island_surface))"}]
    for bad in ({"workers": 0}, {"workers": True}, {"backend": "threads"}, {"max_worlds": 0}):
        with pytest.raises(InvalidInputError):
            run_batch(jobs, **bad)
    with pytest.raises(JobLineError, match="job line 2: unknown key 'x'"):
        run_batch([*jobs, {"scene": "kitchen", "x": 1}])
    assert list(run_batch([], workers=2)) == []


def test_designator_failures_keep_their_diagnostics(folder):
    (job,) = [parse_job(JOBS[2], line=1, base_dir=folder)]
    with WorldCache() as cache:
        outcome = run_job(job, cache).outcome
    assert outcome.diagnostics["error_type"] == DesignatorResolutionError.__name__
    assert {"candidates", "rejections", "reason", "notes"} <= set(outcome.diagnostics)
