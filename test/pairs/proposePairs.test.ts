/**
 * proposePairs on synthetic ground with known shadows (syntheticGround.ts): the expected β is the
 * analytic β_c = E_sky,c / (cos θ·E_sun,c + E_sky,c) of the light the image was rendered with, the
 * expected mask the shadow's drawn outline; never lumbra's own output.
 *
 * Tolerances: β within 3 % per channel — the 8-bit sRGB code step of the shadow (linear ≈ 0.1:
 * 1.4 % per code) and 1 % sensor noise average out over hundreds of pixels, the texture is the same
 * random field in sun and shadow, so what remains is the texture's sampling (different pixels in
 * each region: ≈ 1 %); mask IoU ≥ 0.8 (the analysis image is the input box-filtered by 2 and
 * the penumbra is 4 px wide, so the outline is known to about ±1 analysis pixel).
 */
import { describe, expect, it } from 'vitest';
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import { meanRelativeLuminance } from '../../src/radiometry/luminance.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { proposalsPairInputs, regionFullResolutionIndices } from '../../src/pairs/pairInputs.js';
import type { PairProposals } from '../../src/pairs/proposal.js';
import type { LinearImage } from '../../src/radiometry/linearImage.js';
import {
  analyticBeta,
  CONCRETE,
  COS_SUN,
  ellipseDistance,
  CONCRETE_DARK,
  RED_BRICK,
  renderScene,
  SKY,
  SUN,
  type SyntheticScene,
} from './syntheticGround.js';

const W = 480;
const H = 320;

/** IoU of the analysis-resolution shadow mask, upsampled to full resolution, with a full-resolution mask. */
function maskIoU(result: PairProposals, truth: Uint8Array, width: number, height: number): number {
  const { width: aw, blockPx } = result.analysis;
  let inter = 0;
  let union = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const a = result.shadowMask[Math.floor(y / blockPx) * aw + Math.floor(x / blockPx)]!;
      const b = truth[y * width + x]!;
      if (a && b) inter++;
      if (a || b) union++;
    }
  }
  return union > 0 ? inter / union : 0;
}

/** Share of a region's full-resolution pixels for which `inSet` holds. */
function shareIn(
  result: PairProposals,
  region: { analysisPixelIndices: Uint32Array },
  inSet: (p: number) => boolean,
): number {
  const full = regionFullResolutionIndices(region, result.analysis);
  let n = 0;
  for (const p of full) if (inSet(p)) n++;
  return n / full.length;
}

function oneShadowScene(seed: number): SyntheticScene {
  return renderScene(
    {
      width: W,
      height: H,
      materialAt: () => CONCRETE,
      shadowDistancePx: ellipseDistance(250, 170, 120, 70),
      penumbraPx: 4,
      exposure: 3.8,
      seed,
    },
    [CONCRETE],
  );
}

describe('proposePairs: one shadow on one textured material', () => {
  const scene = oneShadowScene(7);
  const result = proposePairs({ image: scene.image });
  const expected = analyticBeta();

  it('finds the shadow and measures the analytic β within 3 % per channel', () => {
    expect(result.status).toBe('ok');
    const best = result.proposals[0]!;
    for (let c = 0; c < 3; c++) expect(Math.abs(best.beta[c]! / expected[c]! - 1)).toBeLessThan(0.03);
    for (let c = 0; c < 3; c++)
      expect(Math.abs(result.consensusBeta[c]! / expected[c]! - 1)).toBeLessThan(0.1);
  });

  it('proposes shadow pixels in the umbra and lit pixels in full sun (≥ 99 %)', () => {
    for (const p of result.proposals) {
      expect(shareIn(result, p.shadow, (q) => scene.umbra[q] === 1)).toBeGreaterThanOrEqual(0.99);
      expect(shareIn(result, p.lit, (q) => scene.sunlit[q] === 1)).toBeGreaterThanOrEqual(0.99);
    }
  });

  it('gives a shadow mask with IoU ≥ 0.8 against the drawn outline', () => {
    expect(maskIoU(result, scene.inside, W, H)).toBeGreaterThanOrEqual(0.8);
  });

  it('ranks proposals by a confidence in [0, 1] that is the product of its reasons', () => {
    let previous = Infinity;
    for (const p of result.proposals) {
      expect(p.confidence).toBeGreaterThan(0);
      expect(p.confidence).toBeLessThanOrEqual(1);
      expect(p.confidence).toBeLessThanOrEqual(previous);
      previous = p.confidence;
      const product = p.reasons.reduce((s, r) => s * r.value, 1);
      expect(p.confidence).toBeCloseTo(product, 12);
      for (const r of p.reasons) {
        expect(r.value).toBeGreaterThanOrEqual(0);
        expect(r.value).toBeLessThanOrEqual(1);
        expect(r.note.length).toBeGreaterThan(0);
      }
    }
  });

  it('gives outlines and boxes at full resolution that contain the region', () => {
    const best = result.proposals[0]!;
    const box = best.shadow.boundingBoxPx;
    for (const p of regionFullResolutionIndices(best.shadow, result.analysis)) {
      const x = p % W;
      const y = Math.floor(p / W);
      expect(x >= box.x && x < box.x + box.w && y >= box.y && y < box.y + box.h).toBe(true);
    }
    expect(best.shadow.outlinePx.length).toBeGreaterThanOrEqual(3);
    for (const [u, v] of best.shadow.outlinePx) {
      expect(u).toBeGreaterThanOrEqual(0);
      expect(u).toBeLessThanOrEqual(W);
      expect(v).toBeGreaterThanOrEqual(0);
      expect(v).toBeLessThanOrEqual(H);
    }
  });

  it('turns into estimator input that recovers the analytic sun/sky ratio within 5 %', () => {
    const pairs = proposalsPairInputs(result, scene.image);
    expect(pairs.length).toBe(result.proposals.length);
    const estimate = estimateDaylight({
      pairs,
      sunDirectionWorld: [0, COS_SUN, -Math.sin(Math.acos(COS_SUN))],
      frameMeanLuminance: meanRelativeLuminance(scene.image),
    });
    expect(estimate.hasEstimate).toBe(true);
    for (let c = 0; c < 3; c++) {
      const truth = SUN[c]! / SKY[c]!; // E⊥sun / E⊥sky of the render
      expect(Math.abs(estimate.sunToSkyRatio[c]! / truth - 1)).toBeLessThan(0.05);
    }
  });
});

