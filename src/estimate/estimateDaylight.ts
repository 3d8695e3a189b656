/**
 * The estimator: sun and sky irradiance, per channel, from lit/shadow pairs and the frame's
 * brightness (Bertolini & Madsen 2020, Sec. 3.2), with every failure typed.
 *
 * Units: the camera's own linear units (c = 1), so an augmentation rendered with these values
 * matches the decoded video by construction. Sun irradiance is E⊥sun (on a surface facing the
 * sun), sky irradiance E⊥sky (on open horizontal ground), as in docs/design.md.
 *
 * References
 * - Bertolini & Madsen 2020, Eq. 6–13 (Eq. 13 re-derived: see irradianceSolution.ts).
 */
import { relativeLuminance } from '../radiometry/luminance.js';
import type { Rgb } from '../radiometry/rgb.js';
import { unoccludedSkyVisibility } from '../geometry/unoccludedSkyVisibility.js';
import { DEG_PER_RAD } from '../math/angles.js';
import { dot, isFiniteVec3, normalize, type Vec3 } from '../math/vec3.js';
import {
  assessPair,
  createPairAssessment,
  DEFAULT_PAIR_THRESHOLDS,
  type PairAssessment,
  type PairInput,
  type PairThresholds,
} from './pairAssessment.js';
import { createFusedRatio, fusePairs } from './pairFusion.js';
import { solveIrradiance, type IrradianceSolution } from './irradianceSolution.js';
import { GROUND_ALBEDO_RANGE, groundAlbedoScale } from './groundAlbedo.js';
import { occluderRadianceProblem, withoutOccluderLight } from './occluderBounce.js';
import type { PatchMeasurement } from './patchMeasurement.js';
import { pairIsUsed, statusHasEstimate, type EstimateStatus } from './status.js';
import { DEFAULT_MEAN_ALBEDO, MEAN_ALBEDO_RANGE, whiteBalanceConstant } from './whiteBalance.js';

export interface EstimateInput {
  /** One or more lit/shadow pairs of the same material each. */
  pairs: readonly PairInput[];
  /** ŝ: unit vector from the surface toward the sun, world frame (y up). Need not be normalised. */
  sunDirectionWorld: Readonly<Vec3>;
  /** Ȳ: mean relative luminance of the whole linear frame (Eq. 10–11). */
  frameMeanLuminance: number;
  /** ρ̄, the scene's mean albedo (Eq. 10), in MEAN_ALBEDO_RANGE [0.02, 1]. Default 0.25. */
  meanAlbedo?: number;
  /**
   * ρ_g for every pair that gives none of its own (PairInput.groundAlbedo), in
   * GROUND_ALBEDO_RANGE [0.02, 1]. With a ground albedo the absolute scale comes from the lit
   * patches (Eq. 6; groundAlbedo.ts), not from Eq. 10, and `meanAlbedo` is not used. Default: none.
   */
  groundAlbedo?: number;
  /** n_wb: normal of the surfaces the camera white-balances on, world frame (Eq. 9). Default up. */
  whiteBalanceNormalWorld?: Readonly<Vec3>;
  /** V_wb: their mean sky visibility (Eq. 9), (0, 1]. Default (1 + cos t)/2 for n_wb's tilt t (1 for up). */
  whiteBalanceSkyVisibility?: number;
  /** Pair rejection thresholds; defaults in DEFAULT_PAIR_THRESHOLDS. */
  thresholds?: Partial<PairThresholds>;
}

export interface DaylightEstimate {
  status: EstimateStatus;
  /** One sentence for people: what was estimated, or why nothing was. */
  reason: string;
  /** True when `sunIrradiance` and `skyIrradiance` hold an estimate (else they are zeros). */
  hasEstimate: boolean;
  /** E⊥sun per channel, camera-linear units, ≥ 0. */
  sunIrradiance: Rgb;
  /** E⊥sky per channel, camera-linear units, ≥ 0. */
  skyIrradiance: Rgb;
  /** The unit sun direction used, world frame. */
  sunDirectionWorld: Vec3;
  /** Fused E⊥sun/E⊥sky per channel (clamped at 0) and its 1-σ uncertainty. */
  sunToSkyRatio: Rgb;
  sunToSkyRatioSigma: Rgb;
  /** k of Eq. 9: from Eq. 10, or from the lit patches of known albedo (see `scaleSource`). */
  whiteBalanceConstant: number;
  /**
   * Where the absolute scale came from: 'mean-albedo' (Eq. 10, k = π·Ȳ/ρ̄) or 'ground-albedo' (the
   * lit patches of the pairs with a ground albedo, Eq. 6).
   */
  scaleSource: ScaleSource;
  /**
   * The ground's radiance in the sun and in shadow, per channel, camera-linear units: the used
   * pairs' lit and shadow patch means, fusion-weighted (Eq. 6 and 7 with c = 1: a patch's decoded
   * value is the radiance of its ground). What lumbra/three's bounce light takes. Zeros when no
   * pair was used.
   */
  groundRadianceLit: Rgb;
  groundRadianceShadow: Rgb;
  /** Per pair: status, reason, β, ratio, weight share. */
  pairs: PairResult[];
  warnings: string[];
}

