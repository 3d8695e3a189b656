/**
 * The search itself, on a checked analysis image: an ensemble of segmentations (segmentation.ts,
 * SLIC seed grids at three phases) → their shadow-shaped boundaries pooled into one vote → the
 * modes of the shared β (mean shift) → per mode, shadow labels (ICM) in every segmentation → per
 * shadow and lit material, the proposals the segmentations agree on (ensemble.ts), each with its
 * measured β and confidence. docs/auto-pairs.md explains each step.
 */
import type { Rgb } from '../radiometry/rgb.js';
import { PIXEL_VALID, type AnalysisImage } from './analysisImage.js';
import type {
  AnalysisGeometry,
  PairProposal,
  PairProposals,
  ProposalStatus,
  ProposePairsOptions,
} from './proposal.js';
import { logLuminance, type RegionGraph } from './regionGraph.js';
import { erodeRegionClasses } from './regionMasks.js';
import { scratchU8 } from './scratchBuffers.js';
import { consensusModes, hypotWithin, type Consensus, type ShadowEdge } from './shadowEdges.js';
import { labelEnergy, type LabelEnergy } from './labelEnergy.js';
import { shadowLabels } from './shadowLabels.js';
import { blockMoves } from './labelBlocks.js';
import { logImages, type LogImages } from './logImages.js';
import { segment, type Segmentation } from './segmentation.js';
import {
  combineMemberProposals,
  proposedRegion,
  type CombinedProposal,
  type MemberProposal,
} from './ensemble.js';

/**
 * The SLIC seed grid's phases of the ensemble, fractions of the seed spacing: the cell centres
 * and a third of a spacing either way along the diagonal, so the three grids put their superpixel
 * boundaries in three different places. A superpixel boundary that happens to cut a shadow's
 * outline, or to join a texture speck to the wrong side, does so in one member, not in all three:
 * every decision downstream (which β, which pixels, which pair) is a vote of the three.
 */
const ENSEMBLE_SEED_OFFSETS: readonly (readonly [number, number])[] = [
  [0, 0],
  [1 / 3, 1 / 3],
  [-1 / 3, -1 / 3],
];
/** Mean-shift bandwidth of the steps, log units (≈ 10 % in β). */
const CONSENSUS_BANDWIDTH_LOG = 0.1;
/** An edge carries the consensus when its step is within this of the mode (≈ 20 % in β). */
const SUPPORT_RADIUS_LOG = 0.2;
/** Two lit regions are one material when their mean log RGB differ by less than this. */
const SAME_MATERIAL_LOG = 0.2;
/** A shadowed region relit by 1/β* belongs to a lit material within this. */
const RELIT_MATCH_LOG = 0.25;
/**
 * Smallest share of the valid analysis pixels behind the consensus steps (each step counts the
 * pixels of its smaller side, as its vote) for a sun shadow: 3 %. With the sun out, every object in
 * view casts a shadow of about its own size on the ground, and a shadow must hold two eroded
 * patches to be measured. With the sun covered, the steps that still pass the shadow tests are
 * shading and sky-visibility changes (an object's shaded side, the ground at its foot): small, on
 * the rendered sample (every 10th frame) 0.9–2.6 % of the view. Sunny views: 6–26 % on the
 * renders, 5–32 % on the 19 shared real pairs (measured with one segmentation, checked for false
 * refusals, not fitted). The limit applies to faint steps only (SKY_ONLY_BETA_Y below).
 */
const MIN_SHADOW_EXTENT = 0.03;
/**
 * The extent test is for steps that sky light alone can make. With the sun covered, a step is a
 * change of sky visibility, β = V'/V: at the foot of a long vertical wall on open ground V' is
 * half of V (half the sky hemisphere hidden, cosine-weighted), and a sky brightest on one side
 * takes that to about a third. Deeper steps need an enclosure (under a bench, a crevice), which is
 * small, or the direct sun. So the extent asked for ramps from none for β_Y ≤ 0.2 to the full
 * MIN_SHADOW_EXTENT for β_Y ≥ 0.3: a deep shadow is a sun shadow whatever its size; a faint one
 * must be as large as a sun shadow to count as one.
 */
const SKY_ONLY_BETA_Y: readonly [number, number] = [0.2, 0.3];
/** A shadow outline shorter than this (analysis pixel pairs) is no evidence of a shadow. */
const MIN_SUPPORT_LENGTH = 12;
/**
 * Modes of the shared β tried, densest first, before the image is refused: each is a separate
 * hypothesis of where the sun shadow is, and one with no lit ground of its material beside it is
 * not evidence against the next.
 */
