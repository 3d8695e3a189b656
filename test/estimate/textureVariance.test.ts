// The texture-scaling model (src/estimate/textureVariance.ts) against closed forms: profiles built
// as V(b) = V₁·b^(−2α) give α back; the pooled α is the inverse-variance mean of its slopes
// (Var ln s² = 2/(n − 1)); the region's excess variance is V(b*)·(b*²/N)^α − V(1)/N. Then the whole
// path on images of known texture: white noise (no excess: the pixel noise already counts it) and
// i.i.d. tiles of T × T pixels (a region of R × R aligned pixels has Var(mean) = s²·T²/R² + σ²/R²).
import { describe, expect, it } from 'vitest';
import {
  correlatedTextureVariance,
  textureScalingExponent,
  WHITE_TEXTURE_EXPONENT,
} from '../../src/estimate/textureVariance.js';
import { blockVarianceProfile, type BlockVarianceProfile } from '../../src/radiometry/blockVariance.js';
import type { LinearImage } from '../../src/radiometry/linearImage.js';
import { rectPixelIndices } from '../../src/radiometry/patchStatistics.js';

function profile(v1: number, alpha: number, counts: number[], pixelCount = counts[0]!): BlockVarianceProfile {
  const scalesPx = counts.map((_, k) => 2 ** k);
  return {
    scalesPx,
    blockCounts: counts,
    variances: scalesPx.map((b) => v1 * b ** (-2 * alpha)),
    pixelCount,
  };
}

function normals(seed: number): () => number {
  let s = seed >>> 0;
  const uniform = () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
}

function greyImage(width: number, height: number, z: (x: number, y: number) => number): LinearImage {
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++)
      data.fill(Math.exp(z(x, y)), 3 * (y * width + x), 3 * (y * width + x) + 3);
  return { width, height, data, clipThresholdLinear: 1 };
}

describe('textureScalingExponent', () => {
  it('gives back the α of a power-law profile', () => {
    for (const alpha of [0, 0.3, 0.5, 1]) {
      expect(textureScalingExponent([profile(0.03, alpha, [4096, 1024, 256, 64])])).toBeCloseTo(alpha, 12);
    }
  });

  it('pools the slopes of several profiles with the inverse variance of each slope', () => {
    const a = profile(0.03, 0.2, [1000, 250]);
    const b = profile(0.05, 0.8, [100, 25, 9]);
    const w = (n0: number, n1: number) => 1 / ((2 / (n0 - 1) + 2 / (n1 - 1)) / Math.log(4) ** 2);
    const expected =
      (0.2 * w(1000, 250) + 0.8 * w(100, 25) + 0.8 * w(25, 9)) / (w(1000, 250) + w(100, 25) + w(25, 9));
    expect(textureScalingExponent([a, b])).toBeCloseTo(expected, 12);
  });

  it('clamps to [0, 1] and is white (1) without two scales', () => {
    expect(textureScalingExponent([profile(0.03, -0.4, [1000, 250, 60])])).toBe(0);
    expect(textureScalingExponent([profile(0.03, 1.7, [1000, 250, 60])])).toBe(1);
    expect(textureScalingExponent([profile(0.03, 0.5, [40])])).toBe(WHITE_TEXTURE_EXPONENT);
    expect(textureScalingExponent([])).toBe(WHITE_TEXTURE_EXPONENT);
  });
});

describe('correlatedTextureVariance', () => {
  it('is V(b*)·(b*²/N)^α − V(1)/N', () => {
    const p: BlockVarianceProfile = {
      scalesPx: [1, 2, 4],
      blockCounts: [1024, 256, 64],
      variances: [0.04, 0.02, 0.01],
      pixelCount: 1024,
    };
    expect(correlatedTextureVariance(p, 0.5)).toBeCloseTo(0.01 * Math.sqrt(16 / 1024) - 0.04 / 1024, 15);
    expect(correlatedTextureVariance(p, 1)).toBeCloseTo((0.01 * 16) / 1024 - 0.04 / 1024, 15);
    // No averaging at all (α = 0): the region's mean varies as its coarsest blocks do.
    expect(correlatedTextureVariance(p, 0)).toBeCloseTo(0.01 - 0.04 / 1024, 15);
  });

  it('is 0 for white texture extrapolated as white, and for an empty profile', () => {
    const white = profile(0.04, 1, [4096, 1024, 256]);
    expect(correlatedTextureVariance(white, 1)).toBeCloseTo(0, 15);
    expect(
      correlatedTextureVariance({ scalesPx: [], blockCounts: [], variances: [], pixelCount: 0 }, 0.5),
    ).toBe(0);
  });

  it('finds no excess in white noise: the pixel standard error already holds it', () => {
    const rand = normals(3);
    const image = greyImage(128, 128, () => 0.2 * rand() - 1);
    const p = blockVarianceProfile(image, rectPixelIndices(image, { x: 0, y: 0, w: 128, h: 128 }));
    const alpha = textureScalingExponent([p]);
    expect(alpha).toBeGreaterThan(0.95);
    // Against the white variance of the mean, 0.04/16384: at most a fifth of it on top.
    expect(correlatedTextureVariance(p, alpha)).toBeLessThan(0.2 * (0.04 / 16384));
  });

  it('overstates, within 10×, the mean of i.i.d. 8-px tiles (s = 0.1) over white noise (σ = 0.2) in a region of 64 tiles', () => {
    const rand = normals(11);
    const tiles = Array.from({ length: 32 * 32 }, () => 0.1 * rand());
    const image = greyImage(
      256,
      256,
      (x, y) => tiles[Math.floor(y / 8) * 32 + Math.floor(x / 8)]! + 0.2 * rand() - 1,
    );
    // A 64 × 64 region on the tile grid: 64 tiles, Var(mean) = 0.01·64/4096 + 0.04/4096.
    const region = rectPixelIndices(image, { x: 64, y: 64, w: 64, h: 64 });
    const p = blockVarianceProfile(image, region);
    const alpha = textureScalingExponent([p]);
    const excess = correlatedTextureVariance(p, alpha);
    const analyticExcess = (0.01 * 64) / 4096; // beyond the white σ²/N
    // Tiles have a finite correlation length (flat below 8 px, 1/area above); the power law fitted
    // across it keeps falling as slowly beyond, so for a region of many tiles it errs on the side
    // of more variance (measured: 4.1× at 64 × 64, 3.7× at 128 × 128). A region of few tiles
    // (16 × 16: 4) sees only its own blocks' spread, which leaves out its mean's, and understates
    // (0.05×) unless α comes from larger regions too — why α is pooled over all proposals.
    expect(excess).toBeGreaterThan(analyticExcess);
    expect(excess).toBeLessThan(10 * analyticExcess);
    expect(excess).toBeGreaterThan(10 * (0.04 / 4096));
  });
});
