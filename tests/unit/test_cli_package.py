"""The package as a program: ``python -m``, the version, --help defaults, -q/-v, logging, files."""

from __future__ import annotations

import json
import logging
import re
import subprocess
import sys
from pathlib import Path

import pytest

from spatial_designators import __version__
from spatial_designators.cli import main

ROOT = Path(__file__).resolve().parents[2]
BANNER = "pybullet build time"
PROGRESS = re.compile(r"^\[ *\d+/\d+\] ", flags=re.M)


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """``python -m spatial_designators ARGS`` (generous timeout; the runs take seconds)."""
    return subprocess.run(
        [sys.executable, "-m", "spatial_designators", *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
    )


def test_python_dash_m_prints_the_version():
    result = run("--version")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "spatial-designators 0.2.0"
    assert __version__ == "0.2.0"


def test_python_dash_m_has_the_exit_codes_of_the_command():
    result = run("resolve", "kitchen", "")
    assert result.returncode == 2
    assert "empty" in result.stderr.lower()


def test_importing_the_program_modules_runs_nothing_and_imports_no_simulator():
    code = (
        "import sys, spatial_designators.__main__, spatial_designators.cli; "
        "print('pybullet' in sys.modules)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=600
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == "False\n"
    assert result.stderr == ""


def help_text(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    with pytest.raises(SystemExit) as info:
        main([*args, "--help"])
    assert info.value.code == 0
    return " ".join(capsys.readouterr().out.split())  # argparse wraps at the terminal width


def test_help_shows_the_defaults(capsys):
    text = help_text(capsys, "table-setting")
    assert re.search(r"--sets SETS [^()]*\(default: 4\)", text)
    assert "(default: kitchen_island_surface)" in text
    assert "(default: pr2)" in text  # the robot's default is written out (the value is None)
    assert "(default: False)" not in text and "(default: None)" not in text
    assert "default default" not in text.lower()
    assert "(default: 1)" in help_text(capsys, "resolve")  # --n
    assert "(default: kitchen)" in help_text(capsys, "inspect")


def test_every_parser_shows_defaults(capsys):
    for command in ("inspect", "resolve", "costmap", "arrange", "table-setting"):
        text = help_text(capsys, command)
        if command != "inspect":
            assert "(default: 0)" in text, command  # --seed
    assert "(default: 8080)" in help_text(capsys, "view")  # --port
    assert "(default: 127.0.0.1)" in help_text(capsys, "view")
    batch = " ".join(help_text(capsys, "batch").split())
    assert "--workers" in batch and "default" in batch


def test_quiet_and_verbose_together_are_refused(capsys):
    with pytest.raises(SystemExit) as info:
        main(["-q", "-v", "inspect"])
    assert info.value.code == 2
    assert "not allowed with" in capsys.readouterr().err


def test_quiet_hides_progress_lines_and_native_output(tmp_path):
    out = tmp_path / "out"
    result = run("-q", "table-setting", "--sets", "1", "--out", str(out), cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stderr == ""  # no progress, no "wrote ...", no banner, no b3Warning
    assert "table setting succeeded" in result.stdout
    assert json.loads((out / "report.json").read_text(encoding="utf-8"))["success"] is True


def test_default_keeps_progress_lines_and_native_warnings_but_no_banner(tmp_path):
    result = run("table-setting", "--sets", "1", "--json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    assert BANNER not in result.stderr
    assert "b3Warning" in result.stderr  # pybullet's warnings (the PR2 has many) stay visible
    assert len(PROGRESS.findall(result.stderr)) == 4  # plate, cup, fork, knife
    assert json.loads(result.stdout)["success"] is True  # stdout is pure JSON


def test_default_inspect_prints_no_banner():
    result = run("inspect", "kitchen")
    assert result.returncode == 0, result.stderr[-2000:]
    assert BANNER not in result.stderr and BANNER not in result.stdout
    assert result.stdout.startswith("surfaces:")


def test_verbose_shows_native_output_and_debug_records():
    result = run("-v", "resolve", "kitchen", "((on kitchen_island_surface) (for fork-1))")
    assert result.returncode == 0, result.stderr[-2000:]
    assert BANNER in result.stderr
    assert re.search(r"^DEBUG spatial_designators\.reasoner: resolved ", result.stderr, re.M)
    assert "DEBUG" not in result.stdout


def test_the_library_logs_without_configuring_logging(tmp_path, caplog):
    """The package logger has only a NullHandler; -v adds a handler for the run and removes it."""
    logger = logging.getLogger("spatial_designators")
    assert all(isinstance(h, logging.NullHandler) for h in logger.handlers)
    scene = tmp_path / "scene.json"
    scene.write_text(
        json.dumps(
            {
                "environment": "kitchen",
                "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
            }
        ),
        encoding="utf-8",
    )
    contradiction = "((left-of plate-1) (right-of plate-1) (for fork-1))"
    with caplog.at_level(logging.DEBUG, logger="spatial_designators"):
        assert main(["resolve", str(scene), contradiction]) == 3
    failures = [r for r in caplog.records if r.name == "spatial_designators.reasoner"]
    assert failures and failures[-1].levelno == logging.DEBUG
    assert "unable to resolve" in failures[-1].getMessage()
    level = logger.level
    assert main(["-v", "resolve", str(scene), contradiction]) == 3
    assert all(isinstance(h, logging.NullHandler) for h in logger.handlers)
    assert logger.level == level


def test_the_version_agrees_with_pyproject():
    pyproject = ROOT / "pyproject.toml"
    if not pyproject.is_file():
        pytest.skip("not a source checkout")
    if sys.version_info >= (3, 11):
        import tomllib
    else:
        import tomli as tomllib
    data = tomllib.loads(pyproject.read_text(encoding="utf-8"))
    assert data["project"]["version"] == __version__
    assert data["project"]["license"] == "MIT"


def test_license_file():
    path = ROOT / "LICENSE"
    if not path.is_file():
        pytest.skip("LICENSE is not in this checkout (an installed package)")
    text = path.read_text(encoding="utf-8")
    assert text.startswith("MIT License")
    assert "Copyright (c) 2026 spatial_designators developers" in text


def test_changelog_has_the_release_sections():
    path = ROOT / "CHANGELOG.md"
    if not path.is_file():
        pytest.skip("CHANGELOG.md is not in this checkout (an installed package)")
    text = path.read_text(encoding="utf-8")
    headings = re.findall(r"^## \[([^\]]+)\]", text, flags=re.M)
    assert headings[:3] == ["Unreleased", "0.2.0", "0.1.0"]
    assert re.search(r"^## \[0\.2\.0\] - 2026-12-16$", text, flags=re.M)
    section = text.split("## [0.2.0]", 1)[1].split("## [0.1.0]", 1)[0]
    assert {"### Added", "### Changed", "### Fixed"} <= set(re.findall(r"^### \w+", section, re.M))
