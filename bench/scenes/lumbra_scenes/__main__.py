"""Command line of the scene generator (run from the repository root):

  PYTHONPATH=bench/scenes .venv/bin/python -m lumbra_scenes sample --out examples/sample-recording --seed 20260621
  PYTHONPATH=bench/scenes .venv/bin/python -m lumbra_scenes fixtures --out test/fixtures/scenes
  PYTHONPATH=bench/scenes .venv/bin/python -m lumbra_scenes still --layout canopy --zenith 40 --out DIR

`make sample` runs the first with the recorded seed (mk/groundtruth.mk).
"""
from __future__ import annotations

import argparse
import shlex
import sys
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from . import fixtures, sample, stills
from .camera import DEFAULT, EXACT
from .geometry import Intrinsics, Site
from .layouts import canopy, tiny, wall
from .sun import sun_positions, time_of_apparent_zenith


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(prog="python -m lumbra_scenes", description="Physically based ground truth for lumbra (Mitsuba 3).")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("sample", help="the bundled sample recording (a handheld pass, a cloud)")
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--seed", type=int, default=20260621)
    p.add_argument("--frames", type=int, default=None, help="fewer frames, for a preview")
    p.add_argument("--spp-sun", type=int, default=16)
    p.add_argument("--spp-sky", type=int, default=64)
    p.add_argument("--planes-only", action="store_true", help="only give an already rendered sample its planes (version 3); no rendering")
    p = sub.add_parser("fixtures", help="the small still scenes under test/fixtures/scenes")
    p.add_argument("--out", type=Path, required=True)
    p = sub.add_parser("still", help="one still scene through the default and the exact camera")
    p.add_argument("--layout", choices=["canopy", "wall", "tiny"], default="canopy", help="tiny: the tests' 96×72 scene (its shadow patch has too few pixels for an estimate)")
    p.add_argument("--material", default="asphalt")
    p.add_argument("--zenith", type=float, default=40.0, help="apparent sun zenith, degrees (Cairo, 2025-06-21, morning)")
    p.add_argument("--slope", type=float, default=0.0, help="canopy: tilt of the lit patch's bank, degrees toward the sun")
    p.add_argument("--size", default="320x240")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    command = "python -m lumbra_scenes " + " ".join(shlex.quote(a) for a in argv)

    if args.command == "sample" and args.planes_only:
        sample.add_planes(args.out, seed=args.seed)
    elif args.command == "sample":
        sample.generate(args.out, seed=args.seed, spp_sun=args.spp_sun, spp_sky=args.spp_sky, n_frames=args.frames, command=command)
    elif args.command == "fixtures":
        fixtures.generate(args.out, command=command)
    elif args.command == "still":
        site = fixtures.BENCH_SITE
        t = time_of_apparent_zenith(site, fixtures.BENCH_DAY, args.zenith)
        pos = sun_positions(site, [t])[0]
        w, h = (int(x) for x in args.size.split("x"))
        intr = Intrinsics(w, h, 64.0)
        s = np.asarray(pos["direction_world"])
        layout = {"canopy": lambda: canopy("still", s, args.material, slope_deg=args.slope, intr=intr, seed=args.seed), "wall": lambda: wall("still", s, args.material, intr=intr, seed=args.seed), "tiny": lambda: tiny(s, seed=args.seed)}[args.layout]()
        still = stills.render_still(layout, seed=args.seed)
        stills.write_still_recording(args.out, still, site, t, pos, {"default": DEFAULT, "exact": EXACT}, f"still {args.layout} on {args.material}, sun zenith {pos['apparent_zenith_deg']:.2f}°", {"name": "lumbra-scenes", "command": command}, write_linear=True, seed=args.seed)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
