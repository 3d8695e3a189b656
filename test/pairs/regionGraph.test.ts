/**
 * regionGraph (sums in runs of one label) and mergeRegions (a typed index sort, one root lookup
 * per superpixel) against plain statements of what they compute, written here: per-pixel sums,
 * inner pixels (all four neighbours in the region), a Map of boundary pairs in first-seen order;
 * a merge over the boundaries stably sorted by step. Equal to the last bit, on random labellings.
 */
import { describe, expect, it } from 'vitest';
import { regionGraph, type RegionGraph } from '../../src/pairs/regionGraph.js';
import { mergeRegions } from '../../src/pairs/regionMerge.js';
import { seededRandom } from '../seededRandom.js';

function referenceGraph(
  labels: Int32Array,
  count: number,
  rgb: Float32Array,
  logY: Float32Array,
  width: number,
  height: number,
) {
  const size = new Array<number>(count).fill(0);
  const sum = new Array<number>(count * 3).fill(0);
  const all = Array.from({ length: count }, () => [0, 0]);
  const inner = Array.from({ length: count }, () => [0, 0, 0]);
  const pairs = new Map<string, number>();
  const at = (x: number, y: number) =>
    x < 0 || y < 0 || x >= width || y >= height ? -1 : labels[y * width + x]!;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const p = y * width + x;
      const l = labels[p]!;
      if (l < 0) continue;
      size[l]!++;
      for (let c = 0; c < 3; c++) sum[l * 3 + c] = sum[l * 3 + c]! + rgb[p * 3 + c]!;
      for (const q of [at(x + 1, y), at(x, y + 1)]) {
        if (q < 0 || q === l) continue;
        const key = `${Math.min(l, q)},${Math.max(l, q)}`;
        pairs.set(key, (pairs.get(key) ?? 0) + 1);
      }
      const ly = logY[p]!;
      all[l]![0] = all[l]![0]! + ly;
      all[l]![1] = all[l]![1]! + ly * ly;
      if ([at(x - 1, y), at(x + 1, y), at(x, y - 1), at(x, y + 1)].every((q) => q === l)) {
        inner[l]![0]!++;
        inner[l]![1] = inner[l]![1]! + ly;
        inner[l]![2] = inner[l]![2]! + ly * ly;
      }
    }
  }
  const meanLog = sum.map((v, i) => (size[Math.floor(i / 3)]! > 0 ? v / size[Math.floor(i / 3)]! : 0));
  const textureLog = size.map((m, l) => {
    if (m === 0) return 0;
    const [k, sIn, s2In] = inner[l]!;
    const [sy, sy2, w] = k! >= 4 ? [sIn!, s2In!, k!] : [all[l]![0]!, all[l]![1]!, m];
    return Math.sqrt(Math.max(0, sy2 / w - (sy / w) ** 2));
  });
  const edges = [...pairs].map(([key, length]) => [...key.split(',').map(Number), length]);
  return { size, meanLog, textureLog, edges };
}

function randomLabelling(random: () => number, width: number, height: number, count: number) {
  const labels = new Int32Array(width * height);
  // Rows copy the row above with changes, so regions have insides and runs of every length.
  for (let x = 0; x < width; x++) labels[x] = Math.floor(random() * count) - (random() < 0.1 ? count : 0);
  for (let p = width; p < labels.length; p++)
    labels[p] = random() < 0.2 ? Math.floor(random() * count) : labels[p - width]!;
  for (let p = 0; p < labels.length; p++) if (labels[p]! < 0 || random() < 0.02) labels[p] = -1;
  const rgb = new Float32Array(labels.length * 3).map(() => random() * 4 - 5);
  const logY = new Float32Array(labels.length).map(() => random() * 4 - 5);
  return { labels, rgb, logY };
}

const edgeList = (g: RegionGraph) => Array.from(g.edgeA, (a, i) => [a, g.edgeB[i]!, g.edgeLength[i]!]);

