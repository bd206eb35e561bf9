"""Write ``bad_camera.glb`` here: a dolly made "elsewhere", with a pop, a jitter and a pass
through the scene's pillar (``tools/camera_glb.py``'s ``all``; the same bytes every run).

    python shots/imported/make_camera.py
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tools"))
from camera_glb import camera_glb, dolly  # noqa: E402  (the tool writes the file)

if __name__ == "__main__":
    times, T_wc, vfov = dolly("all")
    camera_glb(times, T_wc, vfov).save(HERE / "bad_camera.glb")
    print(HERE / "bad_camera.glb")
