/**
 * Fusing several pairs into one sun/sky ratio per channel.
 *
 * Each usable pair's ratio (Eq. 8) is weighted by its inverse variance (the minimum-variance
 * unbiased combination of independent measurements: JCGM 100:2008; Taylor 1997, ch. 7), times a
 * penalty for clipped pixels and times the pair's confidence (the probability that it is a sun
 * shadow and lit ground of one material: 1 for a tapped pair, the proposal's confidence for an
 * automatic one), in the median as in the mean. Under a mixture of valid pairs and outliers the
 * weight of a measurement is its precision times its probability of being valid (the E-step of
 * EM for a two-component mixture: Dempster, Laird & Rubin 1977); the confidence is that
 * probability before the data are compared. The variance itself includes, for automatic pairs,
 * the texture correlated over each region (textureVariance.ts), so that small regions count for
 * what their means are worth. Ratios are fused unclamped and clamped to ≥ 0 only after, so a
 * covered sun does not bias the mean upward.
 *
 * A pair that disagrees with the others — a tap on another material, or in a shadow the user did
 * not see — is found against the weighted median (robust: one bad pair cannot move it) and
 * down-weighted by `INCONSISTENT_WEIGHT`. That needs three pairs: with two, nobody can say which is
 * wrong, so a disagreement is only reported.
 *
 * References
 * - JCGM 100:2008 (GUM); Taylor, J. R. (1997), An Introduction to Error Analysis, 2nd ed., ch. 7.
 * - Dempster, A. P., Laird, N. M. & Rubin, D. B. (1977). Maximum likelihood from incomplete data
 *   via the EM algorithm. JRSS B 39(1).
 */
import type { Rgb } from '../radiometry/rgb.js';
import type { PairAssessment } from './pairAssessment.js';
import { pairIsUsed } from './status.js';

/** A pair flagged inconsistent keeps this share of its weight (it is reported, not dropped). */
export const INCONSISTENT_WEIGHT = 1e-3;
/** Disagreement, in combined σ, beyond which a pair is inconsistent. */
export const CONSISTENCY_SIGMAS = 3;
/**
 * Spread between pairs expected beyond their own noise (15 % of the ratio): real materials are not
 * perfectly Lambertian and sky visibilities are guesses, so pairs differ more than pixel noise says.
 */
export const CONSISTENCY_RELATIVE_TOLERANCE = 0.15;

export interface FusedRatio {
  /** Fused E⊥sun/E⊥sky per channel, unclamped. */
  ratio: Rgb;
  /** Its 1-σ uncertainty. */
  ratioSigma: Rgb;
  /** Number of pairs that entered. */
  usedPairCount: number;
  /** Each pair's share of the weight, averaged over channels (0 for pairs not used). */
  weights: number[];
  warnings: string[];
}

/** A fresh result to pass as `target` (reuse it frame after frame). */
export function createFusedRatio(): FusedRatio {
  return { ratio: [0, 0, 0], ratioSigma: [0, 0, 0], usedPairCount: 0, weights: [], warnings: [] };
}

// Scratch reused by every call, grown when a call has more pairs: no allocation per frame.
/** weight[3·u + c]: the u-th used pair, channel c. */
let weight = new Float64Array(3 * 8);
/** Indices (into `pairs`) of the used pairs. */
let order = new Int32Array(8);
/** For a pair index, its position u among the used pairs. */
let usedPosition = new Int32Array(8);

function ensureScratch(count: number): void {
  if (order.length >= count) return;
  weight = new Float64Array(3 * count);
  order = new Int32Array(count);
  usedPosition = new Int32Array(count);
}

function positionOf(pairIndex: number): number {
  return usedPosition[pairIndex]!;
}

/** Weighted median of channel c of the used pairs (insertion sort: a handful of pairs). */
function weightedMedian(pairs: readonly PairAssessment[], used: number, c: number): number {
  for (let i = 1; i < used; i++) {
    const k = order[i]!;
    let j = i - 1;
    while (j >= 0 && pairs[order[j]!]!.ratio[c]! > pairs[k]!.ratio[c]!) {
      order[j + 1] = order[j]!;
      j--;
    }
    order[j + 1] = k;
  }
  let total = 0;
  for (let u = 0; u < used; u++) total += weight[3 * u + c]!;
  let acc = 0;
  for (let i = 0; i < used; i++) {
    acc += weight[3 * positionOf(order[i]!) + c]!;
    if (acc >= total / 2) return pairs[order[i]!]!.ratio[c]!;
  }
  return pairs[order[used - 1]!]!.ratio[c]!;
}

