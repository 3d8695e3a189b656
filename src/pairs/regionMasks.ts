/**
 * Pixel masks of proposed regions: erosion away from the shadow's edge, outlines and boxes.
 */
import type { PixelRect } from '../radiometry/patchStatistics.js';
import type { AnalysisGeometry } from './proposal.js';

/**
 * Removes from `mask` (1 = in) every pixel within `radiusPx` (Chebyshev distance) of a pixel that is
 * not in it, or of the image edge: the penumbra, the mixed pixels of the box filter and JPEG's
 * ringing lie along region boundaries. Two passes of a separable running minimum.
 */
export function erode(mask: Uint8Array, width: number, height: number, radiusPx: number): Uint8Array {
  if (radiusPx <= 0) return mask.slice();
  const r = Math.round(radiusPx);
  const tmp = new Uint8Array(mask.length);
  const out = new Uint8Array(mask.length);
  const left = new Int32Array(width);
  const up = new Int32Array(height);
  for (let y = 0; y < height; y++) {
    let run = 0; // in-pixels seen in a row so far, to the left
    const row = y * width;
    for (let x = 0; x < width; x++) {
      run = mask[row + x] ? run + 1 : 0;
      left[x] = run;
    }
    run = 0;
    for (let x = width - 1; x >= 0; x--) {
      run = mask[row + x] ? run + 1 : 0;
      tmp[row + x] = left[x]! > r && run > r ? 1 : 0;
    }
  }
  for (let x = 0; x < width; x++) {
    let run = 0;
    for (let y = 0; y < height; y++) {
      run = tmp[y * width + x] ? run + 1 : 0;
      up[y] = run;
    }
    run = 0;
    for (let y = height - 1; y >= 0; y--) {
      run = tmp[y * width + x] ? run + 1 : 0;
      out[y * width + x] = up[y]! > r && run > r ? 1 : 0;
    }
  }
  return out;
}

/**
 * Both erosions of a two-class labelling of regions at once: a pixel's class is 0 (no
 * measurement: region −1), 2 (its region is shadow, `shadowOfRegion`) or 1, and a pixel is kept,
 * with its class as its value, when every pixel within `radiusPx` (Chebyshev) has its class and
 * lies inside the image — the same as `erode` of its class's mask. Rows first: a run of one class
 * keeps its pixels r or more from both of its ends (written as the class); then columns, walked
 * row by row with one run counter per column (a run of one class that passed the row test): a run
 * 2r + 1 long keeps its pixel r rows up. Only rows `rowFrom`…`rowTo` are asked for: the passes run
 * over them and r rows either side, and rows outside them are left undefined in `out`. The class
 * is read from the region labels as the runs are walked, so no per-pixel class image is made.
 * `out` and `scratch` (regionLabels.length each) may be passed in to be reused; `out` is returned.
 */
export function erodeRegionClasses(
  regionLabels: Int32Array,
  shadowOfRegion: Uint8Array,
  width: number,
  height: number,
  radiusPx: number,
  rowFrom = 0,
  rowTo = height - 1,
  out: Uint8Array = new Uint8Array(regionLabels.length),
  scratch: Uint8Array = new Uint8Array(regionLabels.length),
): Uint8Array {
  const r = Math.round(radiusPx);
  const y0 = Math.max(0, rowFrom - Math.max(0, r));
  const y1 = Math.min(height - 1, rowTo + Math.max(0, r));
  if (y1 < y0) return out;
  const lo = y0 * width;
  const hi = (y1 + 1) * width;
  if (r <= 0) {
    for (let p = lo; p < hi; p++) {
      const l = regionLabels[p]!;
      out[p] = l < 0 ? 0 : shadowOfRegion[l] ? 2 : 1;
    }
    return out;
  }
  out.fill(0, lo, hi);
  const rowPass = scratch;
  rowPass.fill(0, lo, hi);
  for (let row = lo; row < hi; row += width) {
    let x = 0;
    while (x < width) {
      let l = regionLabels[row + x]!;
      const c = l < 0 ? 0 : shadowOfRegion[l] ? 2 : 1;
      let end = x + 1;
      // The run goes on through every label of the same class (a new label is looked up once).
      for (; end < width; end++) {
        const next = regionLabels[row + end]!;
        if (next === l) continue;
        if ((next < 0 ? 0 : shadowOfRegion[next] ? 2 : 1) !== c) break;
        l = next;
      }
      if (c !== 0 && end - x > 2 * r) rowPass.fill(c, row + x + r, row + end - r);
      x = end;
    }
  }
  const runLength = new Int32Array(width);
  const runClass = new Uint8Array(width);
  const span = 2 * r + 1;
  const up = r * width;
  for (let row = lo; row < hi; row += width) {
    for (let x = 0, p = row; x < width; x++, p++) {
      const c = rowPass[p]!;
      if (c === 0) {
        runLength[x] = 0;
        continue;
      }
      let run = runLength[x]!;
      if (run > 0 && runClass[x] === c) run++;
      else {
        run = 1;
        runClass[x] = c;
      }
      runLength[x] = run;
      if (run >= span) out[p - up] = c;
    }
  }
  return out;
}

