/**
 * The log images every segmentation of the ensemble reads, computed once per analysis image:
 * log RGB and log luminance of the valid pixels, a [1 2 1]² blur of the log RGB over valid pixels
 * only (for SLIC: it calms sensor noise and JPEG blocks without crossing invalid pixels), and that
 * blur prepared for SLIC (its lattice and buffers, superpixels.ts).
 */
import type { AnalysisImage } from './analysisImage.js';
import { scratchF32 } from './scratchBuffers.js';
import { slicImage, type SlicImage } from './superpixels.js';

export interface LogImages {
  /** Log RGB per valid pixel (3 per pixel). */
  raw: Float32Array;
  /** Log luminance per valid pixel. */
  logY: Float32Array;
  /** Log RGB blurred by [1 2 1]² over valid pixels (what SLIC clusters). */
  smooth: Float32Array;
  /** `smooth` prepared for SLIC once for every member (superpixels.ts). */
  slic: SlicImage;
}

/**
 * One [1 2 1] pass along x (stride 1) or y (stride `width`) of `src` into `out`; a neighbour that
 * is no measurement or beyond the image's edge drops out of the weights.
 */
function blur121(
  src: Float32Array,
  out: Float32Array,
  valid: Uint8Array,
  width: number,
  height: number,
  alongX: boolean,
): void {
  const stride = alongX ? 1 : width;
  const limit = alongX ? width : height;
  for (let y = 0, p = 0; y < height; y++) {
    for (let x = 0; x < width; x++, p++) {
      if (!valid[p]) {
        out[p * 3] = 0;
        out[p * 3 + 1] = 0;
        out[p * 3 + 2] = 0;
        continue;
      }
      const i = alongX ? x : y;
      const o = p * 3;
      let w = 2;
      let r = 2 * src[o]!;
      let g = 2 * src[o + 1]!;
      let b = 2 * src[o + 2]!;
      if (i > 0 && valid[p - stride]) {
        const q = o - 3 * stride;
        w++;
        r += src[q]!;
        g += src[q + 1]!;
        b += src[q + 2]!;
      }
      if (i < limit - 1 && valid[p + stride]) {
        const q = o + 3 * stride;
        w++;
        r += src[q]!;
        g += src[q + 1]!;
        b += src[q + 2]!;
      }
      // Dividing by 4 or 2 is multiplying by 0.25 or 0.5, exactly (a power of two): the common
      // cases skip the division.
      if (w === 4) {
        out[o] = r * 0.25;
        out[o + 1] = g * 0.25;
        out[o + 2] = b * 0.25;
      } else if (w === 2) {
        out[o] = r * 0.5;
        out[o + 1] = g * 0.5;
        out[o + 2] = b * 0.5;
      } else {
        out[o] = r / w;
        out[o + 1] = g / w;
        out[o + 2] = b / w;
      }
    }
  }
}

/** @param floor the linear level below which values are raised to it before the log */
export function logImages(a: AnalysisImage, valid: Uint8Array, floor: number): LogImages {
  const { width, height, rgb } = a;
  const n = width * height;
  // Scratch (scratchBuffers.ts): every value a reader sees is written below (0 where invalid).
  const raw = scratchF32('log.raw', n * 3);
  const logY = scratchF32('log.logY', n);
  for (let p = 0; p < n; p++) {
    if (!valid[p]) {
      raw[p * 3] = 0;
      raw[p * 3 + 1] = 0;
      raw[p * 3 + 2] = 0;
      logY[p] = 0;
      continue;
    }
    const r = Math.max(rgb[p * 3]!, floor);
    const g = Math.max(rgb[p * 3 + 1]!, floor);
    const b = Math.max(rgb[p * 3 + 2]!, floor);
    raw[p * 3] = Math.log(r);
    raw[p * 3 + 1] = Math.log(g);
    raw[p * 3 + 2] = Math.log(b);
    logY[p] = Math.log(0.2126 * r + 0.7152 * g + 0.0722 * b); // Eq. 11 weights
  }
  const alongX = scratchF32('log.alongX', n * 3);
  blur121(raw, alongX, valid, width, height, true);
  const smooth = scratchF32('log.smooth', n * 3);
  blur121(alongX, smooth, valid, width, height, false);
  return { raw, logY, smooth, slic: slicImage(smooth, valid, width, height) };
}