const MAX_MODES_TRIED = 8;
/** A proposal this confident ends the search over the modes (confidence is a product of reasons). */
const CONFIDENT = 0.5;

export function empty(status: ProposalStatus, reason: string, analysis: AnalysisGeometry): PairProposals {
  return {
    status,
    reason,
    proposals: [],
    shadowMask: new Uint8Array(analysis.width * analysis.height),
    analysis,
    consensusBeta: [0, 0, 0],
  };
}

function distance3(a: ArrayLike<number>, ao: number, b: ArrayLike<number>, bo: number): number {
  return Math.hypot(a[ao]! - b[bo]!, a[ao + 1]! - b[bo + 1]!, a[ao + 2]! - b[bo + 2]!);
}

/** Connected sets of shadow-labelled regions (through the region graph). */
function shadowComponents(graph: RegionGraph, labels: Uint8Array): number[][] {
  const seen = new Uint8Array(graph.count);
  const out: number[][] = [];
  for (let i = 0; i < graph.count; i++) {
    if (!labels[i] || seen[i]) continue;
    const comp: number[] = [];
    const stack = [i];
    seen[i] = 1;
    while (stack.length) {
      const r = stack.pop()!;
      comp.push(r);
      for (const e of graph.edgesOf[r]!) {
        const j = graph.edgeA[e] === r ? graph.edgeB[e]! : graph.edgeA[e]!;
        if (labels[j] && !seen[j]) {
          seen[j] = 1;
          stack.push(j);
        }
      }
    }
    out.push(comp);
  }
  return out;
}

interface Candidate {
  component: number[];
  shadowRegions: number[];
  litRegions: number[];
  outlineSupport: number;
}

/** Per shadow component, its lit partners grouped by material, each group one candidate. */
function candidates(
  graph: RegionGraph,
  labels: Uint8Array,
  supported: readonly ShadowEdge[],
  step: readonly number[],
): { list: Candidate[]; componentsWithoutLit: number } {
  const m = graph.meanLog;
  const list: Candidate[] = [];
  let componentsWithoutLit = 0;
  for (const comp of shadowComponents(graph, labels)) {
    const inComp = new Set(comp);
    const partners = new Map<number, number>(); // lit region → supported boundary length
    let outline = 0;
    let supportedOutline = 0;
    for (const r of comp) {
      for (const e of graph.edgesOf[r]!) {
        const j = graph.edgeA[e] === r ? graph.edgeB[e]! : graph.edgeA[e]!;
        if (inComp.has(j)) continue;
        outline += graph.edgeLength[e]!;
      }
    }
    for (const s of supported) {
      if (inComp.has(s.dark) && !labels[s.bright]) {
        partners.set(s.bright, (partners.get(s.bright) ?? 0) + s.outline);
        supportedOutline += s.outline;
      }
    }
    if (partners.size === 0) {
      componentsWithoutLit++;
      continue;
    }
    // Group the partners by material: greedy, largest boundary first.
    const groups: { centre: number[]; members: number[]; length: number }[] = [];
    for (const [j, length] of [...partners].sort((p, q) => q[1] - p[1])) {
      const g = groups.find((gr) => distance3(gr.centre, 0, m, j * 3) < SAME_MATERIAL_LOG);
      if (g) {
        g.members.push(j);
        g.length += length;
      } else groups.push({ centre: [m[j * 3]!, m[j * 3 + 1]!, m[j * 3 + 2]!], members: [j], length });
    }
    for (const g of groups) {
      // One more ring of lit ground of the same material: more of the lit side, still nearby.
      const lit = new Set(g.members);
      for (const j of g.members) {
        for (const e of graph.edgesOf[j]!) {
          const k = graph.edgeA[e] === j ? graph.edgeB[e]! : graph.edgeA[e]!;
          if (!labels[k] && graph.size[k]! > 0 && distance3(g.centre, 0, m, k * 3) < SAME_MATERIAL_LOG)
            lit.add(k);
        }
      }
      const relit = [0, 0, 0];
      const shadowRegions = comp.filter((r) => {
        for (let c = 0; c < 3; c++) relit[c] = m[r * 3 + c]! + step[c]!;
        return distance3(relit, 0, g.centre, 0) < RELIT_MATCH_LOG;
      });
      if (shadowRegions.length === 0) continue;
      // Lit groups matched to overlapping shadow regions are one material after all (texture
      // specks of it split by the grouping): their shadow and lit regions are pooled.
      const same = list.find(
        (c) => c.component === comp && c.shadowRegions.some((r) => shadowRegions.includes(r)),
      );
      if (same) {
        for (const r of lit) if (!same.litRegions.includes(r)) same.litRegions.push(r);
        for (const r of shadowRegions) if (!same.shadowRegions.includes(r)) same.shadowRegions.push(r);
        same.outlineSupport += outline > 0 ? g.length / outline : 0;
      } else {
        list.push({
          component: comp,
          shadowRegions,
          litRegions: [...lit],
          outlineSupport: outline > 0 ? g.length / outline : 0,
        });
      }
    }
    void supportedOutline;
  }
  return { list, componentsWithoutLit };
}

