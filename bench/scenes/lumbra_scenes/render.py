"""Mitsuba 3 rendering of a SceneSpec: a sun-only image, a sky-only image and, for each, an albedo
image through the same pixel samples, all linear, plus ray-traced sky and sun visibility of points
(the patches).

Light, in the renderer's units (the camera emulation later scales them per channel and frame):
- the sun is a ``directional`` emitter of irradiance 1 (white): Mitsuba's ``irradiance`` is "the
  amount of spectral power per unit area received by a hypothetical surface normal to the
  specified direction" — the paper's E⊥sun — and ``direction`` is where the light travels, so it
  is −ŝ (Mitsuba 3 docs, plugins_emitters, "Distant directional emitter (directional)");
- the sky is a ``constant`` emitter of radiance 1/π (white): a uniform radiance L gives an
  unoccluded horizontal surface E⊥sky = ∫ L cos θ dω over the upper hemisphere = π·L = 1 (Mitsuba 3
  docs, "Constant environment emitter (constant)"; Bertolini & Madsen 2020, Eq. 5). The emitter
  also shines from below the horizon; the large ground blocks that from every point we measure.
Both images come from the RGB variant ``llvm_ad_rgb``, whose channels are independent, so an image
under sun E_sun,c and sky E_sky,c is exactly E_sun,c·S_c + E_sky,c·K_c (linearity of light
transport); spectral variants would mix channels and break the per-channel model.

Integrator: ``path`` with max_depth 2 is direct light only — the paper's model (Sec. 3.1: "light
reflected from other surfaces in the scene will be ignored"). A larger ``max_depth`` adds
interreflections, which the benchmark reports as a separate effect.

Albedo: the ``aov`` integrator's ``albedo`` output is the surface's diffuse reflectance where each
camera sample lands. Rendered with the sampler, seed and sample count of the sun (or sky) image,
its samples land exactly where that image's do (the pixel position is every integrator's first
sampler draw), so image ÷ albedo cancels the texture sample by sample (Renders.with_uniform_albedo).

References
- Mitsuba 3 documentation, https://mitsuba.readthedocs.io/en/stable/src/generated/plugins_emitters.html
  (directional, constant), plugins_integrators.html (path: max_depth; aov: albedo),
  plugins_sensors.html (perspective: fov, fov_axis), plugins_textures.html (bitmap: raw, to_uv).
- Bertolini, F. & Madsen, C. B. (2020), Eq. 4–7.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

import mitsuba as mi

VARIANT = "llvm_ad_rgb"
mi.set_variant(VARIANT)
import drjit as dr  # noqa: E402  (after the variant: Dr.Jit's types depend on it)

from . import textures  # noqa: E402
from .geometry import Intrinsics, SceneSpec, unit  # noqa: E402

T = mi.ScalarTransform4f

if os.environ.get("LUMBRA_SCENES_THREADS"):
    dr.set_thread_count(int(os.environ["LUMBRA_SCENES_THREADS"]))


def _diffuse_rgb(albedo) -> dict:
    return {"type": "diffuse", "reflectance": {"type": "rgb", "value": [float(a) for a in albedo]}}


def _diffuse_texture(material: textures.Material, uv_scale: tuple[float, float]) -> dict:
    return {
        "type": "diffuse",
        "reflectance": {
            "type": "bitmap",
            "bitmap": mi.Bitmap(material.albedo),
            "raw": True,  # the values are linear albedo: no sRGB decoding, no spectral upsampling
            "filter_type": "bilinear",
            "wrap_mode": "repeat",
            "to_uv": T().scale([uv_scale[0], uv_scale[1], 1.0]),
        },
    }


def _horizontal_rectangle(center_x: float, center_z: float, half_x: float, half_z: float, height: float) -> T:
    # Mitsuba's rectangle is [-1, 1]² in its xy plane with normal +z; rotating by −90° about x
    # takes +z to +y (up) and +y to −z.
    return T().translate([center_x, height, center_z]).rotate([1, 0, 0], -90).scale([half_x, half_z, 1.0])


def ground_material(spec: SceneSpec) -> textures.Material:
    """The ground's texture as scene_dict renders it (the first material made: seed spec.seed)."""
    return textures.material(spec.ground_material, spec.seed)


