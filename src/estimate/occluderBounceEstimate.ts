/**
 * The estimate with the light of known real surfaces (occluderBounce.ts) when some of those
 * surfaces are not in view: their radiance is then modelled from the estimate itself, which the
 * term changes, so the two are solved together — x = (E⊥sun, E⊥sky) such that the estimate made
 * with the surfaces modelled under x is x again. The map is close to affine in x (the modelled
 * radiances are linear in it), but its slope is not small beside a tall sunlit wall under a low
 * sun (F·ρ_surface·(n_wall·ŝ)/(n·ŝ) reaches 0.2–0.9: plain fixed-point iteration would crawl or
 * diverge), so the fixed point is found by Newton's method with a forward-difference Jacobian
 * (6 × 6), which an affine map gives in one step. A live caller can instead model with the
 * previous frame's estimate.
 *
 * Surfaces whose radiance is measured (their pixels in the frame) need none of this: one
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
  /** Most Newton steps. Default 8. */
  maxIterations?: number;
  /** Stop when E⊥sun and E⊥sky change by less than this share. Default 1e-6. */
  tolerance?: number;
}

export interface SurfaceBounceEstimate {
  estimate: DaylightEstimate;
  /** The pairs as solved in the last step, with their `occluderRadiance`. */
  pairs: PairInput[];
  /** Estimates made (1 when every surface is measured or none is seen). */
  iterations: number;
  converged: boolean;
}

type Light = readonly number[]; // E⊥sun r, g, b, E⊥sky r, g, b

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

/** Solves A·x = b (n × n, row-major copy) by Gaussian elimination with partial pivoting; null if singular. */
function solveLinear(a: number[][], b: number[]): number[] | null {
  const n = b.length;
  const m = a.map((row, i) => [...row, b[i]!]);
  for (let k = 0; k < n; k++) {
    let pivot = k;
    for (let i = k + 1; i < n; i++) if (Math.abs(m[i]![k]!) > Math.abs(m[pivot]![k]!)) pivot = i;
    if (!(Math.abs(m[pivot]![k]!) > 1e-12)) return null;
    [m[k], m[pivot]] = [m[pivot]!, m[k]!];
    for (let i = k + 1; i < n; i++) {
      const f = m[i]![k]! / m[k]![k]!;
      for (let j = k; j <= n; j++) m[i]![j]! -= f * m[k]![j]!;
    }
  }
  const x = new Array<number>(n).fill(0);
  for (let i = n - 1; i >= 0; i--) {
    let sum = m[i]![n]!;
    for (let j = i + 1; j < n; j++) sum -= m[i]![j]! * x[j]!;
    x[i] = sum / m[i]![i]!;
  }
  return x;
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
  const tolerance = options.tolerance ?? 1e-6;
  if (!(Number.isInteger(maxIterations) && maxIterations >= 1))
    throw new RangeError(`maxIterations ${maxIterations} is not an integer ≥ 1`);
  let iterations = 0;
  // The light the modelled surfaces are lit by: x, with the first estimate's sun direction and
  // ground radiances (the measured patches: they do not change with x).
  const lightOf = (x: Light | null, base: DaylightEstimate): SurfaceLight | null =>
    x === null
      ? null
      : {
          sunIrradiance: [x[0]!, x[1]!, x[2]!],
          skyIrradiance: [x[3]!, x[4]!, x[5]!],
          sunDirectionWorld: base.sunDirectionWorld,
          groundRadianceLit: base.groundRadianceLit,
          groundRadianceShadow: base.groundRadianceShadow,
        };
  const evaluate = (light: SurfaceLight | null) => {
    const pairs = input.pairs.map((pair, i) => {
      const seen = surfaces[i];
      if (seen === undefined || (seen.lit.length === 0 && seen.shadow.length === 0)) return pair;
      return {
        ...pair,
        occluderRadiance: { lit: radianceSum(seen.lit, light), shadow: radianceSum(seen.shadow, light) },
      };
    });
    iterations++;
    const estimate = estimateDaylight({ ...input, pairs }, createDaylightEstimate());
    const x: Light = [...estimate.sunIrradiance, ...estimate.skyIrradiance];
    return { estimate, pairs, x };
  };
  const first = evaluate(null);
  const anyModelled = surfaces.some(
    (p) => p !== undefined && [...p.lit, ...p.shadow].some((s) => s.radianceLinear === undefined),
  );
  if (!anyModelled || !first.estimate.hasEstimate)
    return {
      estimate: first.estimate,
      pairs: first.pairs,
      iterations,
      converged: first.estimate.hasEstimate,
    };
  const base = first.estimate;
  let x = first.x;
  let current = evaluate(lightOf(x, base));
  for (let step = 0; step < maxIterations; step++) {
    if (!current.estimate.hasEstimate) break;
    const residual = current.x.map((g, k) => g - x[k]!);
    const scale = Math.max(...x.map(Math.abs), 1e-30);
    if (residual.every((r, k) => Math.abs(r) <= tolerance * Math.max(Math.abs(x[k]!), 1e-3 * scale)))
      return { estimate: current.estimate, pairs: current.pairs, iterations, converged: true };
    // Newton on r(x) = G(x) − x: (I − J)·δ = r, J by forward differences.
    const jacobian: number[][] = x.map(() => new Array<number>(x.length).fill(0));
    for (let k = 0; k < x.length; k++) {
      const h = 1e-4 * Math.max(Math.abs(x[k]!), 1e-3 * scale);
      const shifted = x.map((v, j) => (j === k ? v + h : v));
      const probe = evaluate(lightOf(shifted, base));
      if (!probe.estimate.hasEstimate) return { ...current, iterations, converged: false };
      for (let j = 0; j < x.length; j++) jacobian[j]![k] = (probe.x[j]! - current.x[j]!) / h;
    }
    const delta = solveLinear(
      jacobian.map((row, j) => row.map((v, k) => (j === k ? 1 : 0) - v)),
      residual,
    );
    // Singular (no unique fixed point): the plain iterate.
    const next = delta === null ? current.x : x.map((v, k) => Math.max(0, v + delta[k]!));
    x = next;
    current = evaluate(lightOf(x, base));
  }
  return { estimate: current.estimate, pairs: current.pairs, iterations, converged: false };
}
