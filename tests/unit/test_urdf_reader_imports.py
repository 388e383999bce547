"""The URDF reader stays on the standard library's XML parser.

``bench/dependencies.py`` measured the alternative: yourdfpy checks none of the hostile-file
rules, so its parse would come on top of ours, and its first import (trimesh, lxml) costs 14-16
times a first ``load_scene`` of the kitchen. This pins the part of that reason a test can see.
"""

from __future__ import annotations

import subprocess
import sys

_PROBE = """
import sys
from spatial_designators.world import default_kitchen_path, load_scene, read_urdf
read_urdf(default_kitchen_path())
load_scene({"environment": "kitchen"}, visual_shapes=False).close()
print(sorted(m for m in ("yourdfpy", "lxml", "trimesh") if m in sys.modules))
"""


def test_reading_the_kitchen_imports_no_yourdfpy_lxml_or_trimesh():
    """read_urdf and a kitchen load_scene import none of the heavy URDF/mesh libraries."""
    done = subprocess.run(
        [sys.executable, "-c", _PROBE], capture_output=True, text=True, check=True, timeout=120
    )
    assert done.stdout.strip().splitlines()[-1] == "[]"