/**
 * Fuses the usable pairs among the first `count` of `pairs`, marking inconsistent ones in place,
 * into `target`.
 */
export function fusePairs(
  pairs: readonly PairAssessment[],
  count: number = pairs.length,
  target: FusedRatio = createFusedRatio(),
): FusedRatio {
  ensureScratch(count);
  const fused = target;
  fused.warnings.length = 0;
  fused.weights.length = count;
  for (let i = 0; i < count; i++) fused.weights[i] = 0;
  for (let c = 0; c < 3; c++) fused.ratio[c] = fused.ratioSigma[c] = 0;

  // Inverse-variance weights per used pair and channel; σ = 0 (noise-free input) gets a tiny floor.
  let used = 0;
  for (let i = 0; i < count; i++) {
    const p = pairs[i]!;
    if (!pairIsUsed(p.status)) continue;
    for (let c = 0; c < 3; c++) {
      const s = p.ratioSigma[c]!;
      weight[3 * used + c] =
        (p.clippingPenalty * p.confidence) / Math.max(s * s, 1e-24 * (1 + p.ratio[c]! ** 2));
    }
    order[used] = i;
    usedPosition[i] = used;
    used++;
  }
  fused.usedPairCount = used;
  if (used === 0) return fused;

  if (used >= 3) {
    for (let c = 0; c < 3; c++) {
      const centre = weightedMedian(pairs, used, c);
      for (let u = 0; u < used; u++) {
        const p = pairs[order[u]!]!;
        const tol = Math.hypot(p.ratioSigma[c]!, CONSISTENCY_RELATIVE_TOLERANCE * Math.abs(centre));
        if (Math.abs(p.ratio[c]! - centre) > CONSISTENCY_SIGMAS * tol && p.status !== 'inconsistent') {
          p.status = 'inconsistent';
          p.reason = `its sun/sky ratio ${p.ratio[c]!.toPrecision(3)} is far from the other pairs' ${centre.toPrecision(3)}: another material, or a shadow on the lit patch?`;
        }
      }
    }
    for (let i = 0; i < count; i++) {
      const p = pairs[i]!;
      if (p.status !== 'inconsistent') continue;
      for (let c = 0; c < 3; c++) weight[3 * positionOf(i) + c]! *= INCONSISTENT_WEIGHT;
      fused.warnings.push(`pair ${p.id} is inconsistent with the others and was down-weighted`);
    }
  } else if (used === 2) {
    const a = pairs[order[0]!]!;
    const b = pairs[order[1]!]!;
    for (let c = 0; c < 3; c++) {
      const mean = 0.5 * (a.ratio[c]! + b.ratio[c]!);
      const tol = Math.hypot(
        a.ratioSigma[c]!,
        b.ratioSigma[c]!,
        CONSISTENCY_RELATIVE_TOLERANCE * Math.abs(mean),
      );
      if (Math.abs(a.ratio[c]! - b.ratio[c]!) > CONSISTENCY_SIGMAS * tol) {
        fused.warnings.push(
          `pairs ${a.id} and ${b.id} disagree (sun/sky ratio ${a.ratio[c]!.toPrecision(3)} vs ${b.ratio[c]!.toPrecision(3)}); add a third pair to tell which is off`,
        );
        break;
      }
    }
  }

  for (let c = 0; c < 3; c++) {
    let sumW = 0;
    let sumWR = 0;
    for (let i = 0; i < count; i++) {
      const p = pairs[i]!;
      if (!pairIsUsed(p.status)) continue;
      const w = weight[3 * positionOf(i) + c]!;
      sumW += w;
      sumWR += w * p.ratio[c]!;
    }
    fused.ratio[c] = sumWR / sumW;
    fused.ratioSigma[c] = 1 / Math.sqrt(sumW);
    // Each pair's share of this channel's weight, averaged over the three channels.
    for (let i = 0; i < count; i++) {
      if (!pairIsUsed(pairs[i]!.status)) continue;
      // ∞/∞ or 0/0 (weights that overflowed or underflowed) is no share: never a NaN weight.
      const share = weight[3 * positionOf(i) + c]! / sumW / 3;
      fused.weights[i]! += Number.isFinite(share) ? share : 0;
    }
  }
  const anySun = fused.ratio[0] > 0 || fused.ratio[1] > 0 || fused.ratio[2] > 0;
  const anyCovered = fused.ratio[0] <= 0 || fused.ratio[1] <= 0 || fused.ratio[2] <= 0;
  if (anySun && anyCovered) fused.warnings.push(CHANNELS_COVERED_WARNING);
  return fused;
}

const CHANNELS_COVERED_WARNING = "β ≥ V'/V in some channels only: those channels get no sun";
