/**
 * Superpixels: SLIC (Achanta et al. 2012) on the log-RGB analysis image, then every label made one
 * connected piece. Log RGB because a sun shadow is a per-channel *factor* (Eq. 6–7: P' = β·P), so in
 * log space it is the same step everywhere whatever the albedo, and dark ground gets the same
 * resolution as bright ground. Written here rather than taken from a package: the npm SLIC ports
 * work on 8-bit RGBA canvases (sRGB or Lab), not on float log radiance with invalid pixels.
 *
 * References
 * - Achanta, R. et al. (2012). SLIC superpixels compared to state-of-the-art superpixel methods.
 *   IEEE TPAMI 34(11): D = d_colour² + (d_xy / S)²·m², assignment within 2S × 2S of each centre.
 */
import { scratchF32, scratchF64, scratchI32 } from './scratchBuffers.js';

export interface Superpixels {
  /** Per analysis pixel: its superpixel, or −1 for a pixel that is no measurement. */
  labels: Int32Array;
  count: number;
}

/**
 * What every SLIC run on one image shares (findPairs.ts runs three, one per seed grid), computed
 * once: the 2 × 2 lattice of the coarse sweeps as its own compact image, each sweep's starting
 * distances (+∞ for a measurement, −∞ for none: no centre is nearer, so such a pixel keeps label −1
 * without a validity test in the inner loop), and the scratch buffers the runs use one after the
 * other.
 */
export interface SlicImage {
  width: number;
  height: number;
  /** width × height × 3 log-linear values. */
  logRgb: Float32Array;
  bestStart: Float64Array;
  /** The lattice: pixels (2i, 2j), ⌈width/2⌉ × ⌈height/2⌉. */
  latticeWidth: number;
  latticeHeight: number;
  latticeRgb: Float32Array;
  latticeBestStart: Float64Array;
  best: Float64Array;
  labels: Int32Array;
  latticeBest: Float64Array;
  latticeLabels: Int32Array;
  stack: Int32Array;
  stackX: Int32Array;
  /** The span fill's seeds: at most one per pixel and one per span filled, so 2 per pixel. */
  spanStack: Int32Array;
  members: Int32Array;
}

/**
 * @param logRgb width × height × 3 log-linear values
 * @param valid  1 where the pixel is a measurement
 */
export function slicImage(logRgb: Float32Array, valid: Uint8Array, width: number, height: number): SlicImage {
  const n = width * height;
  const bestStart = scratchF64('slic.bestStart', n);
  for (let p = 0; p < n; p++) bestStart[p] = valid[p] ? Infinity : -Infinity;
  const latticeWidth = (width + 1) >> 1;
  const latticeHeight = (height + 1) >> 1;
  const m = latticeWidth * latticeHeight;
  const latticeRgb = scratchF32('slic.latticeRgb', m * 3);
  const latticeBestStart = scratchF64('slic.latticeBestStart', m);
  for (let j = 0, q = 0; j < latticeHeight; j++) {
    for (let i = 0; i < latticeWidth; i++, q++) {
      const p = 2 * j * width + 2 * i;
      latticeRgb[q * 3] = logRgb[p * 3]!;
      latticeRgb[q * 3 + 1] = logRgb[p * 3 + 1]!;
      latticeRgb[q * 3 + 2] = logRgb[p * 3 + 2]!;
      latticeBestStart[q] = bestStart[p]!;
    }
  }
  return {
    width,
    height,
    logRgb,
    bestStart,
    latticeWidth,
    latticeHeight,
    latticeRgb,
    latticeBestStart,
    best: scratchF64('slic.best', n),
    labels: scratchI32('slic.labels', n),
    latticeBest: scratchF64('slic.latticeBest', m),
    latticeLabels: scratchI32('slic.latticeLabels', m),
    stack: scratchI32('slic.stack', n),
    stackX: scratchI32('slic.stackX', n),
    spanStack: scratchI32('slic.spanStack', 2 * n + 1),
    members: scratchI32('slic.members', n),
  };
}

