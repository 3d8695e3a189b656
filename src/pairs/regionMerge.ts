/**
 * Merges neighbouring superpixels of nearly the same log RGB into regions, so a shadow's inside and
 * its lit surroundings each become few large regions and the step across the shadow's outline is
 * measured between them rather than between small pieces of texture.
 *
 * Kruskal-style (as Felzenszwalb & Huttenlocher 2004, with a fixed threshold): the superpixel
 * boundaries in increasing order of their step; two regions merge when the means of the regions
 * they now belong to differ by less than `maxStepLog`, so a slow ramp cannot chain a merge across
 * a shadow's penumbra. The threshold must stay below half the smallest shadow step accepted (a
 * penumbra row splits it in two): see findPairs.ts.
 *
 * References
 * - Felzenszwalb, P. F. & Huttenlocher, D. P. (2004). Efficient graph-based image segmentation.
 *   IJCV 59(2).
 */
import type { RegionGraph } from './regionGraph.js';

/** @param out where the region labels are written (spLabels.length), by default a new array */
export function mergeRegions(
  graph: RegionGraph,
  spLabels: Int32Array,
  maxStepLog: number,
  out: Int32Array = new Int32Array(spLabels.length),
): { labels: Int32Array; count: number } {
  const { count, meanLog: m, size, edgeA, edgeB } = graph;
  const parent = new Int32Array(count);
  for (let i = 0; i < count; i++) parent[i] = i;
  const find = (i: number): number => {
    while (parent[i] !== i) {
      parent[i] = parent[parent[i]!]!;
      i = parent[i]!;
    }
    return i;
  };
  const sum = new Float64Array(count * 3);
  const n = new Float64Array(count);
  for (let i = 0; i < count; i++) {
    n[i] = size[i]!;
    for (let c = 0; c < 3; c++) sum[i * 3 + c] = m[i * 3 + c]! * size[i]!;
  }
  const distance = (a: number, b: number) => {
    let s = 0;
    for (let c = 0; c < 3; c++) {
      const d = sum[a * 3 + c]! / n[a]! - sum[b * 3 + c]! / n[b]!;
      s += d * d;
    }
    return Math.sqrt(s);
  };
  // The boundaries by increasing step, ties in index order (as a stable sort of them would).
  // Only those below the threshold are sorted: the walk stops at the first one above it.
  const e0 = edgeA.length;
  const step = new Float64Array(e0);
  const below = new Int32Array(e0);
  let nBelow = 0;
  for (let e = 0; e < e0; e++) {
    step[e] = distance(edgeA[e]!, edgeB[e]!);
    if (step[e]! < maxStepLog) below[nBelow++] = e;
  }
  const order = below.subarray(0, nBelow).sort((p, q) => step[p]! - step[q]! || p - q);
  for (let k = 0; k < nBelow; k++) {
    const e = order[k]!;
    const a = find(edgeA[e]!);
    const b = find(edgeB[e]!);
    if (a === b || !(n[a]! > 0 && n[b]! > 0) || distance(a, b) >= maxStepLog) continue;
    parent[b] = a;
    n[a] = n[a]! + n[b]!;
    for (let c = 0; c < 3; c++) sum[a * 3 + c] = sum[a * 3 + c]! + sum[b * 3 + c]!;
  }
  // New ids in the order the regions are first met in the image; each superpixel's root looked
  // up once, not once per pixel.
  const rootOf = new Int32Array(count);
  for (let i = 0; i < count; i++) rootOf[i] = find(i);
  const newId = new Int32Array(count).fill(-1);
  let next = 0;
  const labels = out;
  for (let p = 0; p < spLabels.length; p++) {
    const l = spLabels[p]!;
    if (l < 0) {
      labels[p] = -1;
      continue;
    }
    const r = rootOf[l]!;
    let id = newId[r]!;
    if (id < 0) {
      id = next++;
      newId[r] = id;
    }
    labels[p] = id;
  }
  return { labels, count: next };
}