/** Where an estimate's absolute scale came from (DaylightEstimate.scaleSource). */
export type ScaleSource = 'mean-albedo' | 'ground-albedo';

export interface PairResult extends PairAssessment {
  /** Share of the fused weight, [0, 1]. */
  weight: number;
}

const UP: Readonly<Vec3> = [0, 1, 0];

/**
 * A fresh result to pass as `target` (reuse it frame after frame: nothing is then allocated).
 * @internal Exported from `lumbra` only while the demo app imports it from there.
 */
export function createDaylightEstimate(): DaylightEstimate {
  return {
    status: 'invalid-input',
    reason: '',
    hasEstimate: false,
    sunIrradiance: [0, 0, 0],
    skyIrradiance: [0, 0, 0],
    sunDirectionWorld: [0, 1, 0],
    sunToSkyRatio: [0, 0, 0],
    sunToSkyRatioSigma: [0, 0, 0],
    whiteBalanceConstant: 0,
    scaleSource: 'mean-albedo',
    groundRadianceLit: [0, 0, 0],
    groundRadianceShadow: [0, 0, 0],
    pairs: [],
    warnings: [],
  };
}

function clear(result: DaylightEstimate): DaylightEstimate {
  for (let c = 0; c < 3; c++) {
    result.sunIrradiance[c] =
      result.skyIrradiance[c] =
      result.sunToSkyRatio[c] =
      result.sunToSkyRatioSigma[c] =
      result.groundRadianceLit[c] =
      result.groundRadianceShadow[c] =
        0;
  }
  const sun = result.sunDirectionWorld;
  sun[0] = 0;
  sun[1] = 1;
  sun[2] = 0;
  result.whiteBalanceConstant = 0;
  result.scaleSource = 'mean-albedo';
  result.pairs.length = 0;
  result.warnings.length = 0;
  result.hasEstimate = false;
  return result;
}

function fail(result: DaylightEstimate, status: EstimateStatus, reason: string): DaylightEstimate {
  result.status = status;
  result.reason = reason;
  return result;
}

/** Reason strings of the common outcomes, made once: per-frame code allocates no strings. */
const OK_REASONS: string[] = [];
function okReason(pairCount: number): string {
  while (OK_REASONS.length <= pairCount) {
    const n = OK_REASONS.length;
    OK_REASONS.push(`sun and sky from ${n} pair${n === 1 ? '' : 's'}`);
  }
  return OK_REASONS[pairCount]!;
}
const SUN_COVERED_REASON = "β ≥ V'/V in every channel: the sun is covered (sun irradiance 0)";

// Scratch reused by every call: no allocation per frame.
const scratchWbNormal: Vec3 = [0, 1, 0];
const scratchSun: Vec3 = [0, 1, 0];
const scratchThresholds: PairThresholds = { ...DEFAULT_PAIR_THRESHOLDS };
const scratchFused = createFusedRatio();
const scratchUnit: IrradianceSolution = { sunIrradiance: [0, 0, 0], skyIrradiance: [0, 0, 0] };

function pairResultAt(index: number, spare: PairResult[]): PairResult {
  const existing = spare[index];
  if (existing) return existing;
  const created: PairResult = { ...createPairAssessment(), weight: 0 };
  spare[index] = created;
  return created;
}

/** Pair result objects of each target, kept across calls so they are made once. */
const spares = new WeakMap<DaylightEstimate, PairResult[]>();

/**
 * Estimates sun and sky irradiance. Never throws, never returns NaN, ∞ or a negative irradiance.
 * Pass the previous frame's result as `target` to reuse its arrays (then nothing is allocated on
 * the common paths; the messages of rare rejections are).
 */
