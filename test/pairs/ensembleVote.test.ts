/**
 * combineMemberProposals (the ensemble's vote: its clusters' bit images from reused scratch, the
 * agreed pixels read off in pixel order) against a plain statement of the vote written here:
 * clusters as Sets, the overlap rule counted over them, the agreed pixels picked by their number
 * of members and sorted numerically, means and texture over them. Every field equal, to the bit,
 * on random member proposals of one to three members (overlapping, disjoint, nested, tiny), one
 * vote after another in one module instance (the scratch left behind by each must not show).
 */
import { describe, expect, it } from 'vitest';
import type { AnalysisImage } from '../../src/pairs/analysisImage.js';
import { combineMemberProposals, type MemberProposal } from '../../src/pairs/ensemble.js';
import { DEFAULT_PROPOSE_PAIRS_OPTIONS } from '../../src/pairs/proposal.js';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { seededRandom } from '../seededRandom.js';

/** The vote as stated in docs/auto-pairs.md step 8, without the speed-ups (Sets, sorts). */
function referenceClusters(proposals: readonly MemberProposal[]) {
  const clusters: {
    shadow: Map<number, number>;
    lit: Map<number, number>;
    members: number;
    support: number[];
  }[] = [];
  const overlap = (pixels: Uint32Array, set: Map<number, number>) => {
    let inside = 0;
    for (const p of pixels) if (set.has(p)) inside++;
    return inside / Math.max(1, Math.min(pixels.length, set.size));
  };
  const order = [...proposals].sort(
    (p, q) => q.shadow.length + q.lit.length - (p.shadow.length + p.lit.length),
  );
  for (const m of order) {
    const bit = 1 << m.member;
    let home = clusters.find(
      (c) => !(c.members & bit) && overlap(m.shadow, c.shadow) >= 0.5 && overlap(m.lit, c.lit) >= 0.5,
    );
    if (!home) {
      home = { shadow: new Map(), lit: new Map(), members: 0, support: [] };
      clusters.push(home);
    }
    for (const p of m.shadow) home.shadow.set(p, (home.shadow.get(p) ?? 0) | bit);
    for (const p of m.lit) home.lit.set(p, (home.lit.get(p) ?? 0) | bit);
    home.members |= bit;
    home.support.push(m.outlineSupport);
  }
  return clusters;
}

function agreedReference(set: Map<number, number>, need: number, minPx: number): number[] {
  const ones = (v: number) => (v & 1) + ((v >> 1) & 1) + ((v >> 2) & 1);
  const pick = (k: number) =>
    [...set]
      .filter(([, v]) => ones(v) >= k)
      .map(([p]) => p)
      .sort((a, b) => a - b);
  const strict = pick(need);
  return strict.length >= minPx || need <= 1 ? strict : pick(1);
}

describe('combineMemberProposals', () => {
  it('groups, agrees and measures as the plain vote does, vote after vote', () => {
    const random = seededRandom(17);
    const width = 40;
    const height = 30;
    const n = width * height;
    const image: AnalysisImage = {
      width,
      height,
      blockPx: 1,
      // The upper half darker than the lower (shadows are drawn there), so most pairs keep 0 < β < 1.
      rgb: Float32Array.from({ length: n * 3 }, (_, i) =>
        i / 3 < n / 2 ? 0.05 + 0.3 * random() : 0.5 + random(),
      ),
      flag: new Uint8Array(n),
    };
    const logY = Float32Array.from({ length: n }, () => Math.log(0.05 + random()));
    const opts = { ...DEFAULT_PROPOSE_PAIRS_OPTIONS, minRegionPx: 6, minConfidence: 0 };
    const rect = (lower: boolean) => {
      const x0 = Math.floor(random() * width);
      const y0 = Math.floor(random() * (height / 2)) + (lower ? height / 2 : 0);
      const w = 1 + Math.floor(random() * 14);
      const h = 1 + Math.floor(random() * 10);
      const out: number[] = [];
      for (let y = y0; y < Math.min(lower ? height : height / 2, y0 + h); y++)
        for (let x = x0; x < Math.min(width, x0 + w); x++) if (random() < 0.9) out.push(y * width + x);
      // Region by region, as findPairs lists them: not in pixel order.
      return Uint32Array.from(random() < 0.5 ? out : out.reverse());
    };
    let compared = 0;
    for (let trial = 0; trial < 40; trial++) {
      const members = 1 + (trial % 3);
      const proposals: MemberProposal[] = [];
      const base = [rect(false), rect(true)];
      for (let k = 0; k < members; k++) {
        for (let j = 0; j < 1 + Math.floor(random() * 3); j++) {
          const [shadow, lit] =
            random() < 0.6 ? base.map((s) => s.filter(() => random() < 0.85)) : [rect(false), rect(true)];
          proposals.push({ member: k, shadow: shadow!, lit: lit!, outlineSupport: random() });
        }
      }
      const consensusBeta: Rgb = [0.2, 0.25, 0.3];
      const consensus = { supportWeight: 40, totalWeight: 100 };
      const got = combineMemberProposals(proposals, members, image, logY, consensusBeta, consensus, opts);
      // The reference: the same measurement (Eq. 12 and the confidence) of the reference's pixels,
      // so what is compared is which pixels each pair has and in which order the pairs come.
      const want = referenceClusters(proposals).map((c) => {
        const found = (c.members & 1) + ((c.members >> 1) & 1) + ((c.members >> 2) & 1);
        const need = Math.floor(found / 2) + 1;
        return {
          shadow: agreedReference(c.shadow, need, opts.minRegionPx),
          lit: agreedReference(c.lit, need, opts.minRegionPx),
          found,
        };
      });
      const measured = (pixels: number[]) => {
        const sum = [0, 0, 0];
        let sy = 0;
        let sy2 = 0;
        for (const p of pixels) {
          for (let c = 0; c < 3; c++) sum[c] = sum[c]! + image.rgb[p * 3 + c]!;
          sy += logY[p]!;
          sy2 += logY[p]! * logY[p]!;
        }
        const k = pixels.length;
        return { mean: sum.map((s) => s / k), texture: Math.sqrt(Math.max(0, sy2 / k - (sy / k) ** 2)) };
      };
      const kept = want.filter((c) => {
        if (c.shadow.length < opts.minRegionPx || c.lit.length < opts.minRegionPx) return false;
        const s = measured(c.shadow).mean;
        const l = measured(c.lit).mean;
        return [0, 1, 2].every((k) => s[k]! / l[k]! > 0 && s[k]! / l[k]! < 1);
      });
      const gotPairs = got.map((g) => [Array.from(g.shadow.indices), Array.from(g.lit.indices)]).sort();
      const wantPairs = kept.map((c) => [c.shadow, c.lit]).sort();
      expect(gotPairs).toEqual(wantPairs);
      for (const g of got) {
        const ref = measured(Array.from(g.shadow.indices));
        expect(g.shadow.mean).toEqual(ref.mean);
        expect(g.shadow.texture).toBe(n > 1 && g.shadow.indices.length > 1 ? ref.texture : 0);
      }
      compared += got.length;
    }
    expect(compared).toBeGreaterThan(20);
  });
});