/** One member's labelling for a mode: what its share of the shadow mask is made from. */
interface MemberLabelling {
  energy: LabelEnergy;
  /** ICM's labels per region (1: shadow). */
  labels: Uint8Array;
}

/**
 * One segmentation's proposals for the shared step d: its shadow labels, and per candidate the
 * eroded shadow and lit pixels. The labelling is returned for the shadow mask, which only the
 * mode finally reported needs (shadowMaskOf).
 */
function memberProposals(
  seg: Segmentation,
  member: number,
  d: readonly [number, number, number],
  width: number,
  height: number,
  clipThresholdLinear: number,
  opts: ProposePairsOptions,
): {
  proposals: MemberProposal[];
  componentsWithoutLit: number;
  candidates: number;
  labelling: MemberLabelling;
} {
  const n = width * height;
  const supported = seg.edges.filter((e) =>
    hypotWithin(e.step[0] - d[0], e.step[1] - d[1], e.step[2] - d[2], SUPPORT_RADIUS_LOG),
  );
  const truncation = Math.min(0.5, Math.max(0.15, 0.5 * Math.hypot(...d)));
  const energy = labelEnergy(seg.graph, d, supported, Math.log(clipThresholdLinear), truncation);
  const labels = shadowLabels(energy, supported);
  const found = candidates(seg.graph, labels, supported, d);
  const labelling = { energy, labels };
  const area = (regions: readonly number[]) => regions.reduce((sum, r) => sum + seg.graph.size[r]!, 0);
  const large = found.list.filter(
    (cand) => area(cand.shadowRegions) >= opts.minRegionPx && area(cand.litRegions) >= opts.minRegionPx,
  );
  const proposals: MemberProposal[] = [];
  const result = {
    proposals,
    componentsWithoutLit: found.componentsWithoutLit,
    candidates: found.list.length,
    labelling,
  };
  if (large.length === 0) return result; // nothing to erode: no candidate is large enough
  // Per pixel: 2 shadow, 1 lit, 0 no measurement; the erosion of each class keeps pixels away
  // from the shadow's outline (penumbra), from invalid pixels and from the image's edge. Only the
  // rows the large candidates' regions lie in are read (each region's pixels are in image order).
  let rowFrom = height;
  let rowTo = -1;
  for (const cand of large) {
    for (const regions of [cand.shadowRegions, cand.litRegions]) {
      for (const r of regions) {
        if (seg.offsets[r + 1]! === seg.offsets[r]!) continue;
        rowFrom = Math.min(rowFrom, Math.floor(seg.pixels[seg.offsets[r]!]! / width));
        rowTo = Math.max(rowTo, Math.floor(seg.pixels[seg.offsets[r + 1]! - 1]! / width));
      }
    }
  }
  // Scratch (scratchBuffers.ts): read only here, and only within the rows asked for.
  const interior = erodeRegionClasses(
    seg.labels,
    labels,
    width,
    height,
    opts.erosionPx,
    rowFrom,
    rowTo,
    scratchU8('member.interior', n),
    scratchU8('member.erosionRows', n),
  );
  const interiorPixels = (regions: readonly number[], cls: number) => {
    let count = 0;
    for (const r of regions) count += seg.offsets[r + 1]! - seg.offsets[r]!;
    const out = new Uint32Array(count);
    count = 0;
    for (const r of regions) {
      for (let k = seg.offsets[r]!; k < seg.offsets[r + 1]!; k++) {
        const p = seg.pixels[k]!;
        if (interior[p] === cls) out[count++] = p;
      }
    }
    return out.subarray(0, count);
  };
  for (const cand of large) {
    const shadow = interiorPixels(cand.shadowRegions, 2);
    const lit = interiorPixels(cand.litRegions, 1);
    if (shadow.length < opts.minRegionPx || lit.length < opts.minRegionPx) continue;
    proposals.push({ member, shadow, lit, outlineSupport: cand.outlineSupport });
  }
  return result;
}