export function estimateDaylight(
  input: EstimateInput,
  target: DaylightEstimate = createDaylightEstimate(),
): DaylightEstimate {
  // Read the sun before clearing `target`: the input may be the very array of `target` we fill.
  const sunRaw = input !== null && typeof input === 'object' ? input.sunDirectionWorld : undefined;
  const unitSun =
    Array.isArray(sunRaw) && sunRaw.length === 3 && isFiniteVec3(sunRaw)
      ? normalize(sunRaw, scratchSun)
      : null;
  const result = clear(target);
  if (input === null || typeof input !== 'object') return fail(result, 'invalid-input', 'no input');
  const meanAlbedo = input.meanAlbedo ?? DEFAULT_MEAN_ALBEDO;
  const luminance = input.frameMeanLuminance;
  if (!(meanAlbedo >= MEAN_ALBEDO_RANGE.min && meanAlbedo <= MEAN_ALBEDO_RANGE.max))
    return fail(
      result,
      'invalid-input',
      `the mean albedo ${meanAlbedo} is not in [${MEAN_ALBEDO_RANGE.min}, ${MEAN_ALBEDO_RANGE.max}]`,
    );
  const groundAlbedo = input.groundAlbedo;
  if (
    groundAlbedo !== undefined &&
    !(groundAlbedo >= GROUND_ALBEDO_RANGE.min && groundAlbedo <= GROUND_ALBEDO_RANGE.max)
  )
    return fail(
      result,
      'invalid-input',
      `the ground albedo ${groundAlbedo} is not in [${GROUND_ALBEDO_RANGE.min}, ${GROUND_ALBEDO_RANGE.max}]`,
    );
  if (!Number.isFinite(luminance) || luminance < 0)
    return fail(
      result,
      'invalid-input',
      `the frame's mean luminance ${luminance} is not a finite number ≥ 0`,
    );
  if (!unitSun)
    return fail(
      result,
      'invalid-input',
      'the sun direction has no direction (zero, not finite or not three numbers)',
    );
  const sun = result.sunDirectionWorld;
  sun[0] = unitSun[0];
  sun[1] = unitSun[1];
  sun[2] = unitSun[2];
  const nWbRaw = input.whiteBalanceNormalWorld ?? UP;
  const nWb =
    Array.isArray(nWbRaw) && nWbRaw.length === 3 && isFiniteVec3(nWbRaw)
      ? normalize(nWbRaw, scratchWbNormal)
      : null;
  if (!nWb) return fail(result, 'invalid-input', 'the white-balance normal has no direction');
  // Default: the unoccluded sky of n_wb's tilt, (1 + cos t)/2 (1 for level ground).
  const vWb = input.whiteBalanceSkyVisibility ?? unoccludedSkyVisibility(nWb)!;
  if (!(vWb > 0 && vWb <= 1))
    return fail(result, 'invalid-input', `the white-balance sky visibility ${vWb} is not in (0, 1]`);
  if (!Array.isArray(input.pairs)) return fail(result, 'invalid-input', 'pairs must be an array');
  if (!(luminance > 0))
    return fail(
      result,
      'frame-too-dark',
      'the frame is black (mean luminance 0): nothing to white-balance against',
    );

  const k = whiteBalanceConstant(luminance, meanAlbedo); // Eq. 10
  result.whiteBalanceConstant = k;
  let thresholds: PairThresholds = DEFAULT_PAIR_THRESHOLDS;
  if (input.thresholds)
    thresholds = Object.assign(scratchThresholds, DEFAULT_PAIR_THRESHOLDS, input.thresholds);

  if (!(sun[1] > 0)) {
    // No sun term: Eq. 9 with E⊥sun = 0 gives the sky alone; the pairs have nothing to measure.
    solveIrradiance(ZERO_RATIO, k, vWb, 0, result);
    return finish(
      result,
      'sun-below-horizon',
      `the sun is ${(-Math.asin(Math.max(-1, sun[1])) * DEG_PER_RAD).toFixed(2)}° below the horizon: sky light only`,
    );
  }

  let spare = spares.get(result);
  if (!spare) spares.set(result, (spare = []));
  const count = input.pairs.length;
  // The pairs as Eq. 6–8 see them: the real surfaces' light taken off where a pair gives it.
  const solved = scratchSolvedPairs;
  solved.length = 0;
  for (let i = 0; i < count; i++) {
    const pair = pairResultAt(i, spare);
    const given = input.pairs[i]!;
    const corrected = pairWithoutOccluderLight(given, i, groundAlbedo, result.warnings);
    assessPair(typeof corrected === 'string' ? given : corrected, i, sun, thresholds, pair);
    if (typeof corrected === 'string' && pairIsUsed(pair.status)) {
      pair.status = 'invalid-input';
      pair.reason = corrected;
    } else if (corrected !== given && typeof corrected !== 'string' && TOO_DARK.includes(pair.status))
      pair.reason += OCCLUDER_TOO_BRIGHT;
    solved.push(typeof corrected === 'string' ? given : corrected);
    result.pairs.push(pair);
  }
  const fused = fusePairs(result.pairs, count, scratchFused);
  for (let i = 0; i < count; i++) result.pairs[i]!.weight = fused.weights[i]!;
  for (let i = 0; i < fused.warnings.length; i++) result.warnings.push(fused.warnings[i]!);
  for (let i = 0; i < count; i++) {
    const p = result.pairs[i]!;
    if (p.clippingPenalty < 1 && p.status !== 'clipped')
      result.warnings.push(`pair ${p.id} has clipped pixels; they were left out of its means`);
    if (p.textureRatio > thresholds.maxTextureRatio && pairIsUsed(p.status)) {
      result.warnings.push(
        `pair ${p.id}: one patch is ${p.textureRatio.toPrecision(2)}× as textured as the other: are both taps on the same material?`,
      );
    }
  }
  if (fused.usedPairCount === 0) {
    return finish(
      result,
      'no-valid-pair',
      count === 0
        ? 'no lit/shadow pair was given'
        : `no usable pair (${result.pairs.map((p) => `pair ${p.id}: ${p.reason}`).join('; ')})`,
    );
  }
  for (let i = 0; i < count; i++) {
    const w = result.pairs[i]!.weight;
    if (!(w > 0)) continue;
    const pair = input.pairs[i]!;
    for (let c = 0; c < 3; c++) {
      result.groundRadianceLit[c]! += w * pair.lit.meanLinear[c]!;
      result.groundRadianceShadow[c]! += w * pair.shadow.meanLinear[c]!;
    }
  }
  const ratio = result.sunToSkyRatio;
  for (let c = 0; c < 3; c++) {
    ratio[c] = Math.max(0, fused.ratio[c]!);
    result.sunToSkyRatioSigma[c] = fused.ratioSigma[c]!;
  }
  const nWbS = dot(nWb, sun);
  // Absolute scale from the lit patches of known ground albedo (Eq. 6), where there are any:
  // the solution for k = 1, scaled so that the lit patches' luminance is what was measured.
  solveIrradiance(ratio, 1, vWb, nWbS, scratchUnit); // Eq. 9, 12, 13 with k = 1
  const kGround = groundAlbedoScale(
    result.pairs,
    solved,
    groundAlbedo,
    scratchUnit.sunIrradiance,
    scratchUnit.skyIrradiance,
  );
  if (kGround !== null) {
    result.whiteBalanceConstant = kGround;
    result.scaleSource = 'ground-albedo';
  }
  solveIrradiance(ratio, result.whiteBalanceConstant, vWb, nWbS, result); // Eq. 9, 12, 13
  if (ratio[0] === 0 && ratio[1] === 0 && ratio[2] === 0)
    return finish(result, 'sun-covered', SUN_COVERED_REASON);
  return finish(result, 'ok', okReason(fused.usedPairCount));
}