describe('proposePairs: two materials side by side, one shadow across both', () => {
  const scene = renderScene(
    {
      width: W,
      height: H,
      materialAt: (x) => (x < W / 2 ? CONCRETE : RED_BRICK),
      shadowDistancePx: ellipseDistance(240, 160, 150, 70),
      penumbraPx: 4,
      exposure: 3.8,
      seed: 11,
    },
    [CONCRETE, RED_BRICK],
  );
  const result = proposePairs({ image: scene.image });
  const expected = analyticBeta();

  it('pairs each shadow only with lit ground of its own material', () => {
    expect(result.status).toBe('ok');
    for (const p of result.proposals) {
      const onConcrete = (q: number) => scene.materialIndex[q] === 0;
      const shadowConcrete = shareIn(result, p.shadow, onConcrete);
      const litConcrete = shareIn(result, p.lit, onConcrete);
      // Each region lies on one material (≥ 97 %), and both on the same one.
      expect(Math.max(shadowConcrete, 1 - shadowConcrete)).toBeGreaterThanOrEqual(0.97);
      expect(Math.round(shadowConcrete)).toBe(Math.round(litConcrete));
      expect(Math.max(litConcrete, 1 - litConcrete)).toBeGreaterThanOrEqual(0.97);
      for (let c = 0; c < 3; c++) expect(Math.abs(p.beta[c]! / expected[c]! - 1)).toBeLessThan(0.05);
    }
  });

  it('finds the shadow on both materials', () => {
    expect(maskIoU(result, scene.inside, W, H)).toBeGreaterThanOrEqual(0.8);
  });
});

