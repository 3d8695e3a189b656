"""The CIE sky of the augmentation benchmark's truth (lumbra_scenes.cie_sky)."""
import numpy as np

from lumbra_scenes.cie_sky import envmap_array, relative_luminance


def _dir(zenith_deg, azimuth_deg):
    z, a = np.radians(zenith_deg), np.radians(azimuth_deg)
    return np.array([np.sin(z) * np.cos(a), np.cos(z), np.sin(z) * np.sin(a)])


def test_published_example():
    # colour-science documentation: sky_luminance_distribution_CIE2003(12, radians(45),
    # radians(180), radians(30), radians(0)) = 0.4544524…
    assert abs(float(relative_luminance(12, _dir(45, 180), _dir(30, 0))) - 0.4544524) < 1e-6


def test_envmap_is_normalised_to_unit_horizontal_irradiance():
    sun = _dir(40, 30)
    env = envmap_array(12, sun, 256)[..., 0]
    h, w = env.shape
    theta = (np.arange(h) + 0.5) / h * np.pi
    d_omega = np.sin(theta)[:, None] * (np.pi / h) * (2 * np.pi / w)
    assert abs(float(np.sum(env * np.cos(theta)[:, None].clip(0) * d_omega)) - 1.0) < 1e-6
    # the brightest texel is in the sun's direction (circumsolar peak), by Mitsuba's mapping
    i, j = np.unravel_index(np.argmax(env), env.shape)
    th, ph = (i + 0.5) / h * np.pi, (j + 0.5) / w * 2 * np.pi
    d = np.array([np.sin(th) * np.sin(ph), np.cos(th), -np.sin(th) * np.cos(ph)])
    assert d @ sun > np.cos(np.radians(6))