/**
 * @param image the image's log RGB and shared buffers (slicImage); runs on one image may not
 *   overlap (they share its scratch), and the labels returned are scratch too: valid until the
 *   next run (segmentation.ts reads them into its merged labels at once)
 * @param gridPx S, the seed spacing in pixels
 * @param compactness m, log units per S of distance: how strongly position counts against colour
 * @param seedOffset the seed grid's phase, as fractions of the seed spacing in x and y (each in
 *   (−0.5, 0.5); 0: seeds at the cell centres). The ensemble (findPairs.ts) runs several phases,
 *   so no decision rests on where one grid happens to put its superpixel boundaries.
 */
export function slicSuperpixels(
  image: SlicImage,
  gridPx: number,
  compactness: number,
  iterations: number,
  seedOffset: readonly [number, number] = [0, 0],
): Superpixels {
  const { width, height, logRgb } = image;
  const gx = Math.max(1, Math.round(width / gridPx));
  const gy = Math.max(1, Math.round(height / gridPx));
  const stepX = width / gx;
  const stepY = height / gy;
  const s = Math.max(stepX, stepY);
  const k = gx * gy;
  // centre: x, y, r, g, b
  const centre = new Float64Array(k * 5);
  for (let j = 0; j < gy; j++) {
    for (let i = 0; i < gx; i++) {
      const c = j * gx + i;
      const x = Math.min(width - 1, Math.max(0, Math.floor((i + 0.5 + seedOffset[0]) * stepX)));
      const y = Math.min(height - 1, Math.max(0, Math.floor((j + 0.5 + seedOffset[1]) * stepY)));
      const p = y * width + x;
      centre[c * 5] = x;
      centre[c * 5 + 1] = y;
      centre[c * 5 + 2] = logRgb[p * 3]!;
      centre[c * 5 + 3] = logRgb[p * 3 + 1]!;
      centre[c * 5 + 4] = logRgb[p * 3 + 2]!;
    }
  }
  const spatial = (compactness * compactness) / (s * s);
  const sums = new Float64Array(k * 6);
  // Coarse to fine: every sweep but the last assigns and averages only the pixels of a 2 × 2
  // lattice (a quarter of them; a superpixel of S = 10 still holds ~25), which moves the centres
  // as the full sweep would up to sampling; the last sweep assigns every pixel to the centres so
  // found. Five sweeps then cost two full ones.
  const { labels, best, latticeLabels, latticeBest } = image;
  const { latticeWidth: lw, latticeHeight: lh } = image;
  // A pixel no window reaches keeps the label it had: −1, or on the lattice the coarse sweeps'.
  labels.fill(-1);
  latticeLabels.fill(-1);
  for (let it = 0; it < iterations; it++) {
    if (it === iterations - 1) {
      for (let j = 0; j < lh; j++)
        for (let i = 0; i < lw; i++) labels[2 * j * width + 2 * i] = latticeLabels[j * lw + i]!;
      best.set(image.bestStart);
      assignSweep(logRgb, centre, k, width, height, 1, s, spatial, width, height, best, labels);
      break; // the labels are final; the centres are not needed again
    }
    latticeBest.set(image.latticeBestStart);
    assignSweep(
      image.latticeRgb,
      centre,
      k,
      lw,
      lh,
      2,
      s,
      spatial,
      width,
      height,
      latticeBest,
      latticeLabels,
    );
    updateCentres(image.latticeRgb, latticeLabels, lw, lh, k, sums, centre);
  }
  return relabelConnected(image, Math.max(4, Math.floor((s * s) / 8)));
}

/**
 * One assignment sweep over the pixels (x, y) = (scale·i, scale·j) of a `columns` × `rows` image
 * (scale 1: the analysis image; 2: its lattice): each pixel takes the centre of least
 * D = d_colour² + d_xy²·m²/S² among those whose 2S window holds it; ties go to the lower centre.
 * Its own function, so the engine optimises it whole rather than by on-stack replacement inside
 * the loop over sweeps. A centre's spatial term alone bounds its D from below (d_colour² ≥ 0, and
 * a float sum of numbers ≥ 0 is no less than any of them), so a pixel whose best D is already at
 * most that term is skipped without its colour: the labels are exactly the full computation's.
 */