/**
 * The image's shadow mask for one mode: the lower minimum of each member's labelling energy that
 * block moves find (labelBlocks.ts: lit blocks that are the unlabelled rest of a shadow), and of
 * those, pixel by pixel, the majority of the members that label any shadow for this β (one whose
 * segmentation missed the shadow altogether has no say on where its edge runs). The pairs keep
 * ICM's labels, grown region by region from the supported steps. Measured both ways on the 19
 * shared pairs (docs/auto-pairs.md): pairs from the block labels scored 3.70 mean ΔE00 against
 * 3.80, but moved by up to 4.7 under a 1-px shift and 2.5 under ±1 code of noise (a whole block
 * joins a shadow or not), against under 2 from ICM's; the gain did not survive the perturbations
 * (their means 3.77–3.92 against 3.70–3.90), so the pairs stay as they were. Only the mode that is
 * reported needs its mask, so it is made for that one alone (the modes tried before it gave none).
 */
function shadowMaskOf(
  members: readonly Segmentation[],
  labellings: readonly MemberLabelling[],
  n: number,
): Uint8Array {
  const shadowVotes = scratchU8('mode.shadowVotes', n).fill(0); // read only here
  let seeing = 0;
  members.forEach((seg, k) => {
    const { energy, labels } = labellings[k]!;
    const maskLabels = blockMoves(energy, Uint8Array.from(labels));
    const regionLabels = seg.labels;
    let shadowPixels = 0;
    for (let p = 0; p < n; p++) {
      const l = regionLabels[p]!;
      if (l >= 0 && maskLabels[l]) {
        shadowPixels++;
        shadowVotes[p] = shadowVotes[p]! + 1;
      }
    }
    if (shadowPixels > 0) seeing++;
  });
  const shadowMask = new Uint8Array(n);
  const need = Math.floor(seeing / 2) + 1;
  for (let p = 0; p < n; p++) shadowMask[p] = shadowVotes[p]! >= need ? 1 : 0;
  return shadowMask;
}

/**
 * The proposals for one mode of the shared β, from every member of the ensemble. What only the
 * reported result needs is left for `report` to make: its shadow mask (from `labellings`) and its
 * proposals' boxes and outlines at full resolution (from `pairs`, best first).
 */
function proposalsForMode(
  mode: Consensus,
  members: readonly Segmentation[],
  a: AnalysisImage,
  logs: LogImages,
  geometry: AnalysisGeometry,
  clipThresholdLinear: number,
  opts: ProposePairsOptions,
): ModeResult {
  const { width, height } = a;
  const d = mode.step;
  const consensusBeta: Rgb = [Math.exp(-d[0]), Math.exp(-d[1]), Math.exp(-d[2])];
  const all: MemberProposal[] = [];
  const labellings: MemberLabelling[] = [];
  let componentsWithoutLit = 0;
  let candidateCount = 0;
  members.forEach((seg, k) => {
    const found = memberProposals(seg, k, d, width, height, clipThresholdLinear, opts);
    all.push(...found.proposals);
    labellings.push(found.labelling);
    componentsWithoutLit += found.componentsWithoutLit;
    candidateCount += found.candidates;
  });
  const combined = combineMemberProposals(all, members.length, a, logs.logY, consensusBeta, mode, opts);
  const pairs = combined.slice(0, opts.maxProposals);
  if (pairs.length === 0) {
    const result = empty(
      'no-matching-lit-ground',
      candidateCount === 0
        ? `${componentsWithoutLit} shadow region${componentsWithoutLit === 1 ? '' : 's'} found (over ${members.length} segmentations), none with lit ground of the same material beside it`
        : 'shadow and lit regions were found, but none large, clean and consistent enough to measure',
      geometry,
    );
    result.consensusBeta = consensusBeta;
    return { result, labellings, pairs };
  }
  const best = pairs[0]!;
  return {
    result: {
      status: 'ok',
      reason: `${pairs.length} pair${pairs.length === 1 ? '' : 's'} proposed; the best has β ${best.beta.map((b) => b.toFixed(3)).join('/')} (confidence ${best.confidence.toFixed(2)})`,
      proposals: [], // made by report if this mode is reported
      shadowMask: new Uint8Array(0), // likewise
      analysis: geometry,
      consensusBeta,
    },
    labellings,
    pairs,
  };
}

/** A mode's result, and what its report needs (proposalsForMode); a refusal before it: none. */
interface ModeResult {
  result: PairProposals;
  labellings: MemberLabelling[] | null;
  pairs: CombinedProposal[];
}

