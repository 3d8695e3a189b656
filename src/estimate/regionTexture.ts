/**
 * The texture terms of automatic pairs: each region's correlated texture variance
 * (textureVariance.ts), with one scaling exponent α measured over every region of the image's
 * proposals (the more regions and scales, the better α is known; a small region alone has too few
 * blocks to show how its texture averages out).
 */
import { blockVarianceProfile, type BlockVarianceProfile } from '../radiometry/blockVariance.js';
import type { LinearImage } from '../radiometry/linearImage.js';
import { correlatedTextureVariance, textureScalingExponent } from './textureVariance.js';

/** The full-resolution pixels of a pair's two regions. */
export interface PairRegionPixels {
  lit: ArrayLike<number>;
  shadow: ArrayLike<number>;
}

export interface PairsTextureVariances {
  /** The scaling exponent α pooled over every region (textureScalingExponent). */
  alpha: number;
  /** Per pair (as `regions`): Var ln(mean) of its lit and shadow region beyond pixel noise. */
  pairs: { lit: number; shadow: number }[];
}

/** Each pair's lit and shadow correlated texture variance, with one α pooled over all regions. */
export function pairsTextureVariances(
  image: LinearImage,
  regions: readonly PairRegionPixels[],
): PairsTextureVariances {
  const profiles: { lit: BlockVarianceProfile; shadow: BlockVarianceProfile }[] = regions.map((r) => ({
    lit: blockVarianceProfile(image, r.lit),
    shadow: blockVarianceProfile(image, r.shadow),
  }));
  const alpha = textureScalingExponent(profiles.flatMap((p) => [p.lit, p.shadow]));
  return {
    alpha,
    pairs: profiles.map((p) => ({
      lit: correlatedTextureVariance(p.lit, alpha),
      shadow: correlatedTextureVariance(p.shadow, alpha),
    })),
  };
}