function assignSweep(
  rgb: Float32Array,
  centre: Float64Array,
  k: number,
  columns: number,
  rows: number,
  scale: number,
  s: number,
  spatial: number,
  width: number,
  height: number,
  best: Float64Array,
  labels: Int32Array,
): void {
  for (let c = 0; c < k; c++) {
    const cx = centre[c * 5]!;
    const cy = centre[c * 5 + 1]!;
    const cr = centre[c * 5 + 2]!;
    const cg = centre[c * 5 + 3]!;
    const cb = centre[c * 5 + 4]!;
    // The window in analysis pixels, then the lattice points inside it (the first even x and y
    // at or after its start, as the strided sweep this replaces visited).
    const x0 = Math.max(0, Math.floor(cx - s));
    const x1 = Math.min(width - 1, Math.ceil(cx + s));
    const y0 = Math.max(0, Math.floor(cy - s));
    const y1 = Math.min(height - 1, Math.ceil(cy + s));
    const i0 = Math.ceil(x0 / scale);
    const i1 = Math.min(columns - 1, Math.floor(x1 / scale));
    const j0 = Math.ceil(y0 / scale);
    const j1 = Math.min(rows - 1, Math.floor(y1 / scale));
    for (let j = j0; j <= j1; j++) {
      const dy = j * scale - cy;
      const dy2 = dy * dy;
      for (let i = i0, p = j * columns + i0; i <= i1; i++, p++) {
        const dx = i * scale - cx;
        const ds = (dx * dx + dy2) * spatial;
        const b = best[p]!;
        if (ds >= b) continue;
        const o = p * 3;
        const dr = rgb[o]! - cr;
        const dg = rgb[o + 1]! - cg;
        const db = rgb[o + 2]! - cb;
        const d = dr * dr + dg * dg + db * db + ds;
        if (d < b) {
          best[p] = d;
          labels[p] = c;
        }
      }
    }
  }
}

/** Moves every centre to the mean position and log RGB of its lattice pixels (x, y) = (2i, 2j). */
function updateCentres(
  rgb: Float32Array,
  labels: Int32Array,
  columns: number,
  rows: number,
  k: number,
  sums: Float64Array,
  centre: Float64Array,
): void {
  sums.fill(0);
  for (let j = 0, p = 0; j < rows; j++) {
    for (let i = 0; i < columns; i++, p++) {
      const c = labels[p]!;
      if (c < 0) continue;
      const o = c * 6;
      sums[o] = sums[o]! + 2 * i;
      sums[o + 1] = sums[o + 1]! + 2 * j;
      sums[o + 2] = sums[o + 2]! + rgb[p * 3]!;
      sums[o + 3] = sums[o + 3]! + rgb[p * 3 + 1]!;
      sums[o + 4] = sums[o + 4]! + rgb[p * 3 + 2]!;
      sums[o + 5] = sums[o + 5]! + 1;
    }
  }
  for (let c = 0; c < k; c++) {
    const m = sums[c * 6 + 5]!;
    if (m === 0) continue;
    for (let q = 0; q < 5; q++) centre[c * 5 + q] = sums[c * 6 + q]! / m;
  }
}

/**
 * Splits every label into its 4-connected pieces and merges pieces smaller than `minSize` into the
 * neighbouring piece met first, so each superpixel is one connected region of a useful size.
 * Which neighbouring piece a small piece joins is the one a depth-first fill visiting the
 * neighbours in a fixed order (left, right, up, down) sees last (fillDepthFirst). A piece's pixels
 * do not depend on how it is filled, and only a small piece needs that order; so every piece is
 * filled by spans (a row's run of its label at once, then the runs above and below it), and only
 * a piece that turns out small is filled again depth first to find its neighbour. The pieces are
 * numbered in the order their first pixel comes in the image, as before.
 */
