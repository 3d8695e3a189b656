/**
 * Which analysis pixels see the ground plane, when the camera's view of it is known: a sun shadow
 * on the ground can only be where the ground is (not in the sky above the horizon).
 *
 * - camera + plane: the ray through the pixel centre, c + t·d with d = R·[(u − cx)/fx, −(v − cy)/fy, −1]
 *   (three.js camera: looks down −z, y up; Hartley & Zisserman 2004, Sec. 6.1), meets the plane
 *   n·(x − p0) = 0 at t = n·(p0 − c)/(n·d), on the ground when t > 0.
 * - homography H (ground x, z ↦ pixels, normalised so w > 0 in front of the camera, as K·[r1 r3 t]
 *   is): the pixel's back-projection q = H⁻¹·[u, v, 1] is a ground point in front when q₃ > 0.
 * - camera + plane + known planar surfaces (AR planes, a recording's `planes`: walls, boxes, a
 *   canopy's slab, a bank): the pixel sees the ground only if its ray meets none of them before
 *   the ground, 0 < t_polygon < t_ground. A wall's face, a box's top or a bank is not the ground
 *   plane, whatever its colour: its normal (and so n·s and V) is not the ground's, and Eq. 8 would
 *   read its brightness as the ground's light. Polygons lying in the ground plane (a box's bottom
 *   face) meet the ray where the ground does and hide nothing.
 *
 * References
 * - Hartley, R. & Zisserman, A. (2004). Multiple View Geometry in Computer Vision, 2nd ed.,
 *   Sec. 6.1 (the projective camera) and Sec. 2.3 (the line at infinity, the horizon).
 */
import type { OccluderPolygon } from '../geometry/planeSkyVisibility.js';
import type { GroundView } from './proposal.js';

/** A polygon ready for ray tests: its plane (unit normal n, n·x = offset) and its points in 2D. */
interface PreparedPolygon {
  n: [number, number, number];
  offset: number;
  /** The two world axes kept when the polygon is projected (the normal's largest axis dropped). */
  axes: [number, number];
  xs: Float64Array;
  ys: Float64Array;
}

/**
 * A polygon whose every corner lies within this of the ground plane is the ground itself (a floor
 * that AR plane detection reports a centimetre or two off the hit-tested plane, a mat): it hides
 * nothing. 5 cm: the size of AR planes' position errors (docs/accuracy.md's perturbed planes).
 */
const ON_GROUND_M = 0.05;

/**
 * The polygons' planes and 2D outlines, or a sentence when one is malformed. A polygon of no area
 * hides nothing and is left out, and so is one lying on `ground` (within ON_GROUND_M of it). The
 * normal by Newell's method (any planar polygon, either order).
 */
