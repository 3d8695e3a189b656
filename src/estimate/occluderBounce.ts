/**
 * Light reflected onto the ground by known real surfaces (walls, canopies: planes, as AR plane
 * detection reports them and recordings of version 3 carry them). Eq. 6 and 7 give a patch only
 * the sun and the sky; beside a sunlit wall the ground also receives the wall's light, and the
 * estimate then reads it as sun (E⊥sun 1.2–1.5× too high beside the walls of bench/augment).
 *
 * The sky a real surface hides is replaced by that surface's radiance. A patch whose hemisphere
 * surface i covers with the share F_i (projected solid angle / π, src/geometry/occluderFormFactors.ts)
 * and whose radiance toward the patch is L_i (camera-linear units, the units the frame's pixels
 * are in) receives the irradiance π·Σ F_i·L_i, and a Lambertian ground of albedo ρ_g reflects
 *   P = ρ_g/π·((n·ŝ)·E⊥sun + V_s·E⊥sky) + ρ_g·Σ F_i·L_i                   (Eq. 6 + this term)
 *   P' = ρ_g/π·V'_s·E⊥sky + ρ_g·Σ F'_i·L'_i                               (Eq. 7 + this term)
 * so P − ρ_g·Σ F_i·L_i is what Eq. 6 describes, and the estimator solves with that (the patch
 * means as measured stay the ground's radiance for the bounce light: `groundRadianceLit`). The
 * term needs ρ_g (a known ground albedo, groundAlbedo.ts): the patch radiance is ρ_g·(…) while the
 * surface's radiance is measured or modelled in absolute camera units.
 *
 * L_i: measured from the surface's own pixels where the frame shows the side the patch sees (its
 * robust mean, like a patch), else modelled (`modelledSurfaceRadiance`) from the estimate and an
 * assumed albedo: a Lambertian surface lit by the sun where it faces it, by the sky over
 * (1 + n_y)/2 of its hemisphere and by the ground over (1 − n_y)/2.
 *
 * What is approximated: every surface is Lambertian and uniformly bright over the part a patch
 * sees (one radiance per face, not per point); a modelled face's sun is not shadowed by other
 * surfaces and its sky is not hidden by them; the ground a modelled face sees has the lit patch's
 * radiance for a sunlit face and the mean of the lit and the shadow patch's for a shaded one (the
 * ground next to a shaded face is partly in its shadow); light bounced more than once between the
 * surfaces and the ground is in only through measured radiances.
 *
 * References
 * - Bertolini & Madsen 2020, Eq. 6, 7 (the patch model this term extends).
 * - Cohen & Wallace, Radiosity and Realistic Image Synthesis (1993), Sec. 2.5: the irradiance
 *   from a Lambertian emitter is π·L·F (the point-to-surface form factor).
 */
import type { Rgb } from '../radiometry/rgb.js';
import type { Vec3 } from '../math/vec3.js';

/**
 * Σ F_i·L_i for one pair's two patches: the real surfaces' light reaching each, per channel, in
 * camera-linear radiance units (the ground reflects ρ_g times this). PairInput.occluderRadiance.
 */
export interface OccluderRadiance {
  /** Σ F_i·L_i over the surfaces the lit patch sees. */
  lit: Readonly<Rgb>;
  /** Σ F'_i·L'_i over the surfaces the shadow patch sees. */
  shadow: Readonly<Rgb>;
}

/** One real surface as a patch sees it: its share of the patch's hemisphere and its radiance. */
export interface SeenSurface {
  /** F_i: the cosine-weighted share of the patch's hemisphere it covers, [0, 1]. */
  formFactor: number;
  /** L_i toward the patch, camera-linear units, per channel. */
  radianceLinear: Readonly<Rgb>;
}

/** The light the modelled surfaces are lit by: an estimate's fields (DaylightEstimate). */
export interface SurfaceLight {
  sunIrradiance: Readonly<Rgb>;
  skyIrradiance: Readonly<Rgb>;
  sunDirectionWorld: Readonly<Vec3>;
  groundRadianceLit: Readonly<Rgb>;
  groundRadianceShadow: Readonly<Rgb>;
}

/**
 * The albedo assumed for a surface whose albedo is not known and whose pixels are not in view:
 * concrete's literature value (GROUND_MATERIALS.concrete, 0.35).
 */
export const DEFAULT_SURFACE_ALBEDO = 0.35;

/** Σ F_i·L_i of the surfaces one patch sees, per channel, into `target`. */
export function seenSurfaceRadiance(surfaces: readonly SeenSurface[], target: Rgb = [0, 0, 0]): Rgb {
  target[0] = target[1] = target[2] = 0;
  for (const s of surfaces) for (let c = 0; c < 3; c++) target[c]! += s.formFactor * s.radianceLinear[c]!;
  return target;
}

/**
 * A Lambertian surface's radiance (camera-linear units) under `light`, for the side with the unit
 * normal `seenSideNormalWorld`:
 *   L = ρ/π·(max(0, n·ŝ)·E⊥sun + (1 + n_y)/2·E⊥sky) + ρ·(1 − n_y)/2·L_ground
 * (Eq. 6 for a tilted surface, with the ground it sees as a second, uniform source).
 */
export function modelledSurfaceRadiance(
  light: SurfaceLight,
  seenSideNormalWorld: Readonly<Vec3>,
  albedo: number,
  target: Rgb = [0, 0, 0],
): Rgb {
  const n = seenSideNormalWorld;
  const s = light.sunDirectionWorld;
  const ns = n[0] * s[0] + n[1] * s[1] + n[2] * s[2];
  const skyShare = 0.5 * (1 + n[1]);
  const groundShare = 0.5 * (1 - n[1]);
  for (let c = 0; c < 3; c++) {
    const ground =
      ns > 0
        ? light.groundRadianceLit[c]!
        : 0.5 * (light.groundRadianceLit[c]! + light.groundRadianceShadow[c]!);
    target[c] =
      (albedo / Math.PI) * (Math.max(0, ns) * light.sunIrradiance[c]! + skyShare * light.skyIrradiance[c]!) +
      albedo * groundShare * ground;
  }
  return target;
}

/** Why an OccluderRadiance is not one, or null when it is. */
export function occluderRadianceProblem(value: unknown): string | null {
  if (value === null || typeof value !== 'object') return 'occluderRadiance is not an object';
  const v = value as { lit?: unknown; shadow?: unknown };
  for (const side of ['lit', 'shadow'] as const) {
    const rgb = v[side];
    const ok =
      (Array.isArray(rgb) || ArrayBuffer.isView(rgb)) &&
      (rgb as ArrayLike<unknown>).length === 3 &&
      Array.from(rgb as ArrayLike<unknown>).every(
        (x) => typeof x === 'number' && Number.isFinite(x) && x >= 0,
      );
    if (!ok) return `occluderRadiance.${side} is not three finite numbers ≥ 0`;
  }
  return null;
}

/**
 * The patch mean Eq. 6/7 describe: the measured one less ρ_g·Σ F_i·L_i, per channel, into
 * `target` (may go to 0 or below when the surfaces' light is overestimated: the pair's checks then
 * reject the patch as too dark).
 */
export function withoutOccluderLight(
  measuredLinear: Readonly<Rgb>,
  groundAlbedo: number,
  occluderRadiance: Readonly<Rgb>,
  target: Rgb,
): Rgb {
  for (let c = 0; c < 3; c++) target[c] = measuredLinear[c]! - groundAlbedo * occluderRadiance[c]!;
  return target;
}
