"""The CIE standard clear sky (CIE S 011/E:2003 = ISO 15469:2004, types 12 and 13) as a Mitsuba
`envmap` emitter, normalised to a horizontal irradiance of 1 (the unit sky of render.py's
`constant` emitter, whose radiance is 1/π), for the augmentation benchmark's CIE-sky scenes.

  L(Z, χ)/L_z = f(χ)·φ(Z) / (f(Z_s)·φ(0)),  φ(Z) = 1 + a·exp(b/cos Z),
  f(χ) = 1 + c·(exp(d·χ) − exp(d·π/2)) + e·cos²χ
  type 12: a −1, b −0.32, c 10, d −3, e 0.45;  type 13: a −1, b −0.32, c 16, d −3, e 0.30.

Below the horizon the map is 0 (the ground hides it). lumbra's own implementation is
src/solar/cieStandardSky.ts; both are checked against colour-science's published example.

Mitsuba's envmap (latitude–longitude, +y up) maps a direction d to u = atan2(d_x, −d_z)/2π
(mod 1), v = acos(d_y)/π (checked by evaluating the emitter on a one-pixel map).
"""
from __future__ import annotations

import numpy as np

PARAMETERS = {12: (-1.0, -0.32, 10.0, -3.0, 0.45), 13: (-1.0, -0.32, 16.0, -3.0, 0.30)}


def relative_luminance(sky_type: int, element: np.ndarray, sun: np.ndarray) -> np.ndarray:
    """L/L_z for unit directions `element` (…×3, y up) and the unit sun direction."""
    a, b, c, d, e = PARAMETERS[sky_type]
    element = np.asarray(element, dtype=np.float64)
    sun = np.asarray(sun, dtype=np.float64)
    cos_chi = np.clip(element @ sun, -1.0, 1.0)
    chi = np.arccos(cos_chi)
    zs = np.arccos(np.clip(sun[1], 0.0, 1.0))
    cos_z = element[..., 1]
    phi = np.where(cos_z > 0, 1.0 + a * np.exp(b / np.maximum(cos_z, 1e-9)), 1.0)
    f = lambda x: 1.0 + c * (np.exp(d * x) - np.exp(d * np.pi / 2)) + e * np.cos(x) ** 2  # noqa: E731
    return f(chi) * phi / (f(zs) * (1.0 + a * np.exp(b)))


def envmap_array(sky_type: int, sun_direction_world, width: int = 512) -> np.ndarray:
    """H×W×3 float32 radiance (H = W/2) of the CIE sky with horizontal irradiance 1."""
    h = width // 2
    theta = (np.arange(h) + 0.5) / h * np.pi
    phi = (np.arange(width) + 0.5) / width * 2.0 * np.pi
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    dirs = np.stack([np.sin(th) * np.sin(ph), np.cos(th), -np.sin(th) * np.cos(ph)], axis=-1)
    sun = np.asarray(sun_direction_world, dtype=np.float64)
    sun = sun / np.linalg.norm(sun)
    rel = np.where(dirs[..., 1] > 0, relative_luminance(sky_type, dirs, sun), 0.0)
    d_omega = np.sin(th) * (np.pi / h) * (2.0 * np.pi / width)
    e_h = float(np.sum(rel * np.maximum(dirs[..., 1], 0.0) * d_omega))
    radiance = (rel / e_h).astype(np.float32)
    return np.repeat(radiance[..., None], 3, axis=-1)


def envmap_emitter(sky_type: int, sun_direction_world, width: int = 512) -> dict:
    import mitsuba as mi

    return {"type": "envmap", "bitmap": mi.Bitmap(envmap_array(sky_type, sun_direction_world, width))}


__all__ = ["PARAMETERS", "relative_luminance", "envmap_array", "envmap_emitter"]
