/**
 * Which pixels of a frame show one side of a planar polygon (a wall's face, a canopy's underside):
 * the pixels whose camera ray hits that polygon before any other of the polygons given, from the
 * side asked for, eroded by one pixel so that no pixel straddles the outline. Their decoded
 * values are the face's radiance in the frame's camera units (src/estimate/occluderBounce.ts),
 * measured like a patch.
 *
 * Ray casts, not rasterisation: the other polygons may hide part of the face (a canopy's legs are
 * not planes and are not known; what is hidden by unknown geometry is in the pixels).
 *
 * Frame: world, y up, metres; camera as camera.ts (looks down −z, pixel (i, j) centred at
 * (i + 0.5, j + 0.5)). Allocates a width × height index map: for still frames, not per frame.
 */
import type { Vec3 } from '../math/vec3.js';
import type { PinholeCamera } from './camera.js';
import { newellNormal, occluderPolygonProblem, type OccluderPolygon } from './planeSkyVisibility.js';
import { rayCastPolygon, rayHitBefore, type RayCastPolygon } from './polygonRayCast.js';

/** A valid polygon as a ray-cast target, or null (it then hits nothing). */
function casterOf(points: readonly Readonly<Vec3>[]): RayCastPolygon | null {
  if (occluderPolygonProblem(points) !== null) return null;
  return rayCastPolygon(points, newellNormal(points)!);
}

/**
 * Per pixel (row-major from the top-left), the index of the polygon its ray hits first, or −1.
 * Invalid polygons (planeSkyVisibility.ts' occluderPolygonProblem) hit nothing.
 */
export function firstHitPolygonMap(camera: PinholeCamera, polygons: readonly OccluderPolygon[]): Int32Array {
  const { fx, fy, cx, cy, width, height } = camera.intrinsics;
  const m = camera.worldFromCamera;
  const origin: Vec3 = [m[12]!, m[13]!, m[14]!];
  const casters = polygons.map((p) => casterOf(p?.pointsWorld));
  const map = new Int32Array(width * height).fill(-1);
  const d: Vec3 = [0, 0, 0];
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      // The pixel centre's ray in camera coordinates (x right, y up, −z forward), to world.
      const x = (i + 0.5 - cx) / fx;
      const y = -(j + 0.5 - cy) / fy;
      for (let c = 0; c < 3; c++) d[c] = m[c]! * x + m[4 + c]! * y - m[8 + c]!;
      let nearest = Number.POSITIVE_INFINITY;
      let hit = -1;
      for (let k = 0; k < casters.length; k++) {
        const caster = casters[k];
        if (!caster) continue;
        const t = rayHitBefore(caster, origin, d, nearest);
        if (t < nearest) {
          nearest = t;
          hit = k;
        }
      }
      map[j * width + i] = hit;
    }
  }
  return map;
}

/**
 * The pixels that show polygon `index` from the side its `sideNormalWorld` points to (the camera
 * must be on that side), with their four neighbours showing it too. Empty when the camera is on
 * the other side or the face is out of view.
 */
export function planeFacePixels(
  camera: PinholeCamera,
  polygons: readonly OccluderPolygon[],
  index: number,
  sideNormalWorld: Readonly<Vec3>,
  hitMap: Int32Array = firstHitPolygonMap(camera, polygons),
): number[] {
  const polygon = polygons[index];
  if (!polygon || occluderPolygonProblem(polygon.pointsWorld) !== null) return [];
  const m = camera.worldFromCamera;
  const p0 = polygon.pointsWorld[0]!;
  const cameraSide =
    (m[12]! - p0[0]) * sideNormalWorld[0] +
    (m[13]! - p0[1]) * sideNormalWorld[1] +
    (m[14]! - p0[2]) * sideNormalWorld[2];
  if (!(cameraSide > 0)) return [];
  const { width, height } = camera.intrinsics;
  const out: number[] = [];
  for (let j = 1; j < height - 1; j++) {
    for (let i = 1; i < width - 1; i++) {
      const p = j * width + i;
      if (
        hitMap[p] === index &&
        hitMap[p - 1] === index &&
        hitMap[p + 1] === index &&
        hitMap[p - width] === index &&
        hitMap[p + width] === index
      )
        out.push(p);
    }
  }
  return out;
}
