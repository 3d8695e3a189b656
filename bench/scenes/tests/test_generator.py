"""Tests of the scene generator on one tiny scene (96×72 pixels, seconds on two cores).

Expected values come from outside the generator: Mitsuba's documented emitter units (a
`directional` emitter's irradiance is E⊥, a `constant` emitter of radiance L gives π·L on open
horizontal ground), the pinhole model of recording.schema.json, the IEC 61966-2-1 sRGB formula,
the NREL SPA worked example (Reda & Andreas 2004, Table A4.1), and lumbra's own recording
validator for the files written.
"""
from __future__ import annotations

import subprocess
from datetime import datetime, timezone

import numpy as np
import pytest

from lumbra_scenes import daylight, layouts, stills
from lumbra_scenes.camera import EXACT, RECORDED, CameraPipeline, FrameLight, luminance, srgb_decode, srgb_encode, white_balance_gains
from lumbra_scenes.geometry import Intrinsics, Site, SceneSpec, Sphere, project, unit, world_from_camera_look_at
from lumbra_scenes.render import Renderer, Renders, ground_material, patch_pixel_points
from lumbra_scenes.sun import REPO_ROOT, sun_positions

SUN = unit([0.55, 0.77, 0.32])  # zenith ≈ 39.6°


@pytest.fixture(scope="module")
def tiny_still():
    layout = layouts.tiny(SUN)
    return stills.render_still(layout, spp_sun=16, spp_sky=256, seed=3, rays_per_point=512)


def test_emitter_units_on_open_ground(tiny_still):
    # Mitsuba docs: directional "irradiance" is E⊥; constant "radiance" L gives E = π·L on a
    # horizontal surface. The renderer uses E⊥sun = 1 and L = 1/π: on open lit ground the sun image
    # is ρ/π·(n·ŝ) and the sky image ρ/π·V with V ≈ 1 (Eq. 6). Tolerance 1 %: Monte Carlo noise
    # (the sun image's albedo is tested exactly below).
    r = tiny_still.renders
    layout = tiny_still.layout
    lit = layout.spec.patches[0]
    idx, _ = patch_pixel_points(lit.center, lit.normal, lit.radius_m, layout.world_from_camera, layout.intrinsics)
    assert len(idx) >= 20
    sun = r.sun.reshape(-1, 3)[idx].mean(0)
    sky = r.sky.reshape(-1, 3)[idx].mean(0)
    np.testing.assert_allclose(sun, r.sun_albedo.reshape(-1, 3)[idx].mean(0) / np.pi * SUN[1], rtol=0.01)
    v = tiny_still.sky_visibility_pixels[lit.id]
    np.testing.assert_allclose(sky, r.sky_albedo.reshape(-1, 3)[idx].mean(0) / np.pi * v, rtol=0.01)


def test_albedo_images_divide_the_texture_out_pixel_by_pixel(tiny_still):
    # The albedo images go through the very pixel samples of their sun and sky images, so on a
    # sunlit patch (one irradiance E = n·ŝ over it) every pixel of the untextured sun image is
    # ρ_c/π·(n·ŝ) (Eq. 6) to float precision, although the asphalt under it varies by tens of
    # percent; an albedo image through other samples leaves a few percent per pixel. Under the
    # sky, the untextured patch holds ρ_c/π·V (Eq. 5–6) within the 1 % of Monte Carlo noise.
    layout, r, u = tiny_still.layout, tiny_still.renders, tiny_still.untextured
    rho = ground_material(layout.spec).mean_albedo
    lit = layout.spec.patches[0]
    idx, _ = patch_pixel_points(lit.center, lit.normal, lit.radius_m, layout.world_from_camera, layout.intrinsics)
    textured = r.sun.reshape(-1, 3)[idx]
    assert (textured.max(0) / textured.min(0) > 1.2).all()  # the texture is there to divide out
    np.testing.assert_allclose(u.sun.reshape(-1, 3)[idx], np.broadcast_to(rho / np.pi * SUN[1], (len(idx), 3)), rtol=2e-6)
    v = tiny_still.sky_visibility_pixels[lit.id]
    np.testing.assert_allclose(u.sky.reshape(-1, 3)[idx].mean(0), rho / np.pi * v, rtol=0.01)
    with pytest.raises(ValueError, match="albedo is 0"):
        Renders(r.sun, r.sky, np.zeros_like(r.sun), r.sky_albedo).with_uniform_albedo(rho)


