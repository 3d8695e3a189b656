/**
 * A planar polygon made ready for ray casts: its plane (n·x = offset) and its outline projected
 * on the two world axes the normal is smallest along, where an even–odd test decides whether a
 * ray's hit on the plane lies inside. Shared by the ray casts of occluderFormFactors.ts (which of
 * several faces a direction from a ground point meets first) and planeFacePixels.ts (which face a
 * camera pixel sees first).
 *
 * Frame: world, metres; the normal need not be unit length (distances are then in units of the
 * ray direction's length, as the callers compare them only with each other).
 */
import type { Vec3 } from '../math/vec3.js';

export interface RayCastPolygon {
  normal: Vec3;
  /** n·p for any point p of the polygon. */
  offset: number;
  /** The two world axes the outline is projected on (the normal's two smallest components). */
  axisU: 0 | 1 | 2;
  axisV: 0 | 1 | 2;
  ring: [number, number][];
}

const dot3 = (a: Readonly<Vec3>, b: Readonly<Vec3>): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** `points`: the outline in order (at least three, on one plane); `normal`: that plane's normal. */
export function rayCastPolygon(points: readonly Readonly<Vec3>[], normal: Vec3): RayCastPolygon {
  const ax = Math.abs(normal[0]);
  const ay = Math.abs(normal[1]);
  const az = Math.abs(normal[2]);
  const drop = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
  const axisU = (drop === 0 ? 1 : 0) as 0 | 1 | 2;
  const axisV = (drop === 2 ? 1 : 2) as 0 | 1 | 2;
  return {
    normal,
    offset: dot3(normal, points[0]!),
    axisU,
    axisV,
    ring: points.map((p) => [p[axisU], p[axisV]]),
  };
}

/**
 * The distance t > 0 along `direction` from `origin` at which the ray meets the polygon, when it
 * does and t < `nearest`; otherwise Infinity. Allocates nothing.
 */
export function rayHitBefore(
  polygon: RayCastPolygon,
  origin: Readonly<Vec3>,
  direction: Readonly<Vec3>,
  nearest: number,
): number {
  const denominator = dot3(polygon.normal, direction);
  if (Math.abs(denominator) < 1e-12) return Number.POSITIVE_INFINITY;
  const t = (polygon.offset - dot3(polygon.normal, origin)) / denominator;
  if (!(t > 0) || t >= nearest) return Number.POSITIVE_INFINITY;
  const u = origin[polygon.axisU] + t * direction[polygon.axisU];
  const v = origin[polygon.axisV] + t * direction[polygon.axisV];
  return inside(polygon.ring, u, v) ? t : Number.POSITIVE_INFINITY;
}

/** Even–odd point-in-polygon (convex or not). */
function inside(ring: readonly [number, number][], u: number, v: number): boolean {
  let odd = false;
  for (let i = 0, j = ring.length - 1; i < ring.length; j = i++) {
    const [ui, vi] = ring[i]!;
    const [uj, vj] = ring[j]!;
    if (vi > v !== vj > v && u < ((uj - ui) * (v - vi)) / (vj - vi) + ui) odd = !odd;
  }
  return odd;
}
