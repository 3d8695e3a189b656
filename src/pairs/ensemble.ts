/**
 * The ensemble's vote on the pairs. Every segmentation of the ensemble (findPairs.ts) proposes its
 * own shadow/lit pixel sets for the shared β; the sets that lie mostly on the same pixels are one
 * pair, and that pair's regions are the pixels most of its members agree on. Its β is measured on
 * those pixels (Eq. 12), and how many members found it is one of its confidence's reasons. A pair
 * that one grid's superpixel boundaries make or break is then one vote among three, not the answer.
 */
import type { Rgb } from '../radiometry/rgb.js';
import type { AnalysisImage } from './analysisImage.js';
import type {
  AnalysisGeometry,
  ConfidenceReason,
  PairProposal,
  ProposePairsOptions,
  ProposedRegion,
} from './proposal.js';
import { boundingBoxPx, outlinePx } from './regionMasks.js';

/** One member's proposal: its eroded shadow and lit analysis pixels. */
export interface MemberProposal {
  member: number;
  shadow: Uint32Array;
  lit: Uint32Array;
  /** The share of its shadow's outline that steps to this lit ground with the shared β. */
  outlineSupport: number;
}

export interface Measured {
  indices: Uint32Array;
  mean: Rgb;
  texture: number;
}

export type CombinedProposal = Omit<PairProposal, 'id' | 'shadow' | 'lit'> & {
  shadow: Measured;
  lit: Measured;
};

/**
 * Two member proposals are one pair when each of their shadow sets and each of their lit sets
 * overlap over at least half of the smaller one.
 */
const SAME_PAIR_OVERLAP = 0.5;

/** Linear mean and log-luminance spread of analysis pixels (ascending indices). */
function measurePixels(indices: Uint32Array, a: AnalysisImage, logY: Float32Array): Measured {
  const sum: Rgb = [0, 0, 0];
  let sy = 0;
  let sy2 = 0;
  for (let k = 0; k < indices.length; k++) {
    const p = indices[k]!;
    sum[0] += a.rgb[p * 3]!;
    sum[1] += a.rgb[p * 3 + 1]!;
    sum[2] += a.rgb[p * 3 + 2]!;
    const y = logY[p]!;
    sy += y;
    sy2 += y * y;
  }
  const n = indices.length;
  const mean: Rgb = n > 0 ? [sum[0] / n, sum[1] / n, sum[2] / n] : [0, 0, 0];
  const texture = n > 1 ? Math.sqrt(Math.max(0, sy2 / n - (sy / n) ** 2)) : 0;
  return { indices, mean, texture };
}

export function proposedRegion(m: Measured, geometry: AnalysisGeometry): ProposedRegion {
  return {
    analysisPixelIndices: m.indices,
    boundingBoxPx: boundingBoxPx(m.indices, geometry),
    outlinePx: outlinePx(m.indices, geometry),
    meanLinear: m.mean,
    pixelCount: m.indices.length,
  };
}

/** Set bits of 0…7: the members are at most three (one bit each). */
const POPCOUNT3 = Uint8Array.of(0, 1, 1, 2, 1, 2, 2, 3);

function popcount(v: number): number {
  if (v < 8) return POPCOUNT3[v]!;
  let c = 0;
  for (; v; v &= v - 1) c++;
  return c;
}

/** One pair of the vote: per pixel, a bit per member that has it in its shadow (or lit) set. */
interface Cluster {
  shadowBits: Uint8Array;
  litBits: Uint8Array;
  /** The pixels with any bit set, in the order first set. */
  shadowUnion: number[];
  litUnion: number[];
  members: number;
  outlineSupport: number[];
}

/** How much of `pixels` is already in the cluster's union, over the smaller of the two. */
function overlap(pixels: Uint32Array, bits: Uint8Array, unionCount: number): number {
  let inside = 0;
  for (let i = 0; i < pixels.length; i++) if (bits[pixels[i]!]) inside++;
  return inside / Math.max(1, Math.min(pixels.length, unionCount));
}

