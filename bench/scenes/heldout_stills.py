"""Held-out rendered stills for the automatic pairs' sun/sky ratio (bench/auto/fusionAblation.ts).

Fourteen stills nobody tuned on: the fixtures' generator (lumbra_scenes: canopy and wall layouts,
the four procedural materials, a bank tilted toward the sun) with seeds, materials, sun zeniths
and a site (Madrid, late April, so the sun's azimuth differs from the fixtures' Cairo June
morning) that the committed fixtures (seeds 11–13) and the sample (seed 20260621) do not use.
Each is written like a fixture (fixtures.py: 240×180, camera.RECORDED, one JPEG frame) but as a
version 3 recording whose `planes` are the generator's boxes and banks (planes.scene_planes and
bench/auto/scene_planes.py's slope rectangle), with beside it mask.png, the generator's shadow
mask (bench/auto/shadow_masks.py: 255 shadowed ground, 0 lit ground, 128 not ground).

Rendered at the fixtures' samples (spp 64 sun / 256 sky: about 15 s a still on the shared 2 cores);
one still at a time (LUMBRA_SCENES_THREADS limits Dr.Jit's threads). The output goes under
bench/auto/heldout/ (committed: about 24 kB a still, 337 kB in all; a still already there is not rendered
again). Run from the repository root:
  LUMBRA_SCENES_THREADS=1 PYTHONPATH=bench/scenes .venv/bin/python bench/scenes/heldout_stills.py [name …]
"""
from __future__ import annotations

import json
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench" / "auto"))

from lumbra_scenes import stills  # noqa: E402
from lumbra_scenes.camera import RECORDED  # noqa: E402
from lumbra_scenes.fixtures import FIXTURE_INTRINSICS  # noqa: E402
from lumbra_scenes.geometry import Site  # noqa: E402
from lumbra_scenes.layouts import canopy, wall  # noqa: E402
from lumbra_scenes.render import Renderer  # noqa: E402
from lumbra_scenes.sun import sun_positions, time_of_apparent_zenith  # noqa: E402
from scene_planes import slope_planes  # noqa: E402
from shadow_masks import shadow_mask, write_png  # noqa: E402

OUT = ROOT / "bench" / "auto" / "heldout"
SITE = Site(latitude_deg=40.4168, longitude_deg=-3.7038, elevation_m=657.0, pressure_mbar=940.0, temperature_c=18.0)
DAY = datetime(2025, 4, 28, tzinfo=timezone.utc)
SPP_SUN, SPP_SKY = 64, 256  # the fixtures' (ldsampler rounds to squares of powers of two)

