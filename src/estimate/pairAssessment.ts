/**
 * Whether one lit/shadow pair is a measurement at all, and if so its β, ratio and uncertainty.
 * Each rejection has a status and a sentence; the thresholds are options with documented defaults.
 */
import { relativeLuminance } from '../radiometry/luminance.js';
import type { Rgb } from '../radiometry/rgb.js';
import { SRGB8_TO_LINEAR } from '../radiometry/srgb.js';
import { unoccludedSkyVisibility } from '../geometry/unoccludedSkyVisibility.js';
import { DEG_PER_RAD, RAD_PER_DEG } from '../math/angles.js';
import { dot, isFiniteVec3, normalize, type Vec3 } from '../math/vec3.js';
import { GROUND_ALBEDO_RANGE } from './groundAlbedo.js';
import type { PatchMeasurement } from './patchMeasurement.js';
import type { PairStatus } from './status.js';
import {
  DEFAULT_MATERIAL_MISMATCH,
  DEFAULT_SUN_DIRECTION_SIGMA_DEG,
  pairRatio,
  type RatioInputs,
  type RatioResult,
} from './sunSkyRatio.js';

export interface PairInput {
  /** A name for messages; defaults to the pair's index. */
  id?: string;
  lit: PatchMeasurement;
  shadow: PatchMeasurement;
  /** Normal n of the lit patch, world frame (Eq. 8). Default: up. Need not be unit length. */
  litNormalWorld?: Readonly<Vec3>;
  /** V_s, the lit patch's sky visibility, [0, 1]. Default (1 + cos t)/2 for litNormalWorld's tilt t (1 on level ground). */
  skyVisibilityLit?: number;
  /** V'_s, the shadow patch's sky visibility, (0, 1]. Default 1. */
  skyVisibilityShadow?: number;
  /**
   * ρ_g, the albedo of this pair's ground (both patches' material), in GROUND_ALBEDO_RANGE
   * [0.02, 1] — a GROUND_MATERIALS value, or a reference of known reflectance tapped half lit,
   * half shadowed. Given, the estimate's absolute scale comes from the lit patch (Eq. 6) instead
   * of Eq. 10 (groundAlbedo.ts). Default: EstimateInput.groundAlbedo, else none.
   */
  groundAlbedo?: number;
  /**
   * The probability, in (0, 1], that this pair is what it claims — a sun shadow and lit ground of
   * one material — as an automatic pair's proposal confidence gives it. Its fusion weight is
   * multiplied by it (pairFusion.ts). Default 1: a tapped pair is what the person chose.
   */
  confidence?: number;
}

export interface PairThresholds {
  /** A patch needs at least this many usable pixels. */
  minPixelCount: number;
  /** A patch with a larger clipped fraction is rejected. */
  maxClippedFraction: number;
  /** Linear value below which a channel's mean is no signal: one 8-bit sRGB code value. */
  minSignalLinear: number;
  /** The lit patch's n·s must exceed this (cos 87°): near-grazing sun makes Eq. 8 explode. */
  minIncidenceCos: number;
  /** β_Y above this multiple of V'_s/V_s means the taps were swapped, not a covered sun. */
  swappedBetaFactor: number;
  /** A texture ratio (see PairAssessment) above this gets a warning that the taps differ in material. */
  maxTextureRatio: number;
  materialMismatch: number;
  sunDirectionSigmaDeg: number;
}

export const DEFAULT_PAIR_THRESHOLDS: Readonly<PairThresholds> = Object.freeze({
  minPixelCount: 4,
  maxClippedFraction: 0.25,
  minSignalLinear: SRGB8_TO_LINEAR[1]!,
  minIncidenceCos: Math.cos(87 * RAD_PER_DEG),
  swappedBetaFactor: 1.25,
  maxTextureRatio: 5,
  materialMismatch: DEFAULT_MATERIAL_MISMATCH,
  sunDirectionSigmaDeg: DEFAULT_SUN_DIRECTION_SIGMA_DEG,
});

