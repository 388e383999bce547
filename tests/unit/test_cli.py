"""The command line: --version, --help, exit codes."""

from __future__ import annotations

import subprocess
import sys

import pytest

from spatial_designators import __version__
from spatial_designators.cli import main


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert __version__ in capsys.readouterr().out


def test_help_lists_commands(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert "inspect" in out


def test_no_command_prints_help(capsys):
    assert main([]) == 0
    assert "usage" in capsys.readouterr().out


def test_console_script_runs():
    result = subprocess.run(
        [sys.executable, "-m", "spatial_designators.cli", "--version"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0 and __version__ in result.stdout


def test_ctrl_c_exits_130_with_one_line_and_no_traceback(monkeypatch, capsys):
    """A KeyboardInterrupt anywhere in a command: exit 130, one line on stderr."""
    from spatial_designators import cli

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "_cmd_inspect", interrupted)
    assert main(["inspect"]) == 130
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == "spatial-designators: interrupted\n"


def test_after_the_first_ctrl_c_later_ones_wait_for_the_command_to_stop(monkeypatch, capsys):
    """The second Ctrl-C cannot break off the clean-up; the handler is restored after."""
    import signal

    from spatial_designators import cli

    stages = []

    def interrupted_twice(args):
        try:
            signal.raise_signal(signal.SIGINT)
        finally:
            signal.raise_signal(signal.SIGINT)  # while winding down: ignored
            stages.append("cleaned up")

    monkeypatch.setattr(cli, "_cmd_inspect", interrupted_twice)
    assert main(["inspect"]) == 130
    assert stages == ["cleaned up"]
    assert capsys.readouterr().err.count("\n") == 1
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_printable_escapes_control_characters():
    from spatial_designators.cli import printable

    assert printable("plate-1") == "plate-1"
    assert printable("a\x1b[31mb\nc\u202ed") == "a\\x1b[31mb\\nc\\u202ed"
    assert printable("tasse-é") == "tasse-é"


@pytest.mark.parametrize("empty", ["", "()", "  "])
def test_an_empty_designator_is_bad_input(empty, capsys):
    """An empty description says nothing to resolve: exit 2 (bad input), not 3."""
    assert main(["resolve", "kitchen", empty]) == 2
    assert "empty" in capsys.readouterr().err.lower()