describe('proposePairs: nothing to find', () => {
  it('says no-shadow-found on textured ground without a shadow', () => {
    const scene = renderScene(
      {
        width: W,
        height: H,
        materialAt: () => CONCRETE,
        shadowDistancePx: null,
        penumbraPx: 4,
        exposure: 3.8,
        seed: 9,
      },
      [CONCRETE],
    );
    expect(proposePairs({ image: scene.image }).status).toBe('no-shadow-found');
  });

  it('says no-shadow-found on textured ground of two materials without a shadow', () => {
    const scene = renderScene(
      {
        width: W,
        height: H,
        materialAt: (x) => (x < W / 2 ? CONCRETE : RED_BRICK),
        shadowDistancePx: null,
        penumbraPx: 4,
        exposure: 3.8,
        seed: 13,
      },
      [CONCRETE, RED_BRICK],
    );
    const result = proposePairs({ image: scene.image });
    expect(result.status).toBe('no-shadow-found');
    expect(result.proposals).toEqual([]);
  });

  // A faint shadow-shaped step on a sliver of the view is what shading and sky visibility leave at
  // an object's foot when a cloud covers the sun; a sun shadow of the objects in view is larger. A
  // step that sky light alone cannot make (β_Y ≤ 0.2: deeper than the sky a wall's foot loses) is
  // a sun shadow whatever its size. findPairs.ts asks for 3 % of the view from β_Y ≥ 0.3, none at
  // β_Y ≤ 0.2. Faint: a hazy sky (the sun at 35 %: β_Y ≈ 0.48); deep: a clear one (the sky at
  // 70 %: β_Y ≈ 0.18). The small ellipse is 2.2 % of the image, the large one 16 %.
  it('asks a faint shadow-like step, not a deep one, to cover 3 % of the view', () => {
    const render = (rx: number, ry: number, light: { sunScale?: number; skyScale?: number }) =>
      renderScene(
        {
          width: W,
          height: H,
          materialAt: () => CONCRETE,
          shadowDistancePx: ellipseDistance(W / 2, H / 2, rx, ry),
          penumbraPx: 2,
          // The lit ground at about the same level in both lights.
          exposure:
            3.8 *
            ((COS_SUN * 0.97 + 0.24) /
              (COS_SUN * 0.97 * (light.sunScale ?? 1) + 0.24 * (light.skyScale ?? 1))),
          seed: 17,
          ...light,
        },
        [CONCRETE],
      );
    const hazy = { sunScale: 0.35 };
    const clear = { skyScale: 0.7 };
    const betaY = (light: { sunScale?: number; skyScale?: number }) => {
      const s = light.sunScale ?? 1;
      const k = light.skyScale ?? 1;
      return (0.24 * k) / (COS_SUN * 0.97 * s + 0.24 * k);
    };
    expect(betaY(hazy)).toBeGreaterThan(0.3);
    expect(betaY(clear)).toBeLessThan(0.2);
    const area = (rx: number, ry: number) => (Math.PI * rx * ry) / (W * H);
    const [smallRx, smallRy] = [W / 12, H / 12];
    const [largeRx, largeRy] = [W / 4, H / 5];
    expect(area(smallRx, smallRy)).toBeLessThan(0.03);
    expect(area(largeRx, largeRy)).toBeGreaterThan(0.06);
    expect(proposePairs({ image: render(smallRx, smallRy, hazy).image }).status).toBe('no-shadow-found');
    expect(proposePairs({ image: render(largeRx, largeRy, hazy).image }).status).toBe('ok');
    expect(proposePairs({ image: render(smallRx, smallRy, clear).image }).status).toBe('ok');
  });

  // A darker material of the same chromaticity steps down equally in every channel: no daylight
  // shadow does (the sky is bluer than the sun). One that is also bluer than its neighbour would
  // look like a shadow to this test, and to the method (docs/auto-pairs.md, failure cases).
  it('says no-shadow-found beside a darker material of the same chromaticity', () => {
    const scene = renderScene(
      {
        width: W,
        height: H,
        materialAt: (x) => (x < W / 2 ? CONCRETE : CONCRETE_DARK),
        shadowDistancePx: null,
        penumbraPx: 4,
        exposure: 3.8,
        seed: 5,
      },
      [CONCRETE, CONCRETE_DARK],
    );
    const result = proposePairs({ image: scene.image });
    expect(result.status).toBe('no-shadow-found');
    expect(result.proposals).toEqual([]);
    expect(result.reason.length).toBeGreaterThan(10);
  });

  it('says clipped on a fully clipped image', () => {
    const data = new Float32Array(200 * 150 * 3).fill(1);
    const result = proposePairs({ image: { width: 200, height: 150, data, clipThresholdLinear: 0.96 } });
    expect(result.status).toBe('clipped');
  });

  it('judges clipping inside the region of interest only', () => {
    // The frame's left 70 % clipped (a bright sky), the right 30 % plain ground with no shadow: the
    // whole image is mostly clipped, the region of interest (the right part) is not.
    const scene = renderScene(
      {
        width: W,
        height: H,
        materialAt: () => CONCRETE,
        shadowDistancePx: null,
        penumbraPx: 4,
        exposure: 3.8,
        seed: 7,
      },
      [CONCRETE],
    );
    const { data } = scene.image;
    const split = Math.round(0.7 * W);
    for (let y = 0; y < H; y++)
      for (let x = 0; x < split; x++) data.fill(1, 3 * (y * W + x), 3 * (y * W + x) + 3);
    expect(proposePairs({ image: scene.image }).status).toBe('clipped');
    const roi = { x: split, y: 0, w: W - split, h: H };
    expect(proposePairs({ image: scene.image, regionOfInterest: roi }).status).toBe('no-shadow-found');
  });

  it('says image-too-dark on a black image', () => {
    const data = new Float32Array(200 * 150 * 3);
    const result = proposePairs({ image: { width: 200, height: 150, data, clipThresholdLinear: 0.96 } });
    expect(result.status).toBe('image-too-dark');
  });

  it('says non-finite-pixels on NaN and ∞', () => {
    const data = new Float32Array(200 * 150 * 3).map((_, i) => (i % 2 ? NaN : Infinity));
    const result = proposePairs({ image: { width: 200, height: 150, data, clipThresholdLinear: 0.96 } });
    expect(result.status).toBe('non-finite-pixels');
  });

  it('says invalid-input for what is not a LinearImage, never throwing', () => {
    const bad: unknown[] = [
      null,
      undefined,
      42,
      {},
      { image: null },
      { image: { width: 10, height: 10, data: new Float32Array(5), clipThresholdLinear: 1 } },
      { image: { width: -1, height: 10, data: new Float32Array(0), clipThresholdLinear: 1 } },
      { image: { width: 2.5, height: 2, data: new Float32Array(15), clipThresholdLinear: 1 } },
      { image: { width: 20, height: 20, data: [1, 2, 3], clipThresholdLinear: 1 } },
      { image: { width: 20, height: 20, data: new Float32Array(1200), clipThresholdLinear: NaN } },
    ];
    for (const input of bad) {
      const result = proposePairs(input as { image: LinearImage });
      expect(result.status).toBe('invalid-input');
      expect(result.proposals).toEqual([]);
    }
    const ok = oneShadowScene(3).image;
    expect(proposePairs({ image: ok, regionOfInterest: { x: 400, y: 0, w: 200, h: 10 } }).status).toBe(
      'invalid-input',
    );
    expect(proposePairs({ image: ok }, { erosionPx: NaN }).status).toBe('invalid-input');
    expect(proposePairs({ image: ok, sunDirectionWorld: [0, 0, 0] }).status).toBe('invalid-input');
    expect(
      proposePairs({ image: ok, groundView: { kind: 'homography', pixelFromGround: [1, 2] } }).status,
    ).toBe('invalid-input');
  });

  it('says image-too-small for a few pixels', () => {
    const data = new Float32Array(8 * 8 * 3).fill(0.3);
    expect(proposePairs({ image: { width: 8, height: 8, data, clipThresholdLinear: 0.96 } }).status).toBe(
      'image-too-small',
    );
  });
});