describe('regionGraph and mergeRegions', () => {
  it('regionGraph equals the per-pixel sums and first-seen boundary pairs', () => {
    const random = seededRandom(17);
    for (let trial = 0; trial < 20; trial++) {
      const width = 5 + Math.floor(random() * 40);
      const height = 5 + Math.floor(random() * 30);
      const count = 2 + Math.floor(random() * 12);
      const { labels, rgb, logY } = randomLabelling(random, width, height, count);
      const want = referenceGraph(labels, count, rgb, logY, width, height);
      const got = regionGraph(labels, count, rgb, width, height, logY);
      expect(Array.from(got.size)).toEqual(want.size);
      expect(Array.from(got.meanLog)).toEqual(want.meanLog);
      expect(Array.from(got.textureLog)).toEqual(want.textureLog);
      expect(edgeList(got)).toEqual(want.edges);
      for (let e = 0; e < got.edgeA.length; e++) {
        expect(got.edgesOf[got.edgeA[e]!]).toContain(e);
        expect(got.edgesOf[got.edgeB[e]!]).toContain(e);
      }
      const bare = regionGraph(labels, count, rgb, width, height, logY, false);
      expect(Array.from(bare.meanLog)).toEqual(want.meanLog);
      expect(edgeList(bare)).toEqual(want.edges);
    }
  });

  it('mergeRegions equals a merge over the boundaries stably sorted by step', () => {
    const random = seededRandom(23);
    for (let trial = 0; trial < 20; trial++) {
      const width = 8 + Math.floor(random() * 30);
      const height = 8 + Math.floor(random() * 30);
      const count = 4 + Math.floor(random() * 20);
      const { labels, logY } = randomLabelling(random, width, height, count);
      // Colours on a coarse grid of values, so equal steps (ties) occur.
      const rgb = new Float32Array(labels.length * 3);
      const colour = Array.from({ length: count }, () => [0, 1, 2].map(() => Math.floor(random() * 4) * 0.1));
      for (let p = 0; p < labels.length; p++)
        if (labels[p]! >= 0) for (let c = 0; c < 3; c++) rgb[p * 3 + c] = colour[labels[p]!]![c]!;
      const graph = regionGraph(labels, count, rgb, width, height, logY, false);
      const got = mergeRegions(graph, labels, 0.2);
      // Reference: union-find over the boundaries in stable order of their step.
      const parent = Array.from({ length: count }, (_, i) => i);
      const find = (i: number): number => (parent[i] === i ? i : (parent[i] = find(parent[i]!)));
      const n = Array.from(graph.size);
      const sum = Array.from({ length: count }, (_, i) =>
        [0, 1, 2].map((c) => graph.meanLog[i * 3 + c]! * n[i]!),
      );
      const dist = (a: number, b: number) =>
        Math.sqrt([0, 1, 2].reduce((s, c) => s + (sum[a]![c]! / n[a]! - sum[b]![c]! / n[b]!) ** 2, 0));
      const order = Array.from(graph.edgeA, (a, e) => ({ e, d: dist(a, graph.edgeB[e]!) })).sort(
        (p, q) => p.d - q.d,
      );
      for (const { e, d } of order) {
        if (d >= 0.2) break;
        const a = find(graph.edgeA[e]!);
        const b = find(graph.edgeB[e]!);
        if (a === b || !(n[a]! > 0 && n[b]! > 0) || dist(a, b) >= 0.2) continue;
        parent[b] = a;
        n[a] = n[a]! + n[b]!;
        for (let c = 0; c < 3; c++) sum[a]![c] = sum[a]![c]! + sum[b]![c]!;
      }
      const ids = new Map<number, number>();
      const want = Array.from(labels, (l) => {
        if (l < 0) return -1;
        const r = find(l);
        if (!ids.has(r)) ids.set(r, ids.size);
        return ids.get(r)!;
      });
      expect(got.count).toBe(ids.size);
      expect(Array.from(got.labels)).toEqual(want);
    }
  });
});
