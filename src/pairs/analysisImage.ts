/**
 * The analysis image: the input box-filtered down by an integer block so its long side is at most
 * `maxSidePx`. Averaging in linear light keeps each analysis pixel a radiance (Eq. 6–7 hold for the
 * means), and an integer block keeps the map back to full-resolution pixels exact.
 *
 * A block with any clipped or non-finite input pixel is marked and is no measurement: its mean
 * would mix a saturated value into a radiance. Near-black blocks are marked too (their code steps
 * and noise make a ratio meaningless).
 */
import type { LinearImage } from '../radiometry/linearImage.js';
import type { PixelRect } from '../radiometry/patchStatistics.js';
import { scratchF32, scratchU8 } from './scratchBuffers.js';

/** Per analysis pixel: why it is no measurement (0: it is one). */
export const PIXEL_VALID = 0;
export const PIXEL_CLIPPED = 1;
export const PIXEL_NON_FINITE = 2;
export const PIXEL_NEAR_BLACK = 3;
export const PIXEL_OUTSIDE_ROI = 4;

export interface AnalysisImage {
  width: number;
  height: number;
  blockPx: number;
  /** width × height × 3 linear means. */
  rgb: Float32Array;
  /** width × height flags: PIXEL_VALID, PIXEL_CLIPPED, … */
  flag: Uint8Array;
}

/** Below the clip level and above −∞ in every channel: finite and unclipped (NaN fails). */
function plain(r: number, g: number, b: number, clip: number): boolean {
  return r < clip && g < clip && b < clip && r > -Infinity && g > -Infinity && b > -Infinity;
}

export function analysisBlockPx(width: number, height: number, maxSidePx: number): number {
  return Math.max(1, Math.ceil(Math.max(width, height) / maxSidePx));
}

/**
 * @param reuse true: the image's buffers are proposePairs' scratch (scratchBuffers.ts), valid
 *   until its next call; for a caller that keeps the image only for the length of one call
 */
export function makeAnalysisImage(
  image: LinearImage,
  maxSidePx: number,
  nearBlackLinear: number,
  roi?: PixelRect,
  reuse = false,
): AnalysisImage {
  const { width: fw, height: fh, data, clipThresholdLinear: clip } = image;
  const b = analysisBlockPx(fw, fh, maxSidePx);
  const width = Math.ceil(fw / b);
  const height = Math.ceil(fh / b);
  const rgb = reuse
    ? scratchF32('analysis.rgb', width * height * 3).fill(0)
    : new Float32Array(width * height * 3);
  const flag = reuse ? scratchU8('analysis.flag', width * height) : new Uint8Array(width * height);
  for (let ay = 0; ay < height; ay++) {
    const y1 = Math.min((ay + 1) * b, fh);
    for (let ax = 0; ax < width; ax++) {
      const x1 = Math.min((ax + 1) * b, fw);
      let r = 0;
      let g = 0;
      let bl = 0;
      let n = 0;
      let f = PIXEL_VALID;
      // A whole 2 × 2 block (the common case: 640 px → 320) of four pixels below the clip level
      // and above −∞ is summed unrolled, in the order the loop below would add them; any other
      // block goes through the loop, which also sorts out why a pixel is no measurement.
      const o = (ay * b * fw + ax * b) * 3;
      const o2 = o + fw * 3;
      if (
        b === 2 &&
        x1 - ax * b === 2 &&
        y1 - ay * b === 2 &&
        plain(data[o]!, data[o + 1]!, data[o + 2]!, clip) &&
        plain(data[o + 3]!, data[o + 4]!, data[o + 5]!, clip) &&
        plain(data[o2]!, data[o2 + 1]!, data[o2 + 2]!, clip) &&
        plain(data[o2 + 3]!, data[o2 + 4]!, data[o2 + 5]!, clip)
      ) {
        r += data[o]!;
        g += data[o + 1]!;
        bl += data[o + 2]!;
        r += data[o + 3]!;
        g += data[o + 4]!;
        bl += data[o + 5]!;
        r += data[o2]!;
        g += data[o2 + 1]!;
        bl += data[o2 + 2]!;
        r += data[o2 + 3]!;
        g += data[o2 + 4]!;
        bl += data[o2 + 5]!;
        n = 4;
      } else
        for (let y = ay * b; y < y1 && f === PIXEL_VALID; y++) {
          for (let x = ax * b, o = (y * fw + ax * b) * 3; x < x1; x++, o += 3) {
            const pr = data[o]!;
            const pg = data[o + 1]!;
            const pb = data[o + 2]!;
            // The common case first: below the clip level and above −∞ is finite and unclipped
            // (NaN fails every comparison); anything else is sorted out by the tests after it.
            if (plain(pr, pg, pb, clip)) {
              r += pr;
              g += pg;
              bl += pb;
              n++;
              continue;
            }
            if (!(Number.isFinite(pr) && Number.isFinite(pg) && Number.isFinite(pb))) {
              f = PIXEL_NON_FINITE;
              break;
            }
            if (pr >= clip || pg >= clip || pb >= clip) {
              f = PIXEL_CLIPPED;
              break;
            }
            r += pr;
            g += pg;
            bl += pb;
            n++;
          }
        }
      const a = ay * width + ax;
      if (f === PIXEL_VALID) {
        r /= n;
        g /= n;
        bl /= n;
        if (Math.min(r, g, bl) < nearBlackLinear) f = PIXEL_NEAR_BLACK;
        rgb[a * 3] = r;
        rgb[a * 3 + 1] = g;
        rgb[a * 3 + 2] = bl;
      }
      if (roi && (ax * b < roi.x || ay * b < roi.y || x1 > roi.x + roi.w || y1 > roi.y + roi.h)) {
        f = PIXEL_OUTSIDE_ROI;
      }
      flag[a] = f;
    }
  }
  return { width, height, blockPx: b, rgb, flag };
}