describe('proposePairs: the sun and the ground plane, when known', () => {
  const scene = oneShadowScene(21);

  it('finds no sun shadow with the sun below the horizon', () => {
    const result = proposePairs({ image: scene.image, sunDirectionWorld: [0.3, -0.2, 0.9] });
    expect(result.status).toBe('no-shadow-found');
  });

  it('searches only the ground: a horizon above the shadow keeps it, one below it removes it', () => {
    // A camera at 1.5 m looking level-ish: the horizon is the image row v = cy − fy·tan(pitch).
    const camera = (pitchDeg: number, cy: number) => {
      const p = (pitchDeg * Math.PI) / 180;
      // Camera-to-world: rotation about x by −pitch (looking down), column-major, at (0, 1.5, 0).
      const c = Math.cos(p);
      const s = Math.sin(p);
      return {
        kind: 'camera' as const,
        worldFromCamera: [1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 1.5, 0, 1],
        intrinsics: { fx: 400, fy: 400, cx: W / 2, cy, width: W, height: H },
        plane: {
          point: [0, 0, 0] as [number, number, number],
          normal: [0, 1, 0] as [number, number, number],
        },
      };
    };
    // Level camera with the principal point at row 60: horizon at v = 60, the shadow (rows 100–240) below.
    const kept = proposePairs({ image: scene.image, groundView: camera(0, 60) });
    expect(kept.status).toBe('ok');
    // Principal point at row 300: everything above row 300 is sky; the shadow is not on the ground.
    const removed = proposePairs({ image: scene.image, groundView: camera(0, 300) });
    expect(removed.status).not.toBe('ok');
    let masked = 0;
    for (let p = 0; p < removed.shadowMask.length; p++) {
      if (removed.shadowMask[p] && Math.floor(p / removed.analysis.width) * removed.analysis.blockPx < 300)
        masked++;
    }
    expect(masked).toBe(0);
  });

  it('reads a homography the same way: H = K·[r1 r3 t] of the same level camera', () => {
    // Level camera at (0, 1.5, 0) looking down −z (camera coordinates = world − camera position):
    // a ground point (x, 0, z) lands at u = cx + fx·x/(−z), v = cy + 1.5·fy/(−z), so with w = −z
    // (> 0 in front) H maps [x, z, 1] to [fx·x − cx·z, 1.5·fy − cy·z, −z].
    const homography = (cy: number) => ({
      kind: 'homography' as const,
      pixelFromGround: [400, -W / 2, 0, 0, -cy, 1.5 * 400, 0, -1, 0],
    });
    expect(proposePairs({ image: scene.image, groundView: homography(60) }).status).toBe('ok');
    expect(proposePairs({ image: scene.image, groundView: homography(300) }).status).not.toBe('ok');
  });
});