export interface PairAssessment {
  id: string;
  status: PairStatus;
  reason: string;
  /** n·s of the lit patch. */
  litIncidenceCos: number;
  /** V_s, the lit patch's sky visibility used (given, or its tilt's default). */
  skyVisibilityLit: number;
  /** β, ratio and its σ per channel; zeros when the pair is rejected before they exist. */
  beta: Rgb;
  ratio: Rgb;
  ratioSigma: Rgb;
  /** Weight multiplier for patches with some clipped pixels, in (0, 1]. */
  clippingPenalty: number;
  /** The input's confidence (PairInput.confidence; 1 when none): a weight multiplier in (0, 1]. */
  confidence: number;
  /**
   * Texture ratio: the larger over channels of (σ/μ of one patch) / (σ/μ of the other), ≥ 1. A
   * Lambertian material's relative texture does not depend on its lighting, so two taps of the same
   * material give about 1 (up to ~3 with the shadow's higher relative noise); far more means the
   * taps are probably on different materials. 1 when the spreads are unknown.
   */
  textureRatio: number;
}

const UP: Readonly<Vec3> = [0, 1, 0];

/** The reason of a pair that is a measurement. */
export const PAIR_OK_REASON = 'measured';

function fmt(x: number): string {
  return Number.isFinite(x) ? Number(x.toPrecision(3)).toString() : String(x);
}

function isRgb(v: unknown): v is Rgb {
  return Array.isArray(v) || ArrayBuffer.isView(v) ? (v as ArrayLike<unknown>).length === 3 : false;
}

function allFinite(v: ArrayLike<number>): boolean {
  for (let i = 0; i < v.length; i++) if (!Number.isFinite(v[i])) return false;
  return true;
}

function allAtLeast(v: ArrayLike<number>, min: number): boolean {
  for (let i = 0; i < v.length; i++) if (!(v[i]! >= min)) return false;
  return true;
}

function list(v: ArrayLike<number>): string {
  return Array.from(v, fmt).join(', ');
}

/** Null when the patch is a measurement; else `a`, rejected with the reason. */
function checkPatch(
  a: PairAssessment,
  name: 'lit' | 'shadow',
  m: PatchMeasurement | undefined,
  t: PairThresholds,
): PairAssessment | null {
  if (!m || !isRgb(m.meanLinear) || !allFinite(m.meanLinear))
    return reject(a, 'invalid-input', `the ${name} patch has no finite mean colour`);
  const n = m.pixelCount ?? Number.POSITIVE_INFINITY;
  if (!(n >= t.minPixelCount))
    return reject(
      a,
      'too-few-pixels',
      `the ${name} patch has ${fmt(n)} usable pixels, fewer than ${t.minPixelCount}`,
    );
  const clipped = m.clippedFraction ?? 0;
  if (!(clipped >= 0 && clipped <= 1))
    return reject(
      a,
      'invalid-input',
      `the ${name} patch's clipped fraction ${fmt(clipped)} is not in [0, 1]`,
    );
  if (clipped > t.maxClippedFraction) {
    return reject(
      a,
      'clipped',
      `${fmt(100 * clipped)} % of the ${name} patch is clipped (over ${fmt(100 * t.maxClippedFraction)} %): lower the exposure or tap elsewhere`,
    );
  }
  const sd = m.standardDeviation;
  if (sd !== undefined && (!isRgb(sd) || !allFinite(sd) || !allAtLeast(sd, 0))) {
    return reject(
      a,
      'invalid-input',
      `the ${name} patch's standard deviation is not three finite non-negative numbers`,
    );
  }
  const tv = m.correlatedTextureVariance ?? 0;
  if (!(tv >= 0 && Number.isFinite(tv)))
    return reject(
      a,
      'invalid-input',
      `the ${name} patch's correlated texture variance ${fmt(tv)} is not a finite number ≥ 0`,
    );
  return null;
}

/**
 * The standard error of each channel's mean: the white pixel noise σ/√N, and the texture
 * correlated over the patch (Var ln mean = correlatedTextureVariance, so μ²· that in linear).
 */
