/**
 * A surface point's sky visibility V_s (Bertolini & Madsen 2020, Eq. 5–7) when planar polygons
 * (walls, canopies, table tops: what WebXR plane detection reports, or a recording's `planes`)
 * stand around it: V = V₀ − F_blocked, with V₀ = (1 + cos t)/2 the sky that only the ground
 * hides (unoccludedSkyVisibility.ts) and F_blocked the form factor of the polygons, in closed form.
 *
 * What blocks what:
 * - each polygon is clipped to the point's hemisphere (the plane through x with normal n) and to
 *   the sky above x's horizon (the level plane through x): the ground already hides every
 *   direction below the horizon (that is V₀), so a wall's part below it must not count twice;
 * - overlapping polygons (a box's front and back faces, a canopy over a wall) must not count twice
 *   either. Their union is exact (cubeFaceUnion.ts: per face of a cube around x, the gnomonic
 *   projections' 2-D union), direction sampling only where the boolean operation fails;
 * - a plane nearly parallel to the point's surface and within 10 cm of it is that surface (the
 *   floor plane detection reports under a patch, a little off): it hides nothing;
 * - bad polygons (fewer than 3 points, non-finite or collinear points, far from planar) are left
 *   out and named in `skipped`, never a NaN.
 *
 * Frame: world, y up, metres (docs/design.md). Polygons: vertices in order around a planar outline,
 * convex or not, either winding.
 *
 * References
 * - Bertolini & Madsen 2020, Sec. 3.1 (V_s), Sec. 5 (sky visibility named as future work).
 * - polygonFormFactor.ts (Lambert's edge sum, clipping), cubeFaceUnion.ts (overlaps).
 */
import { normalize, type Vec3 } from '../math/vec3.js';
import { unionFormFactor } from './cubeFaceUnion.js';
import { clipPolygonToHalfSpace, signedPolygonFormFactor } from './polygonFormFactor.js';
import { unoccludedSkyVisibility } from './unoccludedSkyVisibility.js';

/** A planar occluder: its outline in order, world coordinates, metres. */
export interface OccluderPolygon {
  /** A name for messages (a WebXR plane, a recording's plane id). */
  id?: string;
  pointsWorld: readonly Readonly<Vec3>[];
}

/** Why a polygon was left out. */
export type OccluderSkipReason = 'too-few-points' | 'not-finite' | 'no-area' | 'not-planar';

export type PlaneSkyVisibilityStatus = 'ok' | 'invalid-point' | 'invalid-normal';

export interface PlaneSkyVisibility {
  status: PlaneSkyVisibilityStatus;
  /** One sentence for people. */
  reason: string;
  /** V = V₀ − blocked, in [0, 1]; with a status other than ok, V₀ of the normal or 1. */
  skyVisibility: number;
  /** V₀ = (1 + cos t)/2: the sky the ground leaves. */
  unoccluded: number;
  /** The cosine-weighted fraction of the hemisphere the polygons' union hides above the horizon. */
  blocked: number;
  /** How many polygons hide some of this point's sky. */
  occludingCount: number;
  /** How many were taken as the surface the point lies on (isSupportingSurface) and left out. */
  supportingCount: number;
  skipped: { index: number; id?: string; reason: OccluderSkipReason }[];
}

/** Largest distance of a vertex from the polygon's best plane, as a fraction of its size. */
export const MAX_NON_PLANARITY = 0.01;

const UP: Vec3 = [0, 1, 0];

const dot3 = (a: Readonly<Vec3>, b: Readonly<Vec3>): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** Newell's normal (twice the vector area) of a polygon, unit, or null when it has no area. */
export function newellNormal(points: readonly Readonly<Vec3>[]): Vec3 | null {
  let x = 0;
  let y = 0;
  let z = 0;
  for (let i = 0; i < points.length; i++) {
    const a = points[i]!;
    const b = points[(i + 1) % points.length]!;
    x += (a[1] - b[1]) * (a[2] + b[2]);
    y += (a[2] - b[2]) * (a[0] + b[0]);
    z += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return normalize([x, y, z]);
}

/** Why a polygon cannot be an occluder, or null when it can. */
export function occluderPolygonProblem(points: readonly Readonly<Vec3>[]): OccluderSkipReason | null {
  if (!Array.isArray(points) || points.length < 3) return 'too-few-points';
  for (const p of points)
    if (!Array.isArray(p) || p.length !== 3 || !p.every((c) => Number.isFinite(c))) return 'not-finite';
  const n = newellNormal(points);
  if (n === null) return 'no-area';
  const c = points[0]!;
  let size = 0;
  let off = 0;
  for (const p of points) {
    const d: Vec3 = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
    size = Math.max(size, Math.hypot(...d));
    off = Math.max(off, Math.abs(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]));
  }
  if (!(size > 0)) return 'no-area';
  // A vector area far below the size² is a sliver (collinear points): no area to speak of.
  return off > MAX_NON_PLANARITY * size ? 'not-planar' : null;
}

/**
 * Whether a clipped polygon rises out of the point's own plane and horizon at all: one lying in
 * them (the ground under a level patch) hides no direction, though its edge sum would say ±1.
 */