function relabelConnected(image: SlicImage, minSize: number): Superpixels {
  const { labels, width, height, spanStack: stack, members } = image;
  const n = width * height;
  const out = scratchI32('slic.out', n).fill(-1); // read by the graph and the merge, then dropped
  let count = 0;
  for (let start = 0; start < n; start++) {
    const l = labels[start]!;
    if (l < 0 || out[start]! >= 0) continue;
    // Span fill: each seed popped grows into its row's run of label l; the rows above and below
    // that run get a seed at the start of each stretch of unfilled label-l pixels.
    let top = 1;
    let size = 0;
    stack[0] = start;
    while (top > 0) {
      const p = stack[--top]!;
      if (out[p]! >= 0) continue;
      const row = p - (p % width);
      let x0 = p - row;
      let x1 = x0;
      while (x0 > 0 && labels[row + x0 - 1] === l && out[row + x0 - 1]! < 0) x0--;
      while (x1 < width - 1 && labels[row + x1 + 1] === l && out[row + x1 + 1]! < 0) x1++;
      for (let q = row + x0; q <= row + x1; q++) {
        out[q] = count;
        members[size++] = q;
      }
      if (row > 0) top = seedRow(labels, out, stack, top, l, row - width + x0, row - width + x1);
      if (row + width < n) top = seedRow(labels, out, stack, top, l, row + width + x0, row + width + x1);
    }
    if (size >= minSize) {
      count++;
      continue;
    }
    // A small piece: filled again depth first (the same pixels), to find the neighbour it joins.
    for (let i = 0; i < size; i++) out[members[i]!] = -1;
    const fill = fillDepthFirst(image, out, start, count);
    if (fill.adjacent >= 0) {
      for (let i = 0; i < fill.size; i++) out[members[i]!] = fill.adjacent;
    } else {
      count++;
    }
  }
  return { labels: out, count };
}

/** Pushes a seed for each stretch of unfilled pixels of label `l` in the row span [q0, q1]. */
function seedRow(
  labels: Int32Array,
  out: Int32Array,
  stack: Int32Array,
  top: number,
  l: number,
  q0: number,
  q1: number,
): number {
  let inside = false;
  for (let q = q0; q <= q1; q++) {
    const open = labels[q] === l && out[q]! < 0;
    if (open && !inside) stack[top++] = q;
    inside = open;
  }
  return top;
}

/**
 * The piece of `start`'s label that holds `start`, filled with `count` depth first, the
 * neighbours visited left, right, up, down; its pixels are left in `image.members`. `adjacent` is
 * the last pixel's piece met outside it that was already numbered (−1: none). Unrolled, with each
 * pixel's column kept on a second stack instead of a division.
 */
function fillDepthFirst(
  image: SlicImage,
  out: Int32Array,
  start: number,
  count: number,
): { size: number; adjacent: number } {
  const { labels, width, stack, stackX, members } = image;
  const n = width * image.height;
  const l = labels[start]!;
  let top = 1;
  let size = 0;
  stack[0] = start;
  stackX[0] = start % width;
  out[start] = count;
  let adjacent = -1;
  while (top > 0) {
    top--;
    const p = stack[top]!;
    const x = stackX[top]!;
    members[size++] = p;
    if (x > 0) {
      const q = p - 1;
      const oq = out[q]!;
      if (labels[q] === l) {
        if (oq < 0) {
          out[q] = count;
          stack[top] = q;
          stackX[top++] = x - 1;
        }
      } else if (oq >= 0 && oq !== count) adjacent = oq;
    }
    if (x < width - 1) {
      const q = p + 1;
      const oq = out[q]!;
      if (labels[q] === l) {
        if (oq < 0) {
          out[q] = count;
          stack[top] = q;
          stackX[top++] = x + 1;
        }
      } else if (oq >= 0 && oq !== count) adjacent = oq;
    }
    if (p >= width) {
      const q = p - width;
      const oq = out[q]!;
      if (labels[q] === l) {
        if (oq < 0) {
          out[q] = count;
          stack[top] = q;
          stackX[top++] = x;
        }
      } else if (oq >= 0 && oq !== count) adjacent = oq;
    }
    if (p + width < n) {
      const q = p + width;
      const oq = out[q]!;
      if (labels[q] === l) {
        if (oq < 0) {
          out[q] = count;
          stack[top] = q;
          stackX[top++] = x;
        }
      } else if (oq >= 0 && oq !== count) adjacent = oq;
    }
  }
  return { size, adjacent };
}
