/**
 * SLIC as run by the ensemble (one slicImage shared by several seed grids: the coarse sweeps on
 * its compact lattice, its scratch buffers reused run after run, a spatial lower bound that skips
 * the colour term) against a plain statement of the same algorithm written here: every centre's
 * 2S window visited pixel by pixel with a stride, the strict "nearer than the best so far" rule,
 * means over the lattice, then the connected pieces by a depth-first fill with small pieces
 * joining the neighbour met last. Labels must agree pixel for pixel, on random blob images with
 * holes of no measurement, odd and even sizes, 1 to 5 sweeps and the ensemble's three phases.
 */
import { describe, expect, it } from 'vitest';
import { slicImage, slicSuperpixels } from '../../src/pairs/superpixels.js';
import { seededRandom } from '../seededRandom.js';

function referenceSlic(
  rgb: Float32Array,
  valid: Uint8Array,
  width: number,
  height: number,
  gridPx: number,
  m: number,
  iterations: number,
  offset: readonly [number, number],
): { labels: Int32Array; count: number } {
  const gx = Math.max(1, Math.round(width / gridPx));
  const gy = Math.max(1, Math.round(height / gridPx));
  const stepX = width / gx;
  const stepY = height / gy;
  const s = Math.max(stepX, stepY);
  const centres: number[][] = [];
  for (let j = 0; j < gy; j++) {
    for (let i = 0; i < gx; i++) {
      const x = Math.min(width - 1, Math.max(0, Math.floor((i + 0.5 + offset[0]) * stepX)));
      const y = Math.min(height - 1, Math.max(0, Math.floor((j + 0.5 + offset[1]) * stepY)));
      const p = y * width + x;
      centres.push([x, y, rgb[p * 3]!, rgb[p * 3 + 1]!, rgb[p * 3 + 2]!]);
    }
  }
  const n = width * height;
  const labels = new Int32Array(n).fill(-1);
  const spatial = (m * m) / (s * s);
  for (let it = 0; it < iterations; it++) {
    const stride = it === iterations - 1 ? 1 : 2;
    const best = new Float64Array(n).fill(Infinity);
    centres.forEach(([cx, cy, cr, cg, cb], c) => {
      let x0 = Math.max(0, Math.floor(cx! - s));
      let y0 = Math.max(0, Math.floor(cy! - s));
      if (stride === 2) {
        x0 += x0 % 2;
        y0 += y0 % 2;
      }
      for (let y = y0; y <= Math.min(height - 1, Math.ceil(cy! + s)); y += stride) {
        for (let x = x0; x <= Math.min(width - 1, Math.ceil(cx! + s)); x += stride) {
          const p = y * width + x;
          if (!valid[p]) continue;
          const dr = rgb[p * 3]! - cr!;
          const dg = rgb[p * 3 + 1]! - cg!;
          const db = rgb[p * 3 + 2]! - cb!;
          const d = dr * dr + dg * dg + db * db + ((x - cx!) * (x - cx!) + (y - cy!) * (y - cy!)) * spatial;
          if (d < best[p]!) {
            best[p] = d;
            labels[p] = c;
          }
        }
      }
    });
    if (stride === 1) break;
    const sums = centres.map(() => [0, 0, 0, 0, 0, 0]);
    for (let y = 0; y < height; y += 2) {
      for (let x = 0; x < width; x += 2) {
        const p = y * width + x;
        const c = labels[p]!;
        if (c < 0) continue;
        const t = sums[c]!;
        t[0] = t[0]! + x;
        t[1] = t[1]! + y;
        for (let q = 0; q < 3; q++) t[2 + q] = t[2 + q]! + rgb[p * 3 + q]!;
        t[5] = t[5]! + 1;
      }
    }
    sums.forEach((t, c) => {
      if (t[5]! > 0) centres[c] = t.slice(0, 5).map((v) => v / t[5]!);
    });
  }
  // Connected pieces, small ones into the neighbouring piece the fill meets last.
  const minSize = Math.max(4, Math.floor((s * s) / 8));
  const out = new Int32Array(n).fill(-1);
  let count = 0;
  for (let start = 0; start < n; start++) {
    const l = labels[start]!;
    if (l < 0 || out[start]! >= 0) continue;
    const stack = [start];
    const members: number[] = [];
    out[start] = count;
    let adjacent = -1;
    while (stack.length > 0) {
      const p = stack.pop()!;
      members.push(p);
      const x = p % width;
      const neighbours = [x > 0 ? p - 1 : -1, x < width - 1 ? p + 1 : -1, p - width, p + width];
      for (const q of neighbours) {
        if (q < 0 || q >= n) continue;
        if (labels[q] === l) {
          if (out[q]! < 0) {
            out[q] = count;
            stack.push(q);
          }
        } else if (out[q]! >= 0 && out[q] !== count) adjacent = out[q]!;
      }
    }
    if (members.length < minSize && adjacent >= 0) for (const p of members) out[p] = adjacent;
    else count++;
  }
  return { labels: out, count };
}

/** Blobs of log RGB (a few flat patches, noise, a gradient) with holes of no measurement. */
function blobImage(random: () => number, width: number, height: number) {
  const n = width * height;
  const rgb = new Float32Array(n * 3);
  const valid = new Uint8Array(n);
  const blobs = Array.from({ length: 6 }, () => ({
    x: random() * width,
    y: random() * height,
    colour: [random() * 3 - 4, random() * 3 - 4, random() * 3 - 4],
  }));
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const p = y * width + x;
      let nearest = blobs[0]!;
      for (const b of blobs)
        if ((b.x - x) ** 2 + (b.y - y) ** 2 < (nearest.x - x) ** 2 + (nearest.y - y) ** 2) nearest = b;
      for (let c = 0; c < 3; c++) rgb[p * 3 + c] = nearest.colour[c]! + 0.05 * random() + 0.002 * x;
      valid[p] = random() < 0.03 || (x > width / 2 && x < width / 2 + 3 && y < height / 3) ? 0 : 1;
      if (!valid[p]) rgb.fill(0, p * 3, p * 3 + 3);
    }
  }
  // A flat patch: equal colours, so exact ties between centres happen.
  for (let y = 0; y < Math.min(8, height); y++)
    for (let x = 0; x < Math.min(8, width); x++) rgb.fill(-2, (y * width + x) * 3, (y * width + x) * 3 + 3);
  return { rgb, valid };
}

describe('slicSuperpixels on a shared slicImage', () => {
  it('labels every pixel as the plain algorithm does, run after run on one image', () => {
    const random = seededRandom(29);
    const phases: (readonly [number, number])[] = [
      [0, 0],
      [1 / 3, 1 / 3],
      [-1 / 3, -1 / 3],
    ];
    for (let trial = 0; trial < 12; trial++) {
      const width = 17 + Math.floor(random() * 50);
      const height = 15 + Math.floor(random() * 40);
      const gridPx = 4 + Math.floor(random() * 5);
      const iterations = 1 + (trial % 5);
      const { rgb, valid } = blobImage(random, width, height);
      const shared = slicImage(rgb, valid, width, height);
      for (const phase of phases) {
        const got = slicSuperpixels(shared, gridPx, 0.25, iterations, phase);
        const want = referenceSlic(rgb, valid, width, height, gridPx, 0.25, iterations, phase);
        expect(got.count).toBe(want.count);
        expect(Array.from(got.labels)).toEqual(Array.from(want.labels));
      }
    }
  });
});
