/**
 * The estimate with the light of known real surfaces (occluderBounce.ts) when some of those
 * surfaces are not in view: their radiance is then modelled from the estimate itself, which the
 * term changes, so the two are solved together by fixed-point iteration — estimate, model the
 * surfaces' radiance under it, estimate again with that light taken off, until E⊥sun and E⊥sky
 * settle. Each step scales the surfaces' light by ρ_g·F·ρ_surface (≲ 0.1), so a few steps suffice
 * (a live caller gets the same by modelling with the previous frame's estimate).
 *
 * Surfaces whose radiance is measured (their pixels in the frame) need no iteration: one
 * estimate with their light taken off.
 */
import type { Rgb } from '../radiometry/rgb.js';
import type { Vec3 } from '../math/vec3.js';
import {
  createDaylightEstimate,
  estimateDaylight,
  type DaylightEstimate,
  type EstimateInput,
} from './estimateDaylight.js';
import { DEFAULT_SURFACE_ALBEDO, modelledSurfaceRadiance, type SurfaceLight } from './occluderBounce.js';
import type { PairInput } from './pairAssessment.js';

/** One real surface as a patch sees it (src/geometry/occluderFormFactors.ts gives the first two). */
export interface PatchSurface {
  /** Which plane it is, for messages and look-ups (an index into the caller's planes). */
  planeIndex?: number;
  /** F_i, [0, 1]. */
  formFactor: number;
  /** The unit normal of its side that faces the patch. */
  seenSideNormalWorld: Readonly<Vec3>;
  /** Its radiance toward the patch, measured (camera-linear); absent: modelled. */
  radianceLinear?: Readonly<Rgb>;
  /** Its albedo for the model; default DEFAULT_SURFACE_ALBEDO. */
  albedo?: number;
}

/** The surfaces each patch of a pair sees. */
export interface PairSurfaces {
  lit: readonly PatchSurface[];
  shadow: readonly PatchSurface[];
}

export interface SurfaceBounceOptions {
  /** Most estimates made (the first has no surface light). Default 8. */
  maxIterations?: number;
  /** Stop when E⊥sun and E⊥sky change by less than this share between steps. Default 1e-4. */
  tolerance?: number;
}

export interface SurfaceBounceEstimate {
  estimate: DaylightEstimate;
  /** The pairs as solved in the last step, with their `occluderRadiance`. */
  pairs: PairInput[];
  /** Estimates made. */
  iterations: number;
  converged: boolean;
}

function radianceSum(surfaces: readonly PatchSurface[], light: SurfaceLight | null): Rgb {
  const sum: Rgb = [0, 0, 0];
  const modelled: Rgb = [0, 0, 0];
  for (const s of surfaces) {
    let l = s.radianceLinear;
    if (l === undefined) {
      if (light === null) continue; // no estimate to model it with yet
      l = modelledSurfaceRadiance(light, s.seenSideNormalWorld, s.albedo ?? DEFAULT_SURFACE_ALBEDO, modelled);
    }
    for (let c = 0; c < 3; c++) sum[c]! += s.formFactor * l[c]!;
  }
  return sum;
}

function change(a: Readonly<Rgb>, b: Readonly<Rgb>): number {
  let worst = 0;
  for (let c = 0; c < 3; c++)
    worst = Math.max(worst, Math.abs(a[c]! - b[c]!) / Math.max(Math.abs(b[c]!), 1e-30));
  return worst;
}

/**
 * estimateDaylight with each pair's `occluderRadiance` from the surfaces its patches see
 * (`surfaces[i]` for `input.pairs[i]`; undefined: none). Allocates: for still frames, the
 * command line and benchmarks, not per frame.
 */
export function estimateDaylightWithSurfaces(
  input: EstimateInput,
  surfaces: readonly (PairSurfaces | undefined)[],
  options: SurfaceBounceOptions = {},
): SurfaceBounceEstimate {
  const maxIterations = options.maxIterations ?? 8;
  const tolerance = options.tolerance ?? 1e-4;
  if (!(Number.isInteger(maxIterations) && maxIterations >= 1))
    throw new RangeError(`maxIterations ${maxIterations} is not an integer ≥ 1`);
  const allMeasured = surfaces.every(
    (p) => p === undefined || [...p.lit, ...p.shadow].every((s) => s.radianceLinear !== undefined),
  );
  let light: DaylightEstimate | null = null;
  let pairs: PairInput[] = [...input.pairs];
  let estimate = createDaylightEstimate();
  let iterations = 0;
  let converged = false;
  while (iterations < maxIterations) {
    pairs = input.pairs.map((pair, i) => {
      const seen = surfaces[i];
      if (seen === undefined || (seen.lit.length === 0 && seen.shadow.length === 0)) return pair;
      return {
        ...pair,
        occluderRadiance: { lit: radianceSum(seen.lit, light), shadow: radianceSum(seen.shadow, light) },
      };
    });
    estimate = estimateDaylight({ ...input, pairs }, createDaylightEstimate());
    iterations++;
    if (!estimate.hasEstimate) break;
    if (allMeasured) {
      converged = true;
      break;
    }
    if (
      light !== null &&
      change(estimate.sunIrradiance, light.sunIrradiance) < tolerance &&
      change(estimate.skyIrradiance, light.skyIrradiance) < tolerance
    ) {
      converged = true;
      break;
    }
    light = estimate;
  }
  return { estimate, pairs, iterations, converged };
}