export function risesAbove(polygon: readonly Vec3[], x: Readonly<Vec3>, n: Readonly<Vec3>): boolean {
  let aboveTangent = 0;
  let aboveHorizon = 0;
  let size = 0;
  for (const p of polygon) {
    const r: Vec3 = [p[0] - x[0], p[1] - x[1], p[2] - x[2]];
    size = Math.max(size, Math.hypot(...r));
    aboveTangent = Math.max(aboveTangent, dot3(r, n));
    aboveHorizon = Math.max(aboveHorizon, r[1]);
  }
  return aboveTangent > 1e-9 * size && aboveHorizon > 1e-9 * size;
}

/** A plane this close to parallel with the patch (degrees) … */
export const SUPPORT_MAX_TILT_DEG = 10;
/** … and this close to the patch's own plane (metres) is the surface the patch lies on. */
export const SUPPORT_MAX_DISTANCE_M = 0.1;

/**
 * Whether a polygon is the surface the point lies on: nearly parallel to it and within
 * SUPPORT_MAX_DISTANCE_M of its plane. Plane detection reports the floor a patch lies on a
 * centimetre or two off the hit test's point; taken as an occluder just above the point it would
 * hide nearly the whole sky.
 */
export function isSupportingSurface(
  points: readonly Readonly<Vec3>[],
  x: Readonly<Vec3>,
  n: Readonly<Vec3>,
): boolean {
  const normal = newellNormal(points);
  if (normal === null) return false;
  if (Math.abs(dot3(normal, n)) < Math.cos((SUPPORT_MAX_TILT_DEG * Math.PI) / 180)) return false;
  const p = points[0]!;
  return (
    Math.abs(normal[0] * (p[0] - x[0]) + normal[1] * (p[1] - x[1]) + normal[2] * (p[2] - x[2])) <
    SUPPORT_MAX_DISTANCE_M
  );
}

/**
 * V_s of a point on a surface with the given outward normal (need not be unit), among planar
 * occluders. Allocates: call when the planes or the patches change, not per frame.
 */
export function skyVisibilityFromPlanes(
  pointWorld: Readonly<Vec3>,
  normalWorld: Readonly<Vec3>,
  polygons: readonly OccluderPolygon[],
): PlaneSkyVisibility {
  const result: PlaneSkyVisibility = {
    status: 'ok',
    reason: '',
    skyVisibility: 1,
    unoccluded: 1,
    blocked: 0,
    occludingCount: 0,
    supportingCount: 0,
    skipped: [],
  };
  const n = Array.isArray(normalWorld) && normalWorld.length === 3 ? normalize(normalWorld) : null;
  if (n === null) {
    result.status = 'invalid-normal';
    result.reason = 'the surface normal has no direction (zero, not finite or not three numbers)';
    return result;
  }
  const unoccluded = unoccludedSkyVisibility(n)!;
  result.unoccluded = unoccluded;
  result.skyVisibility = unoccluded;
  if (!Array.isArray(pointWorld) || pointWorld.length !== 3 || !pointWorld.every(Number.isFinite)) {
    result.status = 'invalid-point';
    result.reason = 'the surface point is not three finite numbers';
    return result;
  }
  const x = pointWorld;
  const inSky: Vec3[][] = [];
  polygons.forEach((polygon, index) => {
    const why = occluderPolygonProblem(polygon?.pointsWorld);
    if (why !== null) {
      result.skipped.push({ index, ...(polygon?.id !== undefined && { id: polygon.id }), reason: why });
      return;
    }
    if (isSupportingSurface(polygon.pointsWorld, x, n)) {
      result.supportingCount++;
      return;
    }
    // The point's hemisphere, then the sky above its horizon (below it the ground hides the sky).
    let clipped = clipPolygonToHalfSpace(polygon.pointsWorld, x, n);
    if (clipped.length >= 3) clipped = clipPolygonToHalfSpace(clipped, x, UP);
    if (clipped.length >= 3 && newellNormal(clipped) !== null && risesAbove(clipped, x, n))
      inSky.push(clipped);
  });
  let blocked = 0;
  if (inSky.length === 1) {
    blocked = Math.abs(signedPolygonFormFactor(x, n, inSky[0]!));
  } else if (inSky.length > 1) {
    const union = unionFormFactor(inSky, x, n);
    blocked = union.blocked;
    if (union.sampledFaces > 0)
      result.reason = `the union was sampled by direction on ${union.sampledFaces} cube face${union.sampledFaces === 1 ? '' : 's'}; `;
  }
  result.occludingCount = inSky.length;
  // Rounding can leave a hair outside [0, V₀]; the physics cannot.
  result.blocked = Math.min(unoccluded, Math.max(0, blocked));
  result.skyVisibility = Math.max(0, unoccluded - result.blocked);
  result.reason +=
    inSky.length === 0
      ? `no polygon hides this point's sky: V = ${fmt(unoccluded)}, the unoccluded sky of its tilt`
      : `${inSky.length} polygon${inSky.length === 1 ? '' : 's'} hide ${fmt(result.blocked)} of the sky: V = ${fmt(unoccluded)} − ${fmt(result.blocked)} = ${fmt(result.skyVisibility)}`;
  if (result.skipped.length > 0)
    result.reason += `; ${result.skipped.length} polygon${result.skipped.length === 1 ? '' : 's'} left out (${result.skipped.map((s) => s.reason).join(', ')})`;
  return result;
}

function fmt(v: number): string {
  return v.toFixed(4);
}
