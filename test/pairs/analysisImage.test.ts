/**
 * makeAnalysisImage (its 2 × 2 blocks summed unrolled, every other block through the general loop)
 * against a plain statement of what it computes, written here: per block, the first reason in
 * pixel order that a pixel is no measurement (non-finite, clipped), else the mean of its pixels in
 * linear light added in pixel order, near black below the level, else outside the region of interest.
 * Equal to the last bit on random images with clipped, NaN and ±∞ pixels, odd and even sizes
 * (partial blocks at the edges), blocks of 1, 2 and 3, with and without a region of interest.
 */
import { describe, expect, it } from 'vitest';
import {
  makeAnalysisImage,
  PIXEL_CLIPPED,
  PIXEL_NEAR_BLACK,
  PIXEL_NON_FINITE,
  PIXEL_OUTSIDE_ROI,
  PIXEL_VALID,
} from '../../src/pairs/analysisImage.js';
import type { LinearImage } from '../../src/radiometry/linearImage.js';
import type { PixelRect } from '../../src/radiometry/patchStatistics.js';
import { seededRandom } from '../seededRandom.js';

function referenceAnalysis(image: LinearImage, b: number, nearBlack: number, roi?: PixelRect) {
  const { width: fw, height: fh, data, clipThresholdLinear: clip } = image;
  const width = Math.ceil(fw / b);
  const height = Math.ceil(fh / b);
  const rgb = new Float32Array(width * height * 3);
  const flag = new Uint8Array(width * height);
  for (let ay = 0; ay < height; ay++) {
    for (let ax = 0; ax < width; ax++) {
      const sum = [0, 0, 0];
      let n = 0;
      let f = PIXEL_VALID;
      const x1 = Math.min((ax + 1) * b, fw);
      const y1 = Math.min((ay + 1) * b, fh);
      scan: for (let y = ay * b; y < y1; y++) {
        for (let x = ax * b; x < x1; x++) {
          const v = [0, 1, 2].map((c) => data[(y * fw + x) * 3 + c]!);
          if (!v.every(Number.isFinite)) {
            f = PIXEL_NON_FINITE;
            break scan;
          }
          if (v.some((c) => c >= clip)) {
            f = PIXEL_CLIPPED;
            break scan;
          }
          for (let c = 0; c < 3; c++) sum[c] = sum[c]! + v[c]!;
          n++;
        }
      }
      const a = ay * width + ax;
      if (f === PIXEL_VALID) {
        const mean = sum.map((s) => s / n);
        if (Math.min(...mean) < nearBlack) f = PIXEL_NEAR_BLACK;
        for (let c = 0; c < 3; c++) rgb[a * 3 + c] = mean[c]!;
      }
      // A block not wholly inside the region of interest is outside it, whatever its pixels
      // (clipped, non-finite or near black): the image's shares are of the region's blocks.
      if (roi && (ax * b < roi.x || ay * b < roi.y || x1 > roi.x + roi.w || y1 > roi.y + roi.h))
        f = PIXEL_OUTSIDE_ROI;
      flag[a] = f;
    }
  }
  return { width, height, rgb, flag };
}

describe('makeAnalysisImage', () => {
  it('gives the plain statement’s means and flags, to the bit', () => {
    const random = seededRandom(5);
    const specials = [Number.NaN, Infinity, -Infinity, 1, 2, -0, 0];
    for (let trial = 0; trial < 36; trial++) {
      const b = 1 + (trial % 3);
      const maxSide = 12;
      const fw = (maxSide - 1) * b + 1 + Math.floor(random() * b); // long side → exactly block b
      const fh = 3 + Math.floor(random() * (fw - 3));
      const data = new Float32Array(fw * fh * 3);
      for (let i = 0; i < data.length; i++) {
        const u = random();
        data[i] = u < 0.02 ? specials[Math.floor(random() * specials.length)]! : random() * random();
      }
      const image: LinearImage = { width: fw, height: fh, data, clipThresholdLinear: 0.95 };
      const roi =
        trial % 2 === 0 ? undefined : { x: 1, y: 1, w: Math.max(1, fw - 3), h: Math.max(1, fh - 2) };
      const got = makeAnalysisImage(image, maxSide, 0.01, roi);
      const want = referenceAnalysis(image, b, 0.01, roi);
      expect(got.blockPx).toBe(b);
      expect([got.width, got.height]).toEqual([want.width, want.height]);
      expect(Array.from(got.flag)).toEqual(Array.from(want.flag));
      expect(Array.from(got.rgb)).toEqual(Array.from(want.rgb));
    }
  });
});