function add(cluster: Cluster, m: MemberProposal): void {
  const bit = 1 << m.member;
  for (let i = 0; i < m.shadow.length; i++) {
    const p = m.shadow[i]!;
    if (!cluster.shadowBits[p]) cluster.shadowUnion.push(p);
    cluster.shadowBits[p] = cluster.shadowBits[p]! | bit;
  }
  for (let i = 0; i < m.lit.length; i++) {
    const p = m.lit[i]!;
    if (!cluster.litBits[p]) cluster.litUnion.push(p);
    cluster.litBits[p] = cluster.litBits[p]! | bit;
  }
  cluster.members |= bit;
  cluster.outlineSupport.push(m.outlineSupport);
}

/**
 * `values` (each below `limit`) ascending, in a new array: a least-significant-digit radix sort,
 * 11 bits a pass (two passes below 2²² pixels). Written here because TypedArray.prototype.sort
 * took a tenth of the whole call on the vote's pixel lists (tens of thousands of indices), about
 * five times as long as this.
 */
export function sortPixelIndices(values: Uint32Array, limit: number): Uint32Array {
  let from = Uint32Array.from(values);
  let to = new Uint32Array(values.length);
  const counts = new Int32Array(2049);
  for (let shift = 0; shift < 32; shift += 11) {
    if (shift > 0 && (limit - 1) >>> shift === 0) break;
    counts.fill(0);
    for (let i = 0; i < from.length; i++) {
      const slot = ((from[i]! >>> shift) & 2047) + 1;
      counts[slot] = counts[slot]! + 1;
    }
    for (let b = 0; b < 2048; b++) counts[b + 1] = counts[b + 1]! + counts[b]!;
    for (let i = 0; i < from.length; i++) {
      const v = from[i]!;
      const slot = (v >>> shift) & 2047;
      to[counts[slot]!] = v;
      counts[slot] = counts[slot]! + 1;
    }
    const t = from;
    from = to;
    to = t;
  }
  return from;
}

/** The pixels at least `need` members agree on, ascending; all members' pixels when that is too few. */
function agreed(bits: Uint8Array, union: readonly number[], need: number, minPx: number): Uint32Array {
  const pick = (k: number) => {
    const out = new Uint32Array(union.length);
    let count = 0;
    for (let i = 0; i < union.length; i++) {
      const p = union[i]!;
      if (popcount(bits[p]!) >= k) out[count++] = p;
    }
    return sortPixelIndices(out.subarray(0, count), bits.length);
  };
  const strict = pick(need);
  return strict.length >= minPx || need <= 1 ? strict : pick(1);
}

/**
 * Groups the members' proposals into pairs, measures each pair on the pixels its members agree
 * on, and ranks them by confidence. `memberCount`: the ensemble's size K.
 */
