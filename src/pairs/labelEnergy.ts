/**
 * The shadow labelling's energy on a region graph (shadowLabels.ts states it), built once per β*
 * mode for ICM (shadowLabels.ts) and the block moves after it (labelBlocks.ts):
 *   E(x) = Σ w · min(‖(μ_a + x_a·d*) − (μ_b + x_b·d*)‖², T²)
 * over the graph's boundaries and the supported pairs that meet through a penumbra strip.
 *
 * References
 * - Besag, J. (1986). On the statistical analysis of dirty pictures. JRSS B 48(3) (ICM).
 */
import type { RegionGraph } from './regionGraph.js';
import type { ShadowEdge } from './shadowEdges.js';

export interface LabelEnergy {
  readonly graph: RegionGraph;
  /** 1 where a region may be shadow: relit by 1/β* (μ + d*) it stays below the clip level. */
  readonly canBeShadow: Uint8Array;
  /** Regions by size, smallest first (the order ICM visits them). */
  readonly order: readonly number[];
  /** One boundary term, min(‖(μ_a + x_a·d*) − (μ_b + x_b·d*)‖², T²). */
  readonly cost: (a: number, xa: number, b: number, xb: number) => number;
  /** Each graph boundary's four costs from either side: [8e + 4·side + 2·x_near + x_far]. */
  readonly edgeCosts: Float64Array;
  /** Per region, the supported pairs it meets through a penumbra strip: (other region, length). */
  readonly through: readonly (readonly { b: number; w: number }[])[];
  /** T², the truncation. */
  readonly truncation2: number;
}

/** The `through` list of every region that meets no supported pair through a strip. */
const NONE_THROUGH: { b: number; w: number }[] = [];

/** Each graph's regions by size, smallest first (ties in index order: the sort is stable). */
const orderBySize = new WeakMap<RegionGraph, readonly number[]>();

export function labelEnergy(
  graph: RegionGraph,
  consensusStep: readonly [number, number, number],
  supportedEdges: readonly ShadowEdge[],
  maxLogLinear: number,
  truncationLog: number,
): LabelEnergy {
  const { count, meanLog: m, edgeA, edgeB, size } = graph;
  const d = consensusStep;
  // A region cannot be in shadow if relit by 1/β* it would be brighter than the clip level.
  const canBeShadow = new Uint8Array(count);
  for (let i = 0; i < count; i++) {
    let ok = size[i]! > 0;
    for (let c = 0; c < 3 && ok; c++) if (m[i * 3 + c]! + d[c]! > maxLogLinear) ok = false;
    canBeShadow[i] = ok ? 1 : 0;
  }
  // The supported pairs that meet through a penumbra strip are boundaries of the energy too: the
  // strip's in-between values would otherwise cut the shadow's inside off from its lit ground.
  // Few regions have such a pair: the others share one empty list (never written to).
  const through: { b: number; w: number }[][] = new Array<{ b: number; w: number }[]>(count).fill(
    NONE_THROUGH,
  );
  const own = (r: number) => (through[r] === NONE_THROUGH ? (through[r] = []) : through[r]!);
  for (const e of supportedEdges) {
    if (!(e.throughOutline > 0)) continue;
    own(e.dark).push({ b: e.bright, w: e.throughOutline });
    own(e.bright).push({ b: e.dark, w: e.throughOutline });
  }
  // Small regions first: a speck's label should follow its surroundings before the large region
  // around it weighs the speck's boundary (else a shadow region with texture specks still labelled
  // lit inside it would flip to lit first).
  // The order depends on the graph alone, and every β* mode tried labels the same graphs.
  let order = orderBySize.get(graph);
  if (!order) {
    order = Array.from(size.keys()).sort((p, q) => size[p]! - size[q]!);
    orderBySize.set(graph, order);
  }
  const truncation2 = truncationLog * truncationLog;
  const cost = (a: number, xa: number, b: number, xb: number) => {
    let s = 0;
    for (let c = 0; c < 3; c++) {
      const diff = m[a * 3 + c]! + xa * d[c]! - (m[b * 3 + c]! + xb * d[c]!);
      s += diff * diff;
    }
    return Math.min(s, truncation2);
  };
  // Computed once: the sweeps only look them up (the same expressions as cost(), so the same
  // values); side 0 is seen from edgeA[e], 1 from edgeB[e].
  const edgeCount = edgeA.length;
  const edgeCosts = new Float64Array(edgeCount * 8);
  for (let e = 0; e < edgeCount; e++) {
    const a = edgeA[e]!;
    const b = edgeB[e]!;
    for (let x = 0; x < 4; x++) {
      edgeCosts[e * 8 + x] = cost(a, x >> 1, b, x & 1);
      edgeCosts[e * 8 + 4 + x] = cost(b, x >> 1, a, x & 1);
    }
  }
  return { graph, canBeShadow, order, cost, edgeCosts, through, truncation2 };
}

/**
 * Iterated conditional modes on `labels` (in place): each region that may be shadow takes the
 * label of lower energy given its neighbours', smallest first, until a sweep changes nothing.
 */
export function icmSweeps(energy: LabelEnergy, labels: Uint8Array, maxSweeps: number): void {
  const { graph, canBeShadow, order, cost, edgeCosts, through } = energy;
  const { edgeA, edgeB, edgeLength, edgesOf } = graph;
  for (let sweep = 0; sweep < maxSweeps; sweep++) {
    let changed = 0;
    for (const i of order) {
      if (!canBeShadow[i]) continue;
      let e0 = 0;
      let e1 = 0;
      for (const e of edgesOf[i]!) {
        const side = edgeA[e] === i ? 0 : 1;
        const j = side === 0 ? edgeB[e]! : edgeA[e]!;
        const w = edgeLength[e]!;
        const base = e * 8 + side * 4 + labels[j]!;
        e0 += w * edgeCosts[base]!;
        e1 += w * edgeCosts[base + 2]!;
      }
      for (const t of through[i]!) {
        e0 += t.w * cost(i, 0, t.b, labels[t.b]!);
        e1 += t.w * cost(i, 1, t.b, labels[t.b]!);
      }
      const next = e1 < e0 ? 1 : e0 < e1 ? 0 : labels[i]!;
      if (next !== labels[i]) {
        labels[i] = next;
        changed++;
      }
    }
    if (changed === 0) break;
  }
}