export function prepareOccluders(
  polygons: readonly OccluderPolygon[],
  ground?: { point: readonly number[]; normal: readonly number[] },
): PreparedPolygon[] | string {
  if (!Array.isArray(polygons)) return 'the occluders must be an array of polygons';
  const out: PreparedPolygon[] = [];
  for (const [k, poly] of polygons.entries()) {
    const pts = poly?.pointsWorld;
    const name = poly?.id ?? `#${k}`;
    if (!Array.isArray(pts) || pts.length < 3) return `occluder ${name} needs at least 3 points`;
    if (!pts.every((p) => Array.isArray(p) && p.length === 3 && p.every(Number.isFinite)))
      return `occluder ${name} has a point that is not three finite numbers`;
    let nx = 0;
    let ny = 0;
    let nz = 0;
    for (let i = 0; i < pts.length; i++) {
      const a = pts[i]!;
      const b = pts[(i + 1) % pts.length]!;
      nx += (a[1] - b[1]) * (a[2] + b[2]);
      ny += (a[2] - b[2]) * (a[0] + b[0]);
      nz += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const len = Math.hypot(nx, ny, nz);
    if (!(len > 1e-12)) continue;
    if (ground) {
      const [gx, gy, gz] = ground.normal as [number, number, number];
      const gLen = Math.hypot(gx, gy, gz);
      const [px, py, pz] = ground.point as [number, number, number];
      const onGround = pts.every(
        (q) => Math.abs(gx * (q[0] - px) + gy * (q[1] - py) + gz * (q[2] - pz)) <= ON_GROUND_M * gLen,
      );
      if (onGround) continue;
    }
    const n: [number, number, number] = [nx / len, ny / len, nz / len];
    const drop =
      Math.abs(n[0]) >= Math.abs(n[1]) && Math.abs(n[0]) >= Math.abs(n[2])
        ? 0
        : Math.abs(n[1]) >= Math.abs(n[2])
          ? 1
          : 2;
    const axes: [number, number] = drop === 0 ? [1, 2] : drop === 1 ? [2, 0] : [0, 1];
    out.push({
      n,
      offset: n[0] * pts[0]![0] + n[1] * pts[0]![1] + n[2] * pts[0]![2],
      axes,
      xs: Float64Array.from(pts, (p) => p[axes[0]]),
      ys: Float64Array.from(pts, (p) => p[axes[1]]),
    });
  }
  return out;
}

/** Whether the ray c + t·d meets `poly` at some 0 < t < tMax (crossing-number point-in-polygon test). */
function hitsBefore(
  poly: PreparedPolygon,
  c: readonly number[],
  d: readonly number[],
  tMax: number,
): boolean {
  const facing = poly.n[0] * d[0]! + poly.n[1] * d[1]! + poly.n[2] * d[2]!;
  if (facing === 0) return false;
  const t = (poly.offset - (poly.n[0] * c[0]! + poly.n[1] * c[1]! + poly.n[2] * c[2]!)) / facing;
  // Relative margin: a polygon in the ground plane meets the ray where the ground does.
  if (!(t > 0) || !(t < tMax * (1 - 1e-6))) return false;
  const px = c[poly.axes[0]]! + t * d[poly.axes[0]]!;
  const py = c[poly.axes[1]]! + t * d[poly.axes[1]]!;
  const { xs, ys } = poly;
  let inside = false;
  for (let i = 0, j = xs.length - 1; i < xs.length; j = i++) {
    if (ys[i]! > py !== ys[j]! > py && px < ((xs[j]! - xs[i]!) * (py - ys[i]!)) / (ys[j]! - ys[i]!) + xs[i]!)
      inside = !inside;
  }
  return inside;
}

/** 3×3 inverse, row-major; null when singular or not finite. */
function invert3(m: readonly number[]): number[] | null {
  const [a, b, c, d, e, f, g, h, i] = m as [
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  const A = e * i - f * h;
  const B = -(d * i - f * g);
  const C = d * h - e * g;
  const det = a * A + b * B + c * C;
  if (!Number.isFinite(det) || Math.abs(det) < 1e-300) return null;
  const s = 1 / det;
  return [
    A * s,
    -(b * i - c * h) * s,
    (b * f - c * e) * s,
    B * s,
    (a * i - c * g) * s,
    -(a * f - c * d) * s,
    C * s,
    -(a * h - b * g) * s,
    (a * e - b * d) * s,
  ];
}

/**
 * 1 where the analysis pixel's centre sees the ground; null when the view is malformed (the caller
 * reports invalid input). `blockPx` full pixels per analysis pixel; the full image is
 * fullWidth × fullHeight (camera intrinsics of another size are scaled to it). `occluders`
 * (prepareOccluders; camera views only): surfaces that hide the ground behind them.
 */
export function groundMask(
  view: GroundView,
  width: number,
  height: number,
  blockPx: number,
  fullWidth: number,
  fullHeight: number,
  occluders: readonly PreparedPolygon[] = [],
): Uint8Array | null {
  const mask = new Uint8Array(width * height);
  if (view.kind === 'homography') {
    const h = view.pixelFromGround;
    if (!Array.isArray(h) || h.length !== 9 || !h.every(Number.isFinite)) return null;
    const inv = invert3(h);
    if (!inv) return null;
    for (let y = 0; y < height; y++) {
      const v = (y + 0.5) * blockPx;
      for (let x = 0; x < width; x++) {
        const u = (x + 0.5) * blockPx;
        mask[y * width + x] = inv[6]! * u + inv[7]! * v + inv[8]! > 0 ? 1 : 0;
      }
    }
    return mask;
  }
  const m = view.worldFromCamera;
  const k = view.intrinsics;
  const plane = view.plane;
  if (
    !Array.isArray(m) ||
    m.length !== 16 ||
    !m.every(Number.isFinite) ||
    !k ||
    ![k.fx, k.fy, k.cx, k.cy, k.width, k.height].every((n) => Number.isFinite(n) && n !== 0) ||
    !plane ||
    !Array.isArray(plane.point) ||
    !Array.isArray(plane.normal) ||
    ![...plane.point, ...plane.normal].every(Number.isFinite)
  ) {
    return null;
  }
  const sx = fullWidth / k.width;
  const sy = fullHeight / k.height;
  const [nx, ny, nz] = plane.normal;
  const cx = m[12]!;
  const cy = m[13]!;
  const cz = m[14]!;
  const lever = nx * (plane.point[0] - cx) + ny * (plane.point[1] - cy) + nz * (plane.point[2] - cz);
  const centre = [cx, cy, cz];
  const dir = [0, 0, 0];
  for (let y = 0; y < height; y++) {
    const dy = -((y + 0.5) * blockPx - k.cy * sy) / (k.fy * sy);
    for (let x = 0; x < width; x++) {
      const dx = ((x + 0.5) * blockPx - k.cx * sx) / (k.fx * sx);
      // d = R·[dx, dy, −1], R the upper 3×3 of the column-major matrix.
      const wx = m[0]! * dx + m[4]! * dy - m[8]!;
      const wy = m[1]! * dx + m[5]! * dy - m[9]!;
      const wz = m[2]! * dx + m[6]! * dy - m[10]!;
      const facing = nx * wx + ny * wy + nz * wz;
      const tGround = facing !== 0 ? lever / facing : -1;
      let ground = tGround > 0;
      if (ground && occluders.length > 0) {
        dir[0] = wx;
        dir[1] = wy;
        dir[2] = wz;
        for (const poly of occluders) {
          if (hitsBefore(poly, centre, dir, tGround)) {
            ground = false;
            break;
          }
        }
      }
      mask[y * width + x] = ground ? 1 : 0;
    }
  }
  return mask;
}
