"""Ground truth for the augmentation benchmark (bench/augment, issue 11): a still scene rendered
twice through the same pixel samples, without and with a virtual object on the ground, so that
lumbra's augmentation of the object-free frame can be compared with what the object would look
like there.

Per scene (a layout of the accuracy sweep, bench/accuracy/cases.py) this writes:
- the object-free view as a still recording (stills.write_still_recording): the frames lumbra
  estimates from, one per camera emulation, with the patches and the per-frame ground truth
  (the camera's gain is in `sun_irradiance`/`sky_irradiance`: E_img = e·w_c·E_scene);
- raw/<variant>-sun.f32 and raw/<variant>-sky.f32: linear renders under a unit white sun
  (E⊥sun = 1) and a unit white sky (E⊥sky = 1), float32 LE, H×W×3, for the variants `free` (no
  object) and every object of OBJECTS. A frame's truth in a camera's units is
  sun·E_img,sun + sky·E_img,sky per channel (linearity, render.py), so the image of the scene
  with the object, through the very camera (exposure and white balance) of the object-free frame,
  needs no second camera emulation;
- mask/<object>.f32: per pixel the fraction of 4×4 sub-pixel rays whose first hit is the object
  (analytic ray–sphere, occluders in front ray-traced);
- augment.json: the objects (centre, radius, material in the units both sides take: linear
  albedo, roughness, metalness), the ground's mean albedo, the render settings.

Both renders use `path` with max_depth ≥ 8 (bounce light from the ground onto the object, and
from the object onto the ground, is in); the same seed for every variant, so the Monte Carlo noise
of the free and the with-object image is correlated away from the object.

Materials: the grey sphere is Mitsuba's `diffuse` (Lambert), which three.js's MeshLambertMaterial
is; the glossy one is Mitsuba's `principled` (Burley 2012 / 2015, metallic-roughness, GGX,
specular 0.5 ↔ F0 = 0.04) with base_color, roughness and metallic given as-is, which is the
parameterisation of three.js's MeshStandardMaterial (color, roughness, metalness; F0 0.04 for
dielectrics). The two BRDFs are not identical (principled's diffuse lobe has Burley's
retro-reflection; three.js uses Lambert), which the benchmark's docs state.

References
- Mitsuba 3 documentation, plugins_bsdfs.html: `diffuse`, `principled` (base_color, roughness,
  metallic, specular).
- Burley, B. (2012). Physically-based shading at Disney. SIGGRAPH course notes.
- three.js documentation, MeshStandardMaterial, MeshLambertMaterial.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

import mitsuba as mi

from . import cie_sky, stills
from . import daylight
from .camera import CameraEmulation, CameraPipeline, FrameLight
from .geometry import project, unit
from .layouts import Layout, check_layout
from .render import Renderer, disc_points, ground_material, patch_pixel_points, scene_dict, sensor_dict
from .stills import Still


@dataclass(frozen=True)
class VirtualObject:
    """A sphere resting on the ground; material in the units three.js and Mitsuba both take."""

    name: str
    radius_m: float
    #: Linear RGB albedo (base colour).
    albedo: tuple[float, float, float]
    roughness: float
    metalness: float
    #: "lambert" (Mitsuba diffuse, three.js MeshLambertMaterial) or "standard" (Mitsuba
    #: principled, three.js MeshStandardMaterial).
    model: str


OBJECTS: tuple[VirtualObject, ...] = (
    VirtualObject("grey-diffuse", 0.2, (0.5, 0.5, 0.5), 1.0, 0.0, "lambert"),
    VirtualObject("glossy-red", 0.2, (0.6, 0.12, 0.06), 0.3, 0.0, "standard"),
)


def object_bsdf(obj: VirtualObject) -> dict:
    rgb = {"type": "rgb", "value": [float(a) for a in obj.albedo]}
    if obj.model == "lambert":
        return {"type": "diffuse", "reflectance": rgb}
    if obj.model == "standard":
        return {"type": "principled", "base_color": rgb, "roughness": float(obj.roughness), "metallic": float(obj.metalness), "specular": 0.5}
    raise ValueError(f"unknown material model {obj.model!r}")


def _candidate_ok(layout: Layout, geometry: Renderer, center: np.ndarray, r: float) -> bool:
    """Whether a sphere at center (resting on the ground) is wholly in view with its shadow,
    in the sun, casting its shadow on sunlit open ground that the camera sees, and clear of the
    patches (neither covering them in the image nor shading them)."""
    spec, m, intr = layout.spec, layout.world_from_camera, layout.intrinsics
    s = unit(spec.sun_direction_world)
    eye = m[:3, 3]
    margin = 0.06 * intr.width
    # The sphere's outline in the image (points on it, from every side).
    rng = np.random.default_rng(3)
    dirs = rng.normal(size=(96, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    sphere_pts = center + r * dirs
    uv, front = project(sphere_pts, m, intr)
    if not front.all() or uv[:, 0].min() < margin or uv[:, 1].min() < margin or uv[:, 0].max() > intr.width - margin or uv[:, 1].max() > intr.height - margin:
        return False
    # The shadow on the ground: the sphere's terminator circle (⊥ ŝ) cast along −ŝ, and 2.2 r
    # round the contact point (where the sky's occlusion darkens the ground).
    a = unit(np.cross(s, [0.0, 1.0, 0.0]) if abs(s[1]) < 0.99 else np.cross(s, [1.0, 0.0, 0.0]))
    b = np.cross(s, a)
    t = np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False)
    rim = center + 1.15 * r * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)
    shadow = rim - (rim[:, 1] / s[1])[:, None] * s
    contact = np.array([center[0], 0.0, center[2]]) + 2.2 * r * np.stack([np.cos(t), np.zeros_like(t), np.sin(t)], axis=-1)
    ground = np.concatenate([shadow, contact])
    uv, front = project(ground, m, intr)
    if not front.all() or uv[:, 0].min() < margin or uv[:, 1].min() < margin or uv[:, 0].max() > intr.width - margin or uv[:, 1].max() > intr.height - margin:
        return False
    # Sunlit open ground under the shadow and round the object (no occluder's shadow), seen by
    # the camera, and the object itself in the sun.
    up = np.array([0.0, 1.0, 0.0])
    if not np.all(geometry.sun_visibility(ground, up) == 1.0):
        return False
    if not np.all(geometry.sun_visibility(center + 1.01 * r * s, s) == 1.0):
        return False
    to_eye = eye - ground
    dist = np.linalg.norm(to_eye, axis=1)
    if geometry.occluded_segments(ground + 1e-4 * up, to_eye / dist[:, None], dist - 1e-3).any():
        return False
    to_eye = eye - sphere_pts
    dist = np.linalg.norm(to_eye, axis=1)
    facing = np.einsum("ij,ij->i", dirs, to_eye) > 0
    if geometry.occluded_segments(sphere_pts[facing] + 1e-4 * dirs[facing], (to_eye / dist[:, None])[facing], dist[facing] - 1e-3).any():
        return False
    # Clear of the patches: on the ground (shade, sky occlusion, bounce: 0.3 m to spare) and in
    # the image (the sphere's outline box does not meet a patch's).
    for patch in spec.patches:
        pc = np.asarray(patch.center)
        if np.min(np.linalg.norm(ground[:, [0, 2]] - pc[[0, 2]], axis=1)) < patch.radius_m + 0.3:
            return False
        if np.linalg.norm(center[[0, 2]] - pc[[0, 2]]) < patch.radius_m + 3.0 * r:
            return False
        puv, _ = project(disc_points(patch.center, patch.normal, patch.radius_m * 1.3, 64, seed=1), m, intr)
        suv, _ = project(sphere_pts, m, intr)
        if not (suv[:, 0].max() + 4 < puv[:, 0].min() or puv[:, 0].max() + 4 < suv[:, 0].min() or suv[:, 1].max() + 4 < puv[:, 1].min() or puv[:, 1].max() + 4 < suv[:, 1].min()):
            return False
    return True


def place_object(layout: Layout, r: float) -> np.ndarray:
    """The sphere's centre: of the ground points seen by a grid of pixels, the one nearest the
    image's centre where _candidate_ok holds (the same rule in every scene: nothing is tuned to
    one). Raises ValueError when none does."""
    intr, m = layout.intrinsics, layout.world_from_camera
    geometry = Renderer(layout.spec, geometry_only=True)
    eye = m[:3, 3]
    candidates = []
    for v in np.linspace(0.1, 0.9, 17) * intr.height:
        for u in np.linspace(0.1, 0.9, 21) * intr.width:
            d = m[:3, :3] @ np.array([(u - intr.width / 2) / intr.fx, -(v - intr.height / 2) / intr.fx, -1.0])
            if d[1] >= 0:
                continue
            # The sphere whose centre lies on this pixel's ray, r above the ground.
            tt = (r - eye[1]) / d[1]
            center = eye + tt * d
            candidates.append((np.hypot(u - intr.width / 2, v - intr.height / 2), center))
    candidates.sort(key=lambda c: c[0])
    for _, center in candidates:
        if _candidate_ok(layout, geometry, center, r):
            return center
    raise ValueError(f"{layout.spec.name}: no place in view for a {r} m sphere with its shadow on open sunlit ground")


def object_coverage(layout: Layout, center: np.ndarray, r: float, sub: int = 4) -> np.ndarray:
    """H×W fraction of sub×sub sub-pixel rays (a regular grid) that first hit the sphere."""
    intr, m = layout.intrinsics, layout.world_from_camera
    w, h, f = intr.width, intr.height, intr.fx
    offs = (np.arange(sub) + 0.5) / sub
    jj, ii = np.mgrid[0:h, 0:w]
    eye = m[:3, 3]
    geometry = Renderer(layout.spec, geometry_only=True)
    cover = np.zeros((h, w))
    for oy in offs:
        for ox in offs:
            d_cam = np.stack([(ii + ox - w / 2) / f, -(jj + oy - h / 2) / f, -np.ones_like(ii, dtype=np.float64)], axis=-1).reshape(-1, 3)
            d = d_cam @ m[:3, :3].T
            d /= np.linalg.norm(d, axis=1, keepdims=True)
            oc = eye - center
            bq = d @ oc
            disc = bq * bq - (oc @ oc - r * r)
            hit = disc > 0
            t = np.where(hit, -bq - np.sqrt(np.maximum(disc, 0.0)), np.inf)
            hit &= t > 0
            idx = np.nonzero(hit)[0]
            if len(idx):
                blocked = geometry.occluded_segments(np.repeat(eye[None, :], len(idx), axis=0), d[idx], t[idx] - 1e-4)
                hit[idx[blocked]] = False
            cover += hit.reshape(h, w)
    return (cover / (sub * sub)).astype(np.float32)


#: A ground point is in the object's shadow region when the sphere hides the sun from it or
#: hides at least this fraction of its cosine-weighted sky (the sphere's view factor; 0.2: within
#: 1.4 radii of the foot, where sunlit ground loses a few per cent of its light to the sphere).
SKY_OCCLUSION_MIN = 0.2


def shadow_region(layout: Layout, center: np.ndarray, r: float) -> np.ndarray:
    """H×W 0/1: pixels whose centre ray first meets the open ground (no occluder, not the
    sphere) at a point the sphere shades: the sun blocked by it (ray–sphere toward ŝ), or its
    view factor from the ground point ≥ SKY_OCCLUSION_MIN. A sphere of radius r whose centre is
    D away, wholly above the point's horizon at angle θ from its normal, covers the fraction
    cos θ·(r/D)² of the cosine-weighted hemisphere (the form factor of a sphere; Howell's catalogue,
    C-38, differential area to sphere); resting on the ground, cos θ = r/D, so F = (r/D)³.
    Geometry only: the region is the truth's, whatever either renderer draws."""
    intr, m = layout.intrinsics, layout.world_from_camera
    w, h, f = intr.width, intr.height, intr.fx
    jj, ii = np.mgrid[0:h, 0:w]
    eye = m[:3, 3]
    d = np.stack([(ii + 0.5 - w / 2) / f, -(jj + 0.5 - h / 2) / f, -np.ones_like(ii, dtype=np.float64)], axis=-1).reshape(-1, 3) @ m[:3, :3].T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    out = np.zeros(w * h, dtype=np.uint8)
    down = d[:, 1] < 0
    t = np.where(down, -eye[1] / np.where(down, d[:, 1], -1.0), np.inf)
    g = eye + t[:, None] * d
    # The sphere in front of the ground point (the object's own pixels).
    oc = eye - center
    bq = d @ oc
    in_front = (bq * bq - (oc @ oc - r * r) > 0) & (-bq > 0)
    s = unit(layout.spec.sun_direction_world)
    gc = g - center
    bs = gc @ s
    sun_blocked = (bs * bs - np.einsum("ij,ij->i", gc, gc) + r * r > 0) & (bs < 0)
    dist = np.linalg.norm(gc, axis=1)
    occlusion = (r / np.maximum(dist, r)) ** 3
    cand = np.nonzero(down & ~in_front & (sun_blocked | (occlusion >= SKY_OCCLUSION_MIN)))[0]
    if len(cand):
        geometry = Renderer(layout.spec, geometry_only=True)
        seen = ~geometry.occluded_segments(np.repeat(eye[None, :], len(cand), axis=0), d[cand], t[cand] - 1e-3)
        out[cand[seen]] = 1
    return out.reshape(h, w)


