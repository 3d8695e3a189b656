/**
 * E_occ, the irradiance known real surfaces (planes) send to one point of the ground: the sky a
 * surface hides is replaced by its light, π·F_i·L_i from a Lambertian face of radiance L_i that
 * covers the share F_i of the point's hemisphere (Cohen & Wallace 1993, Sec. 2.5; F_i from
 * src/geometry/occluderFormFactors.ts). ShadowCatcher's `occluderIrradiance` takes it at the
 * object's foot, so that the ground around and under the object keeps the walls' light:
 *   E_occ = π·Σ F_i·L_i                                                     (occluderBounce.ts' term)
 * L_i: measured where the caller has the face's pixels (`measuredRadiance`), else modelled under
 * the estimate with an assumed albedo (modelledSurfaceRadiance).
 *
 * Two steps, because they change at different rates: the form factors depend on the point and the
 * planes only (allocating; `OccluderIrradianceAt` recomputes them when either changes), the
 * radiances on the estimate (`occluderIrradiance`: no allocation, per estimate).
 */
import type { OccluderPolygon } from '../geometry/planeSkyVisibility.js';
import { occluderFormFactors, type OccluderFormFactor } from '../geometry/occluderFormFactors.js';
import type { Vec3 } from '../math/vec3.js';
import type { Rgb } from '../radiometry/rgb.js';
import { DEFAULT_SURFACE_ALBEDO, modelledSurfaceRadiance, type SurfaceLight } from './occluderBounce.js';

/** A face's measured radiance (camera-linear), or null where it is not measured (then modelled). */
export type MeasuredFaceRadiance = (
  planeIndex: number,
  seenSideNormalWorld: Readonly<Vec3>,
) => Readonly<Rgb> | null;

const modelled: Rgb = [0, 0, 0];

/**
 * E_occ = π·Σ F_i·L_i over `seen` (occluderFormFactors' `occluders`), per channel, into `target`,
 * in the units of `light`'s irradiances. No allocation (unless `measuredRadiance` allocates).
 */
export function occluderIrradiance(
  seen: readonly Pick<OccluderFormFactor, 'index' | 'formFactor' | 'seenSideNormalWorld'>[],
  light: SurfaceLight,
  albedo: number = DEFAULT_SURFACE_ALBEDO,
  target: Rgb = [0, 0, 0],
  measuredRadiance?: MeasuredFaceRadiance,
): Rgb {
  if (!(albedo >= 0 && albedo <= 1)) throw new RangeError(`surface albedo ${albedo} is not in [0, 1]`);
  target[0] = target[1] = target[2] = 0;
  for (let i = 0; i < seen.length; i++) {
    const o = seen[i]!;
    const l =
      measuredRadiance?.(o.index, o.seenSideNormalWorld) ??
      modelledSurfaceRadiance(light, o.seenSideNormalWorld, albedo, modelled);
    for (let c = 0; c < 3; c++) target[c]! += Math.PI * o.formFactor * l[c]!;
  }
  return target;
}

/** A point moving less than this (metres, summed over the axes) keeps its form factors. */
export const OCCLUDER_POINT_CHANGE_M = 1e-3;

/**
 * E_occ at one ground point among a set of planes, with the form factors cached: they are
 * recomputed (allocating) on the first `irradiance` after the point moved by more than
 * OCCLUDER_POINT_CHANGE_M, its normal changed or the polygons array was replaced; `irradiance`
 * itself allocates nothing otherwise.
 */
export class OccluderIrradianceAt {
  private readonly point: Vec3 = [Number.NaN, Number.NaN, Number.NaN];
  private readonly normal: Vec3 = [0, 1, 0];
  private polygons: readonly OccluderPolygon[] = [];
  private seen: readonly OccluderFormFactor[] = [];
  private hidden = 0;
  private stale = true;

  /** The point (world, metres) and the ground's normal there (world; need not be unit). */
  setPoint(pointWorld: Readonly<Vec3>, normalWorld: Readonly<Vec3> = [0, 1, 0]): void {
    const p = this.point;
    const n = this.normal;
    const moved =
      !(
        Math.abs(pointWorld[0] - p[0]) + Math.abs(pointWorld[1] - p[1]) + Math.abs(pointWorld[2] - p[2]) <=
        OCCLUDER_POINT_CHANGE_M
      ) ||
      normalWorld[0] !== n[0] ||
      normalWorld[1] !== n[1] ||
      normalWorld[2] !== n[2];
    if (!moved) return;
    for (let c = 0; c < 3; c++) {
      p[c] = pointWorld[c]!;
      n[c] = normalWorld[c]!;
    }
    this.stale = true;
  }

  /** The planes (a new array when they change: the same array keeps the cached form factors). */
  setPolygons(polygons: readonly OccluderPolygon[]): void {
    if (polygons === this.polygons) return;
    this.polygons = polygons;
    this.stale = true;
  }

  /** F_i and the seen side of each plane that hides some of the point's sky (none before setPoint). */
  get formFactors(): readonly OccluderFormFactor[] {
    if (this.stale) this.refresh();
    return this.seen;
  }

  /**
   * Σ F_i: the share of the point's hemisphere the planes hide (their union's), so 1 − it is the
   * point's sky visibility V*_s among them (skyVisibilityFromPlanes' value on level ground).
   */
  get blocked(): number {
    if (this.stale) this.refresh();
    return this.hidden;
  }

  private refresh(): void {
    this.stale = false;
    const found =
      this.polygons.length > 0 && Number.isFinite(this.point[0])
        ? occluderFormFactors(this.point, this.normal, this.polygons)
        : null;
    this.seen = found?.status === 'ok' ? found.occluders : [];
    this.hidden = found?.status === 'ok' ? found.blocked : 0;
  }

  /** E_occ at the point under `light` (faces modelled with `albedo`), into `target`. */
  irradiance(light: SurfaceLight, albedo: number = DEFAULT_SURFACE_ALBEDO, target: Rgb = [0, 0, 0]): Rgb {
    return occluderIrradiance(this.formFactors, light, albedo, target);
  }
}
