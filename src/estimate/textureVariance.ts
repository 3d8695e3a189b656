/**
 * The variance of a region's mean albedo when the ground's texture is spatially correlated.
 *
 * A pair's β is the light ratio times the albedo ratio of its two regions (Eq. 6–7); the paper
 * assumes the latter is 1 (Sec. 3.2). Over a region of N pixels of white texture its error would
 * fall as σ²/N, which is all the pixel standard error (σ/√N, pairAssessment.ts) says. Real ground
 * is not white: its texture is correlated over many pixels and close to scale-invariant (natural
 * images' power spectra fall about as 1/f²: Field 1987; Ruderman 1994), so the mean of a region
 * varies by far more than σ²/N, and by more the smaller the region is. Two small regions of "the
 * same" ground then differ in mean albedo by more than their pixel noise, and several small pairs
 * on one texture should not outweigh one large pair (docs/auto-pairs.md, "Rendered recordings").
 *
 * Model: the variance of b × b block means of ln Y falls as a power of the block's area,
 *   V(b) = V(b*) · (b*²/b²)^α,  0 ≤ α ≤ 1,
 * (α = 1 white texture; α < 1 correlated; α = 0 no averaging at all), which is the aggregated
 * variance of a self-similar field, α = 2 − 2H for a Hurst exponent H (Beran 1994, ch. 4.4). α is
 * measured from the image itself: the slopes between successive scales of the regions' own block
 * variances (src/radiometry/blockVariance.ts), pooled with the inverse variance of each slope's
 * estimate (Var ln s² ≈ 2/(n − 1) for n blocks: a normal sample's variance). The region's mean
 * then has the variance of its coarsest measured blocks extrapolated to its whole area, N pixels:
 *   Var(ln mean) = V(b*) · (b*²/N)^α,
 * of which the white part V(1)/N is the pixel noise already counted; the rest is returned.
 *
 * References
 * - Beran, J. (1994). Statistics for Long-Memory Processes. Chapman & Hall, ch. 4.4 (variance plots).
 * - Field, D. J. (1987). Relations between the statistics of natural images and the response
 *   properties of cortical cells. JOSA A 4(12). Ruderman, D. L. (1994). The statistics of natural
 *   images. Network 5(4).
 */
import type { BlockVarianceProfile } from '../radiometry/blockVariance.js';

/**
 * α with no evidence (no region with two measured scales): white texture, so that a pair without a
 * profile keeps the pixel noise as its only spread (as before this term existed).
 */
export const WHITE_TEXTURE_EXPONENT = 1;

/**
 * The pooled scaling exponent α of the profiles: each pair of successive scales (b, 2b) of each
 * profile gives α_k = ln(V(b)/V(2b)) / ln 4 with variance 2/(n_b − 1) + 2/(n_2b − 1) (over ln 4
 * squared); their inverse-variance mean, clamped to [0, 1]. `WHITE_TEXTURE_EXPONENT` when no
 * profile has two scales with variance.
 */
export function textureScalingExponent(profiles: readonly BlockVarianceProfile[]): number {
  let sumW = 0;
  let sumWA = 0;
  for (const p of profiles) {
    for (let k = 0; k + 1 < p.variances.length; k++) {
      const v0 = p.variances[k]!;
      const v1 = p.variances[k + 1]!;
      const n0 = p.blockCounts[k]!;
      const n1 = p.blockCounts[k + 1]!;
      if (!(v0 > 0 && v1 > 0 && n0 > 1 && n1 > 1)) continue;
      const alpha = Math.log(v0 / v1) / Math.log(4);
      const varAlpha = (2 / (n0 - 1) + 2 / (n1 - 1)) / Math.log(4) ** 2;
      sumW += 1 / varAlpha;
      sumWA += alpha / varAlpha;
    }
  }
  if (!(sumW > 0)) return WHITE_TEXTURE_EXPONENT;
  return Math.min(1, Math.max(0, sumWA / sumW));
}

/**
 * Var(ln mean) of the region of `profile` beyond its white pixel noise, for scaling exponent
 * `alpha`: V(b*)·(b*²/N)^α − V(1)/N, at least 0 (b* the profile's coarsest scale, N its pixels).
 * 0 for an empty profile.
 */
export function correlatedTextureVariance(profile: BlockVarianceProfile, alpha: number): number {
  const levels = profile.variances.length;
  const n = profile.pixelCount;
  if (levels === 0 || !(n > 0)) return 0;
  const a = Math.min(1, Math.max(0, alpha));
  const b = profile.scalesPx[levels - 1]!;
  const total = profile.variances[levels - 1]! * ((b * b) / n) ** a;
  const white = profile.variances[0]! / n;
  const excess = total - white;
  return excess > 0 && Number.isFinite(excess) ? excess : 0;
}
