/**
 * Block moves of the shadow labelling (src/pairs/labelBlocks.ts) on a hand-made region graph whose
 * minimum-energy labelling is known analytically. Energy (shadowLabels.ts):
 *   E(x) = Σ w_ab · min(‖(μ_a + x_a·d) − (μ_b + x_b·d)‖², T²).
 * Regions: 0 lit ground (μ = 0), 1–3 its shadow (μ = −d, with specks of texture well under T);
 * boundaries 0–1 (5 px, the one outline piece the segmentation kept as a shadow step), 1–2 (5),
 * 2–3 (20) and 3–0 (5). With ‖d‖ > T every step of d costs T².
 * - ICM from the supported step labels 1 shadow; region 2 then pays 5·T² lit against 20·T² shadow,
 *   region 3 5·T² lit against 20·T² shadow: both stay lit, E = 10·T² (a local minimum).
 * - All three shadow: every boundary continuous, E = 0, the global minimum; flipping {2, 3}
 *   together changes only the two 5-px boundaries, ΔE = −10·T².
 * A region of another grey material beside the lit ground (μ = −0.5 in every channel, not a
 * step of d) costs T² under either label and must stay lit.
 */
import { describe, expect, it } from 'vitest';
import { blockMoves } from '../../src/pairs/labelBlocks.js';
import type { RegionGraph } from '../../src/pairs/regionGraph.js';
import { labelEnergy } from '../../src/pairs/labelEnergy.js';
import type { ShadowEdge } from '../../src/pairs/shadowEdges.js';
import { shadowLabels } from '../../src/pairs/shadowLabels.js';

const d: [number, number, number] = [1.8, 1.6, 1.4];
const T = 0.5;

function graph(means: number[][], edges: [number, number, number][]): RegionGraph {
  const count = means.length;
  const edgesOf: number[][] = Array.from({ length: count }, () => []);
  edges.forEach(([a, b], e) => {
    edgesOf[a]!.push(e);
    edgesOf[b]!.push(e);
  });
  return {
    count,
    size: Int32Array.from(means, () => 100),
    meanLog: Float64Array.from(means.flat()),
    textureLog: new Float64Array(count),
    edgeA: Int32Array.from(edges, (e) => Math.min(e[0], e[1])),
    edgeB: Int32Array.from(edges, (e) => Math.max(e[0], e[1])),
    edgeLength: Int32Array.from(edges, (e) => e[2]),
    edgesOf,
  };
}

const shade = (speck: number) => d.map((v, c) => -v + speck * (c - 1));
const supported: ShadowEdge[] = [
  { dark: 1, bright: 0, via: -1, step: d, weight: 5, outline: 5, throughOutline: 0 },
];
// Clip level far above every region: no region is barred from shadow.
const MAX_LOG = 10;

describe('block moves of the shadow labelling', () => {
  it('labels the whole shadow where ICM stops at a local minimum', () => {
    const g = graph(
      [[0, 0, 0], shade(0.02), shade(-0.03), shade(0.01), [-0.5, -0.5, -0.5]],
      [
        [0, 1, 5],
        [1, 2, 5],
        [2, 3, 20],
        [3, 0, 5],
        [0, 4, 30],
      ],
    );
    const energy = labelEnergy(g, d, supported, MAX_LOG, T);
    const icm = shadowLabels(energy, supported);
    expect(Array.from(icm)).toEqual([0, 1, 0, 0, 0]);
    const labels = blockMoves(energy, icm);
    expect(Array.from(labels)).toEqual([0, 1, 1, 1, 0]);
  });

  it('keeps a region lit that relit by 1/β would pass the clip level', () => {
    const g = graph(
      [[0, 0, 0], shade(0.02), shade(-0.03), shade(0.01)],
      [
        [0, 1, 5],
        [1, 2, 5],
        [2, 3, 20],
        [3, 0, 5],
      ],
    );
    // Relit by 1/β (μ + d) regions 2 and 3 reach +0.03 and +0.01 in one channel: a clip level
    // of −0.005 bars them, so the block {2, 3} that would lower E by 10·T² cannot become shadow.
    const clip = -0.005;
    const labels = blockMoves(labelEnergy(g, d, supported, clip, T), Uint8Array.from([0, 1, 0, 0]));
    expect(labels[3]).toBe(0);
  });
});
