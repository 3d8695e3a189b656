"""The rendered recordings' occluders as planes, for `make bench-auto`'s "auto, V from planes" rows:
the generator's boxes as faces (lumbra_scenes.planes.scene_planes, the recording format's version 3
`planes`), for the scenes the committed recordings were rendered from. The stills
(test/fixtures/scenes) and the bundled sample were written before version 3 and carry no `planes`;
their scenes are rebuilt here exactly as fixtures.py and sample.py build them (as
bench/auto/shadow_masks.py does), so the planes are the rendered geometry: every box's six faces
(as the accuracy bench's "V from planes" rows), and every sloped bank as its rectangle (render.py's
frame: u = n × up, v = n × u), since a bank is a plane that AR plane detection would report too.
Cylinders and spheres (the canopy's legs, the courtyard's person and lamp) are not planar and are
left out.

Writes bench/auto/planes/<recording>.json ({"planes": [...]}). Run with
  PYTHONPATH=bench/scenes .venv/bin/python bench/auto/scene_planes.py
(`make groundtruth-setup` first).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from lumbra_scenes import render  # noqa: F401  (sets the Mitsuba variant)
from lumbra_scenes.geometry import unit
from lumbra_scenes.fixtures import FIXTURE_INTRINSICS, FIXTURES
from lumbra_scenes.layouts import courtyard
from lumbra_scenes.planes import scene_planes

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "bench" / "auto" / "planes"
SAMPLE_SEED = 20260621  # sample.py's default seed; the courtyard takes seed % 1000


def slope_planes(spec) -> list[dict]:
    """Each sloped bank (geometry.Slope) as one rectangle, corners in order around it."""
    out = []
    for i, s in enumerate(spec.slopes):
        n = unit(s.normal)
        u = unit(np.cross(n, [0.0, 1.0, 0.0]))
        v = np.cross(n, u)
        c = np.asarray(s.center, float)
        corners = [c + a * s.half_u * u + b * s.half_v * v for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        out.append({"id": f"slope{i}", "polygon": [[round(float(x), 9) for x in p] for p in corners], "source": "generator"})
    return out


def write(name: str, planes: list[dict]) -> None:
    (OUT / f"{name}.json").write_text(json.dumps({"planes": planes}, indent=1) + "\n")
    print(name, len(planes), "planes")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, (_zenith, make) in FIXTURES.items():
        manifest = json.loads((ROOT / "test" / "fixtures" / "scenes" / name / "recording.json").read_text())
        sun = np.asarray(manifest["frames"][0]["sun_direction_world"])
        spec = make(sun, FIXTURE_INTRINSICS).spec
        write(name, scene_planes(spec) + slope_planes(spec))
    manifest = json.loads((ROOT / "examples" / "sample-recording" / "recording.json").read_text())
    frames = manifest["frames"]
    mid_sun = np.asarray(frames[len(frames) // 2]["sun_direction_world"])
    spec, _points = courtyard(mid_sun, seed=SAMPLE_SEED % 1000)
    write("sample", scene_planes(spec) + slope_planes(spec))


if __name__ == "__main__":
    main()
