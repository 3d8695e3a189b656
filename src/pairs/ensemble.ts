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
import { scratchI32, scratchU8 } from './scratchBuffers.js';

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

/** One side (shadow or lit) of a cluster: per pixel, a bit per member that has it in its set. */
interface PixelUnion {
  bits: Uint8Array;
  /** Pixels with any bit set. */
  count: number;
  /** The lowest and highest pixel with a bit set (lo > hi: none). */
  lo: number;
  hi: number;
}

/** One pair of the vote: its shadow and lit sets, member by member. */
interface Cluster {
  shadow: PixelUnion;
  lit: PixelUnion;
  members: number;
  outlineSupport: number[];
}

/**
 * The clusters' bit images come from scratch (scratchBuffers.ts): two of the analysis image's size
 * per cluster, which fresh would be allocated and zeroed for every cluster of every mode tried.
 * They are handed out zero and cleared again over the span they were set in (releaseUnion) before
 * the vote returns, so the next user finds them zero.
 */
function takeUnion(name: string, n: number): PixelUnion {
  return { bits: scratchU8(name, n), count: 0, lo: n, hi: -1 };
}

function releaseUnion(u: PixelUnion): void {
  if (u.hi >= u.lo) u.bits.fill(0, u.lo, u.hi + 1);
  u.count = 0;
}

/** How much of `pixels` is already in the cluster's union, over the smaller of the two. */
function overlap(pixels: Uint32Array, bits: Uint8Array, unionCount: number): number {
  let inside = 0;
  for (let i = 0; i < pixels.length; i++) if (bits[pixels[i]!]) inside++;
  return inside / Math.max(1, Math.min(pixels.length, unionCount));
}

function addPixels(u: PixelUnion, pixels: Uint32Array, bit: number): void {
  const { bits } = u;
  let { count, lo, hi } = u;
  for (let i = 0; i < pixels.length; i++) {
    const p = pixels[i]!;
    const b = bits[p]!;
    if (!b) {
      count++;
      if (p < lo) lo = p;
      if (p > hi) hi = p;
    }
    bits[p] = b | bit;
  }
  u.count = count;
  u.lo = lo;
  u.hi = hi;
}

function add(cluster: Cluster, m: MemberProposal): void {
  const bit = 1 << m.member;
  addPixels(cluster.shadow, m.shadow, bit);
  addPixels(cluster.lit, m.lit, bit);
  cluster.members |= bit;
  cluster.outlineSupport.push(m.outlineSupport);
}

/**
 * The pixels at least `need` members agree on, ascending; all members' pixels when that is too few.
 * Read off the bit image in pixel order over the span set, so they come out ascending with no sort.
 */
function agreed(u: PixelUnion, need: number, minPx: number): Uint32Array {
  const { bits, lo, hi } = u;
  const picked = scratchI32('vote.picked', bits.length);
  // Four pixels' bits at a time, to pass over the span's empty stretches quickly.
  const words = new Uint32Array(bits.buffer, bits.byteOffset, bits.length >> 2);
  const pick = (k: number) => {
    let count = 0;
    for (let p = lo; p <= hi;) {
      if ((p & 3) === 0 && p + 3 <= hi && words[p >> 2] === 0) {
        p += 4;
        continue;
      }
      const b = bits[p]!;
      if (b && popcount(b) >= k) picked[count++] = p;
      p++;
    }
    return Uint32Array.from(picked.subarray(0, count));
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
        overlap(m.shadow, c.shadow.bits, c.shadow.count) >= SAME_PAIR_OVERLAP &&
        overlap(m.lit, c.lit.bits, c.lit.count) >= SAME_PAIR_OVERLAP,
    );
    if (home) add(home, m);
    else {
      const c: Cluster = {
        shadow: takeUnion(`vote.shadow.${clusters.length}`, n),
        lit: takeUnion(`vote.lit.${clusters.length}`, n),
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
    const shadow = measurePixels(agreed(c.shadow, need, opts.minRegionPx), a, logY);
    const lit = measurePixels(agreed(c.lit, need, opts.minRegionPx), a, logY);
    releaseUnion(c.shadow);
    releaseUnion(c.lit);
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