const ZERO_RATIO: Readonly<Rgb> = [0, 0, 0];

/** Every field of a PairInput, so that a copy misses none (a new field fails to compile here). */
const PAIR_FIELDS = {
  id: true,
  lit: true,
  shadow: true,
  litNormalWorld: true,
  skyVisibilityLit: true,
  skyVisibilityShadow: true,
  groundAlbedo: true,
  occluderRadiance: true,
  confidence: true,
} as const satisfies Record<keyof PairInput, true>;
const PAIR_KEYS = Object.keys(PAIR_FIELDS) as (keyof PairInput)[];
const PATCH_FIELDS = {
  meanLinear: true,
  pixelCount: true,
  standardDeviation: true,
  clippedFraction: true,
  correlatedTextureVariance: true,
} as const satisfies Record<keyof PatchMeasurement, true>;
const PATCH_KEYS = Object.keys(PATCH_FIELDS) as (keyof PatchMeasurement)[];

function copyPatch(from: PatchMeasurement, to: PatchMeasurement, mean: Rgb): PatchMeasurement {
  const target = to as Record<keyof PatchMeasurement, unknown>;
  for (const key of PATCH_KEYS) target[key] = from[key];
  to.meanLinear = mean;
  // The texture's relative error multiplies the whole measured mean (the albedo varies, the light
  // does not): relative to the smaller corrected mean it is (P/P_c)² as large in variance. The
  // pixel noise (standardDeviation) is absolute and stays.
  const tv = from.correlatedTextureVariance;
  if (tv !== undefined) {
    const measured = relativeLuminance(from.meanLinear[0]!, from.meanLinear[1]!, from.meanLinear[2]!);
    const corrected = relativeLuminance(mean[0], mean[1], mean[2]);
    to.correlatedTextureVariance = corrected > 0 ? tv * (measured / corrected) ** 2 : tv;
  }
  return to;
}

