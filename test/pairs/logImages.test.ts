/**
 * logImages (computed once per analysis image for the whole ensemble, into reused buffers)
 * against the definitions written out here: ln of each channel raised to the floor, ln of the
 * Eq. 11 luminance, and the [1 2 1] blur along x then y in which a neighbour that is no
 * measurement or off the image drops out of the weights; invalid pixels read 0. Called twice on
 * different images of one size, so stale buffer contents would show.
 */
import { describe, expect, it } from 'vitest';
import { PIXEL_NEAR_BLACK, PIXEL_VALID, type AnalysisImage } from '../../src/pairs/analysisImage.js';
import { logImages } from '../../src/pairs/logImages.js';
import { seededRandom } from '../seededRandom.js';

function image(random: () => number, width: number, height: number): { a: AnalysisImage; valid: Uint8Array } {
  const n = width * height;
  const rgb = new Float32Array(n * 3);
  for (let i = 0; i < rgb.length; i++) rgb[i] = random() < 0.05 ? 0.0005 : random();
  const flag = new Uint8Array(n);
  const valid = new Uint8Array(n);
  for (let p = 0; p < n; p++) {
    flag[p] = random() < 0.1 ? PIXEL_NEAR_BLACK : PIXEL_VALID;
    valid[p] = flag[p] === PIXEL_VALID ? 1 : 0;
  }
  return { a: { width, height, blockPx: 1, rgb, flag }, valid };
}

describe('logImages', () => {
  it('equals the direct computation of log RGB, log Y and the blur over valid pixels', () => {
    const random = seededRandom(5);
    const floor = 0.0012;
    for (const [width, height] of [
      [23, 17],
      [23, 17],
      [40, 9],
    ] as const) {
      const { a, valid } = image(random, width, height);
      const got = logImages(a, valid, floor);
      const n = width * height;
      const raw = new Float32Array(n * 3);
      const logY = new Float32Array(n);
      for (let p = 0; p < n; p++) {
        if (!valid[p]) continue;
        const v = [0, 1, 2].map((c) => Math.max(a.rgb[p * 3 + c]!, floor));
        for (let c = 0; c < 3; c++) raw[p * 3 + c] = Math.log(v[c]!);
        logY[p] = Math.log(0.2126 * v[0]! + 0.7152 * v[1]! + 0.0722 * v[2]!);
      }
      const blur = (src: Float32Array, dx: number, dy: number) => {
        const out = new Float32Array(n * 3);
        for (let y = 0; y < height; y++) {
          for (let x = 0; x < width; x++) {
            const p = y * width + x;
            if (!valid[p]) continue;
            for (let c = 0; c < 3; c++) {
              let sum = 2 * src[p * 3 + c]!;
              let w = 2;
              for (const k of [-1, 1]) {
                const qx = x + k * dx;
                const qy = y + k * dy;
                const q = qy * width + qx;
                if (qx < 0 || qy < 0 || qx >= width || qy >= height || !valid[q]) continue;
                sum += src[q * 3 + c]!;
                w++;
              }
              out[p * 3 + c] = sum / w;
            }
          }
        }
        return out;
      };
      expect(Array.from(got.raw)).toEqual(Array.from(raw));
      expect(Array.from(got.logY)).toEqual(Array.from(logY));
      expect(Array.from(got.smooth)).toEqual(Array.from(blur(blur(raw, 1, 0), 0, 1)));
      expect(got.slic.width).toBe(width);
      expect(Array.from(got.slic.logRgb)).toEqual(Array.from(got.smooth));
    }
  });
});
