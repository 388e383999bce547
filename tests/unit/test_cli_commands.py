"""The inspect, resolve and costmap commands: JSON contracts and exit codes."""

from __future__ import annotations

import json

import pytest

from spatial_designators.cli import main

FORK = "((left-of plate-1) (near plate-1) (for fork-1) (on kitchen_island_surface))"
PNG = b"\x89PNG\r\n\x1a\n"

#: The per-surface keys of the summary (issue 13 added the region's: shape to holes).
SURFACE_KEYS = {
    "name",
    "center",
    "yaw",
    "size",
    "top_z",
    "shape",
    "vertex_count",
    "area",
    "height",
    "level",
    "outline",
    "holes",
}


@pytest.fixture
def scene(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(
        json.dumps(
            {
                "environment": "kitchen",
                "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
            }
        )
    )
    return str(path)


def test_inspect_json_contract(scene, capsys):
    assert main(["inspect", scene, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"surfaces", "objects", "robot"}
    island = next(s for s in data["surfaces"] if s["name"] == "kitchen_island_surface")
    assert set(island) == SURFACE_KEYS
    assert island["shape"] == "box" and island["vertex_count"] == 4 and island["level"] == 0
    assert island["area"] == pytest.approx(0.8 * 2.45) and island["holes"] == []
    assert island["top_z"] == pytest.approx(0.861, abs=0.005)
    (plate,) = data["objects"]
    assert set(plate) == {"name", "type", "position", "orientation", "yaw", "aabb"}
    assert plate["aabb"][0][2] == pytest.approx(0.861, abs=1e-3)
    assert data["robot"] is None


def test_inspect_builtin_kitchen_text(capsys):
    assert main(["inspect"]) == 0
    assert "kitchen_island_surface" in capsys.readouterr().out


def test_resolve_json_contract(scene, capsys):
    assert main(["resolve", scene, FORK, "--n", "3", "--json", "--seed", "1"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["designator"] == FORK
    assert len(data["solutions"]) == 3
    for s in data["solutions"]:
        assert set(s) >= {"position", "orientation", "yaw", "support"}
        assert s["support"] == "kitchen_island_surface"
        assert s["position"][1] < 1.5  # left of the plate, seen from the island's back edge
    assert len({(tuple(s["position"]), s["yaw"]) for s in data["solutions"]}) == 3
    # bounded work: 3 solutions from at most the resolver's rejection limit per solution
    assert isinstance(data["candidates"], int) and 3 <= data["candidates"] <= 3 * 201
    assert isinstance(data["rejections"], dict)
    assert sum(data["rejections"].values()) == data["candidates"] - 3


def test_resolve_text_output(scene, capsys):
    assert main(["resolve", scene, FORK]) == 0
    assert "kitchen_island_surface" in capsys.readouterr().out


def test_resolve_exit_codes(scene, capsys):
    assert main(["resolve", scene, "((left-of plate-1) (right-of plate-1) (for fork-1))"]) == 3
    err = capsys.readouterr().err
    assert "unable to resolve" in err and "left-of-plate-1" in err
    assert main(["resolve", scene, "((left-of plate-1)"]) == 2
    assert "line 1" in capsys.readouterr().err
    assert main(["resolve", scene, "((left-of plate-7) (for fork-1))"]) == 2
    assert "plate-7" in capsys.readouterr().err
    assert main(["resolve", "/nonexistent/scene.json", FORK]) == 2


def test_bad_scene_exit_code(tmp_path, capsys):
    path = tmp_path / "bad.json"
    path.write_text(
        json.dumps(
            {
                "environment": "kitchen",
                "objects": [{"name": "p", "type": "plat", "position": [0, 0]}],
            }
        )
    )
    assert main(["inspect", str(path), "--json"]) == 2
    assert "objects[0].type" in capsys.readouterr().err


def test_costmap_picture(scene, tmp_path, capsys):
    out = tmp_path / "fork.png"
    assert main(["costmap", scene, FORK, "--out", str(out)]) == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 1000


def test_costmap_format_follows_the_extension(scene, tmp_path, capsys):
    """.jpg and .jpeg get JPEG bytes, .PNG PNG bytes; missing parent folders are created."""
    for name, magic in (("a.jpg", b"\xff\xd8\xff"), ("b.JPEG", b"\xff\xd8\xff"), ("c.PNG", PNG)):
        out = tmp_path / "new" / "folder" / name
        assert main(["costmap", scene, FORK, "--out", str(out)]) == 0
        assert out.read_bytes().startswith(magic)
        assert capsys.readouterr().out == f"wrote {out}\n"


@pytest.mark.parametrize("name", ["x.bmp", "x", "x.png.txt"])
def test_costmap_refuses_other_extensions(scene, tmp_path, capsys, name):
    out = tmp_path / name
    assert main(["costmap", scene, FORK, "--out", str(out)]) == 2
    assert "known: .png, .jpg, .jpeg" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["scene.json"]


def test_costmap_refuses_an_existing_file_unless_forced(scene, tmp_path, capsys):
    out = tmp_path / "mine.png"
    out.write_bytes(b"the user's own picture")
    assert main(["costmap", scene, FORK, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "already exists" in err and "--force" in err
    assert out.read_bytes() == b"the user's own picture"
    assert main(["costmap", scene, FORK, "--out", str(out), "--force"]) == 0
    assert out.read_bytes().startswith(PNG)
    assert main(["costmap", scene, FORK, "--out", str(tmp_path), "--force"]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.png", "scene.json"]


def test_inspect_escapes_control_characters_in_names(tmp_path, capsys):
    """Text output shows escapes, not raw terminal controls; JSON keeps the exact name."""
    name = "plate\x1b[31m-1\n"
    path = tmp_path / "scene.json"
    objects = [{"name": name, "type": "plate", "position": [-1.0, 1.5]}]
    path.write_text(json.dumps({"environment": "kitchen", "objects": objects}))
    assert main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "plate\\x1b[31m-1\\n" in out
    assert all(c.isprintable() for line in out.splitlines() for c in line)
    assert main(["inspect", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["objects"][0]["name"] == name


def test_costmap_of_a_contradiction_exits_3(scene, tmp_path, capsys):
    out = tmp_path / "none.png"
    contradiction = "((left-of plate-1) (right-of plate-1) (for fork-1))"
    assert main(["costmap", scene, contradiction, "--out", str(out)]) == 3
    assert "zero everywhere" in capsys.readouterr().err and not out.exists()
