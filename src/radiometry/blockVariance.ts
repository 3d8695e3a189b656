/**
 * How a region's log-luminance texture averages out with scale: the variance of its b × b block
 * means, for b = 1, 2, 4, 8, … (the aggregated-variance or variance–time method: Beran 1994,
 * ch. 4.4; for images, the block means of a scale-invariant texture, Field 1987).
 *
 * For white texture (independent pixels) the variance of block means falls as 1/b² — as 1/area —
 * and so does the variance of the region's mean, σ²/N: the pixel noise term the estimator already
 * has. Ground albedo is not white: grain, clumps, slabs and stains are correlated over many pixels
 * and natural textures are close to scale-invariant, so their block means fall more slowly and the
 * mean of a region of N pixels varies by far more than σ²/N. The profile measured here is what
 * src/estimate/textureVariance.ts extrapolates to the whole region.
 *
 * Blocks are the b × b tiles of the image's own grid (aligned at pixel 0) whose every pixel lies
 * in the region and is a measurement (finite, not clipped, positive luminance). A block at 2b is
 * full when its four blocks at b are, and its mean is theirs, so each level costs only the level
 * before it. Levels stop when fewer than `minBlocks` blocks remain.
 */
import type { LinearImage } from './linearImage.js';
import { relativeLuminance } from './luminance.js';

/** The variance of a region's block means of ln(luminance) at scales 1, 2, 4, … pixels. */
export interface BlockVarianceProfile {
  /** Block side b, pixels: 1, 2, 4, … */
  scalesPx: number[];
  /** Full blocks at each scale. */
  blockCounts: number[];
  /** Sample variance (n − 1) of the block means of ln Y at each scale. */
  variances: number[];
  /** Pixels of the region that are measurements (the blocks at b = 1). */
  pixelCount: number;
}

/** Levels with fewer blocks are not measured: a variance from n < 8 values is ±53 % or worse (√(2/(n − 1))). */
export const MIN_PROFILE_BLOCKS = 8;

function sampleVariance(values: Float64Array, full: Uint8Array, count: number): number {
  if (count < 2) return 0;
  let sum = 0;
  for (let i = 0; i < values.length; i++) if (full[i]) sum += values[i]!;
  const mean = sum / count;
  let ss = 0;
  for (let i = 0; i < values.length; i++) if (full[i]) ss += (values[i]! - mean) ** 2;
  return ss / (count - 1);
}

/**
 * The block-variance profile of the pixels `indices` (row-major indices into `image`) of one
 * region. An empty or unmeasurable region gives an empty profile (pixelCount 0).
 */
export function blockVarianceProfile(
  image: LinearImage,
  indices: ArrayLike<number>,
  minBlocks: number = MIN_PROFILE_BLOCKS,
): BlockVarianceProfile {
  const profile: BlockVarianceProfile = { scalesPx: [], blockCounts: [], variances: [], pixelCount: 0 };
  const { width, data, clipThresholdLinear: clip } = image;
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  for (let k = 0; k < indices.length; k++) {
    const p = indices[k]!;
    const x = p % width;
    const y = (p - x) / width;
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
  }
  if (!(x1 >= x0)) return profile;
  // The level grid covers the bounding box from a multiple of the coarsest possible block, so
  // that blocks stay on the image's own grid at every level.
  let w = x1 - x0 + 1;
  let h = y1 - y0 + 1;
  let values = new Float64Array(w * h);
  let full = new Uint8Array(w * h);
  let count = 0;
  for (let k = 0; k < indices.length; k++) {
    const p = indices[k]!;
    const r = data[3 * p]!;
    const g = data[3 * p + 1]!;
    const b = data[3 * p + 2]!;
    if (!(r < clip && g < clip && b < clip)) continue; // clipped or not finite
    const y = relativeLuminance(r, g, b);
    if (!(y > 0 && Number.isFinite(y))) continue;
    const x = p % width;
    const cell = ((p - x) / width - y0) * w + (x - x0);
    if (full[cell]) continue;
    full[cell] = 1;
    values[cell] = Math.log(y);
    count++;
  }
  profile.pixelCount = count;
  let scale = 1;
  let ox = x0; // the current level's grid origin, in pixels (a multiple of `scale`)
  let oy = y0;
  while (count >= minBlocks || (scale === 1 && count >= 2)) {
    profile.scalesPx.push(scale);
    profile.blockCounts.push(count);
    profile.variances.push(sampleVariance(values, full, count));
    // The next level: blocks of 2·scale on the image grid, each full when its four children are.
    const nextScale = 2 * scale;
    const nox = Math.floor(ox / nextScale) * nextScale;
    const noy = Math.floor(oy / nextScale) * nextScale;
    const nw = Math.ceil((ox + w * scale - nox) / nextScale);
    const nh = Math.ceil((oy + h * scale - noy) / nextScale);
    const nValues = new Float64Array(nw * nh);
    const nFull = new Uint8Array(nw * nh);
    const children = new Uint8Array(nw * nh);
    for (let j = 0; j < h; j++) {
      for (let i = 0; i < w; i++) {
        const cell = j * w + i;
        if (!full[cell]) continue;
        const ni = Math.floor((ox + i * scale - nox) / nextScale);
        const nj = Math.floor((oy + j * scale - noy) / nextScale);
        const n = nj * nw + ni;
        children[n]!++;
        nValues[n]! += values[cell]!;
      }
    }
    count = 0;
    for (let n = 0; n < nw * nh; n++) {
      if (children[n] !== 4) continue;
      nFull[n] = 1;
      nValues[n]! /= 4;
      count++;
    }
    values = nValues;
    full = nFull;
    w = nw;
    h = nh;
    ox = nox;
    oy = noy;
    scale = nextScale;
    if (count < minBlocks) break;
  }
  return profile;
}