export function combineMemberProposals(
  proposals: readonly MemberProposal[],
  memberCount: number,
  a: AnalysisImage,
  logY: Float32Array,
  consensusBeta: Rgb,
  consensus: { supportWeight: number; totalWeight: number },
  opts: ProposePairsOptions,
): CombinedProposal[] {
  const n = a.width * a.height;
  const clusters: Cluster[] = [];
  // Larger proposals first: they found most of a pair, and the smaller pieces join them.
  const order = [...proposals].sort(
    (p, q) => q.shadow.length + q.lit.length - (p.shadow.length + p.lit.length),
  );
  for (const m of order) {
    const home = clusters.find(
      (c) =>
        !(c.members & (1 << m.member)) &&
        overlap(m.shadow, c.shadowBits, c.shadowUnion.length) >= SAME_PAIR_OVERLAP &&
        overlap(m.lit, c.litBits, c.litUnion.length) >= SAME_PAIR_OVERLAP,
    );
    if (home) add(home, m);
    else {
      const c: Cluster = {
        shadowBits: new Uint8Array(n),
        litBits: new Uint8Array(n),
        shadowUnion: [],
        litUnion: [],
        members: 0,
        outlineSupport: [],
      };
      add(c, m);
      clusters.push(c);
    }
  }
  const out: CombinedProposal[] = [];
  for (const c of clusters) {
    const found = popcount(c.members);
    // A majority of the members that found the pair: 1 of 1, 2 of 2, 2 of 3.
    const need = Math.floor(found / 2) + 1;
    const shadow = measurePixels(agreed(c.shadowBits, c.shadowUnion, need, opts.minRegionPx), a, logY);
    const lit = measurePixels(agreed(c.litBits, c.litUnion, need, opts.minRegionPx), a, logY);
    if (shadow.indices.length < opts.minRegionPx || lit.indices.length < opts.minRegionPx) continue;
    const beta: Rgb = [0, 1, 2].map((k) => shadow.mean[k]! / lit.mean[k]!) as Rgb;
    if (!beta.every((b) => b > 0 && b < 1)) continue; // Eq. 12 with a sun: 0 < β < 1
    const outlineSupport = c.outlineSupport.reduce((s, v) => s + v, 0) / c.outlineSupport.length;
    const reasons = confidenceReasons(
      beta,
      consensusBeta,
      shadow,
      lit,
      outlineSupport,
      consensus,
      opts.minRegionPx,
    );
    reasons.push({
      factor: 'ensemble-agreement',
      value: found / memberCount,
      note: `${found} of the ${memberCount} segmentations (superpixel grids at different phases) found this pair`,
    });
    const confidence = reasons.reduce((p, r) => p * r.value, 1);
    if (confidence < opts.minConfidence) continue;
    out.push({ shadow, lit, beta, confidence, reasons });
  }
  return out.sort((p, q) => q.confidence - p.confidence);
}

const clamp01 = (v: number) => Math.min(1, Math.max(0, v));

function confidenceReasons(
  beta: Rgb,
  consensusBeta: Rgb,
  shadow: Measured,
  lit: Measured,
  outlineSupport: number,
  consensus: { supportWeight: number; totalWeight: number },
  minRegionPx: number,
): ConfidenceReason[] {
  const reasons: ConfidenceReason[] = [];
  const off = Math.hypot(...[0, 1, 2].map((c) => Math.log(beta[c]! / consensusBeta[c]!)));
  reasons.push({
    factor: 'global-consistency',
    value: Math.exp(-0.5 * (off / 0.15) ** 2),
    note: `β differs from the image's shared shadow β by ${off.toFixed(3)} in log RGB`,
  });
  const order = Math.max(0, Math.log(beta[0] / beta[1]), Math.log(beta[1] / beta[2]));
  reasons.push({
    factor: 'daylight-colour',
    value: Math.exp(-0.5 * (order / 0.05) ** 2),
    note:
      order === 0
        ? 'β rises from red to blue, as a shadow lit by the bluer sky does'
        : `β is not ordered red ≤ green ≤ blue (off by ${order.toFixed(3)} in log)`,
  });
  const tex = Math.max(shadow.texture, 0.02) / Math.max(lit.texture, 0.02);
  const texRatio = Math.max(tex, 1 / tex);
  reasons.push({
    factor: 'material-match',
    value: clamp01(1.5 / texRatio),
    note: `texture (log-luminance spread) ${shadow.texture.toFixed(3)} in shadow, ${lit.texture.toFixed(3)} lit`,
  });
  const smaller = Math.min(shadow.indices.length, lit.indices.length);
  reasons.push({
    factor: 'size',
    value: clamp01(Math.sqrt(smaller / (8 * minRegionPx))),
    note: `${shadow.indices.length} shadow and ${lit.indices.length} lit analysis pixels`,
  });
  reasons.push({
    factor: 'outline-support',
    value: clamp01(0.5 + outlineSupport),
    note: `${(100 * outlineSupport).toFixed(0)} % of the shadow's outline steps to this lit ground with the shared β`,
  });
  const share = consensus.totalWeight > 0 ? consensus.supportWeight / consensus.totalWeight : 0;
  reasons.push({
    factor: 'consensus',
    value: clamp01(0.5 + share),
    note: `${(100 * share).toFixed(0)} % of the shadow-like boundaries agree on the shared β`,
  });
  return reasons;
}
