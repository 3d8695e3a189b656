/**
 * The automatic pairs' fusion with and without each of its two terms, for the ablation rows of
 * docs/auto-pairs.md: the same pair inputs with the regions' correlated texture variance
 * (src/estimate/textureVariance.ts) and/or the proposals' confidence taken out. "pixel noise
 * only" is the fusion as it was before both (identical inputs to the earlier code's).
 */
import type { PairInput } from '../../src/estimate/pairAssessment.js';

export const FUSION_VARIANTS = ['pixel noise only', 'texture', 'confidence', 'texture + confidence'] as const;
export type FusionVariant = (typeof FUSION_VARIANTS)[number];

/** `pairs` with the terms the variant leaves out removed (copies; the inputs are not changed). */
export function fusionVariant(pairs: readonly PairInput[], variant: FusionVariant): PairInput[] {
  const texture = variant === 'texture' || variant === 'texture + confidence';
  const confidence = variant === 'confidence' || variant === 'texture + confidence';
  return pairs.map(({ confidence: c, ...p }) => ({
    ...p,
    lit: texture ? p.lit : { ...p.lit, correlatedTextureVariance: undefined },
    shadow: texture ? p.shadow : { ...p.shadow, correlatedTextureVariance: undefined },
    ...(confidence && c !== undefined && { confidence: c }),
  }));
}
