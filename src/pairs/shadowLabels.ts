/**
 * Which superpixels lie in the sun shadow, given the shadow's shared step d* = −ln β*.
 *
 * Relighting a shadowed region by 1/β* (adding d* in log space) must make it continue its lit
 * surroundings of the same material; a material edge stays an edge whichever side is relit. So the
 * labelling x (1: shadow) minimises, over the boundaries (a, b) with length w,
 *   E(x) = Σ w · min(‖(μ_a + x_a·d*) − (μ_b + x_b·d*)‖², T²),
 * truncated at T (< ‖d*‖) so that a material edge costs the same under any labelling. The energy
 * is not submodular (no exact graph cut), so it is lowered by iterated conditional modes
 * (Besag 1986) from the dark sides of the edges that carry d*; it converges in a few sweeps and
 * grows the labels from the shadow's outline into its inside. Regions that meet only through a
 * thin penumbra strip (shadowEdges.ts) are joined in the energy by that pair's outline length.
 *
 * References
 * - Besag, J. (1986). On the statistical analysis of dirty pictures. JRSS B 48(3) (ICM).
 */
import type { RegionGraph } from './regionGraph.js';
import type { ShadowEdge } from './shadowEdges.js';

export function shadowLabels(
  graph: RegionGraph,
  consensusStep: readonly [number, number, number],
  supportedEdges: readonly ShadowEdge[],
  maxLogLinear: number,
  truncationLog: number,
  maxSweeps = 60,
): Uint8Array {
  const { count, meanLog: m, edgeA, edgeB, edgeLength, edgesOf, size } = graph;
  const labels = new Uint8Array(count);
  const d = consensusStep;
  // A region cannot be in shadow if relit by 1/β* it would be brighter than the clip level.
  const canBeShadow = new Uint8Array(count);
  for (let i = 0; i < count; i++) {
    let ok = size[i]! > 0;
    for (let c = 0; c < 3 && ok; c++) if (m[i * 3 + c]! + d[c]! > maxLogLinear) ok = false;
    canBeShadow[i] = ok ? 1 : 0;
  }
  // Initialise from the supported edges: dark side shadow unless it is more often a bright side.
  const vote = new Float64Array(count);
  for (const e of supportedEdges) {
    vote[e.dark] = vote[e.dark]! + e.weight;
    vote[e.bright] = vote[e.bright]! - e.weight;
  }
  for (let i = 0; i < count; i++) labels[i] = vote[i]! > 0 && canBeShadow[i] ? 1 : 0;
  // The supported pairs that meet through a penumbra strip are boundaries of the energy too: the
  // strip's in-between values would otherwise cut the shadow's inside off from its lit ground.
  const through: { a: number; b: number; w: number }[][] = Array.from({ length: count }, () => []);
  for (const e of supportedEdges) {
    if (!(e.throughOutline > 0)) continue;
    through[e.dark]!.push({ a: e.dark, b: e.bright, w: e.throughOutline });
    through[e.bright]!.push({ a: e.bright, b: e.dark, w: e.throughOutline });
  }
  // Small regions first: a speck's label should follow its surroundings before the large region
  // around it weighs the speck's boundary (else a shadow region with texture specks still labelled
  // lit inside it would flip to lit first).
  const order = Array.from(size.keys()).sort((p, q) => size[p]! - size[q]!);
  const t2 = truncationLog * truncationLog;
  const cost = (a: number, xa: number, b: number, xb: number) => {
    let s = 0;
    for (let c = 0; c < 3; c++) {
      const diff = m[a * 3 + c]! + xa * d[c]! - (m[b * 3 + c]! + xb * d[c]!);
      s += diff * diff;
    }
    return Math.min(s, t2);
  };
  // Each boundary's four costs, from either side, computed once: the sweeps only look them up
  // (the same expressions as cost(), so the same values). costs[8e + 4·side + 2·x_near + x_far],
  // side 0 seen from edgeA[e], 1 from edgeB[e].
  const edgeCount = edgeA.length;
  const costs = new Float64Array(edgeCount * 8);
  for (let e = 0; e < edgeCount; e++) {
    const a = edgeA[e]!;
    const b = edgeB[e]!;
    for (let x = 0; x < 4; x++) {
      costs[e * 8 + x] = cost(a, x >> 1, b, x & 1);
      costs[e * 8 + 4 + x] = cost(b, x >> 1, a, x & 1);
    }
  }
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
        e0 += w * costs[base]!;
        e1 += w * costs[base + 2]!;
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
  return labels;
}