def _render(spec, obj: VirtualObject | None, center, layout: Layout, light: str, spp: int, seed: int, max_depth: int, sky_emitter: dict | None = None) -> np.ndarray:
    d = scene_dict(spec, light, max_depth)
    if light == "sky" and sky_emitter is not None:
        d["sky"] = sky_emitter  # e.g. the CIE clear sky (cie_sky.py) instead of the uniform one
    if obj is not None:
        d["virtual_object"] = {"type": "sphere", "center": [float(x) for x in center], "radius": obj.radius_m, "bsdf": object_bsdf(obj)}
    scene = mi.load_dict(d)
    sensor = mi.load_dict(sensor_dict(layout.world_from_camera, layout.intrinsics, spp))
    return np.array(mi.render(scene, sensor=sensor, spp=spp, seed=seed), dtype=np.float32)[..., :3]


def write_truth_frames(out_dir: Path, cameras: dict[str, CameraEmulation], seed: int) -> list[str]:
    """The views with each object through the very camera of the object-free frames: for camera
    i, the emulation of stills.write_still_recording with the same noise seed (so the sensor noise
    is the same draw per pixel), with the object-free frame's exposure held (the gains of the
    frame lumbra estimated from; white balance follows the light, which is the same), then the
    same 8-bit sRGB and JPEG encoding. Written as truth/<object>-<camera>.<png|jpg> from the raw
    renders; returns the files written."""
    meta = json.loads((out_dir / "augment.json").read_text())
    rec = json.loads((out_dir / "recording.json").read_text())
    h, w = meta["height"], meta["width"]
    read = lambda f: np.fromfile(out_dir / f, dtype="<f4").reshape(h, w, 3)  # noqa: E731
    (out_dir / "truth").mkdir(exist_ok=True)
    written = []
    for i, (name, emulation) in enumerate(cameras.items()):
        frame = next(f for f in rec["frames"] if f["ground_truth"]["camera"] == name)
        light = FrameLight(np.asarray(daylight.CLEAR_SUN, float), np.asarray(daylight.CLEAR_SKY, float), np.asarray(frame["sun_direction_world"], float))
        free = CameraPipeline(emulation, seed=seed * 1000 + i).frame(read(meta["free"]["sun"]), read(meta["free"]["sky"]), light)
        held = emulation.with_(auto_exposure=False, fixed_exposure=free.exposure)
        for obj in meta["objects"]:
            em = CameraPipeline(held, seed=seed * 1000 + i).frame(read(obj["sun"]), read(obj["sky"]), light)
            if em.encoded is None:
                raise ValueError(f"camera {name} writes no 8-bit frame")
            path = f"truth/{obj['name']}-{name}.{'jpg' if em.encoded_format == 'jpeg' else 'png'}"
            (out_dir / path).write_bytes(em.encoded)
            written.append(path)
    return written