/** The reported mode's result completed: its proposals' regions and its shadow mask. */
function report(
  reported: ModeResult,
  members: readonly Segmentation[],
  geometry: AnalysisGeometry,
): PairProposals {
  const { result, labellings, pairs } = reported;
  if (pairs.length > 0) {
    result.proposals = pairs.map((k, i): PairProposal => ({
      ...k,
      id: `auto-${i + 1}`,
      shadow: proposedRegion(k.shadow, geometry),
      lit: proposedRegion(k.lit, geometry),
    }));
  }
  if (labellings) result.shadowMask = shadowMaskOf(members, labellings, geometry.width * geometry.height);
  return result;
}

export function findPairs(
  a: AnalysisImage,
  geometry: AnalysisGeometry,
  groundOnly: Uint8Array | null,
  clipThresholdLinear: number,
  opts: ProposePairsOptions,
): PairProposals {
  const { width, height } = a;
  const n = width * height;
  const valid = new Uint8Array(n);
  for (let p = 0; p < n; p++) valid[p] = a.flag[p] === PIXEL_VALID && (!groundOnly || groundOnly[p]) ? 1 : 0;
  const logs = logImages(a, valid, opts.nearBlackLinear);
  const members = ENSEMBLE_SEED_OFFSETS.map((offset, k) =>
    segment(logs, width, height, offset, opts.analysisMaxSidePx, k),
  );
  // One pool of votes: each member's boundaries at 1/K of their weight, so the pooled weights are
  // on the scale of one segmentation's (the extent test below reads them as pixel counts).
  const pooled: ShadowEdge[] = [];
  for (const seg of members)
    for (const e of seg.edges) pooled.push({ ...e, weight: e.weight / members.length });
  const modes = consensusModes(pooled, CONSENSUS_BANDWIDTH_LOG, SUPPORT_RADIUS_LOG, MAX_MODES_TRIED);
  if (modes.length === 0) {
    return empty(
      'no-shadow-found',
      'no boundary in the image is 20–98 % darker on one side with the bluer colour of a daylight shadow',
      geometry,
    );
  }
  let validPixels = 0;
  for (let p = 0; p < n; p++) validPixels += valid[p]!;
  // Each mode is a hypothesis of the sun shadow's β, tried densest first. Density alone does not
  // decide: vegetation, shading and material edges can outvote a shadow whose outline the
  // segmentation breaks up. So the proposals each mode leads to are weighed too: the modes are
  // tried until one gives a proposal of confidence ≥ CONFIDENT, and otherwise the mode whose best
  // proposal is the most confident wins. A mode with no lit ground of its material beside its
  // "shadow" is no evidence against the next.
  let refusal: ModeResult | null = null;
  let chosen: ModeResult | null = null;
  for (const mode of modes) {
    let tried: ModeResult;
    const extent = mode.supportWeight / Math.max(1, validPixels);
    const betaY = Math.exp(logLuminance(-mode.step[0], -mode.step[1], -mode.step[2]));
    const [deep, faint] = SKY_ONLY_BETA_Y;
    const minExtent = MIN_SHADOW_EXTENT * Math.min(1, Math.max(0, (betaY - deep) / (faint - deep)));
    if (mode.supportWeight < MIN_SUPPORT_LENGTH) {
      tried = {
        result: empty(
          'no-shadow-found',
          `the shadow-like boundaries share no β (the best agreeing outline is ${mode.supportWeight.toFixed(0)} px long, at least ${MIN_SUPPORT_LENGTH} needed)`,
          geometry,
        ),
        labellings: null,
        pairs: [],
      };
    } else if (extent < minExtent) {
      tried = {
        result: empty(
          'no-shadow-found',
          `the shadow-like steps that agree on one β (β_Y ${betaY.toFixed(2)}) stand on ${(100 * extent).toFixed(1)} % of the ground in view (at least ${(100 * minExtent).toFixed(1)} % needed): with the sun out, the shadows of the objects in view cover more; steps this faint and small are shading and sky-visibility changes at objects' feet`,
          geometry,
        ),
        labellings: null,
        pairs: [],
      };
    } else {
      const found = proposalsForMode(mode, members, a, logs, geometry, clipThresholdLinear, opts);
      if (found.result.status === 'ok') {
        if (!chosen || found.pairs[0]!.confidence > chosen.pairs[0]!.confidence) chosen = found;
        if (chosen.pairs[0]!.confidence >= CONFIDENT) break;
        continue;
      }
      tried = found;
    }
    // The refusal reported is the densest mode's: the strongest evidence and why it failed.
    refusal ??= tried;
  }
  return report(chosen ?? refusal!, members, geometry);
}