def test_ray_traced_sky_visibility_matches_the_render(tiny_still):
    # V_s ray-traced from the patch pixels' ground points equals the V the sky image holds,
    # π·K/ρ (Eq. 5 with E⊥sky = 1), within 1.5 % (the box is close: V' well below 1).
    r = tiny_still.renders
    layout = tiny_still.layout
    for patch in layout.spec.patches:
        idx, _ = patch_pixel_points(patch.center, patch.normal, patch.radius_m, layout.world_from_camera, layout.intrinsics)
        v_render = np.pi * r.sky.reshape(-1, 3)[idx].mean(0) / r.sky_albedo.reshape(-1, 3)[idx].mean(0)
        np.testing.assert_allclose(v_render, tiny_still.sky_visibility_pixels[patch.id], rtol=0.015)
    assert tiny_still.sky_visibility_pixels["shadow"] < 0.95
    assert tiny_still.sun_visibility == {"lit": 1.0, "shadow": 0.0}


def test_shadow_patch_gets_no_sun(tiny_still):
    layout = tiny_still.layout
    shadow = layout.spec.patches[1]
    idx, _ = patch_pixel_points(shadow.center, shadow.normal, shadow.radius_m, layout.world_from_camera, layout.intrinsics)
    assert np.all(tiny_still.renders.sun.reshape(-1, 3)[idx] == 0.0)


def test_camera_convention_matches_the_pinhole_model():
    # A small red sphere must land where recording.schema.json's pinhole model projects its
    # centre: u = cx + fx·x/(−z), v = cy − fy·y/(−z). Tolerance 0.6 px (the blob's centroid).
    spec = SceneSpec(name="marker", ground_material="asphalt", sun_direction_world=SUN, spheres=[Sphere(center=(0.6, 0.1, -2.5), radius=0.08, albedo=(0.9, 0.05, 0.05))])
    intr = Intrinsics(80, 60, 60.0)
    m = world_from_camera_look_at([0.0, 1.2, 0.0], [0.0, 0.0, -2.5])
    r = Renderer(spec).render(m, intr, spp_sun=16, spp_sky=16, albedo=False)
    img = r.sun + r.sky
    red = img[..., 0] > 3 * img[..., 1] + 0.005
    ys, xs = np.nonzero(red)
    (u, v), = project([[0.6, 0.1, -2.5]], m, intr)[0]
    assert abs(xs.mean() + 0.5 - u) < 0.6 and abs(ys.mean() + 0.5 - v) < 0.6


def test_srgb_transfer_matches_iec_61966_2_1():
    # IEC 61966-2-1: encode(0.5) = 1.055·0.5^(1/2.4) − 0.055 = 0.735356983…; the linear toe below
    # 0.0031308 has slope 12.92.
    assert srgb_encode(np.array(0.5)) == pytest.approx(0.735356983, abs=1e-9)
    assert srgb_encode(np.array(0.001)) == pytest.approx(0.01292, abs=1e-12)
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose(srgb_decode(srgb_encode(x)), x, atol=1e-12)


def test_white_balance_makes_horizontal_irradiance_neutral():
    # Eq. 9: after the gains, (n_up·ŝ)·E⊥sun + E⊥sky is the same in every channel.
    light = FrameLight(daylight.CLEAR_SUN, daylight.CLEAR_SKY, SUN)
    w = white_balance_gains(light, EXACT)
    e_h = w * (SUN[1] * daylight.CLEAR_SUN + daylight.CLEAR_SKY)
    np.testing.assert_allclose(e_h, e_h[1], rtol=1e-12)
    warm = white_balance_gains(light, EXACT.with_(white_balance_error=(1.03, 1.0, 0.97)))
    np.testing.assert_allclose(warm / w, [1.03, 1.0, 0.97], rtol=1e-12)


def test_light_combines_linearly_and_truth_is_in_image_units():
    rng = np.random.default_rng(0)
    sun_img, sky_img = rng.random((4, 5, 3)) * 0.1, rng.random((4, 5, 3)) * 0.05
    light = FrameLight(daylight.CLEAR_SUN, daylight.CLEAR_SKY, SUN)
    frame = CameraPipeline(EXACT).frame(sun_img, sky_img, light)
    # Pixel = gain·(E_sun·S + E_sky·K), and the truth is gain·E: the pixel equals the truth
    # applied to the unit-light images (exact: no noise, no encoding).
    np.testing.assert_allclose(frame.linear, frame.sun_irradiance * sun_img + frame.sky_irradiance * sky_img, rtol=1e-6)