/** The indices of the set pixels, ascending. */
export function maskIndices(mask: Uint8Array): Uint32Array {
  let n = 0;
  for (const v of mask) if (v) n++;
  const out = new Uint32Array(n);
  let k = 0;
  for (let p = 0; p < mask.length; p++) if (mask[p]) out[k++] = p;
  return out;
}

/** Bounding box in full-resolution pixels of analysis pixels, clipped to the full image. */
export function boundingBoxPx(indices: Uint32Array, analysis: AnalysisGeometry): PixelRect {
  const { width, blockPx: b, fullWidth, fullHeight } = analysis;
  if (indices.length === 0) return { x: 0, y: 0, w: 0, h: 0 };
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  for (const p of indices) {
    const x = p % width;
    const y = (p - x) / width;
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
  }
  const fx0 = x0 * b;
  const fy0 = y0 * b;
  return {
    x: fx0,
    y: fy0,
    w: Math.min((x1 + 1) * b, fullWidth) - fx0,
    h: Math.min((y1 + 1) * b, fullHeight) - fy0,
  };
}

/**
 * The convex hull (Andrew's monotone chain; Andrew 1979) of the pixels' corners, in full-resolution
 * pixels, counter-clockwise on screen starting at the leftmost-top corner.
 */
export function outlinePx(indices: Uint32Array, analysis: AnalysisGeometry): [number, number][] {
  const { width, blockPx: b, fullWidth, fullHeight } = analysis;
  // Per row, only the leftmost and rightmost pixels can carry hull corners.
  let last = 0;
  for (let k = 0; k < indices.length; k++) if (indices[k]! > last) last = indices[k]!;
  const height = Math.floor(last / width) + 1;
  const left = new Int32Array(height).fill(-1);
  const right = new Int32Array(height);
  for (let k = 0; k < indices.length; k++) {
    const p = indices[k]!;
    const x = p % width;
    const y = (p - x) / width;
    if (left[y]! < 0) {
      left[y] = x;
      right[y] = x;
    } else {
      if (x < left[y]!) left[y] = x;
      if (x > right[y]!) right[y] = x;
    }
  }
  const points: [number, number][] = [];
  for (let y = 0; y < height; y++) {
    const xa = left[y]!;
    if (xa < 0) continue;
    const xb = right[y]!;
    const top = y * b;
    const bottom = Math.min((y + 1) * b, fullHeight);
    const l = xa * b;
    const r = Math.min((xb + 1) * b, fullWidth);
    points.push([l, top], [l, bottom], [r, top], [r, bottom]);
  }
  points.sort((p, q) => p[0] - q[0] || p[1] - q[1]);
  if (points.length < 3) return points;
  const cross = (o: [number, number], a: [number, number], c: [number, number]) =>
    (a[0] - o[0]) * (c[1] - o[1]) - (a[1] - o[1]) * (c[0] - o[0]);
  const lower: [number, number][] = [];
  for (const p of points) {
    while (lower.length >= 2 && cross(lower[lower.length - 2]!, lower[lower.length - 1]!, p) <= 0)
      lower.pop();
    lower.push(p);
  }
  const upper: [number, number][] = [];
  for (let i = points.length - 1; i >= 0; i--) {
    const p = points[i]!;
    while (upper.length >= 2 && cross(upper[upper.length - 2]!, upper[upper.length - 1]!, p) <= 0)
      upper.pop();
    upper.push(p);
  }
  lower.pop();
  upper.pop();
  return lower.concat(upper);
}
