// The block-variance profile against images whose block means are known in closed form: a
// checkerboard of 4 × 4 tiles (block means ±a up to 4 px, exactly 0 from 8 px) and white noise
// (variance σ²/b², within the sampling error of a variance from n blocks).
import { describe, expect, it } from 'vitest';
import { blockVarianceProfile } from '../../src/radiometry/blockVariance.js';
import type { LinearImage } from '../../src/radiometry/linearImage.js';
import { rectPixelIndices } from '../../src/radiometry/patchStatistics.js';

/** A grey image whose ln(luminance) is z(x, y) (relative luminance of r = g = b = Y is Y). */
function greyImage(width: number, height: number, z: (x: number, y: number) => number): LinearImage {
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++)
      data.fill(Math.exp(z(x, y)), 3 * (y * width + x), 3 * (y * width + x) + 3);
  return { width, height, data, clipThresholdLinear: 1 };
}

/** Seeded normal deviates (mulberry32 + Box–Muller). */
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

describe('blockVarianceProfile', () => {
  it('gives a 4-px checkerboard ±a the variance n·a²/(n − 1) up to 4 px and 0 at 8 px', () => {
    const a = 0.1;
    const image = greyImage(64, 64, (x, y) => ((Math.floor(x / 4) + Math.floor(y / 4)) % 2 ? a : -a) - 1);
    const p = blockVarianceProfile(image, rectPixelIndices(image, { x: 0, y: 0, w: 64, h: 64 }));
    expect(p.pixelCount).toBe(4096);
    // 32 px would leave 4 blocks, fewer than 8: not measured.
    expect(p.scalesPx).toEqual([1, 2, 4, 8, 16]);
    expect(p.blockCounts).toEqual([4096, 1024, 256, 64, 16]);
    for (let k = 0; k < 3; k++) {
      const n = p.blockCounts[k]!;
      expect(p.variances[k]).toBeCloseTo((n * a * a) / (n - 1), 6);
    }
    for (let k = 3; k < p.variances.length; k++) expect(p.variances[k]).toBeLessThan(1e-12);
  });

  it('counts only blocks wholly inside the region, on the image grid, and stops below 8 blocks', () => {
    const image = greyImage(40, 40, (x) => 0.01 * x - 1);
    // A 10 × 10 region from (3, 3): 100 pixels, 2-px blocks 4 × 4 = 16 (x 4–11), 4-px blocks 2 × 2 = 4.
    const p = blockVarianceProfile(image, rectPixelIndices(image, { x: 3, y: 3, w: 10, h: 10 }));
    expect(p.scalesPx).toEqual([1, 2]);
    expect(p.blockCounts).toEqual([100, 16]);
  });

  it('leaves clipped and non-positive pixels out, and an empty region empty', () => {
    const image = greyImage(8, 8, () => -1);
    image.data.fill(1, 0, 3); // pixel 0 clipped
    image.data.fill(0, 3, 6); // pixel 1 black
    const p = blockVarianceProfile(image, rectPixelIndices(image, { x: 0, y: 0, w: 8, h: 8 }));
    expect(p.pixelCount).toBe(62);
    expect(blockVarianceProfile(image, []).pixelCount).toBe(0);
    expect(blockVarianceProfile(image, []).variances).toEqual([]);
  });

  it('gives white noise of variance σ² the variance σ²/b² (within 4 standard errors of a variance)', () => {
    const sigma = 0.2;
    const rand = normals(7);
    const image = greyImage(256, 256, () => sigma * rand() - 1);
    const p = blockVarianceProfile(image, rectPixelIndices(image, { x: 0, y: 0, w: 256, h: 256 }));
    for (let k = 0; k < p.scalesPx.length; k++) {
      const b = p.scalesPx[k]!;
      const n = p.blockCounts[k]!;
      const expected = (sigma * sigma) / (b * b);
      expect(Math.abs(p.variances[k]! / expected - 1)).toBeLessThan(4 * Math.sqrt(2 / (n - 1)));
    }
  });
});
