/**
 * How much of a surface point's sky each planar occluder hides, one by one: F_i, the
 * cosine-weighted share of the point's hemisphere (projected solid angle / π) that the part of
 * polygon i visible from the point covers above its horizon, and the side of the polygon the point
 * sees. The sky a real surface hides is replaced by that surface's light: the point receives
 * π·F_i·L_i from a surface of radiance L_i (src/estimate/occluderBounce.ts).
 *
 * Σ F_i is exactly the `blocked` of skyVisibilityFromPlanes (planeSkyVisibility.ts): the same
 * clipping (the point's hemisphere, then the sky above its horizon), the same supporting-surface
 * and bad-polygon rules. What is added is the split among polygons that overlap as seen from the
 * point (a box's near and far faces, a canopy over a wall): the nearer one is what the point sees.
 * - No overlap (Σ of the polygons' own form factors equals their union's): each F_i is its own
 *   closed-form form factor (Lambert's edge sum), exact — a lone wall, or a box seen face-on.
 * - Overlap: the union's form factor (exact, cubeFaceUnion.ts) is split in proportion to how many
 *   of a fixed set of cosine-weighted directions (a stratified k × k grid through Shirley & Chiu's
 *   concentric map) hit each polygon first. Only the split is sampled; Σ F_i stays exact.
 *
 * Frame: world, y up, metres. Allocates: call when the planes or the patches change, not per frame.
 *
 * References
 * - Shirley & Chiu, "A low distortion map between disk and square", J. Graphics Tools 2(3), 1997.
 * - Malley's method (cosine-weighted directions as uniform disc points lifted to the hemisphere):
 *   Pharr, Jakob & Humphreys, Physically Based Rendering, 3rd ed., Sec. 13.6.3.
 */
import { normalize, type Vec3 } from '../math/vec3.js';
import { unionFormFactor } from './cubeFaceUnion.js';
import {
  isSupportingSurface,
  newellNormal,
  occluderPolygonProblem,
  risesAbove,
  type OccluderPolygon,
  type OccluderSkipReason,
  type PlaneSkyVisibilityStatus,
} from './planeSkyVisibility.js';
import { clipPolygonToHalfSpace, signedPolygonFormFactor } from './polygonFormFactor.js';
import { rayCastPolygon, rayHitBefore, type RayCastPolygon } from './polygonRayCast.js';

/** One polygon's share of a point's hemisphere. */
export interface OccluderFormFactor {
  /** Its index in the polygons given. */
  index: number;
  id?: string;
  /** F_i in (0, 1]: the cosine-weighted share of the hemisphere its visible part covers. */
  formFactor: number;
  /** The polygon's unit normal on the side facing the point (the face the point sees). */
  seenSideNormalWorld: Vec3;
}

export interface OccluderFormFactors {
  status: PlaneSkyVisibilityStatus;
  /** One sentence for people. */
  reason: string;
  /** The polygons that hide some of the point's sky, F_i > 0, in the order given. */
  occluders: OccluderFormFactor[];
  /** Σ F_i: the hemisphere share the polygons' union hides (skyVisibilityFromPlanes' `blocked`). */
  blocked: number;
  /** 'exact' when no two polygons overlap as seen from the point; 'sampled' when the split is. */
  split: 'exact' | 'sampled';
  skipped: { index: number; id?: string; reason: OccluderSkipReason }[];
}

/** Side of the stratified direction grid for the split of overlapping polygons (64² directions). */
export const DEFAULT_SPLIT_GRID = 64;

const UP: Vec3 = [0, 1, 0];

/** Per target, how many of the grid's cosine-weighted directions about n hit it first. */
function firstHitCounts(
  targets: readonly RayCastPolygon[],
  x: Readonly<Vec3>,
  n: Vec3,
  grid: number,
): number[] {
  const counts = targets.map(() => 0);
  const helper: Vec3 = Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1];
  const t1 = normalize([
    n[1] * helper[2] - n[2] * helper[1],
    n[2] * helper[0] - n[0] * helper[2],
    n[0] * helper[1] - n[1] * helper[0],
  ])!;
  const t2: Vec3 = [n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]];
  const d: Vec3 = [0, 0, 0];
  for (let i = 0; i < grid; i++) {
    for (let j = 0; j < grid; j++) {
      // Shirley & Chiu's concentric map of the cell centre onto the unit disc …
      const a = (2 * (i + 0.5)) / grid - 1;
      const b = (2 * (j + 0.5)) / grid - 1;
      let r: number;
      let phi: number;
      if (Math.abs(a) > Math.abs(b)) {
        r = a;
        phi = (Math.PI / 4) * (b / a);
      } else {
        r = b;
        phi = Math.PI / 2 - (Math.PI / 4) * (a / b);
      }
      const du = r * Math.cos(phi);
      const dv = r * Math.sin(phi);
      // … lifted to the hemisphere (Malley): cosine-weighted directions.
      const dn = Math.sqrt(Math.max(0, 1 - du * du - dv * dv));
      for (let c = 0; c < 3; c++) d[c] = du * t1[c]! + dv * t2[c]! + dn * n[c]!;
      let nearest = Number.POSITIVE_INFINITY;
      let hit = -1;
      for (let k = 0; k < targets.length; k++) {
        const distance = rayHitBefore(targets[k]!, x, d, nearest);
        if (distance < nearest) {
          nearest = distance;
          hit = k;
        }
      }
      if (hit >= 0) counts[hit]!++;
    }
  }
  return counts;
}