def test_auto_exposure_lags_with_its_time_constant():
    # First-order lag in log exposure: after one τ of frames a step is 1 − 1/e ≈ 63 % done.
    em = EXACT.with_(auto_exposure=True, exposure_time_constant_s=0.3)
    pipe = CameraPipeline(em, frame_interval_s=0.01)
    img = np.full((2, 2, 3), 0.05)
    light = FrameLight(np.ones(3), np.ones(3), SUN)
    e0 = pipe.frame(img, img, light).exposure
    dark = FrameLight(np.ones(3) * 0.25, np.ones(3) * 0.25, SUN)
    exposures = [pipe.frame(img, img, dark).exposure for _ in range(30)]
    done = np.log(exposures[-1] / e0) / np.log(4.0)
    assert done == pytest.approx(1 - np.exp(-0.30 / 0.3), abs=0.02)


def test_spa_is_lumbras():
    # NREL SPA worked example (Reda & Andreas 2004, Table A4.1): 2003-10-17 12:30:30 at UTC−7,
    # 39.742476° N, 105.1786° W, 1830.14 m, 820 mbar, 11 °C, ΔT = 67 s: topocentric zenith
    # 50.11162° (SPA's θ = 90° − e includes refraction: our apparent zenith) and azimuth
    # 194.34024°, within 1e-4°.
    site = Site(latitude_deg=39.742476, longitude_deg=-105.1786, elevation_m=1830.14, pressure_mbar=820.0, temperature_c=11.0)
    (pos,) = sun_positions(site, [datetime(2003, 10, 17, 19, 30, 30, tzinfo=timezone.utc)], delta_t_s=67.0)
    assert pos["apparent_zenith_deg"] == pytest.approx(50.111622, abs=1e-4)
    assert pos["azimuth_deg"] == pytest.approx(194.340241, abs=1e-4)
    d = np.asarray(pos["direction_world"])
    assert np.degrees(np.arccos(d[1])) == pytest.approx(pos["apparent_zenith_deg"], abs=1e-9)


def test_written_recording_is_valid_for_lumbra(tiny_still, tmp_path):
    site = Site(latitude_deg=30.0444, longitude_deg=31.2357, elevation_m=23.0)
    t = datetime(2025, 6, 21, 7, 0, 0, tzinfo=timezone.utc)
    pos = {"zenith_deg": 39.6, "apparent_zenith_deg": 39.6, "azimuth_deg": 120.0, "direction_world": SUN.tolist()}
    cameras = {"recorded": RECORDED, "exact": EXACT, "exact-untextured": EXACT}
    out = stills.write_still_recording(tmp_path / "tiny", tiny_still, site, t, pos, cameras, "tiny test scene", {"name": "lumbra-scenes-test"}, write_linear=True, untextured_cameras=["exact-untextured"])
    done = subprocess.run(["node", "--import", "tsx", "bench/scenes/validateRecordings.ts", str(out)], cwd=REPO_ROOT, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    assert (out / "linear" / "exact.f32").stat().st_size == 96 * 72 * 3 * 4
    # The untextured camera's frame is the untextured renders under the same light and gains.
    light = FrameLight(daylight.CLEAR_SUN, daylight.CLEAR_SKY, SUN)
    for name, renders in (("exact", tiny_still.renders), ("exact-untextured", tiny_still.untextured)):
        written = np.fromfile(out / "linear" / f"{name}.f32", dtype="<f4").reshape(72, 96, 3)
        np.testing.assert_array_equal(written, CameraPipeline(EXACT).frame(renders.sun, renders.sky, light).linear)
    with pytest.raises(ValueError, match="names no camera"):
        stills.write_still_recording(tmp_path / "bad", tiny_still, site, t, pos, cameras, "tiny", {"name": "t"}, untextured_cameras=["nope"])
    # The recorded-footage emulation wrote a JPEG; its truth is the light times the camera's gains.
    import json

    doc = json.loads((out / "recording.json").read_text())
    gt = doc["frames"][0]["ground_truth"]
    gain = gt["exposure"] * np.asarray(gt["white_balance_gains"])
    np.testing.assert_allclose(gt["sun_irradiance"], gain * daylight.CLEAR_SUN, rtol=1e-6)
    assert doc["frames"][0]["image"].endswith(".jpg")
    assert [f["ground_truth"]["texture_removed"] for f in doc["frames"]] == [False, False, True]
    assert luminance(np.asarray(gt["sky_irradiance"])) > 0
