"""The bundled sample recording: a handheld pass over a sunny courtyard while a cloud covers the
sun and leaves again (examples/sample-recording/, the demo's embedded default).

Each frame is rendered once under a unit sun and once under a unit sky (render.py) and the two
are combined with that frame's light (daylight.cloud_cover): the cloud costs nothing to render,
and it is exact by linearity. The camera emulation is recorded footage (camera.RECORDED at JPEG
quality 85): white balance to neutral horizontal irradiance, auto-exposure with lag, sensor noise,
sRGB 8-bit, JPEG.

The sun is rendered at the pass's middle instant; lumbra's SPA moves it by under 0.03° over the
11 s, which the frames' own sun_direction_world (SPA at each frame's time) keeps.
"""
from __future__ import annotations

import json
import sys
import time as clock
from datetime import datetime, timedelta, timezone
from pathlib import Path

import numpy as np

from . import daylight
from .camera import RECORDED, CameraPipeline, FrameLight
from .geometry import Intrinsics, Site, patches_in_view, horizon_out_of_view
from .handheld import FRAME_RATE_HZ, handheld_poses
from .layouts import check_layout, courtyard, Layout
from .planes import scene_planes
from .recording import FrameRecord, ground_truth, manifest, patch_json, write_manifest
from .render import Renderer, disc_points
from .sun import iso_utc, sun_positions

SITE = Site(latitude_deg=55.6761, longitude_deg=12.5683, elevation_m=10.0, pressure_mbar=1013.25, temperature_c=20.0)
START = datetime(2026, 6, 21, 10, 30, 0, tzinfo=timezone.utc)
DURATION_S = 11.0
CLOUD_START_S, CLOUD_END_S, CLOUD_EDGE_S = 3.0, 6.6, 0.6
INTRINSICS = Intrinsics(480, 270, 66.0)
JPEG_QUALITY = 85
#: render.py's sun and sky renders are direct light only (no interreflection); the manifest says
#: so (`app.light_transport`), and readers then leave out the light real surfaces would reflect.
LIGHT_TRANSPORT = "direct"


def generate(out_dir: Path, seed: int = 20260621, spp_sun: int = 16, spp_sky: int = 64, n_frames: int | None = None, intr: Intrinsics = INTRINSICS, command: str = "") -> Path:
    n = n_frames if n_frames is not None else int(round(DURATION_S * FRAME_RATE_HZ))
    times = [START + timedelta(seconds=i / FRAME_RATE_HZ) for i in range(n)]
    positions = sun_positions(SITE, times)
    mid, spec, points = _courtyard(seed, n)
    renderer = Renderer(spec)
    look = points["look_at"]
    poses = handheld_poses(n, eye_start=look + [0.55, 1.45, -2.9], eye_end=look + [-0.5, 1.5, -2.8], target_start=look + [0.12, 0, 0.05], target_end=look + [-0.1, 0, -0.05], seed=seed)
    check_layout(Layout(spec, poses[0], intr), renderer)
    for i, m in enumerate(poses):
        if not patches_in_view(spec.patches, m, intr, margin_px=2) or not horizon_out_of_view(m, intr):
            raise ValueError(f"frame {i}: a patch leaves the view or the horizon shows")

    v_area, sun_vis = {}, {}
    for patch in spec.patches:
        pts = disc_points(patch.center, patch.normal, patch.radius_m, 256, seed=seed)
        v_area[patch.id] = float(renderer.sky_visibility(pts, patch.normal, 2048, seed=seed).mean())
        sun_vis[patch.id] = float(renderer.sun_visibility(pts, patch.normal).mean())

    pipeline = CameraPipeline(RECORDED.with_(jpeg_quality=JPEG_QUALITY), frame_interval_s=1 / FRAME_RATE_HZ, seed=seed)
    frames: list[FrameRecord] = []
    (out_dir / "frames").mkdir(parents=True, exist_ok=True)
    started = clock.time()
    for i, (t, m, pos) in enumerate(zip(times, poses, positions)):
        renders = renderer.render(m, intr, spp_sun=spp_sun, spp_sky=spp_sky, seed=seed + i, albedo=False)
        cover = daylight.cloud_cover(i / FRAME_RATE_HZ, CLOUD_START_S, CLOUD_END_S, CLOUD_EDGE_S)
        sun_e, sky_e = daylight.light_under_cloud(cover)
        em = pipeline.frame(renders.sun, renders.sky, FrameLight(sun_e, sky_e, np.asarray(mid["direction_world"])))
        image = f"frames/{i:04d}.jpg"
        (out_dir / image).write_bytes(em.encoded)
        gt = ground_truth(em.sun_irradiance, em.sky_irradiance, pos, v_area, sun_vis, cloud_cover=cover, exposure=em.exposure, white_balance_gains=em.white_balance_gains, clipped_fraction=em.clipped_fraction)
        frames.append(FrameRecord(time_utc=iso_utc(t), image=image, world_from_camera=m, intrinsics=intr, sun_direction_world=np.asarray(pos["direction_world"]), ground_truth=gt))
        if i % 30 == 0:
            print(f"frame {i}/{n}, {clock.time() - started:.0f} s", file=sys.stderr, flush=True)
    patches = [patch_json(p, v_area[p.id]) for p in spec.patches]
    description = (
        f"lumbra's bundled sample: a {n / FRAME_RATE_HZ:.1f} s handheld pass at 30 fps over a sunny courtyard in Copenhagen "
        f"({iso_utc(START)}), rendered with Mitsuba 3 ({'llvm_ad_rgb'}, direct light); a cloud covers the sun from "
        f"{CLOUD_START_S} s to {CLOUD_END_S} s. Pairs: paving and lawn, each a lit patch in the sun and a shadow patch in the "
        f"south wall's shadow. The open sunlit paving around world {np.round(points['virtual_object'], 2).tolist()} is free for a "
        "virtual object. Ground truth per frame in the frame's own linear units."
    )
    app = {"name": "lumbra-scenes", "version": "1", "renderer": "Mitsuba 3.9.1 llvm_ad_rgb", "light_transport": LIGHT_TRANSPORT, "seed": seed, "command": command, "virtual_object_world": str(np.round(points["virtual_object"], 3).tolist())}
    write_manifest(out_dir, manifest(SITE, patches, frames, description, app, planes=scene_planes(spec)))
    return out_dir


def _courtyard(seed: int, n: int):
    """The pass's middle sun position, and the courtyard built for that sun (scene, named points)."""
    mid = sun_positions(SITE, [START + timedelta(seconds=(n - 1) / FRAME_RATE_HZ / 2)])[0]
    spec, points = courtyard(np.asarray(mid["direction_world"]), seed=seed % 1000)
    return mid, spec, points


def add_planes(out_dir: Path, seed: int = 20260621) -> Path:
    """Give an already rendered sample its courtyard's boxes as `planes` (version 3) without
    rendering again: the frames do not depend on the planes, so the result is what `generate`
    writes (`app.light_transport` included). The sample was rendered before version 3 existed;
    this upgrades it in seconds."""
    doc = json.loads((out_dir / "recording.json").read_text())
    _, spec, _ = _courtyard(seed, len(doc["frames"]))
    doc["version"] = 3
    # `light_transport` right after `renderer`, where `generate` writes it.
    app = {}
    for key, value in doc["app"].items():
        if key != "light_transport":
            app[key] = value
        if key == "renderer":
            app["light_transport"] = LIGHT_TRANSPORT
    doc["app"] = app
    doc["planes"] = scene_planes(spec)
    write_manifest(out_dir, doc)
    return out_dir
