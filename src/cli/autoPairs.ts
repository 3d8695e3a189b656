/**
 * `lumbra estimate --auto`: the pairs come from `proposePairs` (src/pairs) instead of --lit and
 * --shadow rectangles. Each proposed region is measured on the full-resolution image with the same
 * robust patch statistics as a tapped rectangle, so the estimator judges both alike and the output
 * describes them alike (a region's rectangle is its bounding box).
 */
import type { PairInput } from '../estimate/pairAssessment.js';
import { measurementFromStatistics } from '../estimate/patchMeasurement.js';
import type { Vec3 } from '../math/vec3.js';
import type { LinearImage } from '../radiometry/linearImage.js';
import { patchStatistics, type PatchStatistics, type PixelRect } from '../radiometry/patchStatistics.js';
import {
  proposalsTextureVariances,
  proposePairs,
  regionFullResolutionIndices,
  type GroundView,
  type PairProposals,
  type ProposedRegion,
} from '../index.js';

/** A pair as the estimate command reports it: the estimator's input and what was measured. */
export interface MeasuredPair {
  id: string;
  input: PairInput;
  lit: { rect: PixelRect; stats: PatchStatistics };
  shadow: { rect: PixelRect; stats: PatchStatistics };
}

export interface AutoPairOptions {
  sunDirectionWorld?: Readonly<Vec3>;
  groundView?: GroundView;
  /** Normal of the lit ground, world frame (default up). */
  litNormalWorld?: Vec3;
  skyVisibilityLit?: number;
  skyVisibilityShadow?: number;
}

/** Proposes pairs in `image` and measures each one; `pairs` is empty when nothing was proposed. */
export function autoPairs(
  image: LinearImage,
  options: AutoPairOptions,
): { result: PairProposals; pairs: MeasuredPair[] } {
  const result = proposePairs({
    image,
    ...(options.sunDirectionWorld && { sunDirectionWorld: options.sunDirectionWorld }),
    ...(options.groundView && { groundView: options.groundView }),
  });
  const measure = (region: ProposedRegion) => ({
    rect: region.boundingBoxPx,
    stats: patchStatistics(image, regionFullResolutionIndices(region, result.analysis)),
  });
  // As proposalsPairInputs (src/pairs/pairInputs.ts): the confidence and the regions' texture
  // correlated over their pixels enter the fusion's weights.
  const texture = proposalsTextureVariances(result, image);
  const pairs = result.proposals.map((p, i): MeasuredPair => {
    const lit = measure(p.lit);
    const shadow = measure(p.shadow);
    return {
      id: p.id,
      input: {
        id: p.id,
        lit: { ...measurementFromStatistics(lit.stats), correlatedTextureVariance: texture[i]!.lit },
        shadow: {
          ...measurementFromStatistics(shadow.stats),
          correlatedTextureVariance: texture[i]!.shadow,
        },
        confidence: p.confidence,
        ...(options.litNormalWorld && { litNormalWorld: options.litNormalWorld }),
        ...(options.skyVisibilityLit !== undefined && { skyVisibilityLit: options.skyVisibilityLit }),
        ...(options.skyVisibilityShadow !== undefined && {
          skyVisibilityShadow: options.skyVisibilityShadow,
        }),
      },
      lit,
      shadow,
    };
  });
  return { result, pairs };
}