function standardError(m: PatchMeasurement, target: Rgb): Rgb {
  const n = m.pixelCount ?? Number.POSITIVE_INFINITY;
  const sd = m.standardDeviation;
  const tv = m.correlatedTextureVariance ?? 0;
  for (let c = 0; c < 3; c++) {
    const white = sd && Number.isFinite(n) ? sd[c]! / Math.sqrt(n) : 0;
    target[c] = tv > 0 ? Math.hypot(white, m.meanLinear[c]! * Math.sqrt(tv)) : white;
  }
  return target;
}

function textureRatio(lit: PatchMeasurement, shadow: PatchMeasurement): number {
  const sdLit = lit.standardDeviation;
  const sdShadow = shadow.standardDeviation;
  if (!sdLit || !sdShadow) return 1;
  let worst = 1;
  for (let c = 0; c < 3; c++) {
    const cvLit = sdLit[c]! / lit.meanLinear[c]!;
    const cvShadow = sdShadow[c]! / shadow.meanLinear[c]!;
    if (!(cvLit > 0 && cvShadow > 0)) continue; // a flat patch (rendered, or saturated texture): no evidence
    worst = Math.max(worst, cvLit / cvShadow, cvShadow / cvLit);
  }
  return Number.isFinite(worst) ? worst : 1;
}

function reject(a: PairAssessment, status: PairStatus, reason: string): PairAssessment {
  a.status = status;
  a.reason = reason;
  return a;
}

/** A fresh assessment to pass as `target` (reuse it frame after frame). */
export function createPairAssessment(): PairAssessment {
  return {
    id: '',
    status: 'ok',
    reason: '',
    litIncidenceCos: 0,
    skyVisibilityLit: 1,
    beta: [0, 0, 0],
    ratio: [0, 0, 0],
    ratioSigma: [0, 0, 0],
    clippingPenalty: 1,
    confidence: 1,
    textureRatio: 1,
  };
}

/** Default pair ids ('0', '1', …), made once: per-frame code allocates no strings. */
const INDEX_IDS: string[] = [];
function indexId(index: number): string {
  while (INDEX_IDS.length <= index) INDEX_IDS.push(String(INDEX_IDS.length));
  return INDEX_IDS[index]!;
}

// Scratch reused by every call (JavaScript runs one call at a time): no allocation per frame.
const scratchNormal: Vec3 = [0, 0, 0];
const scratchInputs: RatioInputs = {
  lit: [0, 0, 0],
  shadow: [0, 0, 0],
  litStandardError: [0, 0, 0],
  shadowStandardError: [0, 0, 0],
  litIncidenceCos: 0,
  skyVisibilityLit: 1,
  skyVisibilityShadow: 1,
};

/**
 * Assesses pair `input` under the sun direction `sunDirectionWorld` (unit, world frame), into
 * `target`. The sun must be above the horizon; the caller handles the case where it is not.
 */
