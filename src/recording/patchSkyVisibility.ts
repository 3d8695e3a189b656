/**
 * A recording patch's sky visibility V_s (Eq. 6, 7) and where it came from:
 * - `recording`: the patch's own `sky_visibility` (a measurement, or a generator's ray tracing);
 * - `planes`: computed from the manifest's planes (version 3) in closed form
 *   (src/geometry/planeSkyVisibility.ts), averaged over the patch;
 * - `tilt`: the unoccluded sky of the patch's tilt, (1 + cos t)/2 (1 on level ground).
 * The first that exists wins, from the source asked for on down (`recording` by default: a given
 * value is never second-guessed).
 *
 * Averaging over the patch: V varies across a patch near a wall, and its pixels average it. A
 * disc takes the 7-point rule of Radon (centre 1/4, six points at r·√(2/3), 1/8 each), exact for
 * polynomials of degree 5 on the disc; a quad the 2 × 2 Gauss points of its bilinear map.
 *
 * References
 * - Radon, "Zur mechanischen Kubatur", Monatsh. Math. 52, 1948; Stroud, "Approximate Calculation
 *   of Multiple Integrals", 1971, formula S2:5-1 (the disc rule).
 */
import { skyVisibilityFromPlanes, type OccluderPolygon } from '../geometry/planeSkyVisibility.js';
import { unoccludedSkyVisibility } from '../geometry/unoccludedSkyVisibility.js';
import { normalize, type Vec3 } from '../math/vec3.js';
import type { PatchShape, RecordingPlane } from './manifest.js';

export type SkyVisibilitySource = 'recording' | 'planes' | 'tilt';

export interface PatchSkyVisibility {
  /** V_s in [0, 1]. */
  skyVisibility: number;
  source: SkyVisibilitySource;
  /** For `planes`: how many planes hide some of its sky, and which were left out. */
  occludingPlanes?: number;
  skippedPlanes?: string[];
}

/** Points and weights that average a quantity over a patch shape. */
export function shapeQuadrature(
  shape: PatchShape,
  normalWorld: Readonly<Vec3>,
): { point: Vec3; weight: number }[] {
  if (shape.type === 'disc') {
    const n = normalize(normalWorld) ?? [0, 1, 0];
    // Two axes in the disc's plane.
    const helper: Vec3 = Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1];
    const a = normalize([
      n[1] * helper[2] - n[2] * helper[1],
      n[2] * helper[0] - n[0] * helper[2],
      n[0] * helper[1] - n[1] * helper[0],
    ])!;
    const b: Vec3 = [n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]];
    const c = shape.center;
    const r = shape.radius_m * Math.sqrt(2 / 3);
    const out = [{ point: [c[0], c[1], c[2]] as Vec3, weight: 1 / 4 }];
    for (let k = 0; k < 6; k++) {
      const phi = (k * Math.PI) / 3;
      const u = r * Math.cos(phi);
      const v = r * Math.sin(phi);
      out.push({
        point: [c[0] + u * a[0] + v * b[0], c[1] + u * a[1] + v * b[1], c[2] + u * a[2] + v * b[2]],
        weight: 1 / 8,
      });
    }
    return out;
  }
  const [p0, p1, p2, p3] = shape.corners;
  const g = 1 / Math.sqrt(3);
  const out: { point: Vec3; weight: number }[] = [];
  for (const s of [-g, g]) {
    for (const t of [-g, g]) {
      const w = [(1 - s) * (1 - t), (1 + s) * (1 - t), (1 + s) * (1 + t), (1 - s) * (1 + t)].map(
        (x) => x / 4,
      );
      const point: Vec3 = [0, 1, 2].map(
        (i) => w[0]! * p0[i]! + w[1]! * p1[i]! + w[2]! * p2[i]! + w[3]! * p3[i]!,
      ) as Vec3;
      out.push({ point, weight: 1 / 4 });
    }
  }
  return out;
}

/** The form factor average of one shape among planes: computed once per (shape, planes) pair. */
const planesCache = new WeakMap<
  PatchShape,
  { planes: readonly RecordingPlane[]; value: PatchSkyVisibility }
>();

/**
 * V_s of a world patch from planes, averaged over its shape (allocates; cached per shape object
 * and planes array, so a recording's frames compute it once).
 */
export function patchSkyVisibilityFromPlanes(
  shape: PatchShape,
  normalWorld: Readonly<Vec3>,
  planes: readonly RecordingPlane[],
): PatchSkyVisibility {
  const cached = planesCache.get(shape);
  if (cached !== undefined && cached.planes === planes) return cached.value;
  const polygons: OccluderPolygon[] = planes.map((p) => ({ id: p.id, pointsWorld: p.polygon }));
  let v = 0;
  let occluding = 0;
  const skipped = new Set<string>();
  for (const { point, weight } of shapeQuadrature(shape, normalWorld)) {
    const r = skyVisibilityFromPlanes(point, normalWorld, polygons);
    v += weight * r.skyVisibility;
    occluding = Math.max(occluding, r.occludingCount);
    for (const s of r.skipped) skipped.add(`${s.id ?? s.index}: ${s.reason}`);
  }
  const value: PatchSkyVisibility = {
    skyVisibility: Math.min(1, Math.max(0, v)),
    source: 'planes',
    occludingPlanes: occluding,
    skippedPlanes: [...skipped],
  };
  planesCache.set(shape, { planes, value });
  return value;
}

/**
 * A patch's V_s and its source. `from` is the most trusted source to consider: `recording` (the
 * default) takes a given `sky_visibility` first; `planes` ignores it; `tilt` ignores both.
 * Image patches (no world shape) have no planes answer.
 */
export function patchSkyVisibility(
  patch: { sky_visibility?: number; shape?: PatchShape },
  normalWorld: Readonly<Vec3>,
  planes: readonly RecordingPlane[] | undefined,
  from: SkyVisibilitySource = 'recording',
): PatchSkyVisibility {
  if (from === 'recording' && patch.sky_visibility !== undefined)
    return { skyVisibility: patch.sky_visibility, source: 'recording' };
  if (from !== 'tilt' && planes !== undefined && planes.length > 0 && patch.shape !== undefined)
    return patchSkyVisibilityFromPlanes(patch.shape, normalWorld, planes);
  return { skyVisibility: unoccludedSkyVisibility(normalWorld) ?? 1, source: 'tilt' };
}