def write_augment_case(out_dir: Path, layout: Layout, site, time, position: dict, cameras: dict[str, CameraEmulation], description: str, spp_sun: int = 64, spp_sky: int = 256, max_depth: int = 8, seed: int = 0, objects: tuple[VirtualObject, ...] = OBJECTS, sky_model: str = "uniform", sun_renders_from: Path | None = None) -> dict:
    """Renders and writes one scene (see the module docstring). Returns augment.json's content.
    sky_model: "uniform" (render.py's constant sky, Eq. 14's) or "cie12"/"cie13" (the CIE
    standard clear sky for the scene's sun, cie_sky.py, with the same horizontal irradiance).
    sun_renders_from: a scene directory rendered with the same layout, settings and seed whose
    raw sun renders are taken as they are (the sky model does not change them)."""
    if max_depth < 8:
        raise ValueError(f"max_depth {max_depth}: the augmentation's truth needs bounce light (≥ 8)")
    spec = layout.spec
    renderer = Renderer(spec, max_depth=max_depth, geometry_only=True)
    check_layout(layout, renderer)
    radius = max(o.radius_m for o in objects)
    center = place_object(layout, radius)
    if sky_model == "uniform":
        sky_emitter = None
    elif sky_model in ("cie12", "cie13"):
        sky_emitter = cie_sky.envmap_emitter(int(sky_model[3:]), spec.sun_direction_world)
    else:
        raise ValueError(f"sky_model {sky_model!r} is not uniform, cie12 or cie13")
    raw = out_dir / "raw"
    raw.mkdir(parents=True, exist_ok=True)
    (out_dir / "mask").mkdir(exist_ok=True)
    images = {}
    for variant, obj in (("free", None), *((o.name, o) for o in objects)):
        c = None if obj is None else np.array([center[0], obj.radius_m, center[2]])
        for light, spp, image_seed in (("sun", spp_sun, 2 * seed), ("sky", spp_sky, 2 * seed + 1)):
            cached = None if sun_renders_from is None or light != "sun" else sun_renders_from / "raw" / f"{variant}-sun.f32"
            if cached is not None and cached.exists():
                h, w = layout.intrinsics.height, layout.intrinsics.width
                img = np.fromfile(cached, dtype="<f4").reshape(h, w, 3)
            else:
                img = _render(spec, obj, c, layout, light, spp, image_seed, max_depth, sky_emitter)
            images[(variant, light)] = img
            np.ascontiguousarray(img, dtype="<f4").tofile(raw / f"{variant}-{light}.f32")
        if obj is not None:
            np.ascontiguousarray(object_coverage(layout, c, obj.radius_m), dtype="<f4").tofile(out_dir / "mask" / f"{obj.name}.f32")
            shadow_region(layout, c, obj.radius_m).tofile(out_dir / "mask" / f"{obj.name}-shadow.u8")
    # The object-free recording, from the object-free renders (V per patch as stills.render_still).
    v_pix, v_area, sun = {}, {}, {}
    for patch in spec.patches:
        _, points = patch_pixel_points(patch.center, patch.normal, patch.radius_m, layout.world_from_camera, layout.intrinsics)
        v_pix[patch.id] = float(renderer.sky_visibility(points, patch.normal, 1024, seed=seed).mean())
        area_points = disc_points(patch.center, patch.normal, patch.radius_m, 256, seed=seed)
        v_area[patch.id] = float(renderer.sky_visibility(area_points, patch.normal, 1024, seed=seed + 1).mean())
        sun[patch.id] = float(renderer.sun_visibility(area_points, patch.normal).mean())
    zeros = np.zeros_like(images[("free", "sun")])
    free = stills.Renders(sun=images[("free", "sun")], sky=images[("free", "sky")], sun_albedo=zeros, sky_albedo=zeros)
    still = Still(layout=layout, renders=free, sky_visibility_pixels=v_pix, sky_visibility_area=v_area, sun_visibility=sun)
    stills.write_still_recording(out_dir, still, site, time, position, cameras, description, {"name": "lumbra-scenes", "case": spec.name, "bench": "augment"}, seed=seed, with_planes=True)
    meta = {
        "scene": spec.name,
        "width": layout.intrinsics.width,
        "height": layout.intrinsics.height,
        "ground_material": spec.ground_material,
        "ground_albedo": [round(float(x), 6) for x in ground_material(spec).mean_albedo],
        "sun_apparent_zenith_deg": round(float(position["apparent_zenith_deg"]), 4),
        "shadow_region": {"sky_occlusion_min": SKY_OCCLUSION_MIN},
        "render": {"integrator": "path", "max_depth": max_depth, "spp_sun": spp_sun, "spp_sky": spp_sky, "seed": seed, "variant": mi.variant()},
        "sky_model": sky_model,
        "objects": [{**asdict(o), "center": [round(float(center[0]), 6), o.radius_m, round(float(center[2]), 6)], "mask": f"mask/{o.name}.f32", "shadow_mask": f"mask/{o.name}-shadow.u8", "sun": f"raw/{o.name}-sun.f32", "sky": f"raw/{o.name}-sky.f32"} for o in objects],
        "free": {"sun": "raw/free-sun.f32", "sky": "raw/free-sky.f32"},
    }
    (out_dir / "augment.json").write_text(json.dumps(meta, indent=2) + "\n")
    write_truth_frames(out_dir, cameras, seed)
    return meta


__all__ = ["OBJECTS", "VirtualObject", "object_bsdf", "object_coverage", "place_object", "shadow_region", "write_truth_frames", "write_augment_case"]
