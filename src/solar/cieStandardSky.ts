/**
 * The CIE standard general sky (CIE S 011/E:2003 = ISO 15469:2004): the sky's relative luminance
 * in any direction for a sun at zenith angle Z_s,
 *
 *   L(Z, χ) / L_z = f(χ)·φ(Z) / (f(Z_s)·φ(0)),
 *   φ(Z) = 1 + a·exp(b / cos Z)                            (gradation; φ(π/2) = 1)
 *   f(χ) = 1 + c·(exp(d·χ) − exp(d·π/2)) + e·cos² χ        (scattering indicatrix)
 *
 * Z: the sky element's zenith angle; χ: its angular distance from the sun. Only the clear types
 * are offered (the estimator's model is a clear day: a sun that casts shadows):
 *   type 12, "CIE standard clear sky, low luminance turbidity": a −1, b −0.32, c 10, d −3, e 0.45;
 *   type 13, "CIE standard clear sky, polluted atmosphere":      a −1, b −0.32, c 16, d −3, e 0.30.
 * (CIE S 011/E:2003, Table 1.)
 *
 * Frames: world, y up; directions unit, toward the sky element or the sun.
 *
 * References
 * - CIE S 011/E:2003 / ISO 15469:2004, Spatial distribution of daylight — CIE standard general sky.
 * - Darula, S. & Kittler, R. (2002). CIE general sky standard defining luminance distributions.
 *   Proc. eSim 2002.
 */

export type CieClearSkyType = 12 | 13;

interface SkyParameters {
  a: number;
  b: number;
  c: number;
  d: number;
  e: number;
}

/** CIE S 011/E:2003, Table 1 (the two clear-sky rows). */
export const CIE_CLEAR_SKY_PARAMETERS: Readonly<Record<CieClearSkyType, Readonly<SkyParameters>>> =
  Object.freeze({
    12: Object.freeze({ a: -1, b: -0.32, c: 10, d: -3, e: 0.45 }),
    13: Object.freeze({ a: -1, b: -0.32, c: 16, d: -3, e: 0.3 }),
  });

/** φ(Z): the gradation; cos Z ≤ 0 (at or below the horizon) gives φ(π/2) = 1. */
function gradation(cosZ: number, p: SkyParameters): number {
  return cosZ > 0 ? 1 + p.a * Math.exp(p.b / cosZ) : 1;
}

/** f(χ): the scattering indicatrix. */
function indicatrix(chiRad: number, p: SkyParameters): number {
  const cosChi = Math.cos(chiRad);
  return 1 + p.c * (Math.exp(p.d * chiRad) - Math.exp((p.d * Math.PI) / 2)) + p.e * cosChi * cosChi;
}

/**
 * L/L_z of the sky element in direction `elementWorld` (unit, y up) for the sun in direction
 * `sunWorld` (unit): the CIE formula above. The sun is clamped to the horizon (Z_s ≤ 90°).
 */
export function cieRelativeLuminance(
  type: CieClearSkyType,
  elementWorld: readonly [number, number, number] | Float32Array,
  sunWorld: readonly [number, number, number] | Float32Array,
): number {
  const p = CIE_CLEAR_SKY_PARAMETERS[type];
  if (!p) throw new RangeError(`CIE sky type ${String(type)} is not 12 or 13 (the clear skies)`);
  const cosChi =
    elementWorld[0]! * sunWorld[0]! + elementWorld[1]! * sunWorld[1]! + elementWorld[2]! * sunWorld[2]!;
  const chi = Math.acos(Math.min(1, Math.max(-1, cosChi)));
  const zenithSun = Math.acos(Math.min(1, Math.max(0, sunWorld[1]!)));
  return (indicatrix(chi, p) * gradation(elementWorld[1]!, p)) / (indicatrix(zenithSun, p) * gradation(1, p));
}

/** Reused by cieSkyLightWeights, so that it allocates nothing. */
const SCRATCH_ELEMENT = new Float32Array(3);

/**
 * Per-light weights w_i for N sky lights (directions x y z per light, unit, y up) so that light
 * i carries E⊥sky·w_i/W (Eq. 14 with the CIE sky's relative radiance) and the level ground still
 * receives E⊥sky exactly: w_i ∝ L(l_i)/L_z, normalised to Σ w_i (n_up·l_i) = Σ (n_up·l_i).
 * Writes into `target` (length ≥ N) and returns it; no allocation.
 */
export function cieSkyLightWeights(
  type: CieClearSkyType,
  directionsWorld: Float32Array,
  count: number,
  sunWorld: readonly [number, number, number] | Float32Array,
  target: Float32Array,
): Float32Array {
  if (target.length < count) throw new RangeError(`target holds ${target.length} weights, needs ${count}`);
  let weighted = 0;
  let plain = 0;
  const element = SCRATCH_ELEMENT;
  for (let i = 0; i < count; i++) {
    element[0] = directionsWorld[3 * i]!;
    element[1] = directionsWorld[3 * i + 1]!;
    element[2] = directionsWorld[3 * i + 2]!;
    const w = cieRelativeLuminance(type, element, sunWorld);
    target[i] = w;
    const up = Math.max(0, element[1]);
    weighted += w * up;
    plain += up;
  }
  const scale = weighted > 0 ? plain / weighted : 1;
  for (let i = 0; i < count; i++) target[i] = target[i]! * scale;
  return target;
}