/**
 * F_i of each polygon that hides some of the sky of a point on a surface with the given outward
 * normal (need not be unit). `splitGrid`: the side of the direction grid that splits overlapping
 * polygons' union (DEFAULT_SPLIT_GRID).
 */
export function occluderFormFactors(
  pointWorld: Readonly<Vec3>,
  normalWorld: Readonly<Vec3>,
  polygons: readonly OccluderPolygon[],
  splitGrid: number = DEFAULT_SPLIT_GRID,
): OccluderFormFactors {
  const result: OccluderFormFactors = {
    status: 'ok',
    reason: '',
    occluders: [],
    blocked: 0,
    split: 'exact',
    skipped: [],
  };
  const n = Array.isArray(normalWorld) && normalWorld.length === 3 ? normalize(normalWorld) : null;
  if (n === null) {
    result.status = 'invalid-normal';
    result.reason = 'the surface normal has no direction (zero, not finite or not three numbers)';
    return result;
  }
  if (!Array.isArray(pointWorld) || pointWorld.length !== 3 || !pointWorld.every(Number.isFinite)) {
    result.status = 'invalid-point';
    result.reason = 'the surface point is not three finite numbers';
    return result;
  }
  if (!(Number.isInteger(splitGrid) && splitGrid >= 1 && splitGrid <= 4096))
    throw new RangeError(`splitGrid ${splitGrid} is not an integer in [1, 4096]`);
  const x = pointWorld;
  const inSky: { index: number; polygon: Vec3[]; own: number; planeNormal: Vec3 }[] = [];
  polygons.forEach((polygon, index) => {
    const why = occluderPolygonProblem(polygon?.pointsWorld);
    if (why !== null) {
      result.skipped.push({ index, ...(polygon?.id !== undefined && { id: polygon.id }), reason: why });
      return;
    }
    if (isSupportingSurface(polygon.pointsWorld, x, n)) return;
    // As skyVisibilityFromPlanes: the point's hemisphere, then the sky above its horizon.
    let clipped = clipPolygonToHalfSpace(polygon.pointsWorld, x, n);
    if (clipped.length >= 3) clipped = clipPolygonToHalfSpace(clipped, x, UP);
    if (clipped.length < 3 || newellNormal(clipped) === null || !risesAbove(clipped, x, n)) return;
    const planeNormal = newellNormal(polygon.pointsWorld)!;
    // The side the point sees: the normal turned toward it.
    const p0 = polygon.pointsWorld[0]!;
    const towardPoint =
      (x[0] - p0[0]) * planeNormal[0] + (x[1] - p0[1]) * planeNormal[1] + (x[2] - p0[2]) * planeNormal[2];
    if (towardPoint < 0) for (let c = 0; c < 3; c++) planeNormal[c] = -planeNormal[c]!;
    inSky.push({
      index,
      polygon: clipped,
      own: Math.abs(signedPolygonFormFactor(x, n, clipped)),
      planeNormal,
    });
  });
  if (inSky.length === 0) {
    result.reason = "no polygon hides this point's sky";
    return result;
  }
  const ownSum = inSky.reduce((sum, p) => sum + p.own, 0);
  const union =
    inSky.length === 1
      ? ownSum
      : unionFormFactor(
          inSky.map((p) => p.polygon),
          x,
          n,
        ).blocked;
  let shares = inSky.map((p) => p.own);
  // The polygons' own form factors add up to their union's: nothing overlaps, each is exact.
  if (ownSum > union + 1e-9 * Math.max(1, union)) {
    result.split = 'sampled';
    const counts = firstHitCounts(
      inSky.map((p) => rayCastPolygon(p.polygon, p.planeNormal)),
      x,
      n,
      splitGrid,
    );
    const hits = counts.reduce((sum, c) => sum + c, 0);
    // Too small for the grid to hit at all: split by their own form factors instead.
    const weights = hits > 0 ? counts : shares;
    const total = hits > 0 ? hits : ownSum;
    shares = weights.map((w) => (union * w) / total);
  }
  inSky.forEach((p, k) => {
    const f = shares[k]!;
    if (!(f > 0)) return;
    const id = polygons[p.index]!.id;
    result.occluders.push({
      index: p.index,
      ...(id !== undefined && { id }),
      formFactor: f,
      seenSideNormalWorld: p.planeNormal,
    });
  });
  result.blocked = result.occluders.reduce((sum, o) => sum + o.formFactor, 0);
  result.reason = `${result.occluders.length} polygon${result.occluders.length === 1 ? '' : 's'} hide ${result.blocked.toFixed(4)} of the hemisphere (split ${result.split})`;
  return result;
}