#: name: (apparent sun zenith °, morning?, layout maker). Seeds 31–38 and 41–46.
HELDOUT = {
    "ho-canopy-paving-z35": (35.0, True, lambda s, i: canopy("ho-canopy-paving-z35", s, "paving", intr=i, seed=31)),
    "ho-canopy-grass-z50": (50.0, False, lambda s, i: canopy("ho-canopy-grass-z50", s, "grass", intr=i, seed=32)),
    "ho-wall-asphalt-z45": (45.0, True, lambda s, i: wall("ho-wall-asphalt-z45", s, "asphalt", intr=i, seed=33)),
    "ho-wall-grass-z40": (40.0, False, lambda s, i: wall("ho-wall-grass-z40", s, "grass", intr=i, seed=34)),
    "ho-slope-paving-z40": (40.0, True, lambda s, i: canopy("ho-slope-paving-z40", s, "paving", slope_deg=15.0, intr=i, seed=35)),
    "ho-slope-grass-z30": (30.0, False, lambda s, i: canopy("ho-slope-grass-z30", s, "grass", slope_deg=20.0, intr=i, seed=36)),
    "ho-canopy-stone-z60": (60.0, True, lambda s, i: canopy("ho-canopy-stone-z60", s, "light-stone", intr=i, seed=37)),
    "ho-wall-stone-z30": (30.0, False, lambda s, i: wall("ho-wall-stone-z30", s, "light-stone", intr=i, seed=38)),
    # A second batch, rendered after the first had scored: six of those eight stills give one pair,
    # where fusion has nothing to weigh. A bank beside the canopy's shadow is where several pairs
    # appear (slope-grass-z25: four), so these six all have one, of different tilts and materials.
    "ho-slope-grass-z45": (45.0, True, lambda s, i: canopy("ho-slope-grass-z45", s, "grass", slope_deg=25.0, intr=i, seed=41)),
    "ho-slope-grass-z28": (28.0, False, lambda s, i: canopy("ho-slope-grass-z28", s, "grass", slope_deg=15.0, intr=i, seed=42)),
    "ho-slope-asphalt-z35": (35.0, True, lambda s, i: canopy("ho-slope-asphalt-z35", s, "asphalt", slope_deg=20.0, intr=i, seed=43)),
    "ho-slope-stone-z50": (50.0, False, lambda s, i: canopy("ho-slope-stone-z50", s, "light-stone", slope_deg=20.0, intr=i, seed=44)),
    "ho-slope-paving-z30": (30.0, True, lambda s, i: canopy("ho-slope-paving-z30", s, "paving", slope_deg=25.0, intr=i, seed=45)),
    "ho-slope-grass-z35": (35.0, True, lambda s, i: canopy("ho-slope-grass-z35", s, "grass", slope_deg=10.0, intr=i, seed=46)),
}


def render_one(name: str) -> None:
    zenith, morning, make = HELDOUT[name]
    t = time_of_apparent_zenith(SITE, DAY, zenith, morning=morning)
    pos = sun_positions(SITE, [t])[0]
    sun = np.asarray(pos["direction_world"])
    layout = make(sun, FIXTURE_INTRINSICS)
    t0 = time.time()
    still = stills.render_still(layout, spp_sun=SPP_SUN, spp_sky=SPP_SKY, seed=layout.spec.seed)
    out = OUT / name
    stills.write_still_recording(
        out,
        still,
        SITE,
        t,
        pos,
        {"recorded": RECORDED},
        f"Held-out still {name}: Mitsuba 3 (llvm_ad_rgb, direct light, spp {SPP_SUN}/{SPP_SKY}), sun zenith {pos['apparent_zenith_deg']:.2f}° at Madrid, camera emulation RECORDED.",
        {"name": "lumbra-scenes", "version": "1", "renderer": "Mitsuba 3.9.1 llvm_ad_rgb", "command": "bench/scenes/heldout_stills.py"},
        seed=layout.spec.seed,
        with_planes=True,
    )
    # The banks are planes too (scene_planes.py: what AR plane detection would report).
    manifest_path = out / "recording.json"
    manifest = json.loads(manifest_path.read_text())
    manifest["planes"] = manifest.get("planes", []) + slope_planes(layout.spec)
    manifest_path.write_text(json.dumps(manifest, indent=1) + "\n")
    mask = shadow_mask(Renderer(layout.spec, geometry_only=True), manifest["frames"][0], sun)
    write_png(out / "mask.png", mask)
    print(
        f"{name}: zenith {pos['apparent_zenith_deg']:.1f}° azimuth {pos['azimuth_deg']:.1f}°, {time.time() - t0:.0f} s; "
        f"shadowed ground {int((mask == 255).sum())} px, lit ground {int((mask == 0).sum())} px, planes {len(manifest['planes'])}",
        flush=True,
    )


def main() -> None:
    names = sys.argv[1:] or list(HELDOUT)
    OUT.mkdir(parents=True, exist_ok=True)
    for name in names:
        if (OUT / name / "mask.png").exists():
            print(f"{name}: cached")
            continue
        try:
            render_one(name)
        except ValueError as e:  # a layout check failed (a patch hidden or not in sun/shadow)
            print(f"{name}: not rendered: {e}", flush=True)


if __name__ == "__main__":
    main()
