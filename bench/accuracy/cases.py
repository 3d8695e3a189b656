"""The accuracy benchmark's sweep: the scenes (rendered once each) and the camera emulations every
scene's still is put through (cheap: post-processing of the same linear renders).

Scenes vary what the physics depends on — sun zenith 10–75°, the ground's albedo and colour,
sloped lit patches, sky visibility < 1 beside a wall — and two things the paper's model leaves
out on purpose, reported apart: interreflections (path depth > 2) and two patches that are "the
same material" without sharing the same texture.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from lumbra_scenes.camera import DEFAULT, EXACT, RECORDED, CameraEmulation
from lumbra_scenes.geometry import Intrinsics
from lumbra_scenes.layouts import Layout, canopy, wall

#: 640×480: the size of a WebXR camera-access image or a getUserMedia frame at its smallest common setting.
INTRINSICS = Intrinsics(640, 480, 64.0)


@dataclass(frozen=True)
class Case:
    name: str
    zenith_deg: float
    make: Callable[[np.ndarray, Intrinsics], Layout]
    #: "model": the paper's assumptions hold (scored for the goals); "scene-effect": one of them
    #: is broken on purpose (reported apart).
    kind: str = "model"
    max_depth: int = 2
    note: str = ""


def _canopy(material: str, **kw):
    return lambda s, intr: canopy("case", s, material, intr=intr, **kw)


def _wall(material: str):
    return lambda s, intr: wall("case", s, material, intr=intr)


CASES: list[Case] = [
    *[Case(f"asphalt-z{z}", z, _canopy("asphalt"), note="canopy shadow, open asphalt") for z in (10, 25, 40, 55, 65, 75)],
    Case("grass-z40", 40, _canopy("grass"), note="canopy shadow, grass (green)"),
    Case("paving-z40", 40, _canopy("paving"), note="canopy shadow, concrete slabs"),
    Case("light-stone-z40", 40, _canopy("light-stone"), note="canopy shadow, bright stone (ρ ≈ 0.55)"),
    Case("wall-paving-z40", 40, _wall("paving"), note="both patches 0.85 m from a 2.5 m wall (V < 1)"),
    Case("wall-asphalt-z60", 60, _wall("asphalt"), note="both patches beside a wall, low sun"),
    Case("slope-toward-grass-z55", 55, _canopy("grass", slope_deg=20.0), note="lit patch on a bank tilted 20° toward the sun"),
    Case("slope-away-grass-z30", 30, _canopy("grass", slope_deg=-20.0), note="lit patch on a bank tilted 20° away from the sun"),
    Case("texture-mismatch-asphalt-z40", 40, _canopy("asphalt", same_texture=False), "scene-effect", note="lit and shadow patch on different parts of the texture"),
    Case("texture-mismatch-grass-z40", 40, _canopy("grass", same_texture=False), "scene-effect", note="as above, grass"),
    Case("interreflections-light-stone-z40", 40, _canopy("light-stone"), "scene-effect", max_depth=8, note="path depth 8: light bounced off the ground and canopy"),
    Case("interreflections-wall-paving-z40", 40, _wall("paving"), "scene-effect", max_depth=8, note="path depth 8: light bounced off the wall"),
]

#: "exact": the exact camera (white balance exact, exposure settled: no lag in a still, no noise,
#: linear float) on the view with the texture divided out (TEXTURE_REMOVED). "textured": the same
#: camera on the real textured view; then each camera effect alone on top of it, and all of them
#: (the default).
_EXACT_AE = EXACT.with_(auto_exposure=True)
CAMERAS: dict[str, tuple[CameraEmulation, str]] = {
    "exact": (_EXACT_AE, "linear float, no noise, white balance exact, texture divided out (Mitsuba's albedo image)"),
    "srgb8": (_EXACT_AE.with_(srgb8=True), "8-bit sRGB (PNG)"),
    "noise": (_EXACT_AE.with_(noise=True), "sensor noise (Poissonian-Gaussian), linear"),
    "jpeg-q90": (_EXACT_AE.with_(srgb8=True, jpeg_quality=90), "8-bit sRGB, JPEG quality 90, 4:2:0"),
    "jpeg-q75": (_EXACT_AE.with_(srgb8=True, jpeg_quality=75), "8-bit sRGB, JPEG quality 75, 4:2:0"),
    "wb-warm-3pct": (_EXACT_AE.with_(white_balance_error=(1.03, 1.0, 0.97)), "white balance gains × (1.03, 1, 0.97)"),
    "wb-cool-3pct": (_EXACT_AE.with_(white_balance_error=(0.97, 1.0, 1.03)), "white balance gains × (0.97, 1, 1.03)"),
    "under-2ev": (_EXACT_AE.with_(srgb8=True, noise=True, exposure_bias_ev=-2.0), "2 EV under-exposed, noise, 8-bit"),
    "over-1ev": (_EXACT_AE.with_(srgb8=True, exposure_bias_ev=1.0), "1 EV over-exposed, 8-bit (bright patches clip)"),
    "default": (DEFAULT, "the live camera feed: auto-exposure, exact white balance, noise, 8-bit sRGB"),
    "recorded": (RECORDED, "recorded footage: the default feed, then JPEG 90, 4:2:0"),
    # Last, so that the cameras above keep their noise seeds (a frame's seed is its index here);
    # the report lists it second.
    "textured": (_EXACT_AE, "as `exact`, on the real textured ground"),
}

#: The cameras that see the view with the ground's texture divided out (stills.Still.untextured):
#: lit and shadow patch of exactly the same albedo, the paper's model (Sec. 3.2).
TEXTURE_REMOVED = frozenset({"exact"})