def scene_dict(spec: SceneSpec, light: str, max_depth: int = 2) -> dict:
    """The Mitsuba scene dictionary with one light: "sun", "sky" or "none" (for ray tests)."""
    d: dict = {"type": "scene", "integrator": {"type": "path", "max_depth": max_depth}}
    materials: dict[str, textures.Material] = {spec.ground_material: ground_material(spec)}

    def mat(name: str) -> textures.Material:
        if name not in materials:
            materials[name] = textures.material(name, spec.seed + len(materials) * 7919)
        return materials[name]

    g = mat(spec.ground_material)
    half = spec.ground_half_m
    # u runs over 2·half metres; the tile repeats every tile_m: joints land on multiples of
    # tile_m when half is a multiple of tile_m (see textures.paving).
    d["ground"] = {"type": "rectangle", "to_world": _horizontal_rectangle(0.0, 0.0, half, half, 0.0), "bsdf": _diffuse_texture(g, (2 * half / g.tile_m, 2 * half / g.tile_m))}
    for i, r in enumerate(spec.regions):
        m = mat(r.material)
        hx, hz = (r.x_range[1] - r.x_range[0]) / 2, (r.z_range[1] - r.z_range[0]) / 2
        cx, cz = (r.x_range[1] + r.x_range[0]) / 2, (r.z_range[1] + r.z_range[0]) / 2
        d[f"region{i}"] = {"type": "rectangle", "to_world": _horizontal_rectangle(cx, cz, hx, hz, r.lift_m), "bsdf": _diffuse_texture(m, (2 * hx / m.tile_m, 2 * hz / m.tile_m))}
    for i, s in enumerate(spec.slopes):
        m = mat(s.material)
        n = unit(s.normal)
        u = unit(np.cross(n, [0.0, 1.0, 0.0]))
        v = np.cross(n, u)
        frame = np.eye(4)
        frame[:3, 0], frame[:3, 1], frame[:3, 2], frame[:3, 3] = u * s.half_u, v * s.half_v, n, s.center
        # Metres per tile along u and v as on the ground, so a disc on the slope covers the
        # same texture as one on the ground when both sit on a tile centre (layouts._snap).
        d[f"slope{i}"] = {"type": "rectangle", "to_world": T(frame.tolist()), "bsdf": _diffuse_texture(m, (2 * s.half_u / m.tile_m, 2 * s.half_v / m.tile_m))}
    for i, b in enumerate(spec.boxes):
        d[f"box{i}"] = {"type": "cube", "to_world": T().translate(list(b.center)).rotate([0, 1, 0], b.yaw_deg).scale([x / 2 for x in b.size]), "bsdf": _diffuse_rgb(b.albedo)}
    for i, c in enumerate(spec.cylinders):
        p0 = list(c.base)
        p1 = [c.base[0], c.base[1] + c.height, c.base[2]]
        d[f"cylinder{i}"] = {"type": "cylinder", "p0": p0, "p1": p1, "radius": c.radius, "bsdf": _diffuse_rgb(c.albedo)}
        d[f"cylinder{i}_cap"] = {"type": "disk", "to_world": T().translate(p1).rotate([1, 0, 0], -90).scale(c.radius), "bsdf": _diffuse_rgb(c.albedo)}
    for i, s in enumerate(spec.spheres):
        d[f"sphere{i}"] = {"type": "sphere", "center": list(s.center), "radius": s.radius, "bsdf": _diffuse_rgb(s.albedo)}
    if light == "sun":
        d["sun"] = {"type": "directional", "direction": (-unit(spec.sun_direction_world)).tolist(), "irradiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}}
    elif light == "sky":
        d["sky"] = {"type": "constant", "radiance": {"type": "rgb", "value": [1.0 / np.pi] * 3}}
    elif light != "none":
        raise ValueError(f"light must be sun, sky or none, not {light!r}")
    return d


def mitsuba_camera_to_world(world_from_camera: np.ndarray) -> T:
    """Mitsuba's perspective camera looks down its local +z with +y up and +x to the image's
    left (its look_at builds the columns [left, up, forward]); lumbra's camera looks down −z with
    x right. So Mitsuba's to_world has the columns [−right, up, −back] = M·diag(−1, 1, −1)."""
    m = np.array(world_from_camera, dtype=np.float64) @ np.diag([-1.0, 1.0, -1.0, 1.0])
    return T(m.tolist())


#: Low-discrepancy samples (Mitsuba's ldsampler, a (0, 2)-sequence) converge much faster than
#: independent ones on the sky image's visibility integral; `independent` is the fallback.
SAMPLER = os.environ.get("LUMBRA_SCENES_SAMPLER", "ldsampler")


def sensor_dict(world_from_camera: np.ndarray, intr: Intrinsics, spp: int) -> dict:
    return {
        "type": "perspective",
        "fov": intr.fov_x_deg,
        "fov_axis": "x",
        "near_clip": 0.01,
        "to_world": mitsuba_camera_to_world(world_from_camera),
        # A box filter: each pixel is the mean over its own footprint, as a sensor pixel is.
        "film": {"type": "hdrfilm", "width": intr.width, "height": intr.height, "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        "sampler": {"type": SAMPLER, "sample_count": spp},
    }


@dataclass
class Renders:
    """Linear float32 images (H, W, 3) of one pose: under a unit white sun (E⊥sun = 1), under a
    unit white sky (E⊥sky = 1), and the albedo of what each pixel sees, through the sun image's
    pixel samples and through the sky image's (zeros when not rendered)."""

    sun: np.ndarray
    sky: np.ndarray
    sun_albedo: np.ndarray
    sky_albedo: np.ndarray

    def with_uniform_albedo(self, albedo_rgb) -> "Renders":
        """The same view as if every surface had the albedo albedo_rgb: each image times albedo_rgb
        over its own albedo image, pixel by pixel. Both went through the same samples, so within
        a pixel the texture cancels sample by sample: the quotient is the ρ-weighted mean of the
        samples' radiance per unit albedo — exactly E/π where the irradiance E is the same over
        the pixel (a sunlit patch), the ρ-weighted mean of the Monte Carlo samples' V/π under the
        sky. With direct light only (max_depth 2) a surface's radiance depends on its own albedo
        alone, so this is the render of the scene with every surface of albedo albedo_rgb; with
        interreflections the light bounced onto a point still comes from the textured scene."""
        for name, albedo in (("sun", self.sun_albedo), ("sky", self.sky_albedo)):
            if not np.all(albedo > 0.0):
                raise ValueError(f"the {name} image's albedo is 0 in {int(np.sum(~(albedo > 0.0).all(axis=-1)))} pixels (not rendered, or no surface there): cannot divide the texture out")
        rho = np.asarray(albedo_rgb, dtype=np.float64)
        return Renders(
            sun=(self.sun * (rho / self.sun_albedo)).astype(np.float32),
            sky=(self.sky * (rho / self.sky_albedo)).astype(np.float32),
            sun_albedo=np.broadcast_to(rho, self.sun.shape).astype(np.float32),
            sky_albedo=np.broadcast_to(rho, self.sky.shape).astype(np.float32),
        )


class Renderer:
    """Loads a SceneSpec once per light and renders poses. One sensor object per image size is
    reused with its pose updated in place, so Dr.Jit compiles the kernels once, not per frame."""

    def __init__(self, spec: SceneSpec, max_depth: int = 2, geometry_only: bool = False):
        self.spec = spec
        self.scenes = {} if geometry_only else {light: mi.load_dict(scene_dict(spec, light, max_depth)) for light in ("sun", "sky")}
        self.geometry = mi.load_dict(scene_dict(spec, "none"))
        self._sensors: dict[tuple, tuple] = {}
        self._albedo_integrator = mi.load_dict({"type": "aov", "aovs": "albedo:albedo"})

    def _sensor(self, world_from_camera: np.ndarray, intr: Intrinsics):
        key = (intr.width, intr.height, intr.fov_x_deg)
        if key not in self._sensors:
            sensor = mi.load_dict(sensor_dict(world_from_camera, intr, 4))
            self._sensors[key] = (sensor, mi.traverse(sensor))
        sensor, params = self._sensors[key]
        params["to_world"] = mitsuba_camera_to_world(world_from_camera)
        params.update()
        return sensor

    def render(self, world_from_camera: np.ndarray, intr: Intrinsics, spp_sun: int = 16, spp_sky: int = 64, seed: int = 0, albedo: bool = True) -> Renders:
        sensor = self._sensor(world_from_camera, intr)
        images = {}
        for light, spp, image_seed in (("sun", spp_sun, 2 * seed), ("sky", spp_sky, 2 * seed + 1)):
            images[light] = np.array(mi.render(self.scenes[light], sensor=sensor, spp=spp, seed=image_seed), dtype=np.float32)[..., :3]
            # Same sampler, seed and count as the image: the same pixel samples (module docstring).
            images[f"{light}_albedo"] = (
                np.array(mi.render(self.scenes[light], sensor=sensor, integrator=self._albedo_integrator, spp=spp, seed=image_seed), dtype=np.float32)[..., -3:]
                if albedo
                else np.zeros_like(images[light])
            )
        return Renders(**images)

    # --- ray-traced visibility -----------------------------------------------------------------

    def occluded(self, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """For each ray (origin, unit direction), whether any geometry blocks it."""
        o = np.ascontiguousarray(origins, dtype=np.float32)
        dvec = np.ascontiguousarray(directions, dtype=np.float32)
        ray = mi.Ray3f(mi.Point3f(o[:, 0], o[:, 1], o[:, 2]), mi.Vector3f(dvec[:, 0], dvec[:, 1], dvec[:, 2]))
        return np.array(self.geometry.ray_test(ray), dtype=bool)

    def occluded_segments(self, origins: np.ndarray, directions: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """Like `occluded`, for segments: blocked only by geometry closer than each length."""
        o = np.ascontiguousarray(origins, dtype=np.float32)
        dvec = np.ascontiguousarray(directions, dtype=np.float32)
        maxt = mi.Float(np.ascontiguousarray(lengths, dtype=np.float32))
        ray = mi.Ray3f(mi.Point3f(o[:, 0], o[:, 1], o[:, 2]), mi.Vector3f(dvec[:, 0], dvec[:, 1], dvec[:, 2]), maxt, 0.0, mi.Color0f())
        return np.array(self.geometry.ray_test(ray), dtype=bool)

    def sky_visibility(self, points: np.ndarray, normal, directions_per_point: int = 2048, seed: int = 0) -> np.ndarray:
        """V_s of each point (Bertolini & Madsen 2020, Eq. 5): the cosine-weighted fraction of the
        hemisphere about `normal` from which no geometry blocks the sky, E_sky(x) = V_s·E⊥sky for a
        uniform sky. Cosine-weighted directions (Malley's method) make it a plain hit average."""
        n = unit(normal)
        a = unit(np.cross(n, [1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.cross(n, [0.0, 0.0, 1.0]))
        b = np.cross(n, a)
        rng = np.random.default_rng(seed)
        points = np.atleast_2d(points)
        out = np.empty(len(points))
        chunk = max(1, 1_000_000 // directions_per_point)
        for start in range(0, len(points), chunk):
            p = points[start : start + chunk]
            u1 = rng.random((len(p), directions_per_point))
            u2 = rng.random((len(p), directions_per_point))
            r, phi = np.sqrt(u1), 2.0 * np.pi * u2
            local = np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(0.0, 1.0 - u1))], axis=-1)
            dirs = local[..., 0:1] * a + local[..., 1:2] * b + local[..., 2:3] * n
            origins = np.repeat(p[:, None, :] + 1e-4 * n, directions_per_point, axis=1)
            hit = self.occluded(origins.reshape(-1, 3), dirs.reshape(-1, 3)).reshape(len(p), directions_per_point)
            out[start : start + chunk] = 1.0 - hit.mean(axis=1)
        return out

    def sun_visibility(self, points: np.ndarray, normal) -> np.ndarray:
        """1 where the sun is visible from the point (the paper's σ_s), 0 where it is blocked or
        behind the surface."""
        s = unit(self.spec.sun_direction_world)
        points = np.atleast_2d(points)
        n = unit(normal)
        blocked = self.occluded(points + 1e-4 * n, np.repeat(s[None, :], len(points), axis=0))
        return np.where((np.dot(n, s) > 0) & ~blocked, 1.0, 0.0)


def disc_points(center, normal, radius: float, count: int, seed: int = 0) -> np.ndarray:
    """count points spread uniformly over a disc (area-uniform: r = R·√u)."""
    rng = np.random.default_rng(seed)
    n = unit(normal)
    a = unit(np.cross(n, [1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.cross(n, [0.0, 0.0, 1.0]))
    b = np.cross(n, a)
    r = radius * np.sqrt(rng.random(count))
    t = 2.0 * np.pi * rng.random(count)
    return np.asarray(center) + (r * np.cos(t))[:, None] * a + (r * np.sin(t))[:, None] * b


def patch_pixel_points(patch_center, patch_normal, radius: float, world_from_camera: np.ndarray, intr: Intrinsics) -> tuple[np.ndarray, np.ndarray]:
    """The pixels whose centre ray meets the patch's disc (what src/recording/projection.ts
    rasterises: pixel centres inside the projected outline), as row-major indices, and the ground
    points they see."""
    w, h, f = intr.width, intr.height, intr.fx
    jj, ii = np.mgrid[0:h, 0:w]
    d_cam = np.stack([(ii + 0.5 - w / 2) / f, -(jj + 0.5 - h / 2) / f, -np.ones_like(ii, dtype=np.float64)], axis=-1).reshape(-1, 3)
    d = d_cam @ world_from_camera[:3, :3].T
    eye = world_from_camera[:3, 3]
    n = unit(patch_normal)
    denom = d @ n
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((np.asarray(patch_center) - eye) @ n) / denom
    hit = eye + t[:, None] * d
    inside = (t > 0) & (np.linalg.norm(hit - np.asarray(patch_center), axis=1) <= radius)
    idx = np.nonzero(inside)[0]
    return idx, hit[idx]
