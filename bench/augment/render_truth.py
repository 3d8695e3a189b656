"""Renders the augmentation benchmark's ground truth (Mitsuba 3; `make bench-augment` runs this
first): for each scene of SCENES (a layout of the accuracy sweep, bench/accuracy/cases.py) the
object-free still recording and the renders without and with each virtual object
(lumbra_scenes.augment), under bench/augment/out/<scene>/ (gitignored). A scene already rendered
with the same settings is kept (the renders are the slow part: 1–4 min a scene on 2 shared
cores); --force renders again.

Run from the repository root:
  PYTHONPATH=bench/scenes .venv/bin/python bench/augment/render_truth.py [--only NAME …] [--force]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "accuracy"))
from cases import CASES  # noqa: E402

from lumbra_scenes.augment import write_augment_case, write_truth_frames  # noqa: E402
from lumbra_scenes.camera import DEFAULT, RECORDED  # noqa: E402
from lumbra_scenes.fixtures import BENCH_DAY, BENCH_SITE  # noqa: E402
from lumbra_scenes.geometry import Intrinsics  # noqa: E402
from lumbra_scenes.sun import REPO_ROOT, sun_positions, time_of_apparent_zenith  # noqa: E402

OUT = REPO_ROOT / "bench" / "augment" / "out"
#: 320×240 keeps the path-traced renders affordable on the shared machine; the field of view is
#: the accuracy sweep's.
INTRINSICS = Intrinsics(320, 240, 64.0)
#: All four ground materials, sun zenith 25–75°, open ground beside a canopy and beside a wall.
SCENES = ["asphalt-z25", "asphalt-z55", "asphalt-z75", "grass-z40", "paving-z40", "light-stone-z40", "wall-paving-z40", "wall-asphalt-z60"]
#: The live feed and recorded footage (JPEG 90), as the accuracy bench has them.
CAMERAS = {"default": DEFAULT, "recorded": RECORDED}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    # ldsampler wants squares of powers of two (render.SAMPLER).
    parser.add_argument("--spp-sun", type=int, default=256)
    parser.add_argument("--spp-sky", type=int, default=1024)
    parser.add_argument("--max-depth", type=int, default=8)
    parser.add_argument("--only", nargs="*")
    parser.add_argument("--force", action="store_true")
    # The CIE standard clear sky instead of the uniform one: scenes <name>-<sky> (scenes-<sky>.json).
    parser.add_argument("--sky", choices=["uniform", "cie12", "cie13"], default="uniform")
    args = parser.parse_args()
    by_name = {c.name: (i, c) for i, c in enumerate(CASES)}
    names = args.only or SCENES
    unknown = [n for n in names if n not in by_name]
    if unknown:
        parser.error(f"no accuracy case named {unknown}")
    settings = {"integrator": "path", "max_depth": args.max_depth, "spp_sun": args.spp_sun, "spp_sky": args.spp_sky}
    suffix = "" if args.sky == "uniform" else f"-{args.sky}"
    for name in names:
        i, case = by_name[name]
        out = OUT / f"{name}{suffix}"
        meta_file = out / "augment.json"
        if not args.force and meta_file.exists():
            old = json.loads(meta_file.read_text())
            if all(old["render"].get(k) == v for k, v in settings.items()) and old["width"] == INTRINSICS.width and old.get("sky_model", "uniform") == args.sky:
                # The camera's pass over the cached renders is cheap: always redone.
                write_truth_frames(out, CAMERAS, 300 + i)
                print(f"{name}: cached renders, truth frames written", file=sys.stderr)
                continue
        t0 = time.time()
        t = time_of_apparent_zenith(BENCH_SITE, BENCH_DAY, case.zenith_deg)
        pos = sun_positions(BENCH_SITE, [t])[0]
        layout = case.make(np.asarray(pos["direction_world"]), INTRINSICS)
        layout.spec.name = f"{case.name}{suffix}"
        write_augment_case(out, layout, BENCH_SITE, t, pos, CAMERAS, f"augmentation bench {case.name}: {case.note}", spp_sun=args.spp_sun, spp_sky=args.spp_sky, max_depth=args.max_depth, seed=300 + i, sky_model=args.sky, sun_renders_from=(OUT / name) if suffix and (OUT / name / "augment.json").exists() else None)
        print(f"{name}: {time.time() - t0:.1f} s", file=sys.stderr, flush=True)
    if not args.only:
        # The scenes bench/augment/run.ts scores (a partial --only run leaves the list alone).
        (OUT / f"scenes{suffix}.json").write_text(json.dumps([f"{n}{suffix}" for n in names]) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