interface CorrectedPair {
  pair: PairInput;
  lit: PatchMeasurement;
  shadow: PatchMeasurement;
  litMean: Rgb;
  shadowMean: Rgb;
}
/** Per pair index, the copy a pair with `occluderRadiance` is solved as (made once, reused). */
const scratchCorrected: CorrectedPair[] = [];
const scratchSolvedPairs: PairInput[] = [];
const TOO_DARK: readonly string[] = ['lit-too-dark', 'shadow-too-dark'];
const OCCLUDER_TOO_BRIGHT =
  " once the real surfaces' light (ρ_g·Σ F·L, occluderRadiance) is taken off: is that light overestimated?";

function isRgbLike(v: unknown): boolean {
  return (Array.isArray(v) || ArrayBuffer.isView(v)) && (v as ArrayLike<unknown>).length === 3;
}

/**
 * `given` itself when it has no `occluderRadiance` (or cannot be corrected: no ground albedo, a
 * warning then; patches the assessment rejects anyway); a copy with ρ_g·Σ F·L taken off each
 * patch mean (occluderBounce.ts) when it has; the reason when the option is malformed.
 */
function pairWithoutOccluderLight(
  given: PairInput,
  index: number,
  defaultAlbedo: number | undefined,
  warnings: string[],
): PairInput | string {
  const occluder = given?.occluderRadiance;
  if (occluder === undefined) return given;
  const problem = occluderRadianceProblem(occluder);
  if (problem !== null) return problem;
  if (!isRgbLike(given.lit?.meanLinear) || !isRgbLike(given.shadow?.meanLinear)) return given;
  const albedo = given.groundAlbedo ?? defaultAlbedo;
  if (albedo === undefined || !(albedo >= GROUND_ALBEDO_RANGE.min && albedo <= GROUND_ALBEDO_RANGE.max)) {
    if (albedo === undefined)
      warnings.push(
        `pair ${typeof given.id === 'string' ? given.id : index}: occluderRadiance needs the ground's albedo (groundAlbedo); left out`,
      );
    return given;
  }
  let c = scratchCorrected[index];
  if (c === undefined) {
    const litMean: Rgb = [0, 0, 0];
    const shadowMean: Rgb = [0, 0, 0];
    const lit: PatchMeasurement = { meanLinear: litMean };
    const shadow: PatchMeasurement = { meanLinear: shadowMean };
    c = scratchCorrected[index] = { pair: { lit, shadow }, lit, shadow, litMean, shadowMean };
  }
  const pair = c.pair as Record<keyof PairInput, unknown>;
  for (const key of PAIR_KEYS) pair[key] = given[key];
  withoutOccluderLight(given.lit.meanLinear, albedo, occluder.lit, c.litMean);
  withoutOccluderLight(given.shadow.meanLinear, albedo, occluder.shadow, c.shadowMean);
  c.pair.lit = copyPatch(given.lit, c.lit, c.litMean);
  c.pair.shadow = copyPatch(given.shadow, c.shadow, c.shadowMean);
  return c.pair;
}

function allFinite(v: ArrayLike<number>): boolean {
  for (let i = 0; i < v.length; i++) if (!Number.isFinite(v[i])) return false;
  return true;
}

/** Sets the status and makes sure that nothing non-finite leaves the estimator. */
function finish(result: DaylightEstimate, status: EstimateStatus, reason: string): DaylightEstimate {
  const finite =
    allFinite(result.sunIrradiance) &&
    allFinite(result.skyIrradiance) &&
    allFinite(result.sunToSkyRatio) &&
    allFinite(result.sunToSkyRatioSigma) &&
    allFinite(result.groundRadianceLit) &&
    allFinite(result.groundRadianceShadow) &&
    Number.isFinite(result.whiteBalanceConstant);
  if (!finite) {
    const pairs = result.pairs.slice();
    clear(result);
    // No estimate came of them: no pair carries a share of it (a non-finite weight least of all).
    for (const pair of pairs) pair.weight = 0;
    result.pairs.push(...pairs);
    return fail(result, 'invalid-input', 'the inputs are out of range: the solution is not finite');
  }
  result.status = status;
  result.reason = reason;
  result.hasEstimate = statusHasEstimate(status);
  if (!result.hasEstimate) {
    for (let c = 0; c < 3; c++) result.sunIrradiance[c] = result.skyIrradiance[c] = 0;
  }
  return result;
}
