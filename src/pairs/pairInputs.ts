/**
 * From a proposal to the estimator's input: the `PairInput` that `estimateDaylight` takes
 * (src/estimate), measured on the full-resolution image with the same robust patch statistics as a
 * tapped patch, so an automatic pair and a tapped one are judged alike — plus what only an
 * automatic pair has: its confidence, and each region's texture correlated over its pixels
 * (src/estimate/textureVariance.ts), both of which the fusion weighs.
 */
import type { PairInput } from '../estimate/pairAssessment.js';
import { measurementFromStatistics } from '../estimate/patchMeasurement.js';
import { pairsTextureVariances } from '../estimate/regionTexture.js';
import type { LinearImage } from '../radiometry/linearImage.js';
import { patchStatistics } from '../radiometry/patchStatistics.js';
import type { Vec3 } from '../math/vec3.js';
import type { AnalysisGeometry, PairProposal, PairProposals, ProposedRegion } from './proposal.js';

/**
 * The full-resolution pixel indices (row-major, ascending by analysis pixel, then row) covered by
 * a region's analysis pixels: each analysis pixel stands for its block of `blockPx` × `blockPx`
 * input pixels (clipped at the image's right and bottom edges).
 */
export function regionFullResolutionIndices(
  region: Pick<ProposedRegion, 'analysisPixelIndices'>,
  analysis: AnalysisGeometry,
): Uint32Array {
  const { width, blockPx: b, fullWidth, fullHeight } = analysis;
  const indices: number[] = [];
  for (const a of region.analysisPixelIndices) {
    const ax = a % width;
    const ay = (a - ax) / width;
    const y1 = Math.min((ay + 1) * b, fullHeight);
    const x1 = Math.min((ax + 1) * b, fullWidth);
    for (let y = ay * b; y < y1; y++) for (let x = ax * b; x < x1; x++) indices.push(y * fullWidth + x);
  }
  return Uint32Array.from(indices);
}

export interface PairInputOptions {
  /** Normal of the ground the pair lies on, world frame. Default up (open horizontal ground). */
  normalWorld?: Readonly<Vec3>;
  /** V_s and V'_s of the lit and shadow regions. Default 1 (open ground). */
  skyVisibilityLit?: number;
  skyVisibilityShadow?: number;
  /**
   * The regions' correlated texture variances (src/estimate/regionTexture.ts), when measured with
   * an α pooled over other proposals too; default: measured on this pair's two regions alone.
   */
  textureVariance?: { lit: number; shadow: number };
}

/**
 * The estimator input of one proposal, measured on `image` — the full-resolution frame the
 * proposals were made on (its size must be `analysis.fullWidth` × `analysis.fullHeight`).
 */
export function proposalPairInput(
  proposal: PairProposal,
  image: LinearImage,
  analysis: AnalysisGeometry,
  options: PairInputOptions = {},
): PairInput {
  if (image.width !== analysis.fullWidth || image.height !== analysis.fullHeight) {
    throw new RangeError(
      `the image is ${image.width}×${image.height} but the proposals were made on ${analysis.fullWidth}×${analysis.fullHeight}`,
    );
  }
  const litPixels = regionFullResolutionIndices(proposal.lit, analysis);
  const shadowPixels = regionFullResolutionIndices(proposal.shadow, analysis);
  const texture =
    options.textureVariance ??
    pairsTextureVariances(image, [{ lit: litPixels, shadow: shadowPixels }]).pairs[0]!;
  const measure = (pixels: Uint32Array, textureVariance: number) => ({
    ...measurementFromStatistics(patchStatistics(image, pixels)),
    correlatedTextureVariance: textureVariance,
  });
  return {
    id: proposal.id,
    lit: measure(litPixels, texture.lit),
    shadow: measure(shadowPixels, texture.shadow),
    // The proposal's confidence is the fusion's prior that it is a same-material sun/shadow pair.
    confidence: proposal.confidence,
    litNormalWorld: options.normalWorld,
    skyVisibilityLit: options.skyVisibilityLit,
    skyVisibilityShadow: options.skyVisibilityShadow,
  };
}

/** The estimator inputs of every proposal of a result, best first ([] when there are none). */
export function proposalsPairInputs(
  result: PairProposals,
  image: LinearImage,
  options: PairInputOptions = {},
): PairInput[] {
  const texture = proposalsTextureVariances(result, image);
  return result.proposals.map((p, i) =>
    proposalPairInput(p, image, result.analysis, { ...options, textureVariance: texture[i] }),
  );
}

/** Every proposal's correlated texture variances, with one α pooled over all their regions. */
export function proposalsTextureVariances(
  result: PairProposals,
  image: LinearImage,
): { lit: number; shadow: number }[] {
  return pairsTextureVariances(
    image,
    result.proposals.map((p) => ({
      lit: regionFullResolutionIndices(p.lit, result.analysis),
      shadow: regionFullResolutionIndices(p.shadow, result.analysis),
    })),
  ).pairs;
}
