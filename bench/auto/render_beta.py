"""Development check (not part of `make bench-auto`): the stills' automatic pairs measured in the
renderer's own images. For each proposal dumped by
  node --import tsx bench/auto/probeRendered.ts "" 1 --dump /tmp/regions.json
the still is rendered again exactly as fixtures.py renders it (sun-only, sky-only and albedo
images; render.Renderer), and over the proposal's own pixels it prints:
- β from the renders, Σ_shadow E_sky·K / Σ_lit (E_sun·S + E_sky·K) with the frame's truth E: what
  the pair's β is without camera noise, 8-bit coding or JPEG (to compare with the measured β);
- the albedo ratio shadow/lit from the albedo images: 1 when the pair is the same material, the
  paper's Sec. 3.2 assumption;
- V lit and shadow ray-traced from the ground points the regions' pixels see (every 7th pixel,
  512 cosine-weighted rays each), against lumbra's V from the planes;
- the ratio error with the ray-traced V and the measured β (region means), per channel.
Run with
  PYTHONPATH=bench/scenes .venv/bin/python bench/auto/render_beta.py /tmp/regions.json
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

import mitsuba as mi
from lumbra_scenes import render  # noqa: F401  (sets the Mitsuba variant)
from lumbra_scenes.fixtures import FIXTURE_INTRINSICS, FIXTURES
from lumbra_scenes.render import Renderer

ROOT = Path(__file__).resolve().parents[2]


def first_hits(renderer: Renderer, frame: dict, idx: np.ndarray) -> np.ndarray:
    intr = frame["camera"]["intrinsics"]
    m = np.array(frame["camera"]["world_from_camera"], dtype=np.float64).reshape(4, 4, order="F")
    i, j = idx % intr["width"], idx // intr["width"]
    d = np.stack([(i + 0.5 - intr["cx"]) / intr["fx"], -(j + 0.5 - intr["cy"]) / intr["fy"], -np.ones(len(idx))], 1) @ m[:3, :3].T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    eye = np.repeat(m[:3, 3][None], len(d), 0)
    si = renderer.geometry.ray_intersect(mi.Ray3f(mi.Point3f(*[eye[:, k].astype(np.float32) for k in range(3)]), mi.Vector3f(*[d[:, k].astype(np.float32) for k in range(3)])))
    return np.stack([np.array(si.p[k]) for k in range(3)], 1).astype(np.float64)


def main() -> None:
    regions = json.loads(Path(sys.argv[1]).read_text())
    for name, proposals in regions.items():
        manifest = json.loads((ROOT / "test" / "fixtures" / "scenes" / name / "recording.json").read_text())
        frame = manifest["frames"][0]
        sun = np.asarray(frame["sun_direction_world"])
        layout = FIXTURES[name][1](sun, FIXTURE_INTRINSICS)
        renderer = Renderer(layout.spec)
        renders = renderer.render(layout.world_from_camera, layout.intrinsics, spp_sun=64, spp_sky=256, seed=layout.spec.seed, albedo=True)
        gt = frame["ground_truth"]
        e_sun, e_sky = np.array(gt["sun_irradiance"]), np.array(gt["sky_irradiance"])
        truth = e_sun / e_sky
        sun_img, sky_img, albedo = (x.reshape(-1, 3) for x in (renders.sun, renders.sky, renders.sky_albedo))
        for p in proposals:
            lit, shadow = np.array(p["lit"]), np.array(p["shadow"])
            beta_render = (sky_img[shadow] * e_sky).mean(0) / (sun_img[lit] * e_sun + sky_img[lit] * e_sky).mean(0)
            albedo_ratio = albedo[shadow].mean(0) / albedo[lit].mean(0)
            v = [float(renderer.sky_visibility(first_hits(renderer, frame, r[::7]) + [0, 1e-3, 0], [0, 1, 0], 512).mean()) for r in (lit, shadow)]
            beta = np.array(p["beta"])
            err = (v[1] - beta * v[0]) / (beta * sun[1]) / truth - 1
            print(
                f"{name} {p['id']}: β measured {np.round(beta, 3)} renders {np.round(beta_render, 3)}; "
                f"albedo shadow/lit {np.round(albedo_ratio, 3)}; V planes {p['vPlanes'][0]:.3f}/{p['vPlanes'][1]:.3f} "
                f"ray-traced {v[0]:.3f}/{v[1]:.3f}; ratio error with ray-traced V {np.round(100 * err, 1)} %"
            )


if __name__ == "__main__":
    main()