export function assessPair(
  input: PairInput,
  index: number,
  sunDirectionWorld: Readonly<Vec3>,
  thresholds: PairThresholds = DEFAULT_PAIR_THRESHOLDS,
  target: PairAssessment = createPairAssessment(),
): PairAssessment {
  const a = target;
  a.id = typeof input?.id === 'string' ? input.id : indexId(index);
  a.status = 'ok';
  a.reason = PAIR_OK_REASON;
  a.litIncidenceCos = 0;
  a.skyVisibilityLit = 1;
  a.clippingPenalty = 1;
  a.confidence = 1;
  a.textureRatio = 1;
  for (let c = 0; c < 3; c++) a.beta[c] = a.ratio[c] = a.ratioSigma[c] = 0;
  if (checkPatch(a, 'lit', input?.lit, thresholds) ?? checkPatch(a, 'shadow', input?.shadow, thresholds))
    return a;
  const normal = input.litNormalWorld ?? UP;
  const n = isRgb(normal) && isFiniteVec3(normal) ? normalize(normal, scratchNormal) : null;
  if (!n) return reject(a, 'invalid-input', 'the lit patch normal has no direction (zero or not finite)');
  // Default: the unoccluded sky of the lit patch's tilt, (1 + cos t)/2 (1 on level ground).
  const vLit = input.skyVisibilityLit ?? unoccludedSkyVisibility(n)!;
  const vShadow = input.skyVisibilityShadow ?? 1;
  if (!(vLit >= 0 && vLit <= 1))
    return reject(a, 'invalid-input', `the lit patch's sky visibility ${fmt(vLit)} is not in [0, 1]`);
  if (!(vShadow > 0 && vShadow <= 1))
    return reject(a, 'invalid-input', `the shadow patch's sky visibility ${fmt(vShadow)} is not in (0, 1]`);
  a.skyVisibilityLit = vLit;
  const confidence = input.confidence ?? 1;
  if (!(confidence > 0 && confidence <= 1))
    return reject(a, 'invalid-input', `the pair's confidence ${fmt(confidence)} is not in (0, 1]`);
  a.confidence = confidence;
  const albedo = input.groundAlbedo;
  if (albedo !== undefined && !(albedo >= GROUND_ALBEDO_RANGE.min && albedo <= GROUND_ALBEDO_RANGE.max))
    return reject(
      a,
      'invalid-input',
      `the ground albedo ${fmt(albedo)} is not in [${GROUND_ALBEDO_RANGE.min}, ${GROUND_ALBEDO_RANGE.max}]`,
    );
  const ns = dot(n, sunDirectionWorld);
  a.litIncidenceCos = ns;
  if (!(ns > thresholds.minIncidenceCos)) {
    return reject(
      a,
      'faces-away-from-sun',
      `the lit patch's normal is ${fmt(Math.acos(Math.max(-1, Math.min(1, ns))) * DEG_PER_RAD)}° from the sun: it cannot be sunlit`,
    );
  }

  const lit = input.lit.meanLinear;
  const shadow = input.shadow.meanLinear;
  const minSignal = thresholds.minSignalLinear;
  if (!allAtLeast(lit, minSignal))
    return reject(a, 'lit-too-dark', `the lit patch is black in some channel (mean ${list(lit)})`);
  const betaY =
    relativeLuminance(shadow[0], shadow[1], shadow[2]) / relativeLuminance(lit[0], lit[1], lit[2]);
  if (betaY > thresholds.swappedBetaFactor * (vShadow / Math.max(vLit, 1e-12))) {
    return reject(
      a,
      'patches-swapped',
      `the shadow patch is ${fmt(betaY)}× as bright as the lit patch: were the two taps swapped?`,
    );
  }
  if (!allAtLeast(shadow, minSignal)) {
    return reject(
      a,
      'shadow-too-dark',
      `the shadow patch is black in some channel (β ≈ 0; mean ${list(shadow)}): it is under-exposed or not sky-lit`,
    );
  }

  const inputs = scratchInputs;
  inputs.lit = lit;
  inputs.shadow = shadow;
  standardError(input.lit, inputs.litStandardError as Rgb);
  standardError(input.shadow, inputs.shadowStandardError as Rgb);
  inputs.litIncidenceCos = ns;
  inputs.skyVisibilityLit = vLit;
  inputs.skyVisibilityShadow = vShadow;
  inputs.materialMismatch = thresholds.materialMismatch;
  inputs.sunDirectionSigmaDeg = thresholds.sunDirectionSigmaDeg;
  pairRatio(inputs, a as RatioResult);
  if (!allFinite(a.ratio) || !allFinite(a.ratioSigma))
    return reject(a, 'invalid-input', 'the pair gives no finite sun/sky ratio (values out of range)');
  const fLit = input.lit.clippedFraction ?? 0;
  const fShadow = input.shadow.clippedFraction ?? 0;
  // Pixels next to clipped ones are often compressed by the tone curve: trust such patches less.
  a.clippingPenalty = (1 - fLit) ** 2 * (1 - fShadow) ** 2;
  a.textureRatio = textureRatio(input.lit, input.shadow);
  if (a.ratio[0] <= 0 && a.ratio[1] <= 0 && a.ratio[2] <= 0) {
    a.status = 'sun-covered';
    a.reason = `β = ${list(a.beta)} ≥ V'/V = ${fmt(vShadow / Math.max(vLit, 1e-12))}: the sun is covered`;
  }
  return a;
}
