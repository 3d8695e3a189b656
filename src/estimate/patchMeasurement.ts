/**
 * What the estimator needs to know of one patch: its linear mean and how far to trust it.
 */
import type { PatchStatistics } from '../radiometry/patchStatistics.js';
import type { Rgb } from '../radiometry/rgb.js';

export interface PatchMeasurement {
  /** Linear mean RGB of the patch (the robust mean where there is one). */
  meanLinear: Readonly<Rgb>;
  /** Pixels that entered the mean. Unknown: treated as many (no noise term). */
  pixelCount?: number;
  /** Per-channel standard deviation of those pixels, linear. Unknown: zeros. */
  standardDeviation?: Readonly<Rgb>;
  /** Share of the patch's pixels that were clipped, in [0, 1]. Unknown: 0. */
  clippedFraction?: number;
  /**
   * Variance of ln(mean) from the patch's texture being correlated over many pixels, beyond the
   * white pixel noise standardDeviation²/pixelCount (textureVariance.ts). An automatic region
   * measures it from its own block means; a tapped patch gives none. Unknown: 0.
   */
  correlatedTextureVariance?: number;
}

/** The measurement of a patch from its CPU (or GPU) statistics: the robust mean and its spread. */
export function measurementFromStatistics(statistics: PatchStatistics): PatchMeasurement {
  return {
    meanLinear: statistics.robustMean,
    pixelCount: statistics.robustPixelCount,
    standardDeviation: statistics.standardDeviation,
    clippedFraction: statistics.clippedFraction,
  };
}
