"""The README's Python snippets each run on their own, as a reader would paste one."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_the_readme_has_snippets():
    assert len(BLOCKS) >= 7


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_each_readme_snippet_runs_alone(index, capsys):
    namespace: dict[str, object] = {"__name__": f"readme_snippet_{index}"}
    try:
        exec(compile(BLOCKS[index], f"{README}:snippet {index + 1}", "exec"), namespace)
    finally:
        world = namespace.get("world")
        if world is not None and hasattr(world, "close"):
            world.close()
    out = capsys.readouterr().out
    if "resolve(" in BLOCKS[index] and "print(" in BLOCKS[index]:
        assert out.strip(), "a snippet that resolves and prints printed nothing"


def test_the_relations_snippet_prints_poses_on_the_island(capsys):
    block = next(b for b in BLOCKS if "(left-of plate-1) (near plate-1)" in b)
    exec(compile(block, str(README), "exec"), {})
    assert "kitchen_island_surface" in capsys.readouterr().out
