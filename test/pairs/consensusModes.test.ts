/**
 * consensusModes (mean shift over the edges near the current point only, hypot tests decided from
 * the squared sum) against the plain mean shift written here: every edge weighed at every step,
 * Math.hypot for every distance test. Modes, densities and support weights must be equal to the
 * last bit, on random clusters of steps with duplicates and steps exactly at the test radii.
 */
import { describe, expect, it } from 'vitest';
import { consensusModes, type ShadowEdge } from '../../src/pairs/shadowEdges.js';
import { seededRandom } from '../seededRandom.js';

function referenceModes(edges: readonly ShadowEdge[], h: number, support: number, maxModes: number) {
  const inv2h2 = 1 / (2 * h * h);
  const cut2 = 9 * h * h;
  const weighAt = (x: readonly number[]) => {
    let sw = 0;
    let density = 0;
    const acc = [0, 0, 0];
    for (const e of edges) {
      const r2 = (e.step[0] - x[0]!) ** 2 + (e.step[1] - x[1]!) ** 2 + (e.step[2] - x[2]!) ** 2;
      if (r2 > cut2) continue;
      const w = e.weight * Math.exp(-r2 * inv2h2);
      sw += w;
      density += w;
      for (let c = 0; c < 3; c++) acc[c] = acc[c]! + w * e.step[c]!;
    }
    return { sw, density, acc };
  };
  const seeds: ShadowEdge[] = [];
  for (const e of [...edges].sort((p, q) => q.weight - p.weight)) {
    if (seeds.length === 24) break;
    if (
      !seeds.some(
        (q) => Math.hypot(q.step[0] - e.step[0], q.step[1] - e.step[1], q.step[2] - e.step[2]) < 0.5 * h,
      )
    )
      seeds.push(e);
  }
  const modes: { step: number[]; density: number }[] = [];
  for (const seed of seeds) {
    let x = [...seed.step];
    for (let it = 0; it < 20; it++) {
      const { sw, acc } = weighAt(x);
      if (!(sw > 0)) break;
      const next = acc.map((a) => a / sw);
      const moved = Math.hypot(next[0]! - x[0]!, next[1]! - x[1]!, next[2]! - x[2]!);
      x = next;
      if (moved < 1e-4) break;
    }
    const d = weighAt(x).density;
    const same = modes.find(
      (m) => Math.hypot(m.step[0]! - x[0]!, m.step[1]! - x[1]!, m.step[2]! - x[2]!) < h,
    );
    if (same) {
      if (d > same.density) Object.assign(same, { density: d, step: x });
    } else modes.push({ step: x, density: d });
  }
  modes.sort((p, q) => q.density - p.density);
  const totalWeight = edges.reduce((s, e) => s + e.weight, 0);
  return modes.slice(0, maxModes).map(({ step, density }) => ({
    step,
    density,
    supportWeight: edges
      .filter((e) => Math.hypot(e.step[0] - step[0]!, e.step[1] - step[1]!, e.step[2] - step[2]!) <= support)
      .reduce((s, e) => s + e.weight, 0),
    totalWeight,
  }));
}

const edge = (step: [number, number, number], weight: number): ShadowEdge => ({
  dark: 0,
  bright: 1,
  via: -1,
  step,
  weight,
  outline: weight,
  throughOutline: 0,
});

describe('consensusModes', () => {
  it('finds the same modes, densities and support as the plain mean shift', () => {
    const random = seededRandom(41);
    for (let trial = 0; trial < 15; trial++) {
      const centres = Array.from({ length: 1 + Math.floor(random() * 4) }, () =>
        [0, 1, 2].map(() => 0.2 + random() * 2),
      );
      const edges: ShadowEdge[] = [];
      const count = 5 + Math.floor(random() * 400);
      for (let i = 0; i < count; i++) {
        const c = centres[Math.floor(random() * centres.length)]!;
        const spread = random() < 0.2 ? 1 : 0.08;
        edges.push(
          edge(
            [0, 1, 2].map((k) => c[k]! + spread * (random() - 0.5)) as [number, number, number],
            1 + Math.floor(random() * 50),
          ),
        );
      }
      // Duplicates, and a step exactly the support radius (0.2) from another along one axis.
      edges.push({ ...edges[0]! });
      const s0 = edges[1]!.step;
      edges.push(edge([s0[0] + 0.2, s0[1], s0[2]], 7));
      const got = consensusModes(edges, 0.1, 0.2, 8);
      expect(got).toEqual(referenceModes(edges, 0.1, 0.2, 8));
    }
  });
});
